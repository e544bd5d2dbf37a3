//! Missions as the navigation takes them. The file format, its parsing and its validation are
//! the contract's (`contract::mission`, documented in `assets/missions/README.md`), so that the
//! console reads a mission exactly as the boat does; here the schema meets the navigation: each
//! task of the file has its [`TaskKind`], and the runner (`super::runner`) turns the tasks into
//! what the boat sails.

pub use contract::mission::{
    CENTROID_CLEARANCE_M, DISTANCE_M, MAX_EXTENT_M, MAX_ITEMS, MAX_LATITUDE_DEG, Mission,
    MissionError, NavOverride, Problem, SafetyZoneSpec, SimObstacle, Start, TIME_S, TackOverride,
    TaskSpec,
};

use super::events::TaskKind;

/// The navigation's kind of a task of the file.
pub trait TaskKindOf {
    /// The task's kind.
    fn kind(&self) -> TaskKind;
}

impl TaskKindOf for TaskSpec {
    fn kind(&self) -> TaskKind {
        match self {
            TaskSpec::ToWaypoint { .. } => TaskKind::ToWaypoint,
            TaskSpec::KeepStation { .. } => TaskKind::KeepStation,
            TaskSpec::ObstacleWaypoints { .. } => TaskKind::ObstacleWaypoints,
            TaskSpec::StartTimer { .. } => TaskKind::StartTimer,
        }
    }
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use std::path::Path;

    /// The repository's mission directory.
    pub(crate) fn missions_dir() -> std::path::PathBuf {
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../assets/missions")
    }

    #[test]
    fn the_missions_procedures_are_the_helms() {
        // A mission may name exactly the procedures the helm builds, in the helm's order.
        assert_eq!(
            crate::helm::procedure::NAMES,
            contract::mission::PROCEDURE_NAMES
        );
    }

    #[test]
    fn each_task_has_the_kind_of_its_name() {
        let m = Mission::load(missions_dir().join("timer.toml")).expect("timer mission");
        for t in m.tasks() {
            assert_eq!(t.kind().name(), t.kind_name());
        }
    }
}
