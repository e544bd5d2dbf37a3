//! Where the sans-IO core sends what: telemetry to every peer, answers to who asked; who earns a
//! peer's place (a valid frame, signed when signing is on); the answer budgets.

use link::core::{Downlink, LinkConfig, LinkCore, Now};
use link::dialect::command::{CommandLong, MAV_CMD_WINDWARD_TACK_NOW};
use link::dialect::{CommandResult, Message};
use link::frame::encode_message;
use link::signing::{Signing, SigningKey};
use link::testkit::{
    self, GCS, at, frame, numbered_params, param_request_list, param_request_read, signing, udp,
};
use link::{Dest, FrameParser, Route, Severity, Uplink};

fn core(signing: Option<Signing>) -> LinkCore {
    LinkCore::new(
        LinkConfig {
            params: numbered_params(5),
            ..LinkConfig::default()
        },
        signing,
    )
}

fn heartbeat() -> Message {
    link::connection::gcs_heartbeat()
}

fn read(index: i16) -> Message {
    param_request_read(index, "")
}

fn tack_now() -> Message {
    Message::CommandLong(CommandLong {
        target_system: 1,
        target_component: 1,
        command: MAV_CMD_WINDWARD_TACK_NOW,
        ..CommandLong::default()
    })
}

fn feed(c: &mut LinkCore, now: Now, from: Route, bytes: &[u8]) {
    c.receive_from(now, from, &mut FrameParser::new(), bytes, true);
}

fn unsigned(m: &Message) -> Vec<u8> {
    frame(GCS, m)
}

/// The messages sent, each with where it went.
fn routed(c: &mut LinkCore) -> Vec<(Dest, &'static str)> {
    testkit::routed(c)
        .into_iter()
        .map(|(d, m)| (d, m.name()))
        .collect()
}

#[test]
fn garbage_and_bad_frames_earn_nothing_a_valid_frame_earns_a_place() {
    let mut c = core(None);
    feed(&mut c, at(0), udp(1), &[0x55]);
    feed(
        &mut c,
        at(0),
        udp(2),
        &[0xfd, 9, 0, 0, 0, 1, 1, 0, 0, 0, 1, 2, 3],
    );
    let mut bad_crc = unsigned(&heartbeat());
    let last = bad_crc.len() - 1;
    bad_crc[last] ^= 0xff;
    feed(&mut c, at(0), udp(3), &bad_crc);
    assert!(c.peers().is_empty());
    feed(&mut c, at(0), udp(4), &unsigned(&heartbeat()));
    assert!(c.peers().is_peer(udp(4)));
    assert_eq!(c.peers().control(), Some(udp(4)));
}

#[test]
fn with_signing_only_a_signed_frame_earns_a_place() {
    let key = SigningKey::from_passphrase("routing");
    let s = |link_id| signing(&key, link_id, at(0).unix);
    let mut c = core(Some(s(0)));
    // Unsigned read-only messages are accepted, but make no peer and get no answer.
    feed(&mut c, at(0), udp(1), &unsigned(&heartbeat()));
    feed(&mut c, at(0), udp(1), &unsigned(&param_request_list()));
    c.poll(at(10));
    assert!(c.peers().is_empty());
    assert!(routed(&mut c).iter().all(|(d, _)| *d != Dest::To(udp(1))));
    assert_eq!(c.stats().requests_limited, 1);
    // A wrong key neither.
    let mut wrong = signing(&SigningKey::from_passphrase("other"), 0, at(0).unix);
    let m = heartbeat();
    let forged = encode_message(GCS, &m, Some(&mut wrong), at(0).unix).expect("known");
    feed(&mut c, at(0), udp(2), &forged);
    assert!(c.peers().is_empty());
    // Signed with the key: a peer, in control.
    let mut gcs = s(3);
    let good = encode_message(GCS, &m, Some(&mut gcs), at(0).unix).expect("known");
    feed(&mut c, at(0), udp(3), &good);
    assert!(c.peers().is_peer(udp(3)));
    assert_eq!(c.peers().control(), Some(udp(3)));
}

#[test]
fn answers_go_to_who_asked_telemetry_to_all() {
    let mut c = core(None);
    feed(&mut c, at(0), udp(1), &unsigned(&heartbeat()));
    feed(&mut c, at(0), udp(2), &unsigned(&heartbeat()));
    routed(&mut c);
    feed(&mut c, at(10), udp(2), &unsigned(&param_request_list()));
    feed(&mut c, at(10), udp(2), &unsigned(&read(3)));
    // An unknown command is answered UNSUPPORTED by the link itself, to the asker.
    let unknown = Message::CommandLong(CommandLong {
        target_system: 1,
        command: 31_000,
        ..CommandLong::default()
    });
    feed(&mut c, at(10), udp(2), &unsigned(&unknown));
    let out = routed(&mut c);
    assert_eq!(
        out.iter().filter(|(_, n)| *n == "PARAM_VALUE").count(),
        6,
        "{out:?}"
    );
    assert!(out.iter().any(|(_, n)| *n == "COMMAND_ACK"), "{out:?}");
    assert!(out.iter().all(|(d, _)| *d == Dest::To(udp(2))), "{out:?}");
    // The owner's acknowledgement and reason go where the command came from.
    feed(&mut c, at(20), udp(1), &unsigned(&tack_now()));
    let up = c.take_uplink();
    let Some(Uplink::Command(req)) = up.last() else {
        panic!("{up:?}")
    };
    c.downlink(
        at(30),
        Downlink::StatusReply {
            target: req.ack.expect("acked"),
            severity: Severity::Warning,
            text: "refused: not now".into(),
        },
    );
    c.downlink(at(30), req.ack(CommandResult::Denied).expect("acked"));
    let out = routed(&mut c);
    assert_eq!(
        out,
        vec![
            (Dest::To(udp(1)), "STATUSTEXT"),
            (Dest::To(udp(1)), "COMMAND_ACK")
        ]
    );
    // Telemetry goes to all.
    c.downlink(at(40), Downlink::Telemetry(Box::default()));
    c.poll(at(40));
    let out = routed(&mut c);
    assert!(!out.is_empty() && out.iter().all(|(d, _)| *d == Dest::All));
    // An acknowledgement of nothing the link passed up goes nowhere.
    c.downlink(at(50), req.ack(CommandResult::Accepted).expect("acked"));
    c.downlink(
        at(50),
        Downlink::CommandAck {
            target: link::AckTarget {
                command: 1,
                sysid: 9,
                compid: 9,
            },
            result: CommandResult::Accepted,
        },
    );
    let out = routed(&mut c);
    assert_eq!(
        out,
        vec![(Dest::To(udp(1)), "COMMAND_ACK")],
        "a repeat of the last"
    );
    assert_eq!(c.stats().answers_unrouted, 1);
}

#[test]
fn strangers_share_one_budget_the_station_in_control_keeps_its_own() {
    let mut c = core(None);
    feed(&mut c, at(0), udp(1), &unsigned(&heartbeat()));
    assert_eq!(c.peers().control(), Some(udp(1)));
    // Ten strangers, each asking for the list 100 times within 10 ms: they share one budget
    // of 100 frames (20 lists of 5).
    for port in 10..20 {
        for _ in 0..100 {
            feed(&mut c, at(10), udp(port), &unsigned(&param_request_list()));
        }
    }
    for ms in (20..=200).step_by(10) {
        c.poll(at(ms));
    }
    let out = routed(&mut c);
    let to_strangers = out
        .iter()
        .filter(|(d, n)| *n == "PARAM_VALUE" && *d != Dest::To(udp(1)))
        .count();
    assert!(to_strangers <= 100 + 50 / 5, "{to_strangers}");
    assert!(out.iter().all(|(d, _)| *d != Dest::To(udp(1))));
    // The station in control still gets its list at once.
    feed(&mut c, at(210), udp(1), &unsigned(&param_request_list()));
    let out = routed(&mut c);
    assert_eq!(
        out.iter()
            .filter(|(d, n)| *n == "PARAM_VALUE" && *d == Dest::To(udp(1)))
            .count(),
        5
    );
}
