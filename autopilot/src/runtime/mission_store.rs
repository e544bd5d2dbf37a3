//! The mission the boat sails as the mission protocol sees it: its MISSION, FENCE and RALLY
//! items in force, a ground station's upload decided by the rules of a mission file, and the
//! accepted mission persisted so that it is sailed again after a restart.
//!
//! - An upload of one list is read with the two others in force (`link::mission::from_items`)
//!   and validated by `contract::mission`'s own rules; refused, it is answered with the
//!   item's MAV_MISSION_RESULT and a STATUSTEXT naming the item (`MISSION item 3: ...`), and
//!   nothing changes. Accepted, it is written to the store (when there is one) and then sailed
//!   from its first task; the items stay as uploaded, so a download reads them back identical.
//! - The store (`--mission-store FILE`, `mission_store = FILE` in a run configuration) is the
//!   accepted mission as a mission file (`assets/missions/README.md`), written atomically
//!   (temporary file, fsync, rename, fsync of the folder: never half a file). At start, a
//!   store that holds a mission is sailed instead of the configured `--mission` (said in a
//!   standing notice); one that does not read is left alone, said, and the configured mission
//!   is sailed. Deleting the file goes back to `--mission`.
//! - MISSION_CLEAR_ALL of the FENCE or RALLY list empties it (a mission without a safety
//!   zone); of the MISSION list (or all lists) it is DENIED: the boat always sails a mission,
//!   a ground station uploads another one instead.
//! - MISSION_CURRENT speaks in items: `seq` is the item of the task sailed, `total` the
//!   MISSION list's length (what a download gets); a task completed is MISSION_ITEM_REACHED
//!   with its item; MISSION_SET_CURRENT / MAV_CMD_DO_SET_MISSION_CURRENT name an item (item 0,
//!   home, is the first task).

use std::path::{Path, PathBuf};

use crate::navigation::events::NavEvent;
use crate::navigation::mission::Mission;
use crate::persist::{Notice, NoticeLevel};
use crate::vessel::{Vessel, VesselStep};
use link::Downlink;
use link::dialect::generated::{MavMissionResult, MavMissionType};
use link::mission::protocol::MISSION_TYPES;
use link::mission::protocol::server::Decision;
use link::mission::{Item, MissionItems, from_items, to_items};
use link::telemetry::MissionProgress;

/// The boat's mission as items, and where an accepted upload persists.
#[derive(Debug, Clone)]
pub struct MissionStore {
    path: Option<PathBuf>,
    items: MissionItems,
}

/// Why an upload or a clear is refused: the MISSION_ACK result and the words.
type Refusal = (MavMissionResult, String);

impl MissionStore {
    /// The vessel's mission as items, persisted nowhere.
    pub fn in_memory(vessel: &Vessel) -> Self {
        Self {
            path: None,
            items: to_items(vessel.mission()),
        }
    }

    /// The store at `path`: when it holds a mission, the vessel sails it from now on (a
    /// standing notice says so); when it holds one that does not read or cannot be sailed,
    /// the vessel keeps its mission and a standing notice says why.
    pub fn open(path: &Path, vessel: &mut Vessel) -> Self {
        if path.exists() {
            let notice = match Mission::load(path) {
                Ok(m) => match vessel.set_mission(m) {
                    Ok(()) => Notice {
                        level: NoticeLevel::Warning,
                        text: format!(
                            "sailing the uploaded mission {} (not the configured one)",
                            path.display()
                        ),
                    },
                    Err(e) => Notice {
                        level: NoticeLevel::Error,
                        text: format!("{}: not sailed: {e}", path.display()),
                    },
                },
                Err(e) => Notice {
                    level: NoticeLevel::Error,
                    text: format!("uploaded mission not sailed: {e}"),
                },
            };
            match notice.level {
                NoticeLevel::Warning => tracing::warn!("{}", notice.text),
                NoticeLevel::Error => tracing::error!("{}", notice.text),
            }
            vessel.add_notice(notice);
        }
        Self {
            path: Some(path.to_path_buf()),
            items: to_items(vessel.mission()),
        }
    }

    /// The items in force, one list per mission type, for the link to serve.
    pub fn in_force(&self) -> Vec<Downlink> {
        MISSION_TYPES
            .into_iter()
            .filter_map(|t| {
                Some(Downlink::MissionInForce {
                    mission_type: t,
                    items: self.items.list(t)?.to_vec(),
                })
            })
            .collect()
    }

    /// Decides an upload of `items` as list `mission_type`: the answer for the link (with a
    /// STATUSTEXT for the asker); accepted, the vessel sails the mission.
    pub fn upload(
        &mut self,
        vessel: &mut Vessel,
        decision: Decision,
        mission_type: MavMissionType,
        items: Vec<Item>,
    ) -> Downlink {
        let n = items.len();
        let outcome = self.replace(vessel, mission_type, items).map(|()| {
            format!(
                "{} of {n} items accepted: sailing {} tasks",
                link::mission::items::list_name(mission_type),
                vessel.mission().tasks().len()
            )
        });
        answer(decision, outcome)
    }

    /// Decides a MISSION_CLEAR_ALL of `mission_type`.
    pub fn clear(
        &mut self,
        vessel: &mut Vessel,
        decision: Decision,
        mission_type: MavMissionType,
    ) -> Downlink {
        let outcome = match mission_type {
            MavMissionType::MAV_MISSION_TYPE_FENCE | MavMissionType::MAV_MISSION_TYPE_RALLY => self
                .replace(vessel, mission_type, Vec::new())
                .map(|()| format!("{} cleared", link::mission::items::list_name(mission_type))),
            _ => Err((
                MavMissionResult::MAV_MISSION_DENIED,
                "the boat always sails a mission: upload another one instead of clearing it"
                    .to_string(),
            )),
        };
        answer(decision, outcome)
    }

    /// The mission with list `mission_type` replaced by `items`, validated, persisted and
    /// sailed; on refusal nothing changes.
    fn replace(
        &mut self,
        vessel: &mut Vessel,
        mission_type: MavMissionType,
        items: Vec<Item>,
    ) -> Result<(), Refusal> {
        let mut candidate = self.items.clone();
        let list = candidate.list_mut(mission_type).ok_or((
            MavMissionResult::MAV_MISSION_UNSUPPORTED,
            "no such mission type".to_string(),
        ))?;
        *list = items;
        let source = self.path.as_ref().map_or_else(
            || "uploaded mission".to_string(),
            |p| p.display().to_string(),
        );
        let error = |why: String| (MavMissionResult::MAV_MISSION_ERROR, why);
        let mission = from_items(&candidate, &source)
            .map_err(|e| (e.result, format!("mission refused: {e}")))?;
        // The parameters it overrides must hold before anything is written.
        vessel
            .params()
            .boat
            .with_mission_overrides(&mission)
            .map_err(|e| (MavMissionResult::MAV_MISSION_INVALID, e))?;
        if let Some(path) = &self.path {
            let text = mission
                .to_toml_string()
                .map_err(|e| error(format!("mission not saved: {e}")))?;
            crate::persist::write_atomically(path, text.as_bytes())
                .map_err(|e| error(format!("mission not saved to {}: {e}", path.display())))?;
        }
        if let Err(e) = vessel.set_mission(mission) {
            // Put the mission still sailed back in the store.
            if let Some(path) = &self.path
                && let Ok(old) = vessel.mission().to_toml_string()
            {
                let _ = crate::persist::write_atomically(path, old.as_bytes());
            }
            return Err(error(format!("mission not sailed: {e}")));
        }
        self.items = candidate;
        Ok(())
    }

    /// The task of MISSION item `seq` (item 0, home, is the first task).
    pub fn task_of_seq(&self, seq: u16) -> Option<usize> {
        match seq {
            0 => Some(0),
            s => self.items.task_of_seq(s),
        }
    }

    /// MISSION_CURRENT: the item of `task` (the one sailed) and the MISSION list's length.
    pub fn progress(&self, task: usize, active: bool) -> MissionProgress {
        MissionProgress {
            current: self.items.task_seqs().get(task).copied().unwrap_or(0),
            total: self.items.mission.len() as u16,
            active,
        }
    }

    /// The telemetry's mission progress in items ([`progress`](Self::progress) of the task
    /// the vessel sails).
    pub fn report(&self, t: &mut link::Telemetry, vessel: &Vessel) {
        if let Some(m) = &mut t.mission {
            *m = self.progress(vessel.pilot().navigator().task_index(), m.active);
        }
    }

    /// MISSION_ITEM_REACHED for each task the step completed.
    pub fn reached(&self, step: &VesselStep) -> Vec<Downlink> {
        let seqs = self.items.task_seqs();
        step.pilot
            .nav
            .events
            .iter()
            .filter_map(|e| match e {
                NavEvent::TaskCompleted { index, .. } => seqs.get(*index).copied(),
                _ => None,
            })
            .map(|seq| Downlink::MissionItemReached { seq })
            .collect()
    }
}

/// The link's answer to `decision`: the MISSION_ACK result and the text for the asker.
fn answer(decision: Decision, outcome: Result<String, Refusal>) -> Downlink {
    let (result, text) = match outcome {
        Ok(text) => (MavMissionResult::MAV_MISSION_ACCEPTED, text),
        Err((result, text)) => (result, text),
    };
    if result == MavMissionResult::MAV_MISSION_ACCEPTED {
        tracing::info!("{text}");
    } else {
        tracing::warn!("{text}");
    }
    Downlink::MissionAnswer {
        decision,
        result,
        text: Some(text),
    }
}

#[cfg(test)]
mod tests;
