//! Scaffolding for the tests and examples of the link and of the crates that use it (cargo
//! feature `testkit`, which their dev-dependencies enable; the link's own unit tests see it
//! too): a ground station's identity, explicit times, small parameter tables, the messages a
//! ground station sends, its frames, and readers of what the boat answers. The link itself
//! uses none of it.
//!
//! Like a test, it panics with a message on misuse (a parameter table it cannot build, a
//! message the dialect does not know).

use std::time::Duration;

use tokio::sync::oneshot;
use tokio::task::JoinHandle;

use crate::core::{LinkConfig, LinkCore, Now};
use crate::dialect::generated::{
    MavMessage, MavParamType, PARAM_REQUEST_LIST_DATA, PARAM_REQUEST_READ_DATA, PARAM_SET_DATA,
};
use crate::dialect::{Message, Procedure, SailingState, Wind};
use crate::frame::{Header, encode_message};
use crate::params::{ParamDef, ParamTable, ParamType};
use crate::parser::FrameParser;
use crate::peers::Dest;
use crate::rc::mapping::override_message;
use crate::server::{LinkHandle, LinkServer};
use crate::signing::{EPOCH_2015_UNIX_S, MemoryTimestampStore, Signing, SigningConfig, SigningKey};
use crate::telemetry::{
    Attitude, GpsRaw, Health, MissionProgress, Nav, Position, Power, RoverMode, Servos, Status,
    SystemStatus, Telemetry,
};
use crate::transport::Transport;

/// A ground station's identity (system 255, component 190, as MAVProxy's), sequence 0.
pub const GCS: Header = Header {
    seq: 0,
    sysid: 255,
    compid: 190,
};

/// The header (sequence 0) of the sender numbered `id`: its system id the high byte, its
/// component id the low one; the 65,536 numbers are every identity there is.
pub fn sender(id: u16) -> Header {
    let [sysid, compid] = id.to_be_bytes();
    Header {
        seq: 0,
        sysid,
        compid,
    }
}

/// The link's time `ms` milliseconds after the start: monotonic `ms`, and a wall clock
/// (signing timestamps) well after the MAVLink signing epoch.
pub fn at(ms: u64) -> Now {
    Now {
        mono: Duration::from_millis(ms),
        unix: Duration::from_secs(EPOCH_2015_UNIX_S + 100_000) + Duration::from_millis(ms),
    }
}

/// A sender on the first transport's listening socket, at loopback `port`.
pub fn udp(port: u16) -> crate::Route {
    crate::Route::Udp {
        transport: 0,
        addr: std::net::SocketAddr::from(([127, 0, 0, 1], port)),
    }
}

/// A table of REAL32 parameters, `(name, value)` in order, each within `[min, max]`.
pub fn param_table<N: Into<String>>(
    params: impl IntoIterator<Item = (N, f32)>,
    min: f32,
    max: f32,
) -> ParamTable {
    let mut t = ParamTable::new();
    for (name, value) in params {
        t.add(ParamDef::new(name, value, ParamType::F32, min, max))
            .expect("a valid test parameter");
    }
    t
}

/// `n` REAL32 parameters `P0`, `P1`, ..., each 1 within [0, 10].
pub fn numbered_params(n: usize) -> ParamTable {
    param_table((0..n).map(|i| (format!("P{i}"), 1.0)), 0.0, 10.0)
}

/// PARAM_REQUEST_LIST to system 1, component 1.
pub fn param_request_list() -> Message {
    MavMessage::PARAM_REQUEST_LIST(PARAM_REQUEST_LIST_DATA {
        target_system: 1,
        target_component: 1,
    })
    .into()
}

/// PARAM_REQUEST_READ of `index` (-1: by `name`) to system 1, component 1.
pub fn param_request_read(index: i16, name: &str) -> Message {
    MavMessage::PARAM_REQUEST_READ(PARAM_REQUEST_READ_DATA {
        param_index: index,
        target_system: 1,
        target_component: 1,
        param_id: name.into(),
    })
    .into()
}

/// PARAM_SET of `name` to `value` (REAL32) on system 1, component 1.
pub fn param_set(name: &str, value: f32) -> Message {
    MavMessage::PARAM_SET(PARAM_SET_DATA {
        param_value: value,
        target_system: 1,
        target_component: 1,
        param_id: name.into(),
        param_type: MavParamType::MAV_PARAM_TYPE_REAL32,
    })
    .into()
}

/// RC_CHANNELS_OVERRIDE of channel 1 (rudder) and 3 (sheet) to system 1, component 1; the
/// other channels of 1 to 8 are 65535 ("ignore"), 9 to 18 are 0. On channels 1 to 8, 65535
/// ignores and 0 releases.
pub fn rc_override(ch1: u16, ch3: u16) -> Message {
    let mut raw = [0u16; 18];
    raw[..8].fill(u16::MAX);
    raw[0] = ch1;
    raw[2] = ch3;
    MavMessage::RC_CHANNELS_OVERRIDE(override_message((1, 1), raw)).into()
}

/// The unsigned MAVLink 2 frame of `msg` from `header`.
pub fn frame(header: Header, msg: &Message) -> Vec<u8> {
    encode_message(header, msg, None, Duration::ZERO).expect("a message of the dialect")
}

/// A signing end on `link_id` with `key`, its timestamps in memory, starting at `unix_now`.
pub fn signing(key: &SigningKey, link_id: u8, unix_now: Duration) -> Signing {
    Signing::new(
        SigningConfig {
            link_id,
            ..SigningConfig::new(key.clone())
        },
        Box::new(MemoryTimestampStore::new()),
        unix_now,
    )
    .expect("a signing end")
}

/// Every message decoded from the frames in `datagrams`, in order (what cannot be decoded is
/// passed over).
pub fn messages(datagrams: &[Vec<u8>]) -> Vec<Message> {
    datagrams
        .iter()
        .flat_map(|b| FrameParser::new().parse_all(b))
        .filter_map(|f| f.ok()?.message().ok())
        .collect()
}

/// The messages `c` has routed since it was last asked, each with where it went (what
/// cannot be decoded is passed over).
pub fn routed(c: &mut LinkCore) -> Vec<(Dest, Message)> {
    c.take_routed()
        .into_iter()
        .flat_map(|(d, b)| {
            FrameParser::new()
                .parse_all(&b)
                .into_iter()
                .filter_map(move |f| Some((d, f.ok()?.message().ok()?)))
        })
        .collect()
}

/// The PARAM_VALUEs among `ms`: (name, value, index, count).
pub fn param_values(ms: &[Message]) -> Vec<(String, f32, u16, u16)> {
    ms.iter()
        .filter_map(|m| match common(m)? {
            MavMessage::PARAM_VALUE(p) => Some((
                p.param_id.to_str().unwrap_or_default().to_owned(),
                p.param_value,
                p.param_index,
                p.param_count,
            )),
            _ => None,
        })
        .collect()
}

/// The texts of the STATUSTEXTs among `ms`.
pub fn status_texts(ms: &[Message]) -> Vec<String> {
    ms.iter()
        .filter_map(|m| match common(m)? {
            MavMessage::STATUSTEXT(t) => Some(t.text.to_str().unwrap_or_default().to_owned()),
            _ => None,
        })
        .collect()
}

fn common(m: &Message) -> Option<&MavMessage> {
    match m {
        Message::Common(c) => Some(c.as_ref()),
        _ => None,
    }
}

/// A link served on tokio (its handle goes to the caller) until [`Server::stop`].
#[derive(Debug)]
pub struct Server {
    stop: oneshot::Sender<()>,
    task: JoinHandle<()>,
}

/// Serves a link of `config` on `transports` (on the current tokio runtime): its handle, and
/// the [`Server`] that stops it.
pub fn serve(
    config: LinkConfig,
    signing: Option<Signing>,
    transports: Vec<Transport>,
) -> (LinkHandle, Server) {
    let (stop, stop_rx) = oneshot::channel::<()>();
    let (link, task) = LinkServer::start(config, signing, transports, async {
        let _ = stop_rx.await;
    });
    (link, Server { stop, task })
}

impl Server {
    /// Stops the link and waits for its task; panics when it takes more than 5 s or panicked.
    pub async fn stop(self) {
        let _ = self.stop.send(());
        tokio::time::timeout(Duration::from_secs(5), self.task)
            .await
            .expect("the link stops within 5 s")
            .expect("the link's task does not panic");
    }
}

/// Telemetry with every part present: armed in Auto, at 50.9 N 1.4 W heading 45 deg, 7.4 V,
/// servos at 1500 / 1200 us, task 1 of 3, four procedures.
pub fn full_telemetry() -> Telemetry {
    Telemetry {
        time_boot_ms: 1000,
        status: Status {
            mode: RoverMode::Auto,
            armed: true,
            system_status: SystemStatus::Active,
        },
        position: Some(Position {
            lat_deg: 50.9,
            lon_deg: -1.4,
            heading_deg: Some(45.0),
            v_north: 0.5,
            v_east: 0.5,
        }),
        gps: Some(GpsRaw::default()),
        attitude: Some(Attitude::default()),
        wind: Some(Wind::default()),
        power: Some(Power {
            voltage: 7.4,
            ..Power::default()
        }),
        health: Health::default(),
        servos: Some(Servos {
            rudder_us: 1500,
            sheet_us: 1200,
        }),
        nav: Some(Nav::default()),
        mission: Some(MissionProgress {
            current: 1,
            total: 3,
            active: true,
        }),
        sailing: Some(SailingState::default()),
        procedures: vec![Procedure::default(); 4],
        ..Telemetry::default()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_ground_station_frame_reads_back_as_sent() {
        let sent = [
            param_set("HELM_KP", 0.7),
            param_request_read(-1, "HELM_KP"),
            rc_override(1600, 0),
        ];
        let datagrams: Vec<Vec<u8>> = sent.iter().map(|m| frame(GCS, m)).collect();
        assert_eq!(messages(&datagrams), sent);
    }

    #[test]
    fn sender_numbers_are_identities() {
        assert_eq!((sender(0x0102).sysid, sender(0x0102).compid), (1, 2));
        assert_eq!(sender(u16::MAX).sysid, 255);
    }

    #[test]
    fn parameter_values_and_texts_are_read_from_their_messages() {
        let t = numbered_params(3);
        assert_eq!(t.len(), 3);
        assert_eq!(t.by_name("P2").map(|p| p.value()), Some(1.0));
        assert!(param_values(&[param_request_list()]).is_empty());
        assert!(status_texts(&[param_request_list()]).is_empty());
    }
}
