//! The autopilot's one control step: sensor health, planning wind, navigation and helm tied
//! together, from the boat's readings to its servo commands.
//!
//! [`Autopilot::step`] is deterministic and sans-IO: the readings carry the time, and the only
//! randomness (the selector's exploration) comes from a generator seeded at construction.

pub mod health;

use crate::helm::{Helm, HelmInput, HelmParams, HelmState, Mode};
use crate::navigation::events::Obstacle;
use crate::navigation::geo::{LatLon, LocalFrame, Point};
use crate::navigation::mission::Mission;
use crate::navigation::runner::{NavInput, NavOutput, Navigator};
use crate::navigation::steering::NavConfig;
use crate::navigation::wind_estimate::{
    WindEstimate, WindEstimator, WindEstimatorConfig, WindSample,
};
use drivers::boat::{Commands, Controller, Readings};
use health::{FaultEvent, HeadingSource, HealthLimits, SensorHealth};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use sailing::{Velocity, wrap_180};

/// Sightings older than this are ignored, s.
const OBSTACLE_MAX_AGE_S: f64 = 1.0;

/// Sheet used when the autopilot cannot tell the wind's angle: eased, so the boat slows.
const SAFE_SHEET: f64 = 0.8;

/// Why the autopilot is steering a fallback instead of helming normally.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Degraded {
    /// No usable heading: the rudder is centred.
    NoHeading,
    /// Neither the vane nor a wind estimate: the rudder holds the heading, the sheet is eased.
    NoWindAngle,
}

/// Everything one step produced.
#[derive(Debug, Clone)]
pub struct PilotOutput {
    /// Servo commands; `None` while a human steers.
    pub commands: Option<Commands>,
    /// Who steers.
    pub mode: Mode,
    /// The helm's state after this step.
    pub helm_state: HelmState,
    /// The helm's events of this step.
    pub helm_events: crate::helm::HelmEvents,
    /// The navigation's output (order, task, events).
    pub nav: NavOutput,
    /// Sensor faults raised or cleared at this step.
    pub faults: Vec<FaultEvent>,
    /// Where the heading came from, if any.
    pub heading: Option<(f64, HeadingSource)>,
    /// The apparent wind angle the helm used, if any (from the vane, or from the estimate).
    pub apparent_wind_angle: Option<f64>,
    /// The planning wind.
    pub wind: Option<WindEstimate>,
    /// Set when a fallback steers instead of the helm.
    pub degraded: Option<Degraded>,
    /// The boat's position in the mission's frame, when the GPS is usable.
    pub position: Option<Point>,
}

/// Everything the autopilot core is built from: plain values, whoever read them (the boat
/// configuration is read at the edge, `crate::config`).
#[derive(Debug, Clone, PartialEq)]
pub struct PilotParams {
    /// The helm's, with the selection strategy.
    pub helm: HelmParams,
    /// The navigation's.
    pub nav: NavConfig,
}

impl PilotParams {
    /// The same with another selection strategy (a `--strategy` flag).
    pub fn with_strategy(mut self, strategy: crate::helm::Strategy) -> Self {
        self.helm.selector.strategy = strategy;
        self
    }
}

/// The autopilot core (`Clone`: the clairvoyant yardstick forks a sail at each order).
#[derive(Debug, Clone)]
pub struct Autopilot {
    helm: Helm,
    navigator: Navigator,
    frame: LocalFrame,
    wind: WindEstimator,
    health: SensorHealth,
    rng: ChaCha8Rng,
    helm_state: HelmState,
    last_heading: Option<f64>,
    last_hold: f64,
    safe_pid: crate::helm::pid::HeadingPid,
    /// The navigation's last output, held while it may not advance (disarmed).
    last_nav: Option<NavOutput>,
}

impl Autopilot {
    /// An autopilot sailing `mission` with these parameters (the mission's `[tack]` overrides
    /// already applied), the selection strategy they name, and the generator seeded from
    /// `seed`.
    pub fn new(params: &PilotParams, mission: &Mission, seed: u64) -> Result<Self, String> {
        let helm = Helm::new(&params.helm).map_err(|e| e.to_string())?;
        let navigator = Navigator::new(mission, params.nav).map_err(|e| e.to_string())?;
        Ok(Self {
            helm,
            frame: mission.frame(),
            navigator,
            wind: WindEstimator::new(WindEstimatorConfig::default()),
            health: SensorHealth::new(HealthLimits::default()),
            // A stream of its own, so that the boat's randomness and the autopilot's never mix.
            rng: ChaCha8Rng::seed_from_u64(seed ^ 0x5749_4e44_5741_5244),
            helm_state: HelmState::Off,
            last_heading: None,
            last_hold: 0.0,
            safe_pid: crate::helm::pid::HeadingPid::new(
                params.helm.pid,
                params.helm.rudder_limit_deg,
            ),
            last_nav: None,
        })
    }

    /// Takes changed parameters (a parameter set from the ground station): a new helm with a
    /// fresh selector of the strategy they name (the caller restores what it had learned) and
    /// the navigation's new settings, while the task under way, the planning wind, the sensor
    /// health and the random stream go on. Refused without a change when they do not build.
    pub fn reconfigure(&mut self, params: &PilotParams, mission: &Mission) -> Result<(), String> {
        let mut helm = Helm::new(&params.helm).map_err(|e| e.to_string())?;
        helm.take_over(&self.helm);
        self.navigator
            .reconfigure(mission, params.nav)
            .map_err(|e| e.to_string())?;
        self.helm = helm;
        self.safe_pid =
            crate::helm::pid::HeadingPid::new(params.helm.pid, params.helm.rudder_limit_deg);
        Ok(())
    }

    /// Sails another mission from now on (one uploaded by a ground station): a new helm
    /// built from `params` takes over from the old one (the caller restores what it had
    /// learned) and a new navigation in the mission's own frame starts at its first task;
    /// the planning wind, the sensor health and the random stream go on. Refused without a
    /// change when the mission or the parameters do not build.
    pub fn replace_mission(
        &mut self,
        params: &PilotParams,
        mission: &Mission,
    ) -> Result<(), String> {
        let mut helm = Helm::new(&params.helm).map_err(|e| e.to_string())?;
        let navigator = Navigator::new(mission, params.nav).map_err(|e| e.to_string())?;
        helm.take_over(&self.helm);
        self.helm = helm;
        self.navigator = navigator;
        self.frame = mission.frame();
        self.safe_pid =
            crate::helm::pid::HeadingPid::new(params.helm.pid, params.helm.rudder_limit_deg);
        Ok(())
    }

    /// The helm, for its selector's statistics.
    pub fn helm(&self) -> &Helm {
        &self.helm
    }

    /// The helm, to reset or restore its statistics.
    pub fn helm_mut(&mut self) -> &mut Helm {
        &mut self.helm
    }

    /// The navigation, to jump to a task or restart the mission.
    pub fn navigator_mut(&mut self) -> &mut Navigator {
        &mut self.navigator
    }

    /// The navigation.
    pub fn navigator(&self) -> &Navigator {
        &self.navigator
    }

    /// The sensor health check, for what telemetry reports of it.
    pub fn health(&self) -> &SensorHealth {
        &self.health
    }

    /// The mission's local frame.
    pub fn frame(&self) -> LocalFrame {
        self.frame
    }

    /// One control step.
    pub fn step(&mut self, r: &Readings) -> PilotOutput {
        self.step_in(r, true)
    }

    /// One control step in which the helm may steer only if `helm_allowed` (and the RC
    /// multiplexer gives the autopilot the servos). With `helm_allowed` false the navigation
    /// and the sensor health go on, and the helm commands and records nothing: the ground
    /// station's Manual and Hold.
    pub fn step_in(&mut self, r: &Readings, helm_allowed: bool) -> PilotOutput {
        self.step_with(r, helm_allowed, true)
    }

    /// [`step_in`](Self::step_in), the navigation advancing only if `navigate`: with it false
    /// (the boat disarmed) the navigation's last output is held, without its events, so no
    /// task advances, no mark is reached and no timer counts (its very first step, which
    /// starts the first task, runs all the same). The sensor health and the planning wind go
    /// on.
    pub fn step_with(&mut self, r: &Readings, helm_allowed: bool, navigate: bool) -> PilotOutput {
        let mut faults = Vec::new();
        let usable = self.health.update(r, self.last_heading, &mut faults);
        let mode = match r.control {
            Controller::Autopilot if helm_allowed => Mode::Auto,
            _ => Mode::Manual,
        };
        let gps = r.gps.as_ref().filter(|_| usable.gps);
        let position = gps.map(|f| self.frame.to_local(LatLon::new(f.lat, f.lon)));
        let velocity = gps.and_then(|f| {
            f.course_over_ground
                .map(|c| Velocity::from_course(c, f.speed_over_ground))
        });
        let speed = gps.map(|f| f.speed_over_ground).unwrap_or(0.0);

        let heading = usable.heading;
        if let Some((h, source)) = heading
            && source != HeadingSource::Stale
        {
            self.last_heading = Some(h);
        }
        // The planning wind learns only from trustworthy readings.
        let wind = if let (Some((h, HeadingSource::Imu | HeadingSource::GpsCourse)), Some(awa)) =
            (heading, usable.apparent_wind_angle)
        {
            self.wind.update(WindSample {
                time_s: r.time,
                apparent_angle_deg: awa,
                apparent_speed: r.vane.as_ref().and_then(|v| v.apparent_wind_speed),
                heading_deg: h,
                velocity,
            })
        } else {
            self.wind.estimate()
        };
        let awa = usable.apparent_wind_angle.or_else(|| {
            let (h, _) = heading?;
            Some(wrap_180(wind?.direction - h))
        });

        let obstacles = r
            .obstacles
            .iter()
            .filter(|o| r.time - o.time <= OBSTACLE_MAX_AGE_S)
            .map(|o| Obstacle {
                bearing_deg: o.bearing,
                range_m: o.range,
            })
            .collect();
        let nav = match (&self.last_nav, navigate) {
            (Some(last), false) => NavOutput {
                events: Vec::new(),
                ..last.clone()
            },
            _ => self.navigator.step(&NavInput {
                time_s: r.time,
                position,
                heading_deg: heading.map(|(h, _)| h).unwrap_or(0.0),
                velocity,
                wind_direction: wind.map(|w| w.direction),
                obstacles,
                helm: self.helm_state,
            }),
        };
        self.last_nav = Some(nav.clone());
        if let crate::helm::Order::Hold { heading } = nav.order {
            self.last_hold = heading;
        }

        let degraded = match (heading, awa) {
            (None | Some((_, HeadingSource::Stale)), _) => Some(Degraded::NoHeading),
            (_, None) => Some(Degraded::NoWindAngle),
            _ => None,
        };
        // The helm runs only on trustworthy inputs; otherwise it is treated as not in control,
        // so a sensor fault never records a tack attempt.
        let helm_mode = if degraded.is_some() {
            Mode::Manual
        } else {
            mode
        };
        if let Some(m) = &r.imu {
            self.helm.feel_motion(m.time, m.pitch, m.heave_acceleration);
        }
        let helm_out = self.helm.step(
            &HelmInput {
                time: r.time,
                heading: heading.map(|(h, _)| h).unwrap_or(0.0),
                apparent_wind_angle: awa.unwrap_or(0.0),
                speed,
                mode: helm_mode,
                order: nav.order,
            },
            &mut self.rng,
        );
        self.helm_state = helm_out.state;

        let commands = match (mode, degraded) {
            (Mode::Manual, _) => None,
            (Mode::Auto, None) => helm_out.command.map(|c| Commands {
                rudder_deg: c.rudder_deg,
                sheet: c.sheet,
            }),
            (Mode::Auto, Some(Degraded::NoHeading)) => Some(Commands {
                rudder_deg: 0.0,
                sheet: awa
                    .map(|a| self.helm.sail_table().sheet(a, 0.0))
                    .unwrap_or(SAFE_SHEET),
            }),
            (Mode::Auto, Some(Degraded::NoWindAngle)) => {
                let h = heading.map(|(h, _)| h).unwrap_or(0.0);
                Some(Commands {
                    rudder_deg: self.safe_pid.update(r.time, self.last_hold, h),
                    sheet: SAFE_SHEET,
                })
            }
        };
        if degraded != Some(Degraded::NoWindAngle) {
            self.safe_pid.reset();
        }

        PilotOutput {
            commands,
            mode,
            helm_state: helm_out.state,
            helm_events: helm_out.events,
            nav,
            faults,
            heading,
            apparent_wind_angle: awa,
            wind,
            degraded,
            position,
        }
    }
}
