//! The parameter editor's state and transitions: the list the boat reports (PARAM_VALUE), a
//! filter (`/`), editing a value (typed, or Tab through the named values), the fate of each
//! value sent ([`ParamStatus`]), and parameter sets ([`crate::paramfile`]): written to a
//! file (`w`), read from one and compared with the boat (`l`), the boat compared with the
//! declared defaults (`d`); the differences shown are sent with Enter.
//!
//! No file is touched here: saving and loading leave a [`FileJob`] for the session to do
//! ([`crate::session::Session`]), which hands the result back ([`App::params_saved`],
//! [`App::params_loaded`]).

use crate::action::Action;
use crate::outgoing::Outgoing;
use crate::paramfile::{self, DiffRow};
use crate::params::{PARAM_SET_TIMEOUT, ParamEntry, ParamStatus};
use crate::state::{App, Level};

/// The file a set is saved to or loaded from unless the operator types another.
pub const DEFAULT_PARAM_FILE: &str = "windward.parm";

/// Longest text typed into the editor (a value, a filter, a path).
const MAX_TYPED: usize = 200;

/// Which file operation a path is typed for.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FileOp {
    /// Write the boat's parameters to the file.
    Save,
    /// Read a set from the file and compare it with the boat's.
    Load,
}

/// A file operation for the session to carry out.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum FileJob {
    /// Write `text` to `path`.
    Save {
        /// The file.
        path: String,
        /// Its content.
        text: String,
    },
    /// Read `path`.
    Load {
        /// The file.
        path: String,
    },
}

/// The differences shown between the boat's parameters and a set.
#[derive(Debug, Clone, PartialEq)]
pub struct ParamDiff {
    /// Where the set came from (a file, or the declared defaults).
    pub source: String,
    /// The parameters that differ.
    pub rows: Vec<DiffRow>,
}

/// The parameter editor's state.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct ParamEditor {
    /// Parameters by index.
    pub entries: Vec<ParamEntry>,
    /// The boat's parameter count.
    pub count: u16,
    /// Selected row, among the rows the filter shows.
    pub selected: usize,
    /// The value being typed, when editing.
    pub editing: Option<String>,
    /// Why what was typed was refused locally.
    pub error: Option<String>,
    /// The filter: rows whose name or description hold it (any case).
    pub filter: String,
    /// The filter is being typed.
    pub filtering: bool,
    /// A path being typed, and for what.
    pub path: Option<(FileOp, String)>,
    /// Differences on show.
    pub diff: Option<ParamDiff>,
    /// The outcome of the last file operation.
    pub notice: Option<String>,
    /// A file operation waiting for the session.
    pub file_job: Option<FileJob>,
}

impl ParamEditor {
    /// The positions in [`ParamEditor::entries`] of the rows the filter shows.
    pub fn visible(&self) -> Vec<usize> {
        let f = self.filter.to_lowercase();
        self.entries
            .iter()
            .enumerate()
            .filter(|(_, e)| {
                f.is_empty()
                    || e.name.to_lowercase().contains(&f)
                    || e.spec()
                        .is_some_and(|s| s.description.to_lowercase().contains(&f))
            })
            .map(|(i, _)| i)
            .collect()
    }

    /// The selected parameter.
    pub fn selected_entry(&self) -> Option<&ParamEntry> {
        self.visible()
            .get(self.selected)
            .and_then(|&i| self.entries.get(i))
    }

    fn selected_index(&self) -> Option<usize> {
        self.visible().get(self.selected).copied()
    }

    /// The text being typed into, if any: a path, the filter or a value.
    fn typing(&mut self) -> Option<&mut String> {
        if let Some((_, p)) = &mut self.path {
            Some(p)
        } else if self.filtering {
            Some(&mut self.filter)
        } else {
            self.editing.as_mut()
        }
    }
}

/// Whether `c` may be part of a number typed for a parameter: digits, a decimal point, a
/// sign, an exponent.
fn numeric(c: char) -> bool {
    c.is_ascii_digit() || matches!(c, '.' | '-' | '+' | 'e' | 'E')
}

impl App {
    /// An action of the parameter editor; returns what to send.
    pub(crate) fn param_action(&mut self, action: Action) -> Vec<Outgoing> {
        let mut out = Vec::new();
        let p = &mut self.params;
        match action {
            Action::ParamUp => p.selected = p.selected.saturating_sub(1),
            Action::ParamDown => {
                let last = p.visible().len().saturating_sub(1);
                p.selected = (p.selected + 1).min(last);
            }
            Action::ParamEdit => {
                if let Some(e) = p.selected_entry() {
                    p.editing = Some(paramfile::value_text(e.value, e.ty));
                    p.error = None;
                    p.notice = None;
                }
            }
            Action::ParamFilter => {
                p.filtering = true;
                p.error = None;
            }
            Action::ParamSave => {
                p.path = Some((FileOp::Save, DEFAULT_PARAM_FILE.into()));
            }
            Action::ParamLoad => {
                p.path = Some((FileOp::Load, DEFAULT_PARAM_FILE.into()));
            }
            Action::ParamDefaults => {
                let rows = paramfile::diff(&p.entries, &paramfile::defaults(), true);
                p.diff = Some(ParamDiff {
                    source: "the declared defaults".into(),
                    rows,
                });
            }
            Action::NextChoice => {
                let next = p
                    .selected_entry()
                    .zip(p.editing.as_deref())
                    .and_then(|(e, t)| e.next_choice(t));
                if let (Some((v, _)), Some(t)) = (next, &mut p.editing) {
                    *t = v.to_string();
                    p.error = None;
                }
            }
            Action::Input(c) => self.param_input(c),
            Action::Backspace => {
                if let Some(t) = p.typing() {
                    t.pop();
                }
                if p.filtering {
                    p.selected = 0;
                }
                p.error = None;
            }
            Action::Submit => out = self.param_submit(),
            Action::Close => {
                if p.path.is_some() {
                    p.path = None;
                } else if p.diff.is_some() {
                    p.diff = None;
                } else if p.editing.is_some() {
                    p.editing = None;
                    p.error = None;
                } else if p.filtering {
                    p.filtering = false;
                    p.filter.clear();
                    p.selected = 0;
                } else {
                    self.overlay = crate::state::Overlay::None;
                }
            }
            _ => {}
        }
        out
    }

    fn param_input(&mut self, c: char) {
        let p = &mut self.params;
        let value = p.path.is_none() && !p.filtering;
        // A decimal comma is read as the decimal point, and the editor says so: 0,25 is
        // 0.25, never 025.
        let c = if value && c == ',' {
            p.notice = Some("',' read as the decimal point".into());
            '.'
        } else {
            c
        };
        if value && !numeric(c) {
            p.error = Some(format!(
                "{c:?} is not part of a number (digits, '.', '-', 'e'; Tab: named values)"
            ));
            return;
        }
        let filtering = p.filtering;
        if let Some(t) = p.typing()
            && t.len() < MAX_TYPED
        {
            t.push(c);
        }
        if filtering {
            p.selected = 0;
        }
        p.error = None;
    }

    fn param_submit(&mut self) -> Vec<Outgoing> {
        let p = &mut self.params;
        if let Some((op, path)) = p.path.take() {
            p.file_job = Some(match op {
                FileOp::Save => FileJob::Save {
                    text: paramfile::format(
                        &format!(
                            "windward parameters of boat {}, {} of {}",
                            self.link
                                .boat
                                .map_or("?".into(), |(s, c)| format!("{s}:{c}")),
                            p.entries.len(),
                            p.count
                        ),
                        &p.entries,
                    ),
                    path,
                },
                FileOp::Load => FileJob::Load { path },
            });
            return Vec::new();
        }
        if p.filtering {
            p.filtering = false;
            return Vec::new();
        }
        if let Some(diff) = p.diff.take() {
            return self.send_diff(&diff);
        }
        let Some(text) = p.editing.clone() else {
            return Vec::new();
        };
        let Some(i) = p.selected_index() else {
            return Vec::new();
        };
        match p.entries[i].check(&text) {
            Ok(v) => {
                p.editing = None;
                p.error = None;
                vec![self.param_set(i, v)]
            }
            Err(why) => {
                p.error = Some(why);
                Vec::new()
            }
        }
    }

    /// Sends `value` for entry `i`, marking it pending.
    fn param_set(&mut self, i: usize, value: f32) -> Outgoing {
        let e = &mut self.params.entries[i];
        e.status = ParamStatus::Pending {
            requested: value,
            previous: e.value,
            since: self.now,
        };
        Outgoing::ParamSet {
            name: e.name.clone(),
            value,
            ty: e.ty,
        }
    }

    fn send_diff(&mut self, diff: &ParamDiff) -> Vec<Outgoing> {
        let mut out = Vec::new();
        for r in diff.rows.iter().filter(|r| r.sendable.is_ok()) {
            let (Some(v), Some(i)) = (
                r.set,
                self.params.entries.iter().position(|e| e.name == r.name),
            ) else {
                continue;
            };
            out.push(self.param_set(i, v));
        }
        let skipped = diff.rows.len() - out.len();
        let mut line = format!("parameters from {}: {} sent", diff.source, out.len());
        if skipped > 0 {
            line.push_str(&format!(", {skipped} not sendable"));
        }
        self.log(Level::Info, line);
        out
    }

    /// The session wrote (or failed to write) the set to `path`.
    pub fn params_saved(&mut self, path: &str, result: Result<(), String>) {
        let (level, text) = match result {
            Ok(()) => (
                Level::Info,
                format!("{} parameters saved to {path}", self.params.entries.len()),
            ),
            Err(e) => (Level::Error, format!("parameters not saved: {path}: {e}")),
        };
        self.params.notice = Some(text.clone());
        self.log(level, text);
    }

    /// The session read `path` (its text, or why it could not): the differences with the
    /// boat are shown, or why the file is refused.
    pub fn params_loaded(&mut self, path: &str, text: Result<String, String>) {
        match text.and_then(|t| paramfile::parse(path, &t)) {
            Ok(set) => {
                let rows = paramfile::diff(&self.params.entries, &set, true);
                let notice = format!("{path}: {} parameters, {} differ", set.len(), rows.len());
                self.params.notice = Some(notice.clone());
                self.log(Level::Info, notice);
                self.params.diff = Some(ParamDiff {
                    source: path.to_owned(),
                    rows,
                });
            }
            Err(e) => {
                self.params.notice = Some(e.clone());
                self.log(Level::Error, format!("parameters not loaded: {e}"));
            }
        }
    }

    /// A PARAM_VALUE: the entry stored, and the fate of a value sent for it.
    pub(crate) fn param_value(&mut self, name: String, value: f32, ty: u8, index: u16, count: u16) {
        self.params.count = count;
        let pos = self.params.entries.iter().position(|e| e.name == name);
        let old_status = pos.map_or(ParamStatus::Idle, |i| self.params.entries[i].status);
        let status = match old_status {
            ParamStatus::Pending {
                requested,
                previous,
                ..
            }
            | ParamStatus::Unanswered {
                requested,
                previous,
            } => {
                let s = ParamStatus::answered(requested, previous, value);
                let level = match s {
                    ParamStatus::Refused { .. } => Level::Warning,
                    _ => Level::Info,
                };
                let text = match s {
                    ParamStatus::Accepted => format!("param {name} = {value}"),
                    ParamStatus::Refused { .. } => {
                        format!("param {name}: {requested} refused, still {value}")
                    }
                    _ => format!("param {name}: {requested} taken, changed to {value}"),
                };
                self.log(level, text);
                s
            }
            s => s,
        };
        let entry = ParamEntry {
            name,
            value,
            ty,
            index,
            status,
        };
        match pos {
            Some(i) => self.params.entries[i] = entry,
            None => {
                let at = self.params.entries.partition_point(|e| e.index < index);
                self.params.entries.insert(at, entry);
            }
        }
    }

    /// Values sent and not answered within [`PARAM_SET_TIMEOUT`] are reported unanswered.
    pub(crate) fn param_timeouts(&mut self) {
        let mut timed_out = Vec::new();
        for e in &mut self.params.entries {
            if let ParamStatus::Pending {
                requested,
                previous,
                since,
            } = e.status
                && self.now.saturating_sub(since) >= PARAM_SET_TIMEOUT
            {
                e.status = ParamStatus::Unanswered {
                    requested,
                    previous,
                };
                timed_out.push(e.name.clone());
            }
        }
        for n in timed_out {
            self.log(Level::Warning, format!("param {n}: no answer"));
        }
    }
}
