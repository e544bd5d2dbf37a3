//! The simulated boat: the Black Python's dynamics ([`hull`]) in a scripted weather
//! ([`weather`], [`waves`]), seen through noisy sensors ([`sensors`]) that scripted faults
//! ([`faults`]) can silence or corrupt, all read from a [`Scenario`].
//!
//! The physics runs at a fixed step of [`PHYSICS_STEP`] (semi-implicit Euler); [`Simulator::advance`]
//! takes any duration (typically the control period, 0.1 s) and runs whole steps, carrying a
//! remainder over. A run is deterministic: the same scenario, start, obstacles and seed give a
//! bit-identical run (one ChaCha8 stream per subsystem, derived from the seed; no clock, no
//! threads, no hash maps).
//!
//! [`devices`] emulates the GPS and IMU in their own protocols, for hardware-in-the-loop runs
//! on the real serial drivers.

pub mod battery;
pub mod devices;
pub mod family;
pub mod faults;
pub mod foil;
pub mod hull;
pub mod human;
pub mod memo;
pub mod noise;
pub mod scenario;
pub mod sensors;
pub mod servo;
pub mod waves;
pub mod weather;

pub use scenario::{Scenario, ScenarioError};
pub use sensors::SimObstacle;

use crate::boat::{Boat, Commands, Controller, RUDDER_LIMIT_DEG, Readings};
use battery::Battery;
use faults::{FaultSchedule, HumanSchedule};
use hull::{BLACK_PYTHON, Controls, FlowReport, HullParams, HullState, StepTrig};
use human::HumanHelm;
use sailing::geo::{LatLon, LocalFrame};
use sailing::{ApparentWind, TrueWind, Velocity, wrap_360};
use sensors::Sensors;
use servo::Servo;
use waves::Waves;
use weather::Weather;

/// The physics step, s.
pub const PHYSICS_STEP: f64 = 0.02;

/// Where and how the boat starts.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct SimStart {
    /// Latitude of the local frame's origin, degrees north.
    pub origin_lat: f64,
    /// Longitude of the local frame's origin, degrees east.
    pub origin_lon: f64,
    /// Start position, m east of the origin.
    pub x: f64,
    /// Start position, m north of the origin.
    pub y: f64,
    /// Start heading, compass degrees.
    pub heading: f64,
    /// Start speed along the heading, m/s.
    pub speed: f64,
}

impl Default for SimStart {
    /// At the origin (Southampton's Eastleigh lakes), heading north, still.
    fn default() -> Self {
        Self {
            origin_lat: 50.9575,
            origin_lon: -1.3647,
            x: 0.0,
            y: 0.0,
            heading: 0.0,
            speed: 0.0,
        }
    }
}

/// The ground truth of the simulation, for tests and evaluation (never for the autopilot).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct TruthState {
    /// Simulated time, s.
    pub time: f64,
    /// Position, m east of the origin.
    pub x: f64,
    /// Position, m north of the origin.
    pub y: f64,
    /// Heading, compass degrees `[0, 360)`.
    pub heading: f64,
    /// Speed along the bow, m/s (there is no current: through the water and over ground alike,
    /// but for the waves' zero-mean orbital motion).
    pub speed_through_water: f64,
    /// Sideways speed to starboard (leeway), m/s.
    pub sway: f64,
    /// Velocity over ground.
    pub velocity_over_ground: Velocity,
    /// Yaw rate, deg/s, positive to starboard.
    pub yaw_rate: f64,
    /// Heel, deg, positive with the starboard side down.
    pub heel: f64,
    /// The true wind at the boat.
    pub true_wind: TrueWind,
    /// The apparent wind at the masthead.
    pub apparent_wind: ApparentWind,
    /// Rudder angle the servo holds, deg.
    pub rudder: f64,
    /// Sheet the winch holds, 0 in .. 1 out.
    pub sheet: f64,
    /// Sail angle of attack, deg (0 when luffing).
    pub sail_angle_of_attack: f64,
    /// Flow speed at the rudder, m/s.
    pub rudder_inflow: f64,
    /// Rudder angle of attack, deg.
    pub rudder_angle_of_attack: f64,
    /// Significant wave height now, m.
    pub wave_height: f64,
    /// Who controls the servos.
    pub controller: Controller,
}

/// The simulated boat.
#[derive(Debug, Clone)]
pub struct Simulator {
    params: HullParams,
    sail_area: f64,
    state: HullState,
    rudder: Servo,
    sheet: Servo,
    commands: Commands,
    weather: Weather,
    waves: Waves,
    sensors: Sensors,
    battery: Battery,
    faults: FaultSchedule,
    humans: HumanSchedule,
    human: Option<HumanHelm>,
    obstacles: Vec<SimObstacle>,
    steps: u64,
    pending: f64,
    flow: FlowReport,
    wind: TrueWind,
    /// The heading's sine and cosine, of the state after the last step (the next step and
    /// the truth ask for them).
    heading_trig: memo::SinCos,
    /// The rudder angle's (in radians).
    rudder_trig: memo::SinCos,
    /// The air's velocity of the wind now.
    air: memo::AirVelocity,
}

impl Simulator {
    /// A simulator of `scenario` from `start`, with `obstacles` on the water, for `seed`.
    ///
    /// The scenario is assumed valid ([`Scenario::load`] validates); the sensors take their
    /// first samples at time 0.
    pub fn new(
        scenario: &Scenario,
        start: SimStart,
        obstacles: Vec<SimObstacle>,
        seed: u64,
    ) -> Self {
        let b = &scenario.boat;
        let weather = Weather::new(&scenario.weather, seed);
        let waves = Waves::new(
            &scenario.weather.waves,
            &scenario.weather.keyframes,
            scenario.weather.wind.direction,
            seed,
        );
        let heading = wrap_360(start.heading).to_radians();
        let commands = Commands::default();
        let params = BLACK_PYTHON;
        let mut waves = waves;
        waves.cache_depths(&[params.hull_depth, params.keel_depth, params.rudder_depth]);
        let mut sim = Self {
            params,
            sail_area: b.sail_area,
            state: HullState {
                x: start.x,
                y: start.y,
                heading,
                u: start.speed,
                ..HullState::default()
            },
            rudder: Servo::new(0.0, b.rudder_rate, -RUDDER_LIMIT_DEG, RUDDER_LIMIT_DEG),
            sheet: Servo::new(commands.sheet, 1.0 / b.sheet_travel_time, 0.0, 1.0),
            commands,
            wind: weather.current(),
            weather,
            waves,
            sensors: Sensors::new(
                &scenario.sensors,
                LocalFrame::new(LatLon::new(start.origin_lat, start.origin_lon)),
                seed,
            ),
            battery: Battery::new(b),
            faults: FaultSchedule::new(&scenario.faults),
            humans: HumanSchedule::new(&scenario.human_control),
            human: None,
            obstacles,
            steps: 0,
            pending: 0.0,
            flow: FlowReport::default(),
            heading_trig: memo::SinCos::default(),
            rudder_trig: memo::SinCos::default(),
            air: memo::AirVelocity::default(),
        };
        sim.flow = sim.evaluate_flow();
        sim.sample_sensors();
        sim
    }

    /// Simulated time, s.
    pub fn time(&self) -> f64 {
        self.steps as f64 * PHYSICS_STEP
    }

    /// Runs the physics for `dt` seconds (whole steps; a remainder is carried to the next call).
    pub fn advance(&mut self, dt: f64) {
        if !(dt.is_finite() && dt > 0.0) {
            return;
        }
        self.pending += dt;
        while self.pending >= PHYSICS_STEP * (1.0 - 1e-9) {
            self.pending -= PHYSICS_STEP;
            self.step();
        }
    }

    /// The obstacles on the water.
    pub fn obstacles(&self) -> &[SimObstacle] {
        &self.obstacles
    }

    /// The ground truth now.
    pub fn truth(&self) -> TruthState {
        let s = &self.state;
        let (sin_h, cos_h) = self.heading_trig.peek(s.heading);
        let t = self.time();
        TruthState {
            time: t,
            x: s.x,
            y: s.y,
            heading: wrap_360(s.heading.to_degrees()),
            speed_through_water: s.u,
            sway: s.v,
            velocity_over_ground: Velocity {
                east: s.u * sin_h + s.v * cos_h,
                north: s.u * cos_h - s.v * sin_h,
            },
            yaw_rate: s.r.to_degrees(),
            heel: s.heel.to_degrees(),
            true_wind: self.wind,
            apparent_wind: ApparentWind {
                angle: sailing::wrap_180(self.flow.apparent_wind_angle),
                speed: self.flow.apparent_wind_speed,
            },
            rudder: self.rudder.position,
            sheet: self.sheet.position,
            sail_angle_of_attack: self.flow.sail_angle_of_attack,
            rudder_inflow: self.flow.rudder_inflow,
            rudder_angle_of_attack: self.flow.rudder_angle_of_attack,
            wave_height: self.waves.height(),
            controller: self.controller(),
        }
    }

    fn controller(&self) -> Controller {
        if self.humans.human_at(self.time()) {
            Controller::Human
        } else {
            Controller::Autopilot
        }
    }

    /// One physics step.
    fn step(&mut self) {
        let dt = PHYSICS_STEP;
        let t = self.time();
        // Who drives the servos: the autopilot, or a human holding the transmitter.
        if self.humans.human_at(t) {
            let truth = self.truth();
            let helm = self
                .human
                .get_or_insert_with(|| HumanHelm::take_over(truth.heading));
            let c = helm.steer(&truth);
            self.rudder.set_target(c.rudder_deg);
            self.sheet.set_target(c.sheet);
        } else {
            self.human = None;
            self.rudder.set_target(self.commands.rudder_deg);
            self.sheet.set_target(self.commands.sheet);
        }
        let rudder_before = self.rudder.position;
        let sheet_before = self.sheet.position;
        let controls = Controls {
            rudder_deg: self.rudder.advance(dt),
            sheet: self.sheet.advance(dt),
        };
        self.wind = self.weather.update(t);
        self.waves.advance(t, dt);
        let air = self.air.of(&self.wind);
        let before = self.state;
        let trig = StepTrig {
            heading: self.heading_trig.sin_cos(self.state.heading),
            rudder: self.rudder_trig.sin_cos(controls.rudder_deg.to_radians()),
        };
        let flow = self.params.step_with(
            &mut self.state,
            controls,
            trig,
            self.sail_area,
            (air.east, air.north),
            &self.waves,
            dt,
        );
        if self.state_is_finite() {
            self.flow = flow;
        } else {
            // Never expected (the strong-wind test guards it); a step that went non-finite
            // made the position and heading NaN too: keep where the boat was, stopped, and the
            // last flow, rather than feed NaN to the autopilot.
            self.state = HullState {
                u: 0.0,
                v: 0.0,
                r: 0.0,
                heel: 0.0,
                ..before
            };
        }
        let servo_motion = (
            (self.rudder.position - rudder_before).abs() / dt,
            (self.sheet.position - sheet_before).abs() / dt,
        );
        self.battery.drain(servo_motion, dt);
        self.steps += 1;
        // The new heading's sine and cosine: the truth and the next step ask for them.
        self.heading_trig.sin_cos(self.state.heading);
        self.sample_sensors();
    }

    fn state_is_finite(&self) -> bool {
        let s = &self.state;
        [s.x, s.y, s.heading, s.u, s.v, s.r, s.heel]
            .iter()
            .all(|v| v.is_finite())
    }

    /// The flow at the current state without moving (for the initial truth).
    fn evaluate_flow(&self) -> FlowReport {
        let mut probe = self.state;
        let air = self.wind.air_velocity();
        let controls = Controls {
            rudder_deg: self.rudder.position,
            sheet: self.sheet.position,
        };
        let trig = StepTrig {
            heading: self.heading_trig.peek(probe.heading),
            rudder: self.rudder_trig.peek(controls.rudder_deg.to_radians()),
        };
        self.params.step_with(
            &mut probe,
            controls,
            trig,
            self.sail_area,
            (air.east, air.north),
            &self.waves,
            0.0,
        )
    }

    fn sample_sensors(&mut self) {
        if !self.sensors.any_due(self.time()) {
            return;
        }
        let truth = self.truth();
        let battery = (self.battery.voltage(), self.battery.current());
        self.sensors
            .sample(&truth, battery, &self.obstacles, &self.faults, &self.waves);
    }
}

impl Boat for Simulator {
    fn readings(&mut self) -> Readings {
        Readings {
            time: self.time(),
            gps: self.sensors.gps,
            imu: self.sensors.imu(),
            vane: self.sensors.vane,
            battery: self.sensors.battery,
            control: self.controller(),
            rc_selector_us: None,
            obstacles: self.sensors.obstacles.clone(),
        }
    }

    /// Takes the command (clamped); it reaches the servos unless a human is in control.
    fn command(&mut self, commands: Commands) {
        self.commands = commands.clamped();
    }
}
