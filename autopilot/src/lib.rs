//! Windward's autopilot core.
//!
//! Everything here is sans-IO: navigation, helming, the tack selector and the modes are plain
//! functions of their inputs, the time and a random generator passed in. The runtimes (the batch
//! simulator, the real-time runtime on the boat) wrap this core.
//!
//! The core is [`helm`], [`navigation`] and [`pilot`]; it takes plain parameters
//! ([`helm::HelmParams`], [`pilot::PilotParams`]) and names nothing of the edge: [`config`]
//! reads the boat's TOML into them, and [`sim`], [`eval`], [`runtime`], [`vessel`] and [`cli`]
//! drive it. `tests/core_dependencies.rs` fails when the core imports the edge.

pub use sailing::{angle, tack, wind};

pub mod cli;
pub mod config;
pub mod eval;
pub mod helm;
pub mod limits;
pub mod modes;
pub mod navigation;
pub mod params;
pub mod persist;
pub mod pilot;
pub mod runtime;
pub mod sim;
pub mod stats;
pub mod vessel;
