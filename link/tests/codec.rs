//! Byte-level tests of framing, decoding and signing against frames computed by pymavlink.

#[allow(dead_code)]
#[path = "golden/frames.rs"]
mod frames;

#[path = "golden/crc_extra.rs"]
mod crc_golden;

use std::time::Duration;

use link::dialect::command::{MAV_CMD_DO_SET_MODE, MAV_CMD_WINDWARD_TACK_NOW};
use link::dialect::generated::{MavAutopilot, MavMessage, MavState, MavType};
use link::dialect::{HelmState, Message, TackEventKind, TaskKind};
use link::frame::{Header, Version, encode_v2};
use link::signing::{
    EPOCH_2015_UNIX_S, MemoryTimestampStore, Refusal, Signing, SigningConfig, SigningKey,
};
use link::{FrameError, FrameParser};
use sailing::Tack;

fn parse_one(bytes: &[u8]) -> link::Frame {
    let mut p = FrameParser::new();
    let items = p.parse_all(bytes);
    assert_eq!(items.len(), 1, "{items:?}");
    items
        .into_iter()
        .next()
        .and_then(Result::ok)
        .expect("one frame")
}

#[test]
fn heartbeat_v2_golden() {
    let f = parse_one(frames::HEARTBEAT_V2);
    assert_eq!(f.version, Version::V2);
    assert_eq!((f.header.sysid, f.header.compid, f.msgid), (1, 1, 0));
    let Ok(Message::Common(m)) = f.message() else {
        panic!("heartbeat")
    };
    let MavMessage::HEARTBEAT(hb) = *m else {
        panic!("heartbeat")
    };
    assert_eq!(hb.custom_mode, 10);
    assert_eq!(hb.mavtype, MavType::MAV_TYPE_SURFACE_BOAT);
    // Our encoder's heartbeat, field by field (the golden frame, from pymavlink, is a HOLD-like
    // base mode, so its bytes are not ours; what it pins is the framing below).
    let ours = link::telemetry::heartbeat(&link::telemetry::Status {
        mode: link::RoverMode::Auto,
        armed: true,
        system_status: link::telemetry::SystemStatus::Active,
    });
    let Message::Common(ours_m) = &ours else {
        panic!("common")
    };
    let MavMessage::HEARTBEAT(ours_hb) = ours_m.as_ref() else {
        panic!("hb")
    };
    assert_eq!(ours_hb.custom_mode, hb.custom_mode);
    assert_eq!(ours_hb.mavtype, MavType::MAV_TYPE_SURFACE_BOAT);
    assert_eq!(ours_hb.autopilot, MavAutopilot::MAV_AUTOPILOT_ARDUPILOTMEGA);
    assert_eq!(
        ours_hb.base_mode.bits(),
        link::RoverMode::Auto.base_mode(true)
    );
    assert_eq!(ours_hb.system_status, MavState::MAV_STATE_ACTIVE);
    assert_eq!(ours_hb.mavlink_version, 3);
    // And the framing of the golden message gives the golden bytes.
    assert_framed_as(0, f.message().expect("decodes"), frames::HEARTBEAT_V2);
}

#[test]
fn heartbeat_v1_is_read() {
    let f = parse_one(frames::HEARTBEAT_V1);
    assert_eq!(f.version, Version::V1);
    assert!(matches!(f.message(), Ok(Message::Common(_))));
}

/// Asserts that our framing of `m` (system 1, component 1, sequence `seq`) is `golden`.
fn assert_framed_as(seq: u8, m: Message, golden: &[u8]) {
    let h = Header {
        seq,
        sysid: 1,
        compid: 1,
    };
    let ours = encode_v2(h, m.id(), &m.encode(), None).expect("known");
    assert_eq!(ours, golden);
}

#[test]
fn windward_messages_golden() {
    let Ok(Message::SailingState(st)) = parse_one(frames::SAILING_STATE_V2).message() else {
        panic!("sailing state")
    };
    assert_eq!(st.time_boot_ms, 123_456);
    assert_eq!(st.apparent_wind_angle, 35.5);
    assert_eq!(st.rudder, -12.5);
    assert_eq!(st.task_index, 2);
    assert_eq!(st.helm_state, HelmState::OnTack);
    assert_eq!(st.task_kind, TaskKind::ToWaypoint);
    assert_eq!(st.tack, Some(Tack::Starboard));
    assert_framed_as(7, Message::SailingState(st), frames::SAILING_STATE_V2);

    let Ok(Message::TackEvent(ev)) = parse_one(frames::TACK_EVENT_V2).message() else {
        panic!("tack event")
    };
    assert_eq!(ev.kind, TackEventKind::Succeeded);
    assert_eq!(ev.procedure_name, "TackSheetOut");
    assert_eq!(ev.duration, 9.5);
    assert_eq!(ev.tack, Some(Tack::Port));
    assert_framed_as(7, Message::TackEvent(ev), frames::TACK_EVENT_V2);

    // The kind added for a tack given up in irons (5), as pymavlink encodes it.
    let Ok(Message::TackEvent(ev)) = parse_one(frames::TACK_EVENT_IN_IRONS_V2).message() else {
        panic!("tack event")
    };
    assert_eq!(ev.kind, TackEventKind::InIrons);
    assert_eq!(
        (ev.procedure_name.as_str(), ev.duration),
        ("BasicTack", 5.2)
    );
    assert_framed_as(7, Message::TackEvent(ev), frames::TACK_EVENT_IN_IRONS_V2);

    let Ok(Message::Procedure(pr)) = parse_one(frames::PROCEDURE_V2).message() else {
        panic!("procedure")
    };
    assert_eq!(pr.name, "BasicJibe");
    assert_eq!(pr.last_times, vec![19.0]);
    assert_eq!((pr.count, pr.initial_position, pr.running), (4, 3, false));
    assert_framed_as(7, Message::Procedure(pr), frames::PROCEDURE_V2);
}

#[test]
fn rc_override_and_param_set_golden() {
    let f = parse_one(frames::RC_OVERRIDE_V2);
    let Ok(Message::Common(m)) = f.message() else {
        panic!("rc")
    };
    let MavMessage::RC_CHANNELS_OVERRIDE(rc) = *m else {
        panic!("rc")
    };
    assert_eq!(
        (rc.chan1_raw, rc.chan2_raw, rc.chan3_raw, rc.chan4_raw),
        (1600, 65535, 1400, 0)
    );
    assert_eq!((rc.chan9_raw, rc.chan10_raw), (1700, 65534));
    let f = parse_one(frames::PARAM_SET_V2);
    let Ok(Message::Common(m)) = f.message() else {
        panic!("param")
    };
    let MavMessage::PARAM_SET(ps) = *m else {
        panic!("param")
    };
    assert_eq!(ps.param_id.to_str().ok(), Some("SEL_TIMEOUT"));
    assert_eq!(ps.param_value, 30.0);
}

fn signing_at(unix_s: u64) -> (Signing, Duration) {
    let key = SigningKey::from_passphrase("windward sails");
    let now = Duration::from_secs(unix_s);
    let s = Signing::new(
        SigningConfig::new(key),
        Box::new(MemoryTimestampStore::new()),
        now,
    )
    .expect("memory store");
    (s, now)
}

/// pymavlink signed these frames with timestamp 300_000_000_000 (3,000,000 s after 2015).
const SIGNED_AT: u64 = EPOCH_2015_UNIX_S + 3_000_000;

/// The golden frame `bytes`, checked to be a COMMAND_LONG of `command`.
fn command_frame(bytes: &[u8], command: u16) -> link::Frame {
    let f = parse_one(bytes);
    let Ok(Message::CommandLong(c)) = f.message() else {
        panic!("a command: {:?}", f.message())
    };
    assert_eq!(c.command, command);
    f
}

#[test]
fn pymavlink_signature_is_accepted_then_replay_refused() {
    let (mut s, now) = signing_at(SIGNED_AT + 10);
    let f = command_frame(frames::SIGNED_TACK_NOW_V2, MAV_CMD_WINDWARD_TACK_NOW);
    assert_eq!(s.check(&f, now), Ok(link::signing::Verdict::Signed));
    assert_eq!(s.check(&f, now), Err(Refusal::Replay));
    // The next frame of the stream (timestamp + 1) is accepted, once.
    let g = command_frame(frames::SIGNED_SET_MODE_V2, MAV_CMD_DO_SET_MODE);
    assert_eq!(s.check(&g, now), Ok(link::signing::Verdict::Signed));
    assert_eq!(s.check(&g, now), Err(Refusal::Replay));
    // And the first one, older than the stream's last, is still a replay.
    assert_eq!(s.check(&f, now), Err(Refusal::Replay));
    assert_eq!(s.refusals().replay, 3);
}

#[test]
fn wrong_key_flipped_bit_and_stale_stream_are_refused() {
    let (mut s, now) = signing_at(SIGNED_AT);
    let mut bytes = frames::SIGNED_TACK_NOW_V2.to_vec();
    let last = bytes.len() - 1;
    bytes[last] ^= 1;
    let f = parse_one(&bytes);
    assert_eq!(s.check(&f, now), Err(Refusal::BadSignature));

    let other = SigningKey::from_passphrase("another");
    let mut o = Signing::new(
        SigningConfig::new(other),
        Box::new(MemoryTimestampStore::new()),
        now,
    )
    .expect("store");
    assert_eq!(
        o.check(&parse_one(frames::SIGNED_TACK_NOW_V2), now),
        Err(Refusal::BadSignature)
    );

    // Our clock 61 s past the frame's timestamp: a new stream that old is refused.
    let (mut late, now) = signing_at(SIGNED_AT + 61);
    assert_eq!(
        late.check(&parse_one(frames::SIGNED_TACK_NOW_V2), now),
        Err(Refusal::StaleStream)
    );
    let (mut ok, now) = signing_at(SIGNED_AT + 59);
    assert!(
        ok.check(&parse_one(frames::SIGNED_TACK_NOW_V2), now)
            .is_ok()
    );
}

#[test]
fn unsigned_policy() {
    let (mut s, now) = signing_at(SIGNED_AT);
    assert_eq!(
        s.check(&parse_one(frames::HEARTBEAT_V2), now),
        Ok(link::signing::Verdict::UnsignedReadOnly)
    );
    assert_eq!(
        s.check(&parse_one(frames::RC_OVERRIDE_V2), now),
        Err(Refusal::Unsigned)
    );
    assert_eq!(
        s.check(&parse_one(frames::PARAM_SET_V2), now),
        Err(Refusal::Unsigned)
    );
    let key = SigningKey::from_passphrase("windward sails");
    let strict = SigningConfig {
        allow_unsigned_read_only: false,
        ..SigningConfig::new(key)
    };
    let mut st = Signing::new(strict, Box::new(MemoryTimestampStore::new()), now).expect("store");
    assert_eq!(
        st.check(&parse_one(frames::HEARTBEAT_V2), now),
        Err(Refusal::Unsigned)
    );
    assert_eq!(s.refusals().unsigned, 2);
}

#[test]
fn our_signed_frames_verify_and_timestamps_rise() {
    let (mut tx, now) = signing_at(SIGNED_AT);
    let (mut rx, _) = signing_at(SIGNED_AT);
    let h = Header {
        seq: 0,
        sysid: 1,
        compid: 1,
    };
    let payload = Message::Wind(link::windward::Wind {
        direction: 10.0,
        speed: 2.0,
        speed_z: 0.0,
    })
    .encode();
    let mut last = 0;
    for _ in 0..3 {
        let mut sign = |part: &[u8]| tx.sign(now, part);
        let bytes = encode_v2(h, 168, &payload, Some(&mut sign)).expect("known");
        let f = parse_one(&bytes);
        let ts = f.signature.map(|s| s.timestamp).unwrap_or_default();
        assert!(ts > last);
        last = ts;
        assert!(rx.check(&f, now).is_ok());
    }
}

#[test]
fn bad_crc_and_unknown_ids_are_structured_errors() {
    let mut bytes = frames::HEARTBEAT_V2.to_vec();
    bytes[12] ^= 0x40;
    let items = FrameParser::new().parse_all(&bytes);
    assert!(
        matches!(
            items.first(),
            Some(Err(FrameError::BadCrc { msgid: 0, .. }))
        ),
        "{items:?}"
    );
    let mut unknown = frames::HEARTBEAT_V2.to_vec();
    unknown[7] = 0x99;
    unknown[8] = 0x99;
    let items = FrameParser::new().parse_all(&unknown);
    assert!(
        matches!(items.first(), Some(Err(FrameError::UnknownMessage(_)))),
        "{items:?}"
    );
}

#[test]
fn split_stream_and_truncation() {
    let mut p = FrameParser::new();
    let all: Vec<u8> = [frames::HEARTBEAT_V2, frames::SAILING_STATE_V2].concat();
    p.push(&all[..15]);
    assert!(p.next().is_none(), "waits for the rest");
    p.push(&all[15..]);
    assert!(matches!(p.next(), Some(Ok(_))));
    assert!(matches!(p.next(), Some(Ok(_))));
    assert!(p.next().is_none());
    // A datagram cut short: reported, then the parser is empty.
    let items = FrameParser::new().parse_all(&frames::SAILING_STATE_V2[..30]);
    assert!(
        matches!(items.first(), Some(Err(FrameError::Truncated { .. }))),
        "{items:?}"
    );
    assert!(items.iter().all(Result::is_err));
}

#[test]
fn every_message_of_the_xml_has_pymavlinks_id_name_and_crc_extra() {
    use link::dialect::MavMessage;
    use mavlink_core::Message as _;
    for &(id, name, crc) in crc_golden::CRC_EXTRA {
        assert_eq!(link::dialect::crc_extra(id), Some(crc), "{name} ({id})");
        let m = MavMessage::default_message_from_id(id).expect("generated");
        assert_eq!(m.message_name(), name);
    }
    // Nothing more either: the generated dialect is exactly windward.xml's.
    assert_eq!(MavMessage::all_ids().len(), crc_golden::CRC_EXTRA.len());
}

#[test]
fn a_command_no_dialect_has_decodes_from_pymavlinks_frame_and_round_trips() {
    let f = parse_one(crc_golden::COMMAND_LONG_UNKNOWN_V2);
    let Ok(Message::CommandLong(c)) = f.message() else {
        panic!("command long")
    };
    assert_eq!(
        (c.command, c.target_system, c.params[0], c.params[1]),
        (43999, 1, 1.0, 2.0)
    );
    assert_eq!(link::dialect::command::command_name(c.command), None);
    let ours = encode_v2(f.header, 76, &Message::CommandLong(c).encode(), None).expect("known");
    assert_eq!(ours, crc_golden::COMMAND_LONG_UNKNOWN_V2);
}

#[test]
fn a_command_no_dialect_has_is_answered_unsupported_to_its_sender() {
    use link::core::{LinkConfig, LinkCore, Now};
    use link::dialect::{CommandAck, CommandResult};
    let now = Now {
        mono: Duration::from_secs(1),
        unix: Duration::from_secs(EPOCH_2015_UNIX_S + 100_000),
    };
    let mut core = LinkCore::new(LinkConfig::default(), None);
    core.receive_bytes(
        now,
        &mut FrameParser::new(),
        crc_golden::COMMAND_LONG_UNKNOWN_V2,
        true,
    );
    assert!(core.take_uplink().is_empty());
    let answers: Vec<Message> = core
        .take_outgoing()
        .iter()
        .flat_map(|b| FrameParser::new().parse_all(b))
        .filter_map(|f| f.ok()?.message().ok())
        .collect();
    assert_eq!(
        answers,
        vec![Message::CommandAck(CommandAck::new(
            43999,
            CommandResult::Unsupported,
            255,
            190
        ))]
    );
}
