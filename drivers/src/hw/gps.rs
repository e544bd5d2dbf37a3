//! The u-blox M8 receiver: its byte stream split into NMEA sentences and UBX frames, the
//! navigation solution taken from UBX NAV-PVT or, failing that, from NMEA epochs, position
//! jumps caught, the UBX configuration handshake, and the I2C (DDC) transport.
//!
//! Layers, from the bytes up:
//! - [`GpsStream`]: bytes (possibly with garbage) to [`GpsPacket`]s;
//! - [`NavPvt`]: the receiver's own solution, the primary source (the configuration asks
//!   for it on the port it configures with CFG-PRT);
//! - [`FixAssembler`]: checked NMEA sentences joined by UTC time into [`Solution`]s, the
//!   fallback while no NAV-PVT comes (for [`GpsReceiver::PVT_HOLD_S`]);
//! - [`JumpDetector`]: refuses positions that moved further than the boat can;
//! - [`GpsReceiver`]: all of the above plus the configuration [`Handshake`] and the
//!   [`GpsStats`]; fed by [`UbloxDdc`] (I2C) or by a serial port (bytes in, bytes out).

use embedded_hal::i2c::I2c;

use super::handshake::{Handshake, HandshakeState, Step};
use super::nmea::{Date, NmeaError, Sentence, UtcTime};
use super::ubx::{self, Ack, UbxError, UbxPort};
use crate::boat::GpsFix;

pub use super::epoch::FixAssembler;
pub use super::gps_stream::{GpsPacket, GpsStream};
pub use super::jump::{JumpDetector, JumpVerdict};
pub use super::nav_pvt::NavPvt;
pub use super::solution::{Solution, SolutionSource};

/// Counters of what came out of the receiver.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct GpsStats {
    /// Sentences that passed their checksum and parsed.
    pub sentences: u64,
    /// Sentences dropped for a bad checksum.
    pub checksum_errors: u64,
    /// Sentences dropped for other faults (framing, fields).
    pub malformed: u64,
    /// Well-formed sentences Windward does not read (proprietary, non-standard addresses).
    pub unsupported: u64,
    /// NAV-PVT solutions decoded.
    pub nav_pvt: u64,
    /// UBX frames decoded.
    pub ubx_frames: u64,
    /// UBX frames dropped (checksum, length, a NAV-PVT out of range).
    pub ubx_errors: u64,
    /// Fixes refused as position jumps.
    pub jumps: u64,
    /// Times the jump detector gave in and took a new reference.
    pub reanchors: u64,
    /// Bytes that belonged to nothing.
    pub garbage_bytes: u64,
}

/// Settings of a [`GpsReceiver`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GpsReceiverSettings {
    /// Jump threshold, m.
    pub jump_threshold: f64,
    /// Jumps in a row after which a fix is accepted anyway.
    pub reanchor_after: u32,
    /// Measurement period sent in CFG-RATE, ms.
    pub meas_rate_ms: u16,
    /// Time to wait for each ACK, s.
    pub ack_timeout: f64,
    /// Attempts per configuration message.
    pub ack_attempts: u32,
    /// The receiver port Windward is connected to, configured by CFG-PRT.
    pub port: UbxPort,
}

impl Default for GpsReceiverSettings {
    fn default() -> Self {
        Self {
            jump_threshold: 15.0,
            reanchor_after: 5,
            meas_rate_ms: 200,
            ack_timeout: 1.0,
            ack_attempts: 3,
            port: UbxPort::Ddc {
                address: DDC_ADDRESS,
            },
        }
    }
}

/// The whole GPS pipeline, transport-free: feed it bytes with [`GpsReceiver::push_bytes`],
/// send what [`GpsReceiver::poll_transmit`] returns, read [`GpsReceiver::latest_fix`].
#[derive(Debug, Clone)]
pub struct GpsReceiver {
    settings: GpsReceiverSettings,
    stream: GpsStream,
    packets: Vec<GpsPacket>,
    assembler: FixAssembler,
    jumps: JumpDetector,
    config: Option<Handshake<(u8, u8)>>,
    stats: GpsStats,
    latest: Option<Solution>,
    last_sentence: Option<f64>,
    last_pvt: Option<f64>,
    utc: (Option<Date>, Option<UtcTime>),
}

impl GpsReceiver {
    /// NMEA solutions are set aside for this long, s, after a NAV-PVT: the receiver's own
    /// solution is the primary source, NMEA the fallback when it stops.
    pub const PVT_HOLD_S: f64 = 2.0;

    /// A receiver with the given settings, not yet configuring.
    pub fn new(settings: GpsReceiverSettings) -> Self {
        Self {
            settings,
            stream: GpsStream::new(),
            packets: Vec::new(),
            assembler: FixAssembler::new(),
            jumps: JumpDetector::new(settings.jump_threshold, settings.reanchor_after),
            config: None,
            stats: GpsStats::default(),
            latest: None,
            last_sentence: None,
            last_pvt: None,
            utc: (None, None),
        }
    }

    /// Starts (or restarts) the UBX configuration: port, message set then rate, each
    /// acknowledged.
    pub fn start_configuration(&mut self) -> Result<(), UbxError> {
        let steps = ubx::black_python_config(self.settings.meas_rate_ms, self.settings.port)
            .into_iter()
            .map(|f| {
                Ok(Step {
                    ack: f.key(),
                    bytes: f.encode()?,
                })
            })
            .collect::<Result<Vec<_>, UbxError>>()?;
        self.config = Some(Handshake::new(
            steps,
            self.settings.ack_timeout,
            self.settings.ack_attempts,
        ));
        Ok(())
    }

    /// The configuration's state (`None` if never started).
    pub fn configuration(&self) -> Option<HandshakeState> {
        self.config.as_ref().map(Handshake::state)
    }

    /// Bytes to send to the receiver now, if any.
    pub fn poll_transmit(&mut self, now: f64) -> Option<Vec<u8>> {
        self.config.as_mut()?.poll(now).map(<[u8]>::to_vec)
    }

    /// Forgets partial input (call after reopening the transport).
    pub fn reset_stream(&mut self) {
        self.stream.reset();
    }

    /// Judges a solution; returns whether it was accepted as the latest.
    fn offer(&mut self, s: Solution) -> bool {
        match self.jumps.check_solution(&s) {
            JumpVerdict::Accepted => {}
            JumpVerdict::Reanchored { .. } => self.stats.reanchors += 1,
            JumpVerdict::Jump { .. } => {
                self.stats.jumps += 1;
                return false;
            }
        }
        if s.fix.quality.has_position() {
            self.assembler.set_last_position((s.fix.lat, s.fix.lon));
        }
        self.latest = Some(s);
        true
    }

    fn set_utc(&mut self, date: Option<Date>, time: Option<UtcTime>) {
        if date.is_some() {
            self.utc.0 = date;
        }
        if time.is_some() {
            self.utc.1 = time;
        }
    }

    /// Feeds bytes received at `now` (s); returns how many fixes were accepted.
    pub fn push_bytes(&mut self, bytes: &[u8], now: f64) -> usize {
        let mut accepted = 0;
        let mut packets = std::mem::take(&mut self.packets);
        for &b in bytes {
            self.stream.push(b, &mut packets);
            for p in packets.drain(..) {
                accepted += self.packet(p, now);
            }
        }
        self.packets = packets;
        self.stats.garbage_bytes = self.stream.garbage_bytes();
        accepted
    }

    /// Handles one packet; returns how many fixes it made accepted.
    fn packet(&mut self, p: GpsPacket, now: f64) -> usize {
        match p {
            GpsPacket::Nmea(Ok(s)) => {
                if let Sentence::Unsupported { .. } = s {
                    self.stats.unsupported += 1;
                } else {
                    self.stats.sentences += 1;
                }
                self.last_sentence = Some(now);
                let solutions = self.assembler.push(&s, now);
                let (date, time) = self.assembler.utc();
                self.set_utc(date, time);
                let pvt_fresh = self.last_pvt.is_some_and(|t| now - t <= Self::PVT_HOLD_S);
                if pvt_fresh {
                    return 0;
                }
                solutions
                    .into_iter()
                    .map(|s| usize::from(self.offer(s)))
                    .sum()
            }
            GpsPacket::Nmea(Err(NmeaError::BadChecksum { .. })) => {
                self.stats.checksum_errors += 1;
                0
            }
            GpsPacket::Nmea(Err(_)) => {
                self.stats.malformed += 1;
                0
            }
            GpsPacket::Ubx(Ok(f)) => {
                self.stats.ubx_frames += 1;
                self.last_sentence = Some(now);
                if let (Some(ack), Some(h)) = (f.ack(), self.config.as_mut()) {
                    match ack {
                        Ack::Ack(k) => h.on_ack(&k),
                        Ack::Nak(k) => h.on_nak(&k),
                    }
                }
                if f.key() != (ubx::CLASS_NAV, ubx::ID_NAV_PVT) {
                    return 0;
                }
                match NavPvt::decode(&f.payload) {
                    Ok(pvt) => {
                        self.stats.nav_pvt += 1;
                        self.last_pvt = Some(now);
                        self.set_utc(pvt.date, pvt.time);
                        let s = pvt.solution(now, self.assembler.last_position());
                        usize::from(self.offer(s))
                    }
                    Err(_) => {
                        self.stats.ubx_errors += 1;
                        0
                    }
                }
            }
            GpsPacket::Ubx(Err(_)) => {
                self.stats.ubx_errors += 1;
                0
            }
        }
    }

    /// The latest accepted fix.
    pub fn latest_fix(&self) -> Option<GpsFix> {
        self.latest.map(|s| s.fix)
    }

    /// The latest accepted solution: the fix with its epoch's UTC time and accuracy.
    pub fn latest_solution(&self) -> Option<Solution> {
        self.latest
    }

    /// When the last good sentence or UBX frame arrived, s (to tell a receiver sending only
    /// garbage).
    pub fn last_sentence_time(&self) -> Option<f64> {
        self.last_sentence
    }

    /// The counters.
    pub fn stats(&self) -> GpsStats {
        self.stats
    }

    /// The latest UTC date and time (NAV-PVT, ZDA, RMC or GGA).
    pub fn utc(&self) -> (Option<Date>, Option<UtcTime>) {
        self.utc
    }
}

/// The default DDC address of u-blox receivers.
pub const DDC_ADDRESS: u8 = 0x42;
/// Register holding the high byte of the number of bytes available.
pub const REG_BYTES_AVAILABLE_HI: u8 = 0xFD;
/// Register holding the low byte.
pub const REG_BYTES_AVAILABLE_LO: u8 = 0xFE;
/// The data stream register.
pub const REG_STREAM: u8 = 0xFF;

/// The u-blox DDC (I2C) port: bytes available at 0xFD/0xFE (big endian), the stream at 0xFF,
/// messages written as they are.
#[derive(Debug)]
pub struct UbloxDdc<I2C> {
    i2c: I2C,
    address: u8,
}

impl<I2C: I2c> UbloxDdc<I2C> {
    /// The port of the receiver at `address` (normally [`DDC_ADDRESS`]).
    pub fn new(i2c: I2C, address: u8) -> Self {
        Self { i2c, address }
    }

    /// Gives the bus back.
    pub fn release(self) -> I2C {
        self.i2c
    }

    /// Bytes waiting in the receiver. 0xFFFF (a bus that reads all ones) counts as none.
    pub fn bytes_available(&mut self) -> Result<u16, I2C::Error> {
        let mut b = [0u8; 2];
        self.i2c
            .write_read(self.address, &[REG_BYTES_AVAILABLE_HI], &mut b)?;
        let n = u16::from_be_bytes(b);
        Ok(if n == 0xFFFF { 0 } else { n })
    }

    /// Reads up to `buf.len()` waiting bytes from the stream; returns how many were read.
    pub fn read(&mut self, buf: &mut [u8]) -> Result<usize, I2C::Error> {
        let n = usize::from(self.bytes_available()?).min(buf.len());
        if n == 0 {
            return Ok(0);
        }
        self.i2c
            .write_read(self.address, &[REG_STREAM], &mut buf[..n])?;
        Ok(n)
    }

    /// Writes a message (UBX or NMEA) to the receiver.
    pub fn write(&mut self, bytes: &[u8]) -> Result<(), I2C::Error> {
        self.i2c.write(self.address, bytes)
    }
}
