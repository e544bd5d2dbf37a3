//! The boat–ground contract, declared once and imported by every crate that speaks it: the
//! boat (`autopilot`), the link (`link`) and the console (`app`).
//!
//! Each module owns one piece of the contract; nothing here does I/O beyond parsing what it is
//! handed, and nothing here knows the autopilot's core.

/// The mission file schema and its validation.
pub mod mission;
/// The vehicle modes and their ArduPilot Rover numbers.
pub mod modes;
/// Every parameter, declared once.
pub mod params;
