//! The real boat's hardware: one driver per chip, protocol parsers kept apart from bus access.
//!
//! - [`nmea`], [`ubx`], [`nav_pvt`], [`gps_stream`], [`epoch`], [`jump`], [`solution`],
//!   [`gps`]: the u-blox M8 GPS (UBX NAV-PVT as the primary source, NMEA epochs joined by UTC
//!   time as the fallback, UBX configuration out, position jumps caught), over I2C DDC
//!   ([`gps::UbloxDdc`]) or a serial port;
//! - [`xbus`]: the Xsens MTi-3 IMU's Xbus protocol and MTData2 samples;
//! - [`lsm303d`], [`vane`]: the wind vane's magnetometer, its calibration and smoothing;
//! - [`ina219`]: the battery monitor;
//! - [`servo`]: rudder and sail winch pulses, always clamped, and the servo self-test;
//! - [`rc`]: the RC multiplexer's selector as an edge-fed state machine;
//! - [`handshake`]: acknowledged configuration sequences that never block;
//! - [`device`]: the GPS and the IMU supervised on any byte link (configured, timed out,
//!   reopened), shared by the Pi backend and the hardware-in-the-loop simulator;
//! - `serial` (feature `serial`): serial ports as byte links;
//! - [`config`]: pins, buses and addresses ([`HwConfig`]);
//! - `rpi` (feature `rpi`): `rpi::PiBoat`, the [`crate::Boat`] on a Raspberry Pi.
//!
//! Drivers are generic over embedded-hal 1.0 traits and tested against embedded-hal-mock.

pub mod config;
pub mod device;
pub mod epoch;
pub mod gps;
pub mod gps_stream;
pub mod handshake;
pub mod ina219;
pub mod jump;
pub mod lsm303d;
pub mod nav_pvt;
pub mod nmea;
pub mod rc;
#[cfg(feature = "rpi")]
pub mod rpi;
#[cfg(feature = "serial")]
pub mod serial;
pub mod servo;
pub mod solution;
pub mod ubx;
pub mod vane;
pub mod xbus;

pub use config::{ConfigError, HwConfig, HwConfigError};
