//! The Windward dialect: MAVLink `common` (from the `mavlink` crate) plus Windward's messages
//! (`assets/mavlink/windward.xml`, documented in `assets/mavlink/README.md`).
//!
//! [`Message`] is one decoded payload. Three common messages whose command field the `mavlink`
//! crate would refuse for unknown command numbers (COMMAND_LONG, COMMAND_INT, COMMAND_ACK) are
//! coded in [`command`], with the command as a plain `u16`; Windward's messages and WIND are
//! coded in [`windward`]; every other common message goes through `mavlink::dialects::common`.

pub mod command;
pub mod windward;
mod wire;

use mavlink::dialects::common::MavMessage;
use mavlink::{MavlinkVersion, Message as _};

pub use command::{CommandAck, CommandInt, CommandLong, CommandResult};
pub use windward::{
    Control, HelmState, Procedure, SailingState, TackEvent, TackEventKind, TaskKind, Wind,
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
    /// Another error from the `mavlink` crate's decoder.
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
    /// The message id.
    pub fn id(&self) -> u32 {
        match self {
            Self::Common(m) => m.message_id(),
            Self::CommandLong(_) => CommandLong::ID,
            Self::CommandInt(_) => CommandInt::ID,
            Self::CommandAck(_) => CommandAck::ID,
            Self::Wind(_) => windward::WIND_ID,
            Self::Procedure(_) => windward::WINDWARD_PROCEDURE_ID,
            Self::TackEvent(_) => windward::WINDWARD_TACK_EVENT_ID,
            Self::SailingState(_) => windward::WINDWARD_SAILING_STATE_ID,
        }
    }

    /// The message name as the XML spells it.
    pub fn name(&self) -> &'static str {
        match self {
            Self::Common(m) => m.message_name(),
            Self::CommandLong(_) => "COMMAND_LONG",
            Self::CommandInt(_) => "COMMAND_INT",
            Self::CommandAck(_) => "COMMAND_ACK",
            Self::Wind(_) => "WIND",
            Self::Procedure(_) => "WINDWARD_PROCEDURE",
            Self::TackEvent(_) => "WINDWARD_TACK_EVENT",
            Self::SailingState(_) => "WINDWARD_SAILING_STATE",
        }
    }

    /// The payload, untruncated (the frame encoder drops trailing zeros for MAVLink 2).
    pub fn encode(&self) -> Vec<u8> {
        match self {
            Self::Common(m) => {
                let mut buf = [0u8; 255];
                let n = m.ser(MavlinkVersion::V2, &mut buf);
                buf[..n].to_vec()
            }
            Self::CommandLong(m) => m.encode(),
            Self::CommandInt(m) => m.encode(),
            Self::CommandAck(m) => m.encode(),
            Self::Wind(m) => m.encode(),
            Self::Procedure(m) => m.encode(),
            Self::TackEvent(m) => m.encode(),
            Self::SailingState(m) => m.encode(),
        }
    }

    /// Decodes the payload of message `id` (a MAVLink 2 payload may be truncated).
    pub fn decode(id: u32, payload: &[u8]) -> Result<Self, DecodeError> {
        Ok(match id {
            CommandLong::ID => Self::CommandLong(CommandLong::decode(payload)?),
            CommandInt::ID => Self::CommandInt(CommandInt::decode(payload)?),
            CommandAck::ID => Self::CommandAck(CommandAck::decode(payload)?),
            windward::WIND_ID => Self::Wind(Wind::decode(payload)?),
            windward::WINDWARD_PROCEDURE_ID => Self::Procedure(Procedure::decode(payload)?),
            windward::WINDWARD_TACK_EVENT_ID => Self::TackEvent(TackEvent::decode(payload)?),
            windward::WINDWARD_SAILING_STATE_ID => {
                Self::SailingState(SailingState::decode(payload)?)
            }
            _ => match MavMessage::parse(MavlinkVersion::V2, id, payload) {
                Ok(m) => Self::Common(Box::new(m)),
                Err(mavlink::error::ParserError::UnknownMessage { id }) => {
                    return Err(DecodeError::UnknownMessage(id));
                }
                Err(mavlink::error::ParserError::InvalidEnum { enum_type, value }) => {
                    return Err(DecodeError::InvalidEnum {
                        name: enum_type,
                        value,
                    });
                }
                Err(mavlink::error::ParserError::InvalidPayloadSize {
                    id,
                    maximum,
                    actual,
                }) => {
                    return Err(DecodeError::PayloadTooLong {
                        id,
                        max: maximum,
                        actual,
                    });
                }
                Err(e) => {
                    return Err(DecodeError::Invalid {
                        id,
                        reason: e.to_string(),
                    });
                }
            },
        })
    }
}

/// CRC_EXTRA of message `id`, or None when the dialect does not know the id.
pub fn crc_extra(id: u32) -> Option<u8> {
    match id {
        CommandLong::ID => Some(CommandLong::CRC_EXTRA),
        CommandInt::ID => Some(CommandInt::CRC_EXTRA),
        CommandAck::ID => Some(CommandAck::CRC_EXTRA),
        windward::WIND_ID => Some(Wind::CRC_EXTRA),
        windward::WINDWARD_PROCEDURE_ID => Some(Procedure::CRC_EXTRA),
        windward::WINDWARD_TACK_EVENT_ID => Some(TackEvent::CRC_EXTRA),
        windward::WINDWARD_SAILING_STATE_ID => Some(SailingState::CRC_EXTRA),
        _ => MavMessage::default_message_from_id(id).map(|_| MavMessage::extra_crc(id)),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use mavlink::dialects::common::{HEARTBEAT_DATA, MavAutopilot, MavModeFlag, MavState, MavType};

    #[test]
    fn known_and_unknown_ids() {
        assert_eq!(crc_extra(0), Some(50));
        assert_eq!(crc_extra(76), Some(152));
        assert_eq!(crc_extra(44002), Some(228));
        assert_eq!(crc_extra(43999), None);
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
