//! What a Windward mission is in MAVLink mission items, both ways: [`to_items`] and
//! [`from_items`], for the three lists of the mission protocol (`assets/mavlink/README.md`,
//! "Mission items", has the table).
//!
//! - **MISSION**: item 0 is home (as ArduPilot numbers a mission, so MAVProxy, Mission Planner
//!   and QGroundControl talking to an ArduPilot-type vehicle put it there; the boat ignores the
//!   one it receives and sends the mission's centre). Then one item per task, in order, each
//!   followed by its Windward modifier where it has one: `to_waypoint` is MAV_CMD_NAV_WAYPOINT
//!   (param2 the acceptance radius, 0 for the mission's); `keep_station` is
//!   MAV_CMD_NAV_LOITER_TIME (param1 the linger time, param3 the radius), followed by
//!   MAV_CMD_WINDWARD_STATION when its reaching angle is not the default; `obstacle_waypoints`
//!   is a NAV_WAYPOINT followed by MAV_CMD_WINDWARD_OBSTACLE_ALTERNATIVE;
//!   `start_timer` is MAV_CMD_WINDWARD_START_TIMER (param2 the sequence number jumped to).
//!   After the tasks, the mission's settings (MAV_CMD_WINDWARD_MISSION, always; TACK when
//!   the mission has a `[tack]` table, PROCEDURES when it lists them, NAVIGATION and
//!   TACK_VOTE when it overrides one of theirs) and the simulator's
//!   obstacles and start. MAV_CMD_NAV_LOITER_UNLIM is read as a station kept for a week
//!   ([`contract::mission::TIME_S`]'s longest), and written as LOITER_TIME, whose meaning
//!   (linger once arrived) is the task's.
//! - **FENCE**: the safety zone as MAV_CMD_NAV_FENCE_POLYGON_VERTEX_INCLUSION items (param1 the
//!   number of vertices); its margin is param2 of MAV_CMD_WINDWARD_MISSION. The simulator's
//!   obstacles are not fence items: the boat does not keep out of them, it sights them.
//! - **RALLY**: Windward has no rally points; a rally item is refused UNSUPPORTED, an empty
//!   list is fine.
//!
//! What items cannot carry is named here once: waypoint names (from items, each distinct
//! position is a mark `wp1`, `wp2`, ... in order of first use), labels (only jump targets get
//! one, `item<seq>`), the name (the source's stem) and description, and the waypoints no task
//! uses. Positions are kept to 1e-7 degree (1.1 cm; exact for 7 decimals), the other numbers
//! as float32, read back by their shortest decimal: exact for 6 significant digits.
//!
//! [`from_items`] checks each item (refusing it with its sequence number, list and
//! MAV_MISSION_RESULT), then validates the mission by `contract::mission`'s own rules, a
//! problem being named by the item (and param) it came from.

use std::collections::BTreeMap;
use std::fmt;

use contract::mission::{Mission, MissionError, SafetyZoneSpec, TaskSpec};
use sailing::geo::LatLon;

use crate::dialect::generated::{
    MISSION_ITEM_INT_DATA, MavCmd, MavFrame, MavMissionResult, MavMissionType,
};

mod read;
#[cfg(test)]
mod tests;

pub use read::from_items;

/// MAV_CMD_NAV_WAYPOINT: a `to_waypoint` task (param2 acceptance radius), home as item 0.
pub const NAV_WAYPOINT: u16 = MavCmd::MAV_CMD_NAV_WAYPOINT as u16;
/// MAV_CMD_NAV_LOITER_UNLIM: read as a station kept for a week (param3 radius).
pub const NAV_LOITER_UNLIM: u16 = MavCmd::MAV_CMD_NAV_LOITER_UNLIM as u16;
/// MAV_CMD_NAV_LOITER_TIME: a `keep_station` task (param1 linger, param3 radius).
pub const NAV_LOITER_TIME: u16 = MavCmd::MAV_CMD_NAV_LOITER_TIME as u16;
/// MAV_CMD_NAV_FENCE_POLYGON_VERTEX_INCLUSION: a corner of the safety zone (FENCE list).
pub const FENCE_POLYGON_INCLUSION: u16 = MavCmd::MAV_CMD_NAV_FENCE_POLYGON_VERTEX_INCLUSION as u16;
/// MAV_CMD_WINDWARD_MISSION: the mission's settings (param1 acceptance radius, param2 margin).
pub const WINDWARD_MISSION: u16 = MavCmd::MAV_CMD_WINDWARD_MISSION as u16;
/// MAV_CMD_WINDWARD_TACK: the tack selector's overrides (param1 timeout, param2 exploration).
pub const WINDWARD_TACK: u16 = MavCmd::MAV_CMD_WINDWARD_TACK as u16;
/// MAV_CMD_WINDWARD_PROCEDURES: the procedure list (params 1-4 and 7, numbered as TACK_PROCn).
pub const WINDWARD_PROCEDURES: u16 = MavCmd::MAV_CMD_WINDWARD_PROCEDURES as u16;
/// MAV_CMD_WINDWARD_NAVIGATION: beating angle, hysteresis, least interval between tacks.
pub const WINDWARD_NAVIGATION: u16 = MavCmd::MAV_CMD_WINDWARD_NAVIGATION as u16;
/// MAV_CMD_WINDWARD_TACK_VOTE: voting radius, samples, fraction.
pub const WINDWARD_TACK_VOTE: u16 = MavCmd::MAV_CMD_WINDWARD_TACK_VOTE as u16;
/// MAV_CMD_WINDWARD_STATION: after a LOITER_TIME, its reaching angle (param1).
pub const WINDWARD_STATION: u16 = MavCmd::MAV_CMD_WINDWARD_STATION as u16;
/// MAV_CMD_WINDWARD_START_TIMER: a `start_timer` task (param1 delay, param2 the seq jumped to).
pub const WINDWARD_START_TIMER: u16 = MavCmd::MAV_CMD_WINDWARD_START_TIMER as u16;
/// MAV_CMD_WINDWARD_OBSTACLE_ALTERNATIVE: after a NAV_WAYPOINT, its alternative mark.
pub const WINDWARD_OBSTACLE_ALTERNATIVE: u16 = MavCmd::MAV_CMD_WINDWARD_OBSTACLE_ALTERNATIVE as u16;
/// MAV_CMD_WINDWARD_SIM_OBSTACLE: an obstacle of the simulator (param1 radius).
pub const WINDWARD_SIM_OBSTACLE: u16 = MavCmd::MAV_CMD_WINDWARD_SIM_OBSTACLE as u16;
/// MAV_CMD_WINDWARD_SIM_START: where the simulator starts the boat (param1 heading).
pub const WINDWARD_SIM_START: u16 = MavCmd::MAV_CMD_WINDWARD_SIM_START as u16;

/// The frame written for items with a position (latitude and longitude in x and y, 1e7).
pub const POSITION_FRAME: MavFrame = MavFrame::MAV_FRAME_GLOBAL_RELATIVE_ALT;
/// The frame written for items without a position.
pub const NO_POSITION_FRAME: MavFrame = MavFrame::MAV_FRAME_MISSION;

/// One mission item: the fields of MISSION_ITEM_INT without the addressing (target system and
/// component), so that files and messages share it. Two items are equal when every field is,
/// a NaN param being equal to a NaN (it means "not given").
#[derive(Debug, Clone, Copy)]
pub struct Item {
    /// Sequence number: the item's index in its list.
    pub seq: u16,
    /// The coordinate frame.
    pub frame: MavFrame,
    /// The MAV_CMD number (open: a command the dialect lacks still is an item, refused).
    pub command: u16,
    /// The `current` flag.
    pub current: bool,
    /// The `autocontinue` flag.
    pub autocontinue: bool,
    /// param1 to param4.
    pub params: [f32; 4],
    /// param5: latitude in 1e-7 degree in a global frame.
    pub x: i32,
    /// param6: longitude in 1e-7 degree in a global frame.
    pub y: i32,
    /// param7: altitude, or a plain number for commands without a position.
    pub z: f32,
    /// The list the item belongs to.
    pub mission_type: MavMissionType,
}

impl Item {
    /// An item of `mission_type` with `command`, everything else zero (autocontinue on).
    pub fn new(mission_type: MavMissionType, command: u16) -> Self {
        Self {
            seq: 0,
            frame: NO_POSITION_FRAME,
            command,
            current: false,
            autocontinue: true,
            params: [0.0; 4],
            x: 0,
            y: 0,
            z: 0.0,
            mission_type,
        }
    }

    /// The item at a position, in [`POSITION_FRAME`].
    pub fn at(mission_type: MavMissionType, command: u16, p: LatLon) -> Self {
        Self {
            frame: POSITION_FRAME,
            x: degrees_to_e7(p.lat),
            y: degrees_to_e7(p.lon),
            ..Self::new(mission_type, command)
        }
    }

    /// The item with param `index` (1 to 7; 5 and 6 are x and y, set as whole numbers) set.
    pub fn with(mut self, index: usize, value: f32) -> Self {
        match index {
            1..=4 => self.params[index - 1] = value,
            7 => self.z = value,
            5 => self.x = value as i32,
            _ => self.y = value as i32,
        }
        self
    }

    /// Param `index` (1 to 7) as a float: x and y as they are, unscaled.
    pub fn param(&self, index: usize) -> f32 {
        match index {
            1..=4 => self.params[index - 1],
            5 => self.x as f32,
            6 => self.y as f32,
            _ => self.z,
        }
    }

    /// The position of x and y, in degrees (meaningful in a global frame).
    pub fn position(&self) -> LatLon {
        LatLon::new(e7_to_degrees(self.x), e7_to_degrees(self.y))
    }

    /// The item as a MISSION_ITEM_INT to `target_system`/`target_component`.
    pub fn to_message(&self, target_system: u8, target_component: u8) -> MISSION_ITEM_INT_DATA {
        let [param1, param2, param3, param4] = self.params;
        MISSION_ITEM_INT_DATA {
            param1,
            param2,
            param3,
            param4,
            x: self.x,
            y: self.y,
            z: self.z,
            seq: self.seq,
            command: self.command,
            target_system,
            target_component,
            frame: self.frame,
            current: u8::from(self.current),
            autocontinue: u8::from(self.autocontinue),
            mission_type: self.mission_type,
        }
    }
}

impl PartialEq for Item {
    fn eq(&self, other: &Self) -> bool {
        let same = |a: f32, b: f32| a == b || (a.is_nan() && b.is_nan());
        self.seq == other.seq
            && self.frame == other.frame
            && self.command == other.command
            && self.current == other.current
            && self.autocontinue == other.autocontinue
            && self
                .params
                .iter()
                .zip(&other.params)
                .all(|(a, b)| same(*a, *b))
            && self.x == other.x
            && self.y == other.y
            && same(self.z, other.z)
            && self.mission_type == other.mission_type
    }
}

/// An [`Item`] from a MISSION_ITEM or MISSION_ITEM_INT `$m`, with its x and y given as
/// `$x` and `$y` (the message's own or converted).
macro_rules! item_from_message {
    ($m:expr, $x:expr, $y:expr) => {
        $crate::mission::items::Item {
            seq: $m.seq,
            frame: $m.frame,
            command: $m.command,
            current: $m.current != 0,
            autocontinue: $m.autocontinue != 0,
            params: [$m.param1, $m.param2, $m.param3, $m.param4],
            x: $x,
            y: $y,
            z: $m.z,
            mission_type: $m.mission_type,
        }
    };
}
pub(crate) use item_from_message;

impl From<&MISSION_ITEM_INT_DATA> for Item {
    fn from(m: &MISSION_ITEM_INT_DATA) -> Self {
        item_from_message!(m, m.x, m.y)
    }
}

/// Degrees as MAVLink's 1e-7 degree integers (nearest).
pub fn degrees_to_e7(degrees: f64) -> i32 {
    (degrees * 1e7).round() as i32
}

/// MAVLink's 1e-7 degree integers as degrees (the nearest double to the decimal).
pub fn e7_to_degrees(e7: i32) -> f64 {
    f64::from(e7) / 1e7
}

/// Whether a frame is global: x and y are latitude and longitude in 1e-7 degree.
pub fn is_global(frame: MavFrame) -> bool {
    #[allow(deprecated)]
    let global = matches!(
        frame,
        MavFrame::MAV_FRAME_GLOBAL
            | MavFrame::MAV_FRAME_GLOBAL_RELATIVE_ALT
            | MavFrame::MAV_FRAME_GLOBAL_INT
            | MavFrame::MAV_FRAME_GLOBAL_RELATIVE_ALT_INT
            | MavFrame::MAV_FRAME_GLOBAL_TERRAIN_ALT
            | MavFrame::MAV_FRAME_GLOBAL_TERRAIN_ALT_INT
    );
    global
}

/// Whether a command carries a position in x and y (the others ignore them).
pub fn has_position(command: u16) -> bool {
    matches!(
        command,
        NAV_WAYPOINT
            | NAV_LOITER_UNLIM
            | NAV_LOITER_TIME
            | FENCE_POLYGON_INCLUSION
            | WINDWARD_OBSTACLE_ALTERNATIVE
            | WINDWARD_SIM_OBSTACLE
            | WINDWARD_SIM_START
    )
}

/// Whether a command starts a task (after home, item 0).
pub fn starts_task(command: u16) -> bool {
    matches!(
        command,
        NAV_WAYPOINT | NAV_LOITER_UNLIM | NAV_LOITER_TIME | WINDWARD_START_TIMER
    )
}

/// A mission's three lists of items, each numbered from 0.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct MissionItems {
    /// MAV_MISSION_TYPE_MISSION: home, the tasks, the settings.
    pub mission: Vec<Item>,
    /// MAV_MISSION_TYPE_FENCE: the safety zone's corners.
    pub fence: Vec<Item>,
    /// MAV_MISSION_TYPE_RALLY: always empty from a mission.
    pub rally: Vec<Item>,
}

impl MissionItems {
    /// The list of `mission_type` (None for MAV_MISSION_TYPE_ALL).
    pub fn list(&self, mission_type: MavMissionType) -> Option<&[Item]> {
        match mission_type {
            MavMissionType::MAV_MISSION_TYPE_MISSION => Some(&self.mission),
            MavMissionType::MAV_MISSION_TYPE_FENCE => Some(&self.fence),
            MavMissionType::MAV_MISSION_TYPE_RALLY => Some(&self.rally),
            MavMissionType::MAV_MISSION_TYPE_ALL => None,
        }
    }

    /// The list of `mission_type` to change (None for MAV_MISSION_TYPE_ALL).
    pub fn list_mut(&mut self, mission_type: MavMissionType) -> Option<&mut Vec<Item>> {
        match mission_type {
            MavMissionType::MAV_MISSION_TYPE_MISSION => Some(&mut self.mission),
            MavMissionType::MAV_MISSION_TYPE_FENCE => Some(&mut self.fence),
            MavMissionType::MAV_MISSION_TYPE_RALLY => Some(&mut self.rally),
            MavMissionType::MAV_MISSION_TYPE_ALL => None,
        }
    }

    /// The sequence number of the item that starts each task, in task order: task `i` is
    /// MISSION item `task_seqs()[i]` (MISSION_CURRENT and MAV_CMD_DO_SET_MISSION_CURRENT
    /// speak in these).
    pub fn task_seqs(&self) -> Vec<u16> {
        task_seqs(&self.mission)
    }

    /// The task that MISSION item `seq` belongs to (a modifier belongs to the task before it;
    /// home and the settings after the tasks to none).
    pub fn task_of_seq(&self, seq: u16) -> Option<usize> {
        let starts = self.task_seqs();
        let last = self.mission.iter().rposition(|i| {
            starts_task(i.command)
                || i.command == WINDWARD_STATION
                || i.command == WINDWARD_OBSTACLE_ALTERNATIVE
        })?;
        if usize::from(seq) > last {
            return None;
        }
        starts.iter().rposition(|s| *s <= seq)
    }
}

/// The sequence numbers of the task-starting items of a MISSION list (item 0, home, excluded).
pub fn task_seqs(items: &[Item]) -> Vec<u16> {
    items
        .iter()
        .skip(1)
        .filter(|i| starts_task(i.command))
        .map(|i| i.seq)
        .collect()
}

/// The name of a mission list, as errors and messages say it.
pub fn list_name(mission_type: MavMissionType) -> &'static str {
    match mission_type {
        MavMissionType::MAV_MISSION_TYPE_MISSION => "MISSION",
        MavMissionType::MAV_MISSION_TYPE_FENCE => "FENCE",
        MavMissionType::MAV_MISSION_TYPE_RALLY => "RALLY",
        MavMissionType::MAV_MISSION_TYPE_ALL => "ALL",
    }
}

/// Why a list of items is not a Windward mission: the item (when one is to blame), the
/// MAV_MISSION_RESULT to answer the upload with, and the reason.
#[derive(Debug, Clone, PartialEq)]
pub struct ItemError {
    /// The list concerned.
    pub mission_type: MavMissionType,
    /// The item's sequence number in it, when one item is to blame.
    pub seq: Option<u16>,
    /// The MISSION_ACK result to answer with.
    pub result: MavMissionResult,
    /// What is wrong, in words.
    pub message: String,
}

impl ItemError {
    /// An error about item `seq` of `mission_type`.
    pub fn item(
        mission_type: MavMissionType,
        seq: u16,
        result: MavMissionResult,
        message: impl Into<String>,
    ) -> Self {
        Self {
            mission_type,
            seq: Some(seq),
            result,
            message: message.into(),
        }
    }
}

impl fmt::Display for ItemError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.seq {
            Some(seq) => write!(f, "{} item {seq}: ", list_name(self.mission_type))?,
            None => write!(f, "{}: ", list_name(self.mission_type))?,
        }
        write!(f, "{} ({:?})", self.message, self.result)
    }
}

impl std::error::Error for ItemError {}

/// A number as the float32 of an item's param.
fn f(v: f64) -> f32 {
    v as f32
}

/// An optional number as a param: NaN when absent.
fn opt(v: Option<f64>) -> f32 {
    v.map_or(f32::NAN, f)
}

/// The mission as MAVLink mission items (the module's documentation has the mapping).
pub fn to_items(mission: &Mission) -> MissionItems {
    use MavMissionType::{MAV_MISSION_TYPE_FENCE as FENCE, MAV_MISSION_TYPE_MISSION as MISSION};
    let mark = |name: &str| {
        mission
            .waypoints()
            .get(name)
            .copied()
            .unwrap_or_else(|| mission.frame().origin())
    };
    let mut items = vec![Item::at(MISSION, NAV_WAYPOINT, mission.frame().origin())];
    // Jump targets are written after the tasks are placed: their sequence numbers first.
    let mut seqs = Vec::new();
    let mut next = 1u16;
    for task in mission.tasks() {
        seqs.push(next);
        next += match task {
            TaskSpec::ObstacleWaypoints { .. } => 2,
            TaskSpec::KeepStation { wind_angle, .. }
                if *wind_angle != contract::mission::DEFAULT_WIND_ANGLE_DEG =>
            {
                2
            }
            _ => 1,
        };
    }
    for task in mission.tasks() {
        match task {
            TaskSpec::ToWaypoint {
                waypoint,
                accept_radius,
                ..
            } => items.push(
                Item::at(MISSION, NAV_WAYPOINT, mark(waypoint))
                    .with(2, accept_radius.map_or(0.0, f)),
            ),
            TaskSpec::KeepStation {
                waypoint,
                linger,
                radius,
                wind_angle,
                ..
            } => {
                items.push(
                    Item::at(MISSION, NAV_LOITER_TIME, mark(waypoint))
                        .with(1, f(*linger))
                        .with(3, f(*radius)),
                );
                if *wind_angle != contract::mission::DEFAULT_WIND_ANGLE_DEG {
                    items.push(Item::new(MISSION, WINDWARD_STATION).with(1, f(*wind_angle)));
                }
            }
            TaskSpec::ObstacleWaypoints {
                normal,
                alternative,
                accept_radius,
                detect_range,
                ..
            } => {
                items.push(
                    Item::at(MISSION, NAV_WAYPOINT, mark(normal))
                        .with(2, accept_radius.map_or(0.0, f)),
                );
                items.push(
                    Item::at(MISSION, WINDWARD_OBSTACLE_ALTERNATIVE, mark(alternative))
                        .with(1, f(*detect_range)),
                );
            }
            TaskSpec::StartTimer {
                seconds, jump_to, ..
            } => {
                let target = mission
                    .task_index(jump_to)
                    .and_then(|i| seqs.get(i))
                    .copied()
                    .unwrap_or(0);
                items.push(
                    Item::new(MISSION, WINDWARD_START_TIMER)
                        .with(1, f(*seconds))
                        .with(2, f32::from(target)),
                );
            }
        }
    }
    let margin = mission.safety_zone().map(|z| z.margin);
    items.push(
        Item::new(MISSION, WINDWARD_MISSION)
            .with(1, f(mission.accept_radius()))
            .with(2, opt(margin)),
    );
    if let Some(t) = mission.tack() {
        items.push(
            Item::new(MISSION, WINDWARD_TACK)
                .with(1, opt(t.timeout_s))
                .with(2, opt(t.exploration)),
        );
        if let Some(list) = &t.procedures {
            // A list longer than one item's five params goes on in the next item; a full
            // item followed by none ends the list too.
            for chunk in list.chunks(PROCEDURE_PARAMS.len()) {
                let mut item = Item::new(MISSION, WINDWARD_PROCEDURES);
                for (slot, name) in PROCEDURE_PARAMS.iter().zip(chunk) {
                    let number = contract::mission::PROCEDURE_NAMES
                        .iter()
                        .position(|p| p == name)
                        .map_or(0.0, |i| (i + 1) as f32);
                    item = item.with(*slot, number);
                }
                items.push(item);
            }
        }
    }
    let n = mission.navigation();
    if n.beating_angle.is_some() || n.tack_hysteresis.is_some() || n.min_tack_interval_s.is_some() {
        items.push(
            Item::new(MISSION, WINDWARD_NAVIGATION)
                .with(1, opt(n.beating_angle))
                .with(2, opt(n.tack_hysteresis))
                .with(3, opt(n.min_tack_interval_s)),
        );
    }
    if n.tack_voting_radius.is_some()
        || n.tack_vote_samples.is_some()
        || n.tack_vote_fraction.is_some()
    {
        items.push(
            Item::new(MISSION, WINDWARD_TACK_VOTE)
                .with(1, opt(n.tack_voting_radius))
                .with(2, opt(n.tack_vote_samples.map(|s| s as f64)))
                .with(3, opt(n.tack_vote_fraction)),
        );
    }
    for o in mission.obstacles() {
        items.push(
            Item::at(MISSION, WINDWARD_SIM_OBSTACLE, LatLon::new(o.lat, o.lon))
                .with(1, f(o.radius)),
        );
    }
    if let Some(s) = mission.start() {
        items.push(
            Item::at(MISSION, WINDWARD_SIM_START, LatLon::new(s.lat, s.lon)).with(1, f(s.heading)),
        );
    }
    let fence = mission
        .safety_zone()
        .map_or_else(Vec::new, |zone| fence_items(zone, FENCE));
    MissionItems {
        mission: numbered(items),
        fence: numbered(fence),
        rally: Vec::new(),
    }
}

/// The params of MAV_CMD_WINDWARD_PROCEDURES that hold the procedures, in order.
pub(crate) const PROCEDURE_PARAMS: [usize; 5] = [1, 2, 3, 4, 7];

fn fence_items(zone: &SafetyZoneSpec, fence: MavMissionType) -> Vec<Item> {
    let count = zone.points.len() as f32;
    zone.points
        .iter()
        .map(|p| Item::at(fence, FENCE_POLYGON_INCLUSION, *p).with(1, count))
        .collect()
}

fn numbered(mut items: Vec<Item>) -> Vec<Item> {
    for (seq, item) in items.iter_mut().enumerate() {
        item.seq = seq as u16;
    }
    items
}

/// Why a mission loaded from items was refused by its validation, as the item to blame.
pub(crate) fn validation_error(
    error: &MissionError,
    places: &BTreeMap<String, (MavMissionType, u16, usize)>,
) -> ItemError {
    let problems = error.problems();
    let Some(first) = problems.first() else {
        return ItemError {
            mission_type: MavMissionType::MAV_MISSION_TYPE_MISSION,
            seq: None,
            result: MavMissionResult::MAV_MISSION_INVALID,
            message: error.to_string(),
        };
    };
    let more = match problems.len() {
        1 => String::new(),
        n => format!(" (and {} more)", n - 1),
    };
    let mut place = first.place.as_str();
    loop {
        if let Some((mission_type, seq, param)) = places.get(place) {
            return ItemError::item(
                *mission_type,
                *seq,
                param_result(*param),
                format!("{}{more}", first.why),
            );
        }
        match place.rfind(['.', '[']) {
            Some(cut) => place = &place[..cut],
            None => break,
        }
    }
    ItemError {
        mission_type: MavMissionType::MAV_MISSION_TYPE_MISSION,
        seq: None,
        result: MavMissionResult::MAV_MISSION_INVALID,
        message: format!("{first}{more}"),
    }
}

/// The MAV_MISSION_RESULT naming param `index` (1 to 7; 0: the item as a whole).
pub fn param_result(index: usize) -> MavMissionResult {
    match index {
        1 => MavMissionResult::MAV_MISSION_INVALID_PARAM1,
        2 => MavMissionResult::MAV_MISSION_INVALID_PARAM2,
        3 => MavMissionResult::MAV_MISSION_INVALID_PARAM3,
        4 => MavMissionResult::MAV_MISSION_INVALID_PARAM4,
        5 => MavMissionResult::MAV_MISSION_INVALID_PARAM5_X,
        6 => MavMissionResult::MAV_MISSION_INVALID_PARAM6_Y,
        7 => MavMissionResult::MAV_MISSION_INVALID_PARAM7,
        _ => MavMissionResult::MAV_MISSION_INVALID,
    }
}
