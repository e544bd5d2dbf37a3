//! A simple kinematic boat for testing the helm without the simulator: it turns at a rate
//! proportional to the rudder and moves at a fixed speed, in a steady true wind; and the
//! vessel on the simulated boat of a shipped scenario.

#![allow(dead_code)]

use std::path::Path;

use autopilot::helm::{Helm, HelmInput, HelmOutput, Mode, Order, UnitRandom};
use autopilot::runtime::{SimBackend, sim_vessel};
use autopilot::vessel::Vessel;
use sailing::{TrueWind, Velocity, wrap_360};

/// Degrees per second of turn per degree of rudder.
pub const TURN_GAIN: f64 = 0.5;

/// The kinematic boat.
pub struct KinematicBoat {
    pub heading: f64,
    pub speed: f64,
    pub wind: TrueWind,
    pub time: f64,
    pub dt: f64,
}

impl KinematicBoat {
    pub fn new(heading: f64) -> Self {
        Self {
            heading,
            speed: 0.7,
            wind: TrueWind {
                direction: 0.0,
                speed: 3.0,
            },
            time: 0.0,
            dt: 0.1,
        }
    }

    pub fn apparent_wind_angle(&self) -> f64 {
        self.wind
            .to_apparent(
                self.heading,
                Velocity::from_course(self.heading, self.speed),
            )
            .angle
    }

    pub fn input(&self, mode: Mode, order: Order) -> HelmInput {
        HelmInput {
            time: self.time,
            heading: self.heading,
            apparent_wind_angle: self.apparent_wind_angle(),
            speed: self.speed,
            mode,
            order,
        }
    }

    /// One helm step, then the boat moves by the rudder commanded.
    pub fn step(
        &mut self,
        helm: &mut Helm,
        mode: Mode,
        order: Order,
        rng: &mut dyn UnitRandom,
    ) -> HelmOutput {
        let out = helm.step(&self.input(mode, order), rng);
        if let Some(c) = out.command {
            self.heading = wrap_360(self.heading + TURN_GAIN * c.rudder_deg * self.dt);
        }
        self.time += self.dt;
        out
    }
}

/// The vessel sailing the paper's trial with the default boat (`assets/boat.toml`, its own
/// strategy) on the simulated boat of the shipped `scenario` (a file of `assets/scenarios`),
/// seed 1.
pub fn shipped_vessel(scenario: &str) -> (Vessel, SimBackend) {
    let assets = Path::new(env!("CARGO_MANIFEST_DIR")).join("../assets");
    sim_vessel(
        &assets.join("scenarios").join(scenario),
        &assets.join("missions/paper-trial.toml"),
        &assets.join("boat.toml"),
        1,
        "config",
    )
    .expect("the shipped files")
}

/// Day `day` of the generated family `family_name` for `day_seed`, the paper's mission, the
/// default boat configuration (what `autopilot sim --day F-S-k` sails).
pub fn generated_day(family_name: &str, day_seed: u64, day: u64) -> autopilot::sim::Setup {
    let scenario = drivers::sim::family::family(family_name)
        .expect("family")
        .day(day_seed, day);
    autopilot::sim::Setup::with_scenario(
        scenario,
        Path::new(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../assets/missions/paper-trial.toml"
        )),
        autopilot::config::BoatConfig::default(),
    )
    .expect("setup")
}
