//! The mission file, declared once: the TOML format of `assets/missions/*.toml`
//! (`assets/missions/README.md` documents it), its parsing and its validation. The boat
//! (`autopilot`, which turns a [`Mission`] into navigation tasks) and the console (`app`, which
//! draws it) read a mission through this module alone, so that both accept the same files, see
//! the same marks and refuse a bad file with the same words.
//!
//! A [`Mission`] only exists validated: [`Mission::from_toml_str`] and [`Mission::load`]
//! refuse a bad file with a [`MissionError`] naming the file, the place in it
//! (`tasks[2].waypoint`) and the reason.

use std::collections::BTreeMap;
use std::path::Path;

use sailing::Bounds;
use sailing::geo::{LatLon, LocalFrame, Point};

mod error;
mod navigation;
mod spec;
mod validate;

#[cfg(test)]
mod tests;

pub use error::{MissionError, Problem};
pub use navigation::{NavConfig, NavOverride};
pub use spec::{MissionFile, SafetyZoneSpec, SimObstacle, Start, TackOverride, TaskSpec};

/// Every point of a mission must lie within this distance of the mission's centre, metres:
/// the local frame is flat, and a point further away is almost surely a typing error.
pub const MAX_EXTENT_M: f64 = 20_000.0;
/// No point of a mission may lie further from the equator than this, degrees: the local frame
/// is flat, and towards the poles its east-west scale changes across the mission (20 km from
/// the centre, bearings are off by 0.5 degree and distances by 0.3 % at 80 degrees, by 6
/// degrees and 4 % at 89, where a mission can also cross the pole). The antimeridian does no
/// harm: longitudes are taken relative to the centre.
pub const MAX_LATITUDE_DEG: f64 = 80.0;
/// Most entries of each list of a mission (waypoints, tasks, zone corners, obstacles).
pub const MAX_ITEMS: usize = 1000;
/// Distances given in a mission (acceptance radius, station radius, detection range, margin,
/// obstacle radius), metres: above 0 (the margin may be 0), at most 1 km.
pub const DISTANCE_M: Bounds = Bounds::above(0.0, 1000.0);
/// Times given in a mission (linger, timer), seconds: above 0, at most a week.
pub const TIME_S: Bounds = Bounds::above(0.0, 604_800.0);
/// The safety zone's centroid must be at least `2 x margin` plus this inside the zone, metres,
/// so that a return towards it always ends.
pub const CENTROID_CLEARANCE_M: f64 = 2.0;

/// The default detection range of an `obstacle_waypoints` task, metres.
pub const DEFAULT_DETECT_RANGE_M: f64 = 20.0;
/// The default `linger` of a `keep_station` task, seconds.
pub const DEFAULT_LINGER_S: f64 = 300.0;
/// The default `radius` of a `keep_station` task, metres.
pub const DEFAULT_STATION_RADIUS_M: f64 = 5.0;
/// The default `wind_angle` of a `keep_station` task, degrees off the wind.
pub const DEFAULT_WIND_ANGLE_DEG: f64 = 75.0;
/// The default `margin` of the safety zone, metres.
pub const DEFAULT_MARGIN_M: f64 = 5.0;
/// The tack procedures a mission's `[tack] procedures` may name, in the helm's order: the
/// procedures of the parameters' declaration ([`crate::params::PROCEDURES`]), one list.
pub const PROCEDURE_NAMES: &[&str] = crate::params::PROCEDURES;

/// A validated mission.
#[derive(Debug, Clone, PartialEq)]
pub struct Mission {
    source: String,
    name: String,
    description: Option<String>,
    accept_radius: f64,
    waypoints: BTreeMap<String, LatLon>,
    tasks: Vec<TaskSpec>,
    safety_zone: Option<SafetyZoneSpec>,
    obstacles: Vec<SimObstacle>,
    start: Option<Start>,
    tack: Option<TackOverride>,
    navigation: NavOverride,
    frame: LocalFrame,
}

impl Mission {
    /// Reads and validates a mission file.
    pub fn load(path: impl AsRef<Path>) -> Result<Mission, MissionError> {
        let path = path.as_ref();
        let source_name = path.display().to_string();
        let text = std::fs::read_to_string(path).map_err(|error| MissionError::Io {
            source_name: source_name.clone(),
            error,
        })?;
        Self::from_toml_str(&text, &source_name)
    }

    /// Parses and validates a mission from TOML text; `source_name` names it in errors.
    pub fn from_toml_str(text: &str, source_name: &str) -> Result<Mission, MissionError> {
        let file: MissionFile = toml::from_str(text).map_err(|e| MissionError::Parse {
            source_name: source_name.to_string(),
            message: e.to_string(),
        })?;
        Self::from_file(file, source_name)
    }

    /// Validates a mission given in the file's shape (built from MAVLink mission items or a
    /// ground station's file) by the same rules as a TOML file; `source_name` names it in
    /// errors and gives the name when `file.name` is absent.
    pub fn from_file(file: MissionFile, source_name: &str) -> Result<Mission, MissionError> {
        let mut problems = Vec::new();
        let frame = validate::validate(&file, &mut problems);
        match frame {
            Some(frame) if problems.is_empty() => {
                let name = file.name.clone().unwrap_or_else(|| {
                    Path::new(source_name)
                        .file_stem()
                        .map_or_else(|| source_name.to_string(), |s| s.to_string_lossy().into())
                });
                Ok(Mission {
                    source: source_name.to_string(),
                    name,
                    description: file.description,
                    accept_radius: file.accept_radius,
                    waypoints: file.waypoints,
                    tasks: file.tasks,
                    safety_zone: file.safety_zone,
                    obstacles: file.obstacles,
                    start: file.start,
                    tack: file.tack,
                    navigation: file.navigation.unwrap_or_default(),
                    frame,
                })
            }
            _ => Err(MissionError::Invalid {
                source_name: source_name.to_string(),
                problems,
            }),
        }
    }

    /// The mission in the file's shape: [`Mission::from_file`] of it gives this mission back
    /// (the name written out, the navigation overrides only when there are some).
    pub fn to_file(&self) -> MissionFile {
        MissionFile {
            name: Some(self.name.clone()),
            description: self.description.clone(),
            accept_radius: self.accept_radius,
            waypoints: self.waypoints.clone(),
            tasks: self.tasks.clone(),
            safety_zone: self.safety_zone.clone(),
            obstacles: self.obstacles.clone(),
            start: self.start,
            tack: self.tack.clone(),
            navigation: (self.navigation != NavOverride::default()).then_some(self.navigation),
        }
    }

    /// The mission as a TOML mission file (the format of `assets/missions/README.md`), which
    /// [`Mission::from_toml_str`] reads back as the same mission.
    pub fn to_toml_string(&self) -> Result<String, MissionError> {
        toml::to_string(&self.to_file()).map_err(|e| MissionError::Parse {
            source_name: self.source.clone(),
            message: format!("cannot write the mission as TOML: {e}"),
        })
    }

    /// Where the mission came from (the path or the name given).
    pub fn source(&self) -> &str {
        &self.source
    }

    /// The mission's name (its `name` key, else the file's stem).
    pub fn name(&self) -> &str {
        &self.name
    }

    /// The free-text description, if any.
    pub fn description(&self) -> Option<&str> {
        self.description.as_deref()
    }

    /// The default acceptance radius of marks, metres.
    pub fn accept_radius(&self) -> f64 {
        self.accept_radius
    }

    /// The waypoint table.
    pub fn waypoints(&self) -> &BTreeMap<String, LatLon> {
        &self.waypoints
    }

    /// A waypoint's position in the local frame.
    pub fn waypoint_local(&self, name: &str) -> Option<Point> {
        self.waypoints.get(name).map(|p| self.frame.to_local(*p))
    }

    /// The task list (never empty).
    pub fn tasks(&self) -> &[TaskSpec] {
        &self.tasks
    }

    /// The index of the task carrying `label`.
    pub fn task_index(&self, label: &str) -> Option<usize> {
        self.tasks.iter().position(|t| t.label() == Some(label))
    }

    /// The safety zone, if any.
    pub fn safety_zone(&self) -> Option<&SafetyZoneSpec> {
        self.safety_zone.as_ref()
    }

    /// The obstacles for the simulator.
    pub fn obstacles(&self) -> &[SimObstacle] {
        &self.obstacles
    }

    /// Where the simulator starts the boat, if given.
    pub fn start(&self) -> Option<Start> {
        self.start
    }

    /// The tack selector overrides, if any.
    pub fn tack(&self) -> Option<&TackOverride> {
        self.tack.as_ref()
    }

    /// The navigation overrides (all absent when the file has no `[navigation]` table).
    pub fn navigation(&self) -> &NavOverride {
        &self.navigation
    }

    /// The local frame of the mission: centred on the mean position of its waypoints. Every
    /// position handed to the navigation is in this frame.
    pub fn frame(&self) -> LocalFrame {
        self.frame
    }
}
