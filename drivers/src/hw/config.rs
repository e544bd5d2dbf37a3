//! The hardware configuration of a boat: pins, buses, addresses, servo limits and sensor
//! settings. Every table and field has a default (the Black Python), unknown keys are refused,
//! and [`HwConfig::validate`] names the offending key.
//!
//! In TOML (every key optional):
//! ```toml
//! reopen_interval_s = 2.0
//! [i2c]
//! bus = 1
//! [gps]
//! transport = "i2c"          # or "serial"
//! address = 0x42
//! serial_port = "/dev/ttyAMA0"
//! serial_baud = 9600
//! rate_ms = 200
//! jump_threshold_m = 15.0
//! reanchor_after = 5
//! silence_timeout_s = 3.0
//! [imu]
//! port = "/dev/ttyUSB0"
//! baud = 115200
//! output_hz = 20
//! silence_timeout_s = 2.0
//! [vane]
//! address = 0x1e
//! window_s = 0.5
//! [vane.calibration]
//! axes = "xy"
//! offset_u = 0.0
//! offset_v = 0.0
//! scale_u = 1.0
//! scale_v = 1.0
//! angle_offset = 0.0
//! reversed = false
//! [battery]
//! address = 0x40
//! shunt_ohms = 0.1
//! max_current_a = 1.0
//! bus_range_v = 16
//! period_s = 1.0
//! [rudder]
//! gpio = 13
//! centre_us = 1500.0
//! trim_us = 85.0
//! us_per_deg = 11.111111
//! min_us = 1100.0
//! max_us = 2070.0
//! [sail]
//! gpio = 24
//! sheet_in_us = 1100.0
//! sheet_out_us = 1380.0
//! min_us = 1100.0
//! max_us = 1380.0
//! [rc]
//! gpio = 22
//! human_above_us = 1500
//! timeout_ms = 100
//! ```

use serde::{Deserialize, Serialize};
use thiserror::Error;

use super::gps::GpsReceiverSettings;
use super::ina219::Ina219Settings;
use super::rc::RcSettings;
use super::servo::{PulseLimits, RudderMap, SheetMap};
use super::ubx::UbxPort;
use super::vane::VaneCalibration;

/// A configuration value that is not acceptable, naming its key.
#[derive(Debug, Clone, PartialEq, Eq, Error)]
#[error("{key}: {problem}")]
pub struct ConfigError {
    /// The dotted key, e.g. `rudder.max_us`.
    pub key: String,
    /// What is wrong with it.
    pub problem: String,
}

fn bad(key: &str, problem: impl Into<String>) -> ConfigError {
    ConfigError {
        key: key.to_owned(),
        problem: problem.into(),
    }
}

/// A configuration that could not be loaded.
#[derive(Debug, Error)]
pub enum HwConfigError {
    /// Not valid TOML, or unknown or mistyped keys.
    #[error("hardware config: {0}")]
    Parse(#[from] toml::de::Error),
    /// A value out of range.
    #[error("hardware config: {0}")]
    Invalid(#[from] ConfigError),
}

/// The I2C bus.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct I2cConfig {
    /// Bus number (`/dev/i2c-N`); 1 on the Pi's header.
    pub bus: u8,
}

impl Default for I2cConfig {
    fn default() -> Self {
        Self { bus: 1 }
    }
}

/// How the GPS is connected.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum GpsTransport {
    /// I2C (u-blox DDC) at `gps.address`.
    I2c,
    /// A serial port at `gps.serial_port`.
    Serial,
}

/// The GPS receiver.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct GpsConfig {
    /// Transport.
    pub transport: GpsTransport,
    /// I2C address.
    pub address: u8,
    /// Serial device, for the serial transport.
    pub serial_port: String,
    /// Serial baud rate.
    pub serial_baud: u32,
    /// Measurement period, ms (200 = 5 Hz).
    pub rate_ms: u16,
    /// Position jumps beyond the distance sailed plus this, m, are refused.
    pub jump_threshold_m: f64,
    /// Jumps in a row after which the receiver is believed.
    pub reanchor_after: u32,
    /// Without a good sentence for this long, s, the receiver is reopened and reconfigured.
    pub silence_timeout_s: f64,
}

impl Default for GpsConfig {
    fn default() -> Self {
        Self {
            transport: GpsTransport::I2c,
            address: 0x42,
            serial_port: "/dev/ttyAMA0".into(),
            serial_baud: 9600,
            rate_ms: 200,
            jump_threshold_m: 15.0,
            reanchor_after: 5,
            silence_timeout_s: 3.0,
        }
    }
}

impl GpsConfig {
    /// The receiver settings.
    pub fn receiver_settings(&self) -> GpsReceiverSettings {
        GpsReceiverSettings {
            jump_threshold: self.jump_threshold_m,
            reanchor_after: self.reanchor_after,
            meas_rate_ms: self.rate_ms,
            port: match self.transport {
                GpsTransport::I2c => UbxPort::Ddc {
                    address: self.address,
                },
                GpsTransport::Serial => UbxPort::Uart {
                    baud: self.serial_baud,
                },
            },
            ..GpsReceiverSettings::default()
        }
    }
}

/// The Xsens MTi-3.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ImuConfig {
    /// Serial device.
    pub port: String,
    /// Baud rate.
    pub baud: u32,
    /// Output rate of orientation and rate of turn, Hz.
    pub output_hz: u16,
    /// Without a valid sample for this long, s, the IMU is reopened and reconfigured.
    pub silence_timeout_s: f64,
}

impl Default for ImuConfig {
    fn default() -> Self {
        Self {
            port: "/dev/ttyUSB0".into(),
            baud: 115_200,
            output_hz: 20,
            silence_timeout_s: 2.0,
        }
    }
}

/// The wind vane's magnetometer.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct VaneConfig {
    /// I2C address of the LSM303D.
    pub address: u8,
    /// Circular-mean window, s.
    pub window_s: f64,
    /// Calibration (written by `autopilot calibrate wind-vane`).
    pub calibration: VaneCalibration,
}

impl Default for VaneConfig {
    fn default() -> Self {
        Self {
            address: 0x1e,
            window_s: 0.5,
            calibration: VaneCalibration::default(),
        }
    }
}

/// The INA219 battery monitor.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct BatteryConfig {
    /// I2C address (0x40..=0x4F).
    pub address: u8,
    /// Shunt, ohm.
    pub shunt_ohms: f64,
    /// Largest expected current, A.
    pub max_current_a: f64,
    /// Bus range, V: 16 or 32.
    pub bus_range_v: u8,
    /// Time between readings, s.
    pub period_s: f64,
}

impl Default for BatteryConfig {
    fn default() -> Self {
        Self {
            address: 0x40,
            shunt_ohms: 0.1,
            max_current_a: 1.0,
            bus_range_v: 16,
            period_s: 1.0,
        }
    }
}

impl BatteryConfig {
    /// The driver settings.
    pub fn settings(&self) -> Ina219Settings {
        Ina219Settings {
            shunt_ohms: self.shunt_ohms,
            max_current: self.max_current_a,
            bus_range_v: self.bus_range_v,
        }
    }
}

/// The rudder servo: pulse = centre_us + trim_us - us_per_deg * angle.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct RudderConfig {
    /// BCM GPIO of the signal (12, 13, 18 or 19 use the hardware PWM).
    pub gpio: u8,
    /// Servo centre, us.
    pub centre_us: f64,
    /// Trim, us.
    pub trim_us: f64,
    /// us per degree of rudder.
    pub us_per_deg: f64,
    /// Shortest pulse ever sent, us.
    pub min_us: f64,
    /// Longest pulse ever sent, us.
    pub max_us: f64,
}

impl Default for RudderConfig {
    fn default() -> Self {
        let m = RudderMap::default();
        Self {
            gpio: 13,
            centre_us: m.centre_us,
            trim_us: m.trim_us,
            us_per_deg: m.us_per_deg,
            min_us: 1100.0,
            max_us: 2070.0,
        }
    }
}

impl RudderConfig {
    /// The angle-to-pulse map.
    pub fn map(&self) -> RudderMap {
        RudderMap {
            centre_us: self.centre_us,
            trim_us: self.trim_us,
            us_per_deg: self.us_per_deg,
        }
    }
    /// The pulse limits.
    pub fn limits(&self) -> PulseLimits {
        PulseLimits {
            min_us: self.min_us,
            max_us: self.max_us,
        }
    }
}

/// The sail winch: pulse = sheet_in_us + sheet * (sheet_out_us - sheet_in_us).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SailConfig {
    /// BCM GPIO of the signal.
    pub gpio: u8,
    /// Pulse with the sheet fully in, us.
    pub sheet_in_us: f64,
    /// Pulse with the sheet fully out, us.
    pub sheet_out_us: f64,
    /// Shortest pulse ever sent, us.
    pub min_us: f64,
    /// Longest pulse ever sent, us.
    pub max_us: f64,
}

impl Default for SailConfig {
    fn default() -> Self {
        Self {
            gpio: 24,
            sheet_in_us: 1100.0,
            sheet_out_us: 1380.0,
            min_us: 1100.0,
            max_us: 1380.0,
        }
    }
}

impl SailConfig {
    /// The sheet-to-pulse map.
    pub fn map(&self) -> SheetMap {
        SheetMap {
            min_us: self.sheet_in_us,
            max_us: self.sheet_out_us,
        }
    }
    /// The pulse limits.
    pub fn limits(&self) -> PulseLimits {
        PulseLimits {
            min_us: self.min_us,
            max_us: self.max_us,
        }
    }
}

/// The RC multiplexer's selector channel.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct RcConfig {
    /// BCM GPIO of the channel-5 signal.
    pub gpio: u8,
    /// Above this pulse width, us, a human is in control.
    pub human_above_us: u32,
    /// Without a pulse for this long, ms, the Pi is in control.
    pub timeout_ms: u32,
}

impl Default for RcConfig {
    fn default() -> Self {
        Self {
            gpio: 22,
            human_above_us: 1500,
            timeout_ms: 100,
        }
    }
}

impl RcConfig {
    /// The state machine's settings.
    pub fn settings(&self) -> RcSettings {
        RcSettings {
            human_above_us: self.human_above_us,
            timeout_us: u64::from(self.timeout_ms) * 1000,
            ..RcSettings::default()
        }
    }
}

/// The whole hardware configuration.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct HwConfig {
    /// How long a failed device waits before it is opened again, s.
    pub reopen_interval_s: f64,
    /// The I2C bus.
    pub i2c: I2cConfig,
    /// GPS.
    pub gps: GpsConfig,
    /// IMU.
    pub imu: ImuConfig,
    /// Wind vane.
    pub vane: VaneConfig,
    /// Battery monitor.
    pub battery: BatteryConfig,
    /// Rudder servo.
    pub rudder: RudderConfig,
    /// Sail winch.
    pub sail: SailConfig,
    /// RC multiplexer selector.
    pub rc: RcConfig,
}

impl Default for HwConfig {
    /// The Black Python.
    fn default() -> Self {
        Self {
            reopen_interval_s: 2.0,
            i2c: I2cConfig::default(),
            gps: GpsConfig::default(),
            imu: ImuConfig::default(),
            vane: VaneConfig::default(),
            battery: BatteryConfig::default(),
            rudder: RudderConfig::default(),
            sail: SailConfig::default(),
            rc: RcConfig::default(),
        }
    }
}

impl HwConfig {
    /// The Black Python's configuration (the defaults).
    pub fn black_python() -> Self {
        Self::default()
    }

    /// Parses TOML and validates it.
    pub fn from_toml_str(s: &str) -> Result<Self, HwConfigError> {
        let c: Self = toml::from_str(s)?;
        c.validate()?;
        Ok(c)
    }

    /// Checks every value; the error names the first offending key.
    pub fn validate(&self) -> Result<(), ConfigError> {
        positive("reopen_interval_s", self.reopen_interval_s)?;
        // The Pi exposes I2C buses 0..=6 (1 on the header).
        if self.i2c.bus > 6 {
            return Err(bad("i2c.bus", "no such bus on a Raspberry Pi (0..=6)"));
        }
        match self.gps.transport {
            GpsTransport::I2c => i2c_address("gps.address", self.gps.address)?,
            GpsTransport::Serial => {
                port("gps.serial_port", &self.gps.serial_port)?;
                baud("gps.serial_baud", self.gps.serial_baud)?;
            }
        }
        if !(25..=10_000).contains(&self.gps.rate_ms) {
            return Err(bad("gps.rate_ms", "must be within 25..=10000 ms"));
        }
        positive("gps.jump_threshold_m", self.gps.jump_threshold_m)?;
        positive("gps.silence_timeout_s", self.gps.silence_timeout_s)?;
        port("imu.port", &self.imu.port)?;
        baud("imu.baud", self.imu.baud)?;
        if !(1..=400).contains(&self.imu.output_hz) {
            return Err(bad("imu.output_hz", "must be within 1..=400 Hz"));
        }
        positive("imu.silence_timeout_s", self.imu.silence_timeout_s)?;
        i2c_address("vane.address", self.vane.address)?;
        positive("vane.window_s", self.vane.window_s)?;
        self.vane
            .calibration
            .validate()
            .map_err(|e| bad("vane.calibration", e.to_string()))?;
        if !(0x40..=0x4F).contains(&self.battery.address) {
            return Err(bad("battery.address", "an INA219 answers at 0x40..=0x4F"));
        }
        positive("battery.shunt_ohms", self.battery.shunt_ohms)?;
        positive("battery.max_current_a", self.battery.max_current_a)?;
        if self.battery.settings().pga().is_none() {
            return Err(bad(
                "battery.max_current_a",
                "max_current_a * shunt_ohms exceeds the INA219's 320 mV",
            ));
        }
        if !matches!(self.battery.bus_range_v, 16 | 32) {
            return Err(bad("battery.bus_range_v", "must be 16 or 32"));
        }
        positive("battery.period_s", self.battery.period_s)?;
        if self.gps.transport == GpsTransport::I2c && self.gps.address == self.vane.address {
            return Err(bad("vane.address", "same address as gps.address"));
        }
        if self.gps.transport == GpsTransport::I2c && self.gps.address == self.battery.address {
            return Err(bad("battery.address", "same address as gps.address"));
        }
        if self.vane.address == self.battery.address {
            return Err(bad("battery.address", "same address as vane.address"));
        }
        finite("rudder.centre_us", self.rudder.centre_us)?;
        finite("rudder.trim_us", self.rudder.trim_us)?;
        positive("rudder.us_per_deg", self.rudder.us_per_deg)?;
        limits("rudder", self.rudder.min_us, self.rudder.max_us)?;
        finite("sail.sheet_in_us", self.sail.sheet_in_us)?;
        finite("sail.sheet_out_us", self.sail.sheet_out_us)?;
        limits("sail", self.sail.min_us, self.sail.max_us)?;
        if !(1000..=2000).contains(&self.rc.human_above_us) {
            return Err(bad("rc.human_above_us", "must be within 1000..=2000 us"));
        }
        if !(20..=2000).contains(&self.rc.timeout_ms) {
            return Err(bad(
                "rc.timeout_ms",
                "must be within 20..=2000 ms (RC frames come every ~20 ms)",
            ));
        }
        let pins = [
            ("rc.gpio", self.rc.gpio),
            ("rudder.gpio", self.rudder.gpio),
            ("sail.gpio", self.sail.gpio),
        ];
        for (i, &(key, pin)) in pins.iter().enumerate() {
            if pin > 27 {
                return Err(bad(key, "the header has BCM GPIO 0..=27"));
            }
            if self.i2c.bus == 1 && matches!(pin, 2 | 3) {
                return Err(bad(key, "GPIO 2 and 3 are the I2C bus 1"));
            }
            if let Some((other, _)) = pins[..i].iter().find(|(_, p)| *p == pin) {
                return Err(bad(key, format!("same pin as {other}")));
            }
        }
        Ok(())
    }
}

fn finite(key: &str, v: f64) -> Result<(), ConfigError> {
    if v.is_finite() {
        Ok(())
    } else {
        Err(bad(key, "must be a finite number"))
    }
}

fn positive(key: &str, v: f64) -> Result<(), ConfigError> {
    if v.is_finite() && v > 0.0 {
        Ok(())
    } else {
        Err(bad(key, "must be a positive number"))
    }
}

fn i2c_address(key: &str, a: u8) -> Result<(), ConfigError> {
    if (0x03..=0x77).contains(&a) {
        Ok(())
    } else {
        Err(bad(key, "7-bit I2C addresses are 0x03..=0x77"))
    }
}

fn port(key: &str, p: &str) -> Result<(), ConfigError> {
    if p.trim().is_empty() {
        Err(bad(key, "must name a serial device"))
    } else {
        Ok(())
    }
}

fn baud(key: &str, b: u32) -> Result<(), ConfigError> {
    if (1200..=4_000_000).contains(&b) {
        Ok(())
    } else {
        Err(bad(key, "must be within 1200..=4000000"))
    }
}

fn limits(servo: &str, min: f64, max: f64) -> Result<(), ConfigError> {
    let range = 500.0..=2500.0;
    if !(min.is_finite() && range.contains(&min)) {
        return Err(bad(
            &format!("{servo}.min_us"),
            "must be within 500..=2500 us",
        ));
    }
    if !(max.is_finite() && range.contains(&max)) {
        return Err(bad(
            &format!("{servo}.max_us"),
            "must be within 500..=2500 us",
        ));
    }
    if min >= max {
        return Err(bad(&format!("{servo}.max_us"), "must be above min_us"));
    }
    Ok(())
}
