//! COMMAND_LONG, COMMAND_INT and COMMAND_ACK with the command as a plain number, over the
//! generated messages.
//!
//! The build script generates every field that the XML types by `MAV_CMD` as a plain `u16`
//! (`link/build.rs` says why), so a command this dialect does not know still decodes and can be
//! answered with COMMAND_ACK UNSUPPORTED. The command numbers below come from the generated
//! [`MavCmd`] enum, that is from `assets/mavlink/windward.xml` and `common.xml`.

use num_traits::FromPrimitive;

use super::generated::{
    COMMAND_ACK_DATA, COMMAND_INT_DATA, COMMAND_LONG_DATA, MavCmd, MavFrame, MavResult,
};

/// MAV_CMD_DO_SET_MODE: param1 base mode, param2 custom mode.
pub const MAV_CMD_DO_SET_MODE: u16 = MavCmd::MAV_CMD_DO_SET_MODE as u16;
/// MAV_CMD_DO_SET_MISSION_CURRENT: param1 the mission item (task) to jump to.
pub const MAV_CMD_DO_SET_MISSION_CURRENT: u16 = MavCmd::MAV_CMD_DO_SET_MISSION_CURRENT as u16;
/// MAV_CMD_MISSION_START: start (restart) the mission from its first item.
pub const MAV_CMD_MISSION_START: u16 = MavCmd::MAV_CMD_MISSION_START as u16;
/// MAV_CMD_REQUEST_MESSAGE: param1 the id of a message to send once.
pub const MAV_CMD_REQUEST_MESSAGE: u16 = MavCmd::MAV_CMD_REQUEST_MESSAGE as u16;
/// MAV_CMD_WINDWARD_TACK_NOW (Windward dialect): change tack now.
pub const MAV_CMD_WINDWARD_TACK_NOW: u16 = MavCmd::MAV_CMD_WINDWARD_TACK_NOW as u16;
/// MAV_CMD_WINDWARD_RESET_SELECTOR (Windward dialect): forget the selector's statistics.
pub const MAV_CMD_WINDWARD_RESET_SELECTOR: u16 = MavCmd::MAV_CMD_WINDWARD_RESET_SELECTOR as u16;

/// The dialect's name of command number `command`, or None when the dialect lacks it.
pub fn command_name(command: u16) -> Option<MavCmd> {
    MavCmd::from_u16(command)
}

/// COMMAND_LONG (76).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct CommandLong {
    /// System that should execute the command.
    pub target_system: u8,
    /// Component that should execute the command (0 for all).
    pub target_component: u8,
    /// The MAV_CMD number.
    pub command: u16,
    /// 0 on first transmission, then incremented on each retransmission.
    pub confirmation: u8,
    /// param1 .. param7.
    pub params: [f32; 7],
}

impl From<COMMAND_LONG_DATA> for CommandLong {
    fn from(m: COMMAND_LONG_DATA) -> Self {
        Self {
            target_system: m.target_system,
            target_component: m.target_component,
            command: m.command,
            confirmation: m.confirmation,
            params: [
                m.param1, m.param2, m.param3, m.param4, m.param5, m.param6, m.param7,
            ],
        }
    }
}

impl From<CommandLong> for COMMAND_LONG_DATA {
    fn from(c: CommandLong) -> Self {
        let [param1, param2, param3, param4, param5, param6, param7] = c.params;
        Self {
            param1,
            param2,
            param3,
            param4,
            param5,
            param6,
            param7,
            command: c.command,
            target_system: c.target_system,
            target_component: c.target_component,
            confirmation: c.confirmation,
        }
    }
}

/// COMMAND_INT (75).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct CommandInt {
    /// System that should execute the command.
    pub target_system: u8,
    /// Component that should execute the command (0 for all).
    pub target_component: u8,
    /// MAV_FRAME of x, y, z.
    pub frame: MavFrame,
    /// The MAV_CMD number.
    pub command: u16,
    /// Unused (0).
    pub current: u8,
    /// Unused (0).
    pub autocontinue: u8,
    /// param1 .. param4.
    pub params: [f32; 4],
    /// param5: latitude * 1e7 or local x * 1e4.
    pub x: i32,
    /// param6: longitude * 1e7 or local y * 1e4.
    pub y: i32,
    /// param7.
    pub z: f32,
}

impl From<COMMAND_INT_DATA> for CommandInt {
    fn from(m: COMMAND_INT_DATA) -> Self {
        Self {
            target_system: m.target_system,
            target_component: m.target_component,
            frame: m.frame,
            command: m.command,
            current: m.current,
            autocontinue: m.autocontinue,
            params: [m.param1, m.param2, m.param3, m.param4],
            x: m.x,
            y: m.y,
            z: m.z,
        }
    }
}

impl From<CommandInt> for COMMAND_INT_DATA {
    fn from(c: CommandInt) -> Self {
        let [param1, param2, param3, param4] = c.params;
        Self {
            param1,
            param2,
            param3,
            param4,
            x: c.x,
            y: c.y,
            z: c.z,
            command: c.command,
            target_system: c.target_system,
            target_component: c.target_component,
            frame: c.frame,
            current: c.current,
            autocontinue: c.autocontinue,
        }
    }
}

/// MAV_RESULT values of a COMMAND_ACK: the five Windward answers by name, any other by its
/// generated value. Two results are equal when their numbers are.
#[derive(Debug, Clone, Copy)]
pub enum CommandResult {
    /// MAV_RESULT_ACCEPTED (0): valid and executed.
    Accepted,
    /// MAV_RESULT_TEMPORARILY_REJECTED (1): valid, but not now (e.g. a queue is full).
    TemporarilyRejected,
    /// MAV_RESULT_DENIED (2): invalid parameters or not allowed (e.g. unsigned).
    Denied,
    /// MAV_RESULT_UNSUPPORTED (3): unknown command.
    Unsupported,
    /// MAV_RESULT_FAILED (4): valid, but execution failed.
    Failed,
    /// Another MAV_RESULT.
    Other(MavResult),
}

impl From<MavResult> for CommandResult {
    fn from(r: MavResult) -> Self {
        match r {
            MavResult::MAV_RESULT_ACCEPTED => Self::Accepted,
            MavResult::MAV_RESULT_TEMPORARILY_REJECTED => Self::TemporarilyRejected,
            MavResult::MAV_RESULT_DENIED => Self::Denied,
            MavResult::MAV_RESULT_UNSUPPORTED => Self::Unsupported,
            MavResult::MAV_RESULT_FAILED => Self::Failed,
            other => Self::Other(other),
        }
    }
}

impl From<CommandResult> for MavResult {
    fn from(r: CommandResult) -> Self {
        match r {
            CommandResult::Accepted => Self::MAV_RESULT_ACCEPTED,
            CommandResult::TemporarilyRejected => Self::MAV_RESULT_TEMPORARILY_REJECTED,
            CommandResult::Denied => Self::MAV_RESULT_DENIED,
            CommandResult::Unsupported => Self::MAV_RESULT_UNSUPPORTED,
            CommandResult::Failed => Self::MAV_RESULT_FAILED,
            CommandResult::Other(other) => other,
        }
    }
}

impl PartialEq for CommandResult {
    fn eq(&self, other: &Self) -> bool {
        self.code() == other.code()
    }
}

impl Eq for CommandResult {}

impl std::hash::Hash for CommandResult {
    fn hash<H: std::hash::Hasher>(&self, state: &mut H) {
        self.code().hash(state);
    }
}

impl CommandResult {
    /// The MAV_RESULT number.
    pub fn code(self) -> u8 {
        MavResult::from(self) as u8
    }
}

/// COMMAND_ACK (77), with its MAVLink 2 extension fields.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CommandAck {
    /// The MAV_CMD number acknowledged.
    pub command: u16,
    /// The result.
    pub result: CommandResult,
    /// Progress percentage (extension), 0 when unused.
    pub progress: u8,
    /// Additional result information (extension).
    pub result_param2: i32,
    /// System that sent the command (extension).
    pub target_system: u8,
    /// Component that sent the command (extension).
    pub target_component: u8,
}

impl CommandAck {
    /// An acknowledgement of `command` from (`target_system`, `target_component`).
    pub fn new(
        command: u16,
        result: CommandResult,
        target_system: u8,
        target_component: u8,
    ) -> Self {
        Self {
            command,
            result,
            progress: 0,
            result_param2: 0,
            target_system,
            target_component,
        }
    }
}

impl From<COMMAND_ACK_DATA> for CommandAck {
    fn from(m: COMMAND_ACK_DATA) -> Self {
        Self {
            command: m.command,
            result: m.result.into(),
            progress: m.progress,
            result_param2: m.result_param2,
            target_system: m.target_system,
            target_component: m.target_component,
        }
    }
}

impl From<CommandAck> for COMMAND_ACK_DATA {
    fn from(a: CommandAck) -> Self {
        Self {
            command: a.command,
            result: a.result.into(),
            progress: a.progress,
            result_param2: a.result_param2,
            target_system: a.target_system,
            target_component: a.target_component,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dialect::{DecodeError, Message};

    #[test]
    fn command_numbers_are_the_xml_ones() {
        // The numbers of assets/mavlink/windward.xml and common.xml, read through the generator.
        assert_eq!(MAV_CMD_WINDWARD_TACK_NOW, 44100);
        assert_eq!(MAV_CMD_WINDWARD_RESET_SELECTOR, 44101);
        assert_eq!(MAV_CMD_DO_SET_MODE, 176);
        assert_eq!(MAV_CMD_MISSION_START, 300);
        assert_eq!(command_name(44100), Some(MavCmd::MAV_CMD_WINDWARD_TACK_NOW));
        assert_eq!(command_name(43999), None);
    }

    #[test]
    fn command_long_round_trips() {
        let c = CommandLong {
            target_system: 1,
            target_component: 1,
            command: MAV_CMD_WINDWARD_TACK_NOW,
            confirmation: 2,
            params: [1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0],
        };
        let bytes = Message::CommandLong(c).encode();
        assert_eq!(Message::decode(76, &bytes), Ok(Message::CommandLong(c)));
    }

    #[test]
    fn an_unknown_command_decodes_with_its_number() {
        for id in [75, 76] {
            let m = if id == 76 {
                Message::CommandLong(CommandLong {
                    command: 43999,
                    ..CommandLong::default()
                })
            } else {
                Message::CommandInt(CommandInt {
                    command: 43999,
                    ..CommandInt::default()
                })
            };
            assert_eq!(Message::decode(id, &m.encode()), Ok(m));
        }
        let ack = Message::CommandAck(CommandAck::new(43999, CommandResult::Unsupported, 255, 190));
        assert_eq!(Message::decode(77, &ack.encode()), Ok(ack));
    }

    #[test]
    fn truncated_payload_reads_zeros() {
        let Ok(Message::CommandAck(ack)) = Message::decode(77, &[0x45, 0xac]) else {
            panic!("an ack")
        };
        assert_eq!(ack.command, MAV_CMD_WINDWARD_RESET_SELECTOR);
        assert_eq!(ack.result, CommandResult::Accepted);
    }

    #[test]
    fn other_results_pass_through_and_bad_ones_are_refused() {
        let Ok(Message::CommandAck(ack)) = Message::decode(77, &[176, 0, 5]) else {
            panic!("an ack")
        };
        assert_eq!(
            ack.result,
            CommandResult::Other(MavResult::MAV_RESULT_IN_PROGRESS)
        );
        assert_eq!(ack.result.code(), 5);
        assert!(matches!(
            Message::decode(77, &[176, 0, 200]),
            Err(DecodeError::InvalidEnum { value: 200, .. })
        ));
    }
}
