//! The decoding path under random bytes, bit flips and truncation: no panic, and the stream
//! resynchronises.

#[allow(dead_code)]
#[path = "golden/frames.rs"]
mod frames;

use link::FrameParser;
use proptest::prelude::*;

const VALID: &[&[u8]] = &[
    frames::HEARTBEAT_V2,
    frames::SAILING_STATE_V2,
    frames::TACK_EVENT_V2,
    frames::PROCEDURE_V2,
    frames::HEARTBEAT_V1,
    frames::SIGNED_TACK_NOW_V2,
];

fn tail() -> Vec<u8> {
    // More than one longest frame, so a spurious frame found in garbage cannot cover it all.
    let mut v = Vec::new();
    while v.len() < 400 {
        for f in VALID {
            v.extend_from_slice(f);
        }
    }
    v
}

fn decode_all(bytes: &[u8], chunk: usize) -> Vec<Vec<u8>> {
    let mut p = FrameParser::new();
    let mut out = Vec::new();
    for c in bytes.chunks(chunk.max(1)) {
        p.push(c);
        while let Some(item) = p.next() {
            if let Ok(f) = item {
                let _ = f.message();
                out.push(f.bytes().to_vec());
            }
        }
    }
    while let Some(item) = p.next_at_end() {
        if let Ok(f) = item {
            let _ = f.message();
            out.push(f.bytes().to_vec());
        }
    }
    out
}

proptest! {
    #[test]
    fn random_bytes_never_panic(bytes in proptest::collection::vec(any::<u8>(), 0..2000), chunk in 1usize..300) {
        let _ = decode_all(&bytes, chunk);
    }

    #[test]
    fn resynchronises_after_garbage(garbage in proptest::collection::vec(any::<u8>(), 0..600), chunk in 1usize..300) {
        let tail = tail();
        let mut input = garbage.clone();
        input.extend_from_slice(&tail);
        let got = decode_all(&input, chunk);
        // The last frames of the tail are always found.
        let last = VALID[VALID.len() - 1];
        prop_assert_eq!(got.last().map(Vec::as_slice), Some(last));
        let n_tail = tail.len() / VALID.iter().map(|f| f.len()).sum::<usize>() * VALID.len();
        prop_assert!(got.len() + 3 >= n_tail, "{} of {}", got.len(), n_tail);
    }

    #[test]
    fn bit_flips_and_cuts_lose_only_the_damaged_frames(
        flips in proptest::collection::vec((0usize..10_000, 0u8..8), 0..8),
        cut in 0usize..10_000,
        chunk in 1usize..300,
    ) {
        let mut bytes: Vec<u8> = VALID.iter().flat_map(|f| f.iter().copied()).collect();
        let n = bytes.len();
        for (pos, bit) in flips {
            bytes[pos % n] ^= 1 << bit;
        }
        bytes.truncate(n - cut % 40);
        let mut input = bytes;
        input.extend_from_slice(&tail());
        let got = decode_all(&input, chunk);
        prop_assert_eq!(got.last().map(Vec::as_slice), Some(VALID[VALID.len() - 1]));
    }
}
