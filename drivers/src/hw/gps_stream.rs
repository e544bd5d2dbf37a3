//! The u-blox byte stream split into NMEA sentences and UBX frames, skipping garbage.
//!
//! An NMEA sentence runs from `$` to the line feed; a byte that cannot belong to one (a
//! control or non-ASCII byte, a new `$`, or more than [`nmea::MAX_SENTENCE_LEN`] bytes,
//! carriage returns included) ends it as an error and the scan goes on from that byte. A UBX
//! frame runs from `0xB5 0x62` for the length its header announces, up to
//! [`ubx::MAX_PAYLOAD`], and is taken whole, binary payload and all: its bytes are never
//! scanned as text. A frame that fails its checksum, or announces an impossible length, may
//! have been a false sync inside other data: its bytes after the two sync characters are
//! scanned again, so no sentence or frame hidden in them is lost.

use std::collections::VecDeque;

use super::nmea::{self, NmeaError, Sentence};
use super::ubx::{self, UbxError, UbxFrame};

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

/// The stream splitter; see the module documentation.
#[derive(Debug, Clone)]
pub struct GpsStream {
    state: StreamState,
    buf: Vec<u8>,
    /// Bytes to scan again (after a UBX frame turned out false), before new input.
    rescan: VecDeque<u8>,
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
            rescan: VecDeque::new(),
            garbage: 0,
        }
    }

    /// Bytes skipped so far because they belonged to no sentence or frame.
    pub fn garbage_bytes(&self) -> u64 {
        self.garbage
    }

    /// Bytes held for a sentence or frame not yet complete (bounded by the longest frame).
    pub fn buffered(&self) -> usize {
        self.buf.len() + self.rescan.len()
    }

    /// Forgets a partial sentence or frame (after the transport was reopened).
    pub fn reset(&mut self) {
        self.state = StreamState::Idle;
        self.buf.clear();
        self.rescan.clear();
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

    /// Gives up the UBX frame being read: its bytes after the sync characters are scanned
    /// again.
    fn rescan_ubx(&mut self) {
        for &x in self.buf[2..].iter().rev() {
            self.rescan.push_front(x);
        }
        self.garbage += 2;
        self.buf.clear();
        self.state = StreamState::Idle;
    }

    fn step(&mut self, b: u8) -> Option<GpsPacket> {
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
                // `$$`: a stray start character, not a sentence cut short.
                b'$' if self.buf.len() == 1 => {
                    self.garbage += 1;
                    None
                }
                b'\r' | 0x20..=0x7e if b != b'$' && self.buf.len() <= nmea::MAX_SENTENCE_LEN => {
                    self.buf.push(b);
                    None
                }
                // Binary data (RTCM3, a UBX payload) that happened to hold a `$`: no address
                // field was even complete, so it was never a sentence.
                _ if !self.buf.contains(&b',') && b != b'$' && !(0x20..=0x7e).contains(&b) => {
                    self.garbage += self.buf.len() as u64;
                    self.start(b);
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
                if self.buf.len() < 6 {
                    return None;
                }
                let len = usize::from(u16::from_le_bytes([self.buf[4], self.buf[5]]));
                if len > ubx::MAX_PAYLOAD {
                    self.rescan_ubx();
                    return Some(GpsPacket::Ubx(Err(UbxError::TooLong(len))));
                }
                if self.buf.len() < 8 + len {
                    return None;
                }
                let frame = UbxFrame::decode(&self.buf);
                if frame.is_err() {
                    self.rescan_ubx();
                } else {
                    self.buf.clear();
                    self.state = StreamState::Idle;
                }
                Some(GpsPacket::Ubx(frame))
            }
        }
    }

    /// Feeds one byte; appends to `out` the packets it completed (or broke): usually none or
    /// one, more when a false UBX frame is scanned again.
    pub fn push(&mut self, b: u8, out: &mut Vec<GpsPacket>) {
        self.rescan.push_back(b);
        while let Some(x) = self.rescan.pop_front() {
            if let Some(p) = self.step(x) {
                out.push(p);
            }
        }
    }

    /// Feeds many bytes, collecting the packets.
    pub fn push_all(&mut self, bytes: &[u8]) -> Vec<GpsPacket> {
        let mut out = Vec::new();
        for &b in bytes {
            self.push(b, &mut out);
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_failed_frame_is_scanned_again_from_after_its_sync() {
        let zda = nmea::with_checksum("$GPZDA,082710.00,16,09,2002,00,00");
        // A sync pair announcing 40 bytes, swallowing a whole sentence, then a bad checksum.
        let mut bytes = vec![0xB5, 0x62, 0x01, 0x07, 40, 0];
        bytes.extend_from_slice(zda.as_bytes());
        bytes.resize(6 + 40 + 2, 0);
        let p = GpsStream::new().push_all(&bytes);
        assert_eq!(p[0], GpsPacket::Ubx(Err(UbxError::BadChecksum)));
        assert!(
            matches!(p[1], GpsPacket::Nmea(Ok(Sentence::Zda(_)))),
            "{p:?}"
        );
    }
}
