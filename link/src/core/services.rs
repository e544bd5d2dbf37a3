//! What a ground station asks first, answered by the link itself (sans-IO, like the rest of
//! [`LinkCore`](super::LinkCore)):
//!
//! | request | answer (to the asker only) |
//! |---|---|
//! | MAV_CMD_REQUEST_MESSAGE (512) of a message the boat sends | COMMAND_ACK, then the message (FAILED when it has no data yet, e.g. no home; UNSUPPORTED for a message it never sends) |
//! | MAV_CMD_REQUEST_AUTOPILOT_CAPABILITIES (520), REQUEST_MESSAGE of AUTOPILOT_VERSION | COMMAND_ACK, AUTOPILOT_VERSION |
//! | MAV_CMD_GET_HOME_POSITION (410) | as REQUEST_MESSAGE of HOME_POSITION |
//! | MAV_CMD_SET_MESSAGE_INTERVAL (511) | COMMAND_ACK: ACCEPTED, or DENIED (not the station in control, over the radio budget, HEARTBEAT off) with a STATUSTEXT saying why |
//! | MAV_CMD_GET_MESSAGE_INTERVAL (510) | COMMAND_ACK, MESSAGE_INTERVAL (-1 off; 0 for a message the boat does not stream) |
//! | REQUEST_DATA_STREAM | nothing (MAVLink has no answer); the group's rates set, clamped to the budget |
//! | TIMESYNC with tc1 = 0 | TIMESYNC, tc1 = the boat's monotonic time in ns, ts1 echoed |
//! | PING with target 0 | PING, same time and sequence, aimed at the sender |
//! | FILE_TRANSFER_PROTOCOL | a NAK: FileNotFound for a path (so MAVProxy and QGroundControl fall back to the parameter protocol at once), InvalidSession otherwise; an ACK for ResetSessions |
//!
//! # Who sets the rates
//! One table of intervals for the whole downlink (telemetry goes to every far end). Only a
//! fixed far end (a serial radio, a `udpout:` address) and the station in control (the first
//! ground station whose heartbeat was accepted, while it is heard) may change it: any other
//! peer's SET_MESSAGE_INTERVAL is DENIED and its REQUEST_DATA_STREAM ignored (counted in
//! `requests_limited`), so a stranger can neither silence nor flood the station's telemetry.
//!
//! PING, REQUEST_DATA_STREAM and the FTP-less fallbacks are superseded in MAVLink, but
//! MAVProxy, Mission Planner and QGroundControl still send them: `deprecated` is allowed here.
#![allow(deprecated)]

use std::time::Duration;

use crate::dialect::generated::{
    AUTOPILOT_VERSION_DATA, FILE_TRANSFER_PROTOCOL_DATA, MESSAGE_INTERVAL_DATA, MavMessage,
    MavProtocolCapability, PING_DATA, TIMESYNC_DATA,
};
use crate::dialect::{CommandResult, Message};
use crate::frame::Header;
use crate::peers::{Dest, Route};
use crate::telemetry::{Interval, Severity, Stream};
use crate::uplink::{AckTarget, Command};

use super::{LinkCore, Now, for_us};

/// MAV_CMD_DO_SET_HOME.
pub const MAV_CMD_DO_SET_HOME: u16 = 179;
/// MAV_CMD_COMPONENT_ARM_DISARM.
pub const MAV_CMD_COMPONENT_ARM_DISARM: u16 = 400;
/// MAV_CMD_GET_HOME_POSITION (superseded by REQUEST_MESSAGE, still sent).
pub const MAV_CMD_GET_HOME_POSITION: u16 = 410;
/// MAV_CMD_GET_MESSAGE_INTERVAL.
pub const MAV_CMD_GET_MESSAGE_INTERVAL: u16 = 510;
/// MAV_CMD_SET_MESSAGE_INTERVAL.
pub const MAV_CMD_SET_MESSAGE_INTERVAL: u16 = 511;
/// MAV_CMD_REQUEST_AUTOPILOT_CAPABILITIES (superseded by REQUEST_MESSAGE, still sent).
pub const MAV_CMD_REQUEST_AUTOPILOT_CAPABILITIES: u16 = 520;
/// AUTOPILOT_VERSION's message id.
pub const AUTOPILOT_VERSION_ID: u32 = 148;
/// The magic param2 of MAV_CMD_COMPONENT_ARM_DISARM that skips the checks (ArduPilot's).
pub const ARM_FORCE_MAGIC: f32 = 21196.0;

/// What AUTOPILOT_VERSION says of the boat's software.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct VersionInfo {
    /// Major, minor, patch (the autopilot crate's version).
    pub version: (u8, u8, u8),
    /// A number stable for this boat (the owner derives it).
    pub uid: u64,
}

impl VersionInfo {
    /// flight_sw_version as MAVLink packs it: major, minor, patch, FIRMWARE_VERSION_TYPE
    /// (255, official) in its four bytes from the highest.
    pub fn flight_sw_version(&self) -> u32 {
        let (a, b, c) = self.version;
        u32::from(a) << 24 | u32::from(b) << 16 | u32::from(c) << 8 | 255
    }
}

/// The protocol capabilities the boat really has: MAVLink 2, COMMAND_INT, parameters as floats,
/// and the mission protocol with INT items and the fence (the safety zone).
pub fn capabilities() -> MavProtocolCapability {
    type C = MavProtocolCapability;
    C::MAV_PROTOCOL_CAPABILITY_MAVLINK2
        | C::MAV_PROTOCOL_CAPABILITY_COMMAND_INT
        | C::MAV_PROTOCOL_CAPABILITY_PARAM_FLOAT
        | C::MAV_PROTOCOL_CAPABILITY_MISSION_INT
        | C::MAV_PROTOCOL_CAPABILITY_MISSION_FENCE
}

/// The parts of a COMMAND_LONG / COMMAND_INT the services read.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct CommandParams {
    pub command: u16,
    pub p: [f32; 4],
    /// Latitude and longitude (param5 / param6), degrees.
    pub lat_lon: (f64, f64),
}

impl CommandParams {
    /// The parts of a COMMAND_LONG.
    pub fn of_long(c: &crate::dialect::CommandLong) -> Self {
        Self {
            command: c.command,
            p: [c.params[0], c.params[1], c.params[2], c.params[3]],
            lat_lon: (f64::from(c.params[4]), f64::from(c.params[5])),
        }
    }

    /// The parts of a COMMAND_INT (x, y in 1e-7 degrees).
    pub fn of_int(c: &crate::dialect::CommandInt) -> Self {
        Self {
            command: c.command,
            p: c.params,
            lat_lon: (f64::from(c.x) / 1e7, f64::from(c.y) / 1e7),
        }
    }
}

/// FTP opcodes (MAVLink FTP).
mod ftp {
    pub const TERMINATE_SESSION: u8 = 1;
    pub const RESET_SESSIONS: u8 = 2;
    pub const LIST_DIRECTORY: u8 = 3;
    pub const OPEN_FILE_RO: u8 = 4;
    pub const CREATE_FILE: u8 = 6;
    pub const REMOVE_FILE: u8 = 8;
    pub const CREATE_DIRECTORY: u8 = 9;
    pub const REMOVE_DIRECTORY: u8 = 10;
    pub const OPEN_FILE_WO: u8 = 11;
    pub const RENAME: u8 = 13;
    pub const CALC_FILE_CRC32: u8 = 14;
    pub const ACK: u8 = 128;
    pub const NAK: u8 = 129;
    pub const ERR_INVALID_SESSION: u8 = 4;
    pub const ERR_FILE_NOT_FOUND: u8 = 10;
}

/// The answer to one FTP request payload: ACK for ResetSessions, NAK FileNotFound for an
/// operation on a path, NAK InvalidSession for the rest (the boat has no file to open).
pub fn ftp_answer(request: &[u8; 251]) -> [u8; 251] {
    let seq = u16::from_le_bytes([request[0], request[1]]).wrapping_add(1);
    let opcode = request[3];
    let mut out = [0u8; 251];
    out[..2].copy_from_slice(&seq.to_le_bytes());
    out[2] = request[2];
    out[5] = opcode;
    let error = match opcode {
        ftp::RESET_SESSIONS => None,
        ftp::LIST_DIRECTORY
        | ftp::OPEN_FILE_RO
        | ftp::CREATE_FILE
        | ftp::REMOVE_FILE
        | ftp::CREATE_DIRECTORY
        | ftp::REMOVE_DIRECTORY
        | ftp::OPEN_FILE_WO
        | ftp::RENAME
        | ftp::CALC_FILE_CRC32 => Some(ftp::ERR_FILE_NOT_FOUND),
        ftp::TERMINATE_SESSION => Some(ftp::ERR_INVALID_SESSION),
        _ => Some(ftp::ERR_INVALID_SESSION),
    };
    match error {
        None => out[3] = ftp::ACK,
        Some(e) => {
            out[3] = ftp::NAK;
            out[4] = 1;
            out[12] = e;
        }
    }
    out
}

/// A SET_MESSAGE_INTERVAL's param2 as an [`Interval`]: -1 off, 0 the default, else
/// microseconds (Err for anything else).
pub fn interval_of(us: f32) -> Result<Interval, CommandResult> {
    if us == -1.0 {
        Ok(Interval::Off)
    } else if us == 0.0 {
        Ok(Interval::Default)
    } else if us.is_finite() && us >= 1.0 {
        Ok(Interval::Every(Duration::from_micros(us as u64)))
    } else {
        Err(CommandResult::Denied)
    }
}

impl LinkCore {
    /// The answer frames a service request costs (None: not one).
    pub(super) fn service_cost(&self, msg: &Message) -> Option<usize> {
        let us = |target: u8| for_us(target, self.system_id);
        match msg {
            Message::Common(m) => match m.as_ref() {
                MavMessage::TIMESYNC(m) => (m.tc1 == 0).then_some(1),
                MavMessage::PING(m) => (m.target_system == 0).then_some(1),
                MavMessage::FILE_TRANSFER_PROTOCOL(m) => us(m.target_system).then_some(1),
                MavMessage::REQUEST_DATA_STREAM(m) => us(m.target_system).then_some(1),
                _ => None,
            },
            _ => None,
        }
    }

    /// Whether `route` may change the telemetry's rates.
    fn sets_rates(&self, route: Route) -> bool {
        matches!(route, Route::Fixed(_)) || self.peers.control() == Some(route)
    }

    /// Handles a service message; true when it was one (nothing else to do with it).
    pub(super) fn service_message(
        &mut self,
        now: Now,
        route: Route,
        h: Header,
        msg: &Message,
    ) -> bool {
        let to = Dest::To(route);
        let Message::Common(m) = msg else {
            return false;
        };
        match m.as_ref() {
            MavMessage::TIMESYNC(t) if t.tc1 == 0 => {
                let tc1 = i64::try_from(now.mono.as_nanos()).unwrap_or(i64::MAX);
                let answer = MavMessage::TIMESYNC(TIMESYNC_DATA {
                    tc1,
                    ts1: t.ts1,
                    target_system: h.sysid,
                    target_component: h.compid,
                });
                self.send_to(now, to, &answer.into());
            }
            MavMessage::PING(p) if p.target_system == 0 => {
                let answer = MavMessage::PING(PING_DATA {
                    time_usec: p.time_usec,
                    seq: p.seq,
                    target_system: h.sysid,
                    target_component: h.compid,
                });
                self.send_to(now, to, &answer.into());
            }
            MavMessage::FILE_TRANSFER_PROTOCOL(f) if for_us(f.target_system, self.system_id) => {
                let answer = MavMessage::FILE_TRANSFER_PROTOCOL(FILE_TRANSFER_PROTOCOL_DATA {
                    target_network: 0,
                    target_system: h.sysid,
                    target_component: h.compid,
                    payload: ftp_answer(&f.payload),
                });
                self.send_to(now, to, &answer.into());
            }
            MavMessage::REQUEST_DATA_STREAM(r) if for_us(r.target_system, self.system_id) => {
                if self.sets_rates(route) {
                    let hz = (r.start_stop != 0).then_some(f32::from(r.req_message_rate));
                    self.encoder.request_group(r.req_stream_id, hz);
                } else {
                    self.stats.requests_limited += 1;
                }
            }
            _ => return false,
        }
        true
    }

    /// Handles a service command; true when it was one (answered, or passed to the owner).
    pub(super) fn service_command(
        &mut self,
        now: Now,
        route: Route,
        target: AckTarget,
        c: CommandParams,
    ) -> bool {
        let to = Dest::To(route);
        match c.command {
            MAV_CMD_REQUEST_MESSAGE_CMD => {
                let id = c.p[0];
                if !(id.is_finite() && id >= 0.0 && id.fract() == 0.0) {
                    self.send_ack(now, to, target, CommandResult::Denied);
                } else {
                    self.request_message(now, route, target, id as u32);
                }
            }
            MAV_CMD_REQUEST_AUTOPILOT_CAPABILITIES => {
                self.request_message(now, route, target, AUTOPILOT_VERSION_ID);
            }
            MAV_CMD_GET_HOME_POSITION => {
                self.request_message(now, route, target, Stream::Home.message_id());
            }
            MAV_CMD_SET_MESSAGE_INTERVAL => self.set_interval(now, route, target, c.p),
            MAV_CMD_GET_MESSAGE_INTERVAL => {
                let id = c.p[0];
                let stream = (id.is_finite() && id >= 0.0)
                    .then(|| Stream::of_message(id as u32))
                    .flatten();
                let interval_us = match stream.map(|s| self.encoder.interval(s)) {
                    None => 0,
                    Some(None) => -1,
                    Some(Some(p)) => i32::try_from(p.as_micros()).unwrap_or(i32::MAX),
                };
                self.send_ack(now, to, target, CommandResult::Accepted);
                let m = MavMessage::MESSAGE_INTERVAL(MESSAGE_INTERVAL_DATA {
                    interval_us,
                    message_id: if id.is_finite() { id as u16 } else { 0 },
                });
                self.send_to(now, to, &m.into());
            }
            MAV_CMD_COMPONENT_ARM_DISARM => {
                let command = match c.p[0] {
                    1.0 => Ok(Command::Arm {
                        arm: true,
                        force: c.p[1] == ARM_FORCE_MAGIC,
                    }),
                    0.0 => Ok(Command::Arm {
                        arm: false,
                        force: c.p[1] == ARM_FORCE_MAGIC,
                    }),
                    _ => Err(CommandResult::Denied),
                };
                self.command(now, route, target, command);
            }
            MAV_CMD_DO_SET_HOME => {
                let (lat, lon) = c.lat_lon;
                let command = if c.p[0] == 1.0 {
                    Ok(Command::SetHome(None))
                } else if lat.is_finite()
                    && lon.is_finite()
                    && lat.abs() <= 90.0
                    && lon.abs() <= 180.0
                {
                    Ok(Command::SetHome(Some((
                        (lat * 1e7).round() as i32,
                        (lon * 1e7).round() as i32,
                    ))))
                } else {
                    Err(CommandResult::Denied)
                };
                self.command(now, route, target, command);
            }
            _ => return false,
        }
        true
    }

    fn set_interval(&mut self, now: Now, route: Route, target: AckTarget, p: [f32; 4]) {
        let to = Dest::To(route);
        let refuse = |core: &mut Self, why: &str| {
            core.send_ack(now, to, target, CommandResult::Denied);
            core.status(now, to, Severity::Warning, why);
        };
        if !self.sets_rates(route) {
            self.stats.requests_limited += 1;
            return refuse(self, "message rates: only the station in control sets them");
        }
        let id = p[0];
        let Some(stream) = (id.is_finite() && id >= 0.0)
            .then(|| Stream::of_message(id as u32))
            .flatten()
        else {
            return self.send_ack(now, to, target, CommandResult::Unsupported);
        };
        let interval = match interval_of(p[1]) {
            Ok(i) => i,
            Err(r) => return self.send_ack(now, to, target, r),
        };
        match self.encoder.set_interval(stream, interval) {
            Ok(()) => self.send_ack(now, to, target, CommandResult::Accepted),
            Err(e) => refuse(self, &format!("message rates: {e}")),
        }
    }

    /// REQUEST_MESSAGE: the ACK, then the message to the asker.
    fn request_message(&mut self, now: Now, route: Route, target: AckTarget, id: u32) {
        let to = Dest::To(route);
        let messages = if id == AUTOPILOT_VERSION_ID {
            vec![self.autopilot_version()]
        } else {
            match (Stream::of_message(id), &self.telemetry) {
                (None, _) => return self.send_ack(now, to, target, CommandResult::Unsupported),
                (Some(_), None) => Vec::new(),
                (Some(s), Some(t)) => {
                    let t = t.clone();
                    self.encoder.message(s, &t)
                }
            }
        };
        let result = if messages.is_empty() {
            CommandResult::Failed
        } else {
            CommandResult::Accepted
        };
        self.send_ack(now, to, target, result);
        for m in messages {
            self.send_to(now, to, &m);
        }
    }

    fn autopilot_version(&self) -> Message {
        MavMessage::AUTOPILOT_VERSION(AUTOPILOT_VERSION_DATA {
            capabilities: capabilities(),
            uid: self.version.uid,
            flight_sw_version: self.version.flight_sw_version(),
            ..Default::default()
        })
        .into()
    }
}

/// MAV_CMD_REQUEST_MESSAGE, the dialect's.
const MAV_CMD_REQUEST_MESSAGE_CMD: u16 = crate::dialect::command::MAV_CMD_REQUEST_MESSAGE;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_ftp_open_is_refused_as_file_not_found() {
        let mut req = [0u8; 251];
        req[..2].copy_from_slice(&7u16.to_le_bytes());
        req[3] = ftp::OPEN_FILE_RO;
        let a = ftp_answer(&req);
        assert_eq!(u16::from_le_bytes([a[0], a[1]]), 8, "seq + 1");
        assert_eq!(
            (a[3], a[4], a[5], a[12]),
            (ftp::NAK, 1, ftp::OPEN_FILE_RO, 10)
        );
        req[3] = ftp::RESET_SESSIONS;
        assert_eq!(ftp_answer(&req)[3], ftp::ACK);
        req[3] = 5; // ReadFile: no session can be open
        assert_eq!(ftp_answer(&req)[12], ftp::ERR_INVALID_SESSION);
    }

    #[test]
    fn versions_and_capabilities_are_honest() {
        let v = VersionInfo {
            version: (0, 3, 1),
            uid: 9,
        };
        assert_eq!(v.flight_sw_version(), 0x0003_01ff);
        let c = capabilities();
        assert!(c.contains(MavProtocolCapability::MAV_PROTOCOL_CAPABILITY_MAVLINK2));
        assert!(!c.contains(MavProtocolCapability::MAV_PROTOCOL_CAPABILITY_FTP));
        assert!(!c.contains(MavProtocolCapability::MAV_PROTOCOL_CAPABILITY_SET_ATTITUDE_TARGET));
    }

    #[test]
    fn intervals_read_as_mavlink_says() {
        assert_eq!(interval_of(-1.0), Ok(Interval::Off));
        assert_eq!(interval_of(0.0), Ok(Interval::Default));
        assert_eq!(
            interval_of(100_000.0),
            Ok(Interval::Every(Duration::from_millis(100)))
        );
        assert_eq!(interval_of(-5.0), Err(CommandResult::Denied));
        assert_eq!(interval_of(f32::NAN), Err(CommandResult::Denied));
    }
}
