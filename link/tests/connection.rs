//! The link layer from the ground station's side: bytes read by a [`Connection`] (what the
//! console holds) give the frames, errors and statistics that the boat's [`LinkCore`] gets from
//! the same bytes, and what a Connection sends the boat reads, signed or not.

use std::time::Duration;

use link::dialect::generated::MavMessage;
use link::frame::Framer;
use link::rc::ChannelField;
use link::rc::mapping::{override_fields, override_message};
use link::signing::{MemoryTimestampStore, Signing, SigningConfig, SigningKey};
use link::{Connection, FrameError, FrameParser, LinkConfig, LinkCore, Message, Now, RcChannels};

const UNIX: Duration = Duration::from_secs(1_777_593_600);

fn heartbeat() -> Message {
    // MAV_TYPE_SURFACE_BOAT (11), ArduPilot (3).
    Message::decode(0, &[0, 0, 0, 0, 11, 3, 81, 4, 3]).expect("heartbeat")
}

fn rc_override() -> Message {
    let raw = override_fields(
        RcChannels::default(),
        ChannelField::Pulse(1600),
        ChannelField::Ignore,
    );
    MavMessage::RC_CHANNELS_OVERRIDE(override_message((1, 1), raw)).into()
}

/// `n` frames of the sender (7, 1), numbered from 0.
fn boat_frames(n: usize) -> Vec<Vec<u8>> {
    let mut f = Framer::new(7, 1);
    (0..n)
        .map(|_| f.frame(&heartbeat(), None, UNIX).expect("frames"))
        .collect()
}

fn signing() -> Signing {
    let config = SigningConfig::new(SigningKey::from_passphrase("windward sails"));
    Signing::new(config, Box::new(MemoryTimestampStore::new()), UNIX).expect("memory")
}

fn now() -> Now {
    Now {
        mono: Duration::from_secs(1),
        unix: UNIX,
    }
}

#[test]
fn a_frame_split_across_reads_comes_out_once_whole() {
    let bytes = boat_frames(2).concat();
    let mut c = Connection::new(255, 190, None);
    let mut got = Vec::new();
    for b in &bytes {
        got.extend(c.receive(std::slice::from_ref(b), false));
    }
    let seqs: Vec<u8> = got
        .into_iter()
        .map(|r| r.expect("no error").header.seq)
        .collect();
    assert_eq!(seqs, vec![0, 1]);
    assert_eq!(c.stats().rx_frames, 2);
    assert_eq!(c.stats().rx_bytes, bytes.len() as u64);
    // Cut short inside one datagram, the same frame is dropped, not waited for.
    let mut c = Connection::new(255, 190, None);
    let short = &bytes[..bytes.len() / 2 + 3];
    let out = c.receive(short, true);
    assert_eq!(out.iter().filter(|r| r.is_ok()).count(), 1);
    assert!(
        out.iter()
            .any(|r| matches!(r, Err(FrameError::Truncated { .. })))
    );
    assert_eq!(c.stats().truncated, 1);
}

#[test]
fn garbage_between_frames_is_skipped_and_counted_as_the_boat_counts_it() {
    let f = boat_frames(3);
    let mut bytes = f[0].clone();
    bytes.extend_from_slice(b"line noise");
    bytes.extend_from_slice(&f[1]);
    let mut corrupt = f[2].clone();
    corrupt[12] ^= 0x40;
    bytes.extend_from_slice(&corrupt);
    bytes.extend_from_slice(&f[2]);
    for at_end in [false, true] {
        let mut c = Connection::new(255, 190, None);
        let frames: Vec<u8> = c
            .receive(&bytes, at_end)
            .into_iter()
            .filter_map(Result::ok)
            .map(|f| f.header.seq)
            .collect();
        assert_eq!(frames, vec![0, 1, 2]);
        let mut core = LinkCore::new(LinkConfig::default(), None);
        core.receive_bytes(now(), &mut FrameParser::new(), &bytes, at_end);
        let (ours, boat) = (c.stats(), core.stats());
        assert_eq!(ours.garbage_bytes, boat.garbage_bytes, "at end {at_end}");
        assert_eq!(ours.crc_errors, boat.crc_errors);
        assert_eq!(ours.crc_errors, 1);
        assert_eq!(ours.rx_frames, boat.rx_frames);
        assert!(ours.garbage_bytes >= b"line noise".len() as u64);
    }
}

#[test]
fn sequence_gaps_are_counted_the_same_on_both_ends() {
    let all = boat_frames(600);
    // Lost: 5 and 6, 200 in a row (more than half the sequence space), and across the wrap.
    let kept: Vec<&Vec<u8>> = all
        .iter()
        .enumerate()
        .filter(|(i, _)| !matches!(i, 5 | 6 | 100..300 | 510..515))
        .map(|(_, f)| f)
        .collect();
    let mut c = Connection::new(255, 190, None);
    let mut core = LinkCore::new(LinkConfig::default(), None);
    let mut parser = FrameParser::new();
    for f in &kept {
        c.receive(f, true);
        core.receive_bytes(now(), &mut parser, f, true);
    }
    let ours = c.stream((7, 1)).expect("heard");
    let boat = core.stats().streams[&(7, 1)];
    assert_eq!(ours.received, kept.len() as u64);
    assert_eq!(ours.lost, 2 + 200 + 5);
    assert_eq!(*ours, boat);
}

#[test]
fn a_signed_frame_is_read_and_what_we_sign_the_boat_obeys() {
    // The boat signs; the ground station reads the signature block.
    let mut core = LinkCore::new(LinkConfig::default(), Some(signing()));
    core.send(now(), &heartbeat());
    let bytes = core.take_outgoing().concat();
    let mut c = Connection::new(255, 190, Some(signing()));
    let frames: Vec<_> = c.receive(&bytes, true).into_iter().collect();
    let [Ok(f)] = frames.as_slice() else {
        panic!("one whole frame: {frames:?}")
    };
    let sig = f.signature.expect("signed");
    let key = SigningKey::from_passphrase("windward sails");
    let part = f.signed_part().expect("signed part");
    assert_eq!(link::signing::signature(&key, part), sig.value);
    // The ground station signs; the boat, which refuses an unsigned override, obeys it.
    assert!(c.signs());
    let signed = c.send(&rc_override(), UNIX).expect("frames");
    core.receive_bytes(now(), &mut FrameParser::new(), &signed, true);
    assert_eq!(core.stats().refused.total(), 0, "signed: accepted");
    assert!(
        !core.take_uplink().is_empty(),
        "the override reached the boat"
    );
    let mut unsigned = Connection::new(255, 190, None);
    let bytes = unsigned.send(&rc_override(), UNIX).expect("frames");
    core.receive_bytes(now(), &mut FrameParser::new(), &bytes, true);
    assert_eq!(core.stats().refused.total(), 1, "unsigned: refused");
    assert_eq!(c.stats().tx_frames, 1);
}

#[test]
fn our_own_frames_echoed_back_are_dropped() {
    let mut c = Connection::new(255, 190, None);
    let ours = c.send(&heartbeat(), UNIX).expect("frames");
    assert!(c.receive(&ours, true).is_empty());
    assert_eq!(c.stats().rx_frames, 0);
    assert!(c.stream((255, 190)).is_none());
}
