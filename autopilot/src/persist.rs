//! Data that must never be lost, written so that a crash at any moment leaves the last good
//! state readable: the selector's statistics.
//!
//! [`write_atomically`] writes a temporary file beside the target, fsyncs it, renames it over the
//! target and fsyncs the directory: a reader sees either the old file or the new one, whole.

use crate::helm::Helm;
use serde::{Deserialize, Serialize};
use std::fs::{self, File, OpenOptions};
use std::io::Write;
use std::path::{Path, PathBuf};

/// The version of the statistics file.
pub const STATISTICS_SCHEMA: &str = "windward.selector/1";

/// Writes `bytes` to `path` atomically (temporary file, fsync, rename, fsync of the folder).
pub fn write_atomically(path: &Path, bytes: &[u8]) -> std::io::Result<()> {
    let dir = path
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .map(Path::to_path_buf)
        .unwrap_or_else(|| PathBuf::from("."));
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

/// One procedure's learned state, by name.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ProcedureStatistics {
    /// Procedure name.
    pub name: String,
    /// What the strategy learned of it (its own format).
    pub state: serde_json::Value,
}

/// The selector's statistics as saved on the boat.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SelectorStatistics {
    /// `windward.selector/1`.
    pub schema: String,
    /// The strategy that learned them (`paper`, `adaptive`, `fixed:NAME`).
    pub strategy: String,
    /// Per procedure, by name (so a change of the procedure list keeps what remains).
    pub procedures: Vec<ProcedureStatistics>,
}

impl SelectorStatistics {
    /// What the helm's strategy has learned.
    pub fn of(helm: &Helm, strategy: &str) -> Self {
        let s = helm.selector();
        Self {
            schema: STATISTICS_SCHEMA.into(),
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

    /// Restores them into the helm's strategy, by procedure name. Procedures no longer in the
    /// list are dropped; new ones start fresh. Returns a note per procedure not restored.
    pub fn restore(&self, helm: &mut Helm, strategy: &str) -> Vec<String> {
        let mut notes = Vec::new();
        if self.strategy != strategy {
            notes.push(format!(
                "statistics of strategy {:?} not used by strategy {strategy:?}",
                self.strategy
            ));
            return notes;
        }
        let names = helm.procedure_names();
        for p in &self.procedures {
            match names.iter().position(|n| *n == p.name) {
                Some(i) => {
                    if let Err(e) = helm.selector_mut().restore_procedure(i, &p.state) {
                        notes.push(format!("{}: not restored: {e}", p.name));
                    }
                }
                None => notes.push(format!("{}: no longer in the procedure list", p.name)),
            }
        }
        notes
    }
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
}

impl SelectorStatistics {
    /// Saves atomically.
    pub fn save(&self, path: &Path) -> Result<(), PersistError> {
        let text = serde_json::to_vec_pretty(self).map_err(|e| PersistError::Format {
            path: path.to_path_buf(),
            message: e.to_string(),
        })?;
        write_atomically(path, &text).map_err(|source| PersistError::Io {
            path: path.to_path_buf(),
            source,
        })
    }

    /// Loads; `Ok(None)` when the file does not exist yet.
    pub fn load(path: &Path) -> Result<Option<Self>, PersistError> {
        let bytes = match fs::read(path) {
            Ok(b) => b,
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(None),
            Err(source) => {
                return Err(PersistError::Io {
                    path: path.to_path_buf(),
                    source,
                });
            }
        };
        let s: Self = serde_json::from_slice(&bytes).map_err(|e| PersistError::Format {
            path: path.to_path_buf(),
            message: e.to_string(),
        })?;
        if s.schema != STATISTICS_SCHEMA {
            return Err(PersistError::Format {
                path: path.to_path_buf(),
                message: format!("schema {:?}", s.schema),
            });
        }
        Ok(Some(s))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn stats() -> SelectorStatistics {
        SelectorStatistics {
            schema: STATISTICS_SCHEMA.into(),
            strategy: "paper".into(),
            procedures: vec![ProcedureStatistics {
                name: "BasicTack".into(),
                state: serde_json::json!({"times": [7.0, 45.0], "attempts": 2, "successes": 1, "failures": 1}),
            }],
        }
    }

    #[test]
    fn restores_by_name_into_a_changed_list() {
        use crate::config::BoatConfig;
        let mut config = BoatConfig::default();
        config.tack.strategy = "paper".into();
        let mut helm = Helm::new(&config).expect("helm");
        assert!(stats().restore(&mut helm, "paper").is_empty());
        let saved = SelectorStatistics::of(&helm, "paper");
        assert_eq!(
            saved.procedures[0].state["times"],
            serde_json::json!([7.0, 45.0])
        );
        // A list without BasicTack, in another order: what remains is kept, by name.
        config.tack.procedures = vec!["BasicJibe".into(), "BasicTack".into()];
        let mut other = Helm::new(&config).expect("helm");
        assert!(
            saved
                .restore(&mut other, "paper")
                .iter()
                .all(|n| !n.contains("BasicTack:"))
        );
        let r = other.selector().ranking();
        let bt = r.iter().find(|e| e.procedure == 1).expect("BasicTack");
        assert_eq!(bt.times, vec![7.0, 45.0]);
        // Another strategy's statistics are not forced in.
        assert!(!saved.restore(&mut other, "adaptive").is_empty());
        // A malformed state is refused.
        let mut bad = stats();
        bad.procedures[0].state =
            serde_json::json!({"times": [-1.0], "attempts": 1, "successes": 0, "failures": 1});
        assert!(bad.restore(&mut helm, "paper")[0].contains("not restored"));
    }

    #[test]
    fn round_trip_and_missing_file() {
        let dir = std::env::temp_dir().join(format!("windward-persist-{}", std::process::id()));
        fs::create_dir_all(&dir).expect("dir");
        let p = dir.join("selector.json");
        let _ = fs::remove_file(&p);
        assert!(SelectorStatistics::load(&p).expect("load").is_none());
        stats().save(&p).expect("save");
        assert_eq!(SelectorStatistics::load(&p).expect("load"), Some(stats()));
        // No temporary file is left behind.
        let left: Vec<_> = fs::read_dir(&dir)
            .expect("list")
            .filter_map(|e| e.ok())
            .filter(|e| e.file_name().to_string_lossy().ends_with(".tmp"))
            .collect();
        assert!(left.is_empty());
        fs::write(&p, b"{ not json").expect("write");
        let e = SelectorStatistics::load(&p).expect_err("corrupt");
        assert!(e.to_string().contains("selector.json"), "{e}");
        let _ = fs::remove_dir_all(&dir);
    }
}
