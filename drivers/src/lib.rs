//! Windward's boat interface and its backends.
//!
//! - [`boat`]: the data the autopilot reads ([`Readings`]) and commands ([`Commands`]), and the
//!   [`Boat`] trait every backend implements;
//! - [`sim`]: the simulated Black Python (IOM class), its weather, sea, sensors and scripted
//!   faults, read from scenario files;
//! - [`hw`]: the real boat's drivers (GPS, IMU, wind vane, battery, servos, RC multiplexer)
//!   and, with the `rpi` feature, the Raspberry Pi backend.
//!
//! Conventions are those of the `sailing` crate: degrees, compass headings (0 north,
//! clockwise), wind directions where the wind comes from, apparent wind angles signed positive
//! over starboard, rudder positive turning the bow to starboard; local x east, y north, metres,
//! in `sailing::geo`'s frame (the one the navigation uses, with the same Earth radius).

pub mod boat;
pub mod hw;
pub mod sim;

pub use boat::{
    BatteryReading, Boat, Commands, Controller, FixQuality, GpsFix, ImuReading, ObstacleSighting,
    Readings, VaneReading,
};
pub use sim::{Scenario, ScenarioError, SimObstacle, SimStart, Simulator, TruthState};
