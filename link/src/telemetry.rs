//! What the boat reports, as plain data the autopilot fills, and the encoder that turns it into
//! MAVLink messages at configured rates.
//!
//! | data | message(s) | default rate |
//! |---|---|---|
//! | mode, armed, status | HEARTBEAT (MAV_TYPE_SURFACE_BOAT, MAV_AUTOPILOT_ARDUPILOTMEGA, Rover mode numbers) | 1 Hz |
//! | position | GLOBAL_POSITION_INT | 2 Hz |
//! | gps | GPS_RAW_INT | 1 Hz |
//! | attitude | ATTITUDE | 2 Hz |
//! | position + attitude + sheet | VFR_HUD | 1 Hz |
//! | wind | WIND | 1 Hz |
//! | health, battery | SYS_STATUS | 1 Hz; BATTERY_STATUS 0.2 Hz |
//! | servos | SERVO_OUTPUT_RAW | 2 Hz |
//! | nav | NAV_CONTROLLER_OUTPUT | 1 Hz |
//! | mission | MISSION_CURRENT | 1 Hz |
//! | sailing | WINDWARD_SAILING_STATE | 2 Hz |
//! | procedures | WINDWARD_PROCEDURE, one per procedure | 0.2 Hz, and at once on a change |
//!
//! About 650 B/s unsigned, 950 B/s signed: within a 57,600-baud radio's budget.

use std::time::Duration;

use crate::dialect::generated::{
    ATTITUDE_DATA, BATTERY_STATUS_DATA, GLOBAL_POSITION_INT_DATA, GPS_RAW_INT_DATA, GpsFixType,
    HEARTBEAT_DATA, HOME_POSITION_DATA, MISSION_CURRENT_DATA, MavAutopilot, MavBatteryFault,
    MavBatteryFunction, MavBatteryType, MavMessage, MavModeFlag, MavSeverity, MavState,
    MavSysStatusSensor, MavSysStatusSensorExtended, MavType, MissionState,
    NAV_CONTROLLER_OUTPUT_DATA, RC_CHANNELS_DATA, SERVO_OUTPUT_RAW_DATA, STATUSTEXT_DATA,
    SYS_STATUS_DATA, SYSTEM_TIME_DATA, VFR_HUD_DATA,
};

#[allow(deprecated)]
use crate::dialect::generated::MavDataStream;
use crate::dialect::{Message, Procedure, SailingState, Wind};
use crate::rc::RcChannels;
pub use crate::streams::{
    DOWNLINK_BUDGET_BYTES_PER_S, STEERING_PERIOD, STREAM_COUNT, Stream, period, rate,
};

/// A mode, numbered as ArduPilot Rover numbers its modes in HEARTBEAT.custom_mode: declared
/// once, in the boat–ground contract.
pub use contract::modes::RoverMode;

/// HEARTBEAT.system_status.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum SystemStatus {
    /// Booting.
    Boot,
    /// Ready, not sailing.
    Standby,
    /// Sailing.
    #[default]
    Active,
    /// A failsafe is in force.
    Critical,
    /// Emergency.
    Emergency,
}

/// Mode and state for HEARTBEAT.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Status {
    /// The mode.
    pub mode: RoverMode,
    /// Whether the actuators are live.
    pub armed: bool,
    /// System status.
    pub system_status: SystemStatus,
}

/// Fused position and velocity (GLOBAL_POSITION_INT).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Position {
    /// Latitude, deg.
    pub lat_deg: f64,
    /// Longitude, deg.
    pub lon_deg: f64,
    /// Heading, deg compass; None when unknown (sent as UINT16_MAX, MAVLink's "unknown").
    pub heading_deg: Option<f32>,
    /// Velocity north, m/s.
    pub v_north: f32,
    /// Velocity east, m/s.
    pub v_east: f32,
}

/// GPS fix quality.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum GpsFix {
    /// No receiver.
    NoGps,
    /// Receiver, no fix.
    #[default]
    NoFix,
    /// 2D fix.
    Fix2d,
    /// 3D fix.
    Fix3d,
}

/// The receiver's raw solution (GPS_RAW_INT).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct GpsRaw {
    /// Fix quality.
    pub fix: GpsFix,
    /// Latitude, deg.
    pub lat_deg: f64,
    /// Longitude, deg.
    pub lon_deg: f64,
    /// Speed over ground, m/s.
    pub speed: f32,
    /// Course over ground, deg; None when unknown (sent as UINT16_MAX, MAVLink's "unknown").
    pub course_deg: Option<f32>,
    /// Horizontal dilution of precision, None when unknown.
    pub hdop: Option<f32>,
    /// Satellites used, None when unknown.
    pub satellites: Option<u8>,
}

/// Attitude (ATTITUDE): roll, pitch, heading and yaw rate.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Attitude {
    /// Roll (heel), deg, positive to starboard.
    pub roll_deg: f32,
    /// Pitch, deg, positive bow up.
    pub pitch_deg: f32,
    /// Heading, deg compass.
    pub heading_deg: f32,
    /// Yaw rate, deg/s, positive clockwise.
    pub yaw_rate_dps: f32,
}

/// Battery and load (SYS_STATUS, BATTERY_STATUS).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Power {
    /// Battery voltage, V.
    pub voltage: f32,
    /// Current, A, None when not measured.
    pub current: Option<f32>,
    /// Remaining charge, %, None when unknown.
    pub remaining_pct: Option<u8>,
    /// Processor load, % (0..100).
    pub load_pct: f32,
}

/// Sensor health for SYS_STATUS: for each sensor the boat has, None when it has none, else
/// whether it is healthy (present and enabled either way).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Health {
    /// GPS (MAV_SYS_STATUS_SENSOR_GPS).
    pub gps: Option<bool>,
    /// Compass and IMU, one unit on the boat (the 3D_MAG, 3D_GYRO and 3D_ACCEL bits).
    pub compass: Option<bool>,
    /// Battery monitor (MAV_SYS_STATUS_SENSOR_BATTERY).
    pub battery: Option<bool>,
    /// RC receiver: the multiplexer's selector hears the transmitter
    /// (MAV_SYS_STATUS_SENSOR_RC_RECEIVER).
    pub rc_receiver: Option<bool>,
    /// Servo outputs (MAV_SYS_STATUS_SENSOR_MOTOR_OUTPUTS): healthy while armed and driven.
    pub servos: Option<bool>,
    /// The safety zone, when the mission has one and the navigation watches it
    /// (MAV_SYS_STATUS_GEOFENCE): healthy while the boat is inside.
    pub safety_zone: Option<bool>,
}

/// Where home is (HOME_POSITION).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Home {
    /// Latitude, deg.
    pub lat_deg: f64,
    /// Longitude, deg.
    pub lon_deg: f64,
}

/// What the boat reads of the transmitter (RC_CHANNELS): the RC multiplexer's selector
/// channel, the only one that reaches the boat (the others drive the servos through the
/// multiplexer).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct RcInput {
    /// The selector's channel number (1..=18).
    pub channel: u8,
    /// Its latest pulse, us; None while no valid pulse comes (the transmitter is off or out of
    /// range).
    pub pulse_us: Option<u16>,
}

/// Actuator outputs (SERVO_OUTPUT_RAW), pulse widths in us.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Servos {
    /// Rudder pulse, us.
    pub rudder_us: u16,
    /// Sheet (sail winch) pulse, us.
    pub sheet_us: u16,
}

/// Navigation (NAV_CONTROLLER_OUTPUT).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Nav {
    /// Heading the helm is steering, deg.
    pub nav_bearing_deg: f32,
    /// Bearing to the target waypoint, deg.
    pub target_bearing_deg: f32,
    /// Distance to the waypoint, m.
    pub wp_distance_m: f32,
    /// Cross-track error, m.
    pub xtrack_error_m: f32,
}

/// Mission progress (MISSION_CURRENT).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct MissionProgress {
    /// Current task index.
    pub current: u16,
    /// Number of tasks.
    pub total: u16,
    /// Whether the mission is running (Auto).
    pub active: bool,
}

/// Everything the boat reports periodically. The owner fills what it has; None is not sent.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Telemetry {
    /// Time since boot, ms.
    pub time_boot_ms: u32,
    /// Mode and state.
    pub status: Status,
    /// Fused position.
    pub position: Option<Position>,
    /// Raw GPS.
    pub gps: Option<GpsRaw>,
    /// Attitude.
    pub attitude: Option<Attitude>,
    /// True wind: direction (from) and speed.
    pub wind: Option<Wind>,
    /// Battery and load.
    pub power: Option<Power>,
    /// Sensor health.
    pub health: Health,
    /// Actuator outputs.
    pub servos: Option<Servos>,
    /// Navigation.
    pub nav: Option<Nav>,
    /// Mission progress.
    pub mission: Option<MissionProgress>,
    /// Sailing state (WINDWARD_SAILING_STATE).
    pub sailing: Option<SailingState>,
    /// The selector's procedure list, in its current order (WINDWARD_PROCEDURE each).
    pub procedures: Vec<Procedure>,
    /// A ground station steers now (Manual, an RC override or MANUAL_CONTROL in force): the
    /// servo feedback and attitude go out at [`STEERING_PERIOD`].
    pub steering: bool,
    /// Home, once known.
    pub home: Option<Home>,
    /// The transmitter as the boat reads it.
    pub rc: Option<RcInput>,
    /// UTC time, us since the Unix epoch, from the GPS when it has it (SYSTEM_TIME sends 0
    /// otherwise, MAVLink's "unknown").
    pub utc_us: Option<u64>,
}

/// Rates, Hz; 0 turns a stream off. The defaults a ground station's SET_MESSAGE_INTERVAL
/// (interval 0) and REQUEST_DATA_STREAM (stop) go back to.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TelemetryRates {
    /// HEARTBEAT.
    pub heartbeat: f32,
    /// GLOBAL_POSITION_INT.
    pub position: f32,
    /// GPS_RAW_INT.
    pub gps: f32,
    /// ATTITUDE.
    pub attitude: f32,
    /// VFR_HUD.
    pub vfr_hud: f32,
    /// WIND.
    pub wind: f32,
    /// SYS_STATUS.
    pub sys_status: f32,
    /// BATTERY_STATUS.
    pub battery: f32,
    /// SERVO_OUTPUT_RAW.
    pub servos: f32,
    /// NAV_CONTROLLER_OUTPUT.
    pub nav: f32,
    /// MISSION_CURRENT.
    pub mission: f32,
    /// WINDWARD_SAILING_STATE.
    pub sailing: f32,
    /// WINDWARD_PROCEDURE (the whole list).
    pub procedures: f32,
    /// HOME_POSITION (besides at once when home changes).
    pub home: f32,
    /// RC_CHANNELS.
    pub rc_channels: f32,
    /// SYSTEM_TIME.
    pub system_time: f32,
}

impl Default for TelemetryRates {
    fn default() -> Self {
        Self {
            heartbeat: 1.0,
            position: 2.0,
            gps: 1.0,
            attitude: 2.0,
            vfr_hud: 1.0,
            wind: 1.0,
            sys_status: 1.0,
            battery: 0.2,
            servos: 2.0,
            nav: 1.0,
            mission: 1.0,
            sailing: 2.0,
            procedures: 0.2,
            home: 0.0,
            rc_channels: 1.0,
            system_time: 0.2,
        }
    }
}

impl TelemetryRates {
    /// The rate of `stream`, Hz.
    pub fn of(&self, stream: Stream) -> f32 {
        match stream {
            Stream::Heartbeat => self.heartbeat,
            Stream::Position => self.position,
            Stream::Gps => self.gps,
            Stream::Attitude => self.attitude,
            Stream::VfrHud => self.vfr_hud,
            Stream::Wind => self.wind,
            Stream::SysStatus => self.sys_status,
            Stream::Battery => self.battery,
            Stream::Servos => self.servos,
            Stream::Nav => self.nav,
            Stream::Mission => self.mission,
            Stream::Sailing => self.sailing,
            Stream::Procedures => self.procedures,
            Stream::Home => self.home,
            Stream::RcChannels => self.rc_channels,
            Stream::SystemTime => self.system_time,
        }
    }
}

/// A stream's interval as a ground station asks for it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Interval {
    /// Back to the boat's default rate.
    Default,
    /// Not sent.
    Off,
    /// Sent at this interval.
    Every(Duration),
}

/// Why a rate change was refused.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum IntervalRefused {
    /// HEARTBEAT is the link's liveness: it cannot be turned off.
    #[error("HEARTBEAT cannot be turned off")]
    Heartbeat,
    /// The telemetry would take more than the radio's budget.
    #[error(
        "{name} at that rate: {needed:.0} B/s of telemetry, over the radio budget of {budget:.0} B/s"
    )]
    OverBudget {
        /// The message's name.
        name: &'static str,
        /// Bytes per second it would take, all streams together.
        needed: f64,
        /// The budget.
        budget: f64,
    },
}

/// Turns [`Telemetry`] into messages when each stream is due. One table of intervals for the
/// whole downlink (telemetry goes to every far end); the link lets only the station in control
/// and the fixed far ends change it.
#[derive(Debug, Clone)]
pub struct TelemetryEncoder {
    defaults: [Option<Duration>; STREAM_COUNT],
    periods: [Option<Duration>; STREAM_COUNT],
    /// Set by a ground station's SET_MESSAGE_INTERVAL: the steering rate does not override it.
    asked: [bool; STREAM_COUNT],
    next_due: [Duration; STREAM_COUNT],
    servo_channels: RcChannels,
    budget: f64,
    last_procedures: Vec<Vec<u8>>,
    procedure_count: usize,
    last_servos: Option<Servos>,
    last_home: Option<Home>,
}

fn deg_e7(deg: f64) -> i32 {
    (deg * 1e7).round() as i32
}

fn cdeg_heading(deg: f32) -> u16 {
    (deg.rem_euclid(360.0) * 100.0).round() as u16 % 36000
}

impl TelemetryEncoder {
    /// An encoder at `rates`; SERVO_OUTPUT_RAW puts the rudder and sheet on the servo outputs
    /// numbered like `servo_channels` (1..=16). Rate changes are held to
    /// [`DOWNLINK_BUDGET_BYTES_PER_S`].
    pub fn new(rates: TelemetryRates, servo_channels: RcChannels) -> Self {
        let defaults = Stream::ALL.map(|s| period(rates.of(s)));
        Self {
            defaults,
            periods: defaults,
            asked: [false; STREAM_COUNT],
            next_due: [Duration::ZERO; STREAM_COUNT],
            servo_channels,
            budget: DOWNLINK_BUDGET_BYTES_PER_S,
            last_procedures: Vec::new(),
            procedure_count: 4,
            last_servos: None,
            last_home: None,
        }
    }

    /// The same with another budget, B/s.
    pub fn with_budget(mut self, bytes_per_s: f64) -> Self {
        self.budget = bytes_per_s;
        self
    }

    /// The interval of `stream` in force (None: off), while no one steers.
    pub fn interval(&self, stream: Stream) -> Option<Duration> {
        self.periods[stream.index()]
    }

    fn effective(&self, i: usize, steering: bool) -> Option<Duration> {
        let p = self.periods[i];
        if steering && Stream::ALL[i].steering_feedback() && !self.asked[i] {
            Some(p.map_or(STEERING_PERIOD, |p| p.min(STEERING_PERIOD)))
        } else {
            p
        }
    }

    /// Bytes per second the telemetry takes at the largest signed frames, with `periods`,
    /// while a ground station steers (the worst case).
    fn bytes_per_s_of(&self, periods: &[Option<Duration>; STREAM_COUNT]) -> f64 {
        let trial = Self {
            periods: *periods,
            ..self.clone()
        };
        Stream::ALL
            .iter()
            .enumerate()
            .map(|(i, s)| {
                let frames = if *s == Stream::Procedures {
                    self.procedure_count.max(1)
                } else {
                    1
                };
                rate(trial.effective(i, true)) * (frames * s.max_frame_len()) as f64
            })
            .sum()
    }

    /// Bytes per second the telemetry takes now at its largest, signed, steering included.
    pub fn bytes_per_s(&self) -> f64 {
        self.bytes_per_s_of(&self.periods)
    }

    /// Sets the interval of `stream` (SET_MESSAGE_INTERVAL): refused when HEARTBEAT would be
    /// turned off or the total would go over the budget. A rate asked this way holds while a
    /// ground station steers; [`Interval::Default`] gives the stream back to the defaults.
    pub fn set_interval(
        &mut self,
        stream: Stream,
        interval: Interval,
    ) -> Result<(), IntervalRefused> {
        let i = stream.index();
        let p = match interval {
            Interval::Default => self.defaults[i],
            Interval::Off => None,
            Interval::Every(d) => Some(d.max(Duration::from_micros(1))),
        };
        if stream == Stream::Heartbeat && p.is_none() {
            return Err(IntervalRefused::Heartbeat);
        }
        let mut periods = self.periods;
        periods[i] = p;
        let needed = self.bytes_per_s_of(&periods);
        if needed > self.budget && needed > self.bytes_per_s() {
            return Err(IntervalRefused::OverBudget {
                name: stream_name(stream),
                needed,
                budget: self.budget,
            });
        }
        self.periods = periods;
        self.asked[i] = interval != Interval::Default;
        // The new rate starts now, not at the old schedule's next frame.
        self.next_due[i] = Duration::ZERO;
        Ok(())
    }

    /// REQUEST_DATA_STREAM: every stream of `group` at `hz` (None: stopped, back to off), the
    /// rate lowered until the total fits the budget. Returns the rate applied (0: off).
    #[allow(deprecated)]
    pub fn request_group(&mut self, group: MavDataStream, hz: Option<f32>) -> f32 {
        let members: Vec<usize> = Stream::ALL
            .iter()
            .filter(|s| s.in_group(group))
            .map(|s| s.index())
            .collect();
        let with = |hz: f32| {
            let mut periods = self.periods;
            for &i in &members {
                periods[i] = period(hz);
            }
            periods
        };
        let asked = hz.unwrap_or(0.0);
        let fits = |hz: f32| self.bytes_per_s_of(&with(hz)) <= self.budget;
        // The highest rate up to the one asked that fits (found to a hundredth of a hertz);
        // none when not even the least does.
        let hz = if asked <= 0.0 || fits(asked) {
            asked.max(0.0)
        } else {
            let (mut lo, mut hi) = (0.0f32, asked);
            while hi - lo > 0.01 {
                let mid = (lo + hi) / 2.0;
                if fits(mid) { lo = mid } else { hi = mid }
            }
            lo
        };
        self.periods = with(hz);
        for &i in &members {
            self.asked[i] = false;
            self.next_due[i] = Duration::ZERO;
        }
        hz
    }

    /// Makes `stream` due at the next poll (its message was asked for).
    pub fn due_now(&mut self, stream: Stream) {
        self.next_due[stream.index()] = Duration::ZERO;
    }

    /// The message of `stream` for the telemetry `t`, if it has the data (REQUEST_MESSAGE).
    pub fn message(&mut self, stream: Stream, t: &Telemetry) -> Vec<Message> {
        match stream {
            Stream::Heartbeat => vec![heartbeat(&t.status)],
            Stream::Position => t
                .position
                .map(|p| global_position(t.time_boot_ms, &p))
                .into_iter()
                .collect(),
            Stream::Gps => t
                .gps
                .map(|g| gps_raw(t.time_boot_ms, &g))
                .into_iter()
                .collect(),
            Stream::Attitude => t
                .attitude
                .map(|a| attitude(t.time_boot_ms, &a))
                .into_iter()
                .collect(),
            Stream::VfrHud => (t.position.is_some() || t.attitude.is_some())
                .then(|| vfr_hud(t))
                .into_iter()
                .collect(),
            Stream::Wind => t.wind.clone().map(Message::Wind).into_iter().collect(),
            Stream::SysStatus => vec![sys_status(t)],
            Stream::Battery => t.power.map(|p| battery(&p)).into_iter().collect(),
            Stream::Servos => {
                self.last_servos = t.servos;
                t.servos
                    .map(|s| self.servo_output(t.time_boot_ms, &s))
                    .into_iter()
                    .collect()
            }
            Stream::Nav => t.nav.map(|n| nav(&n)).into_iter().collect(),
            Stream::Mission => t.mission.map(|m| mission(&m)).into_iter().collect(),
            Stream::Sailing => t.sailing.map(Message::SailingState).into_iter().collect(),
            Stream::Procedures => {
                self.last_procedures = t.procedures.iter().map(Procedure::encode).collect();
                t.procedures
                    .iter()
                    .cloned()
                    .map(Message::Procedure)
                    .collect()
            }
            Stream::Home => {
                self.last_home = t.home;
                t.home.map(|h| home_position(&h)).into_iter().collect()
            }
            Stream::RcChannels => {
                t.rc.map(|rc| rc_channels(t.time_boot_ms, &rc))
                    .into_iter()
                    .collect()
            }
            Stream::SystemTime => vec![system_time(t)],
        }
    }

    /// The messages due at `now` (any monotonic clock) for the telemetry `t`. While a ground
    /// station steers (`t.steering`), SERVO_OUTPUT_RAW and ATTITUDE are due every
    /// [`STEERING_PERIOD`] (unless a ground station asked for their interval) and
    /// SERVO_OUTPUT_RAW at once when the servos moved; HOME_POSITION is due when home changed,
    /// the procedure list when it changed.
    pub fn poll(&mut self, now: Duration, t: &Telemetry) -> Vec<Message> {
        if !t.procedures.is_empty() {
            self.procedure_count = t.procedures.len();
        }
        let mut out = Vec::new();
        for (i, stream) in Stream::ALL.into_iter().enumerate() {
            let scheduled = match self.effective(i, t.steering) {
                Some(p) if now >= self.next_due[i] => {
                    // Keep the schedule, but never queue a burst after a pause.
                    self.next_due[i] = (self.next_due[i] + p).max(now);
                    true
                }
                _ => false,
            };
            if scheduled || self.changed(stream, t) {
                out.extend(self.message(stream, t));
            }
        }
        out
    }

    /// Whether `stream` is due because what it says changed.
    fn changed(&self, stream: Stream, t: &Telemetry) -> bool {
        match stream {
            // Compared as encoded: a NaN mean (never tried) must not count as a change. The
            // list last sent is kept encoded, so each poll encodes only the current one.
            Stream::Procedures => {
                !t.procedures.is_empty()
                    && (t.procedures.len() != self.last_procedures.len()
                        || t.procedures
                            .iter()
                            .zip(&self.last_procedures)
                            .any(|(a, b)| a.encode() != *b))
            }
            Stream::Servos => t.steering && t.servos.is_some() && t.servos != self.last_servos,
            Stream::Home => t.home.is_some() && t.home != self.last_home,
            _ => false,
        }
    }

    fn servo_output(&self, time_boot_ms: u32, s: &Servos) -> Message {
        let mut raw = [0u16; 16];
        for (ch, us) in [
            (self.servo_channels.rudder, s.rudder_us),
            (self.servo_channels.sheet, s.sheet_us),
        ] {
            if let Some(slot) = raw.get_mut(usize::from(ch).wrapping_sub(1)) {
                *slot = us;
            }
        }
        MavMessage::SERVO_OUTPUT_RAW(SERVO_OUTPUT_RAW_DATA {
            time_usec: time_boot_ms.wrapping_mul(1000),
            servo1_raw: raw[0],
            servo2_raw: raw[1],
            servo3_raw: raw[2],
            servo4_raw: raw[3],
            servo5_raw: raw[4],
            servo6_raw: raw[5],
            servo7_raw: raw[6],
            servo8_raw: raw[7],
            port: 0,
            servo9_raw: raw[8],
            servo10_raw: raw[9],
            servo11_raw: raw[10],
            servo12_raw: raw[11],
            servo13_raw: raw[12],
            servo14_raw: raw[13],
            servo15_raw: raw[14],
            servo16_raw: raw[15],
        })
        .into()
    }
}

/// HEARTBEAT for a status.
pub fn heartbeat(s: &Status) -> Message {
    MavMessage::HEARTBEAT(HEARTBEAT_DATA {
        custom_mode: s.mode.custom_mode(),
        mavtype: MavType::MAV_TYPE_SURFACE_BOAT,
        autopilot: MavAutopilot::MAV_AUTOPILOT_ARDUPILOTMEGA,
        base_mode: MavModeFlag::from_bits_truncate(s.mode.base_mode(s.armed)),
        system_status: match s.system_status {
            SystemStatus::Boot => MavState::MAV_STATE_BOOT,
            SystemStatus::Standby => MavState::MAV_STATE_STANDBY,
            SystemStatus::Active => MavState::MAV_STATE_ACTIVE,
            SystemStatus::Critical => MavState::MAV_STATE_CRITICAL,
            SystemStatus::Emergency => MavState::MAV_STATE_EMERGENCY,
        },
        mavlink_version: 3,
    })
    .into()
}

fn global_position(time_boot_ms: u32, p: &Position) -> Message {
    MavMessage::GLOBAL_POSITION_INT(GLOBAL_POSITION_INT_DATA {
        time_boot_ms,
        lat: deg_e7(p.lat_deg),
        lon: deg_e7(p.lon_deg),
        alt: 0,
        relative_alt: 0,
        vx: (p.v_north * 100.0).round() as i16,
        vy: (p.v_east * 100.0).round() as i16,
        vz: 0,
        hdg: p.heading_deg.map_or(u16::MAX, cdeg_heading),
    })
    .into()
}

fn gps_raw(time_boot_ms: u32, g: &GpsRaw) -> Message {
    MavMessage::GPS_RAW_INT(GPS_RAW_INT_DATA {
        time_usec: u64::from(time_boot_ms) * 1000,
        lat: deg_e7(g.lat_deg),
        lon: deg_e7(g.lon_deg),
        eph: g
            .hdop
            .map_or(u16::MAX, |h| (h * 100.0).round().clamp(0.0, 65534.0) as u16),
        epv: u16::MAX,
        vel: (g.speed * 100.0).round().clamp(0.0, 65534.0) as u16,
        cog: g.course_deg.map_or(u16::MAX, cdeg_heading),
        fix_type: match g.fix {
            GpsFix::NoGps => GpsFixType::GPS_FIX_TYPE_NO_GPS,
            GpsFix::NoFix => GpsFixType::GPS_FIX_TYPE_NO_FIX,
            GpsFix::Fix2d => GpsFixType::GPS_FIX_TYPE_2D_FIX,
            GpsFix::Fix3d => GpsFixType::GPS_FIX_TYPE_3D_FIX,
        },
        satellites_visible: g.satellites.unwrap_or(u8::MAX),
        ..Default::default()
    })
    .into()
}

fn attitude(time_boot_ms: u32, a: &Attitude) -> Message {
    let yaw = a.heading_deg.rem_euclid(360.0);
    let yaw = if yaw > 180.0 { yaw - 360.0 } else { yaw };
    MavMessage::ATTITUDE(ATTITUDE_DATA {
        time_boot_ms,
        roll: a.roll_deg.to_radians(),
        pitch: a.pitch_deg.to_radians(),
        yaw: yaw.to_radians(),
        rollspeed: 0.0,
        pitchspeed: 0.0,
        yawspeed: a.yaw_rate_dps.to_radians(),
    })
    .into()
}

fn vfr_hud(t: &Telemetry) -> Message {
    let speed = t.position.map_or(0.0, |p| p.v_north.hypot(p.v_east));
    let heading = t
        .attitude
        .map(|a| a.heading_deg)
        .or(t.position.and_then(|p| p.heading_deg));
    let throttle = t.sailing.map_or(0.0, |s| s.sheet * 100.0);
    MavMessage::VFR_HUD(VFR_HUD_DATA {
        // The apparent wind speed when an anemometer measures it, else 0: VFR_HUD has no
        // "unknown" (a NaN breaks ground stations' displays).
        airspeed: t
            .sailing
            .map(|s| s.apparent_wind_speed)
            .filter(|v| v.is_finite())
            .unwrap_or(0.0),
        groundspeed: speed,
        alt: 0.0,
        climb: 0.0,
        heading: heading.map_or(0, |h| (h.rem_euclid(360.0).round() as i16) % 360),
        throttle: throttle.round().clamp(0.0, 100.0) as u16,
    })
    .into()
}

fn sys_status(t: &Telemetry) -> Message {
    type S = MavSysStatusSensor;
    let h = &t.health;
    let imu = S::MAV_SYS_STATUS_SENSOR_3D_MAG
        | S::MAV_SYS_STATUS_SENSOR_3D_GYRO
        | S::MAV_SYS_STATUS_SENSOR_3D_ACCEL;
    let mut present = S::empty();
    let mut healthy = S::empty();
    for (flag, state) in [
        (S::MAV_SYS_STATUS_SENSOR_GPS, h.gps),
        (imu, h.compass),
        (S::MAV_SYS_STATUS_SENSOR_BATTERY, h.battery),
        (S::MAV_SYS_STATUS_SENSOR_RC_RECEIVER, h.rc_receiver),
        (S::MAV_SYS_STATUS_SENSOR_MOTOR_OUTPUTS, h.servos),
        (S::MAV_SYS_STATUS_GEOFENCE, h.safety_zone),
    ] {
        if let Some(ok) = state {
            present |= flag;
            if ok {
                healthy |= flag;
            }
        }
    }
    // As ArduPilot: the fence's health bit says "no breach", so it is set when there is no
    // fence (a ground station reads a cleared bit as a breach).
    if h.safety_zone.is_none() {
        healthy |= S::MAV_SYS_STATUS_GEOFENCE;
    }
    let p = t.power.unwrap_or_default();
    MavMessage::SYS_STATUS(SYS_STATUS_DATA {
        onboard_control_sensors_present: present,
        onboard_control_sensors_enabled: present,
        onboard_control_sensors_health: healthy,
        load: (p.load_pct * 10.0).round().clamp(0.0, 1000.0) as u16,
        voltage_battery: if t.power.is_some() {
            (p.voltage * 1000.0).round().clamp(0.0, 65534.0) as u16
        } else {
            u16::MAX
        },
        current_battery: p
            .current
            .map_or(-1, |a| (a * 100.0).round().clamp(-32768.0, 32767.0) as i16),
        battery_remaining: p.remaining_pct.map_or(-1, |r| r.min(100) as i8),
        // The generated Default of a bitmask is its first flag, not empty.
        onboard_control_sensors_present_extended: MavSysStatusSensorExtended::empty(),
        onboard_control_sensors_enabled_extended: MavSysStatusSensorExtended::empty(),
        onboard_control_sensors_health_extended: MavSysStatusSensorExtended::empty(),
        ..Default::default()
    })
    .into()
}

fn battery(p: &Power) -> Message {
    let mut voltages = [u16::MAX; 10];
    voltages[0] = (p.voltage * 1000.0).round().clamp(0.0, 65534.0) as u16;
    MavMessage::BATTERY_STATUS(BATTERY_STATUS_DATA {
        current_consumed: -1,
        energy_consumed: -1,
        temperature: i16::MAX,
        voltages,
        current_battery: p
            .current
            .map_or(-1, |a| (a * 100.0).round().clamp(-32768.0, 32767.0) as i16),
        id: 0,
        battery_function: MavBatteryFunction::MAV_BATTERY_FUNCTION_ALL,
        mavtype: MavBatteryType::MAV_BATTERY_TYPE_LIPO,
        battery_remaining: p.remaining_pct.map_or(-1, |r| r.min(100) as i8),
        fault_bitmask: MavBatteryFault::empty(),
        ..Default::default()
    })
    .into()
}

fn home_position(h: &Home) -> Message {
    MavMessage::HOME_POSITION(HOME_POSITION_DATA {
        latitude: deg_e7(h.lat_deg),
        longitude: deg_e7(h.lon_deg),
        altitude: 0,
        // The identity quaternion: the surface is level.
        q: [1.0, 0.0, 0.0, 0.0],
        ..Default::default()
    })
    .into()
}

fn rc_channels(time_boot_ms: u32, rc: &RcInput) -> Message {
    let mut raw = [u16::MAX; 18];
    if let (Some(slot), Some(us)) = (
        raw.get_mut(usize::from(rc.channel).wrapping_sub(1)),
        rc.pulse_us,
    ) {
        *slot = us;
    }
    MavMessage::RC_CHANNELS(RC_CHANNELS_DATA {
        time_boot_ms,
        chan1_raw: raw[0],
        chan2_raw: raw[1],
        chan3_raw: raw[2],
        chan4_raw: raw[3],
        chan5_raw: raw[4],
        chan6_raw: raw[5],
        chan7_raw: raw[6],
        chan8_raw: raw[7],
        chan9_raw: raw[8],
        chan10_raw: raw[9],
        chan11_raw: raw[10],
        chan12_raw: raw[11],
        chan13_raw: raw[12],
        chan14_raw: raw[13],
        chan15_raw: raw[14],
        chan16_raw: raw[15],
        chan17_raw: raw[16],
        chan18_raw: raw[17],
        // Channels up to the selector's are in the message, those not read as UINT16_MAX
        // ("unused"); none while no pulse comes.
        chancount: if rc.pulse_us.is_some() { rc.channel } else { 0 },
        // The multiplexer measures no signal strength.
        rssi: u8::MAX,
    })
    .into()
}

fn system_time(t: &Telemetry) -> Message {
    MavMessage::SYSTEM_TIME(SYSTEM_TIME_DATA {
        time_unix_usec: t.utc_us.unwrap_or(0),
        time_boot_ms: t.time_boot_ms,
    })
    .into()
}

/// The name of a stream's message.
pub fn stream_name(s: Stream) -> &'static str {
    match s {
        Stream::Heartbeat => "HEARTBEAT",
        Stream::Position => "GLOBAL_POSITION_INT",
        Stream::Gps => "GPS_RAW_INT",
        Stream::Attitude => "ATTITUDE",
        Stream::VfrHud => "VFR_HUD",
        Stream::Wind => "WIND",
        Stream::SysStatus => "SYS_STATUS",
        Stream::Battery => "BATTERY_STATUS",
        Stream::Servos => "SERVO_OUTPUT_RAW",
        Stream::Nav => "NAV_CONTROLLER_OUTPUT",
        Stream::Mission => "MISSION_CURRENT",
        Stream::Sailing => "WINDWARD_SAILING_STATE",
        Stream::Procedures => "WINDWARD_PROCEDURE",
        Stream::Home => "HOME_POSITION",
        Stream::RcChannels => "RC_CHANNELS",
        Stream::SystemTime => "SYSTEM_TIME",
    }
}

fn nav(n: &Nav) -> Message {
    let b = |d: f32| {
        let d = d.rem_euclid(360.0);
        (if d > 180.0 { d - 360.0 } else { d }).round() as i16
    };
    MavMessage::NAV_CONTROLLER_OUTPUT(NAV_CONTROLLER_OUTPUT_DATA {
        nav_roll: 0.0,
        nav_pitch: 0.0,
        alt_error: 0.0,
        aspd_error: 0.0,
        xtrack_error: n.xtrack_error_m,
        nav_bearing: b(n.nav_bearing_deg),
        target_bearing: b(n.target_bearing_deg),
        wp_dist: n.wp_distance_m.round().clamp(0.0, 65535.0) as u16,
    })
    .into()
}

fn mission(m: &MissionProgress) -> Message {
    MavMessage::MISSION_CURRENT(MISSION_CURRENT_DATA {
        seq: m.current,
        total: m.total,
        mission_state: if m.total == 0 {
            MissionState::MISSION_STATE_NO_MISSION
        } else if m.active {
            MissionState::MISSION_STATE_ACTIVE
        } else {
            MissionState::MISSION_STATE_PAUSED
        },
        ..Default::default()
    })
    .into()
}

/// STATUSTEXT severities.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Severity {
    /// 0.
    Emergency,
    /// 1.
    Alert,
    /// 2.
    Critical,
    /// 3.
    Error,
    /// 4.
    Warning,
    /// 5.
    Notice,
    /// 6.
    Info,
    /// 7.
    Debug,
}

/// STATUSTEXT messages for a text (cut into 50-byte chunks when longer, with an id, as MAVLink 2
/// allows; at most 4 chunks).
pub fn status_text(severity: Severity, text: &str, id: u16) -> Vec<Message> {
    let sev = match severity {
        Severity::Emergency => MavSeverity::MAV_SEVERITY_EMERGENCY,
        Severity::Alert => MavSeverity::MAV_SEVERITY_ALERT,
        Severity::Critical => MavSeverity::MAV_SEVERITY_CRITICAL,
        Severity::Error => MavSeverity::MAV_SEVERITY_ERROR,
        Severity::Warning => MavSeverity::MAV_SEVERITY_WARNING,
        Severity::Notice => MavSeverity::MAV_SEVERITY_NOTICE,
        Severity::Info => MavSeverity::MAV_SEVERITY_INFO,
        Severity::Debug => MavSeverity::MAV_SEVERITY_DEBUG,
    };
    let mut chunks = Vec::new();
    let mut rest = text;
    while !rest.is_empty() && chunks.len() < 4 {
        let mut end = rest.len().min(50);
        while !rest.is_char_boundary(end) {
            end -= 1;
        }
        chunks.push(&rest[..end]);
        rest = &rest[end..];
    }
    if chunks.is_empty() {
        chunks.push("");
    }
    let single = chunks.len() == 1;
    chunks
        .into_iter()
        .enumerate()
        .map(|(i, c)| {
            MavMessage::STATUSTEXT(STATUSTEXT_DATA {
                severity: sev,
                text: c.into(),
                id: if single { 0 } else { id },
                chunk_seq: i as u8,
            })
            .into()
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn names(ms: &[Message]) -> Vec<&'static str> {
        ms.iter().map(Message::name).collect()
    }

    fn full() -> Telemetry {
        crate::testkit::full_telemetry()
    }

    #[test]
    fn rover_mode_numbers() {
        assert_eq!(RoverMode::Manual.custom_mode(), 0);
        assert_eq!(RoverMode::Hold.custom_mode(), 4);
        assert_eq!(RoverMode::Auto.custom_mode(), 10);
        assert_eq!(RoverMode::from_custom_mode(10), RoverMode::Auto);
        assert_eq!(RoverMode::Manual.base_mode(false), 1 | 64);
        assert_eq!(RoverMode::Auto.base_mode(true), 1 | 4 | 8 | 16 | 128);
    }

    #[test]
    fn an_unknown_course_or_heading_is_sent_as_unknown_never_north() {
        let mut e = TelemetryEncoder::new(TelemetryRates::default(), RcChannels::default());
        let mut t = full();
        t.attitude = None;
        if let Some(p) = t.position.as_mut() {
            p.heading_deg = None;
        }
        t.gps = Some(GpsRaw {
            fix: GpsFix::Fix3d,
            course_deg: None,
            ..GpsRaw::default()
        });
        let sent = e.poll(Duration::ZERO, &t);
        let (mut cog, mut hdg) = (None, None);
        for m in &sent {
            if let Message::Common(c) = m {
                match c.as_ref() {
                    MavMessage::GPS_RAW_INT(g) => cog = Some(g.cog),
                    MavMessage::GLOBAL_POSITION_INT(p) => hdg = Some(p.hdg),
                    _ => {}
                }
            }
        }
        assert_eq!(cog, Some(u16::MAX), "GPS_RAW_INT.cog");
        assert_eq!(hdg, Some(u16::MAX), "GLOBAL_POSITION_INT.hdg");
        t.gps = Some(GpsRaw {
            course_deg: Some(359.996),
            ..GpsRaw::default()
        });
        let mut e = TelemetryEncoder::new(TelemetryRates::default(), RcChannels::default());
        let wrapped = e
            .poll(Duration::ZERO, &t)
            .into_iter()
            .find_map(|m| match m {
                Message::Common(c) => match *c {
                    MavMessage::GPS_RAW_INT(g) => Some(g.cog),
                    _ => None,
                },
                _ => None,
            });
        assert_eq!(wrapped, Some(0), "a known course near north wraps to 0");
    }

    #[test]
    fn the_contracts_mode_flags_are_the_dialects() {
        use contract::modes::flag;
        type F = MavModeFlag;
        for (ours, theirs) in [
            (
                flag::CUSTOM_MODE_ENABLED,
                F::MAV_MODE_FLAG_CUSTOM_MODE_ENABLED,
            ),
            (flag::AUTO_ENABLED, F::MAV_MODE_FLAG_AUTO_ENABLED),
            (flag::GUIDED_ENABLED, F::MAV_MODE_FLAG_GUIDED_ENABLED),
            (flag::STABILIZE_ENABLED, F::MAV_MODE_FLAG_STABILIZE_ENABLED),
            (
                flag::MANUAL_INPUT_ENABLED,
                F::MAV_MODE_FLAG_MANUAL_INPUT_ENABLED,
            ),
            (flag::SAFETY_ARMED, F::MAV_MODE_FLAG_SAFETY_ARMED),
        ] {
            assert_eq!(ours, theirs.bits());
        }
    }

    #[test]
    fn heartbeat_at_one_hertz() {
        let mut e = TelemetryEncoder::new(TelemetryRates::default(), RcChannels::default());
        let t = Telemetry::default();
        let mut beats = 0;
        for ms in (0..10_000).step_by(10) {
            beats += e
                .poll(Duration::from_millis(ms), &t)
                .iter()
                .filter(|m| m.name() == "HEARTBEAT")
                .count();
        }
        assert_eq!(beats, 10);
    }

    #[test]
    fn an_untried_procedures_nan_mean_is_not_a_change() {
        let mut e = TelemetryEncoder::new(TelemetryRates::default(), RcChannels::default());
        let t = Telemetry {
            procedures: vec![
                Procedure {
                    mean: f32::NAN,
                    ..Procedure::default()
                };
                4
            ],
            ..Telemetry::default()
        };
        let count = |m: &[Message]| {
            m.iter()
                .filter(|m| matches!(m, Message::Procedure(_)))
                .count()
        };
        assert_eq!(count(&e.poll(Duration::from_millis(0), &t)), 4);
        for i in 1..40 {
            let out = e.poll(Duration::from_millis(i * 100), &t);
            assert_eq!(count(&out), 0, "resent at {} ms", i * 100);
        }
    }

    #[test]
    fn everything_first_then_by_rate_and_procedures_on_change() {
        let mut e = TelemetryEncoder::new(TelemetryRates::default(), RcChannels::default());
        let mut t = full();
        let first = e.poll(Duration::ZERO, &t);
        assert_eq!(first.len(), 12 + 4 + 1, "{:?}", names(&first));
        let soon = e.poll(Duration::from_millis(100), &t);
        assert!(soon.is_empty(), "{:?}", names(&soon));
        t.procedures[0].attempts = 1;
        let changed = e.poll(Duration::from_millis(200), &t);
        assert_eq!(names(&changed), vec!["WINDWARD_PROCEDURE"; 4]);
    }

    #[test]
    fn default_telemetry_fits_the_radio_budget() {
        use crate::frame::{Header, encode_v2};
        let mut e = TelemetryEncoder::new(TelemetryRates::default(), RcChannels::default());
        let t = full();
        let mut bytes = 0usize;
        // Ten seconds at the control rate; signed frames carry 13 more bytes each.
        for ms in (0..10_000).step_by(100) {
            for m in e.poll(Duration::from_millis(ms), &t) {
                let f = encode_v2(Header::default(), m.id(), &m.encode(), None).expect("known");
                bytes += f.len() + 13;
            }
        }
        let per_s = bytes / 10;
        assert!(per_s <= 1000, "{per_s} B/s");
    }

    #[test]
    fn servo_outputs_on_configured_channels() {
        let e = TelemetryEncoder::new(
            TelemetryRates::default(),
            RcChannels {
                rudder: 2,
                sheet: 9,
            },
        );
        let m = e.servo_output(
            0,
            &Servos {
                rudder_us: 1600,
                sheet_us: 1300,
            },
        );
        let Message::Common(c) = m else {
            panic!("common")
        };
        let MavMessage::SERVO_OUTPUT_RAW(s) = *c else {
            panic!("servo")
        };
        assert_eq!((s.servo1_raw, s.servo2_raw, s.servo9_raw), (0, 1600, 1300));
    }

    #[test]
    fn bitmask_defaults_are_empty() {
        let t = full();
        let Message::Common(m) = sys_status(&t) else {
            panic!("common")
        };
        let MavMessage::SYS_STATUS(s) = *m else {
            panic!("sys")
        };
        assert!(s.onboard_control_sensors_present_extended.is_empty());
        let Message::Common(m) = battery(&Power::default()) else {
            panic!("common")
        };
        let MavMessage::BATTERY_STATUS(b) = *m else {
            panic!("battery")
        };
        assert!(b.fault_bitmask.is_empty());
    }

    fn sys(t: &Telemetry) -> SYS_STATUS_DATA {
        let Message::Common(m) = sys_status(t) else {
            panic!("common")
        };
        let MavMessage::SYS_STATUS(s) = *m else {
            panic!("sys")
        };
        s
    }

    #[test]
    fn sys_status_claims_every_sensor_and_no_fence_breach_without_a_zone() {
        type S = MavSysStatusSensor;
        let mut t = full();
        t.health = Health {
            gps: Some(true),
            compass: Some(false),
            battery: Some(true),
            rc_receiver: None,
            servos: Some(true),
            safety_zone: None,
        };
        let s = sys(&t);
        let p = s.onboard_control_sensors_present;
        assert!(p.contains(S::MAV_SYS_STATUS_SENSOR_GPS | S::MAV_SYS_STATUS_SENSOR_3D_GYRO));
        assert!(
            p.contains(S::MAV_SYS_STATUS_SENSOR_BATTERY | S::MAV_SYS_STATUS_SENSOR_MOTOR_OUTPUTS)
        );
        assert!(!p.contains(S::MAV_SYS_STATUS_SENSOR_RC_RECEIVER));
        assert!(
            !p.contains(S::MAV_SYS_STATUS_GEOFENCE),
            "no zone, no fence claimed"
        );
        let h = s.onboard_control_sensors_health;
        assert!(
            h.contains(S::MAV_SYS_STATUS_GEOFENCE),
            "no fence: no breach (MAVProxy)"
        );
        assert!(!h.contains(S::MAV_SYS_STATUS_SENSOR_3D_MAG));
        // A zone the boat has left: present, enabled, unhealthy.
        t.health.safety_zone = Some(false);
        let s = sys(&t);
        assert!(
            s.onboard_control_sensors_enabled
                .contains(S::MAV_SYS_STATUS_GEOFENCE)
        );
        assert!(
            !s.onboard_control_sensors_health
                .contains(S::MAV_SYS_STATUS_GEOFENCE)
        );
    }

    #[test]
    fn vfr_hud_airspeed_is_never_nan() {
        let mut t = full();
        t.sailing = Some(SailingState {
            apparent_wind_speed: f32::NAN,
            ..SailingState::default()
        });
        let Message::Common(m) = vfr_hud(&t) else {
            panic!("common")
        };
        let MavMessage::VFR_HUD(v) = *m else {
            panic!("vfr")
        };
        assert_eq!(v.airspeed, 0.0);
    }

    #[test]
    fn rc_channels_say_only_what_the_boat_reads() {
        let m = rc_channels(
            0,
            &RcInput {
                channel: 5,
                pulse_us: Some(1900),
            },
        );
        let Message::Common(m) = m else { panic!() };
        let MavMessage::RC_CHANNELS(rc) = *m else {
            panic!()
        };
        assert_eq!(
            (rc.chancount, rc.chan5_raw, rc.chan1_raw, rc.rssi),
            (5, 1900, u16::MAX, 255)
        );
        let lost = rc_channels(
            0,
            &RcInput {
                channel: 5,
                pulse_us: None,
            },
        );
        let Message::Common(m) = lost else { panic!() };
        let MavMessage::RC_CHANNELS(rc) = *m else {
            panic!()
        };
        assert_eq!((rc.chancount, rc.chan5_raw), (0, u16::MAX));
    }

    #[test]
    fn long_status_text_is_chunked() {
        let long = "x".repeat(120);
        let ms = status_text(Severity::Warning, &long, 7);
        assert_eq!(ms.len(), 3);
        assert_eq!(status_text(Severity::Info, "short", 7).len(), 1);
    }
}
