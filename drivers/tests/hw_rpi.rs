//! The Raspberry Pi backend where there is no Pi: opening fails with an error, never a panic.
#![cfg(feature = "rpi")]

use drivers::hw::HwConfig;
use drivers::hw::rpi::{PiBoat, PiError, VaneSensor};

#[test]
fn open_off_the_pi_is_an_error() {
    if std::path::Path::new("/proc/device-tree/model").exists() {
        // On real hardware this test says nothing.
        return;
    }
    let err = PiBoat::open(HwConfig::default()).unwrap_err();
    assert!(
        matches!(err, PiError::Gpio(_) | PiError::Pwm(_)),
        "unexpected error: {err}"
    );
    assert!(VaneSensor::open(&HwConfig::default()).is_err());
}

#[test]
fn an_invalid_config_is_refused_before_any_device() {
    let mut c = HwConfig::default();
    c.sail.gpio = c.rudder.gpio;
    assert!(matches!(PiBoat::open(c), Err(PiError::Config(e)) if e.key == "sail.gpio"));
}
