//! What the console sends, as plain values ([`Outgoing`]), and the encoder that frames them.

use std::time::Duration;

use link::dialect::CommandLong;
use link::dialect::command::{
    MAV_CMD_DO_SET_MISSION_CURRENT, MAV_CMD_DO_SET_MODE, MAV_CMD_MISSION_START,
    MAV_CMD_WINDWARD_RESET_SELECTOR, MAV_CMD_WINDWARD_TACK_NOW,
};
use link::dialect::generated::{
    HEARTBEAT_DATA, MavAutopilot, MavMessage, MavModeFlag, MavParamType, MavState, MavType,
    PARAM_REQUEST_LIST_DATA, PARAM_SET_DATA, RC_CHANNELS_OVERRIDE_DATA,
};
use link::frame::{EncodeError, Header, encode_v2};
use link::signing::Signing;
use link::{Message, RcChannels, RoverMode};

/// The console's system id (255, as ground stations use).
pub const GCS_SYSTEM_ID: u8 = 255;
/// The console's component id (MAV_COMP_ID_MISSIONPLANNER).
pub const GCS_COMPONENT_ID: u8 = 190;

/// Pulse width of a centred rudder, us.
pub const RUDDER_CENTRE_US: u16 = 1500;
/// Shortest pulse (rudder full to port, sheet fully in), us.
pub const PULSE_MIN_US: u16 = 1000;
/// Longest pulse (rudder full to starboard, sheet fully out), us.
pub const PULSE_MAX_US: u16 = 2000;

/// One thing to send to the boat.
#[derive(Debug, Clone, PartialEq)]
pub enum Outgoing {
    /// The ground station's HEARTBEAT (1 Hz).
    Heartbeat,
    /// MAV_CMD_DO_SET_MODE with a Rover custom mode.
    SetMode(RoverMode),
    /// MAV_CMD_WINDWARD_TACK_NOW.
    TackNow,
    /// MAV_CMD_DO_SET_MISSION_CURRENT: jump to task n.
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

/// The raw value of an RC override field that releases `channel` (1-based) to the radio.
fn release(channel: u8) -> u16 {
    if channel <= 8 { 0 } else { 65534 }
}

/// The raw value of an RC override field that leaves `channel` alone.
fn ignore(channel: u8) -> u16 {
    if channel <= 8 { u16::MAX } else { 0 }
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
    /// The message, addressed to `target` (system, component), with the rudder and sheet on
    /// the channels `rc`.
    pub fn to_message(&self, target: (u8, u8), rc: RcChannels) -> Message {
        match self {
            Self::Heartbeat => MavMessage::HEARTBEAT(HEARTBEAT_DATA {
                custom_mode: 0,
                mavtype: MavType::MAV_TYPE_GCS,
                autopilot: MavAutopilot::MAV_AUTOPILOT_INVALID,
                base_mode: MavModeFlag::empty(),
                system_status: MavState::MAV_STATE_ACTIVE,
                mavlink_version: 3,
            })
            .into(),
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
            } => rc_override(target, rc, *rudder_us, *sheet_us),
            Self::RcRelease => rc_override(target, rc, release(rc.rudder), release(rc.sheet)),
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

fn rc_override(target: (u8, u8), rc: RcChannels, rudder: u16, sheet: u16) -> Message {
    let mut ch = [0u16; 18];
    for (i, c) in ch.iter_mut().enumerate() {
        *c = ignore(i as u8 + 1);
    }
    for (channel, v) in [(rc.rudder, rudder), (rc.sheet, sheet)] {
        if let Some(slot) = ch.get_mut(usize::from(channel).wrapping_sub(1)) {
            *slot = v;
        }
    }
    MavMessage::RC_CHANNELS_OVERRIDE(RC_CHANNELS_OVERRIDE_DATA {
        target_system: target.0,
        target_component: target.1,
        chan1_raw: ch[0],
        chan2_raw: ch[1],
        chan3_raw: ch[2],
        chan4_raw: ch[3],
        chan5_raw: ch[4],
        chan6_raw: ch[5],
        chan7_raw: ch[6],
        chan8_raw: ch[7],
        chan9_raw: ch[8],
        chan10_raw: ch[9],
        chan11_raw: ch[10],
        chan12_raw: ch[11],
        chan13_raw: ch[12],
        chan14_raw: ch[13],
        chan15_raw: ch[14],
        chan16_raw: ch[15],
        chan17_raw: ch[16],
        chan18_raw: ch[17],
    })
    .into()
}

/// Frames messages as the console: MAVLink 2, its own sequence numbers, signed when a key is
/// given.
#[derive(Debug)]
pub struct Encoder {
    seq: u8,
    signing: Option<Signing>,
}

impl Encoder {
    /// An encoder; `signing` signs every frame.
    pub fn new(signing: Option<Signing>) -> Self {
        Self { seq: 0, signing }
    }

    /// Whether frames are signed.
    pub fn signs(&self) -> bool {
        self.signing.is_some()
    }

    /// The frame of `msg`; `unix_now` is the wall clock (for signing timestamps).
    pub fn encode(&mut self, msg: &Message, unix_now: Duration) -> Result<Vec<u8>, EncodeError> {
        let header = Header {
            seq: self.seq,
            sysid: GCS_SYSTEM_ID,
            compid: GCS_COMPONENT_ID,
        };
        self.seq = self.seq.wrapping_add(1);
        let payload = msg.encode();
        match &mut self.signing {
            None => encode_v2(header, msg.id(), &payload, None),
            Some(s) => {
                let mut sign = |part: &[u8]| s.sign(unix_now, part);
                encode_v2(header, msg.id(), &payload, Some(&mut sign))
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use link::FrameParser;

    fn round_trip(o: &Outgoing) -> Message {
        let mut e = Encoder::new(None);
        let bytes = e
            .encode(&o.to_message((1, 1), RcChannels::default()), Duration::ZERO)
            .expect("frames");
        let mut p = FrameParser::new();
        let frames = p.parse_all(&bytes);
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
        let m = round_trip(&Outgoing::RcOverride {
            rudder_us: 1700,
            sheet_us: 1200,
        });
        let Message::Common(c) = m else {
            panic!("common")
        };
        let MavMessage::RC_CHANNELS_OVERRIDE(rc) = *c else {
            panic!("rc")
        };
        assert_eq!(
            (rc.chan1_raw, rc.chan2_raw, rc.chan3_raw, rc.chan9_raw),
            (1700, u16::MAX, 1200, 0)
        );
        let Message::Common(c) = round_trip(&Outgoing::RcRelease) else {
            panic!("common")
        };
        let MavMessage::RC_CHANNELS_OVERRIDE(rc) = *c else {
            panic!("rc")
        };
        assert_eq!((rc.chan1_raw, rc.chan3_raw), (0, 0));
    }

    #[test]
    fn param_set_names_the_parameter() {
        let m = round_trip(&Outgoing::ParamSet {
            name: "TACK_TIMEOUT".into(),
            value: 25.0,
            ty: 9,
        });
        let Message::Common(c) = m else {
            panic!("common")
        };
        let MavMessage::PARAM_SET(p) = *c else {
            panic!("param set")
        };
        assert_eq!(p.param_id.to_str().unwrap_or_default(), "TACK_TIMEOUT");
        assert_eq!(p.param_value, 25.0);
    }

    #[test]
    fn heartbeat_is_a_gcs() {
        let Message::Common(c) = round_trip(&Outgoing::Heartbeat) else {
            panic!("common")
        };
        let MavMessage::HEARTBEAT(h) = *c else {
            panic!("heartbeat")
        };
        assert_eq!(h.mavtype, MavType::MAV_TYPE_GCS);
    }
}
