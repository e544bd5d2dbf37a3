//! The real-time runtime: the vessel driven at the control rate by a tokio timer, the boat
//! (simulated or real) read and commanded at each tick, and the link served beside it.
//!
//! The control loop never waits on the link: uplink items are drained with `try_recv`, and
//! telemetry and events go out with `try_send` (dropped and counted when the link is behind).

pub mod battery;
pub mod boat_time;
pub mod cli;
pub mod hil;
pub mod mission_store;
pub mod params_table;
pub mod run_config;
pub mod statistics;
pub mod telemetry;

use crate::config::BoatConfig;
use crate::modes::{ChannelDemand, ModeConfig, ModeEvent, VehicleMode};
use crate::persist::{Notice, NoticeLevel};
use crate::sim::Setup;
use crate::vessel::{CommandOutcome, GroundCommand, Vessel};
use drivers::boat::{Boat, Commands, Readings};
use drivers::sim::Simulator;
use link::signing::BoatClock;
use link::{
    CommandRequest, CommandResult, Downlink, LinkAddress, LinkConfig, LinkHandle, LinkServer,
    RcChannels, Severity, Signing, SigningConfig, SigningKey, Transport, Uplink,
};
use mission_store::MissionStore;
use statistics::{AtomicFile, SaveReport, SaveStatistics, Snapshot, StatisticsWriter};
use std::future::Future;
use std::net::SocketAddr;
use std::path::PathBuf;
use std::time::Duration;
use tokio::sync::oneshot;
use tokio::task::JoinHandle;

/// What the runtime drives: the boat behind the boat interface, and its clock.
pub trait Backend: Send {
    /// The latest readings (their `time` is the boat's clock).
    fn readings(&mut self) -> Readings;
    /// Sends servo commands.
    fn command(&mut self, c: Commands);
    /// Called once per control period after the commands: a simulator advances its physics.
    fn tick(&mut self, _dt: f64) {}
    /// The UTC time of the latest GPS fix, since the Unix epoch, while the receiver has a
    /// fresh one (the signing clock follows it); None by default and for a simulator, whose
    /// time is the system clock's.
    fn gps_time(&mut self) -> Option<Duration> {
        None
    }
}

/// The simulated boat as a backend: its physics advance one control period per tick.
pub struct SimBackend(pub Simulator);

impl Backend for SimBackend {
    fn readings(&mut self) -> Readings {
        self.0.readings()
    }
    fn command(&mut self, c: Commands) {
        self.0.command(c);
    }
    fn tick(&mut self, dt: f64) {
        self.0.advance(dt);
    }
}

/// How the link is set up.
#[derive(Debug, Clone, PartialEq)]
pub struct LinkOptions {
    /// Addresses to serve (`udpin:HOST:PORT`, `udpout:HOST:PORT`, `serial:DEVICE:BAUD`).
    pub addresses: Vec<String>,
    /// MAVLink system id of the boat.
    pub system_id: u8,
    /// RC override channels of the rudder and the sheet.
    pub rc_channels: (u8, u8),
    /// Signing key file; with one, state-changing commands must be signed.
    pub signing_key: Option<PathBuf>,
    /// Where the signing timestamp persists (default: beside the key, `.timestamp`).
    pub signing_timestamp: Option<PathBuf>,
    /// Allow unsigned read-only traffic (heartbeats, parameter reads) with a key configured.
    pub allow_unsigned_read_only: bool,
    /// Log every frame sent and received to this .tlog (rotated at 64 MiB, 5 kept).
    pub tlog: Option<PathBuf>,
}

impl Default for LinkOptions {
    fn default() -> Self {
        Self {
            addresses: vec!["udpin:127.0.0.1:14550".to_string()],
            system_id: 1,
            rc_channels: (1, 3),
            signing_key: None,
            signing_timestamp: None,
            allow_unsigned_read_only: true,
            tlog: None,
        }
    }
}

/// Size at which the boat's flight log rotates.
pub const TLOG_MAX_BYTES: u64 = 64 * 1024 * 1024;
/// Rotated flight logs kept.
pub const TLOG_KEEP: usize = 5;

/// A link opened for a vessel.
pub struct OpenLink {
    /// The handle the control loop uses.
    pub handle: LinkHandle,
    /// The link's task.
    pub task: JoinHandle<()>,
    /// The address the first `udpin` transport bound (useful with port 0).
    pub udp_addr: Option<SocketAddr>,
    /// The boat's clock the link signs by: hand it GPS time ([`LoopOptions::clock`]).
    pub clock: BoatClock,
}

/// Opens the link for `vessel` on the addresses of `opts`. Must run within a tokio runtime.
/// A flight log that cannot be opened does not stop the boat: it becomes one of the vessel's
/// standing notices (told to every ground station as a STATUSTEXT ERROR).
pub async fn open_link(
    vessel: &mut Vessel,
    opts: &LinkOptions,
    shutdown: impl Future<Output = ()> + Send + 'static,
) -> Result<OpenLink, String> {
    let mut transports = Vec::new();
    let mut udp_addr = None;
    for a in &opts.addresses {
        let address: LinkAddress = a.parse().map_err(|e| format!("--link {a}: {e}"))?;
        let t = Transport::open(&address)
            .await
            .map_err(|e| format!("--link {a}: {e}"))?;
        if let (Transport::UdpIn(s), None) = (&t, udp_addr) {
            udp_addr = s.local_addr().ok();
        }
        transports.push(t);
    }
    let clock = BoatClock::new();
    let mut notes = Vec::new();
    let signing = match &opts.signing_key {
        None => None,
        Some(path) => {
            let key = SigningKey::load(path).map_err(|e| e.to_string())?;
            let ts = opts
                .signing_timestamp
                .clone()
                .unwrap_or_else(|| path.with_extension("timestamp"));
            let config = SigningConfig {
                allow_unsigned_read_only: opts.allow_unsigned_read_only,
                clock: clock.clone(),
                ..SigningConfig::new(key)
            };
            let store = Box::new(link::signing::FileTimestampStore::new(ts.clone()));
            let signing = Signing::new(config, store, link::unix_now())
                .map_err(|e| format!("{}: signing timestamp: {e}", ts.display()))?;
            if let Some(p) = signing.start_pull_back() {
                // The way back from a timestamp stored from the future: said, not silent.
                tracing::warn!("{}: {p}", ts.display());
                notes.push(Downlink::StatusText {
                    severity: Severity::Warning,
                    text: p.to_string(),
                });
            }
            Some(signing)
        }
    };
    let params = vessel.params();
    let config = LinkConfig {
        system_id: opts.system_id,
        rc_channels: RcChannels {
            rudder: opts.rc_channels.0,
            sheet: opts.rc_channels.1,
        },
        params: params_table::param_table(params)?,
        tlog: opts.tlog.as_ref().and_then(|path| flight_log(vessel, path)),
        version: version_info(opts.system_id),
        ..LinkConfig::default()
    };
    let (handle, task) = LinkServer::start(config, signing, transports, shutdown);
    for n in notes {
        handle.downlink.send(n);
    }
    Ok(OpenLink {
        handle,
        task,
        udp_addr,
        clock,
    })
}

/// What AUTOPILOT_VERSION says: the autopilot crate's version, and a uid stable for this
/// machine and system id (FNV-1a of `/etc/machine-id` when it can be read, of nothing
/// otherwise, with the system id in its lowest byte).
pub fn version_info(system_id: u8) -> link::core::VersionInfo {
    let part = |s: &str| s.parse::<u8>().unwrap_or(0);
    let mut v = env!("CARGO_PKG_VERSION").split(['.', '-']);
    let version = (
        part(v.next().unwrap_or("0")),
        part(v.next().unwrap_or("0")),
        part(v.next().unwrap_or("0")),
    );
    let machine = std::fs::read("/etc/machine-id").unwrap_or_default();
    let hash = sailing::fingerprint::fnv1a64(&machine);
    link::core::VersionInfo {
        version,
        uid: (hash & !0xff) | u64::from(system_id),
    }
}

/// The flight log's configuration, when the file can be opened for appending; otherwise a
/// standing notice on the vessel, and no flight log.
fn flight_log(vessel: &mut Vessel, path: &std::path::Path) -> Option<link::tlog::TlogConfig> {
    let config = link::tlog::TlogConfig {
        path: path.to_path_buf(),
        max_bytes: TLOG_MAX_BYTES,
        keep: TLOG_KEEP,
    };
    // Opening appends nothing: the link opens it again the same way.
    match link::tlog::TlogWriter::open(config.clone()) {
        Ok(_) => Some(config),
        Err(e) => {
            let text = format!("no flight log: cannot open {}: {e}", path.display());
            tracing::error!("{text}");
            vessel.add_notice(Notice {
                level: NoticeLevel::Error,
                text,
            });
            None
        }
    }
}

/// A notice as a STATUSTEXT.
fn notice_text(n: &Notice) -> Downlink {
    Downlink::StatusText {
        severity: match n.level {
            NoticeLevel::Warning => Severity::Warning,
            NoticeLevel::Error => Severity::Error,
        },
        text: n.text.clone(),
    }
}

fn ack(req: &CommandRequest, outcome: &CommandOutcome) -> Vec<Downlink> {
    let mut out = Vec::new();
    let result = match outcome {
        CommandOutcome::Accepted => CommandResult::Accepted,
        CommandOutcome::Refused(why) => {
            let text = format!("refused: {why}");
            // The reason goes where the command came from, like its acknowledgement.
            out.push(match req.ack {
                Some(target) => Downlink::StatusReply {
                    target,
                    severity: Severity::Warning,
                    text,
                },
                None => Downlink::StatusText {
                    severity: Severity::Warning,
                    text,
                },
            });
            CommandResult::Denied
        }
    };
    if let Some(a) = req.ack(result) {
        out.insert(0, a);
    }
    out
}

/// What an RC override field asks of the vessel's channel.
fn channel_demand(f: link::RcField) -> ChannelDemand<u16> {
    match f {
        link::RcField::Ignore => ChannelDemand::Keep,
        link::RcField::Release => ChannelDemand::Release,
        link::RcField::Pulse(us) => ChannelDemand::Set(us),
    }
}

/// Applies one uplink item to the vessel, at the time of its last step (the boat's clock);
/// returns what to send back. RC overrides and heartbeats only feed the vessel's mode logic,
/// which alone decides their expiry and the ground station's loss. Mission uploads and clears
/// are decided by `missions` ([`MissionStore`]), which also names the task of a mission item.
pub fn handle_uplink(vessel: &mut Vessel, missions: &mut MissionStore, u: Uplink) -> Vec<Downlink> {
    match u {
        Uplink::RcOverride(o) => {
            vessel.command(GroundCommand::RcOverride {
                rudder: channel_demand(o.rudder),
                sheet: channel_demand(o.sheet),
            });
            Vec::new()
        }
        Uplink::GcsHeartbeat { .. } => {
            vessel.command(GroundCommand::GcsHeartbeat);
            Vec::new()
        }
        Uplink::ManualControl(o) => {
            vessel.command(GroundCommand::ManualControl {
                rudder: channel_demand(o.rudder),
                sheet: channel_demand(o.sheet),
            });
            Vec::new()
        }
        Uplink::GcsConnected { .. } => Vec::new(),
        Uplink::Command(req) => {
            let cmd = match req.command {
                link::Command::SetMode(m) => match m.vehicle() {
                    Some(mode) => GroundCommand::SetMode(mode),
                    None => {
                        return ack(
                            &req,
                            &CommandOutcome::Refused(format!(
                                "mode {} is not a Windward mode ({})",
                                m.custom_mode(),
                                VehicleMode::numbers_text()
                            )),
                        );
                    }
                },
                link::Command::TackNow => GroundCommand::TackNow,
                link::Command::RestartMission => GroundCommand::RestartMission,
                link::Command::JumpToTask(seq) => match missions.task_of_seq(seq) {
                    Some(task) => GroundCommand::JumpToTask(task),
                    None => {
                        return ack(
                            &req,
                            &CommandOutcome::Refused(format!("no task at mission item {seq}")),
                        );
                    }
                },
                link::Command::ResetSelector => GroundCommand::ResetSelector,
                link::Command::Arm { arm, force } => GroundCommand::Arm { arm, force },
                link::Command::SetHome(at) => GroundCommand::SetHome(
                    at.map(|(lat, lon)| (f64::from(lat) / 1e7, f64::from(lon) / 1e7)),
                ),
            };
            let outcome = vessel.command(cmd);
            ack(&req, &outcome)
        }
        Uplink::ParamSet {
            request,
            name,
            value,
            ..
        } => param_answer(vessel, request, &name, value),
        Uplink::MissionUpload {
            decision,
            mission_type,
            items,
        } => vec![missions.upload(vessel, decision, mission_type, items)],
        Uplink::MissionClear {
            decision,
            mission_type,
        } => vec![missions.clear(vessel, decision, mission_type)],
    }
}

/// The one answer to a PARAM_SET: the vessel checks every rule before anything is applied,
/// and the link is given the values in force (the new one, or the old one and why).
fn param_answer(
    vessel: &mut Vessel,
    request: link::ParamRequest,
    name: &str,
    value: f32,
) -> Vec<Downlink> {
    match vessel.set_param(name, f64::from(value)) {
        Ok(change) => vec![Downlink::ParamAnswer {
            request,
            values: change
                .values
                .iter()
                .map(|(n, v)| ((*n).to_string(), *v as f32))
                .collect(),
            refused: None,
        }],
        Err(e) => {
            let old = vessel.params().get(name).unwrap_or(f64::from(value));
            vec![Downlink::ParamAnswer {
                request,
                values: vec![(name.to_string(), old as f32)],
                refused: Some(format!("param refused: {e}")),
            }]
        }
    }
}

/// How the control loop runs.
#[derive(Debug, Clone, PartialEq)]
pub struct LoopOptions {
    /// Control steps per second of the boat's time.
    pub control_hz: f64,
    /// Boat seconds per wall second (1 on the boat; a simulator may run faster).
    pub speed: f64,
    /// Where the selector's statistics persist: loaded at start, written atomically after
    /// every recorded attempt.
    pub statistics: Option<PathBuf>,
    /// Print a line on standard output after each save (`statistics saved: N attempts`).
    pub report_saves: bool,
    /// The link's boat clock, fed the backend's GPS time at each tick (None: not fed).
    pub clock: Option<BoatClock>,
    /// Where a mission uploaded by a ground station persists ([`MissionStore`]); one found
    /// there at start is sailed instead of the vessel's. None: uploads are sailed, not kept.
    pub mission_store: Option<PathBuf>,
}

impl Default for LoopOptions {
    fn default() -> Self {
        Self {
            control_hz: 10.0,
            speed: 1.0,
            statistics: None,
            report_saves: false,
            clock: None,
            mission_store: None,
        }
    }
}

/// Loads the statistics file into the vessel, if it exists. Never stops the boat: a file that
/// does not parse is set aside (renamed beside itself) and learning starts afresh; one that
/// cannot be read is left alone and not written; entries the strategy refuses are kept in the
/// file. Each of these is logged and becomes a standing notice for the ground station.
pub fn load_statistics(vessel: &mut Vessel, path: &std::path::Path) -> Result<(), String> {
    let now = link::unix_now().as_secs();
    let loaded = crate::persist::load_or_set_aside(path, now);
    let found = loaded.document != crate::persist::StatisticsFile::default();
    for n in &loaded.notes {
        match n.level {
            NoticeLevel::Warning => tracing::warn!("{}", n.text),
            NoticeLevel::Error => tracing::error!("{}", n.text),
        }
    }
    for note in vessel.restore_statistics(loaded) {
        tracing::warn!("{}: {note}", path.display());
    }
    if found {
        tracing::info!("{}: selector statistics restored", path.display());
    } else {
        tracing::info!("{}: no statistics yet", path.display());
    }
    Ok(())
}

/// The attempts the vessel's selector has recorded.
fn attempts(vessel: &Vessel) -> u64 {
    vessel
        .helm()
        .selector()
        .ranking()
        .iter()
        .map(|r| u64::from(r.attempts))
        .sum()
}

/// Runs the control loop until `shutdown` resolves: read, step, command, publish, persist.
/// The statistics (with `opts.statistics`) are saved by a [`StatisticsWriter`] thread, never
/// on the tick; the last snapshot is written before this returns.
pub async fn control_loop<B: Backend>(
    vessel: &mut Vessel,
    boat: &mut B,
    link: &mut LinkHandle,
    opts: &LoopOptions,
    shutdown: impl Future<Output = ()>,
) {
    let mut writer = match &opts.statistics {
        Some(path) if vessel.statistics_writable() => {
            match StatisticsWriter::spawn(path.clone(), Box::new(AtomicFile), opts.report_saves) {
                Ok(w) => Some(w),
                Err(e) => {
                    let text = format!(
                        "{}: cannot start the statistics writer ({e}): statistics will not be saved",
                        path.display()
                    );
                    tracing::error!("{text}");
                    vessel.add_notice(Notice {
                        level: NoticeLevel::Error,
                        text,
                    });
                    None
                }
            }
        }
        _ => None,
    };
    control_loop_with(vessel, boat, link, opts, writer.as_mut(), shutdown).await;
    if let Some(w) = writer {
        for r in w.finish() {
            if let SaveReport::Failed(e) = r {
                tracing::error!("statistics not saved at shutdown: {e}");
            }
        }
    }
}

/// [`control_loop`] persisting through `saver` (none: statistics are not saved). What
/// `saver` reports is sent to the ground station; the vessel's standing notices are sent at
/// the start and to every ground station that connects.
pub async fn control_loop_with<B: Backend, S: SaveStatistics>(
    vessel: &mut Vessel,
    boat: &mut B,
    link: &mut LinkHandle,
    opts: &LoopOptions,
    mut saver: Option<&mut S>,
    shutdown: impl Future<Output = ()>,
) {
    let dt = 1.0 / opts.control_hz;
    let speed = if opts.speed.is_finite() && opts.speed > 0.0 {
        opts.speed
    } else {
        1.0
    };
    // The ground station's timeouts are in its seconds: `speed` boat seconds each.
    vessel.set_ground_time_scale(speed);
    let mut interval = tokio::time::interval(Duration::from_secs_f64(dt / speed));
    interval.set_missed_tick_behavior(tokio::time::MissedTickBehavior::Skip);
    tokio::pin!(shutdown);
    let mut gps_clock = opts.clock.clone().map(boat_time::GpsClockFeed::new);
    // A save failing now, told again to a ground station that connects.
    let mut save_failing: Option<Downlink> = None;
    let mut tack_events = telemetry::EventEncoder::new();
    let mut missions = match &opts.mission_store {
        Some(path) => MissionStore::open(path, vessel),
        None => MissionStore::in_memory(vessel),
    };
    for d in missions.in_force() {
        link.downlink.send(d);
    }
    for n in vessel.notices() {
        link.downlink.send(notice_text(n));
    }
    loop {
        tokio::select! {
            _ = &mut shutdown => break,
            _ = interval.tick() => {}
        }
        // Everything that came in since the last tick, without waiting.
        while let Ok(u) = link.uplink.try_recv() {
            if matches!(u, Uplink::GcsConnected { .. }) {
                for n in vessel.notices() {
                    link.downlink.send(notice_text(n));
                }
                if let Some(d) = &save_failing {
                    link.downlink.send(d.clone());
                }
            }
            for d in handle_uplink(vessel, &mut missions, u) {
                link.downlink.send(d);
            }
        }
        let r = boat.readings();
        let gps_time = boat.gps_time();
        if let (Some(feed), Some(gps)) = (&mut gps_clock, gps_time)
            && let Some(line) = feed.feed(gps, link::unix_now())
        {
            tracing::info!("{line}");
            link.downlink.send(Downlink::StatusText {
                severity: Severity::Info,
                text: line,
            });
        }
        let step = vessel.step(&r);
        // A ground station back after a loss hears the standing notices again, as a new one.
        if step
            .modes
            .events
            .iter()
            .any(|e| matches!(e, ModeEvent::GcsRegained { .. }))
        {
            for n in vessel.notices() {
                link.downlink.send(notice_text(n));
            }
            if let Some(d) = &save_failing {
                link.downlink.send(d.clone());
            }
        }
        if let Some(c) = step.commands {
            boat.command(c);
        }
        boat.tick(dt);
        if let Some(s) = saver.as_deref_mut() {
            if step.statistics_changed {
                s.submit(Snapshot {
                    document: vessel.statistics(),
                    attempts: attempts(vessel),
                });
            }
            while let Some(report) = s.try_report() {
                let d = match report {
                    SaveReport::Failed(e) => {
                        let d = Downlink::StatusText {
                            severity: Severity::Error,
                            text: format!("statistics not saved: {e}"),
                        };
                        save_failing = Some(d.clone());
                        d
                    }
                    SaveReport::Recovered => {
                        save_failing = None;
                        Downlink::StatusText {
                            severity: Severity::Info,
                            text: "statistics saved again".into(),
                        }
                    }
                };
                log_event(r.time, &d);
                link.downlink.send(d);
            }
        }
        let mut t = telemetry::telemetry(vessel, &r, &step);
        t.utc_us = gps_time.map(|d| u64::try_from(d.as_micros()).unwrap_or(u64::MAX));
        missions.report(&mut t, vessel);
        link.downlink.send(Downlink::Telemetry(Box::new(t)));
        for d in missions.reached(&step) {
            link.downlink.send(d);
        }
        for d in tack_events.events(r.time, &step) {
            log_event(r.time, &d);
            link.downlink.send(d);
        }
    }
}

/// Logs an event with tracing as it goes down the link.
fn log_event(time: f64, d: &Downlink) {
    match d {
        Downlink::StatusText { severity, text } => match severity {
            Severity::Emergency | Severity::Alert | Severity::Critical | Severity::Error => {
                tracing::error!(time, "{text}")
            }
            Severity::Warning => tracing::warn!(time, "{text}"),
            _ => tracing::info!(time, "{text}"),
        },
        Downlink::TackEvent(e) => tracing::info!(
            time,
            kind = ?e.kind,
            procedure = %e.procedure_name,
            duration = e.duration,
            attempt = e.attempt,
            "tack event"
        ),
        _ => {}
    }
}

/// Sets up logging to standard error; the level comes from `RUST_LOG` (error, warn, info,
/// debug, trace; default info). Calling it twice is harmless.
pub fn init_logging() {
    let level = match std::env::var("RUST_LOG")
        .unwrap_or_default()
        .to_ascii_lowercase()
        .as_str()
    {
        "error" => tracing::Level::ERROR,
        "warn" => tracing::Level::WARN,
        "debug" => tracing::Level::DEBUG,
        "trace" => tracing::Level::TRACE,
        _ => tracing::Level::INFO,
    };
    let _ = tracing_subscriber::fmt()
        .with_max_level(level)
        .with_writer(std::io::stderr)
        .with_ansi(false)
        .try_init();
}

/// Options of a simulated boat run in real time with its link.
#[derive(Debug, Clone, PartialEq)]
pub struct SimHostOptions {
    /// Scenario file.
    pub scenario: PathBuf,
    /// Mission file.
    pub mission: PathBuf,
    /// Boat configuration file.
    pub config: PathBuf,
    /// Seed.
    pub seed: u64,
    /// Link addresses.
    pub links: Vec<String>,
}

/// A simulated boat sailing in real time, serving its link, until shut down.
pub struct SimHost {
    udp_addr: Option<SocketAddr>,
    stop: Option<oneshot::Sender<()>>,
    task: JoinHandle<()>,
}

impl SimHost {
    /// The address the first `udpin` link bound.
    pub fn udp_addr(&self) -> Option<SocketAddr> {
        self.udp_addr
    }

    /// Stops the boat and its link, and waits for them.
    pub async fn shutdown(mut self) {
        if let Some(s) = self.stop.take() {
            let _ = s.send(());
        }
        let _ = (&mut self.task).await;
    }

    /// Waits until the boat stops by itself (it does not, unless its link fails).
    pub async fn wait(self) {
        let _ = self.task.await;
    }
}

/// A vessel and its simulated boat from files.
pub fn sim_vessel(
    scenario: &std::path::Path,
    mission: &std::path::Path,
    config: &std::path::Path,
    seed: u64,
    strategy: &str,
) -> Result<(Vessel, SimBackend), String> {
    let boat = BoatConfig::load(config).map_err(|e| e.to_string())?;
    let strategy = boat.strategy_flag(strategy)?;
    let setup = Setup::load(scenario, mission, boat)?;
    let sim = setup.simulator(seed);
    let vessel = Vessel::new(
        setup.boat.clone(),
        ModeConfig::default(),
        setup.mission.clone(),
        strategy,
        seed,
    )?;
    Ok((vessel, SimBackend(sim)))
}

/// The vessel and simulated boat [`start_sim`] sails: the selection strategy is the one the
/// boat configuration names, as on the boat.
pub fn host_vessel(opts: &SimHostOptions) -> Result<(Vessel, SimBackend), String> {
    sim_vessel(
        &opts.scenario,
        &opts.mission,
        &opts.config,
        opts.seed,
        "config",
    )
}

/// Starts a simulated boat in real time with its link (within a tokio runtime).
pub async fn start_sim(opts: SimHostOptions) -> Result<SimHost, String> {
    let link_opts = LinkOptions {
        addresses: opts.links.clone(),
        ..LinkOptions::default()
    };
    start_sim_with(opts, link_opts).await
}

/// [`start_sim`] with these link options (a signing key, for one); their addresses are the
/// link's, `opts.links` unused.
pub async fn start_sim_with(
    opts: SimHostOptions,
    link_opts: LinkOptions,
) -> Result<SimHost, String> {
    let (mut vessel, mut boat) = host_vessel(&opts)?;
    let (stop_link_tx, stop_link_rx) = oneshot::channel::<()>();
    let OpenLink {
        mut handle,
        task: link_task,
        udp_addr,
        ..
    } = open_link(&mut vessel, &link_opts, async {
        let _ = stop_link_rx.await;
    })
    .await?;
    let (stop_tx, stop_rx) = oneshot::channel::<()>();
    let task = tokio::spawn(async move {
        control_loop(
            &mut vessel,
            &mut boat,
            &mut handle,
            &LoopOptions::default(),
            async {
                let _ = stop_rx.await;
            },
        )
        .await;
        let _ = stop_link_tx.send(());
        let _ = link_task.await;
    });
    Ok(SimHost {
        udp_addr,
        stop: Some(stop_tx),
        task,
    })
}
