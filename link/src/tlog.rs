//! Flight logs in the .tlog convention: each MAVLink frame preceded by a big-endian u64 of
//! microseconds since the Unix epoch. MAVProxy, pymavlink and QGroundControl read and write it.
//!
//! [`TlogWriter`] appends (and rotates by size: `name.tlog`, then `name.1.tlog`, ...);
//! [`TlogReader`] reads a log back (streamed, from any reader) up to its last whole frame: a
//! log cut in the middle of a frame, or with corrupt bytes inside, yields every whole frame it
//! still holds; a log stamped from 1970 (a clock never set) is read and counted.

use crate::frame::{Frame, MAX_FRAME_LEN};
use crate::parser::FrameParser;
use std::fs::{File, OpenOptions};
use std::io::{self, BufReader, Read, Write};
use std::path::{Path, PathBuf};

/// Where and how a link logs.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct TlogConfig {
    /// The log file (e.g. `/var/lib/windward/flight.tlog`).
    pub path: PathBuf,
    /// Rotate when the file grows past this many bytes (0: never).
    pub max_bytes: u64,
    /// Rotated files kept (`flight.1.tlog` is the newest of them).
    pub keep: usize,
}

/// Appends timestamped frames to a .tlog, rotating by size.
#[derive(Debug)]
pub struct TlogWriter {
    config: TlogConfig,
    file: File,
    size: u64,
}

fn rotated(path: &Path, n: usize) -> PathBuf {
    let stem = path
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| "flight".into());
    let ext = path
        .extension()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| "tlog".into());
    path.with_file_name(format!("{stem}.{n}.{ext}"))
}

impl TlogWriter {
    /// Opens (appending to) the log.
    pub fn open(config: TlogConfig) -> io::Result<Self> {
        if let Some(dir) = config.path.parent()
            && !dir.as_os_str().is_empty()
        {
            std::fs::create_dir_all(dir)?;
        }
        let file = OpenOptions::new()
            .create(true)
            .append(true)
            .open(&config.path)?;
        let size = file.metadata()?.len();
        Ok(Self { config, file, size })
    }

    /// Appends one frame stamped `unix_us`.
    pub fn write(&mut self, unix_us: u64, frame: &[u8]) -> io::Result<()> {
        if self.config.max_bytes > 0
            && self.size > 0
            && self.size + 8 + frame.len() as u64 > self.config.max_bytes
        {
            self.rotate()?;
        }
        let mut rec = Vec::with_capacity(8 + frame.len());
        rec.extend_from_slice(&unix_us.to_be_bytes());
        rec.extend_from_slice(frame);
        // One write per record: a crash leaves at most one torn record at the end.
        self.file.write_all(&rec)?;
        self.size += rec.len() as u64;
        Ok(())
    }

    /// Flushes to the disk.
    pub fn sync(&mut self) -> io::Result<()> {
        self.file.sync_data()
    }

    fn rotate(&mut self) -> io::Result<()> {
        self.file.sync_data()?;
        let p = &self.config.path;
        if self.config.keep == 0 {
            std::fs::remove_file(p)?;
        } else {
            let _ = std::fs::remove_file(rotated(p, self.config.keep));
            for n in (1..self.config.keep).rev() {
                let from = rotated(p, n);
                if from.exists() {
                    std::fs::rename(&from, rotated(p, n + 1))?;
                }
            }
            std::fs::rename(p, rotated(p, 1))?;
        }
        self.file = OpenOptions::new().create(true).append(true).open(p)?;
        self.size = 0;
        Ok(())
    }
}

/// One record of a log.
#[derive(Debug, Clone, PartialEq)]
pub struct TlogRecord {
    /// Microseconds since the Unix epoch.
    pub unix_us: u64,
    /// The frame.
    pub frame: Frame,
}

/// 2000-01-01 in µs since the Unix epoch: records before it come from a clock never set (a
/// Raspberry Pi without a real-time clock stamps from 1970 until GPS or NTP set it). They are
/// read, and counted ([`TlogReader::unset_clock`]).
pub const CLOCK_SET_US: u64 = 946_684_800_000_000;
/// 2100-01-01 in µs: a timestamp from then on is taken as corrupt bytes.
pub const TOO_LATE_US: u64 = 4_102_444_800_000_000;

/// One record at most: its timestamp and the largest frame.
const RECORD_MAX: usize = 8 + MAX_FRAME_LEN;
/// Bytes read at a time.
const CHUNK: usize = 64 * 1024;

/// Reads the records of a log from any reader, a window of it in memory at a time (never the
/// whole file), resynchronising over corrupt bytes: the CRC of the frame after a timestamp is
/// what tells a record from noise. The one reader of the boat's tools, the console's replay
/// and its export.
#[derive(Debug)]
pub struct TlogReader<R> {
    src: R,
    buf: Vec<u8>,
    scratch: Box<[u8]>,
    pos: usize,
    eof: bool,
    error: Option<io::Error>,
    /// Bytes skipped because no whole record could be read there.
    pub skipped: u64,
    /// Records stamped before 2000 ([`CLOCK_SET_US`]: a clock never set).
    pub unset_clock: u64,
}

impl TlogReader<BufReader<File>> {
    /// Reads a log file.
    pub fn open(path: &Path) -> io::Result<Self> {
        Ok(Self::new(BufReader::new(File::open(path)?)))
    }
}

impl TlogReader<io::Cursor<Vec<u8>>> {
    /// A reader over bytes.
    pub fn from_bytes(data: Vec<u8>) -> Self {
        Self::new(io::Cursor::new(data))
    }
}

impl<R: Read> TlogReader<R> {
    /// A reader over `src`.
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

    /// The read error that ended the records, if one did.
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
        // One frame at most is needed: handing the parser the whole rest of the log made
        // reading quadratic in its length.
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

impl<R: Read> Iterator for TlogReader<R> {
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
    use crate::frame::{Header, encode_v2};

    fn frame(seq: u8) -> Vec<u8> {
        let h = Header {
            seq,
            sysid: 1,
            compid: 1,
        };
        // HEARTBEAT, 9 bytes of payload.
        encode_v2(h, 0, &[0, 0, 0, 0, 11, 3, 81, 4, 3], None).expect("encode")
    }

    fn tmp(name: &str) -> PathBuf {
        let d = std::env::temp_dir().join(format!("windward-tlog-{}-{name}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        std::fs::create_dir_all(&d).expect("dir");
        d.join("flight.tlog")
    }

    const T0: u64 = 1_765_000_000_000_000;

    #[test]
    fn write_and_read_back() {
        let p = tmp("rw");
        let mut w = TlogWriter::open(TlogConfig {
            path: p.clone(),
            max_bytes: 0,
            keep: 0,
        })
        .expect("open");
        for i in 0..5 {
            w.write(T0 + u64::from(i) * 1000, &frame(i)).expect("write");
        }
        w.sync().expect("sync");
        let r: Vec<_> = TlogReader::open(&p).expect("read").collect();
        assert_eq!(r.len(), 5);
        assert_eq!(r[3].unix_us, T0 + 3000);
        assert_eq!(r[3].frame.header.seq, 3);
    }

    #[test]
    fn a_torn_or_corrupt_log_yields_its_whole_frames() {
        let mut bytes = Vec::new();
        for i in 0..4u8 {
            bytes.extend_from_slice(&(T0 + u64::from(i)).to_be_bytes());
            bytes.extend_from_slice(&frame(i));
        }
        // Corrupt the second record's payload, and cut the last one in half.
        let rec = 8 + frame(0).len();
        bytes[rec + 8 + 12] ^= 0xFF;
        bytes.truncate(bytes.len() - 7);
        let mut r = TlogReader::from_bytes(bytes);
        let seqs: Vec<u8> = r.by_ref().map(|x| x.frame.header.seq).collect();
        assert_eq!(seqs, [0, 2]);
        assert!(r.skipped > 0);
    }

    #[test]
    fn rotates_by_size() {
        let p = tmp("rot");
        let cfg = TlogConfig {
            path: p.clone(),
            max_bytes: 200,
            keep: 2,
        };
        let mut w = TlogWriter::open(cfg).expect("open");
        for i in 0..30 {
            w.write(T0 + i, &frame(i as u8)).expect("write");
        }
        assert!(std::fs::metadata(&p).expect("current").len() <= 200);
        assert!(rotated(&p, 1).exists() && rotated(&p, 2).exists());
        assert!(!rotated(&p, 3).exists());
        let total: usize = [p.clone(), rotated(&p, 1), rotated(&p, 2)]
            .iter()
            .map(|f| TlogReader::open(f).expect("read").count())
            .sum();
        assert!(total > 0 && total < 30);
    }

    fn record_log(t0: u64, n: usize) -> Vec<u8> {
        let mut out = Vec::new();
        for i in 0..n {
            out.extend_from_slice(&(t0 + i as u64 * 100_000).to_be_bytes());
            let h = Header {
                seq: i as u8,
                sysid: 1,
                compid: 1,
            };
            // HEARTBEAT (0) of 9 bytes, STATUSTEXT (253) of 20 and 54.
            let f = match i % 3 {
                0 => frame(i as u8),
                k => {
                    let mut p = vec![b'x'; [0, 20, 54][k]];
                    p[0] = 6;
                    encode_v2(h, 253, &p, None).expect("encode")
                }
            };
            out.extend_from_slice(&f);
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

    #[test]
    fn the_same_records_whatever_the_reads() {
        let mut cases = vec![record_log(T0, 3000)];
        // Torn at the end, corrupt inside, garbage in front.
        let mut torn = record_log(T0, 40);
        torn.truncate(torn.len() - 7);
        cases.push(torn);
        let mut corrupt = record_log(T0, 40);
        corrupt[8 + 20] ^= 0xFF;
        corrupt[500] ^= 0x55;
        cases.push(corrupt);
        let mut front = vec![0xFD; 300];
        front.extend(record_log(T0, 10));
        cases.push(front);
        for data in &cases {
            let mut r = TlogReader::from_bytes(data.clone());
            let whole: Vec<TlogRecord> = r.by_ref().collect();
            assert!(!whole.is_empty());
            for step in [1, 7, 300, 70_000] {
                let mut s = TlogReader::new(Trickle { data, step });
                let streamed: Vec<TlogRecord> = s.by_ref().collect();
                assert_eq!(streamed, whole, "step {step}");
                assert_eq!(s.unset_clock, 0);
                assert_eq!(s.skipped, r.skipped, "step {step}");
            }
        }
    }

    #[test]
    fn a_log_from_a_clock_never_set_is_read_and_counted() {
        for t0 in [0, 12_000_000, CLOCK_SET_US - 10_000_000] {
            let data = record_log(t0, 50);
            let mut s = TlogReader::new(&data[..]);
            let records: Vec<TlogRecord> = s.by_ref().collect();
            assert_eq!(records.len(), 50, "from {t0}");
            assert_eq!(s.unset_clock, 50);
            assert_eq!(s.skipped, 0);
            assert_eq!(records[1].unix_us, t0 + 100_000);
        }
        // Stamps from 2100 on are corruption.
        let late = record_log(TOO_LATE_US, 5);
        let mut s = TlogReader::new(&late[..]);
        assert_eq!(s.by_ref().count(), 0);
    }

    #[test]
    fn zeros_stream_through_in_bounded_memory() {
        let mut s = TlogReader::new(io::repeat(0).take(10 * 1024 * 1024));
        assert_eq!(s.by_ref().count(), 0);
        assert_eq!(s.skipped, 10 * 1024 * 1024);
        assert!(s.buf.capacity() <= 4 * CHUNK, "{}", s.buf.capacity());
    }

    #[test]
    fn a_read_error_ends_the_records_and_is_kept() {
        struct Broken;
        impl Read for Broken {
            fn read(&mut self, _: &mut [u8]) -> io::Result<usize> {
                Err(io::Error::other("bad sector"))
            }
        }
        let mut s = TlogReader::new(Broken);
        assert!(s.next().is_none());
        assert!(
            s.take_error()
                .is_some_and(|e| e.to_string() == "bad sector")
        );
    }
}
