//! The Windward dialect: `assets/mavlink/windward.xml`, which includes MAVLink's `common.xml`,
//! generated at build time by the `mavlink` crate's own generator (`link/build.rs`).
//!
//! [`generated`] holds every message and enum of the XML (all of common: the mission protocol,
//! AUTOPILOT_VERSION, message intervals, ...), with their CRC_EXTRA; nothing of the wire is
//! written by hand. [`Message`] is one decoded payload: a common message as generated, or one
//! of Windward's messages and the three command messages as the plain Rust types of
//! [`windward`] and [`command`] (strings, `Option<Tack>`, the command as a number, so that a
//! command the dialect does not know is still answered).

pub mod command;
pub mod windward;

include!(concat!(env!("OUT_DIR"), "/dialect.rs"));

pub use generated::MavMessage;
use generated::{
    COMMAND_ACK_DATA, COMMAND_INT_DATA, COMMAND_LONG_DATA, WIND_DATA, WINDWARD_PROCEDURE_DATA,
    WINDWARD_SAILING_STATE_DATA, WINDWARD_TACK_EVENT_DATA,
};
use mavlink_core::{MavlinkVersion, Message as _, MessageData as _};

pub use command::{CommandAck, CommandInt, CommandLong, CommandResult};
pub use windward::{
    Control, HelmState, Procedure, SailingState, Strategy, TackEvent, TackEventKind, TackOrigin,
    TaskKind, Wind,
};

/// Why a payload could not be decoded.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum DecodeError {
    /// The message id is not in the dialect.
    #[error("unknown message id {0}")]
    UnknownMessage(u32),
    /// The payload is longer than the message definition allows.
    #[error("message {id}: payload of {actual} bytes, at most {max} allowed")]
    PayloadTooLong {
        /// Message id.
        id: u32,
        /// Longest payload allowed.
        max: usize,
        /// Length received.
        actual: usize,
    },
    /// An enum field holds a value its enum does not have.
    #[error("{name}: no value {value}")]
    InvalidEnum {
        /// The enum's name.
        name: &'static str,
        /// The value received.
        value: u64,
    },
    /// Another error from the generated decoder.
    #[error("message {id}: {reason}")]
    Invalid {
        /// Message id.
        id: u32,
        /// The decoder's description.
        reason: String,
    },
}

/// One MAVLink message of the Windward dialect.
#[derive(Debug, Clone, PartialEq)]
pub enum Message {
    /// A common message other than the three below.
    Common(Box<MavMessage>),
    /// COMMAND_LONG (76).
    CommandLong(CommandLong),
    /// COMMAND_INT (75).
    CommandInt(CommandInt),
    /// COMMAND_ACK (77).
    CommandAck(CommandAck),
    /// WIND (168).
    Wind(Wind),
    /// WINDWARD_PROCEDURE (44000).
    Procedure(Procedure),
    /// WINDWARD_TACK_EVENT (44001).
    TackEvent(TackEvent),
    /// WINDWARD_SAILING_STATE (44002).
    SailingState(SailingState),
}

impl From<MavMessage> for Message {
    fn from(m: MavMessage) -> Self {
        Self::Common(Box::new(m))
    }
}

impl Message {
    /// This message as the generated dialect has it.
    pub fn to_generated(&self) -> MavMessage {
        match self {
            Self::Common(m) => m.as_ref().clone(),
            Self::CommandLong(m) => MavMessage::COMMAND_LONG((*m).into()),
            Self::CommandInt(m) => MavMessage::COMMAND_INT((*m).into()),
            Self::CommandAck(m) => MavMessage::COMMAND_ACK((*m).into()),
            Self::Wind(m) => MavMessage::WIND(m.clone()),
            Self::Procedure(m) => MavMessage::WINDWARD_PROCEDURE(m.into()),
            Self::TackEvent(m) => MavMessage::WINDWARD_TACK_EVENT(m.into()),
            Self::SailingState(m) => MavMessage::WINDWARD_SAILING_STATE(m.into()),
        }
    }

    /// The message id.
    pub fn id(&self) -> u32 {
        match self {
            Self::Common(m) => m.message_id(),
            Self::CommandLong(_) => COMMAND_LONG_DATA::ID,
            Self::CommandInt(_) => COMMAND_INT_DATA::ID,
            Self::CommandAck(_) => COMMAND_ACK_DATA::ID,
            Self::Wind(_) => WIND_DATA::ID,
            Self::Procedure(_) => WINDWARD_PROCEDURE_DATA::ID,
            Self::TackEvent(_) => WINDWARD_TACK_EVENT_DATA::ID,
            Self::SailingState(_) => WINDWARD_SAILING_STATE_DATA::ID,
        }
    }

    /// The message name as the XML spells it.
    pub fn name(&self) -> &'static str {
        match self {
            Self::Common(m) => m.message_name(),
            Self::CommandLong(_) => COMMAND_LONG_DATA::NAME,
            Self::CommandInt(_) => COMMAND_INT_DATA::NAME,
            Self::CommandAck(_) => COMMAND_ACK_DATA::NAME,
            Self::Wind(_) => WIND_DATA::NAME,
            Self::Procedure(_) => WINDWARD_PROCEDURE_DATA::NAME,
            Self::TackEvent(_) => WINDWARD_TACK_EVENT_DATA::NAME,
            Self::SailingState(_) => WINDWARD_SAILING_STATE_DATA::NAME,
        }
    }

    /// The payload as MAVLink 2 sends it (trailing zeros dropped; a receiver reads missing
    /// bytes as zeros).
    pub fn encode(&self) -> Vec<u8> {
        let mut buf = [0u8; 255];
        let n = match self {
            Self::Common(m) => m.ser(MavlinkVersion::V2, &mut buf),
            other => other.to_generated().ser(MavlinkVersion::V2, &mut buf),
        };
        buf[..n].to_vec()
    }

    /// Decodes the payload of message `id` (a MAVLink 2 payload may be truncated).
    pub fn decode(id: u32, payload: &[u8]) -> Result<Self, DecodeError> {
        let m = MavMessage::parse(MavlinkVersion::V2, id, payload)
            .map_err(|e| DecodeError::from_parser(id, e))?;
        Ok(match m {
            MavMessage::COMMAND_LONG(c) => Self::CommandLong(c.into()),
            MavMessage::COMMAND_INT(c) => Self::CommandInt(c.into()),
            MavMessage::COMMAND_ACK(c) => Self::CommandAck(c.into()),
            MavMessage::WIND(w) => Self::Wind(w),
            MavMessage::WINDWARD_PROCEDURE(p) => Self::Procedure(p.into()),
            MavMessage::WINDWARD_TACK_EVENT(e) => Self::TackEvent(e.into()),
            MavMessage::WINDWARD_SAILING_STATE(s) => Self::SailingState(s.into()),
            other => Self::Common(Box::new(other)),
        })
    }
}

impl DecodeError {
    fn from_parser(id: u32, e: mavlink_core::error::ParserError) -> Self {
        use mavlink_core::error::ParserError;
        match e {
            ParserError::UnknownMessage { id } => Self::UnknownMessage(id),
            ParserError::InvalidEnum { enum_type, value } => Self::InvalidEnum {
                name: enum_type,
                value,
            },
            ParserError::InvalidPayloadSize {
                id,
                maximum,
                actual,
            } => Self::PayloadTooLong {
                id,
                max: maximum,
                actual,
            },
            e => Self::Invalid {
                id,
                reason: e.to_string(),
            },
        }
    }
}

/// CRC_EXTRA of message `id`, or None when the dialect does not know the id.
pub fn crc_extra(id: u32) -> Option<u8> {
    MavMessage::default_message_from_id(id).map(|_| MavMessage::extra_crc(id))
}

#[cfg(test)]
mod tests {
    use super::*;
    use generated::{HEARTBEAT_DATA, MavAutopilot, MavModeFlag, MavState, MavType};

    #[test]
    fn known_and_unknown_ids() {
        for (id, crc) in [
            (0, Some(50)),
            (76, Some(152)),
            (44002, Some(228)),
            (43999, None),
        ] {
            assert_eq!(crc_extra(id), crc, "message {id}");
        }
    }

    #[test]
    fn common_messages_round_trip() {
        let hb = Message::from(MavMessage::HEARTBEAT(HEARTBEAT_DATA {
            custom_mode: 10,
            mavtype: MavType::MAV_TYPE_SURFACE_BOAT,
            autopilot: MavAutopilot::MAV_AUTOPILOT_ARDUPILOTMEGA,
            base_mode: MavModeFlag::MAV_MODE_FLAG_CUSTOM_MODE_ENABLED,
            system_status: MavState::MAV_STATE_ACTIVE,
            mavlink_version: 3,
        }));
        let bytes = hb.encode();
        assert_eq!(Message::decode(0, &bytes), Ok(hb));
    }

    #[test]
    fn unknown_id_is_reported() {
        assert_eq!(
            Message::decode(43999, &[1, 2]),
            Err(DecodeError::UnknownMessage(43999))
        );
    }
}
