//! Signing timestamps: the clock (10 us units since 2015-01-01 00:00 UTC) and their persistence.

use std::io::{self, Write};
use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex};
use std::time::Duration;

/// Seconds from the Unix epoch to 2015-01-01 00:00 UTC.
pub const EPOCH_2015_UNIX_S: u64 = 1_420_070_400;
/// Signing timestamp units per second (one unit is 10 us).
pub const UNITS_PER_SECOND: u64 = 100_000;
/// The largest timestamp (48 bits).
pub const MAX_TIMESTAMP: u64 = (1 << 48) - 1;

/// The signing timestamp for a wall-clock time given as the duration since the Unix epoch
/// (0 before 2015).
pub fn timestamp_from_unix(unix: Duration) -> u64 {
    let units = unix.as_micros() / 10;
    let epoch = u128::from(EPOCH_2015_UNIX_S * UNITS_PER_SECOND);
    u64::try_from(units.saturating_sub(epoch))
        .unwrap_or(MAX_TIMESTAMP)
        .min(MAX_TIMESTAMP)
}

/// Where the last signing timestamp is kept across restarts, so it never goes back.
pub trait TimestampStore: Send {
    /// The stored timestamp, None when nothing was stored yet.
    fn load(&mut self) -> io::Result<Option<u64>>;
    /// Stores a timestamp durably.
    fn store(&mut self, timestamp: u64) -> io::Result<()>;
}

/// A timestamp in a small text file, written atomically (temporary file, fsync, rename, fsync
/// of the directory).
#[derive(Debug, Clone)]
pub struct FileTimestampStore {
    path: PathBuf,
}

impl FileTimestampStore {
    /// A store at `path` (created on the first store).
    pub fn new(path: impl Into<PathBuf>) -> Self {
        Self { path: path.into() }
    }

    /// The file.
    pub fn path(&self) -> &Path {
        &self.path
    }
}

impl TimestampStore for FileTimestampStore {
    fn load(&mut self) -> io::Result<Option<u64>> {
        match std::fs::read_to_string(&self.path) {
            Ok(text) => text.trim().parse::<u64>().map(Some).map_err(|e| {
                io::Error::new(
                    io::ErrorKind::InvalidData,
                    format!("signing timestamp file {}: {e}", self.path.display()),
                )
            }),
            Err(e) if e.kind() == io::ErrorKind::NotFound => Ok(None),
            Err(e) => Err(e),
        }
    }

    fn store(&mut self, timestamp: u64) -> io::Result<()> {
        let mut tmp_name = self.path.file_name().unwrap_or_default().to_os_string();
        tmp_name.push(".tmp");
        let tmp = self.path.with_file_name(tmp_name);
        {
            let mut f = std::fs::File::create(&tmp)?;
            writeln!(f, "{timestamp}")?;
            f.sync_all()?;
        }
        std::fs::rename(&tmp, &self.path)?;
        if let Some(dir) = self.path.parent() {
            let dir = if dir.as_os_str().is_empty() {
                Path::new(".")
            } else {
                dir
            };
            // Make the rename durable; some file systems refuse to open a directory: ignore.
            if let Ok(d) = std::fs::File::open(dir) {
                let _ = d.sync_all();
            }
        }
        Ok(())
    }
}

/// A timestamp in memory, shared between clones (for tests, or a caller that persists it
/// elsewhere).
#[derive(Debug, Clone, Default)]
pub struct MemoryTimestampStore(Arc<Mutex<Option<u64>>>);

impl MemoryTimestampStore {
    /// An empty store.
    pub fn new() -> Self {
        Self::default()
    }

    /// The value stored.
    pub fn get(&self) -> Option<u64> {
        *self.0.lock().unwrap_or_else(|p| p.into_inner())
    }
}

impl TimestampStore for MemoryTimestampStore {
    fn load(&mut self) -> io::Result<Option<u64>> {
        Ok(self.get())
    }

    fn store(&mut self, timestamp: u64) -> io::Result<()> {
        *self.0.lock().unwrap_or_else(|p| p.into_inner()) = Some(timestamp);
        Ok(())
    }
}
