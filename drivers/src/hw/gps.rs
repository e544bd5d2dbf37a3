//! The u-blox M8 receiver: its byte stream split into NMEA sentences and UBX frames, fixes
//! assembled from the sentences, position jumps caught, the UBX configuration handshake, and
//! the I2C (DDC) transport.
//!
//! Layers, from the bytes up:
//! - [`GpsStream`]: bytes (possibly with garbage) to [`GpsPacket`]s;
//! - [`FixAssembler`]: checked sentences to [`GpsFix`]es;
//! - [`JumpDetector`]: refuses positions that moved further than the boat can;
//! - [`GpsReceiver`]: all of the above plus the configuration [`Handshake`] and the
//!   [`GpsStats`]; fed by [`UbloxDdc`] (I2C) or by a serial port (bytes in, bytes out).

use embedded_hal::i2c::I2c;

use super::handshake::{Handshake, HandshakeState, Step};
use super::nmea::{self, Date, KNOT, NmeaError, Sentence, UtcTime};
use super::ubx::{self, Ack, UbxError, UbxFrame};
use crate::boat::{FixQuality, GpsFix};
use crate::geo::LocalFrame;

/// One unit out of the receiver's byte stream.
#[derive(Debug, Clone, PartialEq)]
pub enum GpsPacket {
    /// An NMEA sentence, or why it was refused.
    Nmea(Result<Sentence, NmeaError>),
    /// A UBX frame, or why it was refused.
    Ubx(Result<UbxFrame, UbxError>),
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum StreamState {
    Idle,
    Nmea,
    UbxSync,
    Ubx,
}

/// Splits the receiver's byte stream into NMEA sentences and UBX frames, skipping garbage.
///
/// An NMEA sentence runs from `$` to the line feed; a byte that cannot belong to one (a
/// control or non-ASCII byte, a new `$`, or more than [`nmea::MAX_SENTENCE_LEN`] bytes) ends
/// it as an error and the scan goes on from that byte. A UBX frame runs from `0xB5 0x62` for
/// the length its header announces.
#[derive(Debug, Clone)]
pub struct GpsStream {
    state: StreamState,
    buf: Vec<u8>,
    garbage: u64,
}

impl Default for GpsStream {
    fn default() -> Self {
        Self::new()
    }
}

impl GpsStream {
    /// An empty stream.
    pub fn new() -> Self {
        Self {
            state: StreamState::Idle,
            buf: Vec::with_capacity(128),
            garbage: 0,
        }
    }

    /// Bytes skipped so far because they belonged to no sentence or frame.
    pub fn garbage_bytes(&self) -> u64 {
        self.garbage
    }

    /// Forgets a partial sentence or frame (after the transport was reopened).
    pub fn reset(&mut self) {
        self.state = StreamState::Idle;
        self.buf.clear();
    }

    fn start(&mut self, b: u8) {
        self.buf.clear();
        match b {
            b'$' => {
                self.buf.push(b);
                self.state = StreamState::Nmea;
            }
            0xB5 => {
                self.buf.push(b);
                self.state = StreamState::UbxSync;
            }
            _ => {
                self.garbage += 1;
                self.state = StreamState::Idle;
            }
        }
    }

    /// Feeds one byte; returns a packet when this byte completed (or broke) one.
    pub fn push(&mut self, b: u8) -> Option<GpsPacket> {
        match self.state {
            StreamState::Idle => {
                self.start(b);
                None
            }
            StreamState::Nmea => match b {
                b'\n' => {
                    self.state = StreamState::Idle;
                    Some(GpsPacket::Nmea(nmea::parse_sentence(&self.buf)))
                }
                b'\r' => {
                    self.buf.push(b);
                    None
                }
                0x20..=0x7e if b != b'$' && self.buf.len() <= nmea::MAX_SENTENCE_LEN => {
                    self.buf.push(b);
                    None
                }
                _ => {
                    let err = if self.buf.len() > nmea::MAX_SENTENCE_LEN {
                        NmeaError::TooLong
                    } else if b == b'$' {
                        NmeaError::NoChecksum
                    } else {
                        NmeaError::NotAscii
                    };
                    self.start(b);
                    Some(GpsPacket::Nmea(Err(err)))
                }
            },
            StreamState::UbxSync => {
                if b == ubx::SYNC[1] {
                    self.buf.push(b);
                    self.state = StreamState::Ubx;
                } else {
                    self.garbage += 1;
                    self.start(b);
                }
                None
            }
            StreamState::Ubx => {
                self.buf.push(b);
                if self.buf.len() == 6 {
                    let len = usize::from(u16::from_le_bytes([self.buf[4], self.buf[5]]));
                    if len > ubx::MAX_PAYLOAD {
                        self.state = StreamState::Idle;
                        return Some(GpsPacket::Ubx(Err(UbxError::TooLong(len))));
                    }
                }
                if self.buf.len() >= 8 {
                    let len = usize::from(u16::from_le_bytes([self.buf[4], self.buf[5]]));
                    if self.buf.len() == 8 + len {
                        self.state = StreamState::Idle;
                        return Some(GpsPacket::Ubx(UbxFrame::decode(&self.buf)));
                    }
                }
                None
            }
        }
    }

    /// Feeds many bytes, collecting the packets.
    pub fn push_all(&mut self, bytes: &[u8]) -> Vec<GpsPacket> {
        bytes.iter().filter_map(|&b| self.push(b)).collect()
    }
}

/// Turns checked sentences into fixes.
///
/// A fix is produced by every GGA (position, quality, satellites), with the speed and course
/// of the latest VTG or RMC if it is at most [`FixAssembler::MOTION_MAX_AGE`] s old (0
/// otherwise). When no GGA has come for [`FixAssembler::GGA_MAX_AGE`] s (or none yet), an RMC
/// produces the fix instead. ZDA and RMC keep the UTC date and time.
///
/// GGA quality maps to [`FixQuality`] as: 0 invalid, 6 dead reckoning, 7 manual and 8
/// simulated to `NoFix`; 1 (and 3, PPS) to `Fix3d` with 4 or more satellites, else `Fix2d`;
/// 2, 4 and 5 (DGPS, RTK) to `Differential`. A fix without a position keeps the last known
/// latitude and longitude (0, 0 before the first), as the simulator does.
#[derive(Debug, Clone, Default)]
pub struct FixAssembler {
    motion: Option<(f64, f64, f64)>,
    last_gga: Option<f64>,
    last_position: Option<(f64, f64)>,
    last_satellites: u8,
    date: Option<Date>,
    utc: Option<UtcTime>,
}

impl FixAssembler {
    /// Speed and course older than this, s, are not attached to a fix.
    pub const MOTION_MAX_AGE: f64 = 1.0;
    /// RMC makes the fixes when no GGA has come for this long, s.
    pub const GGA_MAX_AGE: f64 = 1.5;

    /// An assembler with no history.
    pub fn new() -> Self {
        Self::default()
    }

    /// The latest UTC date and time the receiver sent (ZDA or RMC).
    pub fn utc(&self) -> (Option<Date>, Option<UtcTime>) {
        (self.date, self.utc)
    }

    fn motion_at(&self, now: f64) -> (f64, f64) {
        match self.motion {
            Some((t, sog, cog)) if now - t <= Self::MOTION_MAX_AGE => (sog, cog),
            _ => (0.0, 0.0),
        }
    }

    fn fix(&mut self, now: f64, pos: Option<(f64, f64)>, quality: FixQuality) -> GpsFix {
        let quality = if pos.is_some() {
            quality
        } else {
            FixQuality::NoFix
        };
        if let (Some(p), true) = (pos, quality.has_position()) {
            self.last_position = Some(p);
        }
        let (lat, lon) = if quality.has_position() {
            pos.unwrap_or((0.0, 0.0))
        } else {
            self.last_position.unwrap_or((0.0, 0.0))
        };
        let (sog, cog) = if quality.has_position() {
            self.motion_at(now)
        } else {
            (0.0, 0.0)
        };
        GpsFix {
            time: now,
            lat,
            lon,
            speed_over_ground: sog,
            course_over_ground: cog,
            quality,
            satellites: self.last_satellites,
        }
    }

    /// Takes one sentence received at `now` (s); returns the fix it completes, if any.
    pub fn push(&mut self, s: &Sentence, now: f64) -> Option<GpsFix> {
        match s {
            Sentence::Gga(g) => {
                self.last_gga = Some(now);
                let sats = g.satellites.unwrap_or(0);
                self.last_satellites = sats;
                if g.time.is_some() {
                    self.utc = g.time;
                }
                let q = match g.quality {
                    1 | 3 if sats >= 4 => FixQuality::Fix3d,
                    1 | 3 => FixQuality::Fix2d,
                    2 | 4 | 5 => FixQuality::Differential,
                    _ => FixQuality::NoFix,
                };
                Some(self.fix(now, g.position, q))
            }
            Sentence::Vtg(v) => {
                if v.mode != Some('N') {
                    let speed = v
                        .speed_knots
                        .map(|k| k * KNOT)
                        .or(v.speed_kmh.map(|k| k / 3.6));
                    if let Some(sog) = speed {
                        self.motion =
                            Some((now, sog, sailing::wrap_360(v.course_true.unwrap_or(0.0))));
                    }
                }
                None
            }
            Sentence::Rmc(r) => {
                if r.time.is_some() {
                    self.utc = r.time;
                }
                if r.date.is_some() {
                    self.date = r.date;
                }
                if let (true, Some(k)) = (r.valid && r.mode != Some('N'), r.speed_knots) {
                    self.motion = Some((
                        now,
                        k * KNOT,
                        sailing::wrap_360(r.course_true.unwrap_or(0.0)),
                    ));
                }
                let gga_fresh = self.last_gga.is_some_and(|t| now - t <= Self::GGA_MAX_AGE);
                if gga_fresh {
                    return None;
                }
                let q = match (r.valid, r.mode) {
                    (false, _) | (true, Some('N' | 'E')) => FixQuality::NoFix,
                    (true, Some('D')) => FixQuality::Differential,
                    (true, _) => FixQuality::Fix3d,
                };
                Some(self.fix(now, r.position, q))
            }
            Sentence::Zda(z) => {
                if z.time.is_some() {
                    self.utc = z.time;
                }
                if z.date.is_some() {
                    self.date = z.date;
                }
                None
            }
            Sentence::Other { .. } => None,
        }
    }
}

/// What the jump detector made of a fix.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum JumpVerdict {
    /// Consistent with the previous accepted fix (or the first one).
    Accepted,
    /// Further from the previous accepted fix than the boat could have moved.
    Jump {
        /// Distance from the previous accepted fix, m.
        distance: f64,
        /// The largest distance allowed, m.
        allowed: f64,
    },
    /// After too many jumps in a row the receiver is believed: this fix is the new reference.
    Reanchored {
        /// Distance from the previous accepted fix, m.
        distance: f64,
    },
}

/// Flags position jumps: a fix is a jump when it lies further from the last accepted fix than
/// `threshold` m plus the distance the boat could cover at the measured speed (the larger of
/// the two fixes' speeds over ground) in the time between them.
///
/// Jumps are not accepted as the reference; after `reanchor_after` jumps in a row the next
/// fix is accepted anyway (the boat really is there, or the reference itself was the outlier).
#[derive(Debug, Clone)]
pub struct JumpDetector {
    threshold: f64,
    reanchor_after: u32,
    reference: Option<GpsFix>,
    run: u32,
}

impl JumpDetector {
    /// A detector allowing `threshold` m beyond the distance sailed.
    pub fn new(threshold: f64, reanchor_after: u32) -> Self {
        Self {
            threshold,
            reanchor_after,
            reference: None,
            run: 0,
        }
    }

    /// Distance between two positions, m.
    pub fn distance(a: (f64, f64), b: (f64, f64)) -> f64 {
        let frame = LocalFrame::new(a.0, a.1);
        let (x, y) = frame.to_local(b.0, b.1);
        x.hypot(y)
    }

    /// Judges a fix with a position (others are always accepted and change nothing).
    pub fn check(&mut self, fix: &GpsFix) -> JumpVerdict {
        if !fix.quality.has_position() {
            return JumpVerdict::Accepted;
        }
        let Some(r) = self.reference else {
            self.reference = Some(*fix);
            return JumpVerdict::Accepted;
        };
        let distance = Self::distance((r.lat, r.lon), (fix.lat, fix.lon));
        let dt = (fix.time - r.time).max(0.0);
        let speed = r.speed_over_ground.max(fix.speed_over_ground).max(0.0);
        let allowed = self.threshold + speed * dt;
        if distance <= allowed {
            self.reference = Some(*fix);
            self.run = 0;
            JumpVerdict::Accepted
        } else if self.run >= self.reanchor_after {
            self.reference = Some(*fix);
            self.run = 0;
            JumpVerdict::Reanchored { distance }
        } else {
            self.run += 1;
            JumpVerdict::Jump { distance, allowed }
        }
    }
}

/// Counters of what came out of the receiver.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct GpsStats {
    /// Sentences that passed their checksum and parsed.
    pub sentences: u64,
    /// Sentences dropped for a bad checksum.
    pub checksum_errors: u64,
    /// Sentences dropped for other faults (framing, fields).
    pub malformed: u64,
    /// UBX frames decoded.
    pub ubx_frames: u64,
    /// UBX frames dropped (checksum, length).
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
}

impl Default for GpsReceiverSettings {
    fn default() -> Self {
        Self {
            jump_threshold: 15.0,
            reanchor_after: 5,
            meas_rate_ms: 200,
            ack_timeout: 1.0,
            ack_attempts: 3,
        }
    }
}

/// The whole GPS pipeline, transport-free: feed it bytes with [`GpsReceiver::push_bytes`],
/// send what [`GpsReceiver::poll_transmit`] returns, read [`GpsReceiver::latest_fix`].
#[derive(Debug, Clone)]
pub struct GpsReceiver {
    settings: GpsReceiverSettings,
    stream: GpsStream,
    assembler: FixAssembler,
    jumps: JumpDetector,
    config: Option<Handshake<(u8, u8)>>,
    stats: GpsStats,
    latest: Option<GpsFix>,
    last_sentence: Option<f64>,
}

impl GpsReceiver {
    /// A receiver with the given settings, not yet configuring.
    pub fn new(settings: GpsReceiverSettings) -> Self {
        Self {
            settings,
            stream: GpsStream::new(),
            assembler: FixAssembler::new(),
            jumps: JumpDetector::new(settings.jump_threshold, settings.reanchor_after),
            config: None,
            stats: GpsStats::default(),
            latest: None,
            last_sentence: None,
        }
    }

    /// Starts (or restarts) the UBX configuration: message set then rate, each acknowledged.
    pub fn start_configuration(&mut self) -> Result<(), UbxError> {
        let steps = ubx::black_python_config(self.settings.meas_rate_ms)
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

    /// Feeds bytes received at `now` (s); returns how many fixes were accepted.
    pub fn push_bytes(&mut self, bytes: &[u8], now: f64) -> usize {
        let mut accepted = 0;
        for &b in bytes {
            let Some(p) = self.stream.push(b) else {
                continue;
            };
            match p {
                GpsPacket::Nmea(Ok(s)) => {
                    self.stats.sentences += 1;
                    self.last_sentence = Some(now);
                    if let Some(fix) = self.assembler.push(&s, now) {
                        match self.jumps.check(&fix) {
                            JumpVerdict::Accepted => {}
                            JumpVerdict::Reanchored { .. } => self.stats.reanchors += 1,
                            JumpVerdict::Jump { .. } => {
                                self.stats.jumps += 1;
                                continue;
                            }
                        }
                        self.latest = Some(fix);
                        accepted += 1;
                    }
                }
                GpsPacket::Nmea(Err(NmeaError::BadChecksum { .. })) => {
                    self.stats.checksum_errors += 1;
                }
                GpsPacket::Nmea(Err(_)) => self.stats.malformed += 1,
                GpsPacket::Ubx(Ok(f)) => {
                    self.stats.ubx_frames += 1;
                    if let (Some(ack), Some(h)) = (f.ack(), self.config.as_mut()) {
                        match ack {
                            Ack::Ack(k) => h.on_ack(&k),
                            Ack::Nak(k) => h.on_nak(&k),
                        }
                    }
                }
                GpsPacket::Ubx(Err(_)) => self.stats.ubx_errors += 1,
            }
        }
        self.stats.garbage_bytes = self.stream.garbage_bytes();
        accepted
    }

    /// The latest accepted fix.
    pub fn latest_fix(&self) -> Option<GpsFix> {
        self.latest
    }

    /// When the last good sentence arrived, s (to tell a receiver sending only garbage).
    pub fn last_sentence_time(&self) -> Option<f64> {
        self.last_sentence
    }

    /// The counters.
    pub fn stats(&self) -> GpsStats {
        self.stats
    }

    /// The latest UTC date and time.
    pub fn utc(&self) -> (Option<Date>, Option<UtcTime>) {
        self.assembler.utc()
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
