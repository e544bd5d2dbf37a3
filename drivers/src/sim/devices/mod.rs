//! The boat's devices emulated on the simulator, speaking their own bytes: the u-blox M8
//! ([`ublox`]: NMEA and UBX, its CFG messages acknowledged) and the Xsens MTi-3 ([`xsens`]:
//! Xbus MTData2, its configuration answered), sans-IO; with the `serial` feature, on
//! pseudo-terminals (`pty`) read by the real serial drivers (`hil::HilBoat`).

#[cfg(feature = "serial")]
pub mod hil;
#[cfg(feature = "serial")]
pub mod pty;
pub mod ublox;
pub mod xsens;
