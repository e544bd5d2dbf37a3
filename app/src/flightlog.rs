//! The console's flight log: every whole frame received, stamped with the time of reception, in
//! the .tlog convention ([`link::tlog`]). `windward connect` and `windward sim` write
//! `~/.local/share/windward/logs/YYYYMMDD-HHMMSS.tlog` (UTC) unless told otherwise.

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

/// The default log file for a session started at `unix` (UTC time in the name).
pub fn default_path(dir: &Path, unix: Duration) -> PathBuf {
    let stamp = Utc::from_unix_us(unix.as_micros() as u64).file_stamp();
    dir.join(format!("{stamp}.tlog"))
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
        None => Ok(Some(default_path(&log_dir()?, unix))),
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
        let p = default_path(Path::new("/logs"), Duration::from_secs(1_765_000_000));
        assert_eq!(p, PathBuf::from("/logs/20251206-054640.tlog"));
        assert_eq!(choose(None, true, Duration::ZERO).expect("none"), None);
        assert_eq!(
            choose(Some("x.tlog".into()), false, Duration::ZERO).expect("given"),
            Some(PathBuf::from("x.tlog"))
        );
    }
}
