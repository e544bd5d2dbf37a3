//! The console's state: [`App`], fed by decoded telemetry ([`App::apply`]), changed by the
//! operator's actions ([`App::update`], which returns what to send) and by time
//! ([`App::tick`], the periodic heartbeat and RC override). No terminal, no socket, no clock:
//! every function takes the time.

use std::time::Duration;

use contract::modes::RoverMode;
use link::dialect::command::{
    MAV_CMD_DO_SET_MISSION_CURRENT, MAV_CMD_DO_SET_MODE, MAV_CMD_MISSION_START,
    MAV_CMD_WINDWARD_RESET_SELECTOR, MAV_CMD_WINDWARD_TACK_NOW,
};
use link::dialect::generated::{GpsFixType, MavMessage, MavSeverity, MavType};
use link::dialect::{CommandResult, Control, HelmState, Procedure, TackEventKind, TaskKind};
use link::{Frame, Message, RcChannels};
use sailing::Tack;

use crate::action::{Action, InputMode};
use crate::mission::MissionMap;
use crate::outgoing::Outgoing;
use crate::params::{PARAM_SET_TIMEOUT, ParamEntry, ParamStatus};
use crate::ring::Ring;
use link::rc::mapping::{SERVO_CENTRE_US as RUDDER_CENTRE_US, sheet_to_us, step_pulse};
use link::stats::StreamStats;
use sailing::geo::{LatLon, LocalFrame};

/// Points of the track kept.
pub const TRACK_CAP: usize = 2000;
/// Chart samples kept (10 minutes at 2 Hz).
pub const CHART_CAP: usize = 1200;
/// Log lines kept.
pub const LOG_CAP: usize = 200;
/// Tack history rows kept.
pub const HISTORY_CAP: usize = 200;
/// Time between two chart samples.
pub const CHART_PERIOD: Duration = Duration::from_millis(500);
/// The window the charts show.
pub const CHART_WINDOW: Duration = Duration::from_secs(300);
/// The link is lost after this long without a HEARTBEAT (about 5 missed beats).
pub const LINK_TIMEOUT: Duration = Duration::from_secs(5);
/// GCS HEARTBEAT period.
pub const HEARTBEAT_PERIOD: Duration = Duration::from_secs(1);
/// RC override resend period in manual by the console (10 Hz).
pub const RC_PERIOD: Duration = Duration::from_millis(100);
/// How long a mode change may wait for the HEARTBEAT that confirms it.
pub const MODE_TIMEOUT: Duration = Duration::from_secs(5);
/// Rudder and sheet step per key press, us.
pub const RC_STEP_US: u16 = 50;

/// Who has the boat, as the console sees it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Takeover {
    /// The console is not steering.
    None,
    /// MANUAL asked for, not yet confirmed by a HEARTBEAT.
    Requested {
        /// When it was asked for.
        since: Duration,
    },
    /// The boat is in MANUAL and the console steers it.
    Active,
    /// AUTO asked for, not yet confirmed.
    HandingBack {
        /// When it was asked for.
        since: Duration,
    },
}

/// The mode shown, big, in the status bar.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum ModeDisplay {
    /// No HEARTBEAT yet, or the link is lost.
    NoLink,
    /// The mission.
    Auto,
    /// A human on the RC transmitter.
    ManualRc,
    /// The console steers.
    ManualConsole,
    /// MANUAL asked for by the console, not yet confirmed.
    ManualRequested,
    /// MANUAL with nobody known steering.
    Manual,
    /// AUTO asked for, not yet confirmed.
    AutoRequested,
    /// HOLD.
    Hold,
    /// Another Rover mode.
    Other(u32),
}

impl ModeDisplay {
    /// The text shown (the modes' names are the contract's, [`RoverMode::name`]).
    pub fn label(&self) -> String {
        let manual = RoverMode::Manual.name();
        match self {
            Self::NoLink => "NO LINK".into(),
            Self::Auto => RoverMode::Auto.name(),
            Self::ManualRc => format!("{manual} (RC)"),
            Self::ManualConsole => format!("{manual} (CONSOLE)"),
            Self::ManualRequested => format!("{manual} (CONSOLE) requested"),
            Self::Manual => manual,
            Self::AutoRequested => format!("{} requested", RoverMode::Auto.name()),
            Self::Hold => RoverMode::Hold.name(),
            Self::Other(n) => RoverMode::from_custom_mode(*n).name(),
        }
    }
}

/// Severity of a log line.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub enum Level {
    /// Errors and faults.
    Error,
    /// Warnings and refusals.
    Warning,
    /// Events.
    Info,
}

/// One line of the message log.
#[derive(Debug, Clone, PartialEq)]
pub struct LogLine {
    /// Console time.
    pub at: Duration,
    /// Severity.
    pub level: Level,
    /// Text.
    pub text: String,
}

/// One row of the tack history.
#[derive(Debug, Clone, PartialEq)]
pub struct TackRecord {
    /// Boat time since boot, s.
    pub time_s: f64,
    /// Procedure name.
    pub procedure: String,
    /// What happened.
    pub kind: TackEventKind,
    /// Duration of the attempt (or manoeuvre), s.
    pub duration: f32,
    /// Attempt number within the manoeuvre.
    pub attempt: u8,
    /// The tack it goes to.
    pub tack: Option<Tack>,
    /// True wind (from, deg; speed, m/s) at that moment.
    pub wind: Option<(f32, f32)>,
}

/// One chart sample.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ChartSample {
    /// Console time.
    pub at: Duration,
    /// Heading, deg.
    pub heading: f64,
    /// Heading the helm steers (goal), deg.
    pub goal: Option<f64>,
    /// Speed, m/s.
    pub speed: f64,
    /// Apparent wind angle, deg.
    pub awa: Option<f64>,
    /// Apparent wind speed, m/s.
    pub aws: Option<f64>,
}

/// Link health seen from the console.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct LinkHealth {
    /// When the boat's last HEARTBEAT came.
    pub last_heartbeat: Option<Duration>,
    /// The boat's (system, component), from its HEARTBEAT.
    pub boat: Option<(u8, u8)>,
    /// Frames received from the boat.
    pub frames: u64,
    /// Whether the boat's last frame was signed.
    pub signed: bool,
    /// Frames that failed to decode or were corrupt.
    pub errors: u64,
    /// Sequence loss of the boat's frames, counted as the boat's link counts it.
    pub stream: StreamStats,
    window_start: Duration,
    window_count: u32,
    /// Frames per second over the last second.
    pub rate: u32,
}

impl LinkHealth {
    /// Fraction of the boat's recent frames received (1 with no loss), None before any frame.
    pub fn quality(&self) -> Option<f64> {
        self.stream.recent_quality()
    }

    fn frame(&mut self, now: Duration, seq: u8) {
        self.frames += 1;
        self.stream.record(seq);
        if now.saturating_sub(self.window_start) >= Duration::from_secs(1) {
            self.rate = self.window_count;
            self.window_start = now;
            self.window_count = 0;
        }
        self.window_count += 1;
    }
}

/// What the boat last reported.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Boat {
    /// Rover mode from HEARTBEAT.
    pub mode: Option<RoverMode>,
    /// Armed.
    pub armed: bool,
    /// Local position (east, north), m.
    pub position: Option<(f64, f64)>,
    /// Heading, deg.
    pub heading: Option<f64>,
    /// Speed, m/s.
    pub speed: Option<f64>,
    /// Course over ground, deg.
    pub course: Option<f64>,
    /// GPS fix type (MAVLink number) and satellites.
    pub gps: Option<(GpsFixType, Option<u8>, Option<f32>)>,
    /// Battery voltage, V.
    pub voltage: Option<f32>,
    /// Remaining charge, %.
    pub battery_pct: Option<i8>,
    /// True wind (from, deg; speed, m/s).
    pub wind: Option<(f32, f32)>,
    /// Sailing state.
    pub sailing: Option<link::dialect::SailingState>,
    /// Heading the helm steers, bearing to the mark, distance to it, m.
    pub nav: Option<(f64, f64, f64)>,
    /// Mission task index and count.
    pub mission: Option<(u16, u16)>,
    /// Rudder and sheet servo pulses, us.
    pub servos: Option<(u16, u16)>,
}

/// The console's dialogs.
#[derive(Debug, Clone, PartialEq)]
pub enum Overlay {
    /// Nothing on top.
    None,
    /// The key list.
    Help,
    /// `g` pressed, waiting for a digit.
    Goto,
    /// "Reset the selector's statistics?"
    ConfirmReset,
    /// The parameter editor.
    Params,
}

/// The parameter editor's state.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct ParamEditor {
    /// Parameters by index.
    pub entries: Vec<ParamEntry>,
    /// The boat's parameter count.
    pub count: u16,
    /// Selected row.
    pub selected: usize,
    /// The value being typed, when editing.
    pub editing: Option<String>,
    /// Why the value typed was refused locally.
    pub error: Option<String>,
}

/// Where a replay is, for the status bar and the footer (None in a live session).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ReplayInfo {
    /// The replay clock: the log's time, µs since the Unix epoch.
    pub unix_us: u64,
    /// Time since the start of the log.
    pub elapsed: Duration,
    /// The log's length.
    pub total: Duration,
    /// Paused.
    pub paused: bool,
    /// Speed factor (1, 10 or 60).
    pub speed: u32,
    /// At the end of the log.
    pub at_end: bool,
}

/// The whole console state.
#[derive(Debug, Clone)]
pub struct App {
    /// The latest time seen.
    pub now: Duration,
    /// Link health.
    pub link: LinkHealth,
    /// The boat's reports.
    pub boat: Boat,
    /// The selector's procedures in its current order.
    pub procedures: Vec<Option<Procedure>>,
    /// Tack events.
    pub history: Ring<TackRecord>,
    /// Track, local metres.
    pub track: Ring<(f64, f64)>,
    /// Chart samples.
    pub charts: Ring<ChartSample>,
    /// Message log.
    pub log: Ring<LogLine>,
    /// The mission drawn on the map.
    pub mission: Option<MissionMap>,
    /// The local frame (the mission's, or centred on the first fix).
    pub frame: Option<LocalFrame>,
    /// Takeover state.
    pub takeover: Takeover,
    /// Rudder pulse the console sends, us.
    pub rudder_us: u16,
    /// Sheet pulse the console sends, us.
    pub sheet_us: u16,
    /// RC channels of the rudder and sheet.
    pub rc_channels: RcChannels,
    /// Dialog on top.
    pub overlay: Overlay,
    /// Parameter editor.
    pub params: ParamEditor,
    /// Compact layout shows the charts instead of the map.
    pub show_charts: bool,
    /// Whether the console signs what it sends.
    pub signing: bool,
    /// Something changed since the last redraw.
    pub dirty: bool,
    /// The operator asked to quit.
    pub quit: bool,
    /// Set in a replay (`windward replay`): the state comes from a log, nothing is sent.
    pub replay: Option<ReplayInfo>,
    /// How the screen is looked at (zoom, pan, focus, scroll): [`crate::view_state`].
    pub view: crate::view_state::ViewState,
    /// STATUSTEXT chunks waiting for the rest of their message: [`crate::statustext`].
    pub statustext: crate::statustext::Joiner,
    last_heartbeat_sent: Option<Duration>,
    last_rc_sent: Option<Duration>,
    last_chart: Option<Duration>,
    shown_age_s: Option<u64>,
}

fn severity_level(s: MavSeverity) -> Level {
    use MavSeverity as S;
    match s {
        S::MAV_SEVERITY_EMERGENCY
        | S::MAV_SEVERITY_ALERT
        | S::MAV_SEVERITY_CRITICAL
        | S::MAV_SEVERITY_ERROR => Level::Error,
        S::MAV_SEVERITY_WARNING => Level::Warning,
        _ => Level::Info,
    }
}

fn command_name(c: u16) -> String {
    match c {
        MAV_CMD_DO_SET_MODE => "set mode".into(),
        MAV_CMD_WINDWARD_TACK_NOW => "tack now".into(),
        MAV_CMD_DO_SET_MISSION_CURRENT => "jump to task".into(),
        MAV_CMD_MISSION_START => "restart mission".into(),
        MAV_CMD_WINDWARD_RESET_SELECTOR => "reset selector".into(),
        11 => "set mode".into(),
        n => format!("command {n}"),
    }
}

/// A tack event kind, as the history shows it.
pub fn kind_name(k: TackEventKind) -> &'static str {
    match k {
        TackEventKind::Started => "started",
        TackEventKind::Succeeded => "success",
        TackEventKind::Failed => "failed",
        TackEventKind::Abandoned => "abandoned",
        TackEventKind::Completed => "completed",
        TackEventKind::InIrons => "in irons",
    }
}

/// A helm state, as the status bar shows it.
pub fn helm_name(h: HelmState) -> &'static str {
    match h {
        HelmState::Off => "off",
        HelmState::Holding => "holding",
        HelmState::Manoeuvring => "tacking",
        HelmState::OnTack => "on tack",
    }
}

/// A task kind, as the status bar shows it.
pub fn task_name(k: TaskKind) -> &'static str {
    match k {
        TaskKind::None => "none",
        TaskKind::ToWaypoint => "to waypoint",
        TaskKind::KeepStation => "keep station",
        TaskKind::ObstacleWaypoints => "obstacle",
        TaskKind::ReturnToSafetyZone => "return to zone",
        TaskKind::StartTimer => "timer",
    }
}

impl Default for App {
    fn default() -> Self {
        Self::new(None)
    }
}

impl App {
    /// A console with nothing received yet; `mission` for the map.
    pub fn new(mission: Option<MissionMap>) -> Self {
        Self {
            now: Duration::ZERO,
            link: LinkHealth::default(),
            boat: Boat::default(),
            procedures: Vec::new(),
            history: Ring::new(HISTORY_CAP),
            track: Ring::new(TRACK_CAP),
            charts: Ring::new(CHART_CAP),
            log: Ring::new(LOG_CAP),
            frame: mission.as_ref().map(|m| m.frame),
            mission,
            takeover: Takeover::None,
            rudder_us: RUDDER_CENTRE_US,
            sheet_us: RUDDER_CENTRE_US,
            rc_channels: RcChannels::default(),
            overlay: Overlay::None,
            params: ParamEditor::default(),
            show_charts: false,
            signing: false,
            dirty: true,
            quit: false,
            replay: None,
            view: crate::view_state::ViewState::default(),
            statustext: crate::statustext::Joiner::default(),
            last_heartbeat_sent: None,
            last_rc_sent: None,
            last_chart: None,
            shown_age_s: None,
        }
    }

    /// Adds a line to the log.
    pub fn log(&mut self, level: Level, text: impl Into<String>) {
        self.log.push(LogLine {
            at: self.now,
            level,
            text: text.into(),
        });
        self.dirty = true;
    }

    /// Time since the boat's last HEARTBEAT.
    pub fn heartbeat_age(&self) -> Option<Duration> {
        self.link.last_heartbeat.map(|t| self.now.saturating_sub(t))
    }

    /// Whether the link is up (a HEARTBEAT within [`LINK_TIMEOUT`]).
    pub fn link_up(&self) -> bool {
        self.heartbeat_age().is_some_and(|a| a < LINK_TIMEOUT)
    }

    /// Whether the console sends RC overrides now.
    pub fn console_steers(&self) -> bool {
        matches!(self.takeover, Takeover::Requested { .. } | Takeover::Active)
    }

    /// The mode to show.
    pub fn mode_display(&self) -> ModeDisplay {
        match self.takeover {
            Takeover::Requested { .. } => return ModeDisplay::ManualRequested,
            Takeover::HandingBack { .. } => return ModeDisplay::AutoRequested,
            _ => {}
        }
        if !self.link_up() {
            return ModeDisplay::NoLink;
        }
        let control = self.boat.sailing.map(|s| s.control);
        if control == Some(Control::Rc) {
            return ModeDisplay::ManualRc;
        }
        match self.boat.mode {
            None => ModeDisplay::NoLink,
            Some(RoverMode::Auto) => ModeDisplay::Auto,
            Some(RoverMode::Hold) => ModeDisplay::Hold,
            Some(RoverMode::Manual) => {
                if self.takeover == Takeover::Active || control == Some(Control::Gcs) {
                    ModeDisplay::ManualConsole
                } else {
                    ModeDisplay::Manual
                }
            }
            Some(m) => ModeDisplay::Other(m.custom_mode()),
        }
    }

    /// The input mode for the key map.
    pub fn input_mode(&self) -> InputMode {
        match self.overlay {
            Overlay::None => self.view.input_mode(self.console_steers()),
            Overlay::Help => InputMode::Help,
            Overlay::Goto => InputMode::Goto,
            Overlay::ConfirmReset => InputMode::Confirm,
            Overlay::Params if self.params.editing.is_some() => InputMode::ParamEdit,
            Overlay::Params => InputMode::Params,
        }
    }

    /// Takes in one frame from the link: link health, then the decoded message.
    pub fn receive(&mut self, now: Duration, frame: &Frame) {
        self.now = self.now.max(now);
        if (frame.header.sysid, frame.header.compid)
            == (
                crate::outgoing::GCS_SYSTEM_ID,
                crate::outgoing::GCS_COMPONENT_ID,
            )
        {
            return;
        }
        match frame.message() {
            Ok(m) => {
                let from_boat = match self.link.boat {
                    Some(b) => b == (frame.header.sysid, frame.header.compid),
                    None => true,
                };
                if from_boat {
                    self.link.frame(self.now, frame.header.seq);
                    self.link.signed = frame.signature.is_some();
                }
                if let Message::Common(c) = &m
                    && let MavMessage::HEARTBEAT(h) = &**c
                    && h.mavtype != MavType::MAV_TYPE_GCS
                {
                    self.link.boat = Some((frame.header.sysid, frame.header.compid));
                }
                self.apply(now, &m);
            }
            Err(_) => self.link.errors += 1,
        }
    }

    /// A corrupt frame or bytes the parser dropped.
    pub fn receive_error(&mut self) {
        self.link.errors += 1;
    }

    /// Applies one decoded message from the boat.
    pub fn apply(&mut self, now: Duration, msg: &Message) {
        self.now = self.now.max(now);
        self.dirty = true;
        self.flush_statustext();
        match msg {
            Message::Common(c) => self.apply_common(c),
            Message::Wind(w) => self.boat.wind = Some((w.direction, w.speed)),
            Message::Procedure(p) => {
                let count = usize::from(p.count.max(p.index.saturating_add(1)));
                if self.procedures.len() != count {
                    self.procedures.resize(count, None);
                }
                if let Some(slot) = self.procedures.get_mut(usize::from(p.index)) {
                    *slot = Some(p.clone());
                }
            }
            Message::TackEvent(e) => {
                let rec = TackRecord {
                    time_s: f64::from(e.time_boot_ms) / 1000.0,
                    procedure: e.procedure_name.clone(),
                    kind: e.kind,
                    duration: e.duration,
                    attempt: e.attempt,
                    tack: e.tack,
                    wind: self.boat.wind.or(self
                        .boat
                        .sailing
                        .map(|s| (s.true_wind_direction, s.true_wind_speed))),
                };
                if e.kind != TackEventKind::Started {
                    let level = if matches!(e.kind, TackEventKind::Failed | TackEventKind::InIrons)
                    {
                        Level::Warning
                    } else {
                        Level::Info
                    };
                    let what = if e.procedure_name.is_empty() {
                        // The whole manoeuvre (COMPLETED names no procedure).
                        "manoeuvre".to_string()
                    } else {
                        e.procedure_name.clone()
                    };
                    self.log(
                        level,
                        format!("tack: {what} {} in {:.1} s", kind_name(e.kind), e.duration),
                    );
                }
                self.history.push(rec);
            }
            Message::SailingState(s) => {
                self.boat.sailing = Some(*s);
                if self.boat.wind.is_none() {
                    self.boat.wind = Some((s.true_wind_direction, s.true_wind_speed));
                }
            }
            Message::CommandAck(a) => {
                let name = command_name(a.command);
                if a.result == CommandResult::Accepted {
                    self.log(Level::Info, format!("{name}: accepted"));
                } else {
                    self.log(Level::Warning, format!("{name}: refused ({:?})", a.result));
                    if a.command == MAV_CMD_DO_SET_MODE {
                        self.mode_refused();
                    }
                }
            }
            Message::CommandLong(_) | Message::CommandInt(_) => {}
        }
        self.sample_charts();
    }

    /// Logs a split STATUSTEXT whose last chunk is overdue ([`crate::statustext::JOIN_TIMEOUT`]).
    fn flush_statustext(&mut self) {
        if let Some((level, text)) = self.statustext.flush_stale(self.now) {
            self.log(level, text);
        }
    }

    fn mode_refused(&mut self) {
        match self.takeover {
            Takeover::Requested { .. } => {
                self.takeover = Takeover::None;
                self.log(Level::Warning, "takeover refused by the boat");
            }
            Takeover::HandingBack { .. } => self.takeover = Takeover::Active,
            _ => {}
        }
    }

    fn apply_common(&mut self, m: &MavMessage) {
        match m {
            MavMessage::HEARTBEAT(h) if h.mavtype != MavType::MAV_TYPE_GCS => {
                let was_up = self.link_up();
                self.link.last_heartbeat = Some(self.now);
                if !was_up {
                    self.log(Level::Info, "link: boat heartbeat");
                }
                let mode = RoverMode::from_custom_mode(h.custom_mode);
                if self.boat.mode.is_some_and(|old| old != mode) {
                    self.log(Level::Info, format!("mode: {}", mode_name(mode)));
                }
                self.boat.mode = Some(mode);
                self.boat.armed = h.base_mode.bits() & 128 != 0;
                self.takeover = match (self.takeover, mode) {
                    (Takeover::Requested { .. }, RoverMode::Manual) => Takeover::Active,
                    (Takeover::Active, RoverMode::Manual) => Takeover::Active,
                    (Takeover::Active, other) => {
                        self.log(
                            Level::Warning,
                            format!("boat left manual: {}", mode_name(other)),
                        );
                        Takeover::None
                    }
                    (Takeover::HandingBack { .. }, RoverMode::Manual) => self.takeover,
                    (Takeover::HandingBack { .. }, _) => Takeover::None,
                    (t, _) => t,
                };
            }
            MavMessage::GLOBAL_POSITION_INT(p) => {
                let lat = f64::from(p.lat) / 1e7;
                let lon = f64::from(p.lon) / 1e7;
                let here = LatLon::new(lat, lon);
                let frame = *self.frame.get_or_insert_with(|| LocalFrame::new(here));
                let at = frame.to_local(here);
                let pos = (at.x, at.y);
                self.boat.position = Some(pos);
                if p.hdg != u16::MAX {
                    self.boat.heading.get_or_insert(f64::from(p.hdg) / 100.0);
                }
                self.boat.speed = Some(f64::from(p.vx).hypot(f64::from(p.vy)) / 100.0);
                let far = self
                    .track
                    .last()
                    .is_none_or(|&(x, y)| (x - pos.0).hypot(y - pos.1) >= 0.3);
                if far {
                    self.track.push(pos);
                }
            }
            MavMessage::GPS_RAW_INT(g) => {
                let sats = (g.satellites_visible != u8::MAX).then_some(g.satellites_visible);
                let hdop = (g.eph != u16::MAX).then(|| f32::from(g.eph) / 100.0);
                self.boat.gps = Some((g.fix_type, sats, hdop));
                if g.cog != u16::MAX {
                    self.boat.course = Some(f64::from(g.cog) / 100.0);
                }
            }
            MavMessage::ATTITUDE(a) => {
                self.boat.heading = Some(sailing::wrap_360(f64::from(a.yaw).to_degrees()));
            }
            MavMessage::VFR_HUD(v) => {
                self.boat.speed = Some(f64::from(v.groundspeed));
                self.boat.heading.get_or_insert(f64::from(v.heading));
            }
            MavMessage::SYS_STATUS(s) => {
                if s.voltage_battery != u16::MAX {
                    self.boat.voltage = Some(f32::from(s.voltage_battery) / 1000.0);
                }
                if s.battery_remaining >= 0 {
                    self.boat.battery_pct = Some(s.battery_remaining);
                }
            }
            MavMessage::BATTERY_STATUS(b) => {
                if b.voltages[0] != u16::MAX {
                    self.boat.voltage = Some(f32::from(b.voltages[0]) / 1000.0);
                }
                if b.battery_remaining >= 0 {
                    self.boat.battery_pct = Some(b.battery_remaining);
                }
            }
            MavMessage::SERVO_OUTPUT_RAW(s) => {
                let raw = [
                    s.servo1_raw,
                    s.servo2_raw,
                    s.servo3_raw,
                    s.servo4_raw,
                    s.servo5_raw,
                    s.servo6_raw,
                    s.servo7_raw,
                    s.servo8_raw,
                    s.servo9_raw,
                    s.servo10_raw,
                    s.servo11_raw,
                    s.servo12_raw,
                    s.servo13_raw,
                    s.servo14_raw,
                    s.servo15_raw,
                    s.servo16_raw,
                ];
                let get = |ch: u8| {
                    raw.get(usize::from(ch).wrapping_sub(1))
                        .copied()
                        .unwrap_or(0)
                };
                self.boat.servos =
                    Some((get(self.rc_channels.rudder), get(self.rc_channels.sheet)));
            }
            MavMessage::NAV_CONTROLLER_OUTPUT(n) => {
                self.boat.nav = Some((
                    sailing::wrap_360(f64::from(n.nav_bearing)),
                    sailing::wrap_360(f64::from(n.target_bearing)),
                    f64::from(n.wp_dist),
                ));
            }
            MavMessage::MISSION_CURRENT(m) => {
                if self.boat.mission.is_some_and(|(c, _)| c != m.seq) {
                    self.log(Level::Info, format!("task {}", m.seq));
                }
                self.boat.mission = Some((m.seq, m.total));
            }
            MavMessage::STATUSTEXT(t) => {
                let text = t.text.to_str().unwrap_or("?");
                let chunk = crate::statustext::Chunk {
                    id: t.id,
                    seq: t.chunk_seq,
                    level: severity_level(t.severity),
                    text,
                    full: text.len() >= t.text.len(),
                };
                for (level, text) in self.statustext.push(self.now, chunk) {
                    self.log(level, text);
                }
            }
            MavMessage::PARAM_VALUE(p) => {
                let name = p.param_id.to_str().unwrap_or_default().to_owned();
                self.param_value(
                    name,
                    p.param_value,
                    p.param_type as u8,
                    p.param_index,
                    p.param_count,
                );
            }
            _ => {}
        }
    }

    fn param_value(&mut self, name: String, value: f32, ty: u8, index: u16, count: u16) {
        self.params.count = count;
        let pos = self.params.entries.iter().position(|e| e.name == name);
        let old_status = pos.map_or(ParamStatus::Idle, |i| self.params.entries[i].status);
        let status = match old_status {
            ParamStatus::Pending { requested, .. } | ParamStatus::Unanswered { requested } => {
                if (value - requested).abs() <= f32::EPSILON * requested.abs().max(1.0) {
                    self.log(Level::Info, format!("param {name} = {value}"));
                    ParamStatus::Accepted
                } else {
                    self.log(
                        Level::Warning,
                        format!("param {name}: {requested} refused, still {value}"),
                    );
                    ParamStatus::Refused { requested }
                }
            }
            s => s,
        };
        let entry = ParamEntry {
            name,
            value,
            ty,
            index,
            status,
        };
        match pos {
            Some(i) => self.params.entries[i] = entry,
            None => {
                let at = self.params.entries.partition_point(|e| e.index < index);
                self.params.entries.insert(at, entry);
            }
        }
    }

    fn sample_charts(&mut self) {
        let due = self
            .last_chart
            .is_none_or(|t| self.now.saturating_sub(t) >= CHART_PERIOD);
        let Some(heading) = self.boat.heading else {
            return;
        };
        if !due {
            return;
        }
        self.last_chart = Some(self.now);
        let s = self.boat.sailing;
        self.charts.push(ChartSample {
            at: self.now,
            heading,
            goal: self.boat.nav.map(|n| n.0),
            speed: self.boat.speed.unwrap_or(0.0),
            awa: s.map(|s| f64::from(s.apparent_wind_angle)),
            aws: s.map(|s| f64::from(s.apparent_wind_speed)),
        });
    }

    fn rc_now(&mut self) -> Outgoing {
        self.last_rc_sent = Some(self.now);
        Outgoing::RcOverride {
            rudder_us: self.rudder_us,
            sheet_us: self.sheet_us,
        }
    }

    /// The periodic sends due at `now`: the GCS HEARTBEAT at 1 Hz, the RC override at 10 Hz
    /// while the console steers; also times out unconfirmed mode changes and PARAM_SETs.
    pub fn tick(&mut self, now: Duration) -> Vec<Outgoing> {
        self.now = self.now.max(now);
        let mut out = Vec::new();
        self.flush_statustext();
        if self
            .last_heartbeat_sent
            .is_none_or(|t| self.now.saturating_sub(t) >= HEARTBEAT_PERIOD)
        {
            self.last_heartbeat_sent = Some(self.now);
            out.push(Outgoing::Heartbeat);
        }
        match self.takeover {
            Takeover::Requested { since } if self.now.saturating_sub(since) >= MODE_TIMEOUT => {
                self.takeover = Takeover::None;
                self.log(Level::Warning, "takeover not confirmed by the boat");
                out.push(Outgoing::RcRelease);
            }
            Takeover::HandingBack { since } if self.now.saturating_sub(since) >= MODE_TIMEOUT => {
                self.takeover = Takeover::Active;
                self.log(Level::Warning, "hand back not confirmed: still steering");
            }
            _ => {}
        }
        if self.console_steers()
            && self
                .last_rc_sent
                .is_none_or(|t| self.now.saturating_sub(t) >= RC_PERIOD)
        {
            out.push(self.rc_now());
        }
        let mut timed_out = Vec::new();
        for e in &mut self.params.entries {
            if let ParamStatus::Pending { requested, since } = e.status
                && self.now.saturating_sub(since) >= PARAM_SET_TIMEOUT
            {
                e.status = ParamStatus::Unanswered { requested };
                timed_out.push(e.name.clone());
            }
        }
        for n in timed_out {
            self.log(Level::Warning, format!("param {n}: no answer"));
        }
        let age = self.heartbeat_age().map(|a| a.as_secs());
        if age != self.shown_age_s {
            if age.is_some_and(|a| a == LINK_TIMEOUT.as_secs()) {
                self.log(Level::Error, "link lost: no heartbeat for 5 s");
            }
            self.shown_age_s = age;
            self.dirty = true;
        }
        out
    }

    /// Applies an operator action at `now`; returns what to send.
    pub fn update(&mut self, now: Duration, action: Action) -> Vec<Outgoing> {
        self.now = self.now.max(now);
        self.dirty = true;
        let mut out = Vec::new();
        match action {
            Action::Quit => self.quit = true,
            Action::ToggleHelp => {
                self.overlay = if self.overlay == Overlay::Help {
                    Overlay::None
                } else {
                    Overlay::Help
                };
            }
            Action::Close => {
                if self.overlay == Overlay::Params && self.params.editing.is_some() {
                    self.params.editing = None;
                    self.params.error = None;
                } else {
                    self.overlay = Overlay::None;
                }
            }
            Action::ToggleTakeover => match self.takeover {
                Takeover::None | Takeover::HandingBack { .. } => {
                    self.rudder_us = RUDDER_CENTRE_US;
                    self.sheet_us = self
                        .boat
                        .sailing
                        .map_or(RUDDER_CENTRE_US, |s| sheet_to_us(f64::from(s.sheet)));
                    self.takeover = Takeover::Requested { since: self.now };
                    self.log(Level::Info, "take over: MANUAL (CONSOLE) requested");
                    out.push(Outgoing::SetMode(RoverMode::Manual));
                    out.push(self.rc_now());
                }
                _ => {
                    self.takeover = Takeover::HandingBack { since: self.now };
                    self.log(Level::Info, "hand back: AUTO requested");
                    out.push(Outgoing::SetMode(RoverMode::Auto));
                    out.push(Outgoing::RcRelease);
                }
            },
            Action::Hold | Action::Auto => {
                let mode = if action == Action::Hold {
                    RoverMode::Hold
                } else {
                    RoverMode::Auto
                };
                if self.console_steers() {
                    out.push(Outgoing::RcRelease);
                }
                self.takeover = Takeover::None;
                self.log(Level::Info, format!("mode {} requested", mode_name(mode)));
                out.push(Outgoing::SetMode(mode));
            }
            Action::Rudder(d) | Action::Sheet(d) => {
                if self.console_steers() {
                    let v = if matches!(action, Action::Rudder(_)) {
                        &mut self.rudder_us
                    } else {
                        &mut self.sheet_us
                    };
                    *v = step_pulse(*v, d, RC_STEP_US);
                    out.push(self.rc_now());
                } else {
                    self.log(Level::Warning, "not steering: press m to take over");
                }
            }
            Action::Centre => {
                self.rudder_us = RUDDER_CENTRE_US;
                if self.console_steers() {
                    out.push(self.rc_now());
                }
            }
            Action::TackNow => {
                self.log(Level::Info, "tack now requested");
                out.push(Outgoing::TackNow);
            }
            Action::GotoPrefix => self.overlay = Overlay::Goto,
            Action::GotoTask(n) => {
                self.overlay = Overlay::None;
                out.extend(self.jump(n));
            }
            Action::PrevTask | Action::NextTask => {
                let (cur, total) = self.boat.mission.unwrap_or((0, 0));
                let total = if total == 0 {
                    self.mission.as_ref().map_or(0, |m| m.tasks.len() as u16)
                } else {
                    total
                };
                if total == 0 {
                    self.log(Level::Warning, "no mission known");
                } else {
                    let n = if action == Action::NextTask {
                        (cur + 1) % total
                    } else {
                        (cur + total - 1) % total
                    };
                    out.extend(self.jump(n));
                }
            }
            Action::RestartMission => {
                self.log(Level::Info, "restart mission requested");
                out.push(Outgoing::RestartMission);
            }
            Action::AskResetSelector => self.overlay = Overlay::ConfirmReset,
            Action::Confirm => {
                if self.overlay == Overlay::ConfirmReset {
                    self.overlay = Overlay::None;
                    self.log(Level::Info, "reset selector requested");
                    out.push(Outgoing::ResetSelector);
                }
            }
            Action::OpenParams => {
                self.overlay = Overlay::Params;
                if self.params.entries.is_empty() {
                    out.push(Outgoing::ParamRequestList);
                }
            }
            Action::RefreshParams => out.push(Outgoing::ParamRequestList),
            Action::ParamUp => self.params.selected = self.params.selected.saturating_sub(1),
            Action::ParamDown => {
                let last = self.params.entries.len().saturating_sub(1);
                self.params.selected = (self.params.selected + 1).min(last);
            }
            Action::ParamEdit => {
                if let Some(e) = self.params.entries.get(self.params.selected) {
                    self.params.editing = Some(format_value(e.value, e.ty));
                    self.params.error = None;
                }
            }
            Action::Input(c) => {
                if let Some(s) = &mut self.params.editing
                    && s.len() < 24
                {
                    s.push(c);
                }
            }
            Action::Backspace => {
                if let Some(s) = &mut self.params.editing {
                    s.pop();
                }
            }
            Action::Submit => {
                if let (Some(text), Some(e)) = (
                    &self.params.editing,
                    self.params.entries.get_mut(self.params.selected),
                ) {
                    match e.check(text) {
                        Ok(v) => {
                            e.status = ParamStatus::Pending {
                                requested: v,
                                since: self.now,
                            };
                            out.push(Outgoing::ParamSet {
                                name: e.name.clone(),
                                value: v,
                                ty: e.ty,
                            });
                            self.params.editing = None;
                            self.params.error = None;
                        }
                        Err(why) => self.params.error = Some(why),
                    }
                }
            }
            Action::ToggleView => self.show_charts = !self.show_charts,
            Action::View(v) => self.view.apply(v, &self.log),
        }
        out
    }

    fn jump(&mut self, n: u16) -> Vec<Outgoing> {
        let label = self
            .mission
            .as_ref()
            .and_then(|m| m.tasks.get(usize::from(n)))
            .and_then(|t| t.label.clone().or(t.mark.clone()));
        let text = match label {
            Some(l) => format!("jump to task {n} ({l}) requested"),
            None => format!("jump to task {n} requested"),
        };
        self.log(Level::Info, text);
        vec![Outgoing::JumpToTask(n)]
    }

    /// Marks the screen drawn; returns whether it needed drawing.
    pub fn take_dirty(&mut self) -> bool {
        std::mem::replace(&mut self.dirty, false)
    }
}

/// Upper-case name of a Rover mode (the contract's, [`RoverMode::name`]).
pub fn mode_name(m: RoverMode) -> String {
    m.name()
}

/// A value shown for editing: integers without a fraction.
pub fn format_value(v: f32, ty: u8) -> String {
    if crate::params::type_range(ty).is_some() {
        format!("{}", v.round() as i64)
    } else {
        format!("{v}")
    }
}
