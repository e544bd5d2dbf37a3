//! COMMAND_LONG, COMMAND_INT and COMMAND_ACK with the command as a plain number.
//!
//! The `mavlink` crate decodes the command field into its `MavCmd` enum and refuses ids it does
//! not know, such as Windward's own commands (44100+), so these three are coded here.

use super::DecodeError;
use super::wire::{Reader, Writer};
use crate::crc::{FieldSpec, crc_extra};

/// MAV_CMD_DO_SET_MODE: param1 base mode, param2 custom mode.
pub const MAV_CMD_DO_SET_MODE: u16 = 176;
/// MAV_CMD_DO_SET_MISSION_CURRENT: param1 the mission item (task) to jump to.
pub const MAV_CMD_DO_SET_MISSION_CURRENT: u16 = 224;
/// MAV_CMD_MISSION_START: start (restart) the mission from its first item.
pub const MAV_CMD_MISSION_START: u16 = 300;
/// MAV_CMD_REQUEST_MESSAGE: param1 the id of a message to send once.
pub const MAV_CMD_REQUEST_MESSAGE: u16 = 512;
/// MAV_CMD_WINDWARD_TACK_NOW (Windward dialect): change tack now.
pub const MAV_CMD_WINDWARD_TACK_NOW: u16 = 44100;
/// MAV_CMD_WINDWARD_RESET_SELECTOR (Windward dialect): forget the selector's statistics.
pub const MAV_CMD_WINDWARD_RESET_SELECTOR: u16 = 44101;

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

impl CommandLong {
    /// Message id.
    pub const ID: u32 = 76;
    /// Untruncated payload length.
    pub const LEN: usize = 33;
    /// CRC_EXTRA (152).
    pub const CRC_EXTRA: u8 = crc_extra(
        "COMMAND_LONG",
        &[
            FieldSpec {
                ty: "float",
                name: "param1",
                array_len: 0,
            },
            FieldSpec {
                ty: "float",
                name: "param2",
                array_len: 0,
            },
            FieldSpec {
                ty: "float",
                name: "param3",
                array_len: 0,
            },
            FieldSpec {
                ty: "float",
                name: "param4",
                array_len: 0,
            },
            FieldSpec {
                ty: "float",
                name: "param5",
                array_len: 0,
            },
            FieldSpec {
                ty: "float",
                name: "param6",
                array_len: 0,
            },
            FieldSpec {
                ty: "float",
                name: "param7",
                array_len: 0,
            },
            FieldSpec {
                ty: "uint16_t",
                name: "command",
                array_len: 0,
            },
            FieldSpec {
                ty: "uint8_t",
                name: "target_system",
                array_len: 0,
            },
            FieldSpec {
                ty: "uint8_t",
                name: "target_component",
                array_len: 0,
            },
            FieldSpec {
                ty: "uint8_t",
                name: "confirmation",
                array_len: 0,
            },
        ],
    );

    /// Payload bytes (untruncated).
    pub fn encode(&self) -> Vec<u8> {
        let mut w = Writer::with_capacity(Self::LEN);
        for p in self.params {
            w.f32(p);
        }
        w.u16(self.command)
            .u8(self.target_system)
            .u8(self.target_component)
            .u8(self.confirmation);
        w.buf
    }

    /// Decodes a payload.
    pub fn decode(payload: &[u8]) -> Result<Self, DecodeError> {
        check_len(Self::ID, payload, Self::LEN)?;
        let mut r = Reader::new(payload);
        let mut params = [0f32; 7];
        for p in &mut params {
            *p = r.f32();
        }
        Ok(Self {
            params,
            command: r.u16(),
            target_system: r.u8(),
            target_component: r.u8(),
            confirmation: r.u8(),
        })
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
    pub frame: u8,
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

impl CommandInt {
    /// Message id.
    pub const ID: u32 = 75;
    /// Untruncated payload length.
    pub const LEN: usize = 35;
    /// CRC_EXTRA (158).
    pub const CRC_EXTRA: u8 = crc_extra(
        "COMMAND_INT",
        &[
            FieldSpec {
                ty: "float",
                name: "param1",
                array_len: 0,
            },
            FieldSpec {
                ty: "float",
                name: "param2",
                array_len: 0,
            },
            FieldSpec {
                ty: "float",
                name: "param3",
                array_len: 0,
            },
            FieldSpec {
                ty: "float",
                name: "param4",
                array_len: 0,
            },
            FieldSpec {
                ty: "int32_t",
                name: "x",
                array_len: 0,
            },
            FieldSpec {
                ty: "int32_t",
                name: "y",
                array_len: 0,
            },
            FieldSpec {
                ty: "float",
                name: "z",
                array_len: 0,
            },
            FieldSpec {
                ty: "uint16_t",
                name: "command",
                array_len: 0,
            },
            FieldSpec {
                ty: "uint8_t",
                name: "target_system",
                array_len: 0,
            },
            FieldSpec {
                ty: "uint8_t",
                name: "target_component",
                array_len: 0,
            },
            FieldSpec {
                ty: "uint8_t",
                name: "frame",
                array_len: 0,
            },
            FieldSpec {
                ty: "uint8_t",
                name: "current",
                array_len: 0,
            },
            FieldSpec {
                ty: "uint8_t",
                name: "autocontinue",
                array_len: 0,
            },
        ],
    );

    /// Payload bytes (untruncated).
    pub fn encode(&self) -> Vec<u8> {
        let mut w = Writer::with_capacity(Self::LEN);
        for p in self.params {
            w.f32(p);
        }
        w.i32(self.x)
            .i32(self.y)
            .f32(self.z)
            .u16(self.command)
            .u8(self.target_system)
            .u8(self.target_component)
            .u8(self.frame)
            .u8(self.current)
            .u8(self.autocontinue);
        w.buf
    }

    /// Decodes a payload.
    pub fn decode(payload: &[u8]) -> Result<Self, DecodeError> {
        check_len(Self::ID, payload, Self::LEN)?;
        let mut r = Reader::new(payload);
        let mut params = [0f32; 4];
        for p in &mut params {
            *p = r.f32();
        }
        Ok(Self {
            params,
            x: r.i32(),
            y: r.i32(),
            z: r.f32(),
            command: r.u16(),
            target_system: r.u8(),
            target_component: r.u8(),
            frame: r.u8(),
            current: r.u8(),
            autocontinue: r.u8(),
        })
    }
}

/// MAV_RESULT values of a COMMAND_ACK.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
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
    /// Another MAV_RESULT number.
    Other(u8),
}

impl CommandResult {
    /// The MAV_RESULT number.
    pub fn code(self) -> u8 {
        match self {
            Self::Accepted => 0,
            Self::TemporarilyRejected => 1,
            Self::Denied => 2,
            Self::Unsupported => 3,
            Self::Failed => 4,
            Self::Other(n) => n,
        }
    }

    /// From a MAV_RESULT number.
    pub fn from_code(code: u8) -> Self {
        match code {
            0 => Self::Accepted,
            1 => Self::TemporarilyRejected,
            2 => Self::Denied,
            3 => Self::Unsupported,
            4 => Self::Failed,
            n => Self::Other(n),
        }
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
    /// Message id.
    pub const ID: u32 = 77;
    /// Untruncated payload length, extensions included.
    pub const LEN: usize = 10;
    /// CRC_EXTRA (143): extension fields do not enter it.
    pub const CRC_EXTRA: u8 = crc_extra(
        "COMMAND_ACK",
        &[
            FieldSpec {
                ty: "uint16_t",
                name: "command",
                array_len: 0,
            },
            FieldSpec {
                ty: "uint8_t",
                name: "result",
                array_len: 0,
            },
        ],
    );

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

    /// Payload bytes (untruncated).
    pub fn encode(&self) -> Vec<u8> {
        let mut w = Writer::with_capacity(Self::LEN);
        w.u16(self.command)
            .u8(self.result.code())
            .u8(self.progress)
            .i32(self.result_param2)
            .u8(self.target_system)
            .u8(self.target_component);
        w.buf
    }

    /// Decodes a payload.
    pub fn decode(payload: &[u8]) -> Result<Self, DecodeError> {
        check_len(Self::ID, payload, Self::LEN)?;
        let mut r = Reader::new(payload);
        Ok(Self {
            command: r.u16(),
            result: CommandResult::from_code(r.u8()),
            progress: r.u8(),
            result_param2: r.i32(),
            target_system: r.u8(),
            target_component: r.u8(),
        })
    }
}

pub(crate) fn check_len(id: u32, payload: &[u8], max: usize) -> Result<(), DecodeError> {
    if payload.len() > max {
        Err(DecodeError::PayloadTooLong {
            id,
            max,
            actual: payload.len(),
        })
    } else {
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn crc_extras_match_the_mavlink_definitions() {
        assert_eq!(CommandLong::CRC_EXTRA, 152);
        assert_eq!(CommandInt::CRC_EXTRA, 158);
        assert_eq!(CommandAck::CRC_EXTRA, 143);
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
        let bytes = c.encode();
        assert_eq!(bytes.len(), CommandLong::LEN);
        assert_eq!(CommandLong::decode(&bytes), Ok(c));
    }

    #[test]
    fn truncated_payload_reads_zeros() {
        let ack = CommandAck::decode(&[0x45, 0xac]).expect("decodes");
        assert_eq!(ack.command, MAV_CMD_WINDWARD_RESET_SELECTOR);
        assert_eq!(ack.result, CommandResult::Accepted);
    }
}
