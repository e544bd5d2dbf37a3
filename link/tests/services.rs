//! What a ground station asks first, against the sans-IO link: AUTOPILOT_VERSION, message
//! requests and intervals (and who may set them), REQUEST_DATA_STREAM within the radio
//! budget, TIMESYNC, PING, the FTP NAK, MANUAL_CONTROL, arming, and the steering feedback.

#![allow(deprecated)]

use std::time::Duration;

use link::core::{Downlink, LinkConfig, LinkCore, VersionInfo};
use link::dialect::command::CommandLong;
use link::dialect::generated::{
    FILE_TRANSFER_PROTOCOL_DATA, MANUAL_CONTROL_DATA, MavDataStream, MavMessage,
    MavProtocolCapability, PING_DATA, REQUEST_DATA_STREAM_DATA, TIMESYNC_DATA,
};
use link::dialect::{CommandResult, Message};
use link::frame::{Header, encode_v2};
use link::peers::{Dest, Route};
use link::telemetry::{DOWNLINK_BUDGET_BYTES_PER_S, Home, Servos, Stream};
use link::testkit::{at, routed, udp};
use link::{Command, FrameParser, RcField, Telemetry, Uplink};

const GCS: Header = Header {
    seq: 0,
    sysid: 255,
    compid: 190,
};

fn core() -> LinkCore {
    LinkCore::new(
        LinkConfig {
            version: VersionInfo {
                version: (0, 1, 0),
                uid: 0xfeed,
            },
            ..LinkConfig::default()
        },
        None,
    )
}

fn feed(c: &mut LinkCore, now: link::Now, from: Route, m: Message) {
    let bytes = encode_v2(GCS, m.id(), &m.encode(), None).expect("known");
    c.receive_from(now, from, &mut FrameParser::new(), &bytes, true);
}

fn names(ms: &[(Dest, Message)]) -> Vec<&'static str> {
    ms.iter().map(|(_, m)| m.name()).collect()
}

fn command(cmd: u16, p: [f32; 7]) -> Message {
    Message::CommandLong(CommandLong {
        target_system: 1,
        target_component: 1,
        command: cmd,
        confirmation: 0,
        params: p,
    })
}

/// A COMMAND_LONG `cmd` with param1 and param2 `p` (the rest 0) from `udp(port)` at `ms`.
fn ask(c: &mut LinkCore, ms: u64, port: u16, cmd: u16, p: [f32; 2]) {
    feed(
        c,
        at(ms),
        udp(port),
        command(cmd, [p[0], p[1], 0., 0., 0., 0., 0.]),
    );
}

fn acks(ms: &[(Dest, Message)]) -> Vec<CommandResult> {
    ms.iter()
        .filter_map(|(_, m)| match m {
            Message::CommandAck(a) => Some(a.result),
            _ => None,
        })
        .collect()
}

/// A core whose station in control is `udp(1)`.
fn with_station() -> LinkCore {
    let mut c = core();
    feed(&mut c, at(0), udp(1), link::connection::gcs_heartbeat());
    assert_eq!(c.peers().control(), Some(udp(1)));
    c
}

#[test]
fn autopilot_version_with_honest_capabilities_to_the_asker_only() {
    let mut c = with_station();
    feed(&mut c, at(0), udp(2), link::connection::gcs_heartbeat());
    for cmd in [
        command(512, [148.0, 0., 0., 0., 0., 0., 0.]),
        command(520, [1.0; 7]),
    ] {
        feed(&mut c, at(10), udp(2), cmd);
        let out = routed(&mut c);
        assert_eq!(names(&out), ["COMMAND_ACK", "AUTOPILOT_VERSION"]);
        assert!(out.iter().all(|(d, _)| *d == Dest::To(udp(2))));
        let Message::Common(m) = &out[1].1 else {
            panic!("common")
        };
        let MavMessage::AUTOPILOT_VERSION(v) = m.as_ref() else {
            panic!("version")
        };
        assert_eq!(v.uid, 0xfeed);
        assert_eq!(v.flight_sw_version, 0x0001_00ff);
        type C = MavProtocolCapability;
        assert!(v.capabilities.contains(
            C::MAV_PROTOCOL_CAPABILITY_MAVLINK2 | C::MAV_PROTOCOL_CAPABILITY_MISSION_INT
        ));
        assert!(!v.capabilities.contains(C::MAV_PROTOCOL_CAPABILITY_FTP));
    }
}

#[test]
fn home_is_failed_until_known_then_sent_and_sent_again_when_it_moves() {
    let mut c = with_station();
    c.downlink(at(0), Downlink::Telemetry(Box::default()));
    routed(&mut c);
    ask(&mut c, 10, 1, 512, [242.0, 0.]);
    assert_eq!(acks(&routed(&mut c)), [CommandResult::Failed]);
    let t = Telemetry {
        home: Some(Home {
            lat_deg: 50.9,
            lon_deg: -1.4,
        }),
        ..Telemetry::default()
    };
    c.downlink(at(20), Downlink::Telemetry(Box::new(t.clone())));
    c.poll(at(20));
    assert!(
        names(&routed(&mut c)).contains(&"HOME_POSITION"),
        "sent when set"
    );
    feed(&mut c, at(30), udp(1), command(410, [0.0; 7]));
    let out = routed(&mut c);
    assert_eq!(names(&out), ["COMMAND_ACK", "HOME_POSITION"]);
    assert_eq!(acks(&out), [CommandResult::Accepted]);
    c.poll(at(40));
    assert!(
        !names(&routed(&mut c)).contains(&"HOME_POSITION"),
        "not resent unchanged"
    );
}

/// Whether `n` frames is `expected`, give or take the one at a window's edge.
fn about(n: usize, expected: usize) -> bool {
    n.abs_diff(expected) <= 1
}

fn servo_count(c: &mut LinkCore, from_ms: u64, to_ms: u64) -> usize {
    (from_ms..to_ms)
        .step_by(10)
        .map(|ms| {
            c.poll(at(ms));
            routed(c)
                .iter()
                .filter(|(_, m)| m.name() == "SERVO_OUTPUT_RAW")
                .count()
        })
        .sum()
}

fn servos_telemetry(steering: bool) -> Telemetry {
    Telemetry {
        servos: Some(Servos {
            rudder_us: 1500,
            sheet_us: 1500,
        }),
        steering,
        ..Telemetry::default()
    }
}

#[test]
fn only_the_station_in_control_sets_intervals_a_stranger_is_denied() {
    let mut c = with_station();
    c.downlink(
        at(0),
        Downlink::Telemetry(Box::new(servos_telemetry(false))),
    );
    feed(&mut c, at(0), udp(2), link::connection::gcs_heartbeat());
    // A stranger turns SERVO_OUTPUT_RAW off: denied, with a reason, to it alone.
    ask(&mut c, 5, 2, 511, [36.0, -1.0]);
    let out = routed(&mut c);
    assert_eq!(acks(&out), [CommandResult::Denied]);
    assert!(out.iter().all(|(d, _)| *d == Dest::To(udp(2))));
    assert!(about(servo_count(&mut c, 10, 10_010), 20), "still 2 Hz");
    // A stranger's REQUEST_DATA_STREAM changes nothing either.
    let stop = MavMessage::REQUEST_DATA_STREAM(REQUEST_DATA_STREAM_DATA {
        req_message_rate: 0,
        target_system: 1,
        target_component: 1,
        req_stream_id: MavDataStream::MAV_DATA_STREAM_ALL,
        start_stop: 0,
    });
    feed(&mut c, at(10_010), udp(2), stop.into());
    assert!(about(servo_count(&mut c, 10_020, 20_020), 20));
    // The station in control (still heard) asks for 5 Hz.
    feed(
        &mut c,
        at(20_000),
        udp(1),
        link::connection::gcs_heartbeat(),
    );
    ask(&mut c, 20_020, 1, 511, [36.0, 200_000.0]);
    assert_eq!(acks(&routed(&mut c)), [CommandResult::Accepted]);
    let n = servo_count(&mut c, 20_030, 30_030);
    assert!(about(n, 50), "{n}");
    ask(&mut c, 30_030, 1, 510, [36.0, 0.]);
    let out = routed(&mut c);
    let interval = out.iter().find_map(|(_, m)| match m {
        Message::Common(m) => match m.as_ref() {
            MavMessage::MESSAGE_INTERVAL(i) => Some((i.message_id, i.interval_us)),
            _ => None,
        },
        _ => None,
    });
    assert_eq!(interval, Some((36, 200_000)));
}

#[test]
fn intervals_over_the_radio_budget_and_a_silent_heartbeat_are_denied() {
    let mut c = with_station();
    // SYS_STATUS at 1 kHz: far over the budget.
    ask(&mut c, 0, 1, 511, [1.0, 1000.0]);
    let out = routed(&mut c);
    assert_eq!(acks(&out), [CommandResult::Denied]);
    assert!(names(&out).contains(&"STATUSTEXT"), "says why");
    ask(&mut c, 0, 1, 511, [0.0, -1.0]);
    assert_eq!(acks(&routed(&mut c)), [CommandResult::Denied]);
    // A message the boat never sends.
    ask(&mut c, 0, 1, 511, [105.0, 1e5]);
    assert_eq!(acks(&routed(&mut c)), [CommandResult::Unsupported]);
    assert!(c.encoder().bytes_per_s() <= DOWNLINK_BUDGET_BYTES_PER_S);
}

#[test]
fn mavproxys_stream_request_is_clamped_to_the_budget() {
    let mut c = with_station();
    let all = |rate| {
        MavMessage::REQUEST_DATA_STREAM(REQUEST_DATA_STREAM_DATA {
            req_message_rate: rate,
            target_system: 1,
            target_component: 1,
            req_stream_id: MavDataStream::MAV_DATA_STREAM_ALL,
            start_stop: 1,
        })
        .into()
    };
    feed(&mut c, at(0), udp(1), all(4));
    let at_4 = c.encoder().interval(Stream::Position);
    let p4 = at_4.expect("on");
    assert!(
        p4 >= Duration::from_millis(250) && p4 < Duration::from_millis(500),
        "4 Hz clamped to what fits, above 2 Hz: {p4:?}"
    );
    assert!(c.encoder().bytes_per_s() <= DOWNLINK_BUDGET_BYTES_PER_S);
    feed(&mut c, at(0), udp(1), all(50));
    assert!(c.encoder().bytes_per_s() <= DOWNLINK_BUDGET_BYTES_PER_S);
    let p = c.encoder().interval(Stream::Position).expect("on");
    assert!(p > Duration::from_millis(20), "clamped: {p:?}");
    assert_eq!(
        c.encoder().interval(Stream::Heartbeat),
        Some(Duration::from_secs(1)),
        "HEARTBEAT is no stream group's"
    );
}

#[test]
fn timesync_ping_and_ftp_are_answered() {
    let mut c = with_station();
    let ts = MavMessage::TIMESYNC(TIMESYNC_DATA {
        tc1: 0,
        ts1: 42,
        target_system: 0,
        target_component: 0,
    });
    feed(&mut c, at(1500), udp(1), ts.into());
    let ping = MavMessage::PING(PING_DATA {
        time_usec: 7,
        seq: 3,
        target_system: 0,
        target_component: 0,
    });
    feed(&mut c, at(1500), udp(1), ping.into());
    let mut payload = [0u8; 251];
    payload[3] = 4; // OpenFileRO "@PARAM/param.pck"
    let ftp = MavMessage::FILE_TRANSFER_PROTOCOL(FILE_TRANSFER_PROTOCOL_DATA {
        target_network: 0,
        target_system: 1,
        target_component: 1,
        payload,
    });
    feed(&mut c, at(1500), udp(1), ftp.into());
    let out = routed(&mut c);
    assert_eq!(names(&out), ["TIMESYNC", "PING", "FILE_TRANSFER_PROTOCOL"]);
    for (_, m) in &out {
        let Message::Common(m) = m else { panic!() };
        match m.as_ref() {
            MavMessage::TIMESYNC(t) => assert_eq!((t.tc1, t.ts1), (1_500_000_000, 42)),
            MavMessage::PING(p) => assert_eq!((p.time_usec, p.seq, p.target_system), (7, 3, 255)),
            MavMessage::FILE_TRANSFER_PROTOCOL(f) => {
                assert_eq!((f.payload[3], f.payload[12]), (129, 10), "NAK FileNotFound")
            }
            _ => panic!(),
        }
    }
}

#[test]
fn manual_control_and_arming_go_up_to_the_owner() {
    let mut c = with_station();
    let mc = MavMessage::MANUAL_CONTROL(MANUAL_CONTROL_DATA {
        x: 0,
        y: 500,
        z: i16::MAX,
        r: 0,
        buttons: 0,
        target: 1,
        ..Default::default()
    });
    feed(&mut c, at(0), udp(1), mc.into());
    ask(&mut c, 0, 1, 400, [0.0, 21196.0]);
    ask(&mut c, 0, 1, 400, [0.5, 0.0]);
    let up: Vec<_> = c
        .take_uplink()
        .into_iter()
        .filter(|u| !matches!(u, Uplink::GcsHeartbeat { .. } | Uplink::GcsConnected { .. }))
        .collect();
    assert_eq!(up.len(), 2, "{up:?}");
    assert!(matches!(up[0], Uplink::ManualControl(o)
        if o.rudder == RcField::Pulse(1750) && o.sheet == RcField::Ignore));
    assert!(matches!(up[1], Uplink::Command(r)
        if r.command == Command::Arm { arm: false, force: true }));
    assert_eq!(acks(&routed(&mut c)), [CommandResult::Denied], "param1 0.5");
}

#[test]
fn while_steering_servo_feedback_is_ten_hertz_and_leaves_with_the_tick_that_moved_it() {
    let mut c = with_station();
    c.downlink(
        at(0),
        Downlink::Telemetry(Box::new(servos_telemetry(false))),
    );
    assert!(about(servo_count(&mut c, 0, 10_000), 20), "2 Hz in Auto");
    c.downlink(
        at(10_000),
        Downlink::Telemetry(Box::new(servos_telemetry(true))),
    );
    routed(&mut c);
    assert!(
        about(servo_count(&mut c, 10_000, 20_000), 100),
        "10 Hz while steering"
    );
    // The override's effect: the servos move; the frame leaves as the telemetry arrives.
    let mut moved = servos_telemetry(true);
    moved.servos = Some(Servos {
        rudder_us: 1800,
        sheet_us: 1500,
    });
    c.downlink(at(20_003), Downlink::Telemetry(Box::new(moved)));
    let out = routed(&mut c);
    assert!(names(&out).contains(&"SERVO_OUTPUT_RAW"), "before any poll");
}
