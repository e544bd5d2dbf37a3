//! The sans-IO link: frames and time in, uplink items and frames out. No socket, no clock, no
//! task: the server feeds it, and the tests drive it with explicit times.
//!
//! Every frame comes in with its [`Route`] and goes out with a [`Dest`]: telemetry and events
//! to every fixed far end and every peer ([`PeerTable`] says who earns that place), answers to
//! the route that asked only. Requests that cause answers (PARAM_REQUEST_LIST and _READ,
//! PARAM_SET, COMMAND_LONG / _INT, SET_MODE, MISSION_SET_CURRENT) are admitted against an
//! answer budget counted in frames ([`LinkConfig::answer_budget`]): one per fixed route and per
//! the station in control, and for every other UDP peer its own plus one shared by all of them,
//! so a flood of requests from any number of senders costs a bounded trickle of frames, none
//! of them to the station in control. A request over the budget, or from a sender that is not a
//! peer, is dropped and counted (`LinkStats::requests_limited`). The owner's COMMAND_ACK and
//! [`Downlink::StatusReply`] go where the command came from (remembered for the last
//! [`PENDING_ACKS`] commands).

mod services;

use std::collections::VecDeque;
use std::time::Duration;

mod mission;
pub use services::{VersionInfo, capabilities, ftp_answer, interval_of};

use crate::dialect::generated::MavType;
use crate::dialect::generated::{MavMessage, MavParamType, PARAM_VALUE_DATA};

use crate::budget::{Budget, BudgetRate};
use crate::dialect::{CommandAck, CommandResult, DecodeError, Message, TackEvent};
use crate::frame::{Frame, Framer, Header};
use crate::gcs::GcsTracker;
use crate::params::{ParamError, ParamRequest, ParamTable};
use crate::parser::FrameParser;
use crate::peers::{Dest, MAX_PEERS, PeerTable, Route};
use crate::rc::{RcChannels, RcOverrideState};
use crate::signing::{Signing, Verdict};
use crate::stats::{LinkStats, RateMeter};
use crate::telemetry::{Severity, Telemetry, TelemetryEncoder, TelemetryRates, status_text};
use crate::uplink::{AckTarget, Command, CommandRequest, Uplink, command_from};

/// The current time, twice: a monotonic clock (any origin) for rates and timeouts, and the wall
/// clock (since the Unix epoch) for signing timestamps.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Now {
    /// Monotonic time.
    pub mono: Duration,
    /// Wall-clock time since the Unix epoch.
    pub unix: Duration,
}

/// One item from the owner to the link.
#[derive(Debug, Clone, PartialEq)]
pub enum Downlink {
    /// The latest telemetry (sent at the configured rates).
    Telemetry(Box<Telemetry>),
    /// An event or fault, sent at once as STATUSTEXT.
    StatusText {
        /// Severity.
        severity: Severity,
        /// Text (chunked when longer than 50 bytes).
        text: String,
    },
    /// A tack event, sent at once.
    TackEvent(TackEvent),
    /// A text answering a command (why it was refused): sent, like the command's
    /// acknowledgement, only where the command came from.
    StatusReply {
        /// The command answered (as in its [`CommandAck`](Downlink::CommandAck)).
        target: AckTarget,
        /// Severity.
        severity: Severity,
        /// Text (chunked when longer than 50 bytes).
        text: String,
    },
    /// The answer to a command, sent where the command came from.
    CommandAck {
        /// Whom to answer.
        target: AckTarget,
        /// The result.
        result: CommandResult,
    },
    /// The owner's answer to an [`Uplink::ParamSet`]: the values in force after it, the
    /// parameter asked for first (the new value, or the old one when `refused`), then any other
    /// the change moved. The first goes to the asker as its one PARAM_VALUE (followed by a
    /// STATUSTEXT saying why when refused), the others to everyone.
    ParamAnswer {
        /// The request answered.
        request: ParamRequest,
        /// Name and value in force of each parameter, the one asked for first.
        values: Vec<(String, f32)>,
        /// Why the value was refused (None: accepted).
        refused: Option<String>,
    },
    /// The owner changed a parameter itself: update the table and tell the ground.
    ParamUpdate {
        /// Name.
        name: String,
        /// New value.
        value: f32,
    },
    /// Any other message, sent as is.
    Message(Message),
    /// The owner's verdict on an [`Uplink::MissionUpload`] or [`Uplink::MissionClear`]: the
    /// MISSION_ACK `result` to the ground station that asked, after `text` (why, naming the
    /// item) as a STATUSTEXT to it alone. Accepted: the uploaded items are in force.
    MissionAnswer {
        /// The decision answered.
        decision: crate::mission::protocol::server::Decision,
        /// MAV_MISSION_ACCEPTED, or why not.
        result: crate::dialect::generated::MavMissionResult,
        /// A text for the asker (None: nothing to say).
        text: Option<String>,
    },
    /// The items of `mission_type` the boat has in force (what a download returns): at start,
    /// and whenever the owner changes them itself.
    MissionInForce {
        /// The mission type.
        mission_type: crate::dialect::generated::MavMissionType,
        /// The items, in order.
        items: Vec<crate::mission::protocol::Item>,
    },
    /// A mission item reached: MISSION_ITEM_REACHED to everyone.
    MissionItemReached {
        /// The item's seq.
        seq: u16,
    },
}

impl CommandRequest {
    /// The downlink item acknowledging this command with `result` (None when the message that
    /// carried it has no acknowledgement).
    pub fn ack(&self, result: CommandResult) -> Option<Downlink> {
        self.ack
            .map(|target| Downlink::CommandAck { target, result })
    }
}

/// Link settings.
#[derive(Debug, Clone)]
pub struct LinkConfig {
    /// Our system id (default 1).
    pub system_id: u8,
    /// Our component id (default 1, MAV_COMP_ID_AUTOPILOT1).
    pub component_id: u8,
    /// Telemetry rates.
    pub rates: TelemetryRates,
    /// RC channels of the rudder and the sheet (also the servo outputs in SERVO_OUTPUT_RAW).
    pub rc_channels: RcChannels,
    /// The parameters.
    pub params: ParamTable,
    /// PARAM_VALUE messages sent per poll while streaming the list (default 20).
    pub param_burst: usize,
    /// Answer frames a route may cause (default 100 at once, 50 a second); the burst is raised
    /// to the number of parameters when they are more, so a whole list can always be asked.
    pub answer_budget: BudgetRate,
    /// Log every frame sent and received to a .tlog.
    pub tlog: Option<crate::tlog::TlogConfig>,
    /// What AUTOPILOT_VERSION says.
    pub version: VersionInfo,
}

impl Default for LinkConfig {
    fn default() -> Self {
        Self {
            system_id: 1,
            component_id: 1,
            rates: TelemetryRates::default(),
            rc_channels: RcChannels::default(),
            params: ParamTable::new(),
            param_burst: 20,
            answer_budget: BudgetRate::default(),
            tlog: None,
            version: VersionInfo::default(),
        }
    }
}

/// A frame to send (its bytes); [`LinkCore::take_routed`] says where each goes.
pub type Outgoing = Vec<u8>;

/// Commands whose origin is remembered for the owner's acknowledgement.
pub const PENDING_ACKS: usize = 64;
/// Answer budgets and parameter streams kept (one per route that asked recently).
const MAX_ROUTES: usize = MAX_PEERS + 8;

/// The sans-IO link.
#[derive(Debug)]
pub struct LinkCore {
    system_id: u8,
    component_id: u8,
    framer: Framer,
    param_burst: usize,
    signing: Option<Signing>,
    encoder: TelemetryEncoder,
    /// The owner's latest telemetry; none before the first: the link announces nothing it
    /// has not been told (no HEARTBEAT saying MANUAL before the boat has said its mode).
    telemetry: Option<Telemetry>,
    params: ParamTable,
    param_streams: VecDeque<(Route, VecDeque<usize>)>,
    peers: PeerTable,
    answer_budget: BudgetRate,
    budgets: Vec<(Route, Budget)>,
    strangers: Budget,
    pending_acks: VecDeque<(AckTarget, Route)>,
    /// PARAM_SETs forwarded to the owner and who asked (the last [`PENDING_ACKS`]).
    pending_params: VecDeque<(ParamRequest, Dest)>,
    param_requests: u32,
    recent_acks: VecDeque<(AckTarget, Route)>,
    rc: RcOverrideState,
    gcs: GcsTracker,
    mission: crate::mission::protocol::server::MissionServer<Route>,
    stats: LinkStats,
    rates: RateMeter,
    status_id: u16,
    out: Vec<(Dest, Outgoing)>,
    uplink: Vec<Uplink>,
    received: Option<Vec<Vec<u8>>>,
    version: VersionInfo,
}

fn for_us(target_system: u8, us: u8) -> bool {
    target_system == 0 || target_system == us
}

impl LinkCore {
    /// A link with `config`, signing when `signing` is given.
    pub fn new(config: LinkConfig, signing: Option<Signing>) -> Self {
        let answer_budget = BudgetRate {
            burst: config.answer_budget.burst.max(config.params.len() as f64),
            ..config.answer_budget
        };
        Self {
            system_id: config.system_id,
            component_id: config.component_id,
            framer: Framer::new(config.system_id, config.component_id),
            param_burst: config.param_burst.max(1),
            signing,
            encoder: TelemetryEncoder::new(config.rates, config.rc_channels),
            telemetry: None,
            params: config.params,
            param_streams: VecDeque::new(),
            peers: PeerTable::default(),
            answer_budget,
            budgets: Vec::new(),
            strangers: Budget::new(answer_budget),
            pending_acks: VecDeque::new(),
            pending_params: VecDeque::new(),
            param_requests: 0,
            recent_acks: VecDeque::new(),
            rc: RcOverrideState::new(config.rc_channels),
            gcs: GcsTracker::new(),
            mission: crate::mission::protocol::server::MissionServer::new(),
            stats: LinkStats::default(),
            rates: RateMeter::default(),
            status_id: 0,
            out: Vec::new(),
            uplink: Vec::new(),
            received: config.tlog.is_some().then(Vec::new),
            version: config.version,
        }
    }

    /// The frames received since the last call, as bytes, when the link logs (drained).
    pub fn take_received(&mut self) -> Vec<Vec<u8>> {
        self.received
            .as_mut()
            .map(std::mem::take)
            .unwrap_or_default()
    }

    /// Frames waiting to be sent, whatever their destination (drained): for an owner with one
    /// far end.
    pub fn take_outgoing(&mut self) -> Vec<Outgoing> {
        std::mem::take(&mut self.out)
            .into_iter()
            .map(|(_, bytes)| bytes)
            .collect()
    }

    /// Frames waiting to be sent, each with where it goes (drained).
    pub fn take_routed(&mut self) -> Vec<(Dest, Outgoing)> {
        std::mem::take(&mut self.out)
    }

    /// The peers of the listening sockets and the station in control.
    pub fn peers(&self) -> &PeerTable {
        &self.peers
    }

    /// Uplink items for the owner (drained).
    pub fn take_uplink(&mut self) -> Vec<Uplink> {
        std::mem::take(&mut self.uplink)
    }

    /// The statistics.
    pub fn stats(&self) -> &LinkStats {
        &self.stats
    }

    /// Mutable statistics, for the transports' drop counters.
    pub fn stats_mut(&mut self) -> &mut LinkStats {
        &mut self.stats
    }

    /// The parameter table.
    pub fn params(&self) -> &ParamTable {
        &self.params
    }

    /// Feeds bytes from the one far end of a link with a single transport (`Route::Fixed(0)`);
    /// see [`receive_from`](Self::receive_from).
    pub fn receive_bytes(
        &mut self,
        now: Now,
        parser: &mut FrameParser,
        bytes: &[u8],
        at_end: bool,
    ) {
        self.receive_from(now, Route::Fixed(0), parser, bytes, at_end);
    }

    /// Feeds bytes received from `route` through `parser` (one per transport or peer);
    /// `at_end` when the input is complete (a datagram).
    pub fn receive_from(
        &mut self,
        now: Now,
        route: Route,
        parser: &mut FrameParser,
        bytes: &[u8],
        at_end: bool,
    ) {
        self.stats.rx_bytes += bytes.len() as u64;
        for item in parser.feed(bytes, at_end) {
            match item {
                Ok(frame) => self.receive(now, route, &frame),
                Err(e) => self.stats.count_error(&e),
            }
        }
    }

    /// Handles one frame from `route`. A valid one (decoded, and signed when signing is on)
    /// makes its sender a peer.
    pub fn receive(&mut self, now: Now, route: Route, frame: &Frame) {
        let h = frame.header;
        if h.sysid == self.system_id && h.compid == self.component_id {
            return; // our own frames echoed back
        }
        self.stats.rx_frames += 1;
        if let Some(log) = &mut self.received {
            log.push(frame.bytes().to_vec());
        }
        let signed = match &mut self.signing {
            None => true,
            Some(s) => match s.check(frame, now.unix) {
                Ok(v) => v == Verdict::Signed,
                Err(_) => {
                    self.stats.refused = s.refusals();
                    return;
                }
            },
        };
        let msg = match frame.message() {
            Ok(m) => m,
            Err(DecodeError::UnknownMessage(_)) => {
                self.stats.unknown_messages += 1;
                return;
            }
            Err(_) => {
                self.stats.decode_errors += 1;
                return;
            }
        };
        self.stats.record_stream((h.sysid, h.compid), h.seq);
        if signed {
            self.peers.earn(route, now.mono);
        }
        self.dispatch(now, route, h, signed, msg);
    }

    /// Whether a request from `route` costing `cost` answer frames is admitted: the route is
    /// a peer and its budget (and, for a UDP peer not in control, the shared one) holds them.
    fn admit(&mut self, now: Now, route: Route, cost: usize) -> bool {
        let ok = self.peers.is_peer(route) && self.take_budget(now.mono, route, cost as f64);
        if !ok {
            self.stats.requests_limited += 1;
        }
        ok
    }

    fn take_budget(&mut self, now: Duration, route: Route, cost: f64) -> bool {
        let i = match self.budgets.iter().position(|(r, _)| *r == route) {
            Some(i) => i,
            None => {
                if self.budgets.len() >= MAX_ROUTES {
                    let peers = &self.peers;
                    self.budgets.retain(|(r, _)| peers.is_peer(*r));
                }
                if self.budgets.len() >= MAX_ROUTES {
                    return false;
                }
                self.budgets.push((route, Budget::new(self.answer_budget)));
                self.budgets.len() - 1
            }
        };
        let shared = matches!(route, Route::Udp { .. }) && self.peers.control() != Some(route);
        let own = &mut self.budgets[i].1;
        if !own.take(now, cost) {
            return false;
        }
        if shared && !self.strangers.take(now, cost) {
            own.give_back(cost);
            return false;
        }
        true
    }

    /// The answer frames a message costs when it is a request to us (None otherwise).
    fn request_cost(&self, msg: &Message) -> Option<usize> {
        let us = |target: u8| for_us(target, self.system_id);
        #[allow(deprecated)]
        let cost = match msg {
            Message::CommandLong(c) => us(c.target_system).then_some(1),
            Message::CommandInt(c) => us(c.target_system).then_some(1),
            Message::Common(m) => match m.as_ref() {
                MavMessage::SET_MODE(m) => us(m.target_system).then_some(1),
                MavMessage::MISSION_SET_CURRENT(m) => us(m.target_system).then_some(1),
                MavMessage::PARAM_REQUEST_LIST(m) => {
                    us(m.target_system).then_some(self.params.len().max(1))
                }
                MavMessage::PARAM_REQUEST_READ(m) => us(m.target_system).then_some(1),
                MavMessage::PARAM_SET(m) => us(m.target_system).then_some(1),
                _ => None,
            },
            _ => None,
        };
        cost.or_else(|| crate::mission::protocol::request_cost(msg, self.system_id))
            .or_else(|| self.service_cost(msg))
    }

    fn dispatch(&mut self, now: Now, route: Route, h: Header, signed: bool, msg: Message) {
        if let Some(cost) = self.request_cost(&msg)
            && !self.admit(now, route, cost)
        {
            return;
        }
        let us = self.system_id;
        let ack = |command| AckTarget {
            command,
            sysid: h.sysid,
            compid: h.compid,
        };
        if let Message::Common(m) = &msg
            && self.mission_message(now, route, h, m)
        {
            return;
        }
        let to = Dest::To(route);
        if self.service_message(now, route, h, &msg) {
            return;
        }
        // A COMMAND_LONG or COMMAND_INT for us: a service's, else the owner's.
        let command = match &msg {
            Message::CommandLong(c) => Some((c.target_system, services::CommandParams::of_long(c))),
            Message::CommandInt(c) => Some((c.target_system, services::CommandParams::of_int(c))),
            _ => None,
        };
        if let Some((target, c)) = command
            && for_us(target, us)
        {
            let (command, p) = (c.command, c.p);
            if !self.service_command(now, route, ack(command), c) {
                let asked = command_from(command, p[0], p[1]);
                self.command(now, route, ack(command), asked);
            }
            return;
        }
        if let Message::Common(m) = msg {
            match *m {
                MavMessage::HEARTBEAT(hb) if hb.mavtype == MavType::MAV_TYPE_GCS && signed => {
                    self.peers.heartbeat(route);
                    self.uplink.push(Uplink::GcsHeartbeat { sysid: h.sysid });
                    if self.gcs.heartbeat(h.sysid, now.mono) {
                        self.uplink.push(Uplink::GcsConnected { sysid: h.sysid });
                    }
                }
                MavMessage::RC_CHANNELS_OVERRIDE(rc) if for_us(rc.target_system, us) => {
                    let o = self.rc.apply(&crate::rc::mapping::fields_of(&rc));
                    self.uplink.push(Uplink::RcOverride(o));
                }
                MavMessage::MANUAL_CONTROL(mc) if for_us(mc.target, us) => {
                    let o = crate::rc::mapping::manual_control(mc.y, mc.z);
                    self.uplink.push(Uplink::ManualControl(o));
                }
                // Superseded messages, still sent by older ground stations.
                #[allow(deprecated)]
                MavMessage::SET_MODE(m) if for_us(m.target_system, us) => {
                    let mode = crate::telemetry::RoverMode::from_custom_mode(m.custom_mode);
                    self.command(now, route, ack(11), Ok(Command::SetMode(mode)));
                }
                #[allow(deprecated)]
                MavMessage::MISSION_SET_CURRENT(m) if for_us(m.target_system, us) => {
                    self.uplink.push(Uplink::Command(CommandRequest {
                        command: Command::JumpToTask(m.seq),
                        ack: None,
                    }));
                }
                MavMessage::PARAM_REQUEST_LIST(m) if for_us(m.target_system, us) => {
                    self.param_streams.retain(|(r, _)| *r != route);
                    if self.param_streams.len() >= MAX_ROUTES {
                        self.param_streams.pop_front();
                    }
                    self.param_streams
                        .push_back((route, (0..self.params.len()).collect()));
                    self.stream_params(now);
                }
                MavMessage::PARAM_REQUEST_READ(m) if for_us(m.target_system, us) => {
                    let index = if m.param_index >= 0 {
                        Some(m.param_index as usize).filter(|&i| i < self.params.len())
                    } else {
                        self.params
                            .index_of(m.param_id.to_str().unwrap_or_default())
                    };
                    if let Some(i) = index {
                        self.send_param(now, to, i);
                    }
                }
                MavMessage::PARAM_SET(m) if for_us(m.target_system, us) => {
                    let name = m.param_id.to_str().unwrap_or_default().to_owned();
                    self.param_set(now, to, &name, m.param_value);
                }
                _ => {}
            }
        }
    }

    fn command(
        &mut self,
        now: Now,
        route: Route,
        target: AckTarget,
        c: Result<Command, CommandResult>,
    ) {
        match c {
            Ok(command) => {
                if self.pending_acks.len() >= PENDING_ACKS {
                    self.pending_acks.pop_front();
                }
                self.pending_acks.push_back((target, route));
                self.uplink.push(Uplink::Command(CommandRequest {
                    command,
                    ack: Some(target),
                }));
            }
            Err(result) => self.send_ack(now, Dest::To(route), target, result),
        }
    }

    fn send_ack(&mut self, now: Now, dest: Dest, target: AckTarget, result: CommandResult) {
        let m = CommandAck::new(target.command, result, target.sysid, target.compid);
        self.send_to(now, dest, &Message::CommandAck(m));
    }

    /// Where the owner's answer to the command `target` goes: where the command came from.
    /// `done`: the acknowledgement itself (the command is then no longer pending).
    fn reply_route(&mut self, target: AckTarget, done: bool) -> Option<Route> {
        if let Some(i) = self.pending_acks.iter().position(|(t, _)| *t == target) {
            let route = self.pending_acks[i].1;
            if done {
                self.pending_acks.remove(i);
                if self.recent_acks.len() >= PENDING_ACKS {
                    self.recent_acks.pop_front();
                }
                self.recent_acks.push_back((target, route));
            }
            return Some(route);
        }
        let route = self
            .recent_acks
            .iter()
            .rev()
            .find(|(t, _)| *t == target)
            .map(|(_, r)| *r);
        if route.is_none() {
            self.stats.answers_unrouted += 1;
        }
        route
    }

    /// A PARAM_SET: refused at once (one PARAM_VALUE with the old value, and why) when the
    /// table refuses it by itself, otherwise forwarded to the owner, who answers.
    fn param_set(&mut self, now: Now, to: Dest, name: &str, value: f32) {
        match self.params.check(name, value) {
            Ok(index) => {
                self.param_requests = self.param_requests.wrapping_add(1);
                let request = ParamRequest(self.param_requests);
                if self.pending_params.len() >= PENDING_ACKS {
                    self.pending_params.pop_front();
                }
                self.pending_params.push_back((request, to));
                self.uplink.push(Uplink::ParamSet {
                    request,
                    index: index as u16,
                    name: name.to_owned(),
                    value,
                });
            }
            Err(ParamError::Unknown(_)) => {
                self.status(now, to, Severity::Warning, &format!("no parameter {name}"));
            }
            Err(e) => {
                if let Some(i) = self.params.index_of(name) {
                    self.send_param(now, to, i);
                }
                self.status(now, to, Severity::Warning, &e.to_string());
            }
        }
    }

    /// The owner's answer to a PARAM_SET: the values in force stored, the first sent to the
    /// asker (to everyone when the request is no longer remembered), the others to everyone.
    fn param_answer(
        &mut self,
        now: Now,
        request: ParamRequest,
        values: Vec<(String, f32)>,
        refused: Option<String>,
    ) {
        let asker = match self.pending_params.iter().position(|(r, _)| *r == request) {
            Some(i) => self.pending_params.remove(i).map(|(_, to)| to),
            None => {
                self.stats.answers_unrouted += 1;
                None
            }
        };
        for (n, (name, value)) in values.into_iter().enumerate() {
            let to = match (n, asker) {
                (0, Some(to)) => to,
                _ => Dest::All,
            };
            match self.params.set(&name, value) {
                Ok(i) => self.send_param(now, to, i),
                Err(e) => self.status(now, to, Severity::Error, &e.to_string()),
            }
        }
        if let Some(why) = refused {
            self.status(now, asker.unwrap_or(Dest::All), Severity::Warning, &why);
        }
    }

    fn send_param(&mut self, now: Now, to: Dest, index: usize) {
        let Some(p) = self.params.get(index) else {
            return;
        };
        let m = MavMessage::PARAM_VALUE(PARAM_VALUE_DATA {
            param_value: p.value(),
            param_count: self.params.len() as u16,
            param_index: index as u16,
            param_id: p.name().into(),
            param_type: param_type(p.ty()),
        });
        self.send_to(now, to, &m.into());
    }

    /// Sends up to `param_burst` more values of each list being streamed.
    fn stream_params(&mut self, now: Now) {
        let mut streams = std::mem::take(&mut self.param_streams);
        for (route, stream) in &mut streams {
            for _ in 0..self.param_burst {
                let Some(i) = stream.pop_front() else {
                    break;
                };
                self.send_param(now, Dest::To(*route), i);
            }
        }
        streams.retain(|(_, s)| !s.is_empty());
        self.param_streams = streams;
    }

    fn status(&mut self, now: Now, to: Dest, severity: Severity, text: &str) {
        self.status_id = self.status_id.wrapping_add(1);
        for m in status_text(severity, text, self.status_id) {
            self.send_to(now, to, &m);
        }
    }

    /// Frames and sends a message to every far end and peer (signed when a key is
    /// configured).
    pub fn send(&mut self, now: Now, msg: &Message) {
        self.send_to(now, Dest::All, msg);
    }

    /// Frames and sends a message to `dest` (signed when a key is configured).
    pub fn send_to(&mut self, now: Now, dest: Dest, msg: &Message) {
        if let Ok(bytes) = self.framer.frame(msg, self.signing.as_mut(), now.unix) {
            self.stats.count_sent(bytes.len());
            self.out.push((dest, bytes));
        }
    }

    /// Handles one item from the owner.
    pub fn downlink(&mut self, now: Now, d: Downlink) {
        match d {
            Downlink::Telemetry(t) => {
                let steering = t.steering;
                self.telemetry = Some(*t);
                // While a ground station steers, its feedback leaves in the tick that moved
                // the servos, not at the next poll.
                if steering {
                    self.send_telemetry(now);
                }
            }
            Downlink::StatusText { severity, text } => self.status(now, Dest::All, severity, &text),
            Downlink::StatusReply {
                target,
                severity,
                text,
            } => {
                if let Some(route) = self.reply_route(target, false) {
                    self.status(now, Dest::To(route), severity, &text);
                }
            }
            Downlink::TackEvent(e) => self.send(now, &Message::TackEvent(e)),
            Downlink::CommandAck { target, result } => {
                if let Some(route) = self.reply_route(target, true) {
                    self.send_ack(now, Dest::To(route), target, result);
                }
            }
            Downlink::ParamAnswer {
                request,
                values,
                refused,
            } => self.param_answer(now, request, values, refused),
            Downlink::ParamUpdate { name, value } => match self.params.set(&name, value) {
                Ok(i) => self.send_param(now, Dest::All, i),
                Err(e) => self.status(now, Dest::All, Severity::Error, &e.to_string()),
            },
            Downlink::Message(m) => self.send(now, &m),
            d @ (Downlink::MissionAnswer { .. }
            | Downlink::MissionInForce { .. }
            | Downlink::MissionItemReached { .. }) => self.mission_downlink(now, d),
        }
    }

    /// Periodic work: telemetry due, the parameter streams, silent peers, how long each ground
    /// station has been silent, rates, timestamp persistence. Call it often (every 10 ms or
    /// so). It decides no control timeout: RC override expiry and ground-station loss are the
    /// owner's, from the [`Uplink`] items it reports.
    pub fn poll(&mut self, now: Now) {
        self.peers.expire(now.mono);
        self.stats.peers = self.peers.len();
        self.stats.peers_evicted = self.peers.evicted();
        self.stats.rc_pulses_refused = self.rc.refused_pulses();
        self.send_telemetry(now);
        self.stream_params(now);
        self.mission_poll(now);
        self.stats.gcs = self.gcs.silences(now.mono);
        if let Some(s) = &mut self.signing {
            self.stats.refused = s.refusals();
            if let Err(e) = s.maybe_persist(now.mono) {
                let text = format!("signing timestamp not saved: {e}");
                self.status(now, Dest::All, Severity::Error, &text);
            }
        }
        self.rates.update(now.mono, &mut self.stats);
    }

    /// Sends the telemetry due now.
    fn send_telemetry(&mut self, now: Now) {
        if let Some(t) = &self.telemetry {
            for m in self.encoder.poll(now.mono, t) {
                self.send(now, &m);
            }
        }
    }

    /// The telemetry encoder (its intervals in force, its bytes per second).
    pub fn encoder(&self) -> &TelemetryEncoder {
        &self.encoder
    }

    /// At shutdown: persists the signing timestamp.
    pub fn shutdown(&mut self) -> std::io::Result<()> {
        match &mut self.signing {
            Some(s) => s.persist(),
            None => Ok(()),
        }
    }
}

fn param_type(t: crate::params::ParamType) -> MavParamType {
    use crate::params::ParamType as P;
    match t {
        P::U8 => MavParamType::MAV_PARAM_TYPE_UINT8,
        P::I8 => MavParamType::MAV_PARAM_TYPE_INT8,
        P::U16 => MavParamType::MAV_PARAM_TYPE_UINT16,
        P::I16 => MavParamType::MAV_PARAM_TYPE_INT16,
        P::U32 => MavParamType::MAV_PARAM_TYPE_UINT32,
        P::I32 => MavParamType::MAV_PARAM_TYPE_INT32,
        P::F32 => MavParamType::MAV_PARAM_TYPE_REAL32,
    }
}
