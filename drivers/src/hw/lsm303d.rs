//! A small driver for the magnetometer of the ST LSM303D (the wind vane's sensor), generic
//! over an embedded-hal 1.0 [`I2c`] bus.
//!
//! Registers used (LSM303D datasheet, DocID023312): WHO_AM_I 0x0F (reads 0x49),
//! CTRL5 0x24 (magnetometer resolution and data rate), CTRL6 0x25 (full scale), CTRL7 0x26
//! (magnetometer mode), STATUS_M 0x07 and OUT_X_L_M 0x08 .. OUT_Z_H_M 0x0D (little endian
//! pairs). Setting bit 7 of the register address makes multi-byte reads auto-increment.

use embedded_hal::i2c::I2c;
use thiserror::Error;

/// The address with SA0 high (the Pololu and Adafruit boards).
pub const ADDRESS: u8 = 0x1E;
/// The value WHO_AM_I holds.
pub const WHO_AM_I_VALUE: u8 = 0x49;
/// Register address flag for auto-increment.
pub const AUTO_INCREMENT: u8 = 0x80;

/// Registers.
pub mod reg {
    /// Magnetometer status.
    pub const STATUS_M: u8 = 0x07;
    /// Magnetometer X low byte (then X high, Y low, Y high, Z low, Z high).
    pub const OUT_X_L_M: u8 = 0x08;
    /// Identity.
    pub const WHO_AM_I: u8 = 0x0F;
    /// Control 5: temperature sensor, magnetic resolution, magnetic data rate.
    pub const CTRL5: u8 = 0x24;
    /// Control 6: magnetic full scale.
    pub const CTRL6: u8 = 0x25;
    /// Control 7: magnetic sensor mode.
    pub const CTRL7: u8 = 0x26;
}

/// Magnetometer output data rate (CTRL5 M_ODR).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MagDataRate {
    /// 3.125 Hz.
    Hz3_125 = 0,
    /// 6.25 Hz.
    Hz6_25 = 1,
    /// 12.5 Hz.
    Hz12_5 = 2,
    /// 25 Hz.
    Hz25 = 3,
    /// 50 Hz.
    Hz50 = 4,
    /// 100 Hz (only with the accelerometer above 50 Hz or powered down, as here).
    Hz100 = 5,
}

/// Magnetometer full scale (CTRL6 MFS).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MagScale {
    /// +-2 gauss, 0.080 mgauss/LSB.
    Gauss2 = 0,
    /// +-4 gauss, 0.160 mgauss/LSB.
    Gauss4 = 1,
    /// +-8 gauss, 0.320 mgauss/LSB.
    Gauss8 = 2,
    /// +-12 gauss, 0.479 mgauss/LSB.
    Gauss12 = 3,
}

impl MagScale {
    /// Sensitivity, gauss per LSB.
    pub fn gauss_per_lsb(self) -> f64 {
        match self {
            Self::Gauss2 => 0.080e-3,
            Self::Gauss4 => 0.160e-3,
            Self::Gauss8 => 0.320e-3,
            Self::Gauss12 => 0.479e-3,
        }
    }
}

/// Errors of the driver.
#[derive(Debug, Clone, PartialEq, Eq, Error)]
pub enum Lsm303dError<E> {
    /// The bus failed.
    #[error("I2C error: {0:?}")]
    I2c(E),
    /// WHO_AM_I did not read 0x49: another chip, or none.
    #[error("WHO_AM_I reads {0:#04x}, expected 0x49")]
    WrongDevice(u8),
}

/// One raw magnetometer sample, LSB.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct MagRaw {
    /// X.
    pub x: i16,
    /// Y.
    pub y: i16,
    /// Z.
    pub z: i16,
}

/// The LSM303D magnetometer.
#[derive(Debug)]
pub struct Lsm303d<I2C> {
    i2c: I2C,
    address: u8,
    scale: MagScale,
}

impl<I2C: I2c> Lsm303d<I2C> {
    /// A driver for the chip at `address` (normally [`ADDRESS`]); nothing is sent yet.
    pub fn new(i2c: I2C, address: u8) -> Self {
        Self {
            i2c,
            address,
            scale: MagScale::Gauss4,
        }
    }

    /// Gives the bus back.
    pub fn release(self) -> I2C {
        self.i2c
    }

    fn write_reg(&mut self, r: u8, v: u8) -> Result<(), Lsm303dError<I2C::Error>> {
        self.i2c
            .write(self.address, &[r, v])
            .map_err(Lsm303dError::I2c)
    }

    fn read_reg(&mut self, r: u8) -> Result<u8, Lsm303dError<I2C::Error>> {
        let mut b = [0u8];
        self.i2c
            .write_read(self.address, &[r], &mut b)
            .map_err(Lsm303dError::I2c)?;
        Ok(b[0])
    }

    /// Reads WHO_AM_I.
    pub fn who_am_i(&mut self) -> Result<u8, Lsm303dError<I2C::Error>> {
        self.read_reg(reg::WHO_AM_I)
    }

    /// Checks the identity and starts the magnetometer: high resolution at `rate` (CTRL5),
    /// full scale `scale` (CTRL6), continuous conversion (CTRL7 = 0).
    pub fn init(
        &mut self,
        rate: MagDataRate,
        scale: MagScale,
    ) -> Result<(), Lsm303dError<I2C::Error>> {
        let id = self.who_am_i()?;
        if id != WHO_AM_I_VALUE {
            return Err(Lsm303dError::WrongDevice(id));
        }
        // CTRL5: TEMP_EN 0, M_RES 11 (high resolution), M_ODR, LIR 00.
        self.write_reg(reg::CTRL5, 0x60 | ((rate as u8) << 2))?;
        // CTRL6: MFS in bits 6..5.
        self.write_reg(reg::CTRL6, (scale as u8) << 5)?;
        // CTRL7: high-pass off, MLP 0, MD 00 = continuous conversion.
        self.write_reg(reg::CTRL7, 0x00)?;
        self.scale = scale;
        Ok(())
    }

    /// Whether a new X, Y, Z sample is ready (STATUS_M ZYXMDA).
    pub fn data_ready(&mut self) -> Result<bool, Lsm303dError<I2C::Error>> {
        Ok(self.read_reg(reg::STATUS_M)? & 0x08 != 0)
    }

    /// Reads X, Y and Z in one auto-incremented burst.
    pub fn read_raw(&mut self) -> Result<MagRaw, Lsm303dError<I2C::Error>> {
        let mut b = [0u8; 6];
        self.i2c
            .write_read(self.address, &[reg::OUT_X_L_M | AUTO_INCREMENT], &mut b)
            .map_err(Lsm303dError::I2c)?;
        Ok(MagRaw {
            x: i16::from_le_bytes([b[0], b[1]]),
            y: i16::from_le_bytes([b[2], b[3]]),
            z: i16::from_le_bytes([b[4], b[5]]),
        })
    }

    /// Reads X, Y and Z in gauss.
    pub fn read_gauss(&mut self) -> Result<[f64; 3], Lsm303dError<I2C::Error>> {
        let r = self.read_raw()?;
        let k = self.scale.gauss_per_lsb();
        Ok([f64::from(r.x) * k, f64::from(r.y) * k, f64::from(r.z) * k])
    }
}
