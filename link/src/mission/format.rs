//! The mission file formats and what they share: Windward's TOML (`contract::mission`),
//! QGroundControl's `.plan` ([`super::plan`]) and the `QGC WPL 110` waypoint file of MAVProxy
//! and Mission Planner ([`super::wpl`]); reading any of them into a [`Mission`] and writing a
//! mission in any of them (`autopilot mission convert`).

use std::fmt;
use std::path::Path;

use contract::mission::Mission;

use super::items::{Item, ItemError, MissionItems, e7_to_degrees, from_items, is_global, to_items};
use super::{plan, wpl};
use crate::dialect::generated::{MavFrame, MavMissionType};

/// A mission file format.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Format {
    /// Windward's TOML (`assets/missions/README.md`).
    Toml,
    /// QGroundControl's JSON plan (`.plan`): mission, geofence and rally points.
    Plan,
    /// The `QGC WPL 110` text file (`.waypoints`, `.txt`): the mission items only.
    Waypoints,
}

impl Format {
    /// The names `--from`/`--to` take.
    pub const NAMES: &'static str = "toml, plan, waypoints";

    /// The format named `name` (`toml`, `plan`, `waypoints`).
    pub fn from_name(name: &str) -> Option<Format> {
        match name {
            "toml" => Some(Format::Toml),
            "plan" => Some(Format::Plan),
            "waypoints" | "wpl" => Some(Format::Waypoints),
            _ => None,
        }
    }

    /// The format of a file by its extension: `.toml`, `.plan`, `.waypoints`/`.wpl`/`.txt`.
    pub fn from_path(path: &Path) -> Option<Format> {
        match path.extension()?.to_str()? {
            "toml" => Some(Format::Toml),
            "plan" => Some(Format::Plan),
            "waypoints" | "wpl" | "txt" => Some(Format::Waypoints),
            _ => None,
        }
    }
}

/// Why a mission file could not be read or written: the file, the place in it (a line and
/// field, or a JSON path) and the reason.
#[derive(Debug, Clone, PartialEq)]
pub struct FileError {
    /// The file.
    pub file: String,
    /// Where in it (empty for the file as a whole).
    pub place: String,
    /// What is wrong.
    pub why: String,
}

impl FileError {
    /// An error at `place` of `file`.
    pub fn new(file: &str, place: impl Into<String>, why: impl Into<String>) -> Self {
        Self {
            file: file.to_string(),
            place: place.into(),
            why: why.into(),
        }
    }

    /// The items of `file` refused as a mission, at `place` (how the file names that item).
    pub fn items(file: &str, place: String, error: &ItemError) -> Self {
        Self::new(file, place, error.to_string())
    }
}

impl fmt::Display for FileError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.place.is_empty() {
            write!(f, "{}: {}", self.file, self.why)
        } else {
            write!(f, "{}: {}: {}", self.file, self.place, self.why)
        }
    }
}

impl std::error::Error for FileError {}

/// An item's seven params as a file writes them: params 1-4 and 7 by their shortest
/// decimal, x and y as degrees in a global frame (plain numbers otherwise).
pub fn file_params(item: &Item) -> [f64; 7] {
    let n = |v: f32| -> f64 { v.to_string().parse().unwrap_or(f64::from(v)) };
    let (x, y) = if is_global(item.frame) {
        (e7_to_degrees(item.x), e7_to_degrees(item.y))
    } else {
        (f64::from(item.x), f64::from(item.y))
    };
    let [p1, p2, p3, p4] = item.params;
    [n(p1), n(p2), n(p3), n(p4), x, y, n(item.z)]
}

/// The item a file describes by its fields; `params[4..6]` are degrees in a global frame.
/// Returns the index (0-based) of a param that cannot be an item's (x or y out of range).
pub fn file_item(
    mission_type: MavMissionType,
    seq: u16,
    frame: MavFrame,
    command: u16,
    params: [f64; 7],
    current: bool,
    autocontinue: bool,
) -> Result<Item, usize> {
    let int = |v: f64, scale: f64, index: usize| -> Result<i32, usize> {
        if v.is_nan() {
            return Ok(0);
        }
        let scaled = (v * scale).round();
        if scaled.is_finite() && scaled.abs() <= f64::from(i32::MAX) {
            Ok(scaled as i32)
        } else {
            Err(index)
        }
    };
    let scale = if is_global(frame) { 1e7 } else { 1.0 };
    Ok(Item {
        seq,
        frame,
        command,
        current,
        autocontinue,
        params: [
            params[0] as f32,
            params[1] as f32,
            params[2] as f32,
            params[3] as f32,
        ],
        x: int(params[4], scale, 4)?,
        y: int(params[5], scale, 5)?,
        z: params[6] as f32,
        mission_type,
    })
}

/// The frame of a file's number, or None when MAVLink has no such frame.
pub fn frame_of(number: u64) -> Option<MavFrame> {
    num_traits::FromPrimitive::from_u64(number)
}

/// Reads the items of a file in `format` (not TOML, which is no list of items).
fn read_items(text: &str, file: &str, format: Format) -> Result<(MissionItems, Places), FileError> {
    match format {
        Format::Plan => plan::parse(text, file),
        Format::Waypoints => wpl::parse(text, file).map(|items| {
            let places = Places::lines(&items);
            (
                MissionItems {
                    mission: items,
                    ..MissionItems::default()
                },
                places,
            )
        }),
        Format::Toml => Err(FileError::new(
            file,
            "",
            "a TOML mission is not a list of items",
        )),
    }
}

/// How a file names each item, for errors: per list, the item's place by sequence number.
#[derive(Debug, Clone, Default)]
pub struct Places {
    /// The MISSION items' places.
    pub mission: Vec<String>,
    /// The FENCE items' places.
    pub fence: Vec<String>,
    /// The RALLY items' places.
    pub rally: Vec<String>,
}

impl Places {
    /// One line per item, after the header line (the `QGC WPL 110` file).
    fn lines(items: &[Item]) -> Places {
        Places {
            mission: items
                .iter()
                .map(|i| format!("line {}", usize::from(i.seq) + 2))
                .collect(),
            ..Places::default()
        }
    }

    fn of(&self, e: &ItemError) -> String {
        let list = match e.mission_type {
            MavMissionType::MAV_MISSION_TYPE_FENCE => &self.fence,
            MavMissionType::MAV_MISSION_TYPE_RALLY => &self.rally,
            _ => &self.mission,
        };
        e.seq
            .and_then(|s| list.get(usize::from(s)))
            .cloned()
            .unwrap_or_default()
    }
}

/// Reads a mission from `text` in `format`; `file` names it in errors and gives the name.
pub fn read_mission(text: &str, file: &str, format: Format) -> Result<Mission, FileError> {
    if format == Format::Toml {
        return Mission::from_toml_str(text, file)
            .map_err(|e| FileError::new(file, "", strip(&e.to_string(), file)));
    }
    let (items, places) = read_items(text, file, format)?;
    from_items(&items, file).map_err(|e| FileError::items(file, places.of(&e), &e))
}

/// A message that starts with `file: ` without it (the error adds it back).
fn strip(message: &str, file: &str) -> String {
    message
        .strip_prefix(&format!("{file}: "))
        .unwrap_or(message)
        .to_string()
}

/// Writes a mission in `format`; `file` names the output in errors.
pub fn write_mission(mission: &Mission, file: &str, format: Format) -> Result<String, FileError> {
    match format {
        Format::Toml => mission
            .to_toml_string()
            .map_err(|e| FileError::new(file, "", strip(&e.to_string(), mission.source()))),
        Format::Plan => Ok(plan::write(&to_items(mission))),
        Format::Waypoints => {
            let items = to_items(mission);
            if !items.fence.is_empty() {
                return Err(FileError::new(
                    file,
                    "",
                    format!(
                        "a QGC WPL 110 file holds the mission items only: the safety zone ({} \
                         fence items) cannot be written; write a .plan, which holds both",
                        items.fence.len()
                    ),
                ));
            }
            Ok(wpl::write(&items.mission))
        }
    }
}

/// Reads `input` (its format given, or by its extension) and writes it to `output` (likewise):
/// `autopilot mission convert`. Returns the mission converted.
pub fn convert(
    input: &Path,
    from: Option<Format>,
    output: &Path,
    to: Option<Format>,
) -> Result<Mission, FileError> {
    let format_of = |path: &Path, given: Option<Format>, flag: &str| {
        given.or_else(|| Format::from_path(path)).ok_or_else(|| {
            FileError::new(
                &path.display().to_string(),
                "",
                format!(
                    "unknown format: name it by the extension (.toml, .plan, .waypoints) or by \
                     {flag} ({})",
                    Format::NAMES
                ),
            )
        })
    };
    let from = format_of(input, from, "--from")?;
    let to = format_of(output, to, "--to")?;
    let in_name = input.display().to_string();
    let out_name = output.display().to_string();
    let text = std::fs::read_to_string(input)
        .map_err(|e| FileError::new(&in_name, "", format!("cannot read: {e}")))?;
    let mission = read_mission(&text, &in_name, from)?;
    let written = write_mission(&mission, &out_name, to)?;
    std::fs::write(output, written)
        .map_err(|e| FileError::new(&out_name, "", format!("cannot write: {e}")))?;
    Ok(mission)
}
