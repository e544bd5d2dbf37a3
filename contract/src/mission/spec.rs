//! The shape of a mission file, as serde reads it: unknown keys and kinds are refused by the
//! parser, with the line and column.

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};

use sailing::geo::LatLon;

use super::NavOverride;

fn default_linger() -> f64 {
    super::DEFAULT_LINGER_S
}
fn default_station_radius() -> f64 {
    super::DEFAULT_STATION_RADIUS_M
}
fn default_wind_angle() -> f64 {
    super::DEFAULT_WIND_ANGLE_DEG
}
fn default_detect_range() -> f64 {
    super::DEFAULT_DETECT_RANGE_M
}
fn default_margin() -> f64 {
    super::DEFAULT_MARGIN_M
}

/// One task of the list, as written in the file (`kind = "..."` selects the variant).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum TaskSpec {
    /// Sail to a mark.
    ToWaypoint {
        /// Name of the mark in the waypoint table.
        waypoint: String,
        /// Label, for jumps.
        #[serde(default)]
        label: Option<String>,
        /// Acceptance radius for this mark, metres (the mission's by default).
        #[serde(default)]
        accept_radius: Option<f64>,
    },
    /// Stay near a mark for a while.
    KeepStation {
        /// Name of the mark in the waypoint table.
        waypoint: String,
        /// Label, for jumps.
        #[serde(default)]
        label: Option<String>,
        /// Seconds to keep station, counted from the first arrival within the radius.
        #[serde(default = "default_linger")]
        linger: f64,
        /// Radius of the station, metres.
        #[serde(default = "default_station_radius")]
        radius: f64,
        /// Angle off the wind of the reaches sailed inside the station, degrees.
        #[serde(default = "default_wind_angle")]
        wind_angle: f64,
    },
    /// Sail to `normal`, or to `alternative` once an obstacle is seen on the way.
    ObstacleWaypoints {
        /// The mark sailed to when the way is clear.
        normal: String,
        /// The mark sailed to once an obstacle is seen.
        alternative: String,
        /// Label, for jumps.
        #[serde(default)]
        label: Option<String>,
        /// Acceptance radius, metres (the mission's by default).
        #[serde(default)]
        accept_radius: Option<f64>,
        /// Sightings further than this do not count, metres.
        #[serde(default = "default_detect_range")]
        detect_range: f64,
    },
    /// Arm a timer that jumps to the task labelled `jump_to` after `seconds`.
    StartTimer {
        /// Delay, seconds.
        seconds: f64,
        /// The label to jump to.
        jump_to: String,
        /// Label, for jumps.
        #[serde(default)]
        label: Option<String>,
    },
}

impl TaskSpec {
    /// The task's label, if any.
    pub fn label(&self) -> Option<&str> {
        match self {
            TaskSpec::ToWaypoint { label, .. }
            | TaskSpec::KeepStation { label, .. }
            | TaskSpec::ObstacleWaypoints { label, .. }
            | TaskSpec::StartTimer { label, .. } => label.as_deref(),
        }
    }

    /// The task's kind as written in the file (`kind = "to_waypoint"`).
    pub fn kind_name(&self) -> &'static str {
        match self {
            TaskSpec::ToWaypoint { .. } => "to_waypoint",
            TaskSpec::KeepStation { .. } => "keep_station",
            TaskSpec::ObstacleWaypoints { .. } => "obstacle_waypoints",
            TaskSpec::StartTimer { .. } => "start_timer",
        }
    }
}

/// The safety zone as written in the file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SafetyZoneSpec {
    /// Corners of the polygon, in order (either way round), at least 3.
    pub points: Vec<LatLon>,
    /// Margin, metres: the boat turns back when less than this inside the edge.
    #[serde(default = "default_margin")]
    pub margin: f64,
}

/// An obstacle the simulator places in the water.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SimObstacle {
    /// Latitude of its centre, degrees.
    pub lat: f64,
    /// Longitude of its centre, degrees.
    pub lon: f64,
    /// Radius, metres.
    pub radius: f64,
}

/// Where the simulator starts the boat.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Start {
    /// Latitude, degrees.
    pub lat: f64,
    /// Longitude, degrees.
    pub lon: f64,
    /// Initial heading, degrees `[0, 360)`.
    pub heading: f64,
}

/// Overrides of the tack selector's settings for this mission, applied by the runtime on top
/// of the boat configuration. Absent fields keep the boat's values.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TackOverride {
    /// Time allowed to one tack procedure before it counts as failed, seconds.
    #[serde(default)]
    pub timeout_s: Option<f64>,
    /// Exploration coefficient of the selector, `[0, 1]`.
    #[serde(default)]
    pub exploration: Option<f64>,
    /// The tack procedures to choose among, by name (e.g. `"BasicTack"`), in their initial
    /// order; each must be one of [`super::PROCEDURE_NAMES`].
    #[serde(default)]
    pub procedures: Option<Vec<String>>,
}

/// The file's top level: a mission as written, before validation. [`super::Mission::from_file`]
/// validates one built by other means (the MAVLink mission items, a ground station's file) by
/// the same rules as a TOML file; [`super::Mission::to_file`] gives a mission back in this shape,
/// which serialises to the TOML format.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MissionFile {
    /// `name`: the mission's name.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub name: Option<String>,
    /// `description`: free text.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub description: Option<String>,
    /// `accept_radius`: the default acceptance radius of marks, metres.
    pub accept_radius: f64,
    /// `[waypoints]`: the waypoint table.
    pub waypoints: BTreeMap<String, LatLon>,
    /// `[[tasks]]`: the task list.
    pub tasks: Vec<TaskSpec>,
    /// `[safety_zone]`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub safety_zone: Option<SafetyZoneSpec>,
    /// `[[obstacles]]`: the simulator's obstacles.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub obstacles: Vec<SimObstacle>,
    /// `[start]`: where the simulator starts the boat.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub start: Option<Start>,
    /// `[tack]`: the tack selector overrides.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub tack: Option<TackOverride>,
    /// `[navigation]`: the navigation overrides.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub navigation: Option<NavOverride>,
}
