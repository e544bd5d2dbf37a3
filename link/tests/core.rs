//! The sans-IO link driven with explicit times: parameters, RC override, commands, heartbeats,
//! signing policy.

use std::time::Duration;

use link::core::{Downlink, LinkConfig, LinkCore, Now};
use link::dialect::command::{CommandLong, MAV_CMD_WINDWARD_TACK_NOW};
use link::dialect::generated::MavMessage;
use link::dialect::{CommandAck, CommandResult, Message};
use link::frame::encode_message;
use link::signing::{Signing, SigningKey};
use link::testkit::{
    GCS, at, frame, messages, param_request_list, param_request_read, param_set, param_table,
    param_values, rc_override, signing, status_texts,
};
use link::{Command, FrameParser, ParamTable, RcField, RcOverride, Uplink};

fn params() -> ParamTable {
    param_table(
        [("SEL_TIMEOUT", 30.0), ("SEL_EXPLORE", 0.3), ("HDG_KP", 0.5)],
        0.0,
        100.0,
    )
}

fn core() -> LinkCore {
    core_signing(None)
}

fn core_signing(signing: Option<Signing>) -> LinkCore {
    LinkCore::new(
        LinkConfig {
            params: params(),
            ..LinkConfig::default()
        },
        signing,
    )
}

fn feed(c: &mut LinkCore, now: Now, msg: Message) {
    c.receive_bytes(now, &mut FrameParser::new(), &frame(GCS, &msg), true);
}

fn sent(c: &mut LinkCore) -> Vec<Message> {
    messages(&c.take_outgoing())
}

#[test]
fn param_list_read_set() {
    let mut c = core();
    feed(&mut c, at(0), param_request_list());
    let v = param_values(&sent(&mut c));
    assert_eq!(
        v.iter().map(|p| (p.2, p.3)).collect::<Vec<_>>(),
        vec![(0, 3), (1, 3), (2, 3)]
    );

    feed(&mut c, at(10), param_request_read(-1, "HDG_KP"));
    assert_eq!(
        param_values(&sent(&mut c)),
        vec![("HDG_KP".into(), 0.5, 2, 3)]
    );
    feed(&mut c, at(20), param_request_read(1, ""));
    assert_eq!(param_values(&sent(&mut c))[0].0, "SEL_EXPLORE");
    feed(&mut c, at(20), param_request_read(9, ""));
    assert!(sent(&mut c).is_empty(), "no such index: no answer");

    // Within the table's range: nothing stored nor answered yet, the owner decides.
    feed(&mut c, at(30), param_set("SEL_TIMEOUT", 20.0));
    assert!(param_values(&sent(&mut c)).is_empty(), "the owner answers");
    let up = c.take_uplink();
    let [
        Uplink::ParamSet {
            request,
            index: 0,
            name,
            value,
        },
    ] = up.as_slice()
    else {
        panic!("{up:?}")
    };
    assert_eq!((name.as_str(), *value), ("SEL_TIMEOUT", 20.0));
    c.downlink(
        at(35),
        Downlink::ParamAnswer {
            request: *request,
            values: vec![("SEL_TIMEOUT".into(), 20.0)],
            refused: None,
        },
    );
    let out = sent(&mut c);
    assert_eq!(param_values(&out), vec![("SEL_TIMEOUT".into(), 20.0, 0, 3)]);
    assert!(!out.iter().any(|m| m.name() == "STATUSTEXT"));
    assert_eq!(
        c.params().by_name("SEL_TIMEOUT").map(|p| p.value()),
        Some(20.0)
    );

    // Refused by the table itself: the old value comes back at once, with a STATUSTEXT
    // saying why; nothing goes up.
    feed(&mut c, at(40), param_set("SEL_TIMEOUT", 500.0));
    let out = sent(&mut c);
    assert_eq!(param_values(&out), vec![("SEL_TIMEOUT".into(), 20.0, 0, 3)]);
    assert!(out.iter().any(|m| m.name() == "STATUSTEXT"));
    assert!(c.take_uplink().is_empty());
}

/// The owner's answer, at 10 ms, to the one PARAM_SET gone up: the `values` in force after it,
/// and why it was `refused`.
fn answer(c: &mut LinkCore, values: &[(&str, f32)], refused: Option<&str>) {
    let up = c.take_uplink();
    let [Uplink::ParamSet { request, .. }] = up.as_slice() else {
        panic!("{up:?}")
    };
    c.downlink(
        at(10),
        Downlink::ParamAnswer {
            request: *request,
            values: values.iter().map(|(n, v)| ((*n).to_owned(), *v)).collect(),
            refused: refused.map(str::to_owned),
        },
    );
}

/// A PARAM_SET the owner refuses by a rule the table cannot see is answered by exactly one
/// PARAM_VALUE, with the old value, and a STATUSTEXT saying why (main echoed the new value
/// first, as if accepted, then the old one).
#[test]
fn a_param_set_the_owner_refuses_has_one_answer_the_old_value() {
    let mut c = core();
    feed(&mut c, at(0), param_set("HDG_KP", 7.0));
    let out = sent(&mut c);
    assert!(param_values(&out).is_empty(), "{:?}", param_values(&out));
    answer(&mut c, &[("HDG_KP", 0.5)], Some("HDG_KP: too lively"));
    let out = sent(&mut c);
    assert_eq!(param_values(&out), vec![("HDG_KP".into(), 0.5, 2, 3)]);
    assert_eq!(status_texts(&out), ["HDG_KP: too lively"]);
    assert_eq!(c.params().by_name("HDG_KP").map(|p| p.value()), Some(0.5));
}

/// The other values an accepted change moved go to everyone, after the asker's answer.
#[test]
fn values_moved_by_a_change_are_stored_and_sent() {
    let mut c = core();
    feed(&mut c, at(0), param_set("SEL_TIMEOUT", 40.0));
    answer(&mut c, &[("SEL_TIMEOUT", 40.0), ("SEL_EXPLORE", 0.5)], None);
    assert_eq!(
        param_values(&sent(&mut c)),
        vec![
            ("SEL_TIMEOUT".into(), 40.0, 0, 3),
            ("SEL_EXPLORE".into(), 0.5, 1, 3)
        ]
    );
    assert_eq!(
        c.params().by_name("SEL_EXPLORE").map(|p| p.value()),
        Some(0.5)
    );
}

fn rc(ch1: u16, ch3: u16) -> Message {
    rc_override(ch1, ch3)
}

#[test]
fn rc_override_fields_are_reported_and_never_expired_by_the_link() {
    let mut c = core();
    feed(&mut c, at(0), rc(1600, 1400));
    assert_eq!(
        c.take_uplink(),
        vec![Uplink::RcOverride(RcOverride {
            rudder: RcField::Pulse(1600),
            sheet: RcField::Pulse(1400)
        })]
    );
    feed(&mut c, at(200), rc(0, u16::MAX));
    assert_eq!(
        c.take_uplink(),
        vec![Uplink::RcOverride(RcOverride {
            rudder: RcField::Release,
            sheet: RcField::Ignore
        })]
    );
    // However long nothing comes, the link says nothing: expiry is the owner's.
    for ms in [900, 1000, 1200, 60_000] {
        c.poll(at(ms));
        assert!(c.take_uplink().is_empty(), "at {ms} ms");
    }
}

fn gcs_heartbeat() -> Message {
    link::connection::gcs_heartbeat()
}

#[test]
fn gcs_heartbeats_are_reported_and_never_lost_by_the_link() {
    let mut c = core();
    feed(&mut c, at(0), gcs_heartbeat());
    assert_eq!(
        c.take_uplink(),
        vec![
            Uplink::GcsHeartbeat { sysid: 255 },
            Uplink::GcsConnected { sysid: 255 }
        ]
    );
    feed(&mut c, at(1000), gcs_heartbeat());
    assert_eq!(c.take_uplink(), vec![Uplink::GcsHeartbeat { sysid: 255 }]);
    // Silent for a minute: the link records how long, and decides nothing.
    c.poll(at(61_000));
    assert!(c.take_uplink().is_empty());
    assert_eq!(c.stats().gcs, vec![(255, Duration::from_secs(60))]);
    feed(&mut c, at(62_000), gcs_heartbeat());
    assert_eq!(c.take_uplink(), vec![Uplink::GcsHeartbeat { sysid: 255 }]);
}

fn command(cmd: u16, p2: f32) -> Message {
    Message::CommandLong(CommandLong {
        target_system: 1,
        target_component: 1,
        command: cmd,
        confirmation: 0,
        params: [1.0, p2, 0.0, 0.0, 0.0, 0.0, 0.0],
    })
}

#[test]
fn commands_go_up_and_the_owner_acks() {
    let mut c = core();
    feed(&mut c, at(0), command(176, 10.0));
    let up = c.take_uplink();
    let [Uplink::Command(req)] = up.as_slice() else {
        panic!("{up:?}")
    };
    assert_eq!(req.command, Command::SetMode(link::RoverMode::Auto));
    let ack = req.ack(CommandResult::Accepted).expect("acked");
    c.downlink(at(1), ack);
    let out = sent(&mut c);
    assert_eq!(
        out,
        vec![Message::CommandAck(CommandAck::new(
            176,
            CommandResult::Accepted,
            255,
            190
        ))]
    );
    // Unknown: answered by the link.
    feed(&mut c, at(2), command(31000, 0.0));
    assert!(c.take_uplink().is_empty());
    assert_eq!(
        sent(&mut c),
        vec![Message::CommandAck(CommandAck::new(
            31000,
            CommandResult::Unsupported,
            255,
            190
        ))]
    );
    // For another system: ignored.
    feed(
        &mut c,
        at(3),
        Message::CommandLong(CommandLong {
            target_system: 9,
            command: MAV_CMD_WINDWARD_TACK_NOW,
            ..CommandLong::default()
        }),
    );
    assert!(c.take_uplink().is_empty());
}

#[test]
fn telemetry_and_events_go_out() {
    let mut c = core();
    c.downlink(at(0), Downlink::Telemetry(Box::default()));
    c.poll(at(0));
    let out = sent(&mut c);
    assert!(out.iter().any(|m| m.name() == "HEARTBEAT"), "{out:?}");
    c.downlink(
        at(1),
        Downlink::TackEvent(link::windward::TackEvent::default()),
    );
    assert_eq!(
        sent(&mut c).first().map(Message::name),
        Some("WINDWARD_TACK_EVENT")
    );
}

#[test]
fn with_a_key_unsigned_commands_are_refused_and_counted() {
    let key = SigningKey::from_passphrase("k");
    let now = at(0);
    let mut c = core_signing(Some(signing(&key, 0, now.unix)));
    feed(&mut c, now, command(44100, 0.0));
    feed(&mut c, now, rc(1500, 1500));
    feed(&mut c, now, param_set("HDG_KP", 1.0));
    assert!(c.take_uplink().is_empty());
    assert_eq!(c.stats().refused.unsigned, 3);
    assert_eq!(c.params().by_name("HDG_KP").map(|p| p.value()), Some(0.5));
    // An unsigned heartbeat is accepted but does not make a controlling ground station.
    feed(&mut c, now, gcs_heartbeat());
    assert!(c.take_uplink().is_empty());
    // Signed by the ground station: obeyed.
    let mut gcs = signing(&key, 3, now.unix);
    let bytes = encode_message(GCS, &command(44100, 0.0), Some(&mut gcs), now.unix).expect("known");
    c.receive_bytes(now, &mut FrameParser::new(), &bytes, true);
    let up = c.take_uplink();
    assert!(
        matches!(up.as_slice(), [Uplink::Command(r)] if r.command == Command::TackNow),
        "{up:?}"
    );
    // Replayed: refused.
    c.receive_bytes(now, &mut FrameParser::new(), &bytes, true);
    assert!(c.take_uplink().is_empty());
    assert_eq!(c.stats().refused.replay, 1);
    // Our own frames are signed.
    c.downlink(at(0), link::Downlink::Telemetry(Box::default()));
    c.poll(at(0));
    let out = c.take_outgoing();
    assert!(!out.is_empty() && out.iter().all(|f| f[2] & 1 == 1));
}

#[test]
fn nothing_is_announced_before_the_owner_has_told_its_state() {
    // A HEARTBEAT before the owner's first telemetry would say MANUAL (mode 0) whatever the
    // boat is doing; a ground station would take it for the truth.
    let mut c = core();
    c.poll(at(0));
    c.poll(at(1500));
    assert!(c.take_outgoing().is_empty());
    c.downlink(
        at(1600),
        link::Downlink::Telemetry(Box::new(link::Telemetry {
            status: link::telemetry::Status {
                mode: link::RoverMode::Auto,
                ..Default::default()
            },
            ..Default::default()
        })),
    );
    c.poll(at(1600));
    let modes: Vec<u32> = sent(&mut c)
        .iter()
        .filter_map(|m| match m {
            Message::Common(c) => match c.as_ref() {
                MavMessage::HEARTBEAT(h) => Some(h.custom_mode),
                _ => None,
            },
            _ => None,
        })
        .collect();
    assert_eq!(modes, vec![10], "the first HEARTBEAT says Auto");
}

#[test]
fn a_fractional_or_impossible_mode_is_denied_with_an_ack_and_never_reaches_the_owner() {
    for bad in [0.4, 3.6, 10.5, f32::NAN, -4.0, 1e12] {
        let mut c = core();
        feed(&mut c, at(0), command(176, bad));
        assert!(c.take_uplink().is_empty(), "mode {bad} went up");
        assert_eq!(
            sent(&mut c),
            vec![Message::CommandAck(CommandAck::new(
                176,
                CommandResult::Denied,
                255,
                190
            ))],
            "mode {bad}"
        );
    }
}

#[test]
fn implausible_rc_pulses_change_nothing() {
    for glitch in [1u16, 500, 3000, 65534] {
        let mut c = core();
        feed(&mut c, at(0), rc(glitch, glitch));
        assert_eq!(
            c.take_uplink(),
            vec![Uplink::RcOverride(RcOverride::default())],
            "{glitch} us"
        );
        feed(&mut c, at(100), rc(1600, 1400));
        feed(&mut c, at(200), rc(glitch, 1400));
        let up = c.take_uplink();
        assert_eq!(
            up.last(),
            Some(&Uplink::RcOverride(RcOverride {
                rudder: RcField::Ignore,
                sheet: RcField::Pulse(1400)
            })),
            "{glitch} us"
        );
        // Refused, and counted where the operator sees the link's health.
        c.poll(at(300));
        assert_eq!(c.stats().rc_pulses_refused, 3, "{glitch} us");
    }
}
