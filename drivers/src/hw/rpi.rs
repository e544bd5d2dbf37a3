//! The Black Python on a Raspberry Pi: [`PiBoat`], the [`Boat`] backed by rppal (I2C, PWM,
//! GPIO) and serialport.
//!
//! [`PiBoat::open`] opens the servos and the RC selector (failing if it cannot: without them
//! there is no boat to drive) and tries the sensors. Each call of [`Boat::readings`] polls the
//! sensors without blocking. A sensor that fails (a bus error, a serial port that vanished, no
//! valid data for its silence timeout, a configuration handshake that failed) is closed and
//! reopened every `reopen_interval_s`, without restarting the process; meanwhile its last
//! sample stays in [`Readings`] with its old timestamp (or `None` before the first), which is
//! how the boat interface reports a dead sensor. [`PiBoat::status`] says more.
//!
//! On a machine that is not a Raspberry Pi every open fails (rppal's `UnknownModel`, or a
//! missing device): [`PiBoat::open`] returns the error.

use std::sync::{Arc, Mutex, PoisonError};
use std::time::{Duration, Instant};

use embedded_hal::delay::DelayNs;
use rppal::gpio::{Gpio, InputPin, OutputPin, Trigger};
use rppal::i2c::I2c;
use rppal::pwm::{Channel, Polarity, Pwm};
use thiserror::Error;

use super::config::{ConfigError, GpsTransport, HwConfig};
pub use super::device::DeviceStatus;
use super::device::{ByteLink, DeviceError, GpsDevice, ImuDevice, Supervised};
use super::gps::{GpsStats, UbloxDdc};
use super::ina219::{Ina219, Ina219Error};
use super::lsm303d::{Lsm303d, Lsm303dError, MagDataRate, MagScale};
use super::rc::{Edge, RcMux};
use super::serial::SerialLink;
use super::servo::{PulseOutput, Rudder, SailWinch, Servo, ServoError};
use super::vane::{CircularMean, VaneCalibration};
use crate::boat::{BatteryReading, Boat, Commands, Controller, Readings, VaneReading};

/// The servo frame period, us.
pub const SERVO_PERIOD_US: u64 = 20_000;

/// Errors of the Raspberry Pi backend.
#[derive(Debug, Error)]
pub enum PiError {
    /// The configuration is invalid.
    #[error(transparent)]
    Config(#[from] ConfigError),
    /// GPIO (pins, interrupts, software PWM).
    #[error("GPIO: {0}")]
    Gpio(#[from] rppal::gpio::Error),
    /// Hardware PWM.
    #[error("PWM: {0}")]
    Pwm(#[from] rppal::pwm::Error),
    /// The I2C bus.
    #[error("I2C: {0}")]
    I2c(#[from] rppal::i2c::Error),
    /// A serial port.
    #[error("serial: {0}")]
    Serial(#[from] serialport::Error),
    /// Reading or writing a serial port.
    #[error("serial I/O: {0}")]
    Io(#[from] std::io::Error),
    /// The wind vane's magnetometer.
    #[error("wind vane: {0}")]
    Vane(#[from] Lsm303dError<rppal::i2c::Error>),
    /// The battery monitor.
    #[error("battery monitor: {0}")]
    Battery(#[from] Ina219Error<rppal::i2c::Error>),
    /// A servo output.
    #[error("servo: {0}")]
    Servo(#[from] ServoError<PulseError>),
    /// A supervised device (GPS, IMU) failed.
    #[error(transparent)]
    Device(#[from] DeviceError),
}

/// An error of a [`PiPulse`].
#[derive(Debug, Error)]
pub enum PulseError {
    /// Hardware PWM.
    #[error("PWM: {0}")]
    Pwm(rppal::pwm::Error),
    /// Software PWM.
    #[error("GPIO: {0}")]
    Gpio(rppal::gpio::Error),
}

/// A servo signal on the Pi: the hardware PWM where the pin has it (GPIO 12 and 18 on PWM0,
/// 13 and 19 on PWM1, with the `pwm-2chan` overlay), rppal's software PWM otherwise.
#[derive(Debug)]
pub enum PiPulse {
    /// A hardware PWM channel.
    Hardware(Pwm),
    /// Software PWM on an output pin.
    Software(OutputPin),
}

fn us(us: f64) -> Duration {
    Duration::from_nanos((us.max(0.0) * 1000.0).round() as u64)
}

impl PiPulse {
    /// Opens the signal on BCM `gpio`, starting with a pulse of `initial_us`: hardware PWM if
    /// the pin has a channel and it opens, software PWM otherwise.
    pub fn open(gpio: u8, initial_us: f64) -> Result<Self, PiError> {
        let channel = match gpio {
            12 | 18 => Some(Channel::Pwm0),
            13 | 19 => Some(Channel::Pwm1),
            _ => None,
        };
        let period = Duration::from_micros(SERVO_PERIOD_US);
        if let Some(Ok(p)) =
            channel.map(|ch| Pwm::with_period(ch, period, us(initial_us), Polarity::Normal, true))
        {
            return Ok(Self::Hardware(p));
        }
        let mut pin = Gpio::new()?.get(gpio)?.into_output_low();
        pin.set_pwm(period, us(initial_us))?;
        Ok(Self::Software(pin))
    }
}

impl PulseOutput for PiPulse {
    type Error = PulseError;
    fn set_pulse_us(&mut self, pulse: f64) -> Result<(), PulseError> {
        match self {
            Self::Hardware(p) => p.set_pulse_width(us(pulse)).map_err(PulseError::Pwm),
            Self::Software(pin) => pin
                .set_pwm(Duration::from_micros(SERVO_PERIOD_US), us(pulse))
                .map_err(PulseError::Gpio),
        }
    }
}

/// A blocking delay on the thread (for the servo self-test).
#[derive(Debug, Default, Clone, Copy)]
pub struct StdDelay;

impl DelayNs for StdDelay {
    fn delay_ns(&mut self, ns: u32) {
        std::thread::sleep(Duration::from_nanos(u64::from(ns)));
    }
}

/// The wind vane's magnetometer on its own, for the calibration routine
/// (`autopilot calibrate wind-vane` feeds [`super::vane::VaneCalibrator`] with
/// [`VaneSensor::sample`]).
#[derive(Debug)]
pub struct VaneSensor {
    mag: Lsm303d<I2c>,
}

impl VaneSensor {
    /// Opens and starts the LSM303D of the config (100 Hz, +-4 gauss, continuous).
    pub fn open(config: &HwConfig) -> Result<Self, PiError> {
        let i2c = I2c::with_bus(config.i2c.bus)?;
        let mut mag = Lsm303d::new(i2c, config.vane.address);
        mag.init(MagDataRate::Hz100, MagScale::Gauss4)?;
        Ok(Self { mag })
    }

    /// One sample, gauss, `[x, y, z]`.
    pub fn sample(&mut self) -> Result<[f64; 3], PiError> {
        Ok(self.mag.read_gauss()?)
    }
}

/// The health of every device.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct PiStatus {
    /// GPS.
    pub gps: DeviceStatus,
    /// GPS counters (checksums, jumps, ...).
    pub gps_stats: GpsStats,
    /// IMU.
    pub imu: DeviceStatus,
    /// Wind vane.
    pub vane: DeviceStatus,
    /// Battery monitor.
    pub battery: DeviceStatus,
    /// The latest servo failure, if any.
    pub servo_error: Option<String>,
    /// RC selector pulses refused as glitches.
    pub rc_glitches: u64,
}

/// The GPS's transport on the Pi.
enum GpsLink {
    I2c(UbloxDdc<I2c>),
    Serial(SerialLink),
}

impl ByteLink for GpsLink {
    type Error = PiError;
    fn send(&mut self, bytes: &[u8]) -> Result<(), PiError> {
        match self {
            Self::I2c(d) => Ok(d.write(bytes)?),
            Self::Serial(p) => Ok(p.send(bytes)?),
        }
    }
    fn receive(&mut self, buf: &mut [u8]) -> Result<usize, PiError> {
        match self {
            Self::I2c(d) => Ok(d.read(buf)?),
            Self::Serial(p) => Ok(p.receive(buf)?),
        }
    }
}

struct VaneDev {
    sensor: VaneSensor,
}

struct BatteryDev {
    ina: Ina219<I2c>,
    next_at: f64,
}

/// The RC selector: an interrupt on the channel pin feeding an [`RcMux`].
struct RcInput {
    mux: Arc<Mutex<RcMux>>,
    _pin: InputPin,
}

/// The Black Python on a Raspberry Pi.
pub struct PiBoat {
    config: HwConfig,
    start: Instant,
    rudder: Rudder<PiPulse>,
    sail: SailWinch<PiPulse>,
    rc: RcInput,
    gps: GpsDevice<GpsLink>,
    imu: ImuDevice<SerialLink>,
    vane: Supervised<VaneDev>,
    battery: Supervised<BatteryDev>,
    vane_mean: CircularMean,
    vane_reading: Option<VaneReading>,
    battery_reading: Option<BatteryReading>,
    servo_error: Option<String>,
}

impl std::fmt::Debug for PiBoat {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("PiBoat")
            .field("config", &self.config)
            .field("status", &self.status())
            .finish_non_exhaustive()
    }
}

impl PiBoat {
    /// Validates the config, opens the servos (rudder centred, sheet half out) and the RC
    /// selector, and tries every sensor once.
    pub fn open(config: HwConfig) -> Result<Self, PiError> {
        config.validate()?;
        let start = Instant::now();
        let rudder_map = config.rudder.map();
        let rudder_limits = config.rudder.limits();
        let rudder_out = PiPulse::open(
            config.rudder.gpio,
            rudder_limits.clamp(rudder_map.pulse(0.0)),
        )?;
        let sail_map = config.sail.map();
        let sail_limits = config.sail.limits();
        let sail_out = PiPulse::open(config.sail.gpio, sail_limits.clamp(sail_map.pulse(0.5)))?;
        let rc = Self::open_rc(&config, start)?;
        let mut boat = Self {
            start,
            rudder: Rudder {
                servo: Servo::new(rudder_out, rudder_limits),
                map: rudder_map,
            },
            sail: SailWinch {
                servo: Servo::new(sail_out, sail_limits),
                map: sail_map,
            },
            rc,
            gps: GpsDevice::from_config(&config.gps, config.reopen_interval_s),
            imu: ImuDevice::from_config(&config.imu, config.reopen_interval_s),
            vane: Supervised::new(),
            battery: Supervised::new(),
            vane_mean: CircularMean::new(config.vane.window_s),
            vane_reading: None,
            battery_reading: None,
            servo_error: None,
            config,
        };
        boat.poll();
        Ok(boat)
    }

    fn open_rc(config: &HwConfig, clock: Instant) -> Result<RcInput, PiError> {
        let mux = Arc::new(Mutex::new(RcMux::new(config.rc.settings())));
        let mut pin = Gpio::new()?.get(config.rc.gpio)?.into_input();
        let shared = Arc::clone(&mux);
        // Kernel timestamps (since boot) are mapped onto our clock by the smallest offset
        // seen: the callback runs after the edge, never before.
        let mut offset: Option<i128> = None;
        pin.set_async_interrupt(Trigger::Both, None, move |event| {
            let now = clock.elapsed().as_micros() as i128;
            let ts = event.timestamp.as_micros() as i128;
            let o = offset.map_or(now - ts, |o| o.min(now - ts));
            offset = Some(o);
            let t = (ts + o).max(0) as u64;
            let edge = match event.trigger {
                Trigger::RisingEdge => Edge::Rising,
                Trigger::FallingEdge => Edge::Falling,
                _ => return,
            };
            shared
                .lock()
                .unwrap_or_else(PoisonError::into_inner)
                .edge(edge, t);
        })?;
        Ok(RcInput { mux, _pin: pin })
    }

    /// Seconds since the boat was opened.
    pub fn now(&self) -> f64 {
        self.start.elapsed().as_secs_f64()
    }

    /// The configuration in use.
    pub fn config(&self) -> &HwConfig {
        &self.config
    }

    /// The GPS receiver's state: its latest fix and UTC time (the signing clock follows it).
    pub fn gps_receiver(&self) -> &super::gps::GpsReceiver {
        self.gps.receiver()
    }

    /// The selector channel's latest valid pulse, us.
    pub fn rc_selector_us(&self) -> Option<u16> {
        let now_us = self.start.elapsed().as_micros() as u64;
        self.rc
            .mux
            .lock()
            .unwrap_or_else(PoisonError::into_inner)
            .pulse_width(now_us)
            .and_then(|w| u16::try_from(w).ok())
    }

    /// Who is in control (the selector's state).
    pub fn controller(&self) -> Controller {
        // The interrupt callback maps edges onto the same clock (`start`).
        let now_us = self.start.elapsed().as_micros() as u64;
        self.rc
            .mux
            .lock()
            .unwrap_or_else(PoisonError::into_inner)
            .controller(now_us)
    }

    /// The health of every device.
    pub fn status(&self) -> PiStatus {
        PiStatus {
            gps: self.gps.status().clone(),
            gps_stats: self.gps.stats(),
            imu: self.imu.status().clone(),
            vane: self.vane.status().clone(),
            battery: self.battery.status().clone(),
            servo_error: self.servo_error.clone(),
            rc_glitches: self
                .rc
                .mux
                .lock()
                .unwrap_or_else(PoisonError::into_inner)
                .glitches(),
        }
    }

    /// The vane calibration in use.
    pub fn vane_calibration(&self) -> VaneCalibration {
        self.config.vane.calibration
    }

    /// Sweeps both servos within their limits (`steps` per leg, `dwell_ms` each); returns the
    /// pulses commanded to the rudder and to the sail. Blocks for the sweep.
    pub fn servo_self_test(
        &mut self,
        steps: u32,
        dwell_ms: u32,
    ) -> Result<(Vec<f64>, Vec<f64>), PiError> {
        let mut d = StdDelay;
        let r = self.rudder.servo.self_test(&mut d, steps, dwell_ms)?;
        let s = self.sail.servo.self_test(&mut d, steps, dwell_ms)?;
        self.command(Commands::default());
        Ok((r, s))
    }

    /// Polls every sensor once, without blocking; reopens the ones whose retry time came.
    pub fn poll(&mut self) {
        let now = self.now();
        self.poll_gps(now);
        self.poll_imu(now);
        self.poll_vane(now);
        self.poll_battery(now);
    }

    fn poll_gps(&mut self, now: f64) {
        let cfg = &self.config;
        self.gps.poll(now, || -> Result<GpsLink, PiError> {
            Ok(match cfg.gps.transport {
                GpsTransport::I2c => {
                    GpsLink::I2c(UbloxDdc::new(I2c::with_bus(cfg.i2c.bus)?, cfg.gps.address))
                }
                GpsTransport::Serial => {
                    GpsLink::Serial(SerialLink::open(&cfg.gps.serial_port, cfg.gps.serial_baud)?)
                }
            })
        });
    }

    fn poll_imu(&mut self, now: f64) {
        let cfg = &self.config;
        self.imu
            .poll(now, || SerialLink::open(&cfg.imu.port, cfg.imu.baud));
    }

    fn poll_vane(&mut self, now: f64) {
        let iv = self.config.reopen_interval_s;
        let cfg = &self.config;
        let mean = &mut self.vane_mean;
        self.vane.ensure(now, iv, || -> Result<VaneDev, PiError> {
            mean.clear();
            Ok(VaneDev {
                sensor: VaneSensor::open(cfg)?,
            })
        });
        let Some(dev) = self.vane.get_mut() else {
            return;
        };
        match dev.sensor.sample() {
            Ok(s) => {
                mean.push(now, cfg.vane.calibration.apparent_wind_angle(s));
                if let Some(awa) = mean.mean() {
                    self.vane_reading = Some(VaneReading {
                        time: now,
                        apparent_wind_angle: awa,
                        apparent_wind_speed: None,
                    });
                }
            }
            Err(e) => self.vane.fail(now, iv, &e),
        }
    }

    fn poll_battery(&mut self, now: f64) {
        let iv = self.config.reopen_interval_s;
        let cfg = &self.config;
        self.battery
            .ensure(now, iv, || -> Result<BatteryDev, PiError> {
                let mut ina = Ina219::new(
                    I2c::with_bus(cfg.i2c.bus)?,
                    cfg.battery.address,
                    cfg.battery.settings(),
                );
                ina.init()?;
                Ok(BatteryDev { ina, next_at: now })
            });
        let Some(dev) = self.battery.get_mut() else {
            return;
        };
        if now < dev.next_at {
            return;
        }
        dev.next_at = now + cfg.battery.period_s;
        match dev.ina.read() {
            Ok(m) => self.battery_reading = Some(m.to_reading(now)),
            // A chip that lost its calibration is reopened (and so recalibrated) at once.
            Err(e) => {
                let retry = matches!(e, Ina219Error::NotCalibrated);
                self.battery.fail(now, iv, &PiError::from(e));
                if retry {
                    self.battery.retry_now(now);
                }
            }
        }
    }
}

impl Boat for PiBoat {
    fn readings(&mut self) -> Readings {
        self.poll();
        Readings {
            time: self.now(),
            gps: self.gps.latest_fix(),
            imu: self.imu.latest(),
            vane: self.vane_reading,
            battery: self.battery_reading,
            control: self.controller(),
            rc_selector_us: self.rc_selector_us(),
            obstacles: Vec::new(),
        }
    }

    fn command(&mut self, commands: Commands) {
        let c = commands.clamped();
        let r = self.rudder.set_angle(c.rudder_deg);
        let s = self.sail.set_sheet(c.sheet);
        if let Err(e) = r.and(s) {
            self.servo_error = Some(e.to_string());
        }
    }
}
