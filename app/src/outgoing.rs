//! What the console sends, as plain values ([`Outgoing`]), and the messages they are. The
//! link's [`Connection`] frames them ([`connection`]).

use contract::modes::RoverMode;
use link::Connection;
use link::dialect::CommandLong;
use link::dialect::command::{
    MAV_CMD_DO_SET_MISSION_CURRENT, MAV_CMD_DO_SET_MODE, MAV_CMD_MISSION_START,
    MAV_CMD_WINDWARD_RESET_SELECTOR, MAV_CMD_WINDWARD_TACK_NOW,
};
use link::dialect::generated::{
    MavMessage, MavModeFlag, MavParamType, PARAM_REQUEST_LIST_DATA, PARAM_SET_DATA,
};
use link::rc::ChannelField;
use link::rc::mapping::{override_fields, override_message};
use link::signing::Signing;
use link::{Message, RcChannels};

/// The console's system id (255, as ground stations use).
pub const GCS_SYSTEM_ID: u8 = 255;
/// The component id of a console built without a choice (MAV_COMP_ID_MISSIONPLANNER): the
/// tests' and the benches'. `windward connect` and `sim` pick their own ([`pick_component`]).
pub const GCS_COMPONENT_ID: u8 = 190;
/// The range a console picks its component id from: MAV_COMP_ID_USER1 ..= MAV_COMP_ID_USER75,
/// the ids MAVLink leaves to privately managed components, so none is a standard one.
pub const COMPONENT_RANGE: std::ops::RangeInclusive<u8> = 25..=99;

/// A component id for a console, from `seed` (the process id and the start time): two
/// consoles on one boat then send with different ids, and each knows its acknowledgements.
pub fn pick_component(seed: u64) -> u8 {
    // SplitMix64's finaliser: nearby seeds (two consoles started together) spread apart.
    let mut z = seed.wrapping_add(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^= z >> 31;
    let span = u64::from(COMPONENT_RANGE.end() - COMPONENT_RANGE.start()) + 1;
    COMPONENT_RANGE.start() + (z % span) as u8
}

/// The console's end of the link: its ids (system, component), its sequence numbers, signed
/// when `signing` is given.
pub fn connection(ids: (u8, u8), signing: Option<Signing>) -> Connection {
    Connection::new(ids.0, ids.1, signing)
}

/// One thing to send to the boat.
#[derive(Debug, Clone, PartialEq)]
pub enum Outgoing {
    /// The ground station's HEARTBEAT (1 Hz).
    Heartbeat,
    /// MAV_CMD_DO_SET_MODE with a Rover custom mode.
    SetMode(RoverMode),
    /// MAV_CMD_WINDWARD_TACK_NOW.
    TackNow,
    /// MAV_CMD_DO_SET_MISSION_CURRENT: jump to the task that starts at this MISSION item.
    JumpToTask(u16),
    /// MAV_CMD_MISSION_START from the first task.
    RestartMission,
    /// MAV_CMD_WINDWARD_RESET_SELECTOR.
    ResetSelector,
    /// RC_CHANNELS_OVERRIDE of the rudder and sheet channels.
    RcOverride {
        /// Rudder pulse, us.
        rudder_us: u16,
        /// Sheet pulse, us.
        sheet_us: u16,
    },
    /// RC_CHANNELS_OVERRIDE releasing the rudder and sheet channels to the radio.
    RcRelease,
    /// PARAM_REQUEST_LIST.
    ParamRequestList,
    /// A message of the mission protocol (the mission client's, already addressed).
    Mission(Box<MavMessage>),
    /// PARAM_SET.
    ParamSet {
        /// Name (at most 16 characters).
        name: String,
        /// Value.
        value: f32,
        /// MAV_PARAM_TYPE number.
        ty: u8,
    },
}

fn command(target: (u8, u8), command: u16, p1: f32, p2: f32) -> Message {
    Message::CommandLong(CommandLong {
        target_system: target.0,
        target_component: target.1,
        command,
        confirmation: 0,
        params: [p1, p2, 0.0, 0.0, 0.0, 0.0, 0.0],
    })
}

impl Outgoing {
    /// The MAV_CMD it sends, for the commands a COMMAND_ACK answers.
    pub fn command(&self) -> Option<u16> {
        match self {
            Self::SetMode(_) => Some(MAV_CMD_DO_SET_MODE),
            Self::TackNow => Some(MAV_CMD_WINDWARD_TACK_NOW),
            Self::JumpToTask(_) => Some(MAV_CMD_DO_SET_MISSION_CURRENT),
            Self::RestartMission => Some(MAV_CMD_MISSION_START),
            Self::ResetSelector => Some(MAV_CMD_WINDWARD_RESET_SELECTOR),
            _ => None,
        }
    }

    /// The message, addressed to `target` (system, component), with the rudder and sheet on
    /// the channels `rc`.
    pub fn to_message(&self, target: (u8, u8), rc: RcChannels) -> Message {
        match self {
            Self::Heartbeat => link::connection::gcs_heartbeat(),
            Self::SetMode(m) => command(
                target,
                MAV_CMD_DO_SET_MODE,
                f32::from(MavModeFlag::MAV_MODE_FLAG_CUSTOM_MODE_ENABLED.bits()),
                m.custom_mode() as f32,
            ),
            Self::TackNow => command(target, MAV_CMD_WINDWARD_TACK_NOW, 0.0, 0.0),
            Self::JumpToTask(n) => {
                command(target, MAV_CMD_DO_SET_MISSION_CURRENT, f32::from(*n), 0.0)
            }
            Self::RestartMission => command(target, MAV_CMD_MISSION_START, 0.0, 0.0),
            Self::ResetSelector => command(target, MAV_CMD_WINDWARD_RESET_SELECTOR, 0.0, 0.0),
            Self::RcOverride {
                rudder_us,
                sheet_us,
            } => rc_override(
                target,
                rc,
                ChannelField::Pulse(*rudder_us),
                ChannelField::Pulse(*sheet_us),
            ),
            Self::RcRelease => {
                rc_override(target, rc, ChannelField::Release, ChannelField::Release)
            }
            Self::Mission(m) => Message::from((**m).clone()),
            Self::ParamRequestList => MavMessage::PARAM_REQUEST_LIST(PARAM_REQUEST_LIST_DATA {
                target_system: target.0,
                target_component: target.1,
            })
            .into(),
            Self::ParamSet { name, value, ty } => MavMessage::PARAM_SET(PARAM_SET_DATA {
                param_value: *value,
                target_system: target.0,
                target_component: target.1,
                param_id: name.as_str().into(),
                param_type: param_type(*ty),
            })
            .into(),
        }
    }
}

/// MAV_PARAM_TYPE from its number (REAL32 for unknown numbers).
pub fn param_type(code: u8) -> MavParamType {
    match code {
        1 => MavParamType::MAV_PARAM_TYPE_UINT8,
        2 => MavParamType::MAV_PARAM_TYPE_INT8,
        3 => MavParamType::MAV_PARAM_TYPE_UINT16,
        4 => MavParamType::MAV_PARAM_TYPE_INT16,
        5 => MavParamType::MAV_PARAM_TYPE_UINT32,
        6 => MavParamType::MAV_PARAM_TYPE_INT32,
        _ => MavParamType::MAV_PARAM_TYPE_REAL32,
    }
}

fn rc_override(
    target: (u8, u8),
    rc: RcChannels,
    rudder: ChannelField,
    sheet: ChannelField,
) -> Message {
    MavMessage::RC_CHANNELS_OVERRIDE(override_message(target, override_fields(rc, rudder, sheet)))
        .into()
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::time::Duration;

    fn round_trip(o: &Outgoing) -> Message {
        let bytes = connection((GCS_SYSTEM_ID, GCS_COMPONENT_ID), None)
            .send(&o.to_message((1, 1), RcChannels::default()), Duration::ZERO)
            .expect("frames");
        let frames = link::FrameParser::new().parse_all(&bytes);
        assert_eq!(frames.len(), 1);
        let f = frames
            .into_iter()
            .next()
            .and_then(Result::ok)
            .expect("one frame");
        assert_eq!(
            (f.header.sysid, f.header.compid),
            (GCS_SYSTEM_ID, GCS_COMPONENT_ID)
        );
        f.message().expect("decodes")
    }

    /// The common message `o` is sent as.
    fn common_round_trip(o: &Outgoing) -> MavMessage {
        match round_trip(o) {
            Message::Common(c) => *c,
            other => panic!("a common message: {other:?}"),
        }
    }

    #[test]
    fn set_mode_carries_the_custom_mode() {
        let Message::CommandLong(c) = round_trip(&Outgoing::SetMode(RoverMode::Auto)) else {
            panic!("command long")
        };
        assert_eq!(c.command, MAV_CMD_DO_SET_MODE);
        assert_eq!(c.params[1], 10.0);
        assert_eq!(
            link::uplink::command_from(c.command, c.params[0], c.params[1]),
            Ok(link::Command::SetMode(RoverMode::Auto))
        );
    }

    #[test]
    fn windward_commands_decode_as_the_boat_reads_them() {
        for (o, want) in [
            (Outgoing::TackNow, link::Command::TackNow),
            (Outgoing::ResetSelector, link::Command::ResetSelector),
            (Outgoing::RestartMission, link::Command::RestartMission),
            (Outgoing::JumpToTask(3), link::Command::JumpToTask(3)),
        ] {
            let Message::CommandLong(c) = round_trip(&o) else {
                panic!("command long")
            };
            assert_eq!(
                link::uplink::command_from(c.command, c.params[0], c.params[1]),
                Ok(want)
            );
        }
    }

    #[test]
    fn rc_override_on_rudder_and_sheet_channels() {
        let m = common_round_trip(&Outgoing::RcOverride {
            rudder_us: 1700,
            sheet_us: 1200,
        });
        let MavMessage::RC_CHANNELS_OVERRIDE(rc) = m else {
            panic!("rc")
        };
        assert_eq!(
            (rc.chan1_raw, rc.chan2_raw, rc.chan3_raw, rc.chan9_raw),
            (1700, u16::MAX, 1200, 0)
        );
        let MavMessage::RC_CHANNELS_OVERRIDE(rc) = common_round_trip(&Outgoing::RcRelease) else {
            panic!("rc")
        };
        assert_eq!((rc.chan1_raw, rc.chan3_raw), (0, 0));
    }

    #[test]
    fn param_set_names_the_parameter() {
        let m = common_round_trip(&Outgoing::ParamSet {
            name: "TACK_TIMEOUT".into(),
            value: 25.0,
            ty: 9,
        });
        let MavMessage::PARAM_SET(p) = m else {
            panic!("param set")
        };
        assert_eq!(p.param_id.to_str().unwrap_or_default(), "TACK_TIMEOUT");
        assert_eq!(p.param_value, 25.0);
    }

    #[test]
    fn components_are_user_ids_and_spread() {
        let ids: std::collections::BTreeSet<u8> = (0..40u64)
            .map(|i| pick_component(1_765_000_000 + i))
            .collect();
        assert!(ids.iter().all(|c| COMPONENT_RANGE.contains(c)));
        assert!(ids.len() > 20, "{ids:?}");
        assert_ne!(pick_component(1000), pick_component(1001));
    }

    #[test]
    fn heartbeat_is_a_gcs() {
        let MavMessage::HEARTBEAT(h) = common_round_trip(&Outgoing::Heartbeat) else {
            panic!("heartbeat")
        };
        assert_eq!(h.mavtype, link::dialect::generated::MavType::MAV_TYPE_GCS);
    }
}
