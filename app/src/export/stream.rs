//! A flight log read as a stream: the records of a .tlog from any reader, a window of it in
//! memory at a time (never the whole file), resynchronising over corrupt bytes as
//! [`link::tlog::TlogReader`] does.
//!
//! Unlike that reader, a record stamped before 2000 is taken: a Raspberry Pi without a
//! real-time clock, before GPS or NTP set it, stamps its frames from 1970. Such records are
//! counted ([`TlogStream::unset_clock`]) so that the export can say so. The CRC of the frame
//! after the timestamp is what tells a record from corrupt bytes.

use std::io::{self, Read};

use link::Frame;
use link::frame::MAX_FRAME_LEN;
use link::parser::FrameParser;
use link::tlog::TlogRecord;

/// 2000-01-01 in µs since the Unix epoch: records before it come from a clock never set.
pub const CLOCK_SET_US: u64 = 946_684_800_000_000;
/// 2100-01-01 in µs: a timestamp from then on is taken as corrupt bytes.
pub const TOO_LATE_US: u64 = 4_102_444_800_000_000;

/// One record at most: its timestamp and the largest frame.
const RECORD_MAX: usize = 8 + MAX_FRAME_LEN;
/// Bytes read at a time.
const CHUNK: usize = 64 * 1024;

/// The records of a .tlog read from `R`.
#[derive(Debug)]
pub struct TlogStream<R> {
    src: R,
    buf: Vec<u8>,
    scratch: Box<[u8]>,
    pos: usize,
    eof: bool,
    error: Option<io::Error>,
    /// Bytes skipped because no whole record could be read there.
    pub skipped: u64,
    /// Records stamped before 2000 (a clock never set).
    pub unset_clock: u64,
}

impl<R: Read> TlogStream<R> {
    /// A stream over `src`.
    pub fn new(src: R) -> Self {
        Self {
            src,
            buf: Vec::with_capacity(2 * CHUNK),
            scratch: vec![0; CHUNK].into_boxed_slice(),
            pos: 0,
            eof: false,
            error: None,
            skipped: 0,
            unset_clock: 0,
        }
    }

    /// The read error that ended the stream, if one did.
    pub fn take_error(&mut self) -> Option<io::Error> {
        self.error.take()
    }

    /// Makes at least one whole record's worth of bytes available after `pos`, unless the
    /// source ends first.
    fn fill(&mut self) {
        while !self.eof && self.buf.len() - self.pos < RECORD_MAX {
            if self.pos > CHUNK {
                self.buf.drain(..self.pos);
                self.pos = 0;
            }
            match self.src.read(&mut self.scratch) {
                Ok(0) => self.eof = true,
                Ok(n) => self.buf.extend_from_slice(&self.scratch[..n]),
                Err(e) if e.kind() == io::ErrorKind::Interrupted => {}
                Err(e) => {
                    self.error = Some(e);
                    self.eof = true;
                }
            }
        }
    }

    fn frame_at(&self, at: usize) -> Option<(Frame, usize)> {
        let rest = self.buf.get(at..)?;
        let magic = *rest.first()?;
        if magic != 0xFD && magic != 0xFE {
            return None;
        }
        let mut p = FrameParser::new();
        p.push(&rest[..rest.len().min(MAX_FRAME_LEN)]);
        match p.next_at_end()? {
            Ok(f) if rest.starts_with(f.bytes()) => {
                let n = f.bytes().len();
                Some((f, n))
            }
            _ => None,
        }
    }
}

impl<R: Read> Iterator for TlogStream<R> {
    type Item = TlogRecord;

    fn next(&mut self) -> Option<TlogRecord> {
        loop {
            self.fill();
            if self.pos + 8 >= self.buf.len() {
                self.skipped += (self.buf.len() - self.pos) as u64;
                self.pos = self.buf.len();
                return None;
            }
            let mut ts = [0u8; 8];
            ts.copy_from_slice(&self.buf[self.pos..self.pos + 8]);
            let unix_us = u64::from_be_bytes(ts);
            if unix_us < TOO_LATE_US
                && let Some((frame, n)) = self.frame_at(self.pos + 8)
            {
                self.pos += 8 + n;
                if unix_us < CLOCK_SET_US {
                    self.unset_clock += 1;
                }
                return Some(TlogRecord { unix_us, frame });
            }
            // Not a record here: move on one byte and look again.
            self.pos += 1;
            self.skipped += 1;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use link::frame::{Header, encode_v2};
    use link::tlog::TlogReader;

    fn frame(seq: u8, payload_len: usize) -> Vec<u8> {
        let h = Header {
            seq,
            sysid: 1,
            compid: 1,
        };
        // STATUSTEXT (253) of any length up to its 54 bytes; HEARTBEAT (0) of 9.
        if payload_len == 9 {
            encode_v2(h, 0, &[0, 0, 0, 0, 11, 3, 81, 4, 3], None).expect("encode")
        } else {
            let mut p = vec![b'x'; payload_len];
            p[0] = 6;
            encode_v2(h, 253, &p, None).expect("encode")
        }
    }

    fn log(t0: u64, n: usize) -> Vec<u8> {
        let mut out = Vec::new();
        for i in 0..n {
            out.extend_from_slice(&(t0 + i as u64 * 100_000).to_be_bytes());
            out.extend_from_slice(&frame(i as u8, [9, 20, 54][i % 3]));
        }
        out
    }

    /// Hands out at most `step` bytes per read.
    struct Trickle<'a> {
        data: &'a [u8],
        step: usize,
    }

    impl Read for Trickle<'_> {
        fn read(&mut self, out: &mut [u8]) -> io::Result<usize> {
            let n = self.data.len().min(self.step).min(out.len());
            out[..n].copy_from_slice(&self.data[..n]);
            self.data = &self.data[n..];
            Ok(n)
        }
    }

    const T0: u64 = 1_765_000_000_000_000;

    #[test]
    fn the_same_records_as_the_whole_file_reader_whatever_the_reads() {
        let mut cases = vec![log(T0, 3000)];
        // Torn at the end, corrupt inside, garbage in front.
        let mut torn = log(T0, 40);
        torn.truncate(torn.len() - 7);
        cases.push(torn);
        let mut corrupt = log(T0, 40);
        corrupt[8 + 20] ^= 0xFF;
        corrupt[500] ^= 0x55;
        cases.push(corrupt);
        let mut front = vec![0xFD; 300];
        front.extend(log(T0, 10));
        cases.push(front);
        for data in &cases {
            let whole: Vec<TlogRecord> = TlogReader::from_bytes(data.clone()).collect();
            for step in [1, 7, 300, 70_000] {
                let mut s = TlogStream::new(Trickle { data, step });
                let streamed: Vec<TlogRecord> = s.by_ref().collect();
                assert_eq!(streamed, whole, "step {step}");
                assert_eq!(s.unset_clock, 0);
                let mut r = TlogReader::from_bytes(data.clone());
                r.by_ref().count();
                assert_eq!(s.skipped, r.skipped as u64, "step {step}");
            }
        }
    }

    #[test]
    fn a_log_from_a_clock_never_set_is_read_and_counted() {
        for t0 in [0, 12_000_000, CLOCK_SET_US - 10_000_000] {
            let data = log(t0, 50);
            let mut s = TlogStream::new(&data[..]);
            let records: Vec<TlogRecord> = s.by_ref().collect();
            assert_eq!(records.len(), 50, "from {t0}");
            assert_eq!(s.unset_clock, 50);
            assert_eq!(s.skipped, 0);
            assert_eq!(records[1].unix_us, t0 + 100_000);
        }
        // Stamps from 2100 on are corruption.
        let late = log(TOO_LATE_US, 5);
        let mut s = TlogStream::new(&late[..]);
        assert_eq!(s.by_ref().count(), 0);
    }

    #[test]
    fn zeros_stream_through_in_bounded_memory() {
        let mut s = TlogStream::new(io::repeat(0).take(10 * 1024 * 1024));
        assert_eq!(s.by_ref().count(), 0);
        assert_eq!(s.skipped, 10 * 1024 * 1024);
        assert!(s.buf.capacity() <= 4 * CHUNK, "{}", s.buf.capacity());
    }

    #[test]
    fn a_read_error_ends_the_stream_and_is_kept() {
        struct Broken;
        impl Read for Broken {
            fn read(&mut self, _: &mut [u8]) -> io::Result<usize> {
                Err(io::Error::other("bad sector"))
            }
        }
        let mut s = TlogStream::new(Broken);
        assert!(s.next().is_none());
        assert!(
            s.take_error()
                .is_some_and(|e| e.to_string() == "bad sector")
        );
    }
}
