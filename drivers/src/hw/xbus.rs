//! The Xsens Xbus protocol of the MTi-3: frames, MTData2 packets, the configuration
//! messages, and the conversion of an MTData2 sample to an [`ImuReading`].
//!
//! A frame is `0xFA 0xFF mid len data cs` where `len` 0xFF means an extended length (two more
//! bytes, big endian) follows; the checksum makes the sum of every byte after the preamble,
//! checksum included, 0 mod 256.
//!
//! # Heading convention
//! Xsens outputs orientation in one of three frames, chosen by bits 2..3 of the data id:
//! - ENU (the default): yaw is counter-clockwise from **east**, so compass heading
//!   = 90 - yaw;
//! - NED: yaw is clockwise from north: heading = yaw;
//! - NWU: yaw is counter-clockwise from north: heading = -yaw;
//!
//! each wrapped to `[0, 360)`. The rate of turn (gyroscope z, rad/s) is counter-clockwise
//! positive when z is up (ENU, NWU) and clockwise positive when z is down (NED); Windward wants
//! clockwise positive, deg/s. Roll is positive with the starboard side down in all three
//! (x forward: y left and z up, or y right and z down). This assumes the MTi is mounted with
//! its x axis towards the bow and its z axis up.

use thiserror::Error;

use crate::boat::ImuReading;

/// The preamble.
pub const PREAMBLE: u8 = 0xFA;
/// The bus identifier of a point-to-point link ("master").
pub const BUS_ID: u8 = 0xFF;
/// The largest data length accepted, bytes.
pub const MAX_DATA: usize = 2048;

/// Message identifiers.
pub mod mid {
    /// Switch to configuration mode.
    pub const GO_TO_CONFIG: u8 = 0x30;
    /// Its acknowledgement.
    pub const GO_TO_CONFIG_ACK: u8 = 0x31;
    /// Switch to measurement mode.
    pub const GO_TO_MEASUREMENT: u8 = 0x10;
    /// Its acknowledgement.
    pub const GO_TO_MEASUREMENT_ACK: u8 = 0x11;
    /// Set the output configuration.
    pub const SET_OUTPUT_CONFIGURATION: u8 = 0xC0;
    /// Its acknowledgement (echoing the configuration).
    pub const OUTPUT_CONFIGURATION: u8 = 0xC1;
    /// Measurement data.
    pub const MT_DATA2: u8 = 0x36;
    /// The device announces itself after power-up.
    pub const WAKE_UP: u8 = 0x3E;
    /// Acknowledges a wake-up (and keeps the device in config mode).
    pub const WAKE_UP_ACK: u8 = 0x3F;
    /// An error report.
    pub const ERROR: u8 = 0x42;
    /// Reset the device.
    pub const RESET: u8 = 0x40;
}

/// MTData2 data identifiers (format and coordinate bits cleared).
pub mod data_id {
    /// Packet counter, u16.
    pub const PACKET_COUNTER: u16 = 0x1020;
    /// Sample time fine, u32 in units of 100 us.
    pub const SAMPLE_TIME_FINE: u16 = 0x1060;
    /// Orientation quaternion q0 q1 q2 q3.
    pub const QUATERNION: u16 = 0x2010;
    /// Euler angles roll, pitch, yaw, degrees.
    pub const EULER_ANGLES: u16 = 0x2030;
    /// Rate of turn about x, y, z, rad/s.
    pub const RATE_OF_TURN: u16 = 0x8020;
    /// Free acceleration x, y, z (gravity removed), m/s2, in the local earth frame of the
    /// id's bits 2..3 (z up in ENU and NWU, down in NED).
    pub const FREE_ACCELERATION: u16 = 0x4030;
    /// Status word, u32.
    pub const STATUS_WORD: u16 = 0xE020;
}

/// Why an Xbus frame was refused.
#[derive(Debug, Clone, PartialEq, Eq, Error)]
pub enum XbusError {
    /// No preamble.
    #[error("missing Xbus preamble")]
    NoPreamble,
    /// Fewer bytes than the header announces.
    #[error("Xbus frame truncated")]
    Truncated,
    /// The checksum does not make the sum zero.
    #[error("Xbus checksum mismatch")]
    BadChecksum,
    /// A length beyond [`MAX_DATA`].
    #[error("Xbus length {0} too large")]
    TooLong(usize),
    /// An MTData2 packet runs past the end of the data.
    #[error("MTData2 packet {0:#06x} truncated")]
    PacketTruncated(u16),
    /// An MTData2 packet's size does not fit its data id and format.
    #[error("MTData2 packet {id:#06x} has size {size}")]
    PacketSize {
        /// The data id.
        id: u16,
        /// The size stated.
        size: u8,
    },
}

/// One Xbus frame.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct XbusFrame {
    /// Bus identifier (0xFF on a point-to-point link).
    pub bus_id: u8,
    /// Message identifier.
    pub mid: u8,
    /// Data.
    pub data: Vec<u8>,
}

impl XbusFrame {
    /// A frame for the point-to-point bus.
    pub fn new(mid: u8, data: Vec<u8>) -> Self {
        Self {
            bus_id: BUS_ID,
            mid,
            data,
        }
    }

    /// The bytes on the wire (extended length above 254 bytes).
    pub fn encode(&self) -> Result<Vec<u8>, XbusError> {
        let n = self.data.len();
        if n > MAX_DATA {
            return Err(XbusError::TooLong(n));
        }
        let mut out = Vec::with_capacity(n + 7);
        out.push(PREAMBLE);
        out.push(self.bus_id);
        out.push(self.mid);
        if n < 0xFF {
            out.push(n as u8);
        } else {
            out.push(0xFF);
            out.extend_from_slice(&(n as u16).to_be_bytes());
        }
        out.extend_from_slice(&self.data);
        let sum = out[1..].iter().fold(0u8, |a, &b| a.wrapping_add(b));
        out.push(sum.wrapping_neg());
        Ok(out)
    }

    /// Decodes exactly one frame (trailing bytes ignored).
    pub fn decode(bytes: &[u8]) -> Result<Self, XbusError> {
        if bytes.first() != Some(&PREAMBLE) {
            return Err(XbusError::NoPreamble);
        }
        if bytes.len() < 5 {
            return Err(XbusError::Truncated);
        }
        let (len, start) = if bytes[3] == 0xFF {
            if bytes.len() < 7 {
                return Err(XbusError::Truncated);
            }
            (usize::from(u16::from_be_bytes([bytes[4], bytes[5]])), 6)
        } else {
            (usize::from(bytes[3]), 4)
        };
        if len > MAX_DATA {
            return Err(XbusError::TooLong(len));
        }
        if bytes.len() < start + len + 1 {
            return Err(XbusError::Truncated);
        }
        let sum = bytes[1..=start + len]
            .iter()
            .fold(0u8, |a, &b| a.wrapping_add(b));
        if sum != 0 {
            return Err(XbusError::BadChecksum);
        }
        Ok(Self {
            bus_id: bytes[1],
            mid: bytes[2],
            data: bytes[start..start + len].to_vec(),
        })
    }
}

/// Splits a serial byte stream into Xbus frames, resynchronising on the next preamble after
/// garbage or a bad checksum.
#[derive(Debug, Clone, Default)]
pub struct XbusStream {
    buf: Vec<u8>,
    garbage: u64,
}

impl XbusStream {
    /// An empty stream.
    pub fn new() -> Self {
        Self::default()
    }

    /// Bytes skipped so far.
    pub fn garbage_bytes(&self) -> u64 {
        self.garbage
    }

    /// Forgets a partial frame.
    pub fn reset(&mut self) {
        self.buf.clear();
    }

    /// Feeds bytes; returns the frames (and refusals) they completed, in order.
    pub fn push(&mut self, bytes: &[u8]) -> Vec<Result<XbusFrame, XbusError>> {
        self.buf.extend_from_slice(bytes);
        let mut out = Vec::new();
        loop {
            match self.buf.iter().position(|&b| b == PREAMBLE) {
                Some(0) => {}
                Some(i) => {
                    self.garbage += i as u64;
                    self.buf.drain(..i);
                }
                None => {
                    self.garbage += self.buf.len() as u64;
                    self.buf.clear();
                    return out;
                }
            }
            match XbusFrame::decode(&self.buf) {
                Ok(f) => {
                    let used = frame_len(&self.buf).unwrap_or(self.buf.len());
                    self.buf.drain(..used);
                    out.push(Ok(f));
                }
                Err(XbusError::Truncated) if self.buf.len() < 2 || self.buf[1] == BUS_ID => {
                    return out;
                }
                Err(e) => {
                    // Not a frame here (or a corrupted one): skip this preamble byte.
                    if self.buf.len() >= 2 && self.buf[1] != BUS_ID {
                        self.garbage += 1;
                    } else {
                        out.push(Err(e));
                    }
                    self.buf.drain(..1);
                }
            }
        }
    }
}

fn frame_len(b: &[u8]) -> Option<usize> {
    if b.len() < 4 {
        return None;
    }
    if b[3] == 0xFF {
        (b.len() >= 6).then(|| 7 + usize::from(u16::from_be_bytes([b[4], b[5]])))
    } else {
        Some(5 + usize::from(b[3]))
    }
}

/// Coordinate frame of an orientation output.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CoordinateFrame {
    /// East-north-up.
    Enu,
    /// North-east-down.
    Ned,
    /// North-west-up.
    Nwu,
}

impl CoordinateFrame {
    fn of(id: u16) -> Option<Self> {
        match id & 0x000C {
            0x0 => Some(Self::Enu),
            0x4 => Some(Self::Ned),
            0x8 => Some(Self::Nwu),
            _ => None,
        }
    }

    /// The compass heading `[0, 360)` of a yaw in this frame (see the module docs).
    pub fn heading_of_yaw(self, yaw_deg: f64) -> f64 {
        let h = match self {
            Self::Enu => 90.0 - yaw_deg,
            Self::Ned => yaw_deg,
            Self::Nwu => -yaw_deg,
        };
        sailing::wrap_360(h)
    }

    /// The bow-up-positive pitch, deg, of an Euler pitch in this frame: about y, which points
    /// left in ENU and NWU (a positive pitch puts the bow down) and right in NED (bow up).
    pub fn bow_up_pitch(self, pitch_deg: f64) -> f64 {
        match self {
            Self::Enu | Self::Nwu => -pitch_deg,
            Self::Ned => pitch_deg,
        }
    }

    /// The upward acceleration, m/s2, of a free acceleration z value in this frame.
    pub fn upward(self, z: f64) -> f64 {
        match self {
            Self::Enu | Self::Nwu => z,
            Self::Ned => -z,
        }
    }

    /// The clockwise-positive rate of turn, deg/s, of a gyroscope z value in rad/s.
    pub fn clockwise_rate(self, gz_rad_s: f64) -> f64 {
        match self {
            Self::Enu | Self::Nwu => -gz_rad_s.to_degrees(),
            Self::Ned => gz_rad_s.to_degrees(),
        }
    }
}

/// The orientation in an MTData2 sample.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Orientation {
    /// Roll, pitch, yaw, degrees.
    Euler {
        /// Roll, deg.
        roll: f64,
        /// Pitch, deg.
        pitch: f64,
        /// Yaw, deg.
        yaw: f64,
        /// Frame.
        frame: CoordinateFrame,
    },
    /// Unit quaternion q0 (scalar), q1, q2, q3.
    Quaternion {
        /// Components.
        q: [f64; 4],
        /// Frame.
        frame: CoordinateFrame,
    },
}

impl Orientation {
    /// Pitch, degrees, in the frame's own convention (see [`CoordinateFrame::bow_up_pitch`]).
    pub fn pitch(&self) -> f64 {
        match *self {
            Self::Euler { pitch, .. } => pitch,
            Self::Quaternion { q, .. } => {
                let [w, x, y, z] = q;
                (2.0 * (w * y - z * x)).clamp(-1.0, 1.0).asin().to_degrees()
            }
        }
    }

    /// Roll and yaw, degrees, and the frame.
    pub fn roll_yaw(&self) -> (f64, f64, CoordinateFrame) {
        match *self {
            Self::Euler {
                roll, yaw, frame, ..
            } => (roll, yaw, frame),
            Self::Quaternion { q, frame } => {
                let [w, x, y, z] = q;
                let roll = (2.0 * (w * x + y * z)).atan2(1.0 - 2.0 * (x * x + y * y));
                let yaw = (2.0 * (w * z + x * y)).atan2(1.0 - 2.0 * (y * y + z * z));
                (roll.to_degrees(), yaw.to_degrees(), frame)
            }
        }
    }
}

/// The fields of one MTData2 message Windward uses.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct MtData2 {
    /// Packet counter.
    pub packet_counter: Option<u16>,
    /// Sample time fine, units of 100 us.
    pub sample_time_fine: Option<u32>,
    /// Euler angles, if sent.
    pub euler: Option<Orientation>,
    /// Quaternion, if sent.
    pub quaternion: Option<Orientation>,
    /// Rate of turn x, y, z, rad/s, and the frame.
    pub rate_of_turn: Option<([f64; 3], CoordinateFrame)>,
    /// Free acceleration x, y, z, m/s2 (gravity removed), and the frame.
    pub free_acceleration: Option<([f64; 3], CoordinateFrame)>,
    /// Status word.
    pub status_word: Option<u32>,
}

/// Reads `n` values of the format in the low two bits of `id`.
fn reals(id: u16, data: &[u8], n: usize) -> Result<Vec<f64>, XbusError> {
    let width = match id & 0x3 {
        0 => 4,
        1 => 4,
        2 => 6,
        _ => 8,
    };
    if data.len() != width * n {
        return Err(XbusError::PacketSize {
            id,
            size: data.len().min(255) as u8,
        });
    }
    Ok(data
        .chunks_exact(width)
        .map(|c| match id & 0x3 {
            0 => f64::from(f32::from_be_bytes([c[0], c[1], c[2], c[3]])),
            1 => f64::from(i32::from_be_bytes([c[0], c[1], c[2], c[3]])) / f64::from(1u32 << 20),
            2 => {
                // FP16.32: the 32-bit fraction first, then the 16-bit integer part.
                let frac = u32::from_be_bytes([c[0], c[1], c[2], c[3]]);
                let int = i16::from_be_bytes([c[4], c[5]]);
                ((i64::from(int) << 32) | i64::from(frac)) as f64 / 4_294_967_296.0
            }
            _ => f64::from_be_bytes([c[0], c[1], c[2], c[3], c[4], c[5], c[6], c[7]]),
        })
        .collect())
}

impl MtData2 {
    /// Parses the data of an MTData2 message; unknown packets are skipped.
    pub fn parse(data: &[u8]) -> Result<Self, XbusError> {
        let mut out = Self::default();
        let mut i = 0;
        while i < data.len() {
            if i + 3 > data.len() {
                return Err(XbusError::PacketTruncated(0));
            }
            let id = u16::from_be_bytes([data[i], data[i + 1]]);
            let size = usize::from(data[i + 2]);
            let start = i + 3;
            let p = data
                .get(start..start + size)
                .ok_or(XbusError::PacketTruncated(id))?;
            let bad = || XbusError::PacketSize {
                id,
                size: size as u8,
            };
            match id & 0xFFF0 {
                data_id::PACKET_COUNTER => {
                    let b: [u8; 2] = p.try_into().map_err(|_| bad())?;
                    out.packet_counter = Some(u16::from_be_bytes(b));
                }
                data_id::SAMPLE_TIME_FINE => {
                    let b: [u8; 4] = p.try_into().map_err(|_| bad())?;
                    out.sample_time_fine = Some(u32::from_be_bytes(b));
                }
                data_id::STATUS_WORD => {
                    let b: [u8; 4] = p.try_into().map_err(|_| bad())?;
                    out.status_word = Some(u32::from_be_bytes(b));
                }
                data_id::EULER_ANGLES => {
                    let frame = CoordinateFrame::of(id).ok_or_else(bad)?;
                    let v = reals(id, p, 3)?;
                    out.euler = Some(Orientation::Euler {
                        roll: v[0],
                        pitch: v[1],
                        yaw: v[2],
                        frame,
                    });
                }
                data_id::QUATERNION => {
                    let frame = CoordinateFrame::of(id).ok_or_else(bad)?;
                    let v = reals(id, p, 4)?;
                    out.quaternion = Some(Orientation::Quaternion {
                        q: [v[0], v[1], v[2], v[3]],
                        frame,
                    });
                }
                data_id::RATE_OF_TURN => {
                    let frame = CoordinateFrame::of(id).ok_or_else(bad)?;
                    let v = reals(id, p, 3)?;
                    out.rate_of_turn = Some(([v[0], v[1], v[2]], frame));
                }
                data_id::FREE_ACCELERATION => {
                    let frame = CoordinateFrame::of(id).ok_or_else(bad)?;
                    let v = reals(id, p, 3)?;
                    out.free_acceleration = Some(([v[0], v[1], v[2]], frame));
                }
                _ => {}
            }
            i = start + size;
        }
        Ok(out)
    }

    /// The reading this sample gives at `time` (s): needs an orientation (Euler angles
    /// preferred to the quaternion) and the rate of turn, all finite. The heave acceleration
    /// is the free acceleration's vertical, when the sample carries it (and it is finite);
    /// otherwise `None`, never zero.
    pub fn to_reading(&self, time: f64) -> Option<ImuReading> {
        let o = self.euler.or(self.quaternion)?;
        let (roll, yaw, frame) = o.roll_yaw();
        let pitch = frame.bow_up_pitch(o.pitch());
        let (gyr, gframe) = self.rate_of_turn?;
        let heave_acceleration = self
            .free_acceleration
            .map(|(a, aframe)| aframe.upward(a[2]))
            .filter(|a| a.is_finite());
        let reading = ImuReading {
            time,
            heading: frame.heading_of_yaw(yaw),
            rate_of_turn: gframe.clockwise_rate(gyr[2]),
            roll,
            pitch,
            heave_acceleration,
        };
        (reading.heading.is_finite()
            && reading.rate_of_turn.is_finite()
            && roll.is_finite()
            && pitch.is_finite())
        .then_some(reading)
    }
}

/// A decoded message of interest.
#[derive(Debug, Clone, PartialEq)]
pub enum XbusMessage {
    /// Measurement data.
    MtData2(MtData2),
    /// The acknowledgement of a command (its MID).
    Ack(u8),
    /// An error report with its code.
    Error(u8),
    /// The device woke up (after power-up or a reset).
    WakeUp,
    /// Anything else.
    Other(u8),
}

impl XbusMessage {
    /// Interprets a frame.
    pub fn from_frame(f: &XbusFrame) -> Result<Self, XbusError> {
        Ok(match f.mid {
            mid::MT_DATA2 => Self::MtData2(MtData2::parse(&f.data)?),
            mid::GO_TO_CONFIG_ACK | mid::GO_TO_MEASUREMENT_ACK | mid::OUTPUT_CONFIGURATION => {
                Self::Ack(f.mid)
            }
            mid::ERROR => Self::Error(f.data.first().copied().unwrap_or(0)),
            mid::WAKE_UP => Self::WakeUp,
            m => Self::Other(m),
        })
    }
}

/// GoToConfig.
pub fn go_to_config() -> XbusFrame {
    XbusFrame::new(mid::GO_TO_CONFIG, Vec::new())
}

/// GoToMeasurement.
pub fn go_to_measurement() -> XbusFrame {
    XbusFrame::new(mid::GO_TO_MEASUREMENT, Vec::new())
}

/// WakeUpAck (answering a WakeUp keeps the device in configuration mode).
pub fn wake_up_ack() -> XbusFrame {
    XbusFrame::new(mid::WAKE_UP_ACK, Vec::new())
}

/// SetOutputConfiguration: `(data id, rate Hz)` pairs (0xFFFF = with every packet).
pub fn set_output_configuration(outputs: &[(u16, u16)]) -> XbusFrame {
    let mut d = Vec::with_capacity(outputs.len() * 4);
    for (id, hz) in outputs {
        d.extend_from_slice(&id.to_be_bytes());
        d.extend_from_slice(&hz.to_be_bytes());
    }
    XbusFrame::new(mid::SET_OUTPUT_CONFIGURATION, d)
}

/// Windward's outputs at `hz`: packet counter, sample time, Euler angles, rate of turn and
/// free acceleration (the heave), float32, ENU.
pub fn windward_outputs(hz: u16) -> Vec<(u16, u16)> {
    vec![
        (data_id::PACKET_COUNTER, 0xFFFF),
        (data_id::SAMPLE_TIME_FINE, 0xFFFF),
        (data_id::EULER_ANGLES, hz),
        (data_id::RATE_OF_TURN, hz),
        (data_id::FREE_ACCELERATION, hz),
    ]
}

/// The configuration sequence with the acknowledgement MID of each step: GoToConfig,
/// SetOutputConfiguration, GoToMeasurement.
pub fn configuration_sequence(hz: u16) -> Vec<(XbusFrame, u8)> {
    vec![
        (go_to_config(), mid::GO_TO_CONFIG_ACK),
        (
            set_output_configuration(&windward_outputs(hz)),
            mid::OUTPUT_CONFIGURATION,
        ),
        (go_to_measurement(), mid::GO_TO_MEASUREMENT_ACK),
    ]
}
