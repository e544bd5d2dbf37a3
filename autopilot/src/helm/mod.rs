//! The helming layer: heading control, sail trim, tack procedures and their adaptive choice.
//!
//! [`Helm::step`] is one deterministic control step: the boat's state, the mode and the
//! navigation's order in; rudder, sheet and events out. It owns no clock: time comes in with
//! the inputs, and randomness through the generator passed to each step.

pub mod completion;
pub mod event;
pub mod mode;
pub mod order;
pub mod params;
pub mod pid;
pub mod procedure;
pub mod sail;
pub mod sea;
pub mod selector;
pub mod stall;
pub mod turn;

pub use completion::CompletionWindow;
pub use event::{AbandonReason, Credit, HelmEvent, HelmEvents};
pub use mode::Mode;
pub use order::{HelmState, Order};
pub use params::{HelmParams, SelectorParams};
pub use selector::{
    Failure, PaperSelector, SelectionStrategy, Strategy, StrategyError, UnitRandom,
};
pub use stall::{StallRule, StallWatcher};

use pid::HeadingPid;
use procedure::{Demand, ManoeuvreState, Steer, TackProcedure, Traits};
use sail::SailTable;
use sailing::{Tack, wrap_360};
use sea::{SeaState, WaveMotion, WavePhase};
use turn::TurnProgress;

/// The inputs of one helming step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HelmInput {
    /// Time of the step, seconds (monotonic).
    pub time: f64,
    /// Compass heading, degrees.
    pub heading: f64,
    /// Apparent wind angle from the bow, degrees, positive over starboard.
    pub apparent_wind_angle: f64,
    /// Boat speed, m/s.
    pub speed: f64,
    /// Who steers.
    pub mode: Mode,
    /// The navigation's order.
    pub order: Order,
}

/// The servo demands of one step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HelmCommand {
    /// Rudder angle, degrees, positive turns the bow to starboard, within the rudder limit.
    pub rudder_deg: f64,
    /// Sheet, 0 fully in to 1 fully out.
    pub sheet: f64,
}

/// The outputs of one helming step.
#[derive(Debug, Clone, PartialEq)]
pub struct HelmOutput {
    /// What to send to the servos; `None` in manual mode (the helm commands nothing).
    pub command: Option<HelmCommand>,
    /// What the helm is doing now.
    pub state: HelmState,
    /// What happened during this step.
    pub events: HelmEvents,
}

#[derive(Debug, Clone, Copy, PartialEq)]
struct Attempt {
    procedure: usize,
    started: f64,
    progress: Progress,
    turn: TurnProgress,
}

/// A success this soon after taking over from a cut attempt more than half way round is
/// credited to the cut one ([`SelectionStrategy::credit_cut`]), s.
pub const CREDIT_WINDOW_S: f64 = 3.0;

/// The attempt a failure (timeout or stall) cut, kept for the one that takes over.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Cut {
    procedure: usize,
    elapsed: f64,
    lost: f64,
    past_halfway: bool,
}

/// Time constant of the reference velocity made good, s.
const VMG_TIME_CONSTANT_S: f64 = 10.0;

/// The helm's own estimate of the distance made good an attempt loses, from what it sees:
/// compass heading and speed, against the wind axis the apparent wind gave at the attempt's
/// start. The reference is the velocity made good before the order (a 10 s average of
/// `speed cos(awa)`); the loss is what the boat would have made at it minus what it made.
/// A proxy (no leeway, apparent instead of true wind), but it tells a jibe from a tack.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Progress {
    /// The upwind (or downwind, when running) axis, compass degrees.
    axis: f64,
    /// Reference velocity made good along the axis, m/s, >= 0.
    reference: f64,
    /// Made good along the axis since the start, m.
    made: f64,
    /// Time of the last step, s.
    last: f64,
    /// Time of the start, s.
    started: f64,
}

impl Progress {
    fn new(time: f64, heading: f64, awa: f64, vmg: f64) -> Self {
        let upwind = wrap_360(heading + awa);
        Self {
            axis: if vmg >= 0.0 {
                upwind
            } else {
                wrap_360(upwind + 180.0)
            },
            reference: vmg.abs(),
            made: 0.0,
            last: time,
            started: time,
        }
    }

    fn step(&mut self, time: f64, heading: f64, speed: f64) {
        let dt = time - self.last;
        if dt.is_finite() && dt > 0.0 && speed.is_finite() {
            self.made += speed * (heading - self.axis).to_radians().cos() * dt.min(1.0);
        }
        if time.is_finite() {
            self.last = time;
        }
    }

    fn lost(&self) -> f64 {
        self.reference * (self.last - self.started) - self.made
    }
}

#[derive(Debug, Clone, Copy, PartialEq)]
struct Manoeuvre {
    to: Tack,
    order_started: f64,
    attempts: u32,
    attempt: Attempt,
    /// Whether the selector records its attempts: false for an order taken over from a helm
    /// whose parameters changed ([`Helm::take_over`]).
    recorded: bool,
    /// The attempt the last failure of this order cut, if any.
    cut: Option<Cut>,
}

#[derive(Debug, Clone, Copy, PartialEq)]
enum Phase {
    Off,
    Holding,
    Manoeuvring(Manoeuvre),
    OnTack(Tack),
}

/// What the PID was last asked to do, so that it is reset when its task changes.
#[derive(Debug, Clone, Copy, PartialEq)]
enum SteerSource {
    None,
    Heading,
    WindAngle,
    Open,
}

/// The helm: holds a heading, trims the sail, and changes tack by its procedures.
#[derive(Debug, Clone)]
pub struct Helm {
    pid: HeadingPid,
    sail: SailTable,
    window: CompletionWindow,
    rudder_limit: f64,
    procedures: Vec<Box<dyn TackProcedure>>,
    traits: Vec<Traits>,
    selector: Box<dyn SelectionStrategy>,
    stall: Option<StallWatcher>,
    phase: Phase,
    steer_source: SteerSource,
    vmg: Option<(f64, f64)>,
    /// The speed and its oscillation outside manoeuvres, told to the strategy at each order.
    sea: SeaState,
    /// The waves from the IMU's heave ([`Helm::feel_heave`]), told to the strategy with the
    /// speed at each order.
    waves: WaveMotion,
    /// The wave under the hull from the IMU's pitch and heave ([`Helm::feel_motion`]), told
    /// to the procedures at every step of an attempt.
    wave_phase: WavePhase,
    /// The time of the last step.
    time: f64,
    /// Events to report at the next step (an attempt abandoned by [`Helm::take_over`]).
    pending: HelmEvents,
}

/// Parameters a helm cannot be built from.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum HelmError {
    /// The strategy cannot be built over these procedures.
    #[error("strategy {0}")]
    Strategy(#[from] StrategyError),
    /// A procedure no build knows.
    #[error("unknown procedure {0:?}")]
    UnknownProcedure(&'static str),
    /// A branch's procedure list does not begin with the helm's ([`Helm::with_strategy_of`]).
    #[error("procedure list differs from the helm's at {0:?}")]
    ProcedureMismatch(&'static str),
}

impl Helm {
    /// A helm from its parameters, with the strategy they name, built by the one factory
    /// ([`Strategy::build`]).
    pub fn new(params: &HelmParams) -> Result<Self, HelmError> {
        Self::with_selector(params, params.selector.strategy.build(params)?)
    }

    /// A helm from its parameters and a selection strategy. The helm's procedures are
    /// [`HelmParams::helm_procedures`]; the strategy's positions refer to them. The stall
    /// watcher is the one the parameters' strategy asks for ([`StallWatcher::of`]).
    pub fn with_selector(
        params: &HelmParams,
        selector: Box<dyn SelectionStrategy>,
    ) -> Result<Self, HelmError> {
        let procedures = params
            .helm_procedures()
            .into_iter()
            .map(|id| {
                procedure::build(id.name(), &params.procedure)
                    .ok_or(HelmError::UnknownProcedure(id.name()))
            })
            .collect::<Result<Vec<_>, _>>()?;
        Ok(Self {
            pid: HeadingPid::new(params.pid, params.rudder_limit_deg),
            sail: params.sail.clone(),
            window: params.window,
            rudder_limit: params.rudder_limit_deg,
            procedures,
            traits: selector::procedure_traits(params),
            selector,
            stall: StallWatcher::of(params),
            phase: Phase::Off,
            steer_source: SteerSource::None,
            vmg: None,
            sea: SeaState::new(),
            waves: WaveMotion::new(),
            wave_phase: WavePhase::new(),
            time: 0.0,
            pending: HelmEvents::new(),
        })
    }

    /// Takes over from the helm this one replaces because the parameters changed. A change of
    /// tack under way is not restarted: its attempt is abandoned (an `attempt_abandoned` event,
    /// reason `reconfigured`, reported at the next step) and the boat finishes the manoeuvre
    /// under the new values with the same procedure when it is still in the list (the first
    /// otherwise), falling back in list order on a timeout; nothing of that order is recorded,
    /// so the selector never learns a time measured from the change instead of the start.
    /// Otherwise the helm goes on holding or on the new tack as the previous one was.
    pub fn take_over(&mut self, previous: &Helm) {
        self.time = previous.time;
        self.vmg = previous.vmg;
        self.sea = previous.sea;
        self.waves = previous.waves;
        self.wave_phase = previous.wave_phase;
        self.pending = previous.pending.clone();
        self.phase = match previous.phase {
            Phase::Manoeuvring(m) if !self.procedures.is_empty() => {
                let name = previous.procedures[m.attempt.procedure].name();
                self.pending.push(HelmEvent::AttemptAbandoned {
                    time: previous.time,
                    procedure: name,
                    index: m.attempt.procedure,
                    elapsed: previous.time - m.attempt.started,
                    reason: AbandonReason::Reconfigured,
                });
                let procedure = self
                    .procedures
                    .iter()
                    .position(|p| p.name() == name)
                    .unwrap_or(0);
                self.procedures[procedure].begin(m.to);
                Phase::Manoeuvring(Manoeuvre {
                    attempt: Attempt {
                        procedure,
                        ..m.attempt
                    },
                    recorded: false,
                    ..m
                })
            }
            Phase::Manoeuvring(_) => Phase::Holding,
            other => other,
        };
    }

    /// This helm with the selection strategy `params` names (and that strategy's stall
    /// watcher), everything else as it is: the heading controller, the procedures and their
    /// state, the phase. `params`' procedures must begin with this helm's, in the same order;
    /// any beyond them are added (so a fixed strategy may sail one the helm did not carry).
    /// The clairvoyant yardstick branches a sail so at each tack order.
    pub fn with_strategy_of(&self, params: &HelmParams) -> Result<Helm, HelmError> {
        let wanted = params.helm_procedures();
        let mut helm = self.clone();
        for (k, id) in wanted.iter().enumerate() {
            match self.procedures.get(k) {
                Some(p) if p.name() == id.name() => {}
                Some(_) => return Err(HelmError::ProcedureMismatch(id.name())),
                None => helm.procedures.push(
                    procedure::build(id.name(), &params.procedure)
                        .ok_or(HelmError::UnknownProcedure(id.name()))?,
                ),
            }
        }
        helm.selector = params.selector.strategy.build(params)?;
        helm.stall = StallWatcher::of(params);
        Ok(helm)
    }

    /// The selection strategy, for telemetry.
    pub fn selector(&self) -> &dyn SelectionStrategy {
        self.selector.as_ref()
    }

    /// The selection strategy, to reset or restore its statistics.
    pub fn selector_mut(&mut self) -> &mut dyn SelectionStrategy {
        self.selector.as_mut()
    }

    /// The names of the procedures in their configured order.
    pub fn procedure_names(&self) -> Vec<&'static str> {
        self.procedures.iter().map(|p| p.name()).collect()
    }

    /// The sail table in use.
    pub fn sail_table(&self) -> &SailTable {
        &self.sail
    }

    /// The completion window in use.
    pub fn completion_window(&self) -> CompletionWindow {
        self.window
    }

    /// The procedure of the attempt under way, if any.
    pub fn current_procedure(&self) -> Option<&'static str> {
        match self.phase {
            Phase::Manoeuvring(m) => Some(self.procedures[m.attempt.procedure].name()),
            _ => None,
        }
    }

    /// What the helm is doing.
    pub fn state(&self) -> HelmState {
        match self.phase {
            Phase::Off => HelmState::Off,
            Phase::Holding => HelmState::Holding,
            Phase::Manoeuvring(m) => HelmState::Manoeuvring { to: m.to },
            Phase::OnTack(t) => HelmState::OnTack { tack: t },
        }
    }

    /// One IMU sample of the heave (free vertical) acceleration, m/s2, at `time` (`None`: the
    /// IMU reports none); a sample not newer than the last is ignored, so the caller may pass
    /// the latest reading at every step. The waves it measures go with the conditions of the
    /// next order ([`sea::Conditions::wave_height`]), in any mode.
    pub fn feel_heave(&mut self, time: f64, heave: Option<f64>) {
        self.waves.update(time, heave);
    }

    /// One IMU sample of the boat's motion at `time`: its pitch, deg bow up, and heave (free
    /// vertical) acceleration, m/s2 (`None`: the IMU reports none). The heave goes to the
    /// wave height as [`Helm::feel_heave`]'s does; both go to the wave phase the procedures
    /// see ([`ManoeuvreState::wave`]). A sample not newer than the last is ignored.
    pub fn feel_motion(&mut self, time: f64, pitch: f64, heave: Option<f64>) {
        self.waves.update(time, heave);
        self.wave_phase.update(time, pitch, heave);
    }

    /// The wave under the hull at `now` from the pitch and heave ([`Helm::feel_motion`]).
    pub fn wave_reading(&self, now: f64) -> sea::WaveReading {
        self.wave_phase.reading(now)
    }

    /// The significant wave height the heave gives at `now`, m (NaN: unknown).
    pub fn wave_height(&self, now: f64) -> f64 {
        self.waves.wave_height(now)
    }

    /// One control step.
    pub fn step(&mut self, input: &HelmInput, rng: &mut dyn UnitRandom) -> HelmOutput {
        let mut events = std::mem::take(&mut self.pending);
        if input.time.is_finite() {
            self.time = input.time;
        }
        if input.mode == Mode::Manual {
            self.abandon(input.time, AbandonReason::Manual, &mut events);
            self.phase = Phase::Off;
            self.set_source(SteerSource::None);
            return HelmOutput {
                command: None,
                state: HelmState::Off,
                events,
            };
        }
        if self.phase == Phase::Off {
            // Back in Auto: start clean.
            self.phase = Phase::Holding;
            self.vmg = None;
            self.sea = SeaState::new();
        }
        if !matches!(self.phase, Phase::Manoeuvring(_)) {
            self.update_vmg(input);
            self.sea.update(input.time, input.speed);
        }

        let demand = match input.order {
            Order::Hold { heading } => {
                self.abandon(input.time, AbandonReason::NewOrder, &mut events);
                self.phase = Phase::Holding;
                SteerDemand {
                    steer: SteerTarget::Heading(heading),
                    sheet_offset: 0.0,
                }
            }
            Order::ChangeTack { to } => self.change_tack(input, to, rng, &mut events),
        };
        let command = self.command(input, demand);
        HelmOutput {
            command: Some(command),
            state: self.state(),
            events,
        }
    }

    fn change_tack(
        &mut self,
        input: &HelmInput,
        to: Tack,
        rng: &mut dyn UnitRandom,
        events: &mut HelmEvents,
    ) -> SteerDemand {
        match self.phase {
            Phase::Manoeuvring(m) if m.to == to => {}
            Phase::OnTack(t) if t == to => {}
            _ => {
                self.abandon(input.time, AbandonReason::NewOrder, events);
                if self.window.is_complete(input.apparent_wind_angle, to) {
                    // Already there: nothing to try, nothing to record.
                    self.phase = Phase::OnTack(to);
                } else {
                    self.selector
                        .observe(self.sea.conditions(self.waves.wave_height(input.time)));
                    let first = self.selector.begin_order(rng);
                    if let Some(w) = &mut self.stall {
                        w.begin_order();
                    }
                    let m = Manoeuvre {
                        to,
                        order_started: input.time,
                        attempts: 0,
                        attempt: Attempt {
                            procedure: first,
                            started: input.time,
                            progress: self.progress(input),
                            turn: TurnProgress::new(),
                        },
                        recorded: true,
                        cut: None,
                    };
                    self.phase = Phase::Manoeuvring(m);
                    self.start_attempt(input.time, first, events);
                }
            }
        }

        // The wave under the hull this step, read once for every state built below.
        let wave = self.wave_reading(input.time);
        if let Phase::Manoeuvring(mut m) = self.phase {
            let elapsed = input.time - m.attempt.started;
            m.attempt
                .progress
                .step(input.time, input.heading, input.speed);
            // Tacks are followed through the wind from the end of their lead time.
            let lead = self
                .traits
                .get(m.attempt.procedure)
                .copied()
                .unwrap_or(Traits::TACK);
            let side = stall::new_side_angle(&manoeuvre_state(input, elapsed, to, wave));
            if let Some(angle) = turn::progress_angle(lead.crossing, side)
                && elapsed >= lead.lead_time_s
            {
                m.attempt.turn.update(elapsed, angle);
            }
            self.phase = Phase::Manoeuvring(m);
            let state = manoeuvre_state(input, elapsed, to, wave);
            // An order taken over from a reconfigured helm is not watched: its attempts are
            // not the selector's.
            let stalled = m.recorded
                && match &mut self.stall {
                    Some(w) => w.stalled(m.attempt.procedure, &state),
                    None => false,
                };
            // A tack still turning towards the new side runs past the timeout, up to the
            // strategy's longest: a slow light-air tack is not cut.
            let timeout = if m.attempt.turn.turning(elapsed) {
                self.selector.timeout().max(self.selector.longest_timeout())
            } else {
                self.selector.timeout()
            };
            if self.window.is_complete(input.apparent_wind_angle, to) && elapsed <= timeout {
                if m.recorded {
                    let credit = self.credit(
                        m.cut,
                        elapsed,
                        m.attempt.progress.lost(),
                        m.attempt.progress.reference,
                    );
                    if credit.is_none() {
                        self.selector.record_distance_lost(
                            m.attempt.progress.lost(),
                            m.attempt.progress.reference,
                        );
                        self.selector.record_success(elapsed);
                    }
                    events.push(HelmEvent::AttemptSucceeded {
                        time: input.time,
                        procedure: self.procedures[m.attempt.procedure].name(),
                        index: m.attempt.procedure,
                        duration: elapsed,
                        credit,
                    });
                }
                events.push(HelmEvent::TackCompleted {
                    time: input.time,
                    to,
                    duration: input.time - m.order_started,
                    attempts: m.attempts,
                });
                self.phase = Phase::OnTack(to);
            } else if elapsed >= timeout || stalled {
                let name = self.procedures[m.attempt.procedure].name();
                let next = if m.recorded {
                    self.selector.record_distance_lost(
                        m.attempt.progress.lost(),
                        m.attempt.progress.reference,
                    );
                    let failure = if stalled {
                        Failure::Stalled { elapsed_s: elapsed }
                    } else {
                        Failure::TimedOut { elapsed_s: elapsed }
                    };
                    let (next, recorded) = self.selector.record_failure(failure);
                    events.push(HelmEvent::AttemptFailed {
                        time: input.time,
                        procedure: name,
                        index: m.attempt.procedure,
                        duration: elapsed,
                        recorded,
                        in_irons: stalled && elapsed < timeout,
                    });
                    next
                } else {
                    // An order taken over from a reconfigured helm: its attempts are not the
                    // selector's; the next in list order is tried.
                    events.push(HelmEvent::AttemptAbandoned {
                        time: input.time,
                        procedure: name,
                        index: m.attempt.procedure,
                        elapsed,
                        reason: AbandonReason::Reconfigured,
                    });
                    (m.attempt.procedure + 1) % self.procedures.len()
                };
                m.cut = m.recorded.then_some(Cut {
                    procedure: m.attempt.procedure,
                    elapsed,
                    lost: m.attempt.progress.lost(),
                    past_halfway: m.attempt.turn.past_halfway(),
                });
                m.attempt = Attempt {
                    procedure: next,
                    started: input.time,
                    progress: self.progress(input),
                    turn: TurnProgress::new(),
                };
                self.phase = Phase::Manoeuvring(m);
                self.start_attempt(input.time, next, events);
            }
        }

        match self.phase {
            Phase::Manoeuvring(m) => {
                let state = manoeuvre_state(input, input.time - m.attempt.started, to, wave);
                SteerDemand::from(self.procedures[m.attempt.procedure].step(&state))
            }
            // On the new tack, close hauled until the navigation gives a heading.
            _ => SteerDemand::from(Demand {
                steer: Steer::WindAngle(to.sign() * self.window.beating_angle_deg),
                sheet_offset: 0.0,
            }),
        }
    }

    /// Credit after a cut: a success within [`CREDIT_WINDOW_S`] of taking over from an
    /// attempt that was cut after its bow had come more than half way round (a tack through
    /// head to wind, a jibe past dead downwind: [`TurnProgress::past_halfway`]) is the cut
    /// attempt's, nearly done when it was cut: when the strategy takes it
    /// ([`SelectionStrategy::credit_cut`]) the pair is recorded as one success of the cut
    /// procedure, its time and distance lost the sums of both (against `reference`, the
    /// order's reference velocity made good, which both attempts share), and nothing for
    /// this one.
    fn credit(
        &mut self,
        cut: Option<Cut>,
        elapsed: f64,
        lost: f64,
        reference: f64,
    ) -> Option<Credit> {
        let c = cut.filter(|c| c.past_halfway && elapsed <= CREDIT_WINDOW_S)?;
        let duration = c.elapsed + elapsed;
        self.selector.record_distance_lost(c.lost + lost, reference);
        self.selector
            .credit_cut(c.procedure, duration)
            .then(|| Credit {
                procedure: self.procedures[c.procedure].name(),
                index: c.procedure,
                duration,
            })
    }

    /// Updates the reference velocity made good (outside manoeuvres).
    fn update_vmg(&mut self, input: &HelmInput) {
        let v = input.speed * input.apparent_wind_angle.to_radians().cos();
        if !(v.is_finite() && input.time.is_finite()) {
            return;
        }
        self.vmg = Some(match self.vmg {
            Some((old, last)) => {
                let dt = (input.time - last).clamp(0.0, VMG_TIME_CONSTANT_S);
                let a = dt / VMG_TIME_CONSTANT_S;
                (old + a * (v - old), input.time)
            }
            None => (v, input.time),
        });
    }

    fn progress(&self, input: &HelmInput) -> Progress {
        Progress::new(
            input.time,
            input.heading,
            input.apparent_wind_angle,
            self.vmg.map(|(v, _)| v).unwrap_or(0.0),
        )
    }

    fn start_attempt(&mut self, time: f64, procedure: usize, events: &mut HelmEvents) {
        let Phase::Manoeuvring(mut m) = self.phase else {
            return;
        };
        m.attempts += 1;
        self.phase = Phase::Manoeuvring(m);
        self.procedures[procedure].begin(m.to);
        if let Some(w) = &mut self.stall {
            w.begin_attempt();
        }
        self.set_source(SteerSource::None);
        events.push(HelmEvent::AttemptStarted {
            time,
            procedure: self.procedures[procedure].name(),
            index: procedure,
            to: m.to,
            attempt: m.attempts,
        });
    }

    fn abandon(&mut self, time: f64, reason: AbandonReason, events: &mut HelmEvents) {
        if let Phase::Manoeuvring(m) = self.phase {
            if m.recorded {
                self.selector.abandon();
            }
            events.push(HelmEvent::AttemptAbandoned {
                time,
                procedure: self.procedures[m.attempt.procedure].name(),
                index: m.attempt.procedure,
                elapsed: time - m.attempt.started,
                reason,
            });
            self.phase = Phase::Holding;
        }
    }

    fn set_source(&mut self, source: SteerSource) {
        if self.steer_source != source {
            self.pid.reset();
            self.steer_source = source;
        }
    }

    fn command(&mut self, input: &HelmInput, demand: SteerDemand) -> HelmCommand {
        let rudder = match demand.steer {
            SteerTarget::Heading(goal) => {
                self.set_source(SteerSource::Heading);
                self.pid.update(input.time, goal, input.heading)
            }
            SteerTarget::WindAngle(angle) => {
                self.set_source(SteerSource::WindAngle);
                // The wind comes from heading + apparent angle; hold `angle` from it.
                let goal = wrap_360(input.heading + input.apparent_wind_angle - angle);
                self.pid.update(input.time, goal, input.heading)
            }
            SteerTarget::Rudder(fraction) => {
                self.set_source(SteerSource::Open);
                fraction.clamp(-1.0, 1.0) * self.rudder_limit
            }
            SteerTarget::RudderDeg(deg) => {
                self.set_source(SteerSource::Open);
                deg
            }
        };
        let rudder = if rudder.is_finite() {
            rudder.clamp(-self.rudder_limit, self.rudder_limit)
        } else {
            0.0
        };
        HelmCommand {
            rudder_deg: rudder,
            sheet: self
                .sail
                .sheet(input.apparent_wind_angle, demand.sheet_offset),
        }
    }
}

/// A steering demand resolved to what the helm controls.
#[derive(Debug, Clone, Copy, PartialEq)]
enum SteerTarget {
    Heading(f64),
    WindAngle(f64),
    Rudder(f64),
    RudderDeg(f64),
}

/// What the procedure and the strategy see of this step of an attempt `elapsed` s old.
fn manoeuvre_state(
    input: &HelmInput,
    elapsed: f64,
    to: Tack,
    wave: sea::WaveReading,
) -> ManoeuvreState {
    ManoeuvreState {
        heading: input.heading,
        apparent_wind_angle: input.apparent_wind_angle,
        speed: input.speed,
        elapsed,
        to,
        wave,
    }
}

#[derive(Debug, Clone, Copy, PartialEq)]
struct SteerDemand {
    steer: SteerTarget,
    sheet_offset: f64,
}

impl From<Demand> for SteerDemand {
    fn from(d: Demand) -> Self {
        Self {
            steer: match d.steer {
                Steer::Rudder(f) => SteerTarget::Rudder(f),
                Steer::RudderDeg(d) => SteerTarget::RudderDeg(d),
                Steer::WindAngle(a) => SteerTarget::WindAngle(a),
            },
            sheet_offset: d.sheet_offset,
        }
    }
}
