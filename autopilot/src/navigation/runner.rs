//! The task runner: runs the mission's tasks in turn and turns what they ask into orders for
//! the helm.
//!
//! At every step, in this order:
//! 1. a change of tack the navigation ordered ends when the helm reports `OnTack` on it;
//! 2. the tack the navigation holds the boat to be on is updated (see [`NavConfig::tack_hysteresis`]);
//! 3. a due timer jumps to its label;
//! 4. the safety zone is checked; while the boat is out, the current task is suspended and the
//!    boat returns towards the zone's centroid;
//! 5. the current task (or the return) says how to steer; finished tasks give way to the next
//!    one at the same step, and after the last task the list starts again at task 0;
//! 6. the steering becomes an order.
//!
//! Rules of the orders:
//! - once a change of tack is decided, `ChangeTack { to }` is given at every step until the
//!   helm reports `OnTack { tack: to }`, whatever happens meanwhile (a mark reached, a jump,
//!   the safety zone, a lost fix): a `Hold` would abort the manoeuvre;
//! - a new change of tack is decided only when the helm is not `Off`, and not sooner than
//!   [`NavConfig::min_tack_interval_s`] after the previous decision; until then the boat sails
//!   the heading nearest to the one wanted on the tack it is on (close hauled, or a run);
//! - a heading whose turn would take the bow through the wind becomes a change of tack first;
//!   a heading in the no-go zone is moved out to close hauled;
//! - without a position fix, or without a planning wind, the last heading ordered is held
//!   (the heading the boat has, when there was none); the output says it is degraded;
//! - in `HelmState::Off` (a human steering) the navigation goes on following the mission by
//!   position and time, keeps a decided change of tack, and decides no new one.

use std::collections::BTreeMap;

use sailing::{Tack, Velocity, wrap_360};
use serde::{Deserialize, Serialize};

use crate::helm::order::{HelmState, Order};

use super::events::{Laylines, NavEvent, Obstacle, Target, TaskCtx, TaskKind, TaskStep};
use super::geo::{LocalFrame, Point};
use super::keep_station::KeepStation;
use super::mission::{Mission, TaskKindOf, TaskSpec};
use super::obstacle_waypoints::{Mark, ObstacleWaypoints};
use super::return_to_safety_zone::{ReturnToSafetyZone, SafetyZone};
use super::start_timer::Timer;
use super::steering::{
    NavConfig, SailCtx, Steer, clamp_to_tack, off_wind, out_of_no_go, turn_crosses_wind,
};
use super::to_waypoint::ToWaypoint;

/// What the navigation is given at every step.
#[derive(Debug, Clone, PartialEq)]
pub struct NavInput {
    /// Time, seconds (monotonic).
    pub time_s: f64,
    /// Position in the mission's local frame ([`Navigator::frame`]), metres; `None` without a
    /// GPS fix.
    pub position: Option<Point>,
    /// Compass heading of the bow, degrees.
    pub heading_deg: f64,
    /// Velocity over ground, when known.
    pub velocity: Option<Velocity>,
    /// Planning wind direction (where it comes from), degrees; `None` while unknown.
    pub wind_direction: Option<f64>,
    /// Obstacles sighted at this step.
    pub obstacles: Vec<Obstacle>,
    /// What the helm reported at the previous step.
    pub helm: HelmState,
}

/// What the navigation answers at every step.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct NavOutput {
    /// The order for the helm.
    pub order: Order,
    /// Index of the current task in the mission.
    pub task_index: usize,
    /// Its kind.
    pub task_kind: TaskKind,
    /// Its label, if any.
    pub task_label: Option<String>,
    /// The current task is suspended while the boat returns into the safety zone.
    pub returning_to_safety_zone: bool,
    /// The point sailed to, if any.
    pub target: Option<Target>,
    /// The laylines, while beating to a mark.
    pub laylines: Option<Laylines>,
    /// The tack the navigation holds the boat to be on (`None` before any wind is known).
    pub tack: Option<Tack>,
    /// The change of tack ordered and not yet reported done, if any.
    pub tack_pending: Option<Tack>,
    /// Who ordered that change of tack (`Some` exactly when `tack_pending` is).
    pub tack_origin: Option<TackOrigin>,
    /// Seconds left on the start timer, if one is running.
    pub timer_remaining_s: Option<f64>,
    /// No position fix: the heading is held.
    pub position_lost: bool,
    /// No planning wind: the heading is held.
    pub wind_unknown: bool,
    /// What happened at this step (and any jump asked since the previous one).
    pub events: Vec<NavEvent>,
}

impl NavOutput {
    /// Whether the navigation is running without some of its inputs.
    pub fn degraded(&self) -> bool {
        self.position_lost || self.wind_unknown
    }
}

/// Who ordered a change of tack: the navigation's own decision, or a ground station's "tack
/// now" ([`Navigator::tack_now`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum TackOrigin {
    /// The navigation decided it for its task.
    Navigation,
    /// A ground station ordered it (MAV_CMD_WINDWARD_TACK_NOW).
    GroundStation,
}

/// Why the navigation refused something.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum NavError {
    /// The navigation settings (the boat's, with the mission's overrides) are invalid.
    #[error("invalid navigation settings: {}", .0.join("; "))]
    InvalidConfig(Vec<String>),
    /// A jump to a task index beyond the list.
    #[error("no task {index}: the mission has {len} tasks")]
    NoSuchTask {
        /// The index asked.
        index: usize,
        /// Number of tasks.
        len: usize,
    },
    /// A jump to a label no task carries.
    #[error("no task labelled `{0}`")]
    NoSuchLabel(String),
}

#[derive(Debug, Clone)]
enum Active {
    ToWaypoint(ToWaypoint),
    KeepStation(KeepStation),
    ObstacleWaypoints(ObstacleWaypoints),
    /// A start_timer task: it armed its timer when started and is done.
    StartTimer,
}

/// The task runner. See the module documentation for its rules.
#[derive(Debug, Clone)]
pub struct Navigator {
    config: NavConfig,
    frame: LocalFrame,
    tasks: Vec<TaskSpec>,
    marks: BTreeMap<String, Point>,
    accept_radius: f64,
    zone: Option<SafetyZone>,
    index: usize,
    active: Option<Active>,
    timer: Option<Timer>,
    safety: ReturnToSafetyZone,
    tack: Option<Tack>,
    pending: Option<Tack>,
    /// Who ordered `pending` (meaningless while it is `None`).
    origin: TackOrigin,
    last_decision_s: Option<f64>,
    last_hold: Option<f64>,
    last_heading: Option<f64>,
    position_lost: bool,
    wind_unknown: bool,
    queued: Vec<NavEvent>,
}

/// The boat's navigation settings with the mission's `[navigation]` overrides, checked.
fn settings(mission: &Mission, config: NavConfig) -> Result<NavConfig, NavError> {
    let config = mission.navigation().apply(config);
    let problems = config.problems();
    if !problems.is_empty() {
        return Err(NavError::InvalidConfig(
            problems
                .into_iter()
                .map(|(f, w)| format!("{f}: {w}"))
                .collect(),
        ));
    }
    Ok(config)
}

impl Navigator {
    /// A navigator for `mission` with the boat's navigation settings `config` (the mission's
    /// `[navigation]` overrides are applied on top). It starts at task 0 at the first step.
    pub fn new(mission: &Mission, config: NavConfig) -> Result<Self, NavError> {
        let config = settings(mission, config)?;
        let frame = mission.frame();
        let marks = mission
            .waypoints()
            .iter()
            .map(|(name, p)| (name.clone(), frame.to_local(*p)))
            .collect();
        let zone = mission.safety_zone().and_then(|z| {
            SafetyZone::new(
                z.points.iter().map(|p| frame.to_local(*p)).collect(),
                z.margin,
            )
        });
        Ok(Self {
            config,
            frame,
            tasks: mission.tasks().to_vec(),
            marks,
            accept_radius: mission.accept_radius(),
            zone,
            index: 0,
            active: None,
            timer: None,
            safety: ReturnToSafetyZone::new(),
            tack: None,
            pending: None,
            origin: TackOrigin::Navigation,
            last_decision_s: None,
            last_hold: None,
            last_heading: None,
            position_lost: false,
            wind_unknown: false,
            queued: Vec::new(),
        })
    }

    /// Replaces the mission (an upload from the ground station), starting it at task 0, while
    /// keeping what the navigation knows of the boat's tack: a change of tack under way goes on
    /// being ordered until the helm reports it done.
    pub fn replace_mission(
        &mut self,
        mission: &Mission,
        config: NavConfig,
    ) -> Result<(), NavError> {
        let mut next = Self::new(mission, config)?;
        next.tack = self.tack;
        next.pending = self.pending;
        next.origin = self.origin;
        next.last_decision_s = self.last_decision_s;
        next.last_hold = self.last_hold;
        next.last_heading = self.last_heading;
        next.position_lost = self.position_lost;
        next.wind_unknown = self.wind_unknown;
        next.queued = std::mem::take(&mut self.queued);
        next.queued.push(NavEvent::Jumped { index: 0 });
        *self = next;
        Ok(())
    }

    /// Takes new navigation settings (the mission's `[navigation]` overrides applied on top, as
    /// at the start) and keeps everything else: the task under way, its timer, the tack being
    /// ordered. Invalid settings are refused and change nothing.
    pub fn reconfigure(&mut self, mission: &Mission, config: NavConfig) -> Result<(), NavError> {
        self.config = settings(mission, config)?;
        Ok(())
    }

    /// The local frame positions are given in.
    pub fn frame(&self) -> LocalFrame {
        self.frame
    }

    /// The settings in force (the boat's with the mission's overrides).
    pub fn config(&self) -> &NavConfig {
        &self.config
    }

    /// Index of the current task.
    pub fn task_index(&self) -> usize {
        self.index
    }

    /// Number of tasks in the mission.
    pub fn task_count(&self) -> usize {
        self.tasks.len()
    }

    /// Makes task `index` the current one, from its start, at the next step. A change of tack
    /// under way is still seen through.
    pub fn jump_to(&mut self, index: usize) -> Result<(), NavError> {
        if index >= self.tasks.len() {
            return Err(NavError::NoSuchTask {
                index,
                len: self.tasks.len(),
            });
        }
        self.index = index;
        self.active = None;
        self.queued.push(NavEvent::Jumped { index });
        Ok(())
    }

    /// Makes the task labelled `label` the current one at the next step.
    pub fn jump_to_label(&mut self, label: &str) -> Result<(), NavError> {
        let index = self
            .tasks
            .iter()
            .position(|t| t.label() == Some(label))
            .ok_or_else(|| NavError::NoSuchLabel(label.to_string()))?;
        self.jump_to(index)
    }

    /// Starts the mission again at task 0 and disarms the start timer.
    pub fn restart(&mut self) {
        self.timer = None;
        self.index = 0;
        self.active = None;
        self.queued.push(NavEvent::Jumped { index: 0 });
    }

    /// The operator's "tack now": a change to the other tack is ordered at once, whatever the
    /// task would decide. Returns the tack ordered, or `None` when a change of tack is already
    /// under way or the tack the boat is on is not known yet.
    pub fn tack_now(&mut self, now_s: f64) -> Option<Tack> {
        if self.pending.is_some() {
            return None;
        }
        let to = self.tack?.opposite();
        self.pending = Some(to);
        self.origin = TackOrigin::GroundStation;
        self.last_decision_s = Some(now_s);
        self.queued.push(NavEvent::TackDecided { to });
        Some(to)
    }

    /// One step of the navigation.
    pub fn step(&mut self, input: &NavInput) -> NavOutput {
        let mut events = std::mem::take(&mut self.queued);
        let now = input.time_s;
        let position = input.position.filter(Point::is_finite);
        let wind = input.wind_direction.filter(|w| w.is_finite()).map(wrap_360);
        let heading = self.heading(input);

        if position.is_none() != self.position_lost {
            self.position_lost = position.is_none();
            events.push(if self.position_lost {
                NavEvent::PositionLost
            } else {
                NavEvent::PositionRegained
            });
        }
        if wind.is_none() != self.wind_unknown {
            self.wind_unknown = wind.is_none();
            events.push(if self.wind_unknown {
                NavEvent::WindLost
            } else {
                NavEvent::WindRegained
            });
        }

        // 1. The change of tack ordered is done when the helm says so.
        if let Some(to) = self.pending
            && input.helm == (HelmState::OnTack { tack: to })
        {
            self.pending = None;
            self.tack = Some(to);
            // The heading held before the change of tack is on the old tack: forget it.
            self.last_hold = None;
            events.push(NavEvent::TackCompleted { tack: to });
        }

        // 2. The tack the boat is on.
        if let Some(w) = wind
            && self.pending.is_none()
        {
            let actual = Tack::from_heading(heading, w);
            let off = off_wind(heading, w).abs();
            let h = self.config.tack_hysteresis;
            match self.tack {
                None => self.tack = Some(actual),
                Some(t) if t != actual && off >= h && off <= 180.0 - h => self.tack = Some(actual),
                Some(_) => {}
            }
        }

        // 3. The timer.
        if let Some(timer) = self.timer.take_if(|t| t.due(now)) {
            events.push(NavEvent::TimerFired {
                jump_to: timer.jump_to.clone(),
            });
            self.index = timer.target_index.min(self.tasks.len().saturating_sub(1));
            self.active = None;
        }

        // 4. The safety zone.
        if let Some(zone) = &self.zone {
            self.safety.check(zone, position, &mut events);
        }

        // 5. The task.
        let sail = wind.map(|w| SailCtx {
            wind: w,
            tack: self
                .pending
                .or(self.tack)
                .unwrap_or_else(|| Tack::from_heading(heading, w)),
            tacking: self.pending.is_some(),
        });
        let config = self.config;
        let ctx = TaskCtx {
            time_s: now,
            position,
            heading,
            velocity: input.velocity,
            sail,
            obstacles: &input.obstacles,
            config: &config,
        };
        let step = if self.safety.active()
            && let Some(zone) = self.zone.clone()
        {
            // The current task is started (so that the output names it) but suspended.
            if self.active.is_none() {
                self.start_task(now, &mut events);
            }
            self.safety.step(&zone, &ctx)
        } else {
            self.step_tasks(&ctx, &mut events)
        };

        // 6. The order.
        let order = self.order(step.steer, &ctx, input.helm, &mut events);
        let spec = &self.tasks[self.index];
        NavOutput {
            order,
            task_index: self.index,
            task_kind: spec.kind(),
            task_label: spec.label().map(str::to_string),
            returning_to_safety_zone: self.safety.active(),
            target: step.target,
            laylines: step.laylines,
            tack: self.tack,
            tack_pending: self.pending,
            tack_origin: self.pending.map(|_| self.origin),
            timer_remaining_s: self.timer.as_ref().map(|t| t.remaining(now)),
            position_lost: self.position_lost,
            wind_unknown: self.wind_unknown,
            events,
        }
    }

    /// The heading to work with: the input's when finite, else the last good one, else the
    /// course over ground, else north (with nothing else known, the order is then to hold
    /// the heading ordered before, if any).
    fn heading(&mut self, input: &NavInput) -> f64 {
        if input.heading_deg.is_finite() {
            let h = wrap_360(input.heading_deg);
            self.last_heading = Some(h);
            return h;
        }
        if let Some(h) = self.last_heading {
            return h;
        }
        match input.velocity {
            Some(v) if v.speed() > 0.2 && v.east.is_finite() && v.north.is_finite() => v.course(),
            _ => 0.0,
        }
    }

    fn start_task(&mut self, now: f64, events: &mut Vec<NavEvent>) {
        let spec = &self.tasks[self.index];
        // A Mission is validated: every waypoint a task names is in the table, so the
        // fallback to the frame's origin is never taken.
        let mark = |name: &str| self.marks.get(name).copied().unwrap_or_default();
        let active = match spec {
            TaskSpec::ToWaypoint {
                waypoint,
                accept_radius,
                ..
            } => Active::ToWaypoint(ToWaypoint::new(
                waypoint.clone(),
                mark(waypoint),
                accept_radius.unwrap_or(self.accept_radius),
            )),
            TaskSpec::KeepStation {
                waypoint,
                linger,
                radius,
                wind_angle,
                ..
            } => Active::KeepStation(KeepStation::new(
                waypoint.clone(),
                mark(waypoint),
                *radius,
                *linger,
                *wind_angle,
            )),
            TaskSpec::ObstacleWaypoints {
                normal,
                alternative,
                accept_radius,
                detect_range,
                ..
            } => Active::ObstacleWaypoints(ObstacleWaypoints::new(
                Mark {
                    name: normal.clone(),
                    point: mark(normal),
                },
                Mark {
                    name: alternative.clone(),
                    point: mark(alternative),
                },
                accept_radius.unwrap_or(self.accept_radius),
                *detect_range,
            )),
            TaskSpec::StartTimer {
                seconds, jump_to, ..
            } => {
                // The mission validation guarantees the label exists.
                if let Some(target) = self.tasks.iter().position(|t| t.label() == Some(jump_to)) {
                    self.timer = Some(Timer::arm(now, *seconds, jump_to.clone(), target));
                    events.push(NavEvent::TimerStarted {
                        seconds: *seconds,
                        jump_to: jump_to.clone(),
                    });
                }
                Active::StartTimer
            }
        };
        events.push(NavEvent::TaskStarted {
            index: self.index,
            kind: spec.kind(),
            label: spec.label().map(str::to_string),
        });
        self.active = Some(active);
    }

    fn step_tasks(&mut self, ctx: &TaskCtx<'_>, events: &mut Vec<NavEvent>) -> TaskStep {
        // Tasks that finish at once (timers, a mark already reached) give way within the step;
        // bounded so that a list of tasks all finished cannot loop for ever.
        for _ in 0..=self.tasks.len() {
            if self.active.is_none() {
                self.start_task(ctx.time_s, events);
            }
            let step = match &mut self.active {
                Some(Active::ToWaypoint(t)) => t.step(ctx, events),
                Some(Active::KeepStation(t)) => t.step(ctx, events),
                Some(Active::ObstacleWaypoints(t)) => t.step(ctx, events),
                Some(Active::StartTimer) | None => TaskStep {
                    done: true,
                    ..TaskStep::default()
                },
            };
            if !step.done {
                return step;
            }
            events.push(NavEvent::TaskCompleted {
                index: self.index,
                kind: self.tasks[self.index].kind(),
            });
            self.index += 1;
            if self.index >= self.tasks.len() {
                self.index = 0;
                events.push(NavEvent::MissionRestarted);
            }
            self.active = None;
        }
        TaskStep::default()
    }

    fn hold(&mut self, heading: f64) -> Order {
        let heading = wrap_360(heading);
        self.last_hold = Some(heading);
        Order::Hold { heading }
    }

    fn order(
        &mut self,
        steer: Option<Steer>,
        ctx: &TaskCtx<'_>,
        helm: HelmState,
        events: &mut Vec<NavEvent>,
    ) -> Order {
        if let Some(to) = self.pending {
            return Order::ChangeTack { to };
        }
        let (Some(steer), Some(sail)) = (steer, ctx.sail) else {
            let h = self.last_hold.unwrap_or(ctx.heading);
            return self.hold(h);
        };
        let beat = self.config.beating_angle;
        let (heading, wanted) = match steer {
            Steer::Heading(h) => {
                let h = out_of_no_go(h, sail.wind, beat);
                let t = Tack::from_heading(h, sail.wind);
                let through_wind = turn_crosses_wind(ctx.heading, h, sail.wind);
                (h, (t != sail.tack && through_wind).then_some(t))
            }
            Steer::OnTack { tack, heading } => {
                let h = out_of_no_go(heading, sail.wind, beat);
                (h, (tack != sail.tack).then_some(tack))
            }
        };
        if let Some(to) = wanted {
            let interval_over = self.last_decision_s.is_none_or(|last| {
                ctx.time_s - last >= self.config.min_tack_interval_s || ctx.time_s < last
            });
            if helm != HelmState::Off && interval_over {
                self.pending = Some(to);
                self.origin = TackOrigin::Navigation;
                self.last_decision_s = Some(ctx.time_s);
                events.push(NavEvent::TackDecided { to });
                return Order::ChangeTack { to };
            }
            // Not now: the heading nearest to the one wanted on the tack the boat is on.
            return self.hold(clamp_to_tack(heading, sail.tack, sail.wind, beat));
        }
        // About dead downwind either tack will do: the tack held does not follow the heading.
        if off_wind(heading, sail.wind).abs() <= 180.0 - self.config.tack_hysteresis {
            self.tack = Some(Tack::from_heading(heading, sail.wind));
        }
        self.hold(heading)
    }
}

#[cfg(test)]
mod tests;
