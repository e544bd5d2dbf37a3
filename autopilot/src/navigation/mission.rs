//! Mission files: the marks, the task list, the safety zone and the simulator's extras, in
//! TOML. The format is described in `assets/missions/README.md`.
//!
//! A [`Mission`] only exists validated: [`Mission::from_toml_str`] and [`Mission::load`]
//! refuse a bad file with a [`MissionError`] naming the file, the place in it
//! (`tasks[2].waypoint`) and the reason.

use std::collections::{BTreeMap, BTreeSet};
use std::fmt;
use std::path::Path;

use serde::{Deserialize, Serialize};

use sailing::Bounds;
use sailing::bounds::show;

use super::geo::{LatLon, LocalFrame, Point};
use super::return_to_safety_zone::{centroid, self_intersection, signed_distance};
use super::steering::NavConfig;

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

fn default_linger() -> f64 {
    300.0
}
fn default_station_radius() -> f64 {
    5.0
}
fn default_wind_angle() -> f64 {
    75.0
}
fn default_detect_range() -> f64 {
    super::obstacle_waypoints::DEFAULT_DETECT_RANGE
}
fn default_margin() -> f64 {
    5.0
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

    /// The task's kind.
    pub fn kind(&self) -> super::events::TaskKind {
        use super::events::TaskKind;
        match self {
            TaskSpec::ToWaypoint { .. } => TaskKind::ToWaypoint,
            TaskSpec::KeepStation { .. } => TaskKind::KeepStation,
            TaskSpec::ObstacleWaypoints { .. } => TaskKind::ObstacleWaypoints,
            TaskSpec::StartTimer { .. } => TaskKind::StartTimer,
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
    /// order; each must be one of the helm's (`crate::helm::procedure::NAMES`).
    #[serde(default)]
    pub procedures: Option<Vec<String>>,
}

/// Overrides of the navigation settings ([`NavConfig`]) for this mission.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct NavOverride {
    /// See [`NavConfig::beating_angle`].
    #[serde(default)]
    pub beating_angle: Option<f64>,
    /// See [`NavConfig::tack_voting_radius`].
    #[serde(default)]
    pub tack_voting_radius: Option<f64>,
    /// See [`NavConfig::tack_vote_samples`].
    #[serde(default)]
    pub tack_vote_samples: Option<usize>,
    /// See [`NavConfig::tack_vote_fraction`].
    #[serde(default)]
    pub tack_vote_fraction: Option<f64>,
    /// See [`NavConfig::min_tack_interval_s`].
    #[serde(default)]
    pub min_tack_interval_s: Option<f64>,
    /// See [`NavConfig::tack_hysteresis`].
    #[serde(default)]
    pub tack_hysteresis: Option<f64>,
}

impl NavOverride {
    /// `base` with the fields given here replaced.
    pub fn apply(&self, base: NavConfig) -> NavConfig {
        NavConfig {
            beating_angle: self.beating_angle.unwrap_or(base.beating_angle),
            tack_voting_radius: self.tack_voting_radius.unwrap_or(base.tack_voting_radius),
            tack_vote_samples: self.tack_vote_samples.unwrap_or(base.tack_vote_samples),
            tack_vote_fraction: self.tack_vote_fraction.unwrap_or(base.tack_vote_fraction),
            min_tack_interval_s: self.min_tack_interval_s.unwrap_or(base.min_tack_interval_s),
            tack_hysteresis: self.tack_hysteresis.unwrap_or(base.tack_hysteresis),
        }
    }
}

/// The file's top level.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
struct MissionFile {
    #[serde(default)]
    name: Option<String>,
    #[serde(default)]
    description: Option<String>,
    accept_radius: f64,
    waypoints: BTreeMap<String, LatLon>,
    tasks: Vec<TaskSpec>,
    #[serde(default)]
    safety_zone: Option<SafetyZoneSpec>,
    #[serde(default)]
    obstacles: Vec<SimObstacle>,
    #[serde(default)]
    start: Option<Start>,
    #[serde(default)]
    tack: Option<TackOverride>,
    #[serde(default)]
    navigation: Option<NavOverride>,
}

/// One thing wrong in a mission file.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Problem {
    /// Where: a path into the file such as `tasks[2].waypoint` or `safety_zone.points`.
    pub place: String,
    /// Why it is refused.
    pub why: String,
}

impl fmt::Display for Problem {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}: {}", self.place, self.why)
    }
}

/// Why a mission was refused.
#[derive(Debug, thiserror::Error)]
pub enum MissionError {
    /// The file could not be read.
    #[error("{source_name}: cannot read the mission: {error}")]
    Io {
        /// The file.
        source_name: String,
        /// The cause.
        #[source]
        error: std::io::Error,
    },
    /// The file is not valid TOML or does not have the mission's shape (unknown or missing
    /// keys, wrong types). The message carries the line and column.
    #[error("{source_name}: {message}")]
    Parse {
        /// The file.
        source_name: String,
        /// The parser's message.
        message: String,
    },
    /// The file parsed but its content is refused.
    #[error("{source_name}: invalid mission:{}", list(problems))]
    Invalid {
        /// The file.
        source_name: String,
        /// Everything found wrong, in file order.
        problems: Vec<Problem>,
    },
}

fn list(problems: &[Problem]) -> String {
    problems.iter().map(|p| format!("\n  {p}")).collect()
}

impl MissionError {
    /// The problems of an [`MissionError::Invalid`], empty for the other kinds.
    pub fn problems(&self) -> &[Problem] {
        match self {
            MissionError::Invalid { problems, .. } => problems,
            _ => &[],
        }
    }
}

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
        let mut problems = Vec::new();
        let frame = validate(&file, &mut problems);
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

fn problem(problems: &mut Vec<Problem>, place: impl Into<String>, why: impl Into<String>) {
    problems.push(Problem {
        place: place.into(),
        why: why.into(),
    });
}

fn check_latlon(p: &LatLon, place: &str, problems: &mut Vec<Problem>) -> bool {
    let mut ok = true;
    if !(p.lat.is_finite() && (-90.0..=90.0).contains(&p.lat)) {
        problem(
            problems,
            format!("{place}.lat"),
            format!("latitude {} is not within [-90, 90]", show(p.lat)),
        );
        ok = false;
    } else if p.lat.abs() > MAX_LATITUDE_DEG {
        problem(
            problems,
            format!("{place}.lat"),
            format!(
                "latitude {} is beyond {MAX_LATITUDE_DEG} degrees: the mission's flat local \
                 frame would sail wrongly this near a pole",
                p.lat
            ),
        );
        ok = false;
    }
    if !(p.lon.is_finite() && (-180.0..=180.0).contains(&p.lon)) {
        problem(
            problems,
            format!("{place}.lon"),
            format!("longitude {} is not within [-180, 180]", show(p.lon)),
        );
        ok = false;
    }
    ok
}

fn check_extent(frame: &LocalFrame, p: &LatLon, place: &str, problems: &mut Vec<Problem>) {
    let d = frame.to_local(*p).distance_to(Point::default());
    if d > MAX_EXTENT_M {
        problem(
            problems,
            place,
            format!(
                "is {:.1} km from the centre of the waypoints; a mission must fit within {} km \
                 (a typing error in a coordinate?)",
                d / 1000.0,
                MAX_EXTENT_M / 1000.0
            ),
        );
    }
}

fn check_within(
    value: f64,
    bounds: Bounds,
    place: String,
    what: &str,
    problems: &mut Vec<Problem>,
) {
    if !bounds.contains(value) {
        problem(
            problems,
            place,
            format!("{what} must be within {bounds}, not {}", show(value)),
        );
    }
}

fn check_count(len: usize, place: &str, problems: &mut Vec<Problem>) {
    if len > MAX_ITEMS {
        problem(
            problems,
            place,
            format!("at most {MAX_ITEMS} entries, not {len}"),
        );
    }
}

/// The centre of the waypoints: their mean latitude and longitude (the longitudes taken
/// relative to the first one, so that the antimeridian does no harm).
fn centre(points: &[LatLon]) -> Option<LatLon> {
    let first = points.first()?;
    let n = points.len() as f64;
    let lat = points.iter().map(|p| p.lat).sum::<f64>() / n;
    let dlon = points
        .iter()
        .map(|p| sailing::wrap_180(p.lon - first.lon))
        .sum::<f64>()
        / n;
    Some(LatLon::new(lat, sailing::wrap_180(first.lon + dlon)))
}

/// Validates the file, pushing every problem; returns the frame when one can be built.
fn validate(f: &MissionFile, problems: &mut Vec<Problem>) -> Option<LocalFrame> {
    if let Some(name) = &f.name
        && name.trim().is_empty()
    {
        problem(problems, "name", "is empty");
    }
    check_within(
        f.accept_radius,
        DISTANCE_M,
        "accept_radius".into(),
        "the acceptance radius (m)",
        problems,
    );
    check_count(f.waypoints.len(), "waypoints", problems);
    check_count(f.tasks.len(), "tasks", problems);
    check_count(f.obstacles.len(), "obstacles", problems);
    if let Some(zone) = &f.safety_zone {
        check_count(zone.points.len(), "safety_zone.points", problems);
    }

    let mut valid_points = Vec::new();
    if f.waypoints.is_empty() {
        problem(problems, "waypoints", "at least one waypoint is needed");
    }
    for (name, p) in &f.waypoints {
        let place = format!("waypoints.{name}");
        if name.trim().is_empty() {
            problem(problems, &place, "a waypoint name is empty");
        }
        if check_latlon(p, &place, problems) {
            valid_points.push(*p);
        }
    }
    let frame = centre(&valid_points).map(LocalFrame::new);
    if let Some(frame) = &frame {
        for (name, p) in &f.waypoints {
            if p.is_valid() {
                check_extent(frame, p, &format!("waypoints.{name}"), problems);
            }
        }
    }

    validate_tasks(f, problems);
    if let Some(zone) = &f.safety_zone {
        validate_zone(zone, frame.as_ref(), problems);
    }
    for (i, o) in f.obstacles.iter().enumerate() {
        let place = format!("obstacles[{i}]");
        let p = LatLon::new(o.lat, o.lon);
        if check_latlon(&p, &place, problems)
            && let Some(frame) = &frame
        {
            check_extent(frame, &p, &place, problems);
        }
        check_within(
            o.radius,
            DISTANCE_M,
            format!("{place}.radius"),
            "the radius (m)",
            problems,
        );
    }
    if let Some(s) = &f.start {
        let p = LatLon::new(s.lat, s.lon);
        if check_latlon(&p, "start", problems)
            && let Some(frame) = &frame
        {
            check_extent(frame, &p, "start", problems);
        }
        if !(s.heading.is_finite() && (0.0..360.0).contains(&s.heading)) {
            problem(
                problems,
                "start.heading",
                format!("heading {} is not within [0, 360)", s.heading),
            );
        }
    }
    if let Some(t) = &f.tack {
        validate_tack(t, problems);
    }
    if let Some(n) = &f.navigation {
        for (field, why) in n.apply(NavConfig::default()).problems() {
            problem(problems, format!("navigation.{field}"), why);
        }
        // Upper bounds the navigation itself does not set.
        for (field, value, bounds, what) in [
            (
                "tack_voting_radius",
                n.tack_voting_radius,
                Bounds::closed(0.0, DISTANCE_M.hi()),
                "the voting radius (m)",
            ),
            (
                "min_tack_interval_s",
                n.min_tack_interval_s,
                Bounds::closed(0.0, 600.0),
                "the interval (s)",
            ),
        ] {
            if let Some(v) = value
                && v.is_finite()
            {
                check_within(v, bounds, format!("navigation.{field}"), what, problems);
            }
        }
    }
    frame
}

fn validate_tasks(f: &MissionFile, problems: &mut Vec<Problem>) {
    if f.tasks.is_empty() {
        problem(problems, "tasks", "the task list is empty");
        return;
    }
    let known = |name: &str| f.waypoints.contains_key(name);
    let known_list = || {
        let names: Vec<&str> = f.waypoints.keys().map(String::as_str).collect();
        if names.is_empty() {
            "none".to_string()
        } else {
            names.join(", ")
        }
    };
    let wp = |name: &str, place: String, problems: &mut Vec<Problem>| {
        if !known(name) {
            problem(
                problems,
                place,
                format!("unknown waypoint `{name}` (known: {})", known_list()),
            );
        }
    };
    let mut labels = BTreeSet::new();
    for (i, t) in f.tasks.iter().enumerate() {
        let at = |field: &str| format!("tasks[{i}].{field}");
        if let Some(label) = t.label() {
            if label.trim().is_empty() {
                problem(problems, at("label"), "the label is empty");
            } else if !labels.insert(label) {
                problem(
                    problems,
                    at("label"),
                    format!("label `{label}` is used by an earlier task"),
                );
            }
        }
        match t {
            TaskSpec::ToWaypoint {
                waypoint,
                accept_radius,
                ..
            } => {
                wp(waypoint, at("waypoint"), problems);
                if let Some(r) = accept_radius {
                    check_within(
                        *r,
                        DISTANCE_M,
                        at("accept_radius"),
                        "the acceptance radius (m)",
                        problems,
                    );
                }
            }
            TaskSpec::KeepStation {
                waypoint,
                linger,
                radius,
                wind_angle,
                ..
            } => {
                wp(waypoint, at("waypoint"), problems);
                check_within(
                    *linger,
                    TIME_S,
                    at("linger"),
                    "the linger time (s)",
                    problems,
                );
                check_within(
                    *radius,
                    DISTANCE_M,
                    at("radius"),
                    "the radius (m)",
                    problems,
                );
                if !(wind_angle.is_finite() && (30.0..=150.0).contains(wind_angle)) {
                    problem(
                        problems,
                        at("wind_angle"),
                        format!("{wind_angle} is not within [30, 150] degrees off the wind"),
                    );
                }
            }
            TaskSpec::ObstacleWaypoints {
                normal,
                alternative,
                accept_radius,
                detect_range,
                ..
            } => {
                wp(normal, at("normal"), problems);
                wp(alternative, at("alternative"), problems);
                if normal == alternative {
                    problem(
                        problems,
                        at("alternative"),
                        "the alternative waypoint is the normal one",
                    );
                }
                if let Some(r) = accept_radius {
                    check_within(
                        *r,
                        DISTANCE_M,
                        at("accept_radius"),
                        "the acceptance radius (m)",
                        problems,
                    );
                }
                check_within(
                    *detect_range,
                    DISTANCE_M,
                    at("detect_range"),
                    "the detection range (m)",
                    problems,
                );
            }
            TaskSpec::StartTimer { seconds, .. } => {
                check_within(*seconds, TIME_S, at("seconds"), "the delay (s)", problems);
            }
        }
    }
    for (i, t) in f.tasks.iter().enumerate() {
        if let TaskSpec::StartTimer { jump_to, .. } = t
            && !labels.contains(jump_to.as_str())
        {
            let known: Vec<&str> = labels.iter().copied().collect();
            problem(
                problems,
                format!("tasks[{i}].jump_to"),
                format!(
                    "unknown label `{jump_to}` (labels: {})",
                    if known.is_empty() {
                        "none".to_string()
                    } else {
                        known.join(", ")
                    }
                ),
            );
        }
    }
}

fn validate_zone(zone: &SafetyZoneSpec, frame: Option<&LocalFrame>, problems: &mut Vec<Problem>) {
    let margin = Bounds::closed(0.0, DISTANCE_M.hi());
    check_within(
        zone.margin,
        margin,
        "safety_zone.margin".into(),
        "the margin (m)",
        problems,
    );
    if zone.points.len() < 3 {
        problem(
            problems,
            "safety_zone.points",
            format!("a zone needs at least 3 points, not {}", zone.points.len()),
        );
        return;
    }
    let mut all_valid = true;
    for (i, p) in zone.points.iter().enumerate() {
        let place = format!("safety_zone.points[{i}]");
        if check_latlon(p, &place, problems) {
            if let Some(frame) = frame {
                check_extent(frame, p, &place, problems);
            }
        } else {
            all_valid = false;
        }
    }
    let Some(frame) = frame else { return };
    if !all_valid {
        return;
    }
    let local: Vec<Point> = zone.points.iter().map(|p| frame.to_local(*p)).collect();
    if let Some((a, b)) = self_intersection(&local) {
        problem(
            problems,
            "safety_zone.points",
            format!("the zone's edges {a} and {b} cross (or touch): it must be a simple polygon"),
        );
        return;
    }
    let Some(c) = centroid(&local) else {
        problem(problems, "safety_zone.points", "the zone has no area");
        return;
    };
    if margin.contains(zone.margin) {
        let need = 2.0 * zone.margin + CENTROID_CLEARANCE_M;
        let have = signed_distance(&local, c);
        if have < need {
            problem(
                problems,
                "safety_zone.points",
                format!(
                    "the zone's centroid is {have:.1} m inside its edge; the return towards it \
                     needs at least 2 x margin + {CENTROID_CLEARANCE_M} m = {need:.1} m \
                     (zone too small for the margin, or too concave)"
                ),
            );
        }
    }
}

fn validate_tack(t: &TackOverride, problems: &mut Vec<Problem>) {
    if let Some(v) = t.timeout_s {
        // The boat configuration's range of `tack.timeout_s`, which this overrides.
        check_within(
            v,
            Bounds::closed(1.0, 600.0),
            "tack.timeout_s".into(),
            "the timeout (s)",
            problems,
        );
    }
    if let Some(v) = t.exploration
        && !(v.is_finite() && (0.0..=1.0).contains(&v))
    {
        problem(
            problems,
            "tack.exploration",
            format!("{v} is not within [0, 1]"),
        );
    }
    if let Some(list) = &t.procedures {
        if list.is_empty() {
            problem(
                problems,
                "tack.procedures",
                "the list of procedures is empty",
            );
        }
        let mut seen = BTreeSet::new();
        for (i, p) in list.iter().enumerate() {
            if p.trim().is_empty() {
                problem(
                    problems,
                    format!("tack.procedures[{i}]"),
                    "the name is empty",
                );
            } else if !crate::helm::procedure::NAMES.contains(&p.as_str()) {
                problem(
                    problems,
                    format!("tack.procedures[{i}]"),
                    format!(
                        "unknown tack procedure `{p}` (known: {})",
                        crate::helm::procedure::NAMES.join(", ")
                    ),
                );
            } else if !seen.insert(p.as_str()) {
                problem(
                    problems,
                    format!("tack.procedures[{i}]"),
                    format!("`{p}` is listed twice"),
                );
            }
        }
    }
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;

    const GOOD: &str = r#"
name = "test"
accept_radius = 2.0

[waypoints]
A = { lat = 50.0, lon = -1.0 }
B = { lat = 50.001, lon = -1.0 }

[[tasks]]
kind = "to_waypoint"
waypoint = "A"
label = "first"

[[tasks]]
kind = "keep_station"
waypoint = "B"
linger = 60

[[tasks]]
kind = "start_timer"
seconds = 30
jump_to = "first"

[safety_zone]
margin = 5
points = [
  { lat = 49.999, lon = -1.002 },
  { lat = 49.999, lon = -0.998 },
  { lat = 50.002, lon = -0.998 },
  { lat = 50.002, lon = -1.002 },
]

[tack]
timeout_s = 30
exploration = 0.3
procedures = ["BasicTack", "BasicJibe"]
"#;

    fn invalid(text: &str) -> Vec<Problem> {
        match Mission::from_toml_str(text, "bad.toml") {
            Err(e @ MissionError::Invalid { .. }) => {
                assert!(
                    e.to_string().starts_with("bad.toml: invalid mission:"),
                    "{e}"
                );
                e.problems().to_vec()
            }
            Err(e) => panic!("not a validation error: {e}"),
            Ok(_) => panic!("accepted"),
        }
    }

    fn has(problems: &[Problem], place: &str, why: &str) -> bool {
        problems
            .iter()
            .any(|p| p.place == place && p.why.contains(why))
    }

    #[test]
    fn good_mission_parses_with_defaults() {
        let m = Mission::from_toml_str(GOOD, "good.toml").expect("valid");
        assert_eq!(m.name(), "test");
        assert_eq!(m.tasks().len(), 3);
        match &m.tasks()[1] {
            TaskSpec::KeepStation {
                linger,
                radius,
                wind_angle,
                ..
            } => {
                assert_eq!((*linger, *radius, *wind_angle), (60.0, 5.0, 75.0));
            }
            other => panic!("{other:?}"),
        }
        assert_eq!(m.task_index("first"), Some(0));
        let a = m.waypoint_local("A").expect("A");
        let b = m.waypoint_local("B").expect("B");
        assert!((a.distance_to(b) - 111.2).abs() < 0.5);
        assert!((a.bearing_to(b) - 0.0).abs() < 1e-6);
        assert_eq!(m.tack().and_then(|t| t.timeout_s), Some(30.0));
    }

    #[test]
    fn unknown_waypoint_is_named_with_its_place() {
        let p = invalid(&GOOD.replace("waypoint = \"B\"", "waypoint = \"C\""));
        assert!(
            has(&p, "tasks[1].waypoint", "unknown waypoint `C`"),
            "{p:?}"
        );
    }

    #[test]
    fn coordinates_out_of_range_or_nan() {
        let p = invalid(&GOOD.replace("lat = 50.001", "lat = 91.0"));
        assert!(has(&p, "waypoints.B.lat", "not within [-90, 90]"), "{p:?}");
        let p = invalid(&GOOD.replace("lon = -1.0 }\nB", "lon = nan }\nB"));
        assert!(
            has(&p, "waypoints.A.lon", "not within [-180, 180]"),
            "{p:?}"
        );
        let p = invalid(&GOOD.replace("lat = 50.001", "lat = 5.001"));
        assert!(has(&p, "waypoints.B", "typing error"), "{p:?}");
    }

    #[test]
    fn empty_task_list() {
        let text = r#"
accept_radius = 2.0
tasks = []
[waypoints]
A = { lat = 50.0, lon = -1.0 }
"#;
        let p = invalid(text);
        assert!(has(&p, "tasks", "empty"), "{p:?}");
    }

    #[test]
    fn zone_of_two_points_and_negative_margin() {
        let text = GOOD.replace(
            "  { lat = 50.002, lon = -0.998 },\n  { lat = 50.002, lon = -1.002 },\n",
            "",
        );
        let p = invalid(&text);
        assert!(
            has(&p, "safety_zone.points", "at least 3 points, not 2"),
            "{p:?}"
        );
        let p = invalid(&GOOD.replace("margin = 5", "margin = -1"));
        assert!(has(&p, "safety_zone.margin", "within [0, 1000]"), "{p:?}");
    }

    #[test]
    fn zone_too_small_or_crossed() {
        let p = invalid(&GOOD.replace("margin = 5", "margin = 80"));
        assert!(has(&p, "safety_zone.points", "centroid"), "{p:?}");
        let crossed = GOOD.replace(
            "  { lat = 50.002, lon = -0.998 },\n  { lat = 50.002, lon = -1.002 },\n",
            "  { lat = 50.002, lon = -1.002 },\n  { lat = 50.002, lon = -0.998 },\n",
        );
        let p = invalid(&crossed);
        assert!(has(&p, "safety_zone.points", "simple polygon"), "{p:?}");
    }

    #[test]
    fn negative_radius() {
        let p = invalid(&GOOD.replace("linger = 60", "linger = 60\nradius = -5"));
        assert!(
            has(&p, "tasks[1].radius", "must be within (0, 1000]"),
            "{p:?}"
        );
        let p = invalid(&GOOD.replace("accept_radius = 2.0", "accept_radius = -2.0"));
        assert!(
            has(&p, "accept_radius", "must be within (0, 1000]"),
            "{p:?}"
        );
    }

    /// The mission's `GOOD` with the text `from` replaced by `to` (which must be there).
    fn edit(from: &str, to: &str) -> String {
        assert!(GOOD.contains(from), "{from}");
        GOOD.replacen(from, to, 1)
    }

    #[test]
    fn every_numeric_key_refuses_every_value_outside_its_range() {
        type Make = fn(&str) -> String;
        let keys: [(&str, Make, Bounds); 16] = [
            (
                "accept_radius",
                |v| edit("accept_radius = 2.0", &format!("accept_radius = {v}")),
                DISTANCE_M,
            ),
            (
                "tasks[0].accept_radius",
                |v| {
                    edit(
                        "label = \"first\"",
                        &format!("label = \"first\"\naccept_radius = {v}"),
                    )
                },
                DISTANCE_M,
            ),
            (
                "tasks[1].linger",
                |v| edit("linger = 60", &format!("linger = {v}")),
                TIME_S,
            ),
            (
                "tasks[1].radius",
                |v| edit("linger = 60", &format!("linger = 60\nradius = {v}")),
                DISTANCE_M,
            ),
            (
                "tasks[1].wind_angle",
                |v| edit("linger = 60", &format!("linger = 60\nwind_angle = {v}")),
                Bounds::closed(30.0, 150.0),
            ),
            (
                "tasks[2].seconds",
                |v| edit("seconds = 30", &format!("seconds = {v}")),
                TIME_S,
            ),
            (
                "safety_zone.margin",
                |v| edit("margin = 5", &format!("margin = {v}")),
                Bounds::closed(0.0, 1000.0),
            ),
            (
                "tack.timeout_s",
                |v| edit("timeout_s = 30", &format!("timeout_s = {v}")),
                Bounds::closed(1.0, 600.0),
            ),
            (
                "tack.exploration",
                |v| edit("exploration = 0.3", &format!("exploration = {v}")),
                Bounds::closed(0.0, 1.0),
            ),
            (
                "obstacles[0].radius",
                |v| format!("{GOOD}\n[[obstacles]]\nlat = 50.0005\nlon = -1.0\nradius = {v}\n"),
                DISTANCE_M,
            ),
            (
                "start.heading",
                |v| format!("{GOOD}\n[start]\nlat = 50.0\nlon = -1.0\nheading = {v}\n"),
                Bounds::below(0.0, 360.0),
            ),
            (
                "navigation.beating_angle",
                |v| format!("{GOOD}\n[navigation]\nbeating_angle = {v}\n"),
                Bounds::open(20.0, 90.0),
            ),
            (
                "navigation.tack_voting_radius",
                |v| format!("{GOOD}\n[navigation]\ntack_voting_radius = {v}\n"),
                Bounds::closed(0.0, 1000.0),
            ),
            (
                "navigation.tack_vote_fraction",
                |v| format!("{GOOD}\n[navigation]\ntack_vote_fraction = {v}\n"),
                Bounds::above(0.5, 1.0),
            ),
            (
                "navigation.min_tack_interval_s",
                |v| format!("{GOOD}\n[navigation]\nmin_tack_interval_s = {v}\n"),
                Bounds::closed(0.0, 600.0),
            ),
            (
                "navigation.tack_hysteresis",
                |v| format!("{GOOD}\n[navigation]\ntack_hysteresis = {v}\n"),
                Bounds::below(0.0, 50.0),
            ),
        ];
        let family = [
            "0",
            "-1",
            "1",
            "0.75",
            "2",
            "25",
            "100",
            "359.9",
            "360",
            "601",
            "1001",
            "86400",
            "nan",
            "inf",
            "-inf",
            "1e300",
            "-1e300",
            "1e-300",
            "-1e-300",
            "1e308",
            "18446744073709551615",
            "1e12",
        ];
        for (place, make, bounds) in keys {
            for value in family {
                let x: f64 = value.parse().expect("number");
                match Mission::from_toml_str(&make(value), "bad.toml") {
                    Ok(_) => assert!(bounds.contains(x), "{place} = {value} accepted"),
                    Err(e @ MissionError::Invalid { .. }) => {
                        let here = e.problems().iter().any(|p| p.place == place);
                        assert_eq!(here, !bounds.contains(x), "{place} = {value}: {e}");
                    }
                    Err(e) => assert!(!bounds.contains(x), "{place} = {value}: {e}"),
                }
            }
        }
    }

    #[test]
    fn the_named_absurd_values_are_refused() {
        let p = invalid(&edit("accept_radius = 2.0", "accept_radius = 1e300"));
        assert!(
            has(&p, "accept_radius", "must be within (0, 1000], not 1e300"),
            "{p:?}"
        );
        let p = invalid(&edit("timeout_s = 30", "timeout_s = 1e-300"));
        assert!(
            has(&p, "tack.timeout_s", "must be within [1, 600], not 1e-300"),
            "{p:?}"
        );
        let p = invalid(&format!("{GOOD}\n[navigation]\ntack_vote_samples = 0\n"));
        assert!(
            has(&p, "navigation.tack_vote_samples", "1..=10000"),
            "{p:?}"
        );
        let many: String = (0..=MAX_ITEMS)
            .map(|i| format!("\n[[tasks]]\nkind = \"to_waypoint\"\nwaypoint = \"A\"\n# {i}\n"))
            .collect();
        let p = invalid(&format!("{GOOD}{many}"));
        assert!(has(&p, "tasks", "at most 1000 entries"), "{p:?}");
    }

    /// A mission of two marks 100 m apart (south to north) at `lat`, `lon`.
    fn pair_at(lat: f64, lon: f64) -> String {
        let north = (lat + 100.0 / 111_195.0).min(90.0);
        format!(
            "accept_radius = 2.0\n[waypoints]\nA = {{ lat = {lat:?}, lon = {lon:?} }}\n\
             B = {{ lat = {north:?}, lon = {lon:?} }}\n[[tasks]]\nkind = \"to_waypoint\"\n\
             waypoint = \"B\"\n"
        )
    }

    #[test]
    fn missions_near_the_poles_are_refused() {
        for lat in [-90.0, -89.99, -85.0, -80.01, 80.0001, 85.0, 89.0, 89.999] {
            let p = invalid(&pair_at(lat, 10.0));
            assert!(has(&p, "waypoints.A.lat", "near a pole"), "{lat}: {p:?}");
        }
        for lat in [-80.0, -60.0, -1.0, 0.0, 45.0, 79.99] {
            for lon in [-180.0, -1.0, 0.0, 179.9999, 180.0] {
                Mission::from_toml_str(&pair_at(lat, lon), "ok.toml")
                    .unwrap_or_else(|e| panic!("{lat}, {lon}: {e}"));
            }
        }
        // Every kind of point is held to the bound, not only the marks.
        let text = format!("{GOOD}\n[start]\nlat = 81.0\nlon = -1.0\nheading = 0\n");
        assert!(has(&invalid(&text), "start.lat", "near a pole"));
        let text = format!("{GOOD}\n[[obstacles]]\nlat = -85.0\nlon = -1.0\nradius = 1\n");
        assert!(has(&invalid(&text), "obstacles[0].lat", "near a pole"));
    }

    /// The point `d` metres from `p` along the great circle of initial bearing `bearing`.
    fn destination(p: LatLon, bearing: f64, d: f64) -> LatLon {
        let (lat, lon, b) = (p.lat.to_radians(), p.lon.to_radians(), bearing.to_radians());
        let a = d / super::super::geo::EARTH_RADIUS_M;
        let lat2 = (lat.sin() * a.cos() + lat.cos() * a.sin() * b.cos()).asin();
        let lon2 = lon + (b.sin() * a.sin() * lat.cos()).atan2(a.cos() - lat.sin() * lat2.sin());
        LatLon::new(lat2.to_degrees(), sailing::wrap_180(lon2.to_degrees()))
    }

    /// The flat frame centred at `lat`, `lon` against the sphere, to points `MAX_EXTENT_M`
    /// away in eight directions: the largest relative error of the distance and the largest
    /// error of the bearing, degrees.
    fn frame_errors(lat: f64, lon: f64) -> (f64, f64) {
        let o = LatLon::new(lat, lon);
        let frame = LocalFrame::new(o);
        (0..8).fold((0.0, 0.0), |(dist, bearing), k| {
            let b = 45.0 * f64::from(k);
            let p = frame.to_local(destination(o, b, MAX_EXTENT_M));
            let d = (p.distance_to(Point::default()) - MAX_EXTENT_M).abs() / MAX_EXTENT_M;
            let e = sailing::signed_difference(Point::default().bearing_to(p), b).abs();
            (f64::max(dist, d), f64::max(bearing, e))
        })
    }

    #[test]
    fn the_latitude_bound_keeps_the_flat_frame_true() {
        // Within the bound, over a whole mission's extent, the frame is good to 1 % and 1
        // degree, across the antimeridian too; towards the pole it is not.
        for lat in [-80.0, -45.0, 0.0, 30.0, 60.0, 80.0] {
            for lon in [-180.0, -179.95, 0.0, 179.95] {
                let (d, b) = frame_errors(lat, lon);
                assert!(
                    d < 0.01 && b < 1.0,
                    "{lat}, {lon}: {:.2} %, {b:.2} deg",
                    d * 100.0
                );
            }
        }
        let (d, b) = frame_errors(89.0, 0.0);
        assert!(d > 0.03 && b > 5.0, "{:.2} %, {b:.2} deg", d * 100.0);
    }

    #[test]
    fn a_mission_across_the_antimeridian_sails_the_short_way() {
        let text = "accept_radius = 2.0\n[waypoints]\nW = { lat = -16.5, lon = 179.9995 }\n\
                    E = { lat = -16.5, lon = -179.9995 }\n[[tasks]]\nkind = \"to_waypoint\"\n\
                    waypoint = \"E\"\n";
        let m = Mission::from_toml_str(text, "fiji.toml").expect("across the antimeridian");
        let (w, e) = (
            m.waypoint_local("W").expect("W"),
            m.waypoint_local("E").expect("E"),
        );
        let want = 0.001 * 111_195.0 * 16.5f64.to_radians().cos();
        assert!(
            (w.distance_to(e) - want).abs() < 0.5,
            "{}",
            w.distance_to(e)
        );
        assert!((w.bearing_to(e) - 90.0).abs() < 0.1, "E is east of W");
    }

    #[test]
    fn unknown_or_duplicate_label() {
        let p = invalid(&GOOD.replace("jump_to = \"first\"", "jump_to = \"nowhere\""));
        assert!(
            has(&p, "tasks[2].jump_to", "unknown label `nowhere`"),
            "{p:?}"
        );
        let p = invalid(&GOOD.replace("linger = 60", "linger = 60\nlabel = \"first\""));
        assert!(has(&p, "tasks[1].label", "earlier task"), "{p:?}");
    }

    #[test]
    fn tack_overrides_are_checked() {
        let p = invalid(&GOOD.replace("exploration = 0.3", "exploration = 1.5"));
        assert!(has(&p, "tack.exploration", "[0, 1]"), "{p:?}");
        let p = invalid(&GOOD.replace("\"BasicJibe\"]", "\"BasicTack\"]"));
        assert!(has(&p, "tack.procedures[1]", "twice"), "{p:?}");
        let p = invalid(&GOOD.replace("\"BasicJibe\"]", "\"BasicJive\"]"));
        assert!(
            has(
                &p,
                "tack.procedures[1]",
                "unknown tack procedure `BasicJive`"
            ),
            "{p:?}"
        );
    }

    #[test]
    fn several_problems_are_all_reported() {
        let text = GOOD
            .replace("waypoint = \"A\"", "waypoint = \"Z\"")
            .replace("seconds = 30", "seconds = -30");
        let p = invalid(&text);
        assert!(has(&p, "tasks[0].waypoint", "unknown"), "{p:?}");
        assert!(has(&p, "tasks[2].seconds", "within (0, 604800]"), "{p:?}");
    }

    #[test]
    fn unknown_keys_and_kinds_are_refused_by_the_parser() {
        for (text, needle) in [
            (
                GOOD.replace("linger = 60", "linger = 60\nlingr = 3"),
                "lingr",
            ),
            (
                GOOD.replace("kind = \"keep_station\"", "kind = \"keep_stations\""),
                "keep_stations",
            ),
            (GOOD.replace("name = \"test\"", "nme = \"test\""), "nme"),
        ] {
            match Mission::from_toml_str(&text, "bad.toml") {
                Err(e @ MissionError::Parse { .. }) => {
                    let s = e.to_string();
                    assert!(s.starts_with("bad.toml: ") && s.contains(needle), "{s}");
                }
                other => panic!("{other:?}"),
            }
        }
    }

    /// The repository's mission directory.
    pub(crate) fn missions_dir() -> std::path::PathBuf {
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../assets/missions")
    }

    #[test]
    fn every_mission_in_the_assets_loads() {
        let mut names = Vec::new();
        for entry in std::fs::read_dir(missions_dir()).expect("assets/missions") {
            let path = entry.expect("entry").path();
            if path.extension().is_some_and(|e| e == "toml") {
                let m = Mission::load(&path).unwrap_or_else(|e| panic!("{e}"));
                assert!(
                    m.start().is_some(),
                    "{}: the simulator needs a start",
                    m.source()
                );
                names.push(m.name().to_string());
            }
        }
        names.sort();
        for want in [
            "obstacle",
            "paper-trial",
            "safety-zone",
            "station-keeping",
            "timer",
            "triangle",
        ] {
            assert!(
                names.iter().any(|n| n == want),
                "{want} missing from {names:?}"
            );
        }
    }

    #[test]
    fn the_paper_trial_is_the_papers() {
        let m = Mission::load(missions_dir().join("paper-trial.toml")).expect("paper trial");
        assert_eq!(m.accept_radius(), 1.5);
        let a = m.waypoint_local("A").expect("A");
        let b = m.waypoint_local("B").expect("B");
        assert!(
            (a.distance_to(b) - 20.0).abs() < 0.05,
            "{}",
            a.distance_to(b)
        );
        assert!(
            a.bearing_to(b).min(360.0 - a.bearing_to(b)) < 0.5,
            "B due north of A"
        );
        let t = m.tack().expect("[tack]");
        assert_eq!(t.timeout_s, Some(30.0));
        assert_eq!(t.exploration, Some(0.3));
        assert_eq!(
            t.procedures.as_deref(),
            Some(
                &[
                    "BasicTack".to_string(),
                    "TackSheetOut".into(),
                    "TackIncreaseAngleToWind".into(),
                    "BasicJibe".into()
                ][..]
            )
        );
    }

    #[test]
    fn load_names_the_file() {
        match Mission::load("/nonexistent/mission.toml") {
            Err(e @ MissionError::Io { .. }) => {
                assert!(
                    e.to_string().starts_with("/nonexistent/mission.toml: "),
                    "{e}"
                )
            }
            other => panic!("{other:?}"),
        }
    }
}
