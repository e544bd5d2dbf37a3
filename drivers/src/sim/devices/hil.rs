//! The simulated boat with its GPS and IMU on the real drivers (feature `serial`): hardware
//! in the loop, as ArduPilot's SITL feeds its real GPS driver.
//!
//! [`HilBoat`] steps the [`Simulator`]; its GPS and IMU samples go to the emulated u-blox M8
//! and Xsens MTi-3 ([`super::ublox`], [`super::xsens`]), whose bytes go out on
//! pseudo-terminals ([`super::pty`]) at the paths the hardware configuration names
//! (`gps.serial_port`, `imu.port`). The readings' GPS fix and IMU sample come back through
//! the serial drivers the boat runs (`hw::device`: configuration handshakes, silence
//! timeouts, reopening); the vane, battery, RC selector and camera come from the simulator
//! directly.
//!
//! Everything runs on the simulator's clock: the drivers are polled with the simulated time
//! (their fixes are stamped when their bytes are read, up to one control period after the
//! simulator sampled them, as on the boat). While a driver has its port closed the device's
//! output is lost, as a UART's is; [`HilBoat::unplug`] and [`HilBoat::plug_in`] pull the
//! device's cable out and put it back (it restarts with its power-up defaults).

use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::sync::atomic::{AtomicU64, Ordering};
use std::time::{Duration, Instant};

use thiserror::Error;

use super::pty::{Pty, PtyError};
use super::ublox::UbloxM8;
use super::xsens::XsensMti3;
use crate::boat::{Boat, Commands, Readings};
use crate::hw::config::{ConfigError, GpsTransport, HwConfig};
use crate::hw::device::{ByteLink, DeviceStatus, GpsDevice, ImuDevice};
use crate::hw::gps::GpsStats;
use crate::hw::handshake::HandshakeState;
use crate::hw::serial::SerialLink;
use crate::sim::{PHYSICS_STEP, Simulator};

/// Why the hardware-in-the-loop boat could not start.
#[derive(Debug, Error)]
pub enum HilError {
    /// The hardware configuration is invalid or cannot be emulated.
    #[error("hardware.{0}")]
    Config(#[from] ConfigError),
    /// A device's pseudo-terminal could not be made.
    #[error("hardware.{key}: {source}")]
    Pty {
        /// The key naming the device's port.
        key: &'static str,
        /// What failed.
        source: PtyError,
    },
}

/// The longest wall time [`HilBoat::readings`] waits for the bytes the devices sent to reach
/// their drivers (the kernel carries pty bytes asynchronously; on a loaded machine a tick's
/// bytes may still be on their way when the driver polls).
pub const DELIVERY_WAIT: Duration = Duration::from_millis(100);

/// A serial link that counts the bytes its driver read.
struct CountedLink {
    inner: SerialLink,
    received: Arc<AtomicU64>,
}

impl ByteLink for CountedLink {
    type Error = std::io::Error;

    fn send(&mut self, bytes: &[u8]) -> Result<(), std::io::Error> {
        self.inner.send(bytes)
    }

    fn receive(&mut self, buf: &mut [u8]) -> Result<usize, std::io::Error> {
        let n = self.inner.receive(buf)?;
        self.received.fetch_add(n as u64, Ordering::Relaxed);
        Ok(n)
    }
}

/// What one driver has read of what its device sent since the driver last opened its port.
#[derive(Debug, Default)]
struct Delivery {
    received: Arc<AtomicU64>,
    opens: u32,
    sent_base: u64,
    received_base: u64,
    /// The device's pty was replaced since the driver opened: what it sends now cannot reach
    /// the driver's old port, so nothing is waited for until the driver reopens.
    replaced: bool,
}

impl Delivery {
    fn open(&self, link: SerialLink) -> CountedLink {
        CountedLink {
            inner: link,
            received: Arc::clone(&self.received),
        }
    }

    /// Takes the counts afresh when the driver has (re)opened its port.
    fn rebase(&mut self, opens: u32, accepted: u64) {
        if opens != self.opens {
            self.opens = opens;
            self.sent_base = accepted;
            self.received_base = self.received.load(Ordering::Relaxed);
            self.replaced = false;
        }
    }

    /// Whether the driver has read everything sent since it opened (or cannot).
    fn caught_up(&self, open: bool, accepted: Option<u64>) -> bool {
        let Some(accepted) = accepted else {
            return true;
        };
        let read = self.received.load(Ordering::Relaxed) - self.received_base;
        !open || self.replaced || read >= accepted.saturating_sub(self.sent_base)
    }
}

/// One of the emulated devices.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum HilDevice {
    /// The u-blox M8.
    Gps,
    /// The Xsens MTi-3.
    Imu,
}

/// How the emulated devices and their drivers stand.
#[derive(Debug, Clone, PartialEq)]
pub struct HilStatus {
    /// The GPS driver's health.
    pub gps: DeviceStatus,
    /// The GPS driver's counters.
    pub gps_stats: GpsStats,
    /// The GPS driver's configuration handshake, if started.
    pub gps_configuration: Option<HandshakeState>,
    /// Navigation solutions the receiver output.
    pub gps_solutions: u64,
    /// The IMU driver's health.
    pub imu: DeviceStatus,
    /// Valid IMU samples the driver decoded.
    pub imu_samples: u64,
    /// MTData2 packets the MTi sent.
    pub imu_packets: u64,
    /// Device bytes lost because no driver read them.
    pub dropped_bytes: u64,
}

impl std::fmt::Display for HilStatus {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let err = |s: &DeviceStatus| s.last_error.clone().unwrap_or_else(|| "none".into());
        write!(
            f,
            "GPS: {} solutions sent, {} sentences and {} UBX frames read, {} checksum errors, \
             opened {} times, {} failures (last: {}), configuration {:?}; IMU: {} packets \
             sent, {} samples read, opened {} times, {} failures (last: {}); {} bytes lost",
            self.gps_solutions,
            self.gps_stats.sentences,
            self.gps_stats.ubx_frames,
            self.gps_stats.checksum_errors,
            self.gps.opens,
            self.gps.failures,
            err(&self.gps),
            self.gps_configuration,
            self.imu_packets,
            self.imu_samples,
            self.imu.opens,
            self.imu.failures,
            err(&self.imu),
            self.dropped_bytes
        )
    }
}

/// The simulated boat whose GPS and IMU are read through the serial drivers.
pub struct HilBoat {
    sim: Simulator,
    hardware: HwConfig,
    utc_start: f64,
    receiver: UbloxM8,
    mti: XsensMti3,
    gps_pty: Option<Pty>,
    imu_pty: Option<Pty>,
    gps: GpsDevice<CountedLink>,
    imu: ImuDevice<CountedLink>,
    gps_delivery: Delivery,
    imu_delivery: Delivery,
    last_gps: f64,
    last_imu: f64,
    pending: f64,
    dropped: u64,
}

impl std::fmt::Debug for HilBoat {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("HilBoat")
            .field("status", &self.status())
            .finish_non_exhaustive()
    }
}

fn open_pty(key: &'static str, path: &str) -> Result<Pty, HilError> {
    Pty::open(Some(Path::new(path))).map_err(|source| HilError::Pty { key, source })
}

impl HilBoat {
    /// The simulator with its GPS and IMU emulated at the ports of `hardware` (the GPS's
    /// transport must be `serial`); the simulation starts at `utc_start` (Unix seconds).
    pub fn open(sim: Simulator, hardware: HwConfig, utc_start: f64) -> Result<Self, HilError> {
        hardware.validate()?;
        if hardware.gps.transport != GpsTransport::Serial {
            return Err(ConfigError {
                key: "gps.transport".into(),
                problem: "must be \"serial\" to run on the simulator's emulated receiver".into(),
            }
            .into());
        }
        if hardware.gps.serial_port == hardware.imu.port {
            return Err(ConfigError {
                key: "imu.port".into(),
                problem: format!("must differ from gps.serial_port ({})", hardware.imu.port),
            }
            .into());
        }
        let gps_pty = open_pty("gps.serial_port", &hardware.gps.serial_port)?;
        let imu_pty = open_pty("imu.port", &hardware.imu.port)?;
        let mut mti = XsensMti3::new();
        let t = sim.time();
        mti.power_up(t);
        Ok(Self {
            gps: GpsDevice::from_config(&hardware.gps, hardware.reopen_interval_s),
            imu: ImuDevice::from_config(&hardware.imu, hardware.reopen_interval_s),
            receiver: UbloxM8::new(utc_start),
            mti,
            gps_pty: Some(gps_pty),
            imu_pty: Some(imu_pty),
            sim,
            hardware,
            utc_start,
            last_gps: f64::NEG_INFINITY,
            last_imu: f64::NEG_INFINITY,
            pending: 0.0,
            dropped: 0,
            gps_delivery: Delivery::default(),
            imu_delivery: Delivery::default(),
        })
    }

    /// The simulator (its ground truth for tests).
    pub fn simulator(&self) -> &Simulator {
        &self.sim
    }

    /// The GPS driver's receiver (its latest solution, counters and configuration).
    pub fn gps_receiver(&self) -> &crate::hw::gps::GpsReceiver {
        self.gps.receiver()
    }

    /// The paths the drivers open: the GPS's and the IMU's.
    pub fn ports(&self) -> (PathBuf, PathBuf) {
        (
            PathBuf::from(&self.hardware.gps.serial_port),
            PathBuf::from(&self.hardware.imu.port),
        )
    }

    /// How the devices and their drivers stand.
    pub fn status(&self) -> HilStatus {
        let dropped = self.dropped
            + [&self.gps_pty, &self.imu_pty]
                .iter()
                .filter_map(|p| p.as_ref().map(Pty::dropped))
                .sum::<u64>();
        HilStatus {
            gps: self.gps.status().clone(),
            gps_stats: self.gps.stats(),
            gps_configuration: self.gps.receiver().configuration(),
            gps_solutions: self.receiver.solutions(),
            imu: self.imu.status().clone(),
            imu_samples: self.imu.samples(),
            imu_packets: self.mti.packets(),
            dropped_bytes: dropped,
        }
    }

    /// Pulls a device's cable out: its pty and link vanish.
    pub fn unplug(&mut self, device: HilDevice) {
        let pty = match device {
            HilDevice::Gps => self.gps_pty.take(),
            HilDevice::Imu => self.imu_pty.take(),
        };
        if let Some(p) = pty {
            self.dropped += p.dropped();
        }
    }

    /// Puts a device's cable back: a new pty at the same path, the device powered up afresh
    /// (its power-up defaults, the MTi's stored output configuration kept).
    pub fn plug_in(&mut self, device: HilDevice) -> Result<(), HilError> {
        let t = self.sim.time();
        match device {
            HilDevice::Gps => {
                self.gps_pty = Some(open_pty("gps.serial_port", &self.hardware.gps.serial_port)?);
                self.gps_delivery.replaced = true;
                self.receiver = UbloxM8::new(self.utc_start);
            }
            HilDevice::Imu => {
                self.imu_pty = Some(open_pty("imu.port", &self.hardware.imu.port)?);
                self.imu_delivery.replaced = true;
                self.mti.power_up(t);
            }
        }
        Ok(())
    }

    /// Runs the simulator for `dt` s, physics step by physics step, handing every new GPS and
    /// IMU sample to its device and the device's bytes to its pty.
    pub fn advance(&mut self, dt: f64) {
        if !(dt.is_finite() && dt > 0.0) {
            return;
        }
        self.pending += dt;
        while self.pending >= PHYSICS_STEP * (1.0 - 1e-9) {
            self.pending -= PHYSICS_STEP;
            self.sim.advance(PHYSICS_STEP);
            self.pump();
        }
    }

    /// Host to device, new samples, device to host.
    fn pump(&mut self) {
        let mut buf = [0u8; 512];
        if let Some(p) = self.gps_pty.as_mut() {
            loop {
                let n = p.read(&mut buf);
                if n == 0 {
                    break;
                }
                self.receiver.receive(&buf[..n]);
            }
        }
        if let Some(p) = self.imu_pty.as_mut() {
            loop {
                let n = p.read(&mut buf);
                if n == 0 {
                    break;
                }
                self.mti.receive(&buf[..n]);
            }
        }
        let r = self.sim.readings();
        if let Some(fix) = r.gps.filter(|f| f.time > self.last_gps) {
            self.last_gps = fix.time;
            self.receiver.epoch(&fix);
        }
        if let Some(s) = r.imu.filter(|s| s.time > self.last_imu) {
            self.last_imu = s.time;
            self.mti.sample(&s);
        }
        let out = self.receiver.take_output();
        match self.gps_pty.as_mut() {
            Some(p) if self.gps.status().open => p.write(&out),
            _ => self.dropped += out.len() as u64,
        }
        let out = self.mti.take_output();
        match self.imu_pty.as_mut() {
            Some(p) if self.imu.status().open => p.write(&out),
            _ => self.dropped += out.len() as u64,
        }
    }
}

impl Boat for HilBoat {
    /// Polls the GPS and IMU drivers at the simulated time; the rest as the simulator says.
    /// The drivers are polled again (at the same simulated time) until they have read what
    /// their devices sent, for at most [`DELIVERY_WAIT`] of wall time.
    fn readings(&mut self) -> Readings {
        let now = self.sim.time();
        let deadline = Instant::now() + DELIVERY_WAIT;
        loop {
            let hw = &self.hardware;
            let (gd, id) = (&self.gps_delivery, &self.imu_delivery);
            self.gps.poll(now, || {
                SerialLink::open(&hw.gps.serial_port, hw.gps.serial_baud).map(|l| gd.open(l))
            });
            self.imu.poll(now, || {
                SerialLink::open(&hw.imu.port, hw.imu.baud).map(|l| id.open(l))
            });
            let gps_sent = self.gps_pty.as_ref().map(Pty::accepted);
            let imu_sent = self.imu_pty.as_ref().map(Pty::accepted);
            let (gps, imu) = (self.gps.status(), self.imu.status());
            self.gps_delivery.rebase(gps.opens, gps_sent.unwrap_or(0));
            self.imu_delivery.rebase(imu.opens, imu_sent.unwrap_or(0));
            let done = self.gps_delivery.caught_up(gps.open, gps_sent)
                && self.imu_delivery.caught_up(imu.open, imu_sent);
            if done || Instant::now() >= deadline {
                break;
            }
            std::thread::sleep(Duration::from_micros(200));
        }
        let mut r = self.sim.readings();
        r.gps = self.gps.latest_fix();
        r.imu = self.imu.latest();
        r
    }

    fn command(&mut self, commands: Commands) {
        self.sim.command(commands);
    }
}
