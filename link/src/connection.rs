//! One end of a MAVLink link, sans-IO: bytes in, frames out; messages in, bytes out; and the
//! statistics of both. As mini-redis's `Connection` serves its server and its client alike,
//! this is what a ground station (the `windward` console) holds for its one link to the boat,
//! made of the very pieces the boat's [`LinkCore`](crate::core::LinkCore) is made of: the
//! [`FrameParser`] and its parse loop ([`FrameParser::feed`]), the [`Framer`] (sender ids,
//! sequence numbers, signing) and the [`LinkStats`] (errors by kind, sequence loss per sender,
//! rates).
//!
//! What is read comes from a transport ([`crate::transport::connect`]) or a test; what is sent
//! goes back to it. Nothing here owns a socket, a thread or a clock: times are arguments.

use std::time::Duration;

use crate::dialect::generated::{
    HEARTBEAT_DATA, MavAutopilot, MavMessage, MavModeFlag, MavState, MavType,
};

use crate::dialect::Message;
use crate::frame::{EncodeError, Frame, Framer};
use crate::parser::{FrameError, FrameParser};
use crate::signing::Signing;
use crate::stats::{LinkStats, RateMeter, StreamStats};

/// One end of a link: its parser, its framer and its statistics.
#[derive(Debug)]
pub struct Connection {
    parser: FrameParser,
    framer: Framer,
    signing: Option<Signing>,
    stats: LinkStats,
    rates: RateMeter,
}

impl Connection {
    /// The end of the sender `sysid`, `compid`, signing every frame it sends when `signing`
    /// is given.
    pub fn new(sysid: u8, compid: u8, signing: Option<Signing>) -> Self {
        Self {
            parser: FrameParser::new(),
            framer: Framer::new(sysid, compid),
            signing,
            stats: LinkStats::default(),
            rates: RateMeter::default(),
        }
    }

    /// Whether the frames sent are signed.
    pub fn signs(&self) -> bool {
        self.signing.is_some()
    }

    /// Bytes read; `at_end` when they are the whole input (one UDP datagram), so that a frame
    /// cut short is dropped rather than waited for. Returns every whole frame and every error,
    /// in order; both are counted in the statistics as the boat counts them (frames, bytes,
    /// errors by kind, sequence loss per sender). Our own frames echoed back are dropped.
    pub fn receive(&mut self, bytes: &[u8], at_end: bool) -> Vec<Result<Frame, FrameError>> {
        self.stats.rx_bytes += bytes.len() as u64;
        let ours = self.framer.ids();
        let mut out = Vec::new();
        for item in self.parser.feed(bytes, at_end) {
            match &item {
                Ok(f) if (f.header.sysid, f.header.compid) == ours => continue,
                Ok(f) => {
                    self.stats.rx_frames += 1;
                    self.stats
                        .record_stream((f.header.sysid, f.header.compid), f.header.seq);
                }
                Err(e) => self.stats.count_error(e),
            }
            out.push(item);
        }
        out
    }

    /// The frame of `msg`, with our ids and next sequence number, signed when we sign;
    /// `unix_now` is the wall clock (signing timestamps). Counted as sent.
    pub fn send(&mut self, msg: &Message, unix_now: Duration) -> Result<Vec<u8>, EncodeError> {
        let bytes = self.framer.frame(msg, self.signing.as_mut(), unix_now)?;
        self.stats.count_sent(bytes.len());
        Ok(bytes)
    }

    /// Updates the per-second rates at `now` (monotonic, any origin).
    pub fn poll(&mut self, now: Duration) {
        self.rates.update(now, &mut self.stats);
    }

    /// The statistics.
    pub fn stats(&self) -> &LinkStats {
        &self.stats
    }

    /// The loss statistics of one sender, None before its first frame.
    pub fn stream(&self, sender: (u8, u8)) -> Option<&StreamStats> {
        self.stats.streams.get(&sender)
    }
}

/// A ground station's HEARTBEAT (MAV_TYPE_GCS, no autopilot, active), as the console and
/// MAVProxy send it once a second.
pub fn gcs_heartbeat() -> Message {
    MavMessage::HEARTBEAT(HEARTBEAT_DATA {
        custom_mode: 0,
        mavtype: MavType::MAV_TYPE_GCS,
        autopilot: MavAutopilot::MAV_AUTOPILOT_INVALID,
        base_mode: MavModeFlag::empty(),
        system_status: MavState::MAV_STATE_ACTIVE,
        mavlink_version: 3,
    })
    .into()
}
