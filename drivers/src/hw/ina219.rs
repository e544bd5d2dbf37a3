//! A driver for the TI INA219 current and bus-voltage monitor (the battery), generic over an
//! embedded-hal 1.0 [`I2c`] bus.
//!
//! The configuration and calibration are computed from the shunt, the largest current and the
//! bus range ([`Ina219Settings::config_register`], [`Ina219Settings::calibration_register`]);
//! for the Black Python (0.1 ohm, 1 A, 16 V) they are 0x119F and 13420 (0x346C: 13421 with
//! bit 0, which the chip does not store, cleared).
//! Registers are 16 bits, big endian.

use embedded_hal::i2c::I2c;
use thiserror::Error;

use crate::boat::BatteryReading;

/// The address with A0 and A1 grounded.
pub const DEFAULT_ADDRESS: u8 = 0x40;

/// Registers.
pub mod reg {
    /// Configuration.
    pub const CONFIG: u8 = 0x00;
    /// Shunt voltage, 10 uV/LSB.
    pub const SHUNT_VOLTAGE: u8 = 0x01;
    /// Bus voltage, bits 15..3 at 4 mV/LSB; bit 1 CNVR, bit 0 OVF.
    pub const BUS_VOLTAGE: u8 = 0x02;
    /// Power.
    pub const POWER: u8 = 0x03;
    /// Current, current_lsb per LSB.
    pub const CURRENT: u8 = 0x04;
    /// Calibration.
    pub const CALIBRATION: u8 = 0x05;
}

/// Errors of the driver.
#[derive(Debug, Clone, PartialEq, Eq, Error)]
pub enum Ina219Error<E> {
    /// The bus failed.
    #[error("I2C error: {0:?}")]
    I2c(E),
    /// The chip reports a math overflow (current beyond the calibrated range).
    #[error("INA219 math overflow")]
    Overflow,
    /// The calibration register lost its value (the chip reset): call `init` again.
    #[error("INA219 lost its calibration")]
    NotCalibrated,
    /// The settings cannot be represented (shunt voltage beyond 320 mV, bad numbers).
    #[error("INA219 settings out of range")]
    BadSettings,
}

/// The measuring set-up.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Ina219Settings {
    /// Shunt resistance, ohm.
    pub shunt_ohms: f64,
    /// Largest expected current, A.
    pub max_current: f64,
    /// Bus voltage range, V: 16 or 32.
    pub bus_range_v: u8,
}

impl Default for Ina219Settings {
    /// The Black Python: 0.1 ohm, 1 A, 16 V.
    fn default() -> Self {
        Self {
            shunt_ohms: 0.1,
            max_current: 1.0,
            bus_range_v: 16,
        }
    }
}

impl Ina219Settings {
    /// The PGA setting (0..=3 for +-40, 80, 160, 320 mV) covering `max_current * shunt`.
    pub fn pga(&self) -> Option<u16> {
        let mv = self.max_current * self.shunt_ohms * 1000.0;
        [40.0, 80.0, 160.0, 320.0]
            .iter()
            .position(|&fs| mv <= fs)
            .map(|i| i as u16)
    }

    /// The configuration register: bus range, PGA, 12-bit bus and shunt ADC, continuous
    /// shunt and bus conversion.
    pub fn config_register(&self) -> Option<u16> {
        let brng = match self.bus_range_v {
            16 => 0,
            32 => 1,
            _ => return None,
        };
        let pga = self.pga()?;
        let badc = 0b0011; // 12 bit, 532 us
        let sadc = 0b0011;
        let mode = 0b111; // shunt and bus, continuous
        Some((brng << 13) | (pga << 11) | (badc << 7) | (sadc << 3) | mode)
    }

    /// The current register's LSB, A, as wanted: the largest current over 2^15.
    pub fn wanted_current_lsb(&self) -> f64 {
        self.max_current / 32768.0
    }

    /// The calibration register: trunc(0.04096 / (current_lsb * shunt)).
    pub fn calibration_register(&self) -> Option<u16> {
        if !(self.shunt_ohms > 0.0 && self.max_current > 0.0) {
            return None;
        }
        let cal = (0.04096 / (self.wanted_current_lsb() * self.shunt_ohms)).trunc();
        (1.0..=65534.0)
            .contains(&cal)
            .then_some(cal as u16 & 0xFFFE)
    }

    /// The current LSB, A, the calibration register actually gives.
    pub fn current_lsb(&self, calibration: u16) -> f64 {
        0.04096 / (f64::from(calibration) * self.shunt_ohms)
    }
}

/// One measurement.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Ina219Measurement {
    /// Bus voltage, V.
    pub bus_voltage: f64,
    /// Shunt voltage, V.
    pub shunt_voltage: f64,
    /// Current, A (positive drawn from the battery).
    pub current: f64,
}

impl Ina219Measurement {
    /// As a battery reading at `time`: the battery voltage is the bus voltage plus the drop
    /// across the shunt (the INA219 measures the bus on the load side).
    pub fn to_reading(&self, time: f64) -> BatteryReading {
        BatteryReading {
            time,
            voltage: self.bus_voltage + self.shunt_voltage,
            current: self.current,
        }
    }
}

/// The INA219.
#[derive(Debug)]
pub struct Ina219<I2C> {
    i2c: I2C,
    address: u8,
    settings: Ina219Settings,
    calibration: u16,
}

impl<I2C: I2c> Ina219<I2C> {
    /// A driver for the chip at `address`; nothing is sent yet.
    pub fn new(i2c: I2C, address: u8, settings: Ina219Settings) -> Self {
        Self {
            i2c,
            address,
            settings,
            calibration: 0,
        }
    }

    /// Gives the bus back.
    pub fn release(self) -> I2C {
        self.i2c
    }

    fn write_reg(&mut self, r: u8, v: u16) -> Result<(), Ina219Error<I2C::Error>> {
        let [h, l] = v.to_be_bytes();
        self.i2c
            .write(self.address, &[r, h, l])
            .map_err(Ina219Error::I2c)
    }

    fn read_reg(&mut self, r: u8) -> Result<u16, Ina219Error<I2C::Error>> {
        let mut b = [0u8; 2];
        self.i2c
            .write_read(self.address, &[r], &mut b)
            .map_err(Ina219Error::I2c)?;
        Ok(u16::from_be_bytes(b))
    }

    /// Writes the configuration and the calibration.
    pub fn init(&mut self) -> Result<(), Ina219Error<I2C::Error>> {
        let config = self
            .settings
            .config_register()
            .ok_or(Ina219Error::BadSettings)?;
        let cal = self
            .settings
            .calibration_register()
            .ok_or(Ina219Error::BadSettings)?;
        self.write_reg(reg::CONFIG, config)?;
        self.write_reg(reg::CALIBRATION, cal)?;
        self.calibration = cal;
        Ok(())
    }

    /// Reads bus voltage, shunt voltage and current.
    pub fn read(&mut self) -> Result<Ina219Measurement, Ina219Error<I2C::Error>> {
        if self.calibration == 0 {
            return Err(Ina219Error::NotCalibrated);
        }
        let bus = self.read_reg(reg::BUS_VOLTAGE)?;
        if bus & 0x0001 != 0 {
            return Err(Ina219Error::Overflow);
        }
        let shunt = self.read_reg(reg::SHUNT_VOLTAGE)? as i16;
        let current = self.read_reg(reg::CURRENT)? as i16;
        if current == 0 && shunt != 0 && self.read_reg(reg::CALIBRATION)? == 0 {
            self.calibration = 0;
            return Err(Ina219Error::NotCalibrated);
        }
        Ok(Ina219Measurement {
            bus_voltage: f64::from(bus >> 3) * 0.004,
            shunt_voltage: f64::from(shunt) * 10e-6,
            current: f64::from(current) * self.settings.current_lsb(self.calibration),
        })
    }
}
