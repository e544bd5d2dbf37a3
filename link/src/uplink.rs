//! What comes up from the ground, as link-level types the autopilot maps onto its inputs.
//!
//! | message | becomes |
//! |---|---|
//! | RC_CHANNELS_OVERRIDE | [`Uplink::RcOverride`] (what it asks of the rudder's and the sheet's channels) |
//! | COMMAND_LONG / COMMAND_INT MAV_CMD_DO_SET_MODE (176), SET_MODE | [`Command::SetMode`] (param2 / custom_mode) |
//! | MAV_CMD_WINDWARD_TACK_NOW (44100) | [`Command::TackNow`] |
//! | MAV_CMD_MISSION_START (300), param1 = 0 | [`Command::RestartMission`] |
//! | MAV_CMD_MISSION_START param1 = n > 0, MAV_CMD_DO_SET_MISSION_CURRENT (224) param1 = n, MISSION_SET_CURRENT | [`Command::JumpToTask`] |
//! | MAV_CMD_WINDWARD_RESET_SELECTOR (44101) | [`Command::ResetSelector`] |
//! | PARAM_SET within the table's type and range | [`Uplink::ParamSet`], answered by the owner's `Downlink::ParamAnswer` |
//! | HEARTBEAT of a MAV_TYPE_GCS | [`Uplink::GcsHeartbeat`], and [`Uplink::GcsConnected`] the first time its system id is heard |
//! | a whole mission upload (MISSION_COUNT, every MISSION_ITEM_INT), MISSION_CLEAR_ALL | [`Uplink::MissionUpload`], [`Uplink::MissionClear`] (`crate::mission::protocol`), answered by the owner's `Downlink::MissionAnswer` |
//! | MANUAL_CONTROL | [`Uplink::ManualControl`] (y the rudder, z the sheet, as pulses: `rc::mapping::manual_control`) |
//! | MAV_CMD_COMPONENT_ARM_DISARM (400), param1 1 / 0, param2 21196 to force | [`Command::Arm`] |
//! | MAV_CMD_DO_SET_HOME (179), param1 1 (here) or 0 (param5/6 latitude, longitude) | [`Command::SetHome`] |
//!
//! The link reports what arrived, not what it means for control: RC override expiry and
//! ground-station loss are decided by the owner, on its own clock, from these items.
//!
//! Commands carry an [`AckTarget`]: the owner answers with `Downlink::CommandAck` once it has
//! accepted or denied the command. Unknown commands are answered UNSUPPORTED by the link.

use crate::dialect::CommandResult;
use crate::dialect::command::{
    MAV_CMD_DO_SET_MISSION_CURRENT, MAV_CMD_DO_SET_MODE, MAV_CMD_MISSION_START,
    MAV_CMD_WINDWARD_RESET_SELECTOR, MAV_CMD_WINDWARD_TACK_NOW,
};
use crate::params::ParamRequest;
use crate::rc::RcOverride;
use crate::telemetry::RoverMode;

/// A command from a ground station.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Command {
    /// Change mode (Rover custom mode numbers).
    SetMode(RoverMode),
    /// Change tack now.
    TackNow,
    /// Restart the mission from its first task.
    RestartMission,
    /// Jump to task n.
    JumpToTask(u16),
    /// Forget the tack selector's statistics.
    ResetSelector,
    /// Arm (true) or disarm (false); `force` skips the checks (param2 21196, as ArduPilot).
    Arm {
        /// Arm or disarm.
        arm: bool,
        /// Skip the arming checks.
        force: bool,
    },
    /// Set home: here (None) or at (latitude, longitude), degrees * 1e7.
    SetHome(Option<(i32, i32)>),
}

/// Whom to acknowledge a command to.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct AckTarget {
    /// The command number acknowledged (the message id 11 for SET_MODE, as ArduPilot does).
    pub command: u16,
    /// Sender's system id.
    pub sysid: u8,
    /// Sender's component id.
    pub compid: u8,
}

/// A command and whom to acknowledge it to (None: the message has no acknowledgement).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct CommandRequest {
    /// The command.
    pub command: Command,
    /// The acknowledgement's target.
    pub ack: Option<AckTarget>,
}

/// One item from the link to its owner.
#[derive(Debug, Clone, PartialEq)]
pub enum Uplink {
    /// What an RC_CHANNELS_OVERRIDE asks of the rudder's and the sheet's channels.
    RcOverride(RcOverride),
    /// What a MANUAL_CONTROL asks of the rudder's and the sheet's channels, as pulses: obeyed
    /// like an RC override (and with the same expiry) in Manual only.
    ManualControl(RcOverride),
    /// A command.
    Command(CommandRequest),
    /// A ground station asks to set a parameter (within the table's type and range; not
    /// stored yet): the owner decides and answers `Downlink::ParamAnswer` with `request`.
    ParamSet {
        /// Whom the answer goes to.
        request: ParamRequest,
        /// Its index.
        index: u16,
        /// Its name.
        name: String,
        /// The value asked for.
        value: f32,
    },
    /// A ground station's heartbeat.
    GcsHeartbeat {
        /// Its system id.
        sysid: u8,
    },
    /// A ground station heard for the first time (after its [`Uplink::GcsHeartbeat`]).
    GcsConnected {
        /// Its system id.
        sysid: u8,
    },
    /// A complete upload of a mission type (the mission protocol's, every item received in
    /// order): the owner validates it and answers `Downlink::MissionAnswer` with `decision`.
    /// Nothing of it is in force until then; a partial upload never comes up.
    MissionUpload {
        /// Answer with this.
        decision: crate::mission::protocol::server::Decision,
        /// The mission type.
        mission_type: crate::dialect::generated::MavMissionType,
        /// The items, in order (none: the type emptied).
        items: Vec<crate::mission::protocol::Item>,
    },
    /// A MISSION_CLEAR_ALL: the owner answers `Downlink::MissionAnswer` with `decision`.
    MissionClear {
        /// Answer with this.
        decision: crate::mission::protocol::server::Decision,
        /// The mission type (MAV_MISSION_TYPE_ALL: every type).
        mission_type: crate::dialect::generated::MavMissionType,
    },
}

impl Uplink {
    /// Whether the item may be dropped when the owner's channel is full (a newer one follows
    /// soon): RC overrides and heartbeats. Others are queued until delivered.
    pub fn is_lossy(&self) -> bool {
        matches!(
            self,
            Self::RcOverride(_) | Self::ManualControl(_) | Self::GcsHeartbeat { .. }
        )
    }
}

/// A whole number within `0..=max` carried in a float parameter, or None: NaN, infinite,
/// negative, too large or with a fraction (0.4 is not mode 0, 2.5 not task 3).
fn whole(p: f32, max: u32) -> Option<u32> {
    // Every f32 at or above 2^24 is a whole number; below, the fraction is exact.
    (p.is_finite() && p >= 0.0 && p.fract() == 0.0 && f64::from(p) <= f64::from(max))
        .then_some(p as u32)
}

/// The command a COMMAND_LONG / COMMAND_INT asks for, from its number and first two params;
/// Err with the MAV_RESULT to answer at once: DENIED for a parameter that is not a whole
/// number in range (a mode or a task index is never rounded), UNSUPPORTED for an unknown
/// command.
pub fn command_from(command: u16, param1: f32, param2: f32) -> Result<Command, CommandResult> {
    let index = |p: f32| {
        whole(p, u32::from(u16::MAX))
            .and_then(|n| u16::try_from(n).ok())
            .ok_or(CommandResult::Denied)
    };
    match command {
        MAV_CMD_DO_SET_MODE => {
            let mode = whole(param2, u32::MAX).ok_or(CommandResult::Denied)?;
            Ok(Command::SetMode(RoverMode::from_custom_mode(mode)))
        }
        MAV_CMD_WINDWARD_TACK_NOW => Ok(Command::TackNow),
        MAV_CMD_WINDWARD_RESET_SELECTOR => Ok(Command::ResetSelector),
        MAV_CMD_MISSION_START => match index(param1)? {
            0 => Ok(Command::RestartMission),
            n => Ok(Command::JumpToTask(n)),
        },
        MAV_CMD_DO_SET_MISSION_CURRENT => Ok(Command::JumpToTask(index(param1)?)),
        _ => Err(CommandResult::Unsupported),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn commands_map() {
        assert_eq!(
            command_from(176, 1.0, 10.0),
            Ok(Command::SetMode(RoverMode::Auto))
        );
        assert_eq!(
            command_from(176, 1.0, 4.0),
            Ok(Command::SetMode(RoverMode::Hold))
        );
        assert_eq!(command_from(176, 1.0, -1.0), Err(CommandResult::Denied));
        assert_eq!(command_from(44100, 0.0, 0.0), Ok(Command::TackNow));
        assert_eq!(command_from(44101, 0.0, 0.0), Ok(Command::ResetSelector));
        assert_eq!(command_from(300, 0.0, 0.0), Ok(Command::RestartMission));
        assert_eq!(command_from(300, 2.0, 0.0), Ok(Command::JumpToTask(2)));
        assert_eq!(command_from(224, 3.0, 0.0), Ok(Command::JumpToTask(3)));
        assert_eq!(command_from(224, f32::NAN, 0.0), Err(CommandResult::Denied));
        assert_eq!(command_from(400, 1.0, 0.0), Err(CommandResult::Unsupported));
    }

    #[test]
    fn a_mode_that_is_not_a_whole_number_is_denied_not_rounded() {
        for bad in [
            0.4,
            3.6,
            4.5,
            9.999,
            -0.0001,
            -1.0,
            f32::NAN,
            f32::INFINITY,
            f32::NEG_INFINITY,
            4_294_967_296.0,
            1e30,
        ] {
            assert_eq!(
                command_from(176, 1.0, bad),
                Err(CommandResult::Denied),
                "mode {bad}"
            );
        }
        assert_eq!(
            command_from(176, 1.0, 0.0),
            Ok(Command::SetMode(RoverMode::Manual))
        );
        assert_eq!(
            command_from(176, 1.0, -0.0),
            Ok(Command::SetMode(RoverMode::Manual))
        );
        assert_eq!(
            command_from(176, 1.0, 4_294_967_040.0),
            Ok(Command::SetMode(RoverMode::from_custom_mode(4_294_967_040)))
        );
    }

    #[test]
    fn a_task_index_that_is_not_a_whole_number_is_denied_not_rounded() {
        for cmd in [300, 224] {
            for bad in [0.4, 2.5, -1.0, 65_536.0, f32::NAN] {
                assert_eq!(
                    command_from(cmd, bad, 0.0),
                    Err(CommandResult::Denied),
                    "{cmd} {bad}"
                );
            }
        }
        assert_eq!(
            command_from(224, 65_535.0, 0.0),
            Ok(Command::JumpToTask(65_535))
        );
    }
}
