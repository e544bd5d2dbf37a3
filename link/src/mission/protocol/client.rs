//! A ground station's end of the mission protocol, sans-IO: what the console and the tests use
//! to download, upload and clear a boat's mission, fence or rally points.
//!
//! ```text
//! let mut c = MissionClient::new(boat_sysid, boat_compid);
//! c.download(MAV_MISSION_TYPE_MISSION, now)?;   // or upload(items, now), clear(type, now)
//! loop {
//!     for m in c.take_outgoing() { send(m) }
//!     c.feed(&received_from_the_boat, now);      // every message the boat sends
//!     c.poll(now);                                // timeouts and retries
//!     for e in c.take_events() { ... }            // Downloaded, Uploaded, Cleared, Failed
//! }
//! ```
//!
//! One transfer at a time. Every message of a transfer is sent again when its answer has not
//! come within [`ITEM_TIMEOUT`], up to [`RETRIES`] times; then the transfer fails
//! ([`ClientError::TimedOut`]). A MISSION_ACK other than ACCEPTED ends it
//! ([`ClientError::Refused`]), except INVALID_SEQUENCE during an upload (the boat requests the
//! item it expects again). A download ends with our MISSION_ACK ACCEPTED to the boat.

use std::time::Duration;

use super::{ITEM_TIMEOUT, Item, RETRIES, ack, count, item_to, request, type_name};
use crate::dialect::generated::{
    MISSION_CLEAR_ALL_DATA, MISSION_REQUEST_LIST_DATA, MavMessage, MavMissionResult, MavMissionType,
};

/// Why a transfer failed.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
pub enum ClientError {
    /// Another transfer is under way.
    #[error("another mission transfer is under way")]
    Busy,
    /// The boat answered with this MISSION_ACK.
    #[error("the boat refused: {0:?}")]
    Refused(MavMissionResult),
    /// No answer after the retries.
    #[error("no answer from the boat (waiting for {0})")]
    TimedOut(&'static str),
    /// Items of an upload numbered or typed otherwise than 0..n of one mission type.
    #[error("upload items must be of one mission type and numbered 0..n in order")]
    BadItems,
}

/// What became of a transfer.
#[derive(Debug, Clone, PartialEq)]
pub enum ClientEvent {
    /// A download completed.
    Downloaded {
        /// The mission type.
        mission_type: MavMissionType,
        /// The items, in order.
        items: Vec<Item>,
    },
    /// An upload was accepted.
    Uploaded {
        /// The mission type.
        mission_type: MavMissionType,
    },
    /// A clear was accepted.
    Cleared {
        /// The mission type.
        mission_type: MavMissionType,
    },
    /// A transfer failed.
    Failed {
        /// The mission type.
        mission_type: MavMissionType,
        /// Why.
        error: ClientError,
    },
}

#[derive(Debug, Clone, PartialEq)]
enum Op {
    /// Waiting for MISSION_COUNT, then for each item.
    Download {
        count: Option<u16>,
        items: Vec<Item>,
    },
    /// Our MISSION_COUNT sent; answering requests until the MISSION_ACK.
    Upload { items: Vec<Item> },
    /// MISSION_CLEAR_ALL sent, waiting for the MISSION_ACK.
    Clear,
}

#[derive(Debug, Clone, PartialEq)]
struct Transfer {
    mission_type: MavMissionType,
    op: Op,
    /// The message sent last, sent again on a timeout.
    last: MavMessage,
    sent_at: Duration,
    retries: u32,
}

/// A ground station's end of the mission protocol, talking to one boat.
#[derive(Debug, Clone)]
pub struct MissionClient {
    target_system: u8,
    target_component: u8,
    transfer: Option<Transfer>,
    out: Vec<MavMessage>,
    events: Vec<ClientEvent>,
}

impl MissionClient {
    /// A client of the boat `target_system`, `target_component`.
    pub fn new(target_system: u8, target_component: u8) -> Self {
        Self {
            target_system,
            target_component,
            transfer: None,
            out: Vec::new(),
            events: Vec::new(),
        }
    }

    /// Whether a transfer is under way.
    pub fn busy(&self) -> bool {
        self.transfer.is_some()
    }

    /// Messages to send to the boat (drained).
    pub fn take_outgoing(&mut self) -> Vec<MavMessage> {
        std::mem::take(&mut self.out)
    }

    /// What became of the transfers (drained).
    pub fn take_events(&mut self) -> Vec<ClientEvent> {
        std::mem::take(&mut self.events)
    }

    fn start(&mut self, now: Duration, mission_type: MavMissionType, op: Op, first: MavMessage) {
        self.out.push(first.clone());
        self.transfer = Some(Transfer {
            mission_type,
            op,
            last: first,
            sent_at: now,
            retries: 0,
        });
    }

    /// Starts downloading `mission_type` (MISSION_REQUEST_LIST).
    pub fn download(
        &mut self,
        mission_type: MavMissionType,
        now: Duration,
    ) -> Result<(), ClientError> {
        if self.busy() {
            return Err(ClientError::Busy);
        }
        let list = MavMessage::MISSION_REQUEST_LIST(MISSION_REQUEST_LIST_DATA {
            target_system: self.target_system,
            target_component: self.target_component,
            mission_type,
        });
        let op = Op::Download {
            count: None,
            items: Vec::new(),
        };
        self.start(now, mission_type, op, list);
        Ok(())
    }

    /// Starts uploading `items` of `mission_type` (MISSION_COUNT); the items must be of that
    /// type and numbered 0..n in order (none: the type emptied).
    pub fn upload(
        &mut self,
        mission_type: MavMissionType,
        items: Vec<Item>,
        now: Duration,
    ) -> Result<(), ClientError> {
        if self.busy() {
            return Err(ClientError::Busy);
        }
        let ordered = items
            .iter()
            .enumerate()
            .all(|(i, item)| usize::from(item.seq) == i && item.mission_type == mission_type);
        let n = u16::try_from(items.len()).map_err(|_| ClientError::BadItems)?;
        if !ordered {
            return Err(ClientError::BadItems);
        }
        let msg = count(self.target_system, self.target_component, mission_type, n);
        self.start(now, mission_type, Op::Upload { items }, msg);
        Ok(())
    }

    /// Starts clearing `mission_type` (MISSION_CLEAR_ALL; MAV_MISSION_TYPE_ALL: every type).
    pub fn clear(
        &mut self,
        mission_type: MavMissionType,
        now: Duration,
    ) -> Result<(), ClientError> {
        if self.busy() {
            return Err(ClientError::Busy);
        }
        let msg = MavMessage::MISSION_CLEAR_ALL(MISSION_CLEAR_ALL_DATA {
            target_system: self.target_system,
            target_component: self.target_component,
            mission_type,
        });
        self.start(now, mission_type, Op::Clear, msg);
        Ok(())
    }

    fn send(&mut self, now: Duration, msg: MavMessage) {
        if let Some(t) = &mut self.transfer {
            t.last = msg.clone();
            t.sent_at = now;
            t.retries = 0;
        }
        self.out.push(msg);
    }

    fn finish(&mut self, event: ClientEvent) {
        self.transfer = None;
        self.events.push(event);
    }

    fn fail(&mut self, error: ClientError) {
        if let Some(t) = self.transfer.take() {
            self.events.push(ClientEvent::Failed {
                mission_type: t.mission_type,
                error,
            });
        }
    }

    /// A message from the boat (feed every message it sends; others are ignored).
    pub fn feed(&mut self, msg: &MavMessage, now: Duration) {
        let Some(t) = &mut self.transfer else {
            return;
        };
        let (ts, tc) = (self.target_system, self.target_component);
        let mission_type = t.mission_type;
        match (&mut t.op, msg) {
            (Op::Download { count: c, items }, MavMessage::MISSION_COUNT(m))
                if m.mission_type == mission_type && c.is_none() =>
            {
                *c = Some(m.count);
                items.reserve(usize::from(m.count));
                if m.count == 0 {
                    self.out.push(ack(
                        ts,
                        tc,
                        mission_type,
                        MavMissionResult::MAV_MISSION_ACCEPTED,
                    ));
                    return self.finish(ClientEvent::Downloaded {
                        mission_type,
                        items: Vec::new(),
                    });
                }
                self.send(now, request(ts, tc, mission_type, 0));
            }
            (
                Op::Download {
                    count: Some(n),
                    items,
                },
                MavMessage::MISSION_ITEM_INT(m),
            ) if m.mission_type == mission_type && usize::from(m.seq) == items.len() => {
                let n = *n;
                items.push(Item::from(m));
                let got = items.len() as u16;
                if got < n {
                    return self.send(now, request(ts, tc, mission_type, got));
                }
                let items = std::mem::take(items);
                self.out.push(ack(
                    ts,
                    tc,
                    mission_type,
                    MavMissionResult::MAV_MISSION_ACCEPTED,
                ));
                self.finish(ClientEvent::Downloaded {
                    mission_type,
                    items,
                });
            }
            (Op::Upload { items }, MavMessage::MISSION_REQUEST_INT(m))
                if m.mission_type == mission_type =>
            {
                if let Some(item) = items.get(usize::from(m.seq)) {
                    let msg = item_to(ts, tc, item);
                    self.send(now, msg);
                }
            }
            #[allow(deprecated)]
            (Op::Upload { items }, MavMessage::MISSION_REQUEST(m))
                if m.mission_type == mission_type =>
            {
                if let Some(item) = items.get(usize::from(m.seq)) {
                    let msg = item_to(ts, tc, item);
                    self.send(now, msg);
                }
            }
            (op, MavMessage::MISSION_ACK(a)) if a.mission_type == mission_type => {
                let result = a.mavtype;
                let uploading = matches!(op, Op::Upload { .. });
                match result {
                    MavMissionResult::MAV_MISSION_ACCEPTED if uploading => {
                        self.finish(ClientEvent::Uploaded { mission_type })
                    }
                    MavMissionResult::MAV_MISSION_ACCEPTED if *op == Op::Clear => {
                        self.finish(ClientEvent::Cleared { mission_type })
                    }
                    // Not an answer to a download.
                    MavMissionResult::MAV_MISSION_ACCEPTED => {}
                    MavMissionResult::MAV_MISSION_INVALID_SEQUENCE if uploading => {}
                    refused => self.fail(ClientError::Refused(refused)),
                }
            }
            _ => {}
        }
    }

    /// The timeouts: the last message sent again after [`ITEM_TIMEOUT`] without an answer, up
    /// to [`RETRIES`] times, then the transfer fails.
    pub fn poll(&mut self, now: Duration) {
        let Some(t) = &mut self.transfer else {
            return;
        };
        if now.saturating_sub(t.sent_at) < ITEM_TIMEOUT {
            return;
        }
        if t.retries >= RETRIES {
            let waiting = match &t.op {
                Op::Download { count: None, .. } => "MISSION_COUNT",
                Op::Download { .. } => "MISSION_ITEM_INT",
                Op::Upload { .. } => "MISSION_REQUEST_INT or MISSION_ACK",
                Op::Clear => "MISSION_ACK",
            };
            return self.fail(ClientError::TimedOut(waiting));
        }
        t.retries += 1;
        t.sent_at = now;
        self.out.push(t.last.clone());
    }
}

/// A transfer's outcome as a person reads it ("mission upload accepted", ...).
pub fn describe(event: &ClientEvent) -> String {
    match event {
        ClientEvent::Downloaded {
            mission_type,
            items,
        } => format!(
            "{} downloaded: {} items",
            type_name(*mission_type),
            items.len()
        ),
        ClientEvent::Uploaded { mission_type } => {
            format!("{} upload accepted", type_name(*mission_type))
        }
        ClientEvent::Cleared { mission_type } => format!("{} cleared", type_name(*mission_type)),
        ClientEvent::Failed {
            mission_type,
            error,
        } => format!("{} transfer failed: {error}", type_name(*mission_type)),
    }
}

#[cfg(test)]
mod tests;
