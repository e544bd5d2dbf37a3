//! MAVLink's mission microservice (<https://mavlink.io/en/services/mission.html>), sans-IO:
//! messages and times in, messages to send and events out. No socket, no clock.
//!
//! - [`server`]: the boat's end. It serves downloads (MISSION_REQUEST_LIST -> MISSION_COUNT,
//!   MISSION_REQUEST_INT or the older MISSION_REQUEST -> MISSION_ITEM_INT, MISSION_ACK) from
//!   the items in force, and runs uploads (MISSION_COUNT -> MISSION_REQUEST_INT for each item,
//!   re-requested after [`ITEM_TIMEOUT`] up to [`RETRIES`] times, then MISSION_ACK
//!   OPERATION_CANCELLED). A complete upload, a MISSION_CLEAR_ALL, is handed to the owner to
//!   decide; the owner's verdict is the MISSION_ACK. One upload at a time per mission type: a
//!   second partner gets DENIED. A partial upload is never handed over.
//! - [`client`]: a ground station's end ([`client::MissionClient`]): download, upload and clear,
//!   each message resent after [`ITEM_TIMEOUT`] up to [`RETRIES`] times.
//!
//! The items are [`Item`]s (MISSION_ITEM_INT without its addressing), whatever they mean: the
//! mapping to Windward's missions ([`crate::mission::items`]) is not the protocol's business.

pub mod client;
pub mod server;

use std::time::Duration;

use crate::dialect::Message;
#[allow(deprecated)]
use crate::dialect::generated::{
    MISSION_ACK_DATA, MISSION_COUNT_DATA, MISSION_ITEM_DATA, MISSION_REQUEST_INT_DATA, MavMessage,
    MavMissionResult, MavMissionType,
};
pub use crate::mission::items::Item;
use crate::mission::items::{is_global, item_from_message};

/// How long either end waits for the next message of a transfer before it sends its last one
/// again (1.5 s, as QGroundControl waits).
pub const ITEM_TIMEOUT: Duration = Duration::from_millis(1500);

/// How many times either end sends a message again before it gives the transfer up (5).
pub const RETRIES: u32 = 5;

/// The mission types served: the mission, the fence and the rally points.
pub const MISSION_TYPES: [MavMissionType; 3] = [
    MavMissionType::MAV_MISSION_TYPE_MISSION,
    MavMissionType::MAV_MISSION_TYPE_FENCE,
    MavMissionType::MAV_MISSION_TYPE_RALLY,
];

/// The index of a mission type in [`MISSION_TYPES`] (None for MAV_MISSION_TYPE_ALL).
pub fn type_index(t: MavMissionType) -> Option<usize> {
    MISSION_TYPES.iter().position(|m| *m == t)
}

/// An old MISSION_ITEM (latitude and longitude in float degrees) as a MISSION_ITEM_INT
/// (degrees x 10^7), as ArduPilot converts it. Coordinates are converted only for the global
/// frames; elsewhere x and y are local metres or plain numbers, rounded.
#[allow(deprecated)]
pub fn item_from_float(m: &MISSION_ITEM_DATA) -> Item {
    let scale = if is_global(m.frame) { 1e7 } else { 1.0 };
    let int = |v: f32| (f64::from(v) * scale).round().clamp(-2.147e9, 2.147e9) as i32;
    item_from_message!(m, int(m.x), int(m.y))
}

/// `item` as an old MISSION_ITEM to (`sysid`, `compid`) (the answer to a MISSION_REQUEST).
#[allow(deprecated)]
pub fn item_to_float(sysid: u8, compid: u8, item: &Item) -> MISSION_ITEM_DATA {
    let scale = if is_global(item.frame) { 1e-7 } else { 1.0 };
    let float = |v: i32| (f64::from(v) * scale) as f32;
    let [param1, param2, param3, param4] = item.params;
    MISSION_ITEM_DATA {
        param1,
        param2,
        param3,
        param4,
        x: float(item.x),
        y: float(item.y),
        z: item.z,
        seq: item.seq,
        command: item.command,
        target_system: sysid,
        target_component: compid,
        frame: item.frame,
        current: u8::from(item.current),
        autocontinue: u8::from(item.autocontinue),
        mission_type: item.mission_type,
    }
}

/// The system a mission message is addressed to (None: no mission message).
pub fn target_of(m: &MavMessage) -> Option<u8> {
    #[allow(deprecated)]
    let target = match m {
        MavMessage::MISSION_REQUEST_LIST(m) => m.target_system,
        MavMessage::MISSION_REQUEST_INT(m) => m.target_system,
        MavMessage::MISSION_REQUEST(m) => m.target_system,
        MavMessage::MISSION_COUNT(m) => m.target_system,
        MavMessage::MISSION_ITEM_INT(m) => m.target_system,
        MavMessage::MISSION_ITEM(m) => m.target_system,
        MavMessage::MISSION_CLEAR_ALL(m) => m.target_system,
        MavMessage::MISSION_ACK(m) => m.target_system,
        _ => return None,
    };
    Some(target)
}

/// The answer frames a mission message costs the boat when it is a request to `system_id`
/// (None when it is no mission request to us): one each (a count, an item, a request, an
/// acknowledgement), so a download of n items costs n + 1 frames of the asker's budget. A
/// MISSION_ACK is answered by nothing and costs nothing.
pub fn request_cost(msg: &Message, system_id: u8) -> Option<usize> {
    let Message::Common(m) = msg else {
        return None;
    };
    if matches!(m.as_ref(), MavMessage::MISSION_ACK(_)) {
        return None;
    }
    target_of(m)
        .filter(|&t| t == 0 || t == system_id)
        .map(|_| 1)
}

/// A MISSION_ACK to (`sysid`, `compid`).
pub fn ack(sysid: u8, compid: u8, t: MavMissionType, result: MavMissionResult) -> MavMessage {
    MavMessage::MISSION_ACK(MISSION_ACK_DATA {
        target_system: sysid,
        target_component: compid,
        mavtype: result,
        mission_type: t,
        opaque_id: 0,
    })
}

/// A MISSION_COUNT to (`sysid`, `compid`).
pub fn count(sysid: u8, compid: u8, t: MavMissionType, count: u16) -> MavMessage {
    MavMessage::MISSION_COUNT(MISSION_COUNT_DATA {
        count,
        target_system: sysid,
        target_component: compid,
        mission_type: t,
        opaque_id: 0,
    })
}

/// A MISSION_REQUEST_INT for item `seq`, to (`sysid`, `compid`).
pub fn request(sysid: u8, compid: u8, t: MavMissionType, seq: u16) -> MavMessage {
    MavMessage::MISSION_REQUEST_INT(MISSION_REQUEST_INT_DATA {
        seq,
        target_system: sysid,
        target_component: compid,
        mission_type: t,
    })
}

/// `item` addressed to (`sysid`, `compid`), as a MISSION_ITEM_INT.
pub fn item_to(sysid: u8, compid: u8, item: &Item) -> MavMessage {
    MavMessage::MISSION_ITEM_INT(item.to_message(sysid, compid))
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use crate::dialect::generated::MavFrame;
    use crate::mission::items::{NAV_WAYPOINT, POSITION_FRAME};

    /// A waypoint item of `t` at `seq`.
    pub(crate) fn waypoint(t: MavMissionType, seq: u16) -> Item {
        Item {
            seq,
            frame: POSITION_FRAME,
            params: [0.0, 3.0, 0.0, 0.0],
            x: 503_000_000 + i32::from(seq) * 1000,
            y: -14_000_000 - i32::from(seq) * 1000,
            ..Item::new(t, NAV_WAYPOINT)
        }
    }

    #[test]
    #[allow(deprecated)]
    fn float_items_convert_their_coordinates_in_global_frames_only() {
        let a = waypoint(MavMissionType::MAV_MISSION_TYPE_MISSION, 1);
        let f = item_to_float(255, 190, &a);
        assert!((f64::from(f.x) - 50.3001).abs() < 1e-5, "{}", f.x);
        assert_eq!((f.target_system, f.target_component), (255, 190));
        let back = item_from_float(&f);
        // A float carries 24 bits: near 50 degrees, within 4e-6 degrees (about 0.4 m).
        assert!((back.x - a.x).abs() <= 40 && (back.y - a.y).abs() <= 40);
        assert_eq!(
            Item {
                x: a.x,
                y: a.y,
                ..back
            },
            a
        );
        let local = MISSION_ITEM_DATA {
            x: 12.4,
            frame: MavFrame::MAV_FRAME_LOCAL_NED,
            ..MISSION_ITEM_DATA::default()
        };
        assert_eq!(item_from_float(&local).x, 12);
    }

    #[test]
    fn mission_requests_to_us_cost_one_frame_and_others_none() {
        let to = |target_system| {
            Message::from(MavMessage::MISSION_REQUEST_LIST(
                crate::dialect::generated::MISSION_REQUEST_LIST_DATA {
                    target_system,
                    ..Default::default()
                },
            ))
        };
        assert_eq!(request_cost(&to(1), 1), Some(1));
        assert_eq!(request_cost(&to(0), 1), Some(1));
        assert_eq!(request_cost(&to(7), 1), None);
        let ack = Message::from(ack(
            1,
            1,
            MISSION_TYPES[0],
            MavMissionResult::MAV_MISSION_ACCEPTED,
        ));
        assert_eq!(request_cost(&ack, 1), None);
    }
}
