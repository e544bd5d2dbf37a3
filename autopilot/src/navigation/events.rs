//! Events of the navigation and the types tasks share with the task runner.

use sailing::{Tack, Velocity};
use serde::{Deserialize, Serialize};

use super::geo::Point;
use super::steering::{NavConfig, SailCtx, Steer};

/// The kinds of task, as named in mission files.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum TaskKind {
    /// Sail to a mark.
    ToWaypoint,
    /// Stay near a mark for a while.
    KeepStation,
    /// Sail to a mark, or to an alternative one when an obstacle is in the way.
    ObstacleWaypoints,
    /// Get back inside the safety zone (the runner's override, never listed in a mission).
    ReturnToSafetyZone,
    /// Arm a timer that jumps to a labelled task.
    StartTimer,
}

impl TaskKind {
    /// The name used in mission files and telemetry.
    pub fn name(self) -> &'static str {
        match self {
            TaskKind::ToWaypoint => "to_waypoint",
            TaskKind::KeepStation => "keep_station",
            TaskKind::ObstacleWaypoints => "obstacle_waypoints",
            TaskKind::ReturnToSafetyZone => "return_to_safety_zone",
            TaskKind::StartTimer => "start_timer",
        }
    }
}

impl std::fmt::Display for TaskKind {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// Something that happened in the navigation at a step, for the log and the ground station.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "event", rename_all = "snake_case")]
pub enum NavEvent {
    /// A task became the current one.
    TaskStarted {
        /// Index in the mission's task list.
        index: usize,
        /// Its kind.
        kind: TaskKind,
        /// Its label, if it has one.
        label: Option<String>,
    },
    /// A task finished.
    TaskCompleted {
        /// Index in the mission's task list.
        index: usize,
        /// Its kind.
        kind: TaskKind,
    },
    /// The last task finished; the list starts again at task 0.
    MissionRestarted,
    /// The boat came within the acceptance radius of a mark.
    MarkReached {
        /// The waypoint's name.
        name: String,
    },
    /// A keep_station task's boat first came within its radius; the linger time starts.
    StationReached {
        /// The waypoint's name.
        name: String,
    },
    /// The navigation decided to change tack.
    TackDecided {
        /// The tack wanted.
        to: Tack,
    },
    /// The helm reported the change of tack done.
    TackCompleted {
        /// The tack reached.
        tack: Tack,
    },
    /// An obstacle ahead made an obstacle_waypoints task take its alternative mark.
    ObstacleAvoided {
        /// The alternative waypoint now sailed to.
        alternative: String,
    },
    /// The boat came within the safety zone's margin of its edge, or left it: the current task
    /// is suspended and the boat returns towards the zone's centroid.
    LeftSafetyZone,
    /// The boat is back well inside the safety zone; the suspended task resumes.
    ReenteredSafetyZone,
    /// A start_timer task armed its timer.
    TimerStarted {
        /// Seconds until it fires.
        seconds: f64,
        /// The label it jumps to.
        jump_to: String,
    },
    /// The timer fired and the runner jumped to its label.
    TimerFired {
        /// The label jumped to.
        jump_to: String,
    },
    /// The ground station (or the integration) moved the mission to another task.
    Jumped {
        /// The new task index.
        index: usize,
    },
    /// No position fix: the boat keeps its heading.
    PositionLost,
    /// The position fix is back.
    PositionRegained,
    /// No planning wind: the boat keeps its heading.
    WindLost,
    /// The planning wind is known again.
    WindRegained,
}

/// An obstacle seen from the boat.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Obstacle {
    /// Bearing relative to the bow, degrees, positive to starboard.
    pub bearing_deg: f64,
    /// Range, metres.
    pub range_m: f64,
}

/// A named point the boat is sailing to.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Target {
    /// The waypoint's name (`"safety zone centroid"` while returning to the zone).
    pub name: String,
    /// Where it is, local metres.
    pub point: Point,
}

/// The two laylines to a mark upwind, for the console's map: a boat on one of them fetches
/// the mark close hauled on the tack it is named after.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Laylines {
    /// The mark, where both lines start.
    pub mark: Point,
    /// Far end of the layline a port-tack boat sails in on.
    pub port_end: Point,
    /// Far end of the layline a starboard-tack boat sails in on.
    pub starboard_end: Point,
}

/// What a task sees at a step.
#[derive(Debug, Clone, Copy)]
pub struct TaskCtx<'a> {
    /// Time, seconds.
    pub time_s: f64,
    /// Position, local metres, or `None` without a GPS fix.
    pub position: Option<Point>,
    /// Compass heading of the bow, degrees.
    pub heading: f64,
    /// Velocity over ground, when known.
    pub velocity: Option<Velocity>,
    /// Wind and tack, or `None` while the planning wind is unknown.
    pub sail: Option<SailCtx>,
    /// Obstacles seen at this step.
    pub obstacles: &'a [Obstacle],
    /// Navigation settings.
    pub config: &'a NavConfig,
}

/// What a task answers at a step.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct TaskStep {
    /// How to steer, or `None` when the task cannot tell (no position, no wind): the runner
    /// then keeps the heading.
    pub steer: Option<Steer>,
    /// The point sailed to, if any.
    pub target: Option<Target>,
    /// The laylines, while beating to a mark.
    pub laylines: Option<Laylines>,
    /// The task is finished; the runner moves to the next one.
    pub done: bool,
}
