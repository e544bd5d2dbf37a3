//! Flight logs in the .tlog convention: each MAVLink frame preceded by a big-endian u64 of
//! microseconds since the Unix epoch. MAVProxy, pymavlink and QGroundControl read and write it.
//!
//! [`TlogWriter`] appends (and rotates by size: `name.tlog`, then `name.1.tlog`, ...);
//! [`TlogReader`] reads a log back up to its last whole frame: a log cut in the middle of a
//! frame, or with corrupt bytes inside, yields every whole frame it still holds.

use crate::frame::{Frame, MAX_FRAME_LEN};
use crate::parser::FrameParser;
use std::fs::{File, OpenOptions};
use std::io::{self, Read, Write};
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

/// Reads the records of a log.
#[derive(Debug)]
pub struct TlogReader {
    data: Vec<u8>,
    pos: usize,
    /// Bytes skipped because no whole frame could be read there.
    pub skipped: usize,
}

/// Timestamps outside [2000, 2100) are taken as corruption while resynchronising.
const PLAUSIBLE_US: std::ops::Range<u64> = 946_684_800_000_000..4_102_444_800_000_000;

impl TlogReader {
    /// Reads a whole log file.
    pub fn open(path: &Path) -> io::Result<Self> {
        let mut data = Vec::new();
        File::open(path)?.read_to_end(&mut data)?;
        Ok(Self::from_bytes(data))
    }

    /// A reader over bytes.
    pub fn from_bytes(data: Vec<u8>) -> Self {
        Self {
            data,
            pos: 0,
            skipped: 0,
        }
    }

    fn frame_at(&self, at: usize) -> Option<(Frame, usize)> {
        let rest = self.data.get(at..)?;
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

impl Iterator for TlogReader {
    type Item = TlogRecord;

    fn next(&mut self) -> Option<TlogRecord> {
        while self.pos + 8 < self.data.len() {
            let ts_bytes: [u8; 8] = self.data[self.pos..self.pos + 8].try_into().ok()?;
            let unix_us = u64::from_be_bytes(ts_bytes);
            if PLAUSIBLE_US.contains(&unix_us)
                && let Some((frame, n)) = self.frame_at(self.pos + 8)
            {
                self.pos += 8 + n;
                return Some(TlogRecord { unix_us, frame });
            }
            // Not a record here: move on one byte and look again.
            self.pos += 1;
            self.skipped += 1;
        }
        self.skipped += self.data.len().saturating_sub(self.pos);
        self.pos = self.data.len();
        None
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
}
