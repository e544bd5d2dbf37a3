//! The hardware configuration: defaults, the TOML format, unknown keys and validation errors
//! naming the key.

use drivers::hw::config::{GpsTransport, HwConfig, HwConfigError};

#[test]
fn defaults_are_the_black_python_and_valid() {
    let c = HwConfig::default();
    c.validate().unwrap();
    assert_eq!(c, HwConfig::black_python());
    assert_eq!(c.i2c.bus, 1);
    assert_eq!((c.rc.gpio, c.rudder.gpio, c.sail.gpio), (22, 13, 24));
    assert_eq!(
        (c.gps.address, c.vane.address, c.battery.address),
        (0x42, 0x1e, 0x40)
    );
    assert_eq!(c.gps.rate_ms, 200);
    assert_eq!(c.imu.baud, 115_200);
    // The rudder's limits cover +-40 deg of the formula.
    let (m, l) = (c.rudder.map(), c.rudder.limits());
    assert!(l.min_us <= m.pulse(40.0) && m.pulse(-40.0) <= l.max_us);
    assert_eq!((c.sail.min_us, c.sail.max_us), (1100.0, 1380.0));
}

#[test]
fn empty_and_partial_toml_fill_in_defaults() {
    assert_eq!(HwConfig::from_toml_str("").unwrap(), HwConfig::default());
    let c = HwConfig::from_toml_str(
        r#"
        [gps]
        transport = "serial"
        serial_port = "/dev/ttyS0"
        [imu]
        port = "/dev/serial0"
        [vane.calibration]
        offset_u = 0.02
        scale_u = 0.5
        angle_offset = -12.5
        [battery]
        address = 0x41
        "#,
    )
    .unwrap();
    assert_eq!(c.gps.transport, GpsTransport::Serial);
    assert_eq!(c.gps.serial_port, "/dev/ttyS0");
    assert_eq!(c.imu.port, "/dev/serial0");
    assert_eq!(c.vane.calibration.angle_offset, -12.5);
    assert_eq!(c.vane.calibration.scale_v, 1.0);
    assert_eq!(c.battery.address, 0x41);
    // Round trip.
    let s = toml::to_string(&c).unwrap();
    assert_eq!(HwConfig::from_toml_str(&s).unwrap(), c);
}

#[test]
fn unknown_keys_are_refused() {
    for bad in [
        "[gps]\nbaud = 9600",
        "[rudder]\npin = 13",
        "gpio = 3",
        "[vane.calibration]\nx = 1",
    ] {
        assert!(
            matches!(HwConfig::from_toml_str(bad), Err(HwConfigError::Parse(_))),
            "{bad}"
        );
    }
}

fn key_of(toml: &str) -> String {
    match HwConfig::from_toml_str(toml) {
        Err(HwConfigError::Invalid(e)) => e.key,
        other => panic!("{toml}: {other:?}"),
    }
}

#[test]
fn validation_names_the_key() {
    assert_eq!(
        key_of("[rudder]\nmin_us = 2000.0\nmax_us = 1500.0"),
        "rudder.max_us"
    );
    assert_eq!(key_of("[sail]\nmin_us = 100.0"), "sail.min_us");
    assert_eq!(key_of("[sail]\ngpio = 13"), "sail.gpio");
    assert_eq!(key_of("[rc]\ngpio = 2"), "rc.gpio");
    assert_eq!(key_of("[rc]\ngpio = 40"), "rc.gpio");
    assert_eq!(key_of("[rc]\ntimeout_ms = 0"), "rc.timeout_ms");
    assert_eq!(key_of("[gps]\naddress = 0x80"), "gps.address");
    assert_eq!(
        key_of("[gps]\njump_threshold_m = -1.0"),
        "gps.jump_threshold_m"
    );
    assert_eq!(
        key_of("[gps]\ntransport = \"serial\"\nserial_port = \"\""),
        "gps.serial_port"
    );
    assert_eq!(key_of("[imu]\nbaud = 0"), "imu.baud");
    assert_eq!(key_of("[imu]\noutput_hz = 0"), "imu.output_hz");
    assert_eq!(key_of("[vane]\naddress = 0x40"), "battery.address");
    assert_eq!(key_of("[vane]\nwindow_s = 0.0"), "vane.window_s");
    assert_eq!(
        key_of("[vane.calibration]\nscale_v = 0.0"),
        "vane.calibration"
    );
    assert_eq!(key_of("[battery]\naddress = 0x20"), "battery.address");
    assert_eq!(
        key_of("[battery]\nmax_current_a = 5.0"),
        "battery.max_current_a"
    );
    assert_eq!(key_of("[battery]\nbus_range_v = 20"), "battery.bus_range_v");
    assert_eq!(key_of("[i2c]\nbus = 9"), "i2c.bus");
    assert_eq!(key_of("reopen_interval_s = -2.0"), "reopen_interval_s");
    let e = HwConfig::from_toml_str("[sail]\ngpio = 13").unwrap_err();
    assert_eq!(
        e.to_string(),
        "hardware config: sail.gpio: same pin as rudder.gpio"
    );
}
