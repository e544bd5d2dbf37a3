//! Windward's own messages (`assets/mavlink/windward.xml`) as Rust types, over the generated
//! ones: strings for `char[24]`, the valid recent times only, [`Option<Tack>`] for
//! WINDWARD_TACK. The wire layout, the enum numbers and CRC_EXTRA are the generated code's;
//! each conversion below names every field, so a field added to the XML does not compile
//! until it is mapped here.

use sailing::Tack;

use super::generated::{
    WIND_DATA, WINDWARD_PROCEDURE_DATA, WINDWARD_SAILING_STATE_DATA, WINDWARD_TACK_EVENT_DATA,
    WindwardControl, WindwardHelmState, WindwardStrategy, WindwardTack, WindwardTackEventKind,
    WindwardTackOrigin, WindwardTaskKind,
};
use mavlink_core::types::CharArray;

/// WIND (168), as ardupilotmega.xml defines it (direction from, deg; speed and speed_z, m/s).
pub type Wind = WIND_DATA;

/// Length of a procedure name field (`char[24]`).
pub const NAME_LEN: usize = 24;
/// Number of recent times a WINDWARD_PROCEDURE carries.
pub const LAST_TIMES_LEN: usize = 10;

/// `s` as a `char[N]` field: cut at a character boundary to fit, NUL padded.
fn chars<const N: usize>(s: &str) -> CharArray<N> {
    let mut end = s.len().min(N);
    while !s.is_char_boundary(end) {
        end -= 1;
    }
    CharArray::from(&s[..end])
}

/// A `char[N]` field up to its first NUL, invalid UTF-8 replaced.
fn string<const N: usize>(c: &CharArray<N>) -> String {
    let bytes: &[u8; N] = c;
    let end = bytes.iter().position(|&b| b == 0).unwrap_or(N);
    String::from_utf8_lossy(&bytes[..end]).into_owned()
}

impl From<Option<Tack>> for WindwardTack {
    fn from(t: Option<Tack>) -> Self {
        match t {
            None => Self::WINDWARD_TACK_UNKNOWN,
            Some(Tack::Port) => Self::WINDWARD_TACK_PORT,
            Some(Tack::Starboard) => Self::WINDWARD_TACK_STARBOARD,
        }
    }
}

impl From<WindwardTack> for Option<Tack> {
    fn from(t: WindwardTack) -> Self {
        match t {
            WindwardTack::WINDWARD_TACK_UNKNOWN => None,
            WindwardTack::WINDWARD_TACK_PORT => Some(Tack::Port),
            WindwardTack::WINDWARD_TACK_STARBOARD => Some(Tack::Starboard),
        }
    }
}

/// WINDWARD_PROCEDURE (44000): one entry of the tack selector's list.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Procedure {
    /// Position in the selector's current order (0 = tried first).
    pub index: u8,
    /// Number of procedures in the list.
    pub count: u8,
    /// Procedure name (at most 24 bytes on the wire).
    pub name: String,
    /// Sort weight (lowest first).
    pub weight: f32,
    /// Mean of the last times, s; NaN when there are none.
    pub mean: f32,
    /// Last attempt times, s, oldest first (at most 10 on the wire).
    pub last_times: Vec<f32>,
    /// Attempts recorded.
    pub attempts: u16,
    /// Attempts that succeeded.
    pub successes: u16,
    /// Attempts that timed out.
    pub failures: u16,
    /// Position in the configured list (the paper's InitPos).
    pub initial_position: u8,
    /// Whether this procedure is being attempted now.
    pub running: bool,
    /// Whether the selector drew it to be explored in its current order (extension).
    pub explored: bool,
}

impl Procedure {
    /// The payload as MAVLink 2 sends it (to tell one list from another).
    pub fn encode(&self) -> Vec<u8> {
        super::Message::Procedure(self.clone()).encode()
    }
}

impl From<&Procedure> for WINDWARD_PROCEDURE_DATA {
    /// Only the last 10 times are sent.
    fn from(p: &Procedure) -> Self {
        let skip = p.last_times.len().saturating_sub(LAST_TIMES_LEN);
        let times = &p.last_times[skip..];
        let mut last_times = [0f32; LAST_TIMES_LEN];
        last_times[..times.len()].copy_from_slice(times);
        Self {
            weight: p.weight,
            mean: p.mean,
            last_times,
            attempts: p.attempts,
            successes: p.successes,
            failures: p.failures,
            index: p.index,
            count: p.count,
            name: chars(&p.name),
            times_count: times.len() as u8,
            initial_position: p.initial_position,
            running: u8::from(p.running),
            explored: u8::from(p.explored),
        }
    }
}

impl From<WINDWARD_PROCEDURE_DATA> for Procedure {
    fn from(m: WINDWARD_PROCEDURE_DATA) -> Self {
        let times_count = usize::from(m.times_count).min(LAST_TIMES_LEN);
        Self {
            index: m.index,
            count: m.count,
            name: string(&m.name),
            weight: m.weight,
            mean: m.mean,
            last_times: m.last_times[..times_count].to_vec(),
            attempts: m.attempts,
            successes: m.successes,
            failures: m.failures,
            initial_position: m.initial_position,
            running: m.running != 0,
            explored: m.explored != 0,
        }
    }
}

/// Declares a Rust enum beside a generated one, with the conversions both ways; every
/// variant is named on both sides, so the two cannot drift apart unnoticed.
macro_rules! view_enum {
    ($(#[$doc:meta])* $name:ident = $generated:ident {
        $($(#[$vdoc:meta])* $variant:ident = $gvariant:ident,)*
    }) => {
        $(#[$doc])*
        #[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
        pub enum $name {
            $($(#[$vdoc])* $variant,)*
        }
        impl From<$name> for $generated {
            fn from(v: $name) -> Self {
                match v { $($name::$variant => Self::$gvariant,)* }
            }
        }
        impl From<$generated> for $name {
            fn from(v: $generated) -> Self {
                match v { $($generated::$gvariant => Self::$variant,)* }
            }
        }
    };
}

view_enum! {
    /// WINDWARD_TACK_EVENT_KIND.
    TackEventKind = WindwardTackEventKind {
        /// An attempt with a procedure started.
        #[default]
        Started = WINDWARD_TACK_EVENT_STARTED,
        /// The attempt reached the new tack.
        Succeeded = WINDWARD_TACK_EVENT_SUCCEEDED,
        /// The attempt timed out.
        Failed = WINDWARD_TACK_EVENT_FAILED,
        /// The attempt was interrupted by a new order.
        Abandoned = WINDWARD_TACK_EVENT_ABANDONED,
        /// The whole manoeuvre is over.
        Completed = WINDWARD_TACK_EVENT_COMPLETED,
        /// The attempt was given up before its timeout: stalled in irons or fallen back onto
        /// the old tack.
        InIrons = WINDWARD_TACK_EVENT_IN_IRONS,
    }
}

view_enum! {
    /// WINDWARD_HELM_STATE.
    HelmState = WindwardHelmState {
        /// The helm commands nothing.
        #[default]
        Off = WINDWARD_HELM_OFF,
        /// Holding a heading.
        Holding = WINDWARD_HELM_HOLDING,
        /// Tacking or jibing with a procedure.
        Manoeuvring = WINDWARD_HELM_MANOEUVRING,
        /// Sailing a tack at an angle to the wind.
        OnTack = WINDWARD_HELM_ON_TACK,
    }
}

view_enum! {
    /// WINDWARD_TASK_KIND.
    TaskKind = WindwardTaskKind {
        /// No task.
        #[default]
        None = WINDWARD_TASK_NONE,
        /// Sail to a waypoint.
        ToWaypoint = WINDWARD_TASK_TO_WAYPOINT,
        /// Keep station near a marker.
        KeepStation = WINDWARD_TASK_KEEP_STATION,
        /// Waypoint with an alternative when an obstacle is seen.
        ObstacleWaypoints = WINDWARD_TASK_OBSTACLE_WAYPOINTS,
        /// Return inside the safety zone.
        ReturnToSafetyZone = WINDWARD_TASK_RETURN_TO_SAFETY_ZONE,
        /// Start a timer that jumps to a label.
        StartTimer = WINDWARD_TASK_START_TIMER,
    }
}

view_enum! {
    /// WINDWARD_CONTROL: who is in control of the boat.
    Control = WindwardControl {
        /// The autopilot steers.
        #[default]
        Autopilot = WINDWARD_CONTROL_AUTOPILOT,
        /// A human on the RC transmitter.
        Rc = WINDWARD_CONTROL_RC,
        /// A ground station took over.
        Gcs = WINDWARD_CONTROL_GCS,
    }
}

view_enum! {
    /// WINDWARD_STRATEGY: the tack selector's strategy.
    Strategy = WindwardStrategy {
        /// Not said (a sender without the extension field).
        #[default]
        Unknown = WINDWARD_STRATEGY_UNKNOWN,
        /// `aging`.
        Aging = WINDWARD_STRATEGY_AGING,
        /// `paper`.
        Paper = WINDWARD_STRATEGY_PAPER,
        /// `adaptive`.
        Adaptive = WINDWARD_STRATEGY_ADAPTIVE,
        /// `fixed:NAME`.
        Fixed = WINDWARD_STRATEGY_FIXED,
    }
}

view_enum! {
    /// WINDWARD_TACK_ORIGIN: who ordered a change of tack.
    TackOrigin = WindwardTackOrigin {
        /// Not said (a sender without the extension field) or not known.
        #[default]
        Unknown = WINDWARD_TACK_ORIGIN_UNKNOWN,
        /// The navigation decided it.
        Navigation = WINDWARD_TACK_ORIGIN_NAVIGATION,
        /// A ground station ordered it (MAV_CMD_WINDWARD_TACK_NOW), whichever one.
        GroundStation = WINDWARD_TACK_ORIGIN_GROUND_STATION,
    }
}

/// WINDWARD_TACK_EVENT (44001).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct TackEvent {
    /// Time since boot, ms.
    pub time_boot_ms: u32,
    /// Time since the attempt (or, for `Completed`, the manoeuvre) started, s.
    pub duration: f32,
    /// What happened.
    pub kind: TackEventKind,
    /// The procedure's position in the configured list.
    pub procedure_index: u8,
    /// The procedure's name (at most 24 bytes on the wire).
    pub procedure_name: String,
    /// The tack the manoeuvre goes to (None: unknown).
    pub tack: Option<Tack>,
    /// Attempt number within the manoeuvre, from 1.
    pub attempt: u8,
    /// Who ordered the change of tack (extension; `Unknown` from a sender without it).
    pub origin: TackOrigin,
}

impl From<&TackEvent> for WINDWARD_TACK_EVENT_DATA {
    fn from(e: &TackEvent) -> Self {
        Self {
            time_boot_ms: e.time_boot_ms,
            duration: e.duration,
            kind: e.kind.into(),
            procedure_index: e.procedure_index,
            procedure_name: chars(&e.procedure_name),
            tack: e.tack.into(),
            attempt: e.attempt,
            origin: e.origin.into(),
        }
    }
}

impl From<WINDWARD_TACK_EVENT_DATA> for TackEvent {
    fn from(m: WINDWARD_TACK_EVENT_DATA) -> Self {
        Self {
            time_boot_ms: m.time_boot_ms,
            duration: m.duration,
            kind: m.kind.into(),
            procedure_index: m.procedure_index,
            procedure_name: string(&m.procedure_name),
            tack: m.tack.into(),
            attempt: m.attempt,
            origin: m.origin.into(),
        }
    }
}

/// WINDWARD_SAILING_STATE (44002).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct SailingState {
    /// Time since boot, ms.
    pub time_boot_ms: u32,
    /// Apparent wind angle, deg, signed from the bow, positive over starboard.
    pub apparent_wind_angle: f32,
    /// Apparent wind speed, m/s.
    pub apparent_wind_speed: f32,
    /// True wind direction (from), deg compass.
    pub true_wind_direction: f32,
    /// True wind speed, m/s.
    pub true_wind_speed: f32,
    /// Rudder angle, deg, positive turns the bow to starboard.
    pub rudder: f32,
    /// Sheet, 0 fully in, 1 fully out.
    pub sheet: f32,
    /// The selector's attempt timeout, s.
    pub selector_timeout: f32,
    /// The selector's exploration coefficient.
    pub selector_exploration: f32,
    /// Index of the current mission task.
    pub task_index: u16,
    /// Helm state.
    pub helm_state: HelmState,
    /// Kind of the current task.
    pub task_kind: TaskKind,
    /// Who is in control.
    pub control: Control,
    /// Current tack (None: unknown).
    pub tack: Option<Tack>,
    /// The selector's strategy (extension; `Unknown` from a sender without it).
    pub strategy: Strategy,
}

impl From<&SailingState> for WINDWARD_SAILING_STATE_DATA {
    fn from(s: &SailingState) -> Self {
        Self {
            time_boot_ms: s.time_boot_ms,
            apparent_wind_angle: s.apparent_wind_angle,
            apparent_wind_speed: s.apparent_wind_speed,
            true_wind_direction: s.true_wind_direction,
            true_wind_speed: s.true_wind_speed,
            rudder: s.rudder,
            sheet: s.sheet,
            selector_timeout: s.selector_timeout,
            selector_exploration: s.selector_exploration,
            task_index: s.task_index,
            helm_state: s.helm_state.into(),
            task_kind: s.task_kind.into(),
            control: s.control.into(),
            tack: s.tack.into(),
            strategy: s.strategy.into(),
        }
    }
}

impl From<WINDWARD_SAILING_STATE_DATA> for SailingState {
    fn from(m: WINDWARD_SAILING_STATE_DATA) -> Self {
        Self {
            time_boot_ms: m.time_boot_ms,
            apparent_wind_angle: m.apparent_wind_angle,
            apparent_wind_speed: m.apparent_wind_speed,
            true_wind_direction: m.true_wind_direction,
            true_wind_speed: m.true_wind_speed,
            rudder: m.rudder,
            sheet: m.sheet,
            selector_timeout: m.selector_timeout,
            selector_exploration: m.selector_exploration,
            task_index: m.task_index,
            helm_state: m.helm_state.into(),
            task_kind: m.task_kind.into(),
            control: m.control.into(),
            tack: m.tack.into(),
            strategy: m.strategy.into(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dialect::{DecodeError, Message, crc_extra};

    #[test]
    fn crc_extras_match_pymavlink() {
        // Values printed by pymavlink 2.4.50's mavgen for assets/mavlink/windward.xml.
        for (id, crc) in [(44000, 139), (44001, 97), (44002, 228), (168, 1)] {
            assert_eq!(crc_extra(id), Some(crc), "message {id}");
        }
    }

    #[test]
    fn procedure_round_trips_and_keeps_the_last_ten_times() {
        let p = Procedure {
            index: 1,
            count: 4,
            name: "TackIncreaseAngleToWind".into(),
            weight: 19.0,
            mean: 19.0,
            last_times: (1..=12).map(|t| t as f32).collect(),
            attempts: 12,
            successes: 10,
            failures: 2,
            initial_position: 2,
            running: true,
            explored: true,
        };
        let Ok(Message::Procedure(back)) = Message::decode(44000, &p.encode()) else {
            panic!("a procedure")
        };
        assert_eq!(
            back.last_times,
            (3..=12).map(|t| t as f32).collect::<Vec<_>>()
        );
        assert_eq!(
            Procedure {
                last_times: back.last_times.clone(),
                ..p
            },
            back
        );
    }

    /// The strategy travels in an extension field: a sender without it (the payload stops
    /// before it) is read as `Unknown`, a field after the others.
    #[test]
    fn the_strategy_extension_round_trips_and_is_unknown_when_absent() {
        let s = SailingState {
            strategy: Strategy::Paper,
            selector_timeout: 15.0,
            ..SailingState::default()
        };
        let bytes = Message::SailingState(s).encode();
        let Ok(Message::SailingState(back)) = Message::decode(44002, &bytes) else {
            panic!("a sailing state")
        };
        assert_eq!(back.strategy, Strategy::Paper);
        let old = &bytes[..bytes.len() - 1];
        let Ok(Message::SailingState(back)) = Message::decode(44002, old) else {
            panic!("a sailing state")
        };
        assert_eq!(
            (back.strategy, back.selector_timeout),
            (Strategy::Unknown, 15.0)
        );
    }

    /// The origin travels in an extension field: a boat without it (the payload stops before
    /// it) is read as `Unknown`, the fields before it unchanged.
    #[test]
    fn the_origin_extension_round_trips_and_is_unknown_when_absent() {
        for origin in [TackOrigin::Navigation, TackOrigin::GroundStation] {
            let e = TackEvent {
                kind: TackEventKind::Succeeded,
                procedure_name: "BasicTack".into(),
                tack: Some(Tack::Port),
                attempt: 2,
                origin,
                ..TackEvent::default()
            };
            let bytes = Message::TackEvent(e.clone()).encode();
            let Ok(Message::TackEvent(back)) = Message::decode(44001, &bytes) else {
                panic!("a tack event")
            };
            assert_eq!(back, e);
            let old = &bytes[..bytes.len() - 1];
            let Ok(Message::TackEvent(back)) = Message::decode(44001, old) else {
                panic!("a tack event")
            };
            assert_eq!(
                back,
                TackEvent {
                    origin: TackOrigin::Unknown,
                    ..e
                }
            );
        }
        assert_eq!(WindwardTackOrigin::from(TackOrigin::GroundStation) as u8, 2);
    }

    #[test]
    fn long_names_are_cut_at_a_character_boundary() {
        let e = Message::TackEvent(TackEvent {
            procedure_name: "ééééééééééééé".into(),
            ..TackEvent::default()
        });
        let Ok(Message::TackEvent(back)) = Message::decode(44001, &e.encode()) else {
            panic!("a tack event")
        };
        assert_eq!(back.procedure_name, "éééééééééééé");
    }

    #[test]
    fn invalid_enum_is_an_error() {
        let mut bytes = Message::SailingState(SailingState::default()).encode();
        bytes.resize(42, 0);
        bytes[38] = 9;
        assert!(matches!(
            Message::decode(44002, &bytes),
            Err(DecodeError::InvalidEnum { value: 9, .. })
        ));
    }

    #[test]
    fn tacks_map_both_ways() {
        for t in [None, Some(Tack::Port), Some(Tack::Starboard)] {
            assert_eq!(Option::<Tack>::from(WindwardTack::from(t)), t);
        }
        assert_eq!(WindwardTack::from(Some(Tack::Starboard)) as u8, 2);
    }
}
