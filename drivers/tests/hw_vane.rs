//! The wind vane: the LSM303D driver against embedded-hal-mock transactions, the angle with
//! its calibration, the calibration routine and the circular mean.

use drivers::hw::lsm303d::{Lsm303d, Lsm303dError, MagDataRate, MagRaw, MagScale};
use drivers::hw::vane::{
    CalibrationError, CircularMean, VaneAxes, VaneCalibration, VaneCalibrator, wrap180,
};
use embedded_hal::i2c::ErrorKind;
use embedded_hal_mock::eh1::i2c::{Mock as I2cMock, Transaction as I2cT};

fn close(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol
}

#[test]
fn init_writes_ctrl5_to_ctrl7_after_checking_who_am_i() {
    let expectations = [
        I2cT::write_read(0x1E, vec![0x0F], vec![0x49]),
        // CTRL5: high resolution (0x60), 100 Hz (5 << 2).
        I2cT::write(0x1E, vec![0x24, 0x74]),
        // CTRL6: +-4 gauss.
        I2cT::write(0x1E, vec![0x25, 0x20]),
        // CTRL7: continuous conversion.
        I2cT::write(0x1E, vec![0x26, 0x00]),
        // OUT_X_L_M with the auto-increment bit: X, Y, Z little endian.
        I2cT::write_read(0x1E, vec![0x88], vec![0x10, 0x27, 0xF0, 0xD8, 0x00, 0x00]),
        I2cT::write_read(0x1E, vec![0x88], vec![0xE8, 0x03, 0x18, 0xFC, 0x01, 0x00]),
        I2cT::write_read(0x1E, vec![0x07], vec![0x08]),
    ];
    let mut i2c = I2cMock::new(&expectations);
    let mut mag = Lsm303d::new(&mut i2c, 0x1E);
    mag.init(MagDataRate::Hz100, MagScale::Gauss4).unwrap();
    assert_eq!(
        mag.read_raw().unwrap(),
        MagRaw {
            x: 10000,
            y: -10000,
            z: 0
        }
    );
    let g = mag.read_gauss().unwrap();
    assert!(close(g[0], 0.16, 1e-12) && close(g[1], -0.16, 1e-12) && close(g[2], 0.00016, 1e-12));
    assert!(mag.data_ready().unwrap());
    i2c.done();
}

#[test]
fn wrong_chip_and_bus_errors_are_typed() {
    let expectations = [I2cT::write_read(0x1E, vec![0x0F], vec![0x3C])];
    let mut i2c = I2cMock::new(&expectations);
    let mut mag = Lsm303d::new(&mut i2c, 0x1E);
    assert_eq!(
        mag.init(MagDataRate::Hz50, MagScale::Gauss4),
        Err(Lsm303dError::WrongDevice(0x3C))
    );
    i2c.done();

    let expectations =
        [I2cT::write_read(0x1E, vec![0x88], vec![0; 6]).with_error(ErrorKind::Other)];
    let mut i2c = I2cMock::new(&expectations);
    let mut mag = Lsm303d::new(&mut i2c, 0x1E);
    assert_eq!(mag.read_raw(), Err(Lsm303dError::I2c(ErrorKind::Other)));
    i2c.done();
}

/// A magnet field seen through a lopsided sensor: offsets (300, -120), spans 2 x 900 and
/// 2 x 600, the field pointing at `deg`.
fn field(deg: f64) -> [f64; 3] {
    let r = deg.to_radians();
    [300.0 + 900.0 * r.cos(), -120.0 + 600.0 * r.sin(), 42.0]
}

#[test]
fn calibration_routine_recovers_offsets_scales_and_bow() {
    let mut c = VaneCalibrator::new(VaneAxes::Xy, false);
    assert!(c.is_empty());
    // Two turns of the vane, 5 deg per sample, with a NaN the sensor glitched.
    for k in 0..144 {
        c.push(field(f64::from(k) * 5.0));
    }
    c.push([f64::NAN, 0.0, 0.0]);
    assert_eq!(c.len(), 144);
    // The vane at the bow points the field at 200 deg.
    let cal = c.finish(field(200.0)).unwrap();
    assert!(close(cal.offset_u, 300.0, 1e-9) && close(cal.offset_v, -120.0, 1e-6));
    assert!(close(cal.scale_u, 1800.0, 1e-9) && close(cal.scale_v, 1200.0, 1e-6));
    assert!(close(cal.angle_offset, -160.0, 1e-9));
    // Wind at the bow reads 0; 30 deg further round reads 30, and wraps through 180.
    assert!(close(cal.apparent_wind_angle(field(200.0)), 0.0, 1e-9));
    assert!(close(cal.apparent_wind_angle(field(230.0)), 30.0, 1e-9));
    assert!(close(cal.apparent_wind_angle(field(170.0)), -30.0, 1e-9));
    assert!(close(cal.apparent_wind_angle(field(20.0)), 180.0, 1e-9));
    // A reversed mounting flips the sign.
    let rev = VaneCalibration {
        reversed: true,
        ..cal
    };
    assert!(close(rev.apparent_wind_angle(field(230.0)), -30.0, 1e-9));
}

#[test]
fn calibration_refuses_incomplete_turns() {
    let mut c = VaneCalibrator::new(VaneAxes::Xy, false);
    for k in 0..10 {
        c.push(field(f64::from(k)));
    }
    assert_eq!(
        c.finish(field(0.0)),
        Err(CalibrationError::TooFewSamples { got: 10, need: 50 })
    );
    // Only half a turn.
    let mut c = VaneCalibrator::new(VaneAxes::Xy, false);
    for k in 0..=180 {
        c.push(field(f64::from(k)));
    }
    assert!(matches!(
        c.finish(field(0.0)),
        Err(CalibrationError::NotFullCircle { .. })
    ));
    // The vane never moved.
    let mut c = VaneCalibrator::new(VaneAxes::Xz, false);
    for _ in 0..100 {
        c.push(field(10.0));
    }
    assert_eq!(c.finish(field(0.0)), Err(CalibrationError::FlatAxis));
}

#[test]
fn calibration_serialises_for_the_config() {
    let cal = VaneCalibration {
        axes: VaneAxes::Yz,
        offset_u: 1.5,
        offset_v: -2.0,
        scale_u: 3.0,
        scale_v: 4.0,
        angle_offset: 12.0,
        reversed: true,
    };
    let s = toml::to_string(&cal).unwrap();
    assert!(s.contains("axes = \"yz\""));
    assert_eq!(toml::from_str::<VaneCalibration>(&s).unwrap(), cal);
    assert!(toml::from_str::<VaneCalibration>("offset_x = 1.0").is_err());
    let bad = VaneCalibration {
        scale_u: 0.0,
        ..cal
    };
    assert_eq!(bad.validate(), Err(CalibrationError::FlatAxis));
}

#[test]
fn circular_mean_over_half_a_second() {
    let mut m = CircularMean::new(0.5);
    assert_eq!(m.mean(), None);
    // Angles either side of 180 average to 180, not 0.
    m.push(0.0, 170.0);
    m.push(0.1, -170.0);
    assert!(close(m.mean().unwrap().abs(), 180.0, 1e-9));
    // Old samples leave the window.
    m.push(0.7, 10.0);
    m.push(0.8, 20.0);
    assert_eq!(m.len(), 2);
    assert!(close(m.mean().unwrap(), 15.0, 1e-9));
    m.push(0.9, f64::NAN);
    assert_eq!(m.len(), 2);
    // Opposite angles cancel: no mean.
    let mut m = CircularMean::new(0.5);
    m.push(0.0, 90.0);
    m.push(0.1, -90.0);
    assert_eq!(m.mean(), None);
    assert_eq!(wrap180(-180.0), 180.0);
    assert_eq!(wrap180(540.0), 180.0);
    assert_eq!(wrap180(-190.0), 170.0);
}
