//! The INA219 battery monitor: configuration and calibration values, and the driver against
//! embedded-hal-mock transactions.

use drivers::hw::ina219::{Ina219, Ina219Error, Ina219Settings};
use embedded_hal::i2c::ErrorKind;
use embedded_hal_mock::eh1::i2c::{Mock as I2cMock, Transaction as I2cT};

#[test]
fn black_python_register_values() {
    let s = Ina219Settings::default();
    // 1 A through 0.1 ohm is 100 mV: PGA /4 (+-160 mV).
    assert_eq!(s.pga(), Some(2));
    // BRNG 0 (16 V), PG 10, BADC 0011, SADC 0011, MODE 111.
    assert_eq!(s.config_register(), Some(0x119F));
    // trunc(0.04096 / (1 A / 32768 * 0.1 ohm)) = 13421, bit 0 cleared.
    assert_eq!(s.calibration_register(), Some(13420));
    let lsb = s.current_lsb(13420);
    assert!((lsb - 30.52e-6).abs() < 0.01e-6, "{lsb}");
    // 32 V and 2 A through 0.1 ohm (200 mV: /8).
    let s2 = Ina219Settings {
        shunt_ohms: 0.1,
        max_current: 2.0,
        bus_range_v: 32,
    };
    assert_eq!(s2.config_register(), Some(0x399F));
    // Beyond 320 mV, or a bus range the chip does not have.
    let s3 = Ina219Settings {
        max_current: 4.0,
        ..s
    };
    assert_eq!(s3.config_register(), None);
    let s4 = Ina219Settings {
        bus_range_v: 24,
        ..s
    };
    assert_eq!(s4.config_register(), None);
}

#[test]
fn init_and_read_against_mock() {
    let expectations = [
        I2cT::write(0x40, vec![0x00, 0x11, 0x9F]),
        I2cT::write(0x40, vec![0x05, 0x34, 0x6C]),
        // 12.000 V: 3000 << 3, CNVR set.
        I2cT::write_read(0x40, vec![0x02], vec![0x5D, 0xC2]),
        // 50.00 mV across the shunt.
        I2cT::write_read(0x40, vec![0x01], vec![0x13, 0x88]),
        // 0.5 A: 16382 LSB of 30.52 uA.
        I2cT::write_read(0x40, vec![0x04], vec![0x3F, 0xFE]),
    ];
    let mut i2c = I2cMock::new(&expectations);
    let mut ina = Ina219::new(&mut i2c, 0x40, Ina219Settings::default());
    ina.init().unwrap();
    let m = ina.read().unwrap();
    assert!((m.bus_voltage - 12.0).abs() < 1e-9);
    assert!((m.shunt_voltage - 0.05).abs() < 1e-9);
    assert!((m.current - 0.5).abs() < 1e-3, "{}", m.current);
    let r = m.to_reading(3.0);
    assert_eq!(r.time, 3.0);
    assert!((r.voltage - 12.05).abs() < 1e-9);
    i2c.done();
}

#[test]
fn overflow_lost_calibration_and_bus_errors() {
    // Reading before init is refused without touching the bus.
    let mut i2c = I2cMock::new(&[]);
    let mut ina = Ina219::new(&mut i2c, 0x40, Ina219Settings::default());
    assert_eq!(ina.read(), Err(Ina219Error::NotCalibrated));
    i2c.done();

    let expectations = [
        I2cT::write(0x40, vec![0x00, 0x11, 0x9F]),
        I2cT::write(0x40, vec![0x05, 0x34, 0x6C]),
        // OVF set.
        I2cT::write_read(0x40, vec![0x02], vec![0x5D, 0xC3]),
        // The chip reset (brown-out): current reads 0 with a shunt voltage, calibration 0.
        I2cT::write_read(0x40, vec![0x02], vec![0x5D, 0xC2]),
        I2cT::write_read(0x40, vec![0x01], vec![0x13, 0x88]),
        I2cT::write_read(0x40, vec![0x04], vec![0x00, 0x00]),
        I2cT::write_read(0x40, vec![0x05], vec![0x00, 0x00]),
        I2cT::write(0x40, vec![0x00, 0x11, 0x9F]).with_error(ErrorKind::NoAcknowledge(
            embedded_hal::i2c::NoAcknowledgeSource::Address,
        )),
    ];
    let mut i2c = I2cMock::new(&expectations);
    let mut ina = Ina219::new(&mut i2c, 0x40, Ina219Settings::default());
    ina.init().unwrap();
    assert_eq!(ina.read(), Err(Ina219Error::Overflow));
    assert_eq!(ina.read(), Err(Ina219Error::NotCalibrated));
    assert!(matches!(
        ina.init(),
        Err(Ina219Error::I2c(ErrorKind::NoAcknowledge(_)))
    ));
    i2c.done();
}
