//! The console's flight log: every whole frame received, stamped with the time of reception, in
//! the .tlog convention ([`link::tlog`]). `windward connect` and `windward sim` write
//! `~/.local/share/windward/logs/YYYYMMDD-HHMMSS.tlog` (UTC; `-2`, `-3`, ... added when a
//! console started in the same second took the name) unless told otherwise.

use std::path::{Path, PathBuf};
use std::time::Duration;

use link::tlog::{TlogConfig, TlogWriter};

use crate::timefmt::Utc;

/// The directory of the console's logs: `$XDG_DATA_HOME/windward/logs`, else
/// `$HOME/.local/share/windward/logs`.
pub fn log_dir() -> Result<PathBuf, String> {
    if let Some(d) = std::env::var_os("XDG_DATA_HOME").filter(|d| !d.is_empty()) {
        return Ok(PathBuf::from(d).join("windward").join("logs"));
    }
    let home = std::env::var_os("HOME")
        .filter(|h| !h.is_empty())
        .ok_or("no HOME to put the flight log in: use --tlog FILE or --no-tlog")?;
    Ok(PathBuf::from(home).join(".local/share/windward/logs"))
}

/// The default log file for a session started at `unix` (UTC time in the name); the `n`-th
/// alternative (`-2`, `-3`, ...) when that name is taken.
pub fn default_path(dir: &Path, unix: Duration, n: u32) -> PathBuf {
    let stamp = Utc::from_unix_us(unix.as_micros() as u64).file_stamp();
    if n <= 1 {
        dir.join(format!("{stamp}.tlog"))
    } else {
        dir.join(format!("{stamp}-{n}.tlog"))
    }
}

/// Most names tried for one second's log.
const MAX_ALTERNATIVES: u32 = 1000;

/// Claims a new log file in `dir` for a session started at `unix`: the first of its names
/// ([`default_path`]) that does not exist yet, created empty at once (the creation fails when
/// the file exists, so two consoles started in the same second, even in two processes, never
/// write one file).
pub fn claim(dir: &Path, unix: Duration) -> Result<PathBuf, String> {
    std::fs::create_dir_all(dir)
        .map_err(|e| format!("flight log folder {}: {e}", dir.display()))?;
    for n in 1..=MAX_ALTERNATIVES {
        let path = default_path(dir, unix, n);
        match std::fs::OpenOptions::new()
            .write(true)
            .create_new(true)
            .open(&path)
        {
            Ok(_) => return Ok(path),
            Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => continue,
            Err(e) => return Err(format!("flight log {}: {e}", path.display())),
        }
    }
    Err(format!(
        "flight log: {MAX_ALTERNATIVES} logs started in one second in {}",
        dir.display()
    ))
}

/// Which log a session writes: `--no-tlog` none, `--tlog FILE` that one, else the default.
pub fn choose(
    tlog: Option<PathBuf>,
    no_tlog: bool,
    unix: Duration,
) -> Result<Option<PathBuf>, String> {
    if no_tlog {
        return Ok(None);
    }
    match tlog {
        Some(p) => Ok(Some(p)),
        None => claim(&log_dir()?, unix).map(Some),
    }
}

/// Opens (appending to) the console's log; it is never rotated (one file per session).
pub fn open(path: &Path) -> Result<TlogWriter, String> {
    TlogWriter::open(TlogConfig {
        path: path.to_owned(),
        max_bytes: 0,
        keep: 0,
    })
    .map_err(|e| format!("flight log {}: {e}", path.display()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn default_name_is_the_utc_start_time() {
        let p = default_path(Path::new("/logs"), Duration::from_secs(1_765_000_000), 1);
        assert_eq!(p, PathBuf::from("/logs/20251206-054640.tlog"));
        let p = default_path(Path::new("/logs"), Duration::from_secs(1_765_000_000), 2);
        assert_eq!(p, PathBuf::from("/logs/20251206-054640-2.tlog"));
        assert_eq!(choose(None, true, Duration::ZERO).expect("none"), None);
        assert_eq!(
            choose(Some("x.tlog".into()), false, Duration::ZERO).expect("given"),
            Some(PathBuf::from("x.tlog"))
        );
    }

    /// Today's fault: two consoles started in the same second got one name and appended to
    /// one file.
    #[test]
    fn two_sessions_in_one_second_get_two_files() {
        let dir = std::env::temp_dir().join(format!("windward-claim-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        let t = Duration::from_secs(1_765_000_000);
        let a = claim(&dir, t).expect("first");
        let b = claim(&dir, t).expect("second");
        assert_ne!(a, b);
        assert!(a.exists() && b.exists());
        assert_eq!(b, dir.join("20251206-054640-2.tlog"));
        let _ = std::fs::remove_dir_all(&dir);
    }
}
