//! Supervised devices on a byte link: the GPS and the IMU polled without blocking, their
//! configuration handshakes, their silence timeouts, and reopening after a failure.
//!
//! The transport is anything that implements [`ByteLink`] (a serial port, the u-blox DDC on
//! I2C, a pseudo-terminal); the clock is the caller's (`now`, s), so the same code runs on
//! the boat (wall-clock seconds since start) and on the simulator (simulated seconds). This is
//! the code the Raspberry Pi backend and the hardware-in-the-loop simulator share.
//!
//! A device that fails (its link returns an error, it says nothing valid for its silence
//! timeout) is closed and reopened every `reopen_interval` s; a configuration handshake that
//! fails is reported in [`DeviceStatus::last_error`] but is fatal only through the silence
//! timeout (a receiver that keeps its previous settings is still useful).

use std::fmt::Display;

use thiserror::Error;

use super::config::{GpsConfig, ImuConfig};
use super::gps::{GpsReceiver, GpsReceiverSettings, GpsStats};
use super::handshake::{Handshake, HandshakeState, Step};
use super::xbus::{self, XbusMessage, XbusStream};
use crate::boat::{GpsFix, ImuReading};

/// A byte transport to a device: both calls must return at once.
pub trait ByteLink {
    /// The transport's error.
    type Error: Display;
    /// Sends all of `bytes`.
    fn send(&mut self, bytes: &[u8]) -> Result<(), Self::Error>;
    /// Reads what is waiting, up to `buf.len()` bytes, without blocking; 0 when nothing is.
    fn receive(&mut self, buf: &mut [u8]) -> Result<usize, Self::Error>;
}

/// Why a supervised device was closed (or what its configuration reported).
#[derive(Debug, Clone, PartialEq, Error)]
pub enum DeviceError {
    /// Its transport failed.
    #[error("{0}: {1}")]
    Link(&'static str, String),
    /// It sent nothing usable for too long.
    #[error("{0} silent for {1:.1} s")]
    Silent(&'static str, f64),
    /// It did not acknowledge its configuration.
    #[error("{0} configuration failed at step {1}")]
    Handshake(&'static str, usize),
}

/// The health of one device.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct DeviceStatus {
    /// Whether it is open now.
    pub open: bool,
    /// Times it was opened successfully.
    pub opens: u32,
    /// Times it was closed after a failure.
    pub failures: u32,
    /// The latest failure, if any.
    pub last_error: Option<String>,
}

/// A device that is reopened after failures.
#[derive(Debug)]
pub struct Supervised<T> {
    dev: Option<T>,
    retry_at: f64,
    status: DeviceStatus,
}

impl<T> Default for Supervised<T> {
    fn default() -> Self {
        Self::new()
    }
}

impl<T> Supervised<T> {
    /// A closed device, to be opened at the first [`Supervised::ensure`].
    pub fn new() -> Self {
        Self {
            dev: None,
            retry_at: f64::NEG_INFINITY,
            status: DeviceStatus::default(),
        }
    }

    /// Opens the device if it is closed and its retry time has come; a failed open is
    /// retried `interval` s later.
    pub fn ensure<E: Display>(
        &mut self,
        now: f64,
        interval: f64,
        open: impl FnOnce() -> Result<T, E>,
    ) {
        if self.dev.is_some() || now < self.retry_at {
            return;
        }
        match open() {
            Ok(d) => {
                self.dev = Some(d);
                self.status.open = true;
                self.status.opens += 1;
            }
            Err(e) => {
                self.status.last_error = Some(e.to_string());
                self.retry_at = now + interval;
            }
        }
    }

    /// Closes the device after a failure; it is reopened `interval` s from `now`.
    pub fn fail(&mut self, now: f64, interval: f64, e: &impl Display) {
        self.dev = None;
        self.status.open = false;
        self.status.failures += 1;
        self.status.last_error = Some(e.to_string());
        self.retry_at = now + interval;
    }

    /// Lets the next [`Supervised::ensure`] reopen at once.
    pub fn retry_now(&mut self, now: f64) {
        self.retry_at = now;
    }

    /// Records a problem that does not close the device.
    pub fn report(&mut self, e: &impl Display) {
        self.status.last_error = Some(e.to_string());
    }

    /// The open device.
    pub fn get_mut(&mut self) -> Option<&mut T> {
        self.dev.as_mut()
    }

    /// The health.
    pub fn status(&self) -> &DeviceStatus {
        &self.status
    }
}

struct OpenGps<L> {
    link: L,
    opened_at: f64,
}

/// The u-blox GPS on a [`ByteLink`], supervised: configured at every open, reopened after a
/// failure or when no good sentence came for the silence timeout.
pub struct GpsDevice<L> {
    rx: GpsReceiver,
    dev: Supervised<OpenGps<L>>,
    silence_timeout: f64,
    reopen_interval: f64,
}

impl<L> std::fmt::Debug for GpsDevice<L> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("GpsDevice")
            .field("status", self.dev.status())
            .field("stats", &self.rx.stats())
            .finish_non_exhaustive()
    }
}

impl<L: ByteLink> GpsDevice<L> {
    /// A closed GPS with these receiver settings and timeouts (s).
    pub fn new(settings: GpsReceiverSettings, silence_timeout: f64, reopen_interval: f64) -> Self {
        Self {
            rx: GpsReceiver::new(settings),
            dev: Supervised::new(),
            silence_timeout,
            reopen_interval,
        }
    }

    /// The GPS of a hardware configuration's `[gps]`, reopened every `reopen_interval` s.
    pub fn from_config(gps: &GpsConfig, reopen_interval: f64) -> Self {
        Self::new(
            gps.receiver_settings(),
            gps.silence_timeout_s,
            reopen_interval,
        )
    }

    /// One poll at `now` (s): opens (with `open`) when due, sends the configuration, reads
    /// what is waiting (at most 8 reads of 256 bytes), and checks the silence timeout.
    pub fn poll<E: Display>(&mut self, now: f64, open: impl FnOnce() -> Result<L, E>) {
        let rx = &mut self.rx;
        self.dev
            .ensure(now, self.reopen_interval, || -> Result<_, String> {
                let link = open().map_err(|e| e.to_string())?;
                rx.reset_stream();
                // The frames are built from constants: encoding cannot fail, but stay typed.
                rx.start_configuration()
                    .map_err(|_| DeviceError::Handshake("GPS", 0).to_string())?;
                Ok(OpenGps {
                    link,
                    opened_at: now,
                })
            });
        let Some(dev) = self.dev.get_mut() else {
            return;
        };
        let silence = self.silence_timeout;
        let result = (|| -> Result<(), DeviceError> {
            let link_err = |e: L::Error| DeviceError::Link("GPS", e.to_string());
            while let Some(bytes) = rx.poll_transmit(now) {
                dev.link.send(&bytes).map_err(link_err)?;
            }
            let mut buf = [0u8; 256];
            for _ in 0..8 {
                let n = dev.link.receive(&mut buf).map_err(link_err)?;
                if n == 0 {
                    break;
                }
                rx.push_bytes(&buf[..n], now);
            }
            let last = rx
                .last_sentence_time()
                .unwrap_or(dev.opened_at)
                .max(dev.opened_at);
            if now - last > silence {
                return Err(DeviceError::Silent("GPS", now - last));
            }
            Ok(())
        })();
        if let Err(e) = result {
            self.dev.fail(now, self.reopen_interval, &e);
        } else if let Some(HandshakeState::Failed { step, .. }) = rx.configuration() {
            self.dev.report(&DeviceError::Handshake("GPS", step));
        }
    }

    /// The latest accepted fix.
    pub fn latest_fix(&self) -> Option<GpsFix> {
        self.rx.latest_fix()
    }

    /// The receiver (counters, configuration state, UTC).
    pub fn receiver(&self) -> &GpsReceiver {
        &self.rx
    }

    /// The receiver's counters.
    pub fn stats(&self) -> GpsStats {
        self.rx.stats()
    }

    /// The health.
    pub fn status(&self) -> &DeviceStatus {
        self.dev.status()
    }

    /// The open link, if any (the I2C backend reads through it).
    pub fn link_mut(&mut self) -> Option<&mut L> {
        self.dev.get_mut().map(|d| &mut d.link)
    }
}

struct OpenImu<L> {
    link: L,
    stream: XbusStream,
    handshake: Handshake<u8>,
    opened_at: f64,
    last_sample: Option<f64>,
}

/// The Xsens MTi on a [`ByteLink`], supervised: configured at every open and after its
/// WakeUp, reopened after a failure or when no valid sample came for the silence timeout.
pub struct ImuDevice<L> {
    dev: Supervised<OpenImu<L>>,
    reading: Option<ImuReading>,
    output_hz: u16,
    silence_timeout: f64,
    reopen_interval: f64,
    samples: u64,
}

impl<L> std::fmt::Debug for ImuDevice<L> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("ImuDevice")
            .field("status", self.dev.status())
            .field("samples", &self.samples)
            .finish_non_exhaustive()
    }
}

/// The MTi's configuration handshake at `hz`: GoToConfig, SetOutputConfiguration,
/// GoToMeasurement, each acknowledged within 1 s, 3 attempts.
pub fn imu_handshake(hz: u16) -> Result<Handshake<u8>, DeviceError> {
    let steps = xbus::configuration_sequence(hz)
        .into_iter()
        .map(|(f, ack)| {
            f.encode()
                .map(|bytes| Step { bytes, ack })
                .map_err(|_| DeviceError::Handshake("IMU", 0))
        })
        .collect::<Result<Vec<_>, _>>()?;
    Ok(Handshake::new(steps, 1.0, 3))
}

impl<L: ByteLink> ImuDevice<L> {
    /// A closed IMU configured for `output_hz`, with these timeouts (s).
    pub fn new(output_hz: u16, silence_timeout: f64, reopen_interval: f64) -> Self {
        Self {
            dev: Supervised::new(),
            reading: None,
            output_hz,
            silence_timeout,
            reopen_interval,
            samples: 0,
        }
    }

    /// The IMU of a hardware configuration's `[imu]`, reopened every `reopen_interval` s.
    pub fn from_config(imu: &ImuConfig, reopen_interval: f64) -> Self {
        Self::new(imu.output_hz, imu.silence_timeout_s, reopen_interval)
    }

    /// One poll at `now` (s): opens (with `open`) when due, runs the configuration, reads
    /// what is waiting (at most 8 reads of 512 bytes), and checks the silence timeout.
    pub fn poll<E: Display>(&mut self, now: f64, open: impl FnOnce() -> Result<L, E>) {
        let hz = self.output_hz;
        self.dev
            .ensure(now, self.reopen_interval, || -> Result<_, String> {
                let link = open().map_err(|e| e.to_string())?;
                Ok(OpenImu {
                    link,
                    stream: XbusStream::new(),
                    handshake: imu_handshake(hz).map_err(|e| e.to_string())?,
                    opened_at: now,
                    last_sample: None,
                })
            });
        let Some(dev) = self.dev.get_mut() else {
            return;
        };
        let reading = &mut self.reading;
        let samples = &mut self.samples;
        let silence = self.silence_timeout;
        let result = (|| -> Result<(), DeviceError> {
            let link_err = |e: L::Error| DeviceError::Link("IMU", e.to_string());
            if let Some(bytes) = dev.handshake.poll(now) {
                dev.link.send(bytes).map_err(link_err)?;
            }
            let mut buf = [0u8; 512];
            for _ in 0..8 {
                let n = dev.link.receive(&mut buf).map_err(link_err)?;
                if n == 0 {
                    break;
                }
                for frame in dev.stream.push(&buf[..n]).into_iter().flatten() {
                    match XbusMessage::from_frame(&frame) {
                        Ok(XbusMessage::Ack(mid)) => dev.handshake.on_ack(&mid),
                        Ok(XbusMessage::MtData2(d)) => {
                            if let Some(r) = d.to_reading(now) {
                                *reading = Some(r);
                                *samples += 1;
                                dev.last_sample = Some(now);
                            }
                        }
                        Ok(XbusMessage::WakeUp) => {
                            // The MTi restarted: configure it again.
                            dev.handshake = imu_handshake(hz)?;
                        }
                        Ok(XbusMessage::Error(_) | XbusMessage::Other(_)) | Err(_) => {}
                    }
                }
            }
            // Configuring takes a moment: the silence clock starts at the open.
            let last = dev.last_sample.unwrap_or(dev.opened_at);
            if now - last > silence {
                return Err(DeviceError::Silent("IMU", now - last));
            }
            Ok(())
        })();
        match result {
            Err(e) => self.dev.fail(now, self.reopen_interval, &e),
            Ok(()) => {
                if let Some(HandshakeState::Failed { step, .. }) =
                    self.dev.get_mut().map(|d| d.handshake.state())
                {
                    self.dev.report(&DeviceError::Handshake("IMU", step));
                }
            }
        }
    }

    /// The latest valid sample.
    pub fn latest(&self) -> Option<ImuReading> {
        self.reading
    }

    /// Valid samples received so far.
    pub fn samples(&self) -> u64 {
        self.samples
    }

    /// The health.
    pub fn status(&self) -> &DeviceStatus {
        self.dev.status()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::hw::nmea;
    use std::cell::RefCell;
    use std::collections::VecDeque;
    use std::rc::Rc;

    /// A link whose incoming bytes the test queues and whose outgoing bytes it reads.
    #[derive(Clone, Default)]
    struct Mock {
        inbox: Rc<RefCell<VecDeque<u8>>>,
        sent: Rc<RefCell<Vec<u8>>>,
        broken: Rc<RefCell<bool>>,
    }

    impl ByteLink for Mock {
        type Error = &'static str;
        fn send(&mut self, bytes: &[u8]) -> Result<(), &'static str> {
            self.sent.borrow_mut().extend_from_slice(bytes);
            Ok(())
        }
        fn receive(&mut self, buf: &mut [u8]) -> Result<usize, &'static str> {
            if *self.broken.borrow() {
                return Err("unplugged");
            }
            let mut q = self.inbox.borrow_mut();
            let n = q.len().min(buf.len());
            for b in buf.iter_mut().take(n) {
                *b = q.pop_front().unwrap_or(0);
            }
            Ok(n)
        }
    }

    fn gga(utc: &str) -> String {
        nmea::with_checksum(&format!(
            "$GPGGA,{utc},5057.45000,N,00121.88200,W,1,08,1.0,10.0,M,47.0,M,,"
        ))
    }

    #[test]
    fn a_gps_is_configured_read_and_reopened_after_silence() {
        let m = Mock::default();
        let mut gps: GpsDevice<Mock> = GpsDevice::new(GpsReceiverSettings::default(), 3.0, 2.0);
        gps.poll(0.0, || Ok::<_, &str>(m.clone()));
        assert_eq!(gps.status().opens, 1);
        assert!(
            !m.sent.borrow().is_empty(),
            "the first CFG message goes out"
        );
        // An NMEA epoch is complete when the next one begins.
        m.inbox.borrow_mut().extend(gga("120000.00").bytes());
        m.inbox.borrow_mut().extend(gga("120000.20").bytes());
        gps.poll(0.1, || Ok::<_, &str>(m.clone()));
        assert!(gps.latest_fix().is_some());
        // Silent past the timeout: closed, then reopened after the interval.
        gps.poll(3.2, || Ok::<_, &str>(m.clone()));
        assert!(!gps.status().open);
        assert!(
            gps.status()
                .last_error
                .as_deref()
                .unwrap_or("")
                .contains("silent")
        );
        gps.poll(4.0, || Ok::<_, &str>(m.clone()));
        assert!(!gps.status().open, "not before the reopen interval");
        gps.poll(5.3, || Ok::<_, &str>(m.clone()));
        assert_eq!((gps.status().open, gps.status().opens), (true, 2));
    }

    #[test]
    fn a_link_error_closes_and_a_failed_open_is_retried() {
        let m = Mock::default();
        let mut imu: ImuDevice<Mock> = ImuDevice::new(20, 2.0, 1.0);
        imu.poll(0.0, || Ok::<_, &str>(m.clone()));
        *m.broken.borrow_mut() = true;
        imu.poll(0.1, || Ok::<_, &str>(m.clone()));
        let s = imu.status().clone();
        assert_eq!((s.open, s.failures), (false, 1));
        assert_eq!(s.last_error.as_deref(), Some("IMU: unplugged"));
        imu.poll(1.2, || Err::<Mock, _>("no such device"));
        assert_eq!(imu.status().last_error.as_deref(), Some("no such device"));
        *m.broken.borrow_mut() = false;
        imu.poll(2.3, || Ok::<_, &str>(m.clone()));
        assert_eq!((imu.status().open, imu.status().opens), (true, 2));
    }
}
