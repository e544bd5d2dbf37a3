//! Items to a mission: each item checked, then the whole validated by `contract::mission`.

use std::collections::BTreeMap;

use contract::mission::{
    DEFAULT_MARGIN_M, DEFAULT_STATION_RADIUS_M, DEFAULT_WIND_ANGLE_DEG, Mission, MissionFile,
    NavOverride, PROCEDURE_NAMES, SafetyZoneSpec, SimObstacle, Start, TIME_S, TackOverride,
    TaskSpec,
};
use sailing::geo::LatLon;

use super::{
    FENCE_POLYGON_INCLUSION, Item, ItemError, MissionItems, NAV_LOITER_TIME, NAV_LOITER_UNLIM,
    NAV_WAYPOINT, PROCEDURE_PARAMS, WINDWARD_MISSION, WINDWARD_NAVIGATION,
    WINDWARD_OBSTACLE_ALTERNATIVE, WINDWARD_PROCEDURES, WINDWARD_SIM_OBSTACLE, WINDWARD_SIM_START,
    WINDWARD_START_TIMER, WINDWARD_STATION, WINDWARD_TACK, WINDWARD_TACK_VOTE, has_position,
    is_global, list_name, param_result, validation_error,
};
use crate::dialect::command::command_name;
use crate::dialect::generated::{MavMissionResult, MavMissionType};

use MavMissionType::{
    MAV_MISSION_TYPE_FENCE as FENCE, MAV_MISSION_TYPE_MISSION as MISSION,
    MAV_MISSION_TYPE_RALLY as RALLY,
};

/// The acceptance radius of a mission whose items have no MAV_CMD_WINDWARD_MISSION (a
/// plan from a ground station that knows only the standard items), metres: the station
/// radius of a `keep_station`, a mark a 1 m boat reaches without circling it.
pub const DEFAULT_ACCEPT_RADIUS_M: f64 = DEFAULT_STATION_RADIUS_M;

/// Where a place of the mission file came from: list, item, param (0: the item as a whole).
type Places = BTreeMap<String, (MavMissionType, u16, usize)>;

/// A float32 param as the number it was written as: its shortest decimal, read as a double.
fn num(v: f32) -> f64 {
    v.to_string().parse().unwrap_or(f64::from(v))
}

/// An optional param: NaN is absent.
fn opt(v: f32) -> Option<f64> {
    (!v.is_nan()).then(|| num(v))
}

/// A param that must be a number.
fn required(item: &Item, index: usize, what: &str) -> Result<f64, ItemError> {
    let v = item.param(index);
    if v.is_nan() {
        return Err(bad(
            item,
            index,
            format!("param{index} ({what}) is NaN, a number is needed"),
        ));
    }
    Ok(num(v))
}

/// A param that must be a whole number in `0..=max` (None when NaN).
fn whole(item: &Item, index: usize, what: &str, max: f64) -> Result<Option<u32>, ItemError> {
    let v = f64::from(item.param(index));
    if v.is_nan() {
        return Ok(None);
    }
    if v.fract() != 0.0 || !(0.0..=max).contains(&v) {
        return Err(bad(
            item,
            index,
            format!("param{index} ({what}) must be a whole number in [0, {max}], not {v}"),
        ));
    }
    Ok(Some(v as u32))
}

fn bad(item: &Item, index: usize, message: String) -> ItemError {
    ItemError::item(item.mission_type, item.seq, param_result(index), message)
}

fn invalid(item: &Item, message: impl Into<String>) -> ItemError {
    ItemError::item(
        item.mission_type,
        item.seq,
        MavMissionResult::MAV_MISSION_INVALID,
        message,
    )
}

fn unsupported(item: &Item, why: &str) -> ItemError {
    let name =
        command_name(item.command).map_or_else(|| "unknown".to_string(), |c| format!("{c:?}"));
    ItemError::item(
        item.mission_type,
        item.seq,
        MavMissionResult::MAV_MISSION_UNSUPPORTED,
        format!("command {} ({name}) {why}", item.command),
    )
}

/// Checks the numbering and the list of every item of one list.
fn check_list(items: &[Item], mission_type: MavMissionType) -> Result<(), ItemError> {
    for (i, item) in items.iter().enumerate() {
        if usize::from(item.seq) != i {
            return Err(ItemError::item(
                mission_type,
                item.seq,
                MavMissionResult::MAV_MISSION_INVALID_SEQUENCE,
                format!("sequence number {} at position {i} of the list", item.seq),
            ));
        }
        if item.mission_type != mission_type {
            return Err(invalid(
                item,
                format!(
                    "a {} item in the {} list",
                    list_name(item.mission_type),
                    list_name(mission_type)
                ),
            ));
        }
    }
    Ok(())
}

/// The position of an item that has one: a global frame and a latitude and longitude in range.
fn position(item: &Item) -> Result<LatLon, ItemError> {
    if !is_global(item.frame) {
        return Err(ItemError::item(
            item.mission_type,
            item.seq,
            MavMissionResult::MAV_MISSION_UNSUPPORTED_FRAME,
            format!(
                "frame {:?}: a position must be in a global frame (latitude and longitude)",
                item.frame
            ),
        ));
    }
    let p = item.position();
    if !(-90.0..=90.0).contains(&p.lat) {
        return Err(bad(
            item,
            5,
            format!("latitude {} is not within [-90, 90]", p.lat),
        ));
    }
    if !(-180.0..=180.0).contains(&p.lon) {
        return Err(bad(
            item,
            6,
            format!("longitude {} is not within [-180, 180]", p.lon),
        ));
    }
    Ok(p)
}

/// The mission being read: marks by position, tasks, settings, and where each came from.
#[derive(Default)]
struct Reader {
    marks: Vec<((i32, i32), String)>,
    waypoints: BTreeMap<String, LatLon>,
    tasks: Vec<TaskSpec>,
    task_seqs: Vec<u16>,
    timers: Vec<(usize, u16, u16)>,
    settings: Option<(f64, Option<f64>)>,
    tack: Option<TackOverride>,
    navigation: NavOverride,
    obstacles: Vec<SimObstacle>,
    start: Option<Start>,
    seen: BTreeMap<u16, u16>,
    places: Places,
    /// The seq of the last MAV_CMD_WINDWARD_PROCEDURES item when it was full (its list
    /// continues in the next item, which must follow it at once).
    procedures_continue: Option<u16>,
}

impl Reader {
    fn place(&mut self, place: String, item: &Item, param: usize) {
        self.places
            .entry(place)
            .or_insert((item.mission_type, item.seq, param));
    }

    /// Places `names` at the item's parameters 1, 2, ... in order.
    fn place_params(&mut self, item: &Item, names: &[&str]) {
        for (i, name) in names.iter().enumerate() {
            self.place((*name).to_string(), item, i + 1);
        }
    }

    fn place_position(&mut self, place: &str, item: &Item) {
        self.place(place.to_string(), item, 0);
        self.place(format!("{place}.lat"), item, 5);
        self.place(format!("{place}.lon"), item, 6);
    }

    /// The name of the mark at the item's position: the same position, the same mark.
    fn mark(&mut self, item: &Item) -> Result<String, ItemError> {
        let p = position(item)?;
        let key = (item.x, item.y);
        if let Some((_, name)) = self.marks.iter().find(|(k, _)| *k == key) {
            return Ok(name.clone());
        }
        let name = format!("wp{}", self.marks.len() + 1);
        self.marks.push((key, name.clone()));
        self.waypoints.insert(name.clone(), p);
        self.place_position(&format!("waypoints.{name}"), item);
        Ok(name)
    }

    /// An item that may appear once in the list.
    fn once(&mut self, item: &Item) -> Result<(), ItemError> {
        if let Some(first) = self.seen.insert(item.command, item.seq) {
            return Err(invalid(
                item,
                format!("given twice (first as item {first})"),
            ));
        }
        Ok(())
    }

    fn task(&mut self, item: &Item, task: TaskSpec) {
        let i = self.tasks.len();
        self.place(format!("tasks[{i}]"), item, 0);
        self.tasks.push(task);
        self.task_seqs.push(item.seq);
    }

    fn at(&mut self, field: &str, item: &Item, param: usize) {
        let i = self.tasks.len().saturating_sub(1);
        self.place(format!("tasks[{i}].{field}"), item, param);
    }

    /// Reads MISSION item `items[k]` (and the modifier after it); returns the items used.
    fn read(&mut self, items: &[Item], k: usize) -> Result<usize, ItemError> {
        let item = &items[k];
        let next = items.get(k + 1).filter(|n| {
            n.command == WINDWARD_OBSTACLE_ALTERNATIVE || n.command == WINDWARD_STATION
        });
        if has_position(item.command) {
            position(item)?;
        }
        match item.command {
            NAV_WAYPOINT => {
                let hold = item.params[0];
                if !(hold == 0.0 || hold.is_nan()) {
                    return Err(bad(
                        item,
                        1,
                        format!(
                            "hold time {hold} s: a sailing boat cannot stop at a mark \
                             (NAV_LOITER_TIME keeps station)"
                        ),
                    ));
                }
                let radius = item.params[1];
                let accept_radius = match radius {
                    r if r == 0.0 || r.is_nan() => None,
                    r => Some(num(r)),
                };
                let waypoint = self.mark(item)?;
                match next {
                    Some(alt) if alt.command == WINDWARD_OBSTACLE_ALTERNATIVE => {
                        let alternative = self.mark(alt)?;
                        let detect_range = required(alt, 1, "the detection range")?;
                        self.task(
                            item,
                            TaskSpec::ObstacleWaypoints {
                                normal: waypoint,
                                alternative,
                                label: None,
                                accept_radius,
                                detect_range,
                            },
                        );
                        self.at("normal", item, 0);
                        self.at("accept_radius", item, 2);
                        self.at("alternative", alt, 0);
                        self.at("detect_range", alt, 1);
                        Ok(2)
                    }
                    _ => {
                        self.task(
                            item,
                            TaskSpec::ToWaypoint {
                                waypoint,
                                label: None,
                                accept_radius,
                            },
                        );
                        self.at("waypoint", item, 0);
                        self.at("accept_radius", item, 2);
                        Ok(1)
                    }
                }
            }
            NAV_LOITER_TIME | NAV_LOITER_UNLIM => {
                let linger = if item.command == NAV_LOITER_TIME {
                    required(item, 1, "the linger time")?
                } else {
                    TIME_S.hi()
                };
                let radius = match item.params[2] {
                    r if r == 0.0 || r.is_nan() => DEFAULT_STATION_RADIUS_M,
                    r => num(r.abs()),
                };
                let waypoint = self.mark(item)?;
                let station = next.filter(|n| n.command == WINDWARD_STATION);
                let wind_angle = match station {
                    Some(s) => required(s, 1, "the wind angle")?,
                    None => DEFAULT_WIND_ANGLE_DEG,
                };
                self.task(
                    item,
                    TaskSpec::KeepStation {
                        waypoint,
                        label: None,
                        linger,
                        radius,
                        wind_angle,
                    },
                );
                self.at("waypoint", item, 0);
                self.at("linger", item, 1);
                self.at("radius", item, 3);
                self.at("wind_angle", station.unwrap_or(item), 1);
                Ok(1 + usize::from(station.is_some()))
            }
            WINDWARD_START_TIMER => {
                let seconds = required(item, 1, "the delay")?;
                let target = whole(item, 2, "the item jumped to", f64::from(u16::MAX))?
                    .ok_or_else(|| bad(item, 2, "param2 (the item jumped to) is NaN".into()))?;
                self.timers
                    .push((self.tasks.len(), item.seq, target as u16));
                self.task(
                    item,
                    TaskSpec::StartTimer {
                        seconds,
                        jump_to: String::new(),
                        label: None,
                    },
                );
                self.at("seconds", item, 1);
                self.at("jump_to", item, 2);
                Ok(1)
            }
            WINDWARD_STATION | WINDWARD_OBSTACLE_ALTERNATIVE => Err(invalid(
                item,
                format!(
                    "{} must follow the {} of its task",
                    if item.command == WINDWARD_STATION {
                        "MAV_CMD_WINDWARD_STATION"
                    } else {
                        "MAV_CMD_WINDWARD_OBSTACLE_ALTERNATIVE"
                    },
                    if item.command == WINDWARD_STATION {
                        "NAV_LOITER_TIME"
                    } else {
                        "NAV_WAYPOINT"
                    }
                ),
            )),
            WINDWARD_MISSION => {
                self.once(item)?;
                let accept = required(item, 1, "the acceptance radius")?;
                self.settings = Some((accept, opt(item.params[1])));
                self.place_params(item, &["accept_radius", "safety_zone.margin"]);
                Ok(1)
            }
            WINDWARD_TACK => {
                self.once(item)?;
                let tack = self.tack.get_or_insert_with(TackOverride::default);
                tack.timeout_s = opt(item.params[0]);
                tack.exploration = opt(item.params[1]);
                self.place_params(item, &["tack.timeout_s", "tack.exploration"]);
                Ok(1)
            }
            WINDWARD_PROCEDURES => {
                let continues = self
                    .procedures_continue
                    .take()
                    .is_some_and(|prev| item.seq == prev.wrapping_add(1));
                if !continues {
                    self.once(item)?;
                }
                let mut list = match (continues, self.tack.as_mut()) {
                    (true, Some(t)) => t.procedures.take().unwrap_or_default(),
                    _ => Vec::new(),
                };
                let first = list.len();
                let mut ended = false;
                for (k, index) in PROCEDURE_PARAMS.iter().enumerate() {
                    let i = first + k;
                    let max = PROCEDURE_NAMES.len() as f64;
                    let n = whole(item, *index, "a procedure number", max)?.unwrap_or(0);
                    match (n, ended) {
                        (0, _) => ended = true,
                        (_, true) => {
                            return Err(bad(
                                item,
                                *index,
                                format!("procedure {n} after the end of the list (a 0)"),
                            ));
                        }
                        (n, false) => {
                            list.push(PROCEDURE_NAMES[n as usize - 1].to_string());
                            self.place(format!("tack.procedures[{i}]"), item, *index);
                        }
                    }
                }
                self.place("tack.procedures".into(), item, 1);
                if !ended {
                    self.procedures_continue = Some(item.seq);
                }
                self.tack
                    .get_or_insert_with(TackOverride::default)
                    .procedures = Some(list);
                Ok(1)
            }
            WINDWARD_NAVIGATION => {
                self.once(item)?;
                self.navigation.beating_angle = opt(item.params[0]);
                self.navigation.tack_hysteresis = opt(item.params[1]);
                self.navigation.min_tack_interval_s = opt(item.params[2]);
                self.place_params(
                    item,
                    &[
                        "navigation.beating_angle",
                        "navigation.tack_hysteresis",
                        "navigation.min_tack_interval_s",
                    ],
                );
                Ok(1)
            }
            WINDWARD_TACK_VOTE => {
                self.once(item)?;
                self.navigation.tack_voting_radius = opt(item.params[0]);
                self.navigation.tack_vote_samples =
                    whole(item, 2, "the number of samples", 10_000.0)?.map(|n| n as usize);
                self.navigation.tack_vote_fraction = opt(item.params[2]);
                self.place_params(
                    item,
                    &[
                        "navigation.tack_voting_radius",
                        "navigation.tack_vote_samples",
                        "navigation.tack_vote_fraction",
                    ],
                );
                Ok(1)
            }
            WINDWARD_SIM_OBSTACLE => {
                let p = position(item)?;
                let radius = required(item, 1, "the radius")?;
                let place = format!("obstacles[{}]", self.obstacles.len());
                self.place_position(&place, item);
                self.place(format!("{place}.radius"), item, 1);
                self.obstacles.push(SimObstacle {
                    lat: p.lat,
                    lon: p.lon,
                    radius,
                });
                Ok(1)
            }
            WINDWARD_SIM_START => {
                self.once(item)?;
                let p = position(item)?;
                let heading = required(item, 1, "the heading")?;
                self.place_position("start", item);
                self.place("start.heading".into(), item, 1);
                self.start = Some(Start {
                    lat: p.lat,
                    lon: p.lon,
                    heading,
                });
                Ok(1)
            }
            _ => Err(unsupported(item, "is not a Windward mission item")),
        }
    }

    /// Labels the tasks the timers jump to (`item<seq>`) and points the timers at them.
    fn resolve_jumps(&mut self, items: &[Item]) -> Result<(), ItemError> {
        for (task, seq, target) in std::mem::take(&mut self.timers) {
            let Some(target_task) = self.task_seqs.iter().position(|s| *s == target) else {
                let item = &items[usize::from(seq)];
                return Err(bad(
                    item,
                    2,
                    format!("item {target} jumped to does not start a task"),
                ));
            };
            let name = format!("item{target}");
            set_label(&mut self.tasks[target_task], &name);
            if let TaskSpec::StartTimer { jump_to, .. } = &mut self.tasks[task] {
                *jump_to = name;
            }
        }
        Ok(())
    }
}

fn set_label(task: &mut TaskSpec, name: &str) {
    match task {
        TaskSpec::ToWaypoint { label, .. }
        | TaskSpec::KeepStation { label, .. }
        | TaskSpec::ObstacleWaypoints { label, .. }
        | TaskSpec::StartTimer { label, .. } => *label = Some(name.to_string()),
    }
}

/// The safety zone of a FENCE list: one inclusion polygon, or nothing.
fn read_fence(
    fence: &[Item],
    margin: Option<f64>,
    places: &mut Places,
) -> Result<Option<SafetyZoneSpec>, ItemError> {
    if let Some(item) = fence.iter().find(|i| i.command != FENCE_POLYGON_INCLUSION) {
        return Err(unsupported(
            item,
            "is not supported in the FENCE list: the safety zone is one inclusion polygon \
             (NAV_FENCE_POLYGON_VERTEX_INCLUSION items)",
        ));
    }
    let mut points = Vec::new();
    for item in fence {
        let count = whole(item, 1, "the vertex count", f64::from(u16::MAX))?.unwrap_or(0);
        if count as usize != fence.len() {
            return Err(bad(
                item,
                1,
                format!(
                    "vertex count {count}, but the FENCE list has {} vertices: the safety zone \
                     is one polygon",
                    fence.len()
                ),
            ));
        }
        points.push(position(item)?);
        let place = format!("safety_zone.points[{}]", item.seq);
        places.entry(place.clone()).or_insert((FENCE, item.seq, 0));
        places
            .entry(format!("{place}.lat"))
            .or_insert((FENCE, item.seq, 5));
        places
            .entry(format!("{place}.lon"))
            .or_insert((FENCE, item.seq, 6));
    }
    if points.is_empty() {
        return Ok(None);
    }
    places
        .entry("safety_zone.points".into())
        .or_insert((FENCE, 0, 0));
    places
        .entry("safety_zone.margin".into())
        .or_insert((FENCE, 0, 0));
    Ok(Some(SafetyZoneSpec {
        points,
        margin: margin.unwrap_or(DEFAULT_MARGIN_M),
    }))
}

/// The mission the items describe, validated by `contract::mission`'s rules; `source_name`
/// names it (its stem is the mission's name). Item 0 of the MISSION list is home and is not
/// read. Refused with the item to blame and the MAV_MISSION_RESULT to answer.
pub fn from_items(items: &MissionItems, source_name: &str) -> Result<Mission, ItemError> {
    check_list(&items.mission, MISSION)?;
    check_list(&items.fence, FENCE)?;
    check_list(&items.rally, RALLY)?;
    if let Some(item) = items.rally.first() {
        return Err(unsupported(item, "is a rally point: Windward has none"));
    }
    if items.mission.is_empty() {
        return Err(ItemError {
            mission_type: MISSION,
            seq: None,
            result: MavMissionResult::MAV_MISSION_INVALID,
            message: "the list is empty: item 0 is home, the tasks follow".into(),
        });
    }
    let mut reader = Reader::default();
    let mut k = 1;
    while k < items.mission.len() {
        k += reader.read(&items.mission, k)?;
    }
    reader.resolve_jumps(&items.mission)?;
    let (accept_radius, margin) = reader.settings.unwrap_or((DEFAULT_ACCEPT_RADIUS_M, None));
    let mut places = std::mem::take(&mut reader.places);
    let safety_zone = read_fence(&items.fence, margin, &mut places)?;
    let file = MissionFile {
        name: None,
        description: None,
        accept_radius,
        waypoints: reader.waypoints,
        tasks: reader.tasks,
        safety_zone,
        obstacles: reader.obstacles,
        start: reader.start,
        tack: reader.tack,
        navigation: (reader.navigation != NavOverride::default()).then_some(reader.navigation),
    };
    Mission::from_file(file, source_name).map_err(|e| validation_error(&e, &places))
}
