//! A mission file to upload to the boat (`windward connect --upload FILE`): read with the
//! link's formats ([`link::mission::format`]: Windward's TOML, QGroundControl's `.plan`, the
//! `QGC WPL 110` waypoint file, by extension), validated as the boat validates it, and turned
//! into the MISSION and FENCE lists the mission protocol sends
//! ([`link::mission::items::to_items`]). A file that does not read is refused here, before
//! anything is sent.

use std::path::Path;

use link::dialect::generated::MavMissionType;
use link::mission::format::{Format, read_mission};
use link::mission::{Item, to_items};

use crate::mission::MissionMap;

/// A mission read from a file, ready to be offered to the operator and uploaded.
#[derive(Debug, Clone, PartialEq)]
pub struct MissionUpload {
    /// The file, as given.
    pub file: String,
    /// What it draws (its name, tasks and marks, for the confirmation).
    pub map: MissionMap,
    /// The lists to upload, in order: MISSION, then FENCE (the safety zone and obstacles;
    /// empty when the mission has none).
    pub lists: Vec<(MavMissionType, Vec<Item>)>,
}

/// Reads `path` as a mission to upload; the error names the file.
pub fn read(path: &Path) -> Result<MissionUpload, String> {
    let file = path.display().to_string();
    let format = Format::from_path(path).ok_or_else(|| {
        format!(
            "{file}: not a mission file by its extension (.toml, .plan, .waypoints, .wpl, .txt)"
        )
    })?;
    let text = std::fs::read_to_string(path).map_err(|e| format!("{file}: {e}"))?;
    let mission = read_mission(&text, &file, format).map_err(|e| e.to_string())?;
    let items = to_items(&mission);
    // The boat reads each list with the others in force: the MISSION first (a refusal then
    // changes nothing), then the FENCE, empty for a mission without a zone or obstacles, so
    // the old zone does not stay in force under the new course.
    let lists = vec![
        (MavMissionType::MAV_MISSION_TYPE_MISSION, items.mission),
        (MavMissionType::MAV_MISSION_TYPE_FENCE, items.fence),
    ];
    Ok(MissionUpload {
        file,
        map: MissionMap::of(&mission),
        lists,
    })
}

impl MissionUpload {
    /// One line for the log: the name, the file and what it holds.
    pub fn summary(&self) -> String {
        let m = &self.map;
        format!(
            "{} ({}): {} tasks, {} marks{}",
            m.name,
            self.file,
            m.tasks.len(),
            m.marks.len(),
            if m.zone.is_some() {
                ", safety zone"
            } else {
                ""
            }
        )
    }
}
