//! The boat's periodic messages (streams), their message ids and largest frames, the data
//! stream groups of REQUEST_DATA_STREAM as ArduPilot maps them, and the downlink budget that
//! every rate change is checked against.
//!
//! # The radio budget
//! A SiK radio on a 57,600-baud serial port carries at most 5,760 B/s (10 bits a byte) and,
//! being half duplex (time-division between the two ends), about half of that each way when
//! both talk. The periodic telemetry may take [`DOWNLINK_BUDGET_BYTES_PER_S`] (2,880 B/s,
//! half the raw capacity), counted with every frame signed and at its largest payload, the
//! fast steering rates always included (as if a ground station steered); the other half is
//! left to the uplink, to answers (a parameter list, a mission transfer) and to the radio's
//! own framing. A rate change that would take the telemetry over
//! it is refused (SET_MESSAGE_INTERVAL: MAV_RESULT_DENIED) or clamped (REQUEST_DATA_STREAM,
//! which has no answer: the rate asked is lowered until the total fits).
//!
//! REQUEST_DATA_STREAM and its groups are superseded in MAVLink by MESSAGE_INTERVAL, but
//! MAVProxy and Mission Planner still send them: hence `deprecated` is allowed here.
#![allow(deprecated)]

use std::time::Duration;

use mavlink_core::MessageData;

use crate::dialect::generated::{
    ATTITUDE_DATA, BATTERY_STATUS_DATA, GLOBAL_POSITION_INT_DATA, GPS_RAW_INT_DATA, HEARTBEAT_DATA,
    HOME_POSITION_DATA, MISSION_CURRENT_DATA, MavDataStream, NAV_CONTROLLER_OUTPUT_DATA,
    RC_CHANNELS_DATA, SERVO_OUTPUT_RAW_DATA, SYS_STATUS_DATA, SYSTEM_TIME_DATA, VFR_HUD_DATA,
    WIND_DATA, WINDWARD_PROCEDURE_DATA, WINDWARD_SAILING_STATE_DATA,
};

/// Bytes per second the periodic telemetry may use (see the module's documentation).
pub const DOWNLINK_BUDGET_BYTES_PER_S: f64 = 2880.0;

/// What a MAVLink 2 frame adds to its payload: header 10, checksum 2, signature 13.
pub const SIGNED_FRAME_OVERHEAD: usize = 10 + 2 + 13;

/// The interval of SERVO_OUTPUT_RAW and ATTITUDE while a ground station steers (10 Hz),
/// unless SET_MESSAGE_INTERVAL asked for another.
pub const STEERING_PERIOD: Duration = Duration::from_millis(100);

/// One periodic message of the boat.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Stream {
    /// HEARTBEAT.
    Heartbeat,
    /// GLOBAL_POSITION_INT.
    Position,
    /// GPS_RAW_INT.
    Gps,
    /// ATTITUDE.
    Attitude,
    /// VFR_HUD.
    VfrHud,
    /// WIND.
    Wind,
    /// SYS_STATUS.
    SysStatus,
    /// BATTERY_STATUS.
    Battery,
    /// SERVO_OUTPUT_RAW.
    Servos,
    /// NAV_CONTROLLER_OUTPUT.
    Nav,
    /// MISSION_CURRENT.
    Mission,
    /// WINDWARD_SAILING_STATE.
    Sailing,
    /// WINDWARD_PROCEDURE (one per procedure of the list).
    Procedures,
    /// HOME_POSITION (also sent when home changes).
    Home,
    /// RC_CHANNELS.
    RcChannels,
    /// SYSTEM_TIME.
    SystemTime,
}

/// How many streams there are.
pub const STREAM_COUNT: usize = 16;

impl Stream {
    /// Every stream, in the order of the encoder's tables.
    pub const ALL: [Stream; STREAM_COUNT] = [
        Stream::Heartbeat,
        Stream::Position,
        Stream::Gps,
        Stream::Attitude,
        Stream::VfrHud,
        Stream::Wind,
        Stream::SysStatus,
        Stream::Battery,
        Stream::Servos,
        Stream::Nav,
        Stream::Mission,
        Stream::Sailing,
        Stream::Procedures,
        Stream::Home,
        Stream::RcChannels,
        Stream::SystemTime,
    ];

    /// Its place in [`Stream::ALL`].
    pub fn index(self) -> usize {
        self as usize
    }

    /// The stream sending message `id`, if the boat sends it periodically.
    pub fn of_message(id: u32) -> Option<Stream> {
        Self::ALL.into_iter().find(|s| s.message_id() == id)
    }

    /// (message id, largest payload), both from the generated dialect.
    fn layout(self) -> (u32, usize) {
        fn of<M: MessageData>() -> (u32, usize) {
            (M::ID, M::ENCODED_LEN)
        }
        match self {
            Stream::Heartbeat => of::<HEARTBEAT_DATA>(),
            Stream::Position => of::<GLOBAL_POSITION_INT_DATA>(),
            Stream::Gps => of::<GPS_RAW_INT_DATA>(),
            Stream::Attitude => of::<ATTITUDE_DATA>(),
            Stream::VfrHud => of::<VFR_HUD_DATA>(),
            Stream::Wind => of::<WIND_DATA>(),
            Stream::SysStatus => of::<SYS_STATUS_DATA>(),
            Stream::Battery => of::<BATTERY_STATUS_DATA>(),
            Stream::Servos => of::<SERVO_OUTPUT_RAW_DATA>(),
            Stream::Nav => of::<NAV_CONTROLLER_OUTPUT_DATA>(),
            Stream::Mission => of::<MISSION_CURRENT_DATA>(),
            Stream::Sailing => of::<WINDWARD_SAILING_STATE_DATA>(),
            Stream::Procedures => of::<WINDWARD_PROCEDURE_DATA>(),
            Stream::Home => of::<HOME_POSITION_DATA>(),
            Stream::RcChannels => of::<RC_CHANNELS_DATA>(),
            Stream::SystemTime => of::<SYSTEM_TIME_DATA>(),
        }
    }

    /// The MAVLink message id.
    pub fn message_id(self) -> u32 {
        self.layout().0
    }

    /// The largest frame of one of its messages, signed, in bytes.
    pub fn max_frame_len(self) -> usize {
        self.layout().1 + SIGNED_FRAME_OVERHEAD
    }

    /// Whether the ground station's steering raises it to [`STEERING_PERIOD`].
    pub fn steering_feedback(self) -> bool {
        matches!(self, Stream::Servos | Stream::Attitude)
    }

    /// The REQUEST_DATA_STREAM group it belongs to, as ArduPilot Rover groups its messages
    /// (EXTENDED_STATUS: SYS_STATUS, GPS_RAW_INT, NAV_CONTROLLER_OUTPUT, MISSION_CURRENT;
    /// POSITION: GLOBAL_POSITION_INT; RC_CHANNELS: SERVO_OUTPUT_RAW, RC_CHANNELS; EXTRA1:
    /// ATTITUDE; EXTRA2: VFR_HUD; EXTRA3: WIND, BATTERY_STATUS, SYSTEM_TIME). HEARTBEAT,
    /// HOME_POSITION and Windward's own messages belong to none: no stream request changes
    /// them (SET_MESSAGE_INTERVAL does).
    pub fn group(self) -> Option<MavDataStream> {
        use MavDataStream as G;
        match self {
            Stream::Heartbeat | Stream::Home | Stream::Sailing | Stream::Procedures => None,
            Stream::SysStatus | Stream::Gps | Stream::Nav | Stream::Mission => {
                Some(G::MAV_DATA_STREAM_EXTENDED_STATUS)
            }
            Stream::Position => Some(G::MAV_DATA_STREAM_POSITION),
            Stream::Servos | Stream::RcChannels => Some(G::MAV_DATA_STREAM_RC_CHANNELS),
            Stream::Attitude => Some(G::MAV_DATA_STREAM_EXTRA1),
            Stream::VfrHud => Some(G::MAV_DATA_STREAM_EXTRA2),
            Stream::Wind | Stream::Battery | Stream::SystemTime => Some(G::MAV_DATA_STREAM_EXTRA3),
        }
    }

    /// Whether a REQUEST_DATA_STREAM for `group` covers it (MAV_DATA_STREAM_ALL covers every
    /// stream that has a group).
    pub fn in_group(self, group: MavDataStream) -> bool {
        match self.group() {
            None => false,
            Some(g) => group == MavDataStream::MAV_DATA_STREAM_ALL || g == group,
        }
    }
}

/// The period of a rate in Hz (None: off, for 0 or a figure that is not a positive number).
pub fn period(hz: f32) -> Option<Duration> {
    (hz.is_finite() && hz > 0.0).then(|| Duration::from_secs_f32(1.0 / hz))
}

/// Frames per second of a period (0 when off).
pub fn rate(p: Option<Duration>) -> f64 {
    p.map_or(0.0, |p| 1.0 / p.as_secs_f64().max(1e-6))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_stream_has_its_own_message_and_place() {
        for (i, s) in Stream::ALL.into_iter().enumerate() {
            assert_eq!(s.index(), i);
            assert_eq!(Stream::of_message(s.message_id()), Some(s));
        }
        assert_eq!(Stream::Servos.message_id(), 36);
        assert_eq!(Stream::Home.message_id(), 242);
        assert_eq!(Stream::Heartbeat.max_frame_len(), 9 + 25);
        assert_eq!(
            Stream::of_message(148),
            None,
            "AUTOPILOT_VERSION is sent on request"
        );
    }

    #[test]
    fn groups_are_ardupilots() {
        use MavDataStream as G;
        assert!(Stream::Servos.in_group(G::MAV_DATA_STREAM_RC_CHANNELS));
        assert!(Stream::Attitude.in_group(G::MAV_DATA_STREAM_EXTRA1));
        assert!(Stream::SysStatus.in_group(G::MAV_DATA_STREAM_ALL));
        assert!(!Stream::Heartbeat.in_group(G::MAV_DATA_STREAM_ALL));
        assert!(!Stream::Position.in_group(G::MAV_DATA_STREAM_EXTRA1));
    }
}
