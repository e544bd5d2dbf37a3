//! Link statistics: frames and bytes each way, errors, refusals, loss from sequence numbers,
//! rates, and drops at the channels.

use std::collections::BTreeMap;
use std::time::Duration;

use crate::parser::FrameError;
use crate::signing::RefusalCounts;

/// Most (sysid, compid) senders whose loss is tracked; a new one beyond replaces the sender
/// heard least recently, so a flood of identities costs a bounded table.
pub const MAX_STREAMS: usize = 32;

/// Frames of the recent window of [`StreamStats::recent_quality`]: when received and lost
/// frames pass it, both are halved, so older frames weigh less and less.
pub const RECENT_WINDOW: u32 = 200;

/// Received and lost frames of one (sysid, compid) sender, from its sequence numbers: a gap
/// of n in the (wrapping, 8-bit) sequence is n frames lost, as pymavlink and QGroundControl
/// count it. Both ends of the link count with it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct StreamStats {
    /// Frames received.
    pub received: u64,
    /// Frames missing between those received (sequence gaps).
    pub lost: u64,
    last_seq: Option<u8>,
    /// Received and lost frames of the recent window (halved as it fills).
    recent: (u32, u32),
    /// The link's frame count when this sender was last heard (recency for eviction).
    heard: u64,
}

impl StreamStats {
    /// Records a frame with sequence number `seq`.
    pub fn record(&mut self, seq: u8) {
        let gap = self
            .last_seq
            .map_or(0, |last| seq.wrapping_sub(last.wrapping_add(1)));
        self.lost += u64::from(gap);
        self.last_seq = Some(seq);
        self.received += 1;
        let (rx, lost) = &mut self.recent;
        *rx += 1;
        *lost += u32::from(gap);
        if *rx + *lost > RECENT_WINDOW {
            *rx /= 2;
            *lost /= 2;
        }
    }

    /// The sequence number of the last frame heard, None before any.
    pub fn last_seq(&self) -> Option<u8> {
        self.last_seq
    }

    /// The fraction of the recent frames that arrived (1 without loss; see
    /// [`RECENT_WINDOW`]), None before any frame.
    pub fn recent_quality(&self) -> Option<f64> {
        let (rx, lost) = self.recent;
        (rx + lost > 0).then(|| f64::from(rx) / f64::from(rx + lost))
    }

    /// Lost / (received + lost), 0 when nothing came.
    pub fn loss_ratio(&self) -> f64 {
        let total = self.received + self.lost;
        if total == 0 {
            0.0
        } else {
            self.lost as f64 / total as f64
        }
    }
}

/// A snapshot of a link's counters.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct LinkStats {
    /// Frames received with a good checksum.
    pub rx_frames: u64,
    /// Bytes received.
    pub rx_bytes: u64,
    /// Frames sent.
    pub tx_frames: u64,
    /// Bytes sent.
    pub tx_bytes: u64,
    /// Frames with a bad checksum.
    pub crc_errors: u64,
    /// Bytes skipped while searching for a frame start.
    pub garbage_bytes: u64,
    /// Frames of a message id the dialect does not know.
    pub unknown_messages: u64,
    /// Frames cut short.
    pub truncated: u64,
    /// Frames whose payload did not decode (e.g. an invalid enum value).
    pub decode_errors: u64,
    /// Frames refused by the signing policy, by reason.
    pub refused: RefusalCounts,
    /// Per (sysid, compid) sender: received and lost frames (at most [`MAX_STREAMS`] senders,
    /// those heard most recently).
    pub streams: BTreeMap<(u8, u8), StreamStats>,
    /// Senders dropped from `streams` to make room for a new one.
    pub streams_evicted: u64,
    /// UDP peers (of listening sockets) earned by a valid frame, now.
    pub peers: usize,
    /// UDP peers evicted to make room for a newcomer.
    pub peers_evicted: u64,
    /// RC override pulses refused as implausible (outside 800..2200 us), never obeyed.
    pub rc_pulses_refused: u64,
    /// Requests (parameter reads, lists and sets, commands) not answered: over the sender's
    /// answer budget, or from a sender that is not a peer.
    pub requests_limited: u64,
    /// Answers dropped because the request they answer is no longer known (see `core`).
    pub answers_unrouted: u64,
    /// Telemetry or events the owner could not queue (downlink channel full).
    pub downlink_dropped: u64,
    /// Uplink items dropped because the owner did not drain its channel.
    pub uplink_dropped: u64,
    /// Frames a transport could not take (socket or serial queue full).
    pub tx_dropped: u64,
    /// Received bytes per second over the last second.
    pub rx_bytes_per_s: f64,
    /// Sent bytes per second over the last second.
    pub tx_bytes_per_s: f64,
    /// Received frames per second over the last second.
    pub rx_frames_per_s: f64,
    /// Sent frames per second over the last second.
    pub tx_frames_per_s: f64,
    /// Ground stations seen: system id and time since their last heartbeat.
    pub gcs: Vec<(u8, Duration)>,
}

impl LinkStats {
    /// Records a frame with sequence number `seq` from `sender`, keeping at most
    /// [`MAX_STREAMS`] senders (the one heard least recently makes room).
    pub fn record_stream(&mut self, sender: (u8, u8), seq: u8) {
        let heard = self.rx_frames;
        if !self.streams.contains_key(&sender) && self.streams.len() >= MAX_STREAMS {
            let oldest = self
                .streams
                .iter()
                .min_by_key(|(_, s)| s.heard)
                .map(|(&k, _)| k);
            if let Some(k) = oldest {
                self.streams.remove(&k);
                self.streams_evicted += 1;
            }
        }
        let s = self.streams.entry(sender).or_default();
        s.record(seq);
        s.heard = heard;
    }

    /// Counts bytes the parser dropped, by why ([`FrameError`]).
    pub fn count_error(&mut self, e: &FrameError) {
        match e {
            FrameError::Garbage(n) => self.garbage_bytes += *n as u64,
            FrameError::BadCrc { .. } => self.crc_errors += 1,
            FrameError::UnknownMessage(_) | FrameError::UnsupportedFlags(_) => {
                self.unknown_messages += 1
            }
            FrameError::Truncated { .. } => self.truncated += 1,
        }
    }

    /// Counts a frame sent.
    pub fn count_sent(&mut self, bytes: usize) {
        self.tx_frames += 1;
        self.tx_bytes += bytes as u64;
    }

    /// Frames lost over all senders.
    pub fn lost_frames(&self) -> u64 {
        self.streams.values().map(|s| s.lost).sum()
    }
}

/// Computes the per-second rates from counters sampled at least a second apart.
#[derive(Debug, Clone, Default)]
pub struct RateMeter {
    at: Option<Duration>,
    rx_bytes: u64,
    tx_bytes: u64,
    rx_frames: u64,
    tx_frames: u64,
}

impl RateMeter {
    /// Updates the rates of `s` at `now` (any monotonic origin) when a second has passed
    /// since the last update.
    pub fn update(&mut self, now: Duration, s: &mut LinkStats) {
        let Some(at) = self.at else {
            *self = Self {
                at: Some(now),
                ..Self::snapshot(s)
            };
            return;
        };
        let dt = now.saturating_sub(at).as_secs_f64();
        if dt < 1.0 {
            return;
        }
        s.rx_bytes_per_s = (s.rx_bytes - self.rx_bytes) as f64 / dt;
        s.tx_bytes_per_s = (s.tx_bytes - self.tx_bytes) as f64 / dt;
        s.rx_frames_per_s = (s.rx_frames - self.rx_frames) as f64 / dt;
        s.tx_frames_per_s = (s.tx_frames - self.tx_frames) as f64 / dt;
        *self = Self {
            at: Some(now),
            ..Self::snapshot(s)
        };
    }

    fn snapshot(s: &LinkStats) -> Self {
        Self {
            at: None,
            rx_bytes: s.rx_bytes,
            tx_bytes: s.tx_bytes,
            rx_frames: s.rx_frames,
            tx_frames: s.tx_frames,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn loss_from_sequence_gaps_with_wrap() {
        let mut s = StreamStats::default();
        for seq in [250u8, 251, 253, 254, 255, 0, 3] {
            s.record(seq);
        }
        assert_eq!(s.received, 7);
        assert_eq!(s.lost, 1 + 2);
        assert!((s.loss_ratio() - 0.3).abs() < 1e-9);
    }

    #[test]
    fn recent_quality_forgets_old_loss() {
        let mut s = StreamStats::default();
        assert_eq!(s.recent_quality(), None);
        s.record(0);
        s.record(11); // 10 lost
        assert!((s.recent_quality().expect("frames") - 2.0 / 12.0).abs() < 1e-9);
        for seq in 12..=255u8 {
            s.record(seq);
        }
        for seq in 0..=255u8 {
            s.record(seq);
        }
        assert!(s.recent_quality().expect("frames") > 0.98);
        assert_eq!(s.lost, 10, "the totals keep every loss");
    }

    #[test]
    fn errors_are_counted_by_kind() {
        let mut s = LinkStats::default();
        s.count_error(&FrameError::Garbage(7));
        s.count_error(&FrameError::Garbage(3));
        s.count_error(&FrameError::BadCrc {
            msgid: 0,
            got: 1,
            expected: 2,
        });
        s.count_error(&FrameError::UnknownMessage(9999));
        s.count_error(&FrameError::UnsupportedFlags(4));
        s.count_error(&FrameError::Truncated { have: 3, need: 12 });
        assert_eq!(
            (
                s.garbage_bytes,
                s.crc_errors,
                s.unknown_messages,
                s.truncated
            ),
            (10, 1, 2, 1)
        );
    }

    #[test]
    fn streams_are_bounded_and_keep_the_recent_senders() {
        let mut s = LinkStats {
            rx_frames: 1,
            ..LinkStats::default()
        };
        s.record_stream((255, 190), 255);
        for id in 0..65_536u32 {
            if id == 0xffbe {
                continue; // (255, 190), the real station, below
            }
            s.rx_frames += 1;
            s.record_stream(((id >> 8) as u8, id as u8), 0);
            if id % 16 == 0 {
                // The real station keeps talking.
                s.rx_frames += 1;
                s.record_stream((255, 190), (id / 16) as u8);
            }
        }
        assert_eq!(s.streams.len(), MAX_STREAMS);
        assert!(s.streams.contains_key(&(255, 190)));
        assert!(s.streams.contains_key(&(255, 255)), "the last one heard");
        assert_eq!(s.streams[&(255, 190)].lost, 0);
        assert_eq!(s.streams_evicted, 65_536 - MAX_STREAMS as u64);
    }

    #[test]
    fn rates_over_a_second() {
        let mut m = RateMeter::default();
        let mut s = LinkStats::default();
        m.update(Duration::ZERO, &mut s);
        s.tx_bytes = 500;
        s.tx_frames = 10;
        m.update(Duration::from_millis(500), &mut s);
        assert_eq!(s.tx_bytes_per_s, 0.0, "not yet a second");
        s.tx_bytes = 1000;
        m.update(Duration::from_secs(2), &mut s);
        assert_eq!(s.tx_bytes_per_s, 500.0);
        assert_eq!(s.tx_frames_per_s, 5.0);
    }
}
