//! Data that must never be lost, written so that a crash at any moment leaves the last good
//! state readable: the selector's statistics.
//!
//! [`write_atomically`] writes a temporary file beside the target, fsyncs it, renames it over the
//! target and fsyncs the directory: a reader sees either the old file or the new one, whole.
//!
//! # The statistics file (`windward.selector/2`, JSON)
//!
//! ```json
//! {
//!   "schema": "windward.selector/2",
//!   "strategies": {
//!     "aging": [ { "name": "BasicTack", "state": { "times": [3.6], "attempts": 1, ... } } ],
//!     "paper": [ { "name": "BasicJibe", "state": { ... } } ]
//!   },
//!   "unreadable": [
//!     { "strategy": "aging", "name": "TackSheetOut", "state": { ... }, "error": "..." }
//!   ]
//! }
//! ```
//!
//! - `strategies` keeps what every strategy learned, keyed by the strategy's name (`aging`,
//!   `paper`, `adaptive`, `fixed:NAME`), each a list of procedures by name with the strategy's
//!   own state. Running with one strategy restores and updates only its own list: the others
//!   are written back as they were read. A procedure no longer in the list stays in the file,
//!   so putting it back restores it.
//! - `unreadable` holds entries whose state the strategy refused at load (a newer format, a
//!   hand edit), verbatim, with the reason: kept, never overwritten, for a human to look at.
//! - A `windward.selector/1` file (one strategy: `strategy` and `procedures`) is read as the
//!   list of that strategy and written back as version 2.
//! - A file that cannot be read as either (not JSON, another schema, larger than
//!   [`MAX_STATISTICS_BYTES`]) is set aside: renamed beside itself as
//!   `NAME.unreadable-UNIXSECONDS` (never deleted), reported, and the boat starts afresh.

use crate::helm::Helm;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::fs::{self, File, OpenOptions};
use std::io::{Read, Write};
use std::path::{Path, PathBuf};

/// The version of the statistics file.
pub const STATISTICS_SCHEMA: &str = "windward.selector/2";
/// The previous version, one strategy per file; read and converted.
pub const STATISTICS_SCHEMA_V1: &str = "windward.selector/1";
/// A statistics file larger than this is not read (a real one holds a few kilobytes).
pub const MAX_STATISTICS_BYTES: u64 = 16 * 1024 * 1024;

/// Writes `bytes` to `path` atomically (temporary file, fsync, rename, fsync of the folder).
pub fn write_atomically(path: &Path, bytes: &[u8]) -> std::io::Result<()> {
    let dir = parent_dir(path);
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| "data".into());
    // One fixed temporary name: a crash mid-write leaves at most this one file behind.
    let tmp = dir.join(format!(".{name}.tmp"));
    {
        let mut f = OpenOptions::new()
            .write(true)
            .create(true)
            .truncate(true)
            .open(&tmp)?;
        f.write_all(bytes)?;
        f.sync_all()?;
    }
    fs::rename(&tmp, path)?;
    // Make the rename itself durable.
    File::open(&dir)?.sync_all()?;
    Ok(())
}

fn parent_dir(path: &Path) -> PathBuf {
    path.parent()
        .filter(|p| !p.as_os_str().is_empty())
        .map(Path::to_path_buf)
        .unwrap_or_else(|| PathBuf::from("."))
}

/// One procedure's learned state, by name.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ProcedureStatistics {
    /// Procedure name.
    pub name: String,
    /// What the strategy learned of it (its own format).
    pub state: serde_json::Value,
}

/// What one strategy has learned, as the helm holds it now.
#[derive(Debug, Clone, PartialEq)]
pub struct SelectorStatistics {
    /// The strategy that learned them (`aging`, `paper`, `adaptive`, `fixed:NAME`).
    pub strategy: String,
    /// Per procedure, by name (so a change of the procedure list keeps what remains).
    pub procedures: Vec<ProcedureStatistics>,
}

impl SelectorStatistics {
    /// What the helm's strategy has learned.
    pub fn of(helm: &Helm, strategy: &str) -> Self {
        let s = helm.selector();
        Self {
            strategy: strategy.to_string(),
            procedures: helm
                .procedure_names()
                .iter()
                .enumerate()
                .filter_map(|(i, name)| {
                    s.procedure_state(i).map(|state| ProcedureStatistics {
                        name: (*name).to_string(),
                        state,
                    })
                })
                .collect(),
        }
    }

    /// Restores them into the helm's strategy, by procedure name; new procedures start fresh.
    /// Returns the entries the strategy refused, with the reason (nothing else is changed).
    pub fn restore(&self, helm: &mut Helm) -> Vec<(ProcedureStatistics, String)> {
        let names = helm.procedure_names();
        let mut refused = Vec::new();
        for p in &self.procedures {
            if let Some(i) = names.iter().position(|n| *n == p.name)
                && let Err(e) = helm.selector_mut().restore_procedure(i, &p.state)
            {
                refused.push((p.clone(), e));
            }
        }
        refused
    }

    /// The number of attempts recorded in these statistics (the `attempts` counter of each
    /// procedure's state; states without one count none).
    pub fn attempts(&self) -> u64 {
        self.procedures
            .iter()
            .filter_map(|p| p.state.get("attempts").and_then(serde_json::Value::as_u64))
            .sum()
    }
}

/// An entry a strategy refused at load, kept verbatim with the reason.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct UnreadableEntry {
    /// The strategy whose list held it.
    pub strategy: String,
    /// The procedure.
    pub name: String,
    /// The state as it was in the file.
    pub state: serde_json::Value,
    /// Why it was refused.
    pub error: String,
}

/// The whole statistics file: every strategy's statistics, and what could not be used.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StatisticsFile {
    /// [`STATISTICS_SCHEMA`].
    pub schema: String,
    /// Per strategy name, its procedures' statistics.
    pub strategies: BTreeMap<String, Vec<ProcedureStatistics>>,
    /// Entries refused at load, kept for a human.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub unreadable: Vec<UnreadableEntry>,
}

impl Default for StatisticsFile {
    fn default() -> Self {
        Self {
            schema: STATISTICS_SCHEMA.into(),
            strategies: BTreeMap::new(),
            unreadable: Vec::new(),
        }
    }
}

/// The version 1 document: one strategy.
#[derive(Debug, Deserialize)]
struct FileV1 {
    schema: String,
    strategy: String,
    procedures: Vec<ProcedureStatistics>,
}

impl StatisticsFile {
    /// Parses a document of either version; the error says what is wrong.
    pub fn from_bytes(bytes: &[u8]) -> Result<Self, String> {
        let value: serde_json::Value = serde_json::from_slice(bytes).map_err(|e| e.to_string())?;
        let schema = value
            .get("schema")
            .and_then(serde_json::Value::as_str)
            .ok_or("no \"schema\" string")?;
        match schema {
            STATISTICS_SCHEMA => serde_json::from_value(value).map_err(|e| e.to_string()),
            STATISTICS_SCHEMA_V1 => {
                let v1: FileV1 = serde_json::from_value(value).map_err(|e| e.to_string())?;
                debug_assert_eq!(v1.schema, STATISTICS_SCHEMA_V1);
                let mut f = Self::default();
                f.strategies.insert(v1.strategy, v1.procedures);
                Ok(f)
            }
            other => Err(format!(
                "schema {other:?}, expected {STATISTICS_SCHEMA:?} (or {STATISTICS_SCHEMA_V1:?})"
            )),
        }
    }

    /// The document as written (pretty JSON).
    pub fn to_bytes(&self) -> Result<Vec<u8>, String> {
        serde_json::to_vec_pretty(self).map_err(|e| e.to_string())
    }

    /// What `strategy` learned, as read.
    pub fn strategy(&self, strategy: &str) -> Option<SelectorStatistics> {
        self.strategies
            .get(strategy)
            .map(|procedures| SelectorStatistics {
                strategy: strategy.to_string(),
                procedures: procedures.clone(),
            })
    }

    /// Restores `strategy`'s statistics into the helm. An entry the strategy refuses moves to
    /// [`StatisticsFile::unreadable`] (kept verbatim); returns a note per refused entry.
    pub fn restore(&mut self, helm: &mut Helm, strategy: &str) -> Vec<String> {
        let Some(s) = self.strategy(strategy) else {
            return Vec::new();
        };
        let refused = s.restore(helm);
        let mut notes = Vec::new();
        for (entry, error) in refused {
            notes.push(format!(
                "{strategy} {}: not restored (kept in the file under \"unreadable\"): {error}",
                entry.name
            ));
            if let Some(list) = self.strategies.get_mut(strategy) {
                list.retain(|p| p != &entry);
            }
            self.unreadable.push(UnreadableEntry {
                strategy: strategy.to_string(),
                name: entry.name,
                state: entry.state,
                error,
            });
        }
        notes
    }

    /// Takes in what one strategy has learned now: its procedures replace the entries of the
    /// same name; its other entries (procedures no longer in the list) and the other
    /// strategies are kept.
    pub fn merge(&mut self, now: &SelectorStatistics) {
        let list = self.strategies.entry(now.strategy.clone()).or_default();
        list.retain(|old| !now.procedures.iter().any(|p| p.name == old.name));
        list.extend(now.procedures.iter().cloned());
    }

    /// Saves atomically.
    pub fn save(&self, path: &Path) -> Result<(), PersistError> {
        let bytes = self.to_bytes().map_err(|message| PersistError::Format {
            path: path.to_path_buf(),
            message,
        })?;
        write_atomically(path, &bytes).map_err(|source| PersistError::Io {
            path: path.to_path_buf(),
            source,
        })
    }

    /// Loads; `Ok(None)` when the file does not exist yet. A file that is not a regular file,
    /// is larger than [`MAX_STATISTICS_BYTES`] or does not parse is an error (see
    /// [`load_or_set_aside`] for what the runtime does then).
    pub fn load(path: &Path) -> Result<Option<Self>, PersistError> {
        let Some(bytes) = read_bounded(path)? else {
            return Ok(None);
        };
        Self::from_bytes(&bytes)
            .map(Some)
            .map_err(|message| PersistError::Format {
                path: path.to_path_buf(),
                message,
            })
    }
}

/// Reads a regular file of at most [`MAX_STATISTICS_BYTES`]; `None` when it does not exist.
fn read_bounded(path: &Path) -> Result<Option<Vec<u8>>, PersistError> {
    let io = |source| PersistError::Io {
        path: path.to_path_buf(),
        source,
    };
    let meta = match fs::metadata(path) {
        Ok(m) => m,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(None),
        Err(e) => return Err(io(e)),
    };
    if !meta.is_file() {
        return Err(PersistError::NotAFile {
            path: path.to_path_buf(),
        });
    }
    if meta.len() > MAX_STATISTICS_BYTES {
        return Err(PersistError::Format {
            path: path.to_path_buf(),
            message: format!(
                "{} bytes, more than the {MAX_STATISTICS_BYTES} a statistics file may hold",
                meta.len()
            ),
        });
    }
    let mut bytes = Vec::new();
    File::open(path)
        .and_then(|f| f.take(MAX_STATISTICS_BYTES + 1).read_to_end(&mut bytes))
        .map_err(io)?;
    Ok(Some(bytes))
}

/// A statistics file that could not be used.
#[derive(Debug, thiserror::Error)]
pub enum PersistError {
    /// Reading or writing failed.
    #[error("{path}: {source}")]
    Io {
        /// The file.
        path: PathBuf,
        /// The cause.
        source: std::io::Error,
    },
    /// The file is not a statistics document.
    #[error("{path}: not a {STATISTICS_SCHEMA} document: {message}")]
    Format {
        /// The file.
        path: PathBuf,
        /// What is wrong.
        message: String,
    },
    /// The path names a folder, a device or a pipe.
    #[error("{path}: not a regular file")]
    NotAFile {
        /// The path.
        path: PathBuf,
    },
}

/// How serious a notice is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum NoticeLevel {
    /// Something was set aside or not restored; the boat goes on (STATUSTEXT WARNING).
    Warning,
    /// Something will not be saved (STATUSTEXT ERROR).
    Error,
}

/// Something to tell the operator about a file the boat keeps (the statistics, the flight
/// log): logged, and sent as a STATUSTEXT to every ground station that connects.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Notice {
    /// How serious.
    pub level: NoticeLevel,
    /// What happened (names the file).
    pub text: String,
}

/// What loading the statistics file gave.
#[derive(Debug, Clone, PartialEq)]
pub struct LoadedStatistics {
    /// The document (empty when there was none, or it was set aside).
    pub document: StatisticsFile,
    /// Whether the file may be written: false when it exists but could not be read and was
    /// not set aside (a folder, a device, no permission), so that nothing destroys it.
    pub writable: bool,
    /// What to tell the operator.
    pub notes: Vec<Notice>,
}

/// Loads the statistics file at `path`. A file that does not parse (or is too large) is set
/// aside, renamed `NAME.unreadable-<now_unix_s>` beside itself, and an empty document
/// returned; one that cannot be read or set aside is left alone and not written. Never fails:
/// the boat always starts.
pub fn load_or_set_aside(path: &Path, now_unix_s: u64) -> LoadedStatistics {
    let fresh = |writable, notes| LoadedStatistics {
        document: StatisticsFile::default(),
        writable,
        notes,
    };
    let error = |text: String| Notice {
        level: NoticeLevel::Error,
        text,
    };
    match StatisticsFile::load(path) {
        Ok(Some(document)) => LoadedStatistics {
            document,
            writable: true,
            notes: Vec::new(),
        },
        Ok(None) => fresh(true, Vec::new()),
        Err(e @ PersistError::Format { .. }) => match set_aside(path, now_unix_s) {
            Ok(to) => fresh(
                true,
                vec![Notice {
                    level: NoticeLevel::Warning,
                    text: format!(
                        "statistics set aside as {}, learning afresh: {e}",
                        to.file_name().unwrap_or_default().to_string_lossy()
                    ),
                }],
            ),
            Err(why) => fresh(
                false,
                vec![error(format!(
                    "statistics will not be saved: {e}; cannot set it aside: {why}"
                ))],
            ),
        },
        Err(e) => fresh(
            false,
            vec![error(format!("statistics will not be saved: {e}"))],
        ),
    }
}

/// Renames `path` to a free `NAME.unreadable-SECONDS[-N]` beside it.
fn set_aside(path: &Path, now_unix_s: u64) -> std::io::Result<PathBuf> {
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| "statistics".into());
    let dir = parent_dir(path);
    for n in 0..1000u32 {
        let suffix = if n == 0 {
            String::new()
        } else {
            format!("-{n}")
        };
        let to = dir.join(format!("{name}.unreadable-{now_unix_s}{suffix}"));
        if fs::symlink_metadata(&to).is_err() {
            fs::rename(path, &to)?;
            File::open(&dir)?.sync_all()?;
            return Ok(to);
        }
    }
    Err(std::io::Error::other("no free name to set it aside"))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::BoatConfig;

    fn paper_state(times: serde_json::Value, attempts: u32) -> serde_json::Value {
        serde_json::json!({"times": times, "attempts": attempts, "successes": 1, "failures": attempts - 1})
    }

    fn paper_helm(procedures: &[&str]) -> Helm {
        let mut config = BoatConfig::default();
        config.tack.strategy = crate::helm::Strategy::Paper;
        config.tack.procedures = procedures.iter().map(|s| s.to_string()).collect();
        Helm::new(&config.helm_params()).expect("helm")
    }

    fn document() -> StatisticsFile {
        let mut f = StatisticsFile::default();
        f.strategies.insert(
            "paper".into(),
            vec![ProcedureStatistics {
                name: "BasicTack".into(),
                state: paper_state(serde_json::json!([7.0, 45.0]), 2),
            }],
        );
        f.strategies.insert(
            "aging".into(),
            vec![ProcedureStatistics {
                name: "BasicJibe".into(),
                state: serde_json::json!({"anything": "of its own"}),
            }],
        );
        f
    }

    fn temp(name: &str) -> PathBuf {
        let dir =
            std::env::temp_dir().join(format!("windward-persist-{}-{name}", std::process::id()));
        let _ = fs::remove_dir_all(&dir);
        fs::create_dir_all(&dir).expect("dir");
        dir.join("selector.json")
    }

    #[test]
    fn restores_by_name_into_a_changed_list() {
        let mut doc = document();
        let mut helm = paper_helm(&["BasicTack", "TackSheetOut", "BasicJibe"]);
        assert!(doc.restore(&mut helm, "paper").is_empty());
        let saved = SelectorStatistics::of(&helm, "paper");
        assert_eq!(
            saved.procedures[0].state["times"],
            serde_json::json!([7.0, 45.0])
        );
        assert_eq!(saved.attempts(), 2);
        // Another list, in another order: what remains is restored by name.
        let mut other = paper_helm(&["BasicJibe", "BasicTack"]);
        assert!(doc.restore(&mut other, "paper").is_empty());
        let r = other.selector().ranking();
        let bt = r.iter().find(|e| e.procedure == 1).expect("BasicTack");
        assert_eq!(bt.times, vec![7.0, 45.0]);
    }

    #[test]
    fn a_strategy_updates_only_its_own_statistics() {
        let mut doc = document();
        let before_aging = doc.strategies["aging"].clone();
        // A paper helm without BasicTack learns of BasicJibe.
        let mut helm = paper_helm(&["BasicJibe"]);
        doc.restore(&mut helm, "paper");
        let mut now = SelectorStatistics::of(&helm, "paper");
        now.procedures[0].state = paper_state(serde_json::json!([5.0]), 1);
        doc.merge(&now);
        assert_eq!(doc.strategies["aging"], before_aging, "aging untouched");
        let paper = &doc.strategies["paper"];
        let names: Vec<&str> = paper.iter().map(|p| p.name.as_str()).collect();
        // BasicTack, no longer in the list, is kept; BasicJibe is the new state.
        assert_eq!(names, ["BasicTack", "BasicJibe"]);
        assert_eq!(paper[1].state["times"], serde_json::json!([5.0]));
        // A strategy seen for the first time gets its own list.
        doc.merge(&SelectorStatistics {
            strategy: "fixed:BasicTack".into(),
            procedures: Vec::new(),
        });
        assert_eq!(doc.strategies.len(), 3);
    }

    #[test]
    fn a_refused_entry_is_kept_not_overwritten() {
        let mut doc = document();
        let bad = paper_state(serde_json::json!([-1.0]), 1);
        doc.strategies.get_mut("paper").expect("paper")[0].state = bad.clone();
        let mut helm = paper_helm(&["BasicTack", "BasicJibe"]);
        let notes = doc.restore(&mut helm, "paper");
        assert_eq!(notes.len(), 1);
        assert!(
            notes[0].contains("BasicTack") && notes[0].contains("unreadable"),
            "{notes:?}"
        );
        assert_eq!(doc.unreadable.len(), 1);
        assert_eq!(doc.unreadable[0].state, bad);
        // The helm's fresh state is saved beside it; the refused one stays.
        doc.merge(&SelectorStatistics::of(&helm, "paper"));
        let back = StatisticsFile::from_bytes(&doc.to_bytes().expect("bytes")).expect("parse");
        assert_eq!(back.unreadable[0].state, bad);
        assert_eq!(back, doc);
    }

    #[test]
    fn reads_version_1_as_its_strategy() {
        let v1 = serde_json::json!({
            "schema": STATISTICS_SCHEMA_V1,
            "strategy": "paper",
            "procedures": [{"name": "BasicTack", "state": paper_state(serde_json::json!([7.0]), 1)}],
        });
        let doc = StatisticsFile::from_bytes(v1.to_string().as_bytes()).expect("v1");
        assert_eq!(doc.schema, STATISTICS_SCHEMA);
        assert_eq!(doc.strategy("paper").expect("paper").attempts(), 1);
        for (bad, why) in [
            (&b"{ not json"[..], "key must be a string"),
            (
                br#"{"schema": "windward.selector/9", "strategies": {}}"#,
                "windward.selector/9",
            ),
            (br#"{"strategies": {}}"#, "schema"),
            (
                br#"{"schema": "windward.selector/2", "strategies": {}, "extra": 1}"#,
                "extra",
            ),
        ] {
            let e = StatisticsFile::from_bytes(bad).expect_err("refused");
            assert!(e.contains(why), "{e}");
        }
    }

    #[test]
    fn round_trip_and_missing_file() {
        let p = temp("rt");
        assert!(StatisticsFile::load(&p).expect("load").is_none());
        document().save(&p).expect("save");
        assert_eq!(StatisticsFile::load(&p).expect("load"), Some(document()));
        // No temporary file is left behind.
        let left: Vec<_> = fs::read_dir(p.parent().expect("dir"))
            .expect("list")
            .filter_map(|e| e.ok())
            .filter(|e| e.file_name().to_string_lossy().ends_with(".tmp"))
            .collect();
        assert!(left.is_empty());
        fs::write(&p, b"{ not json").expect("write");
        let e = StatisticsFile::load(&p).expect_err("corrupt");
        assert!(e.to_string().contains("selector.json"), "{e}");
        let _ = fs::remove_dir_all(p.parent().expect("dir"));
    }

    #[test]
    fn an_unparsable_file_is_set_aside_whole() {
        let p = temp("aside");
        let garbage = b"\x1b]0;owned\x07{ not json at all";
        for n in 0..2 {
            fs::write(&p, garbage).expect("write");
            let loaded = load_or_set_aside(&p, 1_700_000_000);
            assert!(loaded.writable);
            assert_eq!(loaded.document, StatisticsFile::default());
            assert_eq!(loaded.notes.len(), 1);
            assert_eq!(loaded.notes[0].level, NoticeLevel::Warning);
            let suffix = if n == 0 { "" } else { "-1" };
            let aside = p.with_file_name(format!("selector.json.unreadable-1700000000{suffix}"));
            let aside_name = aside
                .file_name()
                .expect("name")
                .to_string_lossy()
                .into_owned();
            assert!(loaded.notes[0].text.starts_with("statistics set aside as "));
            assert!(
                loaded.notes[0].text.contains(&aside_name),
                "{:?}",
                loaded.notes
            );
            assert_eq!(fs::read(&aside).expect("set aside"), garbage);
            assert!(!p.exists());
        }
        // Too large: set aside as well, without reading it.
        let f = File::create(&p).expect("create");
        f.set_len(MAX_STATISTICS_BYTES + 1).expect("grow");
        let loaded = load_or_set_aside(&p, 1_700_000_001);
        assert!(loaded.writable && !p.exists(), "{:?}", loaded.notes);
        let _ = fs::remove_dir_all(p.parent().expect("dir"));
    }

    #[test]
    fn a_path_that_is_not_a_file_is_left_alone_and_not_written() {
        let p = temp("dir");
        fs::create_dir_all(&p).expect("a folder where the file should be");
        let loaded = load_or_set_aside(&p, 1);
        assert!(!loaded.writable);
        assert_eq!(loaded.notes[0].level, NoticeLevel::Error);
        assert!(
            loaded.notes[0].text.contains("not a regular file"),
            "{:?}",
            loaded.notes
        );
        assert!(p.is_dir());
        let missing = temp("none");
        let loaded = load_or_set_aside(&missing, 1);
        assert!(loaded.writable && loaded.notes.is_empty());
        let _ = fs::remove_dir_all(p.parent().expect("dir"));
    }
}
