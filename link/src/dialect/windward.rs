//! Windward's own messages (`assets/mavlink/windward.xml`), coded by hand on the spec's rules:
//! fields in wire order (sorted by type size, largest first, stable), little-endian, MAVLink 2
//! trailing-zero truncation on the wire, CRC_EXTRA from the definition (checked in the tests
//! against the values pymavlink's mavgen computes from the XML).

use sailing::Tack;

use super::DecodeError;
use super::command::check_len;
use super::wire::{Reader, Writer};
use crate::crc::{FieldSpec, crc_extra};

/// Message id of WINDWARD_PROCEDURE.
pub const WINDWARD_PROCEDURE_ID: u32 = 44000;
/// Message id of WINDWARD_TACK_EVENT.
pub const WINDWARD_TACK_EVENT_ID: u32 = 44001;
/// Message id of WINDWARD_SAILING_STATE.
pub const WINDWARD_SAILING_STATE_ID: u32 = 44002;
/// Message id of WIND (same as ardupilotmega.xml's).
pub const WIND_ID: u32 = 168;

/// Length of a procedure name field (`char[24]`).
pub const NAME_LEN: usize = 24;
/// Number of recent times a WINDWARD_PROCEDURE carries.
pub const LAST_TIMES_LEN: usize = 10;

const fn f(ty: &'static str, name: &'static str, array_len: u8) -> FieldSpec {
    FieldSpec {
        ty,
        name,
        array_len,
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
}

impl Procedure {
    /// Untruncated payload length.
    pub const LEN: usize = 83;
    /// CRC_EXTRA (139).
    pub const CRC_EXTRA: u8 = crc_extra(
        "WINDWARD_PROCEDURE",
        &[
            f("float", "weight", 0),
            f("float", "mean", 0),
            f("float", "last_times", 10),
            f("uint16_t", "attempts", 0),
            f("uint16_t", "successes", 0),
            f("uint16_t", "failures", 0),
            f("uint8_t", "index", 0),
            f("uint8_t", "count", 0),
            f("char", "name", 24),
            f("uint8_t", "times_count", 0),
            f("uint8_t", "initial_position", 0),
            f("uint8_t", "running", 0),
        ],
    );

    /// Payload bytes (untruncated). Only the last 10 times are sent.
    pub fn encode(&self) -> Vec<u8> {
        let mut w = Writer::with_capacity(Self::LEN);
        w.f32(self.weight).f32(self.mean);
        let skip = self.last_times.len().saturating_sub(LAST_TIMES_LEN);
        let times = &self.last_times[skip..];
        for i in 0..LAST_TIMES_LEN {
            w.f32(times.get(i).copied().unwrap_or(0.0));
        }
        w.u16(self.attempts)
            .u16(self.successes)
            .u16(self.failures)
            .u8(self.index)
            .u8(self.count)
            .chars(&self.name, NAME_LEN)
            .u8(times.len() as u8)
            .u8(self.initial_position)
            .u8(u8::from(self.running));
        w.buf
    }

    /// Decodes a payload.
    pub fn decode(payload: &[u8]) -> Result<Self, DecodeError> {
        check_len(WINDWARD_PROCEDURE_ID, payload, Self::LEN)?;
        let mut r = Reader::new(payload);
        let weight = r.f32();
        let mean = r.f32();
        let mut times = [0f32; LAST_TIMES_LEN];
        for t in &mut times {
            *t = r.f32();
        }
        let attempts = r.u16();
        let successes = r.u16();
        let failures = r.u16();
        let index = r.u8();
        let count = r.u8();
        let name = r.chars(NAME_LEN);
        let times_count = usize::from(r.u8()).min(LAST_TIMES_LEN);
        Ok(Self {
            index,
            count,
            name,
            weight,
            mean,
            last_times: times[..times_count].to_vec(),
            attempts,
            successes,
            failures,
            initial_position: r.u8(),
            running: r.u8() != 0,
        })
    }
}

/// WINDWARD_TACK_EVENT_KIND.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum TackEventKind {
    /// An attempt with a procedure started.
    #[default]
    Started,
    /// The attempt reached the new tack.
    Succeeded,
    /// The attempt timed out.
    Failed,
    /// The attempt was interrupted by a new order.
    Abandoned,
    /// The whole manoeuvre is over.
    Completed,
    /// The attempt was given up before its timeout: stalled in irons or fallen back onto the
    /// old tack.
    InIrons,
}

impl TackEventKind {
    fn code(self) -> u8 {
        match self {
            Self::Started => 0,
            Self::Succeeded => 1,
            Self::Failed => 2,
            Self::Abandoned => 3,
            Self::Completed => 4,
            Self::InIrons => 5,
        }
    }
    fn from_code(v: u8) -> Result<Self, DecodeError> {
        Ok(match v {
            0 => Self::Started,
            1 => Self::Succeeded,
            2 => Self::Failed,
            3 => Self::Abandoned,
            4 => Self::Completed,
            5 => Self::InIrons,
            _ => {
                return Err(DecodeError::InvalidEnum {
                    name: "WINDWARD_TACK_EVENT_KIND",
                    value: v.into(),
                });
            }
        })
    }
}

fn tack_code(t: Option<Tack>) -> u8 {
    match t {
        None => 0,
        Some(Tack::Port) => 1,
        Some(Tack::Starboard) => 2,
    }
}

fn tack_from_code(v: u8) -> Result<Option<Tack>, DecodeError> {
    match v {
        0 => Ok(None),
        1 => Ok(Some(Tack::Port)),
        2 => Ok(Some(Tack::Starboard)),
        _ => Err(DecodeError::InvalidEnum {
            name: "WINDWARD_TACK",
            value: v.into(),
        }),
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
}

impl TackEvent {
    /// Untruncated payload length.
    pub const LEN: usize = 36;
    /// CRC_EXTRA (97).
    pub const CRC_EXTRA: u8 = crc_extra(
        "WINDWARD_TACK_EVENT",
        &[
            f("uint32_t", "time_boot_ms", 0),
            f("float", "duration", 0),
            f("uint8_t", "kind", 0),
            f("uint8_t", "procedure_index", 0),
            f("char", "procedure_name", 24),
            f("uint8_t", "tack", 0),
            f("uint8_t", "attempt", 0),
        ],
    );

    /// Payload bytes (untruncated).
    pub fn encode(&self) -> Vec<u8> {
        let mut w = Writer::with_capacity(Self::LEN);
        w.u32(self.time_boot_ms)
            .f32(self.duration)
            .u8(self.kind.code())
            .u8(self.procedure_index)
            .chars(&self.procedure_name, NAME_LEN)
            .u8(tack_code(self.tack))
            .u8(self.attempt);
        w.buf
    }

    /// Decodes a payload.
    pub fn decode(payload: &[u8]) -> Result<Self, DecodeError> {
        check_len(WINDWARD_TACK_EVENT_ID, payload, Self::LEN)?;
        let mut r = Reader::new(payload);
        Ok(Self {
            time_boot_ms: r.u32(),
            duration: r.f32(),
            kind: TackEventKind::from_code(r.u8())?,
            procedure_index: r.u8(),
            procedure_name: r.chars(NAME_LEN),
            tack: tack_from_code(r.u8())?,
            attempt: r.u8(),
        })
    }
}

/// WINDWARD_HELM_STATE.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum HelmState {
    /// The helm commands nothing.
    #[default]
    Off,
    /// Holding a heading.
    Holding,
    /// Tacking or jibing with a procedure.
    Manoeuvring,
    /// Sailing a tack at an angle to the wind.
    OnTack,
}

/// WINDWARD_TASK_KIND.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum TaskKind {
    /// No task.
    #[default]
    None,
    /// Sail to a waypoint.
    ToWaypoint,
    /// Keep station near a marker.
    KeepStation,
    /// Waypoint with an alternative when an obstacle is seen.
    ObstacleWaypoints,
    /// Return inside the safety zone.
    ReturnToSafetyZone,
    /// Start a timer that jumps to a label.
    StartTimer,
}

/// WINDWARD_CONTROL: who is in control of the boat.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum Control {
    /// The autopilot steers.
    #[default]
    Autopilot,
    /// A human on the RC transmitter.
    Rc,
    /// A ground station took over.
    Gcs,
}

macro_rules! code_enum {
    ($t:ty, $name:literal, [$($v:ident = $n:literal),*]) => {
        impl $t {
            /// The number on the wire.
            pub fn code(self) -> u8 {
                match self { $(Self::$v => $n),* }
            }
            /// From the number on the wire.
            pub fn from_code(v: u8) -> Result<Self, DecodeError> {
                match v {
                    $($n => Ok(Self::$v),)*
                    _ => Err(DecodeError::InvalidEnum { name: $name, value: v.into() }),
                }
            }
        }
    };
}

code_enum!(
    HelmState,
    "WINDWARD_HELM_STATE",
    [Off = 0, Holding = 1, Manoeuvring = 2, OnTack = 3]
);
code_enum!(
    TaskKind,
    "WINDWARD_TASK_KIND",
    [
        None = 0,
        ToWaypoint = 1,
        KeepStation = 2,
        ObstacleWaypoints = 3,
        ReturnToSafetyZone = 4,
        StartTimer = 5
    ]
);
code_enum!(
    Control,
    "WINDWARD_CONTROL",
    [Autopilot = 0, Rc = 1, Gcs = 2]
);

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
}

impl SailingState {
    /// Untruncated payload length.
    pub const LEN: usize = 42;
    /// CRC_EXTRA (228).
    pub const CRC_EXTRA: u8 = crc_extra(
        "WINDWARD_SAILING_STATE",
        &[
            f("uint32_t", "time_boot_ms", 0),
            f("float", "apparent_wind_angle", 0),
            f("float", "apparent_wind_speed", 0),
            f("float", "true_wind_direction", 0),
            f("float", "true_wind_speed", 0),
            f("float", "rudder", 0),
            f("float", "sheet", 0),
            f("float", "selector_timeout", 0),
            f("float", "selector_exploration", 0),
            f("uint16_t", "task_index", 0),
            f("uint8_t", "helm_state", 0),
            f("uint8_t", "task_kind", 0),
            f("uint8_t", "control", 0),
            f("uint8_t", "tack", 0),
        ],
    );

    /// Payload bytes (untruncated).
    pub fn encode(&self) -> Vec<u8> {
        let mut w = Writer::with_capacity(Self::LEN);
        w.u32(self.time_boot_ms)
            .f32(self.apparent_wind_angle)
            .f32(self.apparent_wind_speed)
            .f32(self.true_wind_direction)
            .f32(self.true_wind_speed)
            .f32(self.rudder)
            .f32(self.sheet)
            .f32(self.selector_timeout)
            .f32(self.selector_exploration)
            .u16(self.task_index)
            .u8(self.helm_state.code())
            .u8(self.task_kind.code())
            .u8(self.control.code())
            .u8(tack_code(self.tack));
        w.buf
    }

    /// Decodes a payload.
    pub fn decode(payload: &[u8]) -> Result<Self, DecodeError> {
        check_len(WINDWARD_SAILING_STATE_ID, payload, Self::LEN)?;
        let mut r = Reader::new(payload);
        Ok(Self {
            time_boot_ms: r.u32(),
            apparent_wind_angle: r.f32(),
            apparent_wind_speed: r.f32(),
            true_wind_direction: r.f32(),
            true_wind_speed: r.f32(),
            rudder: r.f32(),
            sheet: r.f32(),
            selector_timeout: r.f32(),
            selector_exploration: r.f32(),
            task_index: r.u16(),
            helm_state: HelmState::from_code(r.u8())?,
            task_kind: TaskKind::from_code(r.u8())?,
            control: Control::from_code(r.u8())?,
            tack: tack_from_code(r.u8())?,
        })
    }
}

/// WIND (168), as ardupilotmega.xml defines it.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Wind {
    /// Direction the wind comes from, deg.
    pub direction: f32,
    /// Speed in the ground plane, m/s.
    pub speed: f32,
    /// Vertical speed, m/s.
    pub speed_z: f32,
}

impl Wind {
    /// Untruncated payload length.
    pub const LEN: usize = 12;
    /// CRC_EXTRA (1).
    pub const CRC_EXTRA: u8 = crc_extra(
        "WIND",
        &[
            f("float", "direction", 0),
            f("float", "speed", 0),
            f("float", "speed_z", 0),
        ],
    );

    /// Payload bytes (untruncated).
    pub fn encode(&self) -> Vec<u8> {
        let mut w = Writer::with_capacity(Self::LEN);
        w.f32(self.direction).f32(self.speed).f32(self.speed_z);
        w.buf
    }

    /// Decodes a payload.
    pub fn decode(payload: &[u8]) -> Result<Self, DecodeError> {
        check_len(WIND_ID, payload, Self::LEN)?;
        let mut r = Reader::new(payload);
        Ok(Self {
            direction: r.f32(),
            speed: r.f32(),
            speed_z: r.f32(),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn crc_extras_match_pymavlink() {
        // Values printed by pymavlink 2.4.50's mavgen for assets/mavlink/windward.xml.
        assert_eq!(Procedure::CRC_EXTRA, 139);
        assert_eq!(TackEvent::CRC_EXTRA, 97);
        assert_eq!(SailingState::CRC_EXTRA, 228);
        assert_eq!(Wind::CRC_EXTRA, 1);
    }

    #[test]
    fn lengths_are_the_definitions() {
        assert_eq!(Procedure::default().encode().len(), Procedure::LEN);
        assert_eq!(TackEvent::default().encode().len(), TackEvent::LEN);
        assert_eq!(SailingState::default().encode().len(), SailingState::LEN);
        assert_eq!(Wind::default().encode().len(), Wind::LEN);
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
        };
        let back = Procedure::decode(&p.encode()).expect("decodes");
        assert_eq!(
            back.last_times,
            (3..=12).map(|t| t as f32).collect::<Vec<_>>()
        );
        assert_eq!(back.name, p.name);
        assert_eq!(
            Procedure {
                last_times: back.last_times.clone(),
                ..p
            },
            back
        );
    }

    #[test]
    fn long_names_are_cut_at_a_character_boundary() {
        let e = TackEvent {
            procedure_name: "ééééééééééééé".into(),
            ..TackEvent::default()
        };
        let back = TackEvent::decode(&e.encode()).expect("decodes");
        assert_eq!(back.procedure_name, "éééééééééééé");
    }

    #[test]
    fn invalid_enum_is_an_error() {
        let mut bytes = SailingState::default().encode();
        bytes[38] = 9;
        assert!(matches!(
            SailingState::decode(&bytes),
            Err(DecodeError::InvalidEnum { .. })
        ));
    }
}
