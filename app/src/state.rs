//! The console's state: [`App`], fed by decoded telemetry ([`App::apply`]), changed by the
//! operator's actions ([`App::update`], which returns what to send) and by time
//! ([`App::tick`], the periodic heartbeat and RC override). No terminal, no socket, no clock:
//! every function takes the time.

use std::time::Duration;

use contract::modes::RoverMode;
use link::dialect::command::{
    MAV_CMD_DO_SET_MODE, MAV_CMD_WINDWARD_RESET_SELECTOR, MAV_CMD_WINDWARD_TACK_NOW,
};
use link::dialect::generated::{GpsFixType, MavMessage, MavSeverity, MavType};
use link::dialect::{CommandResult, Control, HelmState, Procedure, TackEventKind, TaskKind};
use link::{Frame, Message, RcChannels};
use sailing::Tack;

use crate::action::{Action, InputMode};
use crate::boat_mission::{BoatMission, Download, MissionNews};
use crate::boot::BootWatch;
use crate::commands::{AckFor, Requests, command_name};
use crate::mission::MissionMap;
use crate::outgoing::{GCS_COMPONENT_ID, GCS_SYSTEM_ID, Outgoing};
pub use crate::param_editor::ParamEditor;
use crate::ring::Ring;
use crate::steer::Steering;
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
/// How long after this console's accepted "tack now" a manoeuvre that starts is guessed to be
/// the operator's, from a boat that does not say who ordered it ([`TackOrigin::OperatorGuessed`]).
pub const OPERATOR_TACK_WINDOW: Duration = Duration::from_secs(3);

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
    /// Another mode asked for by the console (`a`, `o`), not yet confirmed.
    Requested(RoverMode),
    /// MANUAL steered by another ground station (the boat says a ground station has control,
    /// and it is not this console).
    ManualOtherGcs,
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
            Self::Requested(m) => format!("{} requested", m.name()),
            Self::ManualOtherGcs => format!("{manual} (other GCS)"),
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
    /// Which boot of the boat it belongs to (0 the first the console saw; see [`crate::boot`]).
    pub boot: u32,
    /// Who ordered the manoeuvre.
    pub origin: TackOrigin,
}

/// Who ordered a manoeuvre, as the boat says (WINDWARD_TACK_EVENT.origin) or, from a boat
/// that does not say, as far as the console can tell.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TackOrigin {
    /// A ground station's operator, this console's or another's: the boat says so.
    Operator,
    /// The boat's navigation: the boat says so.
    Navigation,
    /// The boat does not say and nothing tells: shown as `?`, never guessed.
    Unknown,
    /// The boat does not say; this console's `t` was accepted within
    /// [`OPERATOR_TACK_WINDOW`] before the manoeuvre started: a guess, shown as one.
    OperatorGuessed,
}

impl TackOrigin {
    /// The boat's word; `None` when it says nothing (the field absent or 0).
    pub fn said(o: link::dialect::TackOrigin) -> Option<Self> {
        match o {
            link::dialect::TackOrigin::Unknown => None,
            link::dialect::TackOrigin::Navigation => Some(Self::Navigation),
            link::dialect::TackOrigin::GroundStation => Some(Self::Operator),
        }
    }
}

impl TackOrigin {
    /// As the history shows it.
    pub fn label(self) -> &'static str {
        match self {
            Self::Operator => "operator",
            Self::Navigation => "nav",
            Self::Unknown => "?",
            Self::OperatorGuessed => "op?",
        }
    }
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
    /// When the boat's last frame came.
    pub last_frame: Option<Duration>,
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
        self.last_frame = Some(now);
        self.roll(now);
        self.window_count += 1;
    }

    /// Closes the rate's one-second window when it is over, with or without frames in it: a
    /// silent link reads 0/s, not the last rate it had.
    fn roll(&mut self, now: Duration) {
        let since = now.saturating_sub(self.window_start);
        if since >= Duration::from_secs(2) {
            self.rate = 0;
            self.window_start = now;
            self.window_count = 0;
        } else if since >= Duration::from_secs(1) {
            self.rate = self.window_count;
            self.window_start = now;
            self.window_count = 0;
        }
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
    /// "Restart the mission from its first task?"
    ConfirmRestart,
    /// Quit while the console steers: hand back to AUTO, stay MANUAL with the rudder
    /// centred, or cancel.
    ConfirmQuit,
    /// "Upload this mission to the boat?" (the file of `--upload`).
    ConfirmUpload,
    /// The parameter editor.
    Params,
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
    /// This console's MAVLink (system, component) ids.
    pub me: (u8, u8),
    /// Commands sent and not yet acknowledged.
    pub requests: Requests,
    /// A mode asked for with `a` / `o` and when, until a HEARTBEAT confirms it.
    pub mode_request: Option<(RoverMode, Duration)>,
    /// The boat's clock, to notice its restarts.
    pub boot: BootWatch,
    /// The mission as the boat sends it (downloaded, or read from a log).
    pub boat_mission: BoatMission,
    /// The mission file offered for upload (`windward connect --upload FILE`), read and
    /// validated; sent only once the operator confirms.
    pub upload: Option<crate::upload::MissionUpload>,
    /// Whether the upload was offered at the boat's first HEARTBEAT already.
    pub upload_offered: bool,
    /// The last upload's outcome for the status bar: accepted, and what the log said.
    pub upload_result: Option<(bool, String)>,
    /// The procedure list as it was before the boat's latest restart (kept, not shown as
    /// current).
    pub procedures_before_restart: Vec<Option<Procedure>>,
    /// When (console time) the attempt under way started, from its STARTED event.
    pub attempt_started: Option<Duration>,
    /// When this console's latest "tack now" was accepted.
    pub tack_now_accepted: Option<Duration>,
    /// Who this console guesses ordered the manoeuvre under way, for a boat that does not
    /// say (`Unknown` or `OperatorGuessed`).
    pub manoeuvre_origin: TackOrigin,
    /// Takeover state.
    pub takeover: Takeover,
    /// The rudder and sheet the console steers with.
    pub steering: Steering,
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
    shown_attempt_s: Option<u64>,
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

/// The selector's strategy by its configuration name, None when the boat does not say.
pub fn strategy_name(s: link::dialect::Strategy) -> Option<&'static str> {
    use link::dialect::Strategy as S;
    match s {
        S::Unknown => None,
        S::Aging => Some("aging"),
        S::Paper => Some("paper"),
        S::Adaptive => Some("adaptive"),
        S::Fixed => Some("fixed"),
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
            me: (GCS_SYSTEM_ID, GCS_COMPONENT_ID),
            requests: Requests::default(),
            mode_request: None,
            boot: BootWatch::default(),
            boat_mission: BoatMission::default(),
            upload: None,
            upload_offered: false,
            upload_result: None,
            procedures_before_restart: Vec::new(),
            attempt_started: None,
            tack_now_accepted: None,
            manoeuvre_origin: TackOrigin::Unknown,
            takeover: Takeover::None,
            steering: Steering::default(),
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
            shown_attempt_s: None,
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

    /// How old every value from the boat is while the link is lost (nothing from the boat for
    /// [`LINK_TIMEOUT`]); None while it is up or before anything came.
    pub fn stale_age(&self) -> Option<Duration> {
        if self.link_up() {
            return None;
        }
        self.link.last_frame.map(|t| self.now.saturating_sub(t))
    }

    /// The link's quality: the fraction of the boat's recent frames that arrived, counted from
    /// their sequence numbers (the link's statistics); None when there is no link (no
    /// HEARTBEAT within [`LINK_TIMEOUT`]), which is shown as such, never as the last figure.
    pub fn link_quality(&self) -> Option<f64> {
        if self.link_up() {
            self.link.quality()
        } else {
            None
        }
    }

    /// The rudder limit the boat reads the console's pulses with, degrees: its `HELM_RUD_LIM`
    /// as it reported it, else the parameter's declared default.
    pub fn rudder_limit(&self) -> f64 {
        self.params
            .entries
            .iter()
            .find(|e| e.name == contract::params::HELM_RUD_LIM.name)
            .map(|e| f64::from(e.value))
            .filter(|v| v.is_finite() && *v > 0.0)
            .unwrap_or(contract::params::HELM_RUD_LIM.default)
    }

    /// The rudder and sheet pulses the console sends, us.
    pub fn pulses(&self) -> (u16, u16) {
        self.steering.pulses(self.rudder_limit())
    }

    /// How long the attempt under way has run (counting up), None when none runs.
    pub fn attempt_elapsed(&self) -> Option<Duration> {
        self.attempt_started.map(|t| self.now.saturating_sub(t))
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
        if let Some((m, _)) = self.mode_request {
            return ModeDisplay::Requested(m);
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
                if self.takeover == Takeover::Active {
                    ModeDisplay::ManualConsole
                } else if control == Some(Control::Gcs) {
                    ModeDisplay::ManualOtherGcs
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
            Overlay::ConfirmReset | Overlay::ConfirmRestart | Overlay::ConfirmUpload => {
                InputMode::Confirm
            }
            Overlay::ConfirmQuit => InputMode::ConfirmQuit,
            Overlay::Params => {
                let p = &self.params;
                if p.path.is_some() || p.filtering {
                    InputMode::ParamText
                } else if p.diff.is_some() {
                    InputMode::ParamDiff
                } else if p.editing.is_some() {
                    InputMode::ParamEdit
                } else {
                    InputMode::Params
                }
            }
        }
    }

    /// Takes in one frame from the link: link health, then the decoded message.
    pub fn receive(&mut self, now: Duration, frame: &Frame) {
        self.now = self.now.max(now);
        if (frame.header.sysid, frame.header.compid) == self.me {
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
                    let boat = (frame.header.sysid, frame.header.compid);
                    self.link.boat = Some(boat);
                    // A live console asks the boat for the mission it sails (a replay reads
                    // it from the log).
                    if self.replay.is_none() && self.boat_mission.state == Download::Idle {
                        self.boat_mission.start(boat, self.now);
                    }
                    // The file of `--upload` is offered once, when the boat is first heard.
                    if self.replay.is_none()
                        && self.upload.is_some()
                        && !self.upload_offered
                        && self.overlay == Overlay::None
                    {
                        self.upload_offered = true;
                        self.overlay = Overlay::ConfirmUpload;
                        self.dirty = true;
                    }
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
                self.boat_time(e.time_boot_ms);
                self.follow_attempt(e.kind, e.attempt);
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
                    boot: self.boot.boot(),
                    origin: TackOrigin::said(e.origin).unwrap_or(self.manoeuvre_origin),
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
                self.boat_time(s.time_boot_ms);
                self.task_now(s.task_index, false);
                self.boat.sailing = Some(*s);
                if self.boat.wind.is_none() {
                    self.boat.wind = Some((s.true_wind_direction, s.true_wind_speed));
                }
            }
            Message::CommandAck(a) => {
                if self.requests.answer(a, self.me) == AckFor::Us {
                    self.command_answered(a.command, a.result);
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

    /// This console's command answered.
    fn command_answered(&mut self, command: u16, result: CommandResult) {
        let name = command_name(command);
        if result == CommandResult::Accepted {
            self.log(Level::Info, format!("{name}: accepted"));
            match command {
                MAV_CMD_WINDWARD_TACK_NOW => self.tack_now_accepted = Some(self.now),
                MAV_CMD_WINDWARD_RESET_SELECTOR => self.forget_procedures(),
                _ => {}
            }
        } else {
            self.log(Level::Warning, format!("{name}: refused ({result:?})"));
            if command == MAV_CMD_DO_SET_MODE {
                self.mode_refused();
            }
        }
    }

    /// The selector's figures shown are no longer the boat's: unknown until it sends them.
    fn forget_procedures(&mut self) {
        self.procedures.clear();
        self.dirty = true;
    }

    /// A time stamp of the boat's clock: notices a restart (see [`crate::boot`]).
    fn boat_time(&mut self, time_boot_ms: u32) {
        if let Some(r) = self.boot.observe(self.now, time_boot_ms) {
            self.log(
                Level::Error,
                format!(
                    "boat restarted: its clock went from {} back to {}; earlier figures kept apart",
                    crate::ui::history::clock(f64::from(r.before_ms) / 1000.0),
                    crate::ui::history::clock(f64::from(r.after_ms) / 1000.0),
                ),
            );
            self.procedures_before_restart = std::mem::take(&mut self.procedures);
            self.link.stream = StreamStats::default();
            self.attempt_started = None;
            self.boat.mission = None;
        }
    }

    /// The attempt timer and the manoeuvre's origin, from a tack event.
    fn follow_attempt(&mut self, kind: TackEventKind, attempt: u8) {
        match kind {
            TackEventKind::Started => {
                // The manoeuvre's first attempt: who ordered it, as far as the console can
                // tell, for a boat that does not say.
                if attempt <= 1 {
                    let operator = self
                        .tack_now_accepted
                        .is_some_and(|t| self.now.saturating_sub(t) <= OPERATOR_TACK_WINDOW);
                    self.manoeuvre_origin = if operator {
                        TackOrigin::OperatorGuessed
                    } else {
                        TackOrigin::Unknown
                    };
                }
                self.attempt_started = Some(self.now);
            }
            TackEventKind::Completed => {
                self.attempt_started = None;
                self.tack_now_accepted = None;
            }
            _ => self.attempt_started = None,
        }
    }

    fn mode_refused(&mut self) {
        self.mode_request = None;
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
                    let text = if self.replay.is_some() {
                        "log: boat heartbeat"
                    } else {
                        "link: boat heartbeat"
                    };
                    self.log(Level::Info, text);
                }
                let mode = RoverMode::from_custom_mode(h.custom_mode);
                if self.boat.mode.is_some_and(|old| old != mode) {
                    self.log(Level::Info, format!("mode: {}", mode_name(mode)));
                }
                self.boat.mode = Some(mode);
                if self.mode_request.is_some_and(|(m, _)| m == mode) {
                    self.mode_request = None;
                }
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
                self.boat_time(p.time_boot_ms);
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
                self.boat_time(a.time_boot_ms);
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
            // MISSION_CURRENT counts mission items: the task is the one starting at or before.
            MavMessage::MISSION_CURRENT(m) => {
                if let Some(index) = self
                    .mission
                    .as_ref()
                    .and_then(|map| map.task_of_item(m.seq))
                {
                    self.task_now(index, false);
                }
            }
            MavMessage::MISSION_COUNT(_)
            | MavMessage::MISSION_ITEM_INT(_)
            | MavMessage::MISSION_ACK(_)
            | MavMessage::MISSION_REQUEST_INT(_) => {
                let news = self.boat_mission.feed(m, self.now);
                self.mission_news(news);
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
                    // The boat's own announcement of a task change is the console's one line.
                    match crate::target::task_announcement(&text) {
                        Some(index) => self.task_now(index, true),
                        None => self.log(level, text),
                    }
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

    /// The boat's task is `index` (0-based; `announced` by the boat's STATUSTEXT): a change is
    /// logged once, 1-based, of the mission's task count, with its mark, whichever of
    /// MISSION_CURRENT, WINDWARD_SAILING_STATE and the boat's STATUSTEXT tells it first.
    fn task_now(&mut self, index: u16, announced: bool) {
        let known = self.boat.mission;
        let total = self
            .mission
            .as_ref()
            .map_or(0, |m| u16::try_from(m.tasks.len()).unwrap_or(u16::MAX));
        if known.is_some_and(|(c, _)| c != index) || (known.is_none() && announced) {
            let line = crate::target::task_line(self.mission.as_ref(), index, total);
            self.log(Level::Info, line);
        }
        self.boat.mission = Some((index, total));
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
        let (rudder_us, sheet_us) = self.pulses();
        Outgoing::RcOverride {
            rudder_us,
            sheet_us,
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
        if let Some((mode, since)) = self.mode_request
            && self.now.saturating_sub(since) >= MODE_TIMEOUT
        {
            self.mode_request = None;
            self.log(
                Level::Warning,
                format!("mode {} not confirmed by the boat", mode_name(mode)),
            );
        }
        let (mission_out, news) = self.boat_mission.poll(self.now);
        out.extend(
            mission_out
                .into_iter()
                .map(|m| Outgoing::Mission(Box::new(m))),
        );
        self.mission_news(news);
        for c in self.requests.expire(self.now) {
            self.log(Level::Warning, format!("{}: no answer", command_name(c)));
        }
        self.link.roll(self.now);
        if self.console_steers()
            && self
                .last_rc_sent
                .is_none_or(|t| self.now.saturating_sub(t) >= RC_PERIOD)
        {
            out.push(self.rc_now());
        }
        self.param_timeouts();
        // Ages and the attempt timer count on the screen once a second.
        let age = self.heartbeat_age().map(|a| a.as_secs());
        if age != self.shown_age_s {
            if age == Some(LINK_TIMEOUT.as_secs()) {
                let text = if self.replay.is_some() {
                    "log: no heartbeat for 5 s"
                } else {
                    "link lost: no heartbeat for 5 s"
                };
                self.log(Level::Error, text);
            }
            self.shown_age_s = age;
            self.dirty = true;
        }
        let attempt = self.attempt_elapsed().map(|a| a.as_secs());
        if attempt != self.shown_attempt_s {
            self.shown_attempt_s = attempt;
            self.dirty = true;
        }
        out
    }

    /// Applies an operator action at `now`; returns what to send.
    pub fn update(&mut self, now: Duration, action: Action) -> Vec<Outgoing> {
        self.now = self.now.max(now);
        self.dirty = true;
        let out = self.act(action);
        for c in out.iter().filter_map(Outgoing::command) {
            self.requests.sent(c, self.now);
        }
        out
    }

    fn act(&mut self, action: Action) -> Vec<Outgoing> {
        if self.overlay == Overlay::Params && action.edits_params() {
            return self.param_action(action);
        }
        let mut out = Vec::new();
        match action {
            Action::Quit => {
                if self.console_steers() && self.replay.is_none() {
                    // Never leave the boat steered by nobody without asking.
                    self.overlay = Overlay::ConfirmQuit;
                } else {
                    self.quit = true;
                }
            }
            Action::QuitHandBack => {
                self.overlay = Overlay::None;
                self.takeover = Takeover::HandingBack { since: self.now };
                self.log(Level::Info, "quit: hand back, AUTO requested");
                out.push(Outgoing::SetMode(RoverMode::Auto));
                out.push(Outgoing::RcRelease);
                self.quit = true;
            }
            Action::QuitStayManual => {
                self.overlay = Overlay::None;
                self.steering.rudder_deg = 0.0;
                out.push(self.rc_now());
                // No release: the boat keeps the centred rudder until its own timeouts act.
                self.takeover = Takeover::None;
                self.log(Level::Warning, "quit: left in MANUAL, rudder centred");
                self.quit = true;
            }
            Action::ToggleHelp => {
                self.overlay = if self.overlay == Overlay::Help {
                    Overlay::None
                } else {
                    Overlay::Help
                };
            }
            Action::Close => {
                if self.overlay == Overlay::ConfirmUpload {
                    self.log(Level::Info, "mission upload cancelled: nothing sent");
                }
                self.overlay = Overlay::None;
            }
            Action::AskUpload => self.ask_upload(),
            Action::ToggleTakeover => match self.takeover {
                Takeover::None | Takeover::HandingBack { .. } => {
                    self.steering =
                        Steering::taking_over(self.boat.sailing.map(|s| f64::from(s.sheet)));
                    self.mode_request = None;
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
                self.mode_request = Some((mode, self.now));
                self.log(Level::Info, format!("mode {} requested", mode_name(mode)));
                out.push(Outgoing::SetMode(mode));
            }
            Action::Rudder(d) | Action::Sheet(d) => {
                if self.console_steers() {
                    if matches!(action, Action::Rudder(_)) {
                        let limit = self.rudder_limit();
                        self.steering.step_rudder(d, limit);
                    } else {
                        self.steering.step_sheet(d);
                    }
                    out.push(self.rc_now());
                } else {
                    self.log(Level::Warning, "not steering: press m to take over");
                }
            }
            Action::Centre => {
                self.steering.rudder_deg = 0.0;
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
                match n.checked_sub(1) {
                    Some(index) => out.extend(self.jump(index)),
                    None => self.log(Level::Warning, "tasks count from 1"),
                }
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
            Action::AskRestartMission => self.overlay = Overlay::ConfirmRestart,
            Action::AskResetSelector => self.overlay = Overlay::ConfirmReset,
            Action::Confirm => {
                match self.overlay {
                    Overlay::ConfirmReset => {
                        self.log(
                            Level::Info,
                            "reset selector requested: weights unknown until the boat sends them",
                        );
                        self.forget_procedures();
                        out.push(Outgoing::ResetSelector);
                    }
                    Overlay::ConfirmRestart => {
                        self.log(Level::Info, "restart mission requested");
                        out.push(Outgoing::RestartMission);
                    }
                    Overlay::ConfirmUpload => self.start_upload(),
                    _ => {}
                }
                self.overlay = Overlay::None;
            }
            Action::OpenParams => {
                self.overlay = Overlay::Params;
                if self.params.entries.is_empty() {
                    out.push(Outgoing::ParamRequestList);
                }
            }
            Action::RefreshParams => out.push(Outgoing::ParamRequestList),
            Action::ToggleView => self.show_charts = !self.show_charts,
            Action::View(v) => self.view.apply(v, &self.log),
            _ => {}
        }
        out
    }

    /// `U`: the confirmation of the file of `--upload`, when there is one and a boat to send
    /// it to.
    fn ask_upload(&mut self) {
        if self.replay.is_some() {
            self.log(Level::Warning, "a replay sends nothing");
        } else if self.upload.is_none() {
            self.log(
                Level::Warning,
                "no mission to upload: give one with windward connect --upload FILE",
            );
        } else if self.link.boat.is_none() {
            self.log(Level::Warning, "mission upload: no boat heard yet");
        } else {
            self.overlay = Overlay::ConfirmUpload;
        }
    }

    /// The operator confirmed: the upload starts (its messages go out from [`Self::tick`]).
    fn start_upload(&mut self) {
        let Some(up) = &self.upload else { return };
        let (summary, lists) = (up.summary(), up.lists.clone());
        match self.boat_mission.upload(lists, self.now) {
            Ok(()) => {
                self.upload_result = None;
                self.log(Level::Info, format!("mission upload: {summary}"));
            }
            Err(why) => {
                let text = format!("mission upload not started: {why}");
                self.upload_result = Some((false, text.clone()));
                self.log(Level::Warning, text);
            }
        }
    }

    /// The mission from the boat, or why it did not come.
    fn mission_news(&mut self, news: Option<MissionNews>) {
        match news {
            Some(MissionNews::Uploaded) => {
                let name = self
                    .upload
                    .as_ref()
                    .map_or("the mission", |u| u.map.name.as_str());
                let text = format!("mission upload accepted: {name}; downloading it back");
                self.upload_result = Some((true, text.clone()));
                self.log(Level::Info, text);
                // The file's names are kept when the boat's course comes back the same.
                if let Some(u) = &self.upload {
                    self.mission = Some(u.map.clone());
                }
            }
            Some(MissionNews::UploadFailed(why)) => {
                let text = format!("mission upload refused: {why}");
                self.upload_result = Some((false, text.clone()));
                self.log(Level::Error, text);
            }
            Some(MissionNews::Mission(m)) => {
                let map = MissionMap::of(&m);
                // The file given is kept for its names when the boat sails the same course.
                if let Some(file) = &self.mission
                    && file.same_course(&map)
                {
                    let text = format!("mission from the boat: the course of {}", file.name);
                    self.log(Level::Info, text);
                    return;
                }
                let mut text = format!("mission from the boat: {} tasks", map.tasks.len());
                if let Some(file) = &self.mission {
                    text.push_str(&format!(", not {}'s course: the boat's drawn", file.name));
                }
                self.log(Level::Info, text);
                self.set_mission(map);
            }
            Some(MissionNews::Failed(why)) => {
                self.log(Level::Warning, format!("mission download: {why}"));
            }
            None => {}
        }
    }

    /// Draws `map`: the track so far is carried into its frame.
    pub fn set_mission(&mut self, map: MissionMap) {
        if let Some(old) = self.frame
            && old != map.frame
        {
            let points: Vec<(f64, f64)> = self.track.iter().copied().collect();
            self.track.clear();
            for (x, y) in points {
                let p = map
                    .frame
                    .to_local(old.to_latlon(sailing::geo::Point { x, y }));
                self.track.push((p.x, p.y));
            }
            if let Some((x, y)) = self.boat.position {
                let p = map
                    .frame
                    .to_local(old.to_latlon(sailing::geo::Point { x, y }));
                self.boat.position = Some((p.x, p.y));
            }
        }
        self.frame = Some(map.frame);
        self.mission = Some(map);
        self.dirty = true;
    }

    fn jump(&mut self, n: u16) -> Vec<Outgoing> {
        let label = self
            .mission
            .as_ref()
            .and_then(|m| m.tasks.get(usize::from(n)))
            .and_then(|t| t.label.clone().or(t.mark.clone()));
        let shown = u32::from(n) + 1;
        let text = match label {
            Some(l) => format!("jump to task {shown} ({l}) requested"),
            None => format!("jump to task {shown} requested"),
        };
        // The boat jumps by MISSION item: the one that starts the task.
        match self.mission.as_ref().and_then(|m| m.item_of_task(n)) {
            Some(seq) => {
                self.log(Level::Info, text);
                vec![Outgoing::JumpToTask(seq)]
            }
            None => {
                self.log(
                    Level::Warning,
                    format!("no task {shown} in the mission known"),
                );
                Vec::new()
            }
        }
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
    crate::paramfile::value_text(v, ty)
}
