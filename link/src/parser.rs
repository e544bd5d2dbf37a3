//! A stream parser for MAVLink 1 and 2 frames that resynchronises after garbage, bit flips and
//! truncation.
//!
//! Bytes go in with [`FrameParser::push`]; [`FrameParser::next`] yields frames and errors. On a
//! bad checksum, an unknown message id or unsupported flags, the parser skips just the start
//! byte and searches again, so a valid frame that a corrupt one seemed to cover is still found.
//! A frame cut short waits for more bytes, unless the caller says the input has ended
//! ([`FrameParser::next_at_end`], as for one UDP datagram).

use crate::crc::Crc;
use crate::dialect;
use crate::frame::{
    Frame, HEADER_LEN_V1, HEADER_LEN_V2, IFLAG_SIGNED, SIGNATURE_LEN, STX_V1, STX_V2, Version,
};

/// Why bytes were dropped.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum FrameError {
    /// Bytes before a start byte.
    #[error("{0} bytes of garbage skipped")]
    Garbage(usize),
    /// The checksum did not match.
    #[error("bad checksum on message {msgid} (got {got:#06x}, expected {expected:#06x})")]
    BadCrc {
        /// Message id in the frame.
        msgid: u32,
        /// Checksum in the frame.
        got: u16,
        /// Checksum computed.
        expected: u16,
    },
    /// A message id the dialect does not know: its checksum cannot be checked.
    #[error("unknown message id {0}")]
    UnknownMessage(u32),
    /// Incompatibility flags this implementation does not understand.
    #[error("unsupported incompatibility flags {0:#04x}")]
    UnsupportedFlags(u8),
    /// The input ended inside a frame.
    #[error("truncated frame: {have} of {need} bytes")]
    Truncated {
        /// Bytes available.
        have: usize,
        /// Bytes the header announced.
        need: usize,
    },
}

/// Incremental MAVLink frame parser.
#[derive(Debug, Default)]
pub struct FrameParser {
    buf: Vec<u8>,
}

/// The frames and errors of bytes fed to a parser ([`FrameParser::feed`]).
#[derive(Debug)]
pub struct Feed<'a> {
    parser: &'a mut FrameParser,
    at_end: bool,
}

impl Iterator for Feed<'_> {
    type Item = Result<Frame, FrameError>;

    fn next(&mut self) -> Option<Self::Item> {
        if self.at_end {
            self.parser.next_at_end()
        } else {
            self.parser.next()
        }
    }
}

enum Step {
    Frame(Frame),
    Error(FrameError),
    NeedMore,
}

impl FrameParser {
    /// An empty parser.
    pub fn new() -> Self {
        Self::default()
    }

    /// Appends bytes received.
    pub fn push(&mut self, bytes: &[u8]) {
        self.buf.extend_from_slice(bytes);
    }

    /// Bytes held, waiting for the rest of a frame.
    pub fn buffered(&self) -> usize {
        self.buf.len()
    }

    /// The next frame or error; None when more bytes are needed.
    #[allow(clippy::should_implement_trait)]
    pub fn next(&mut self) -> Option<Result<Frame, FrameError>> {
        match self.step(false) {
            Step::Frame(f) => Some(Ok(f)),
            Step::Error(e) => Some(Err(e)),
            Step::NeedMore => None,
        }
    }

    /// As [`next`](Self::next), but no more bytes will come: an incomplete frame is reported as
    /// truncated, its start byte skipped, and the rest searched again. None when the buffer is
    /// empty.
    pub fn next_at_end(&mut self) -> Option<Result<Frame, FrameError>> {
        match self.step(true) {
            Step::Frame(f) => Some(Ok(f)),
            Step::Error(e) => Some(Err(e)),
            Step::NeedMore => None,
        }
    }

    /// Takes in `bytes` and yields every frame and error they complete, in order: the one
    /// parse loop of both ends. `at_end` when no more bytes will follow (one UDP datagram):
    /// a frame cut short is then reported as truncated; otherwise it waits for the next read
    /// (a serial port, a frame split across reads).
    pub fn feed<'a>(&'a mut self, bytes: &[u8], at_end: bool) -> Feed<'a> {
        self.push(bytes);
        Feed {
            parser: self,
            at_end,
        }
    }

    /// Parses one whole datagram (or any input known to be complete): every frame and error
    /// in it, in order. Bytes buffered before are included.
    pub fn parse_all(&mut self, bytes: &[u8]) -> Vec<Result<Frame, FrameError>> {
        self.feed(bytes, true).collect()
    }

    fn skip(&mut self, n: usize) {
        self.buf.drain(..n.min(self.buf.len()));
    }

    fn step(&mut self, at_end: bool) -> Step {
        let Some(start) = self.buf.iter().position(|&b| b == STX_V1 || b == STX_V2) else {
            let n = self.buf.len();
            self.buf.clear();
            return if n > 0 {
                Step::Error(FrameError::Garbage(n))
            } else {
                Step::NeedMore
            };
        };
        if start > 0 {
            self.skip(start);
            return Step::Error(FrameError::Garbage(start));
        }
        let v2 = self.buf[0] == STX_V2;
        let header_len = if v2 { HEADER_LEN_V2 } else { HEADER_LEN_V1 };
        if self.buf.len() < header_len {
            return self.incomplete(at_end, header_len);
        }
        let payload_len = usize::from(self.buf[1]);
        let (version, msgid, total) = if v2 {
            let flags = self.buf[2];
            if flags & !IFLAG_SIGNED != 0 {
                self.skip(1);
                return Step::Error(FrameError::UnsupportedFlags(flags));
            }
            let signed = if flags & IFLAG_SIGNED != 0 {
                SIGNATURE_LEN
            } else {
                0
            };
            let msgid = u32::from_le_bytes([self.buf[7], self.buf[8], self.buf[9], 0]);
            (Version::V2, msgid, HEADER_LEN_V2 + payload_len + 2 + signed)
        } else {
            (
                Version::V1,
                u32::from(self.buf[5]),
                HEADER_LEN_V1 + payload_len + 2,
            )
        };
        let Some(crc_extra) = dialect::crc_extra(msgid) else {
            // Without CRC_EXTRA the frame cannot be told from noise: search again after the
            // start byte.
            self.skip(1);
            return Step::Error(FrameError::UnknownMessage(msgid));
        };
        if self.buf.len() < total {
            return self.incomplete(at_end, total);
        }
        let crc_at = header_len + payload_len;
        let expected = Crc::new()
            .push_all(&self.buf[1..crc_at])
            .push(crc_extra)
            .value();
        let got = u16::from_le_bytes([self.buf[crc_at], self.buf[crc_at + 1]]);
        if got != expected {
            self.skip(1);
            return Step::Error(FrameError::BadCrc {
                msgid,
                got,
                expected,
            });
        }
        let raw: Vec<u8> = self.buf.drain(..total).collect();
        Step::Frame(Frame::from_raw(version, raw, payload_len))
    }

    fn incomplete(&mut self, at_end: bool, need: usize) -> Step {
        if !at_end {
            return Step::NeedMore;
        }
        let have = self.buf.len();
        self.skip(1);
        Step::Error(FrameError::Truncated { have, need })
    }
}
