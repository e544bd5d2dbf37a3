//! What the map draws of a mission: marks and their acceptance circles, the safety zone,
//! obstacles, and the task list (for the jump keys).
//!
//! The console reads a mission file exactly as the boat does, through `contract::mission`: it
//! accepts the files the boat accepts, refuses the others with the boat's own words, and draws
//! them in the boat's local frame (centred on the centre of the waypoints). This module only
//! turns the validated mission into what the map needs.

use std::path::Path;

use contract::mission::{Mission, TaskSpec};
use sailing::geo::{LocalFrame, Point};

/// A mark in local metres.
#[derive(Debug, Clone, PartialEq)]
pub struct Mark {
    /// Waypoint name.
    pub name: String,
    /// East, m.
    pub x: f64,
    /// North, m.
    pub y: f64,
    /// Acceptance radius, m (the first task sailing to it decides; the mission's otherwise).
    pub radius: f64,
}

/// An obstacle in local metres.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Obstacle {
    /// East, m.
    pub x: f64,
    /// North, m.
    pub y: f64,
    /// Radius, m.
    pub radius: f64,
}

/// The safety zone.
#[derive(Debug, Clone, PartialEq)]
pub struct Zone {
    /// Corners in local metres, in order.
    pub points: Vec<(f64, f64)>,
    /// Margin inside the edge, m.
    pub margin: f64,
}

/// One task of the list.
#[derive(Debug, Clone, PartialEq)]
pub struct TaskInfo {
    /// Its kind as written (`to_waypoint`, ...).
    pub kind: String,
    /// Its label, when it has one.
    pub label: Option<String>,
    /// The mark it sails to, when it has one.
    pub mark: Option<String>,
}

/// What the map draws of a mission.
#[derive(Debug, Clone, PartialEq)]
pub struct MissionMap {
    /// The mission's name.
    pub name: String,
    /// The mission's local frame (the boat's: centred on the centre of the waypoints).
    pub frame: LocalFrame,
    /// Marks, by name.
    pub marks: Vec<Mark>,
    /// Safety zone.
    pub zone: Option<Zone>,
    /// Obstacles.
    pub obstacles: Vec<Obstacle>,
    /// The task list.
    pub tasks: Vec<TaskInfo>,
    /// The MISSION item that starts each task, in task order (the boat's MISSION_CURRENT and
    /// MAV_CMD_DO_SET_MISSION_CURRENT speak in items): the link's mapping of the mission.
    pub task_seqs: Vec<u16>,
}

impl MissionMap {
    /// The task MISSION item `seq` belongs to: the last task starting at or before it (item
    /// 0, home, is the first task); None without tasks.
    pub fn task_of_item(&self, seq: u16) -> Option<u16> {
        if self.task_seqs.is_empty() {
            return None;
        }
        let i = self.task_seqs.iter().rposition(|s| *s <= seq).unwrap_or(0);
        u16::try_from(i).ok()
    }

    /// Whether `other` is the same course: the same frame, marks where these are (to a
    /// centimetre), radii, zone, obstacles and tasks' items (the names, which mission items do
    /// not carry, aside).
    pub fn same_course(&self, other: &MissionMap) -> bool {
        let near = |a: f64, b: f64| (a - b).abs() < 0.01;
        self.frame == other.frame
            && self.task_seqs == other.task_seqs
            && self.tasks.len() == other.tasks.len()
            && self.marks.len() == other.marks.len()
            && self
                .marks
                .iter()
                .zip(&other.marks)
                .all(|(a, b)| near(a.x, b.x) && near(a.y, b.y) && near(a.radius, b.radius))
            && self.zone == other.zone
            && self.obstacles == other.obstacles
    }

    /// The MISSION item that starts task `index`.
    pub fn item_of_task(&self, index: u16) -> Option<u16> {
        self.task_seqs.get(usize::from(index)).copied()
    }
}

/// The marks a task sails to and the acceptance radius it gives them.
fn task_marks(task: &TaskSpec, accept: f64) -> Vec<(&str, f64)> {
    match task {
        TaskSpec::ToWaypoint {
            waypoint,
            accept_radius,
            ..
        } => vec![(waypoint.as_str(), accept_radius.unwrap_or(accept))],
        TaskSpec::KeepStation {
            waypoint, radius, ..
        } => vec![(waypoint.as_str(), *radius)],
        TaskSpec::ObstacleWaypoints {
            normal,
            alternative,
            accept_radius,
            ..
        } => {
            let r = accept_radius.unwrap_or(accept);
            vec![(normal.as_str(), r), (alternative.as_str(), r)]
        }
        TaskSpec::StartTimer { .. } => Vec::new(),
    }
}

/// The mark a task is shown sailing to (the normal one of an obstacle task).
fn task_mark(task: &TaskSpec) -> Option<&str> {
    match task {
        TaskSpec::ToWaypoint { waypoint, .. } | TaskSpec::KeepStation { waypoint, .. } => {
            Some(waypoint)
        }
        TaskSpec::ObstacleWaypoints { normal, .. } => Some(normal),
        TaskSpec::StartTimer { .. } => None,
    }
}

impl MissionMap {
    /// Reads a mission file; a bad one is refused with the autopilot's error (file, place in
    /// the file and reason).
    pub fn load(path: &Path) -> Result<Self, String> {
        Mission::load(path)
            .map(|m| Self::of(&m))
            .map_err(|e| e.to_string())
    }

    /// What the map draws of a validated mission.
    pub fn of(mission: &Mission) -> Self {
        let frame = mission.frame();
        let local = |p: Point| (p.x, p.y);
        let accept = mission.accept_radius();
        let radii: Vec<(&str, f64)> = mission
            .tasks()
            .iter()
            .flat_map(|t| task_marks(t, accept))
            .collect();
        let marks = mission
            .waypoints()
            .iter()
            .map(|(name, p)| {
                let at = frame.to_local(*p);
                Mark {
                    name: name.clone(),
                    x: at.x,
                    y: at.y,
                    radius: radii
                        .iter()
                        .find(|(m, _)| m == name)
                        .map_or(accept, |r| r.1),
                }
            })
            .collect();
        let zone = mission.safety_zone().map(|z| Zone {
            points: z.points.iter().map(|p| local(frame.to_local(*p))).collect(),
            margin: z.margin,
        });
        let obstacles = mission
            .obstacles()
            .iter()
            .map(|o| {
                let at = frame.to_local(sailing::geo::LatLon::new(o.lat, o.lon));
                Obstacle {
                    x: at.x,
                    y: at.y,
                    radius: o.radius,
                }
            })
            .collect();
        let tasks = mission
            .tasks()
            .iter()
            .map(|t| TaskInfo {
                kind: t.kind_name().to_owned(),
                label: t.label().map(str::to_owned),
                mark: task_mark(t).map(str::to_owned),
            })
            .collect();
        Self {
            name: mission.name().to_owned(),
            frame,
            marks,
            zone,
            obstacles,
            tasks,
            task_seqs: link::mission::to_items(mission).task_seqs(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn missions() -> std::path::PathBuf {
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../assets/missions")
    }

    #[test]
    fn reads_the_paper_trial() {
        let m = MissionMap::load(&missions().join("paper-trial.toml")).expect("loads");
        assert_eq!(m.name, "paper-trial");
        assert_eq!(m.marks.len(), 2);
        assert_eq!(m.tasks.len(), 2);
        assert_eq!(m.task_seqs.len(), 2);
        for (i, &seq) in m.task_seqs.iter().enumerate() {
            assert_eq!(m.task_of_item(seq), Some(i as u16));
            assert_eq!(m.item_of_task(i as u16), Some(seq));
        }
        assert_eq!(m.task_of_item(0), Some(0), "home is the first task");
        let a = &m.marks[0];
        let b = &m.marks[1];
        assert!(((b.y - a.y) - 20.0).abs() < 0.1);
        assert_eq!(a.radius, 1.5);
    }

    #[test]
    fn every_mission_in_the_assets_gives_the_boats_marks() {
        // The console and the boat read one file the same way: the same marks at the same
        // places, the same zone and obstacles.
        let paths = std::fs::read_dir(missions())
            .expect("assets/missions")
            .map(|entry| entry.expect("entry").path())
            .filter(|path| path.extension().is_some_and(|e| e == "toml"));
        for path in paths {
            let boat = Mission::load(&path).unwrap_or_else(|e| panic!("{e}"));
            let map = MissionMap::load(&path).unwrap_or_else(|e| panic!("{e}"));
            assert_eq!(map.frame, boat.frame(), "{}", path.display());
            assert_eq!(map.marks.len(), boat.waypoints().len());
            for mark in &map.marks {
                let p = boat.waypoint_local(&mark.name).expect("the boat's mark");
                assert_eq!((mark.x, mark.y), (p.x, p.y), "{}", mark.name);
            }
            assert_eq!(map.tasks.len(), boat.tasks().len());
            assert_eq!(map.obstacles.len(), boat.obstacles().len());
            assert_eq!(
                map.zone.as_ref().map(|z| z.points.len()),
                boat.safety_zone().map(|z| z.points.len())
            );
        }
    }

    #[test]
    fn the_radii_are_the_tasks() {
        let m = MissionMap::load(&missions().join("station-keeping.toml")).expect("loads");
        let boat = Mission::load(missions().join("station-keeping.toml")).expect("loads");
        let station = boat
            .tasks()
            .iter()
            .find_map(|t| match t {
                TaskSpec::KeepStation {
                    waypoint, radius, ..
                } => Some((waypoint.clone(), *radius)),
                _ => None,
            })
            .expect("a keep_station task");
        let mark = m.marks.iter().find(|k| k.name == station.0).expect("mark");
        assert_eq!(mark.radius, station.1);
        // A station without a `radius` is drawn with the boat's default (5 m), not with the
        // mission's acceptance radius (the console's own parser drew 3 m here).
        let text = "accept_radius = 3\n[waypoints]\nS = { lat = 50.0, lon = -1.0 }\n\
                    [[tasks]]\nkind = \"keep_station\"\nwaypoint = \"S\"\n";
        let boat = Mission::from_toml_str(text, "station.toml").expect("valid");
        let map = MissionMap::of(&boat);
        assert_eq!(map.marks[0].radius, 5.0);
    }

    #[test]
    fn a_bad_mission_is_refused_with_the_boats_words() {
        let dir = std::env::temp_dir().join(format!("windward-mission-{}", std::process::id()));
        std::fs::create_dir_all(&dir).expect("temp dir");
        for (name, text) in [
            (
                "unknown-mark.toml",
                "accept_radius = 2\n[waypoints]\nA = { lat = 50.0, lon = -1.0 }\n\
                 [[tasks]]\nkind = \"to_waypoint\"\nwaypoint = \"C\"\n",
            ),
            (
                "polar.toml",
                "accept_radius = 2\n[waypoints]\nA = { lat = 85.0, lon = -1.0 }\n\
                 [[tasks]]\nkind = \"to_waypoint\"\nwaypoint = \"A\"\n",
            ),
            (
                "typo.toml",
                "accept_radius = 2\n[waypoints]\nA = { lat = 50.0, lon = -1.0 }\n\
                 [[tasks]]\nkind = \"to_waypoint\"\nwaypoint = \"A\"\nradius = 3\n",
            ),
        ] {
            let path = dir.join(name);
            std::fs::write(&path, text).expect("write");
            let boat = Mission::load(&path).expect_err("the boat refuses it");
            let console = MissionMap::load(&path).expect_err("the console refuses it");
            assert_eq!(console, boat.to_string());
            assert!(
                console.starts_with(&path.display().to_string()),
                "{console}"
            );
        }
        std::fs::remove_dir_all(&dir).expect("clean up");
    }
}
