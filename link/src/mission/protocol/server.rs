//! The boat's end of the mission protocol, sans-IO: [`MissionServer::handle`] takes a mission
//! message from a [`Partner`], [`MissionServer::poll`] runs the timeouts, and
//! [`MissionServer::take_output`] gives the messages to send (each to one partner) and the
//! [`ServerEvent`]s the owner must decide. The owner's verdict comes back by
//! [`MissionServer::answer`]; what it sails, by [`MissionServer::set_in_force`].
//!
//! Rules (as ArduPilot's `MissionItemProtocol`, with its timeouts made the protocol's):
//! - downloads are served from the items in force, statelessly: MISSION_REQUEST_LIST ->
//!   MISSION_COUNT; MISSION_REQUEST_INT -> MISSION_ITEM_INT; the older MISSION_REQUEST ->
//!   MISSION_ITEM; an item beyond the count -> MISSION_ACK INVALID_SEQUENCE; while an upload
//!   of the type is under way -> DENIED;
//! - an upload (MISSION_COUNT) requests items 0..count in order, each re-requested after
//!   [`ITEM_TIMEOUT`] without it; after [`RETRIES`] re-requests the upload is cancelled
//!   (MISSION_ACK OPERATION_CANCELLED) and nothing of it is kept. An item out of order is
//!   answered INVALID_SEQUENCE and the upload goes on (the expected item is requested again);
//!   a duplicate of the previous item makes the request go again at once. More than
//!   [`MAX_ITEMS_PER_TYPE`] items: NO_SPACE. An item or a count from another partner while an
//!   upload runs: DENIED (the partner that started it may restart it with a new count);
//! - a complete upload (count 0 included) and a MISSION_CLEAR_ALL are the owner's to decide
//!   ([`ServerEvent`]); its [`answer`](MissionServer::answer) is the MISSION_ACK, and on
//!   acceptance the uploaded items are in force (downloads return them as uploaded). An owner
//!   silent for [`DECISION_TIMEOUT`] is taken for a refusal (MISSION_ACK ERROR);
//! - the last item of a finished upload sent again (its acknowledgement was lost) is answered
//!   by the same acknowledgement again.

use std::time::Duration;

use super::{ITEM_TIMEOUT, Item, MISSION_TYPES, RETRIES, ack, count, item_from_float, item_to};
use super::{item_to_float, request, type_index};
use crate::dialect::generated::{MavMessage, MavMissionResult, MavMissionType};

/// Most items of one mission type an upload may carry: the contract's four lists of a mission
/// (waypoints, tasks, zone corners, obstacles), each of at most `contract::mission::MAX_ITEMS`.
pub const MAX_ITEMS_PER_TYPE: u16 = (4 * contract::mission::MAX_ITEMS) as u16;

/// How long the owner may take to decide an upload or a clear before the partner is told
/// MISSION_ACK ERROR.
pub const DECISION_TIMEOUT: Duration = Duration::from_secs(10);

/// Who a mission message came from, and where its answers go.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct Partner<R> {
    /// Where answers go (a route of the link).
    pub route: R,
    /// Its system id.
    pub sysid: u8,
    /// Its component id.
    pub compid: u8,
}

impl<R: Copy> Partner<R> {
    fn same(&self, other: &Self) -> bool {
        (self.sysid, self.compid) == (other.sysid, other.compid)
    }
}

/// Names one decision asked of the owner, to answer it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct Decision(pub u32);

/// What the owner must decide.
#[derive(Debug, Clone, PartialEq)]
pub enum ServerEvent {
    /// A complete upload of `mission_type` (items 0..n in order; none: the type emptied).
    Uploaded {
        /// Answer with this.
        decision: Decision,
        /// The mission type.
        mission_type: MavMissionType,
        /// The items, in order.
        items: Vec<Item>,
    },
    /// A MISSION_CLEAR_ALL of `mission_type` (MAV_MISSION_TYPE_ALL: every type).
    ClearRequested {
        /// Answer with this.
        decision: Decision,
        /// The mission type.
        mission_type: MavMissionType,
    },
}

/// One output of the server.
#[derive(Debug, Clone, PartialEq)]
pub enum Output<R> {
    /// A message for one partner.
    Send {
        /// To whom.
        to: Partner<R>,
        /// The message.
        msg: Box<MavMessage>,
    },
    /// A decision for the owner.
    Event(ServerEvent),
}

#[derive(Debug, Clone, PartialEq)]
enum Phase {
    Receiving,
    Deciding(Decision),
}

#[derive(Debug, Clone, PartialEq)]
struct Upload<R> {
    partner: Partner<R>,
    count: u16,
    items: Vec<Item>,
    phase: Phase,
    last_sent: Duration,
    retries: u32,
}

#[derive(Debug, Clone, PartialEq)]
struct Finished<R> {
    partner: Partner<R>,
    count: u16,
    result: MavMissionResult,
}

#[derive(Debug, Clone, PartialEq, Default)]
struct TypeState<R> {
    items: Vec<Item>,
    upload: Option<Upload<R>>,
    finished: Option<Finished<R>>,
}

#[derive(Debug, Clone, PartialEq)]
struct Pending<R> {
    decision: Decision,
    partner: Partner<R>,
    mission_type: MavMissionType,
    asked: Duration,
}

/// The boat's end of the mission protocol, for the mission, the fence and the rally points.
#[derive(Debug, Clone)]
pub struct MissionServer<R> {
    types: [TypeState<R>; 3],
    pending: Vec<Pending<R>>,
    decisions: u32,
    out: Vec<Output<R>>,
}

impl<R: Copy + PartialEq> Default for MissionServer<R> {
    fn default() -> Self {
        Self::new()
    }
}

impl<R: Copy + PartialEq> MissionServer<R> {
    /// A server with nothing in force (every type empty).
    pub fn new() -> Self {
        let empty = || TypeState {
            items: Vec::new(),
            upload: None,
            finished: None,
        };
        Self {
            types: [empty(), empty(), empty()],
            pending: Vec::new(),
            decisions: 0,
            out: Vec::new(),
        }
    }

    /// The items of `mission_type` in force (what a download returns).
    pub fn in_force(&self, mission_type: MavMissionType) -> &[Item] {
        type_index(mission_type).map_or(&[], |i| &self.types[i].items)
    }

    /// Whether an upload of `mission_type` is under way (received or being decided).
    pub fn uploading(&self, mission_type: MavMissionType) -> bool {
        type_index(mission_type).is_some_and(|i| self.types[i].upload.is_some())
    }

    /// The owner says what is in force for `mission_type` (at start, from what it persisted;
    /// after a change of its own). Each item's seq and type are set from its place.
    pub fn set_in_force(&mut self, mission_type: MavMissionType, items: Vec<Item>) {
        if let Some(i) = type_index(mission_type) {
            self.types[i].items = items
                .into_iter()
                .enumerate()
                .map(|(seq, item)| Item {
                    seq: seq as u16,
                    mission_type,
                    ..item
                })
                .collect();
        }
    }

    /// Messages to send and decisions for the owner (drained).
    pub fn take_output(&mut self) -> Vec<Output<R>> {
        std::mem::take(&mut self.out)
    }

    fn send(&mut self, to: Partner<R>, msg: MavMessage) {
        self.out.push(Output::Send {
            to,
            msg: Box::new(msg),
        });
    }

    fn send_ack(&mut self, to: Partner<R>, t: MavMissionType, result: MavMissionResult) {
        self.send(to, ack(to.sysid, to.compid, t, result));
    }

    fn decide(&mut self, now: Duration, partner: Partner<R>, t: MavMissionType) -> Decision {
        self.decisions = self.decisions.wrapping_add(1);
        let decision = Decision(self.decisions);
        self.pending.push(Pending {
            decision,
            partner,
            mission_type: t,
            asked: now,
        });
        decision
    }

    /// Handles a message from `from`; false when it is no mission message this server takes
    /// (the caller checks that it is addressed to us).
    pub fn handle(&mut self, now: Duration, from: Partner<R>, msg: &MavMessage) -> bool {
        #[allow(deprecated)]
        match msg {
            MavMessage::MISSION_REQUEST_LIST(m) => self.request_list(from, m.mission_type),
            MavMessage::MISSION_REQUEST_INT(m) => {
                self.request_item(from, m.mission_type, m.seq, true)
            }
            MavMessage::MISSION_REQUEST(m) => self.request_item(from, m.mission_type, m.seq, false),
            MavMessage::MISSION_COUNT(m) => self.count(now, from, m.mission_type, m.count),
            MavMessage::MISSION_ITEM_INT(m) => self.item(now, from, Item::from(m)),
            MavMessage::MISSION_ITEM(m) => self.item(now, from, item_from_float(m)),
            MavMessage::MISSION_CLEAR_ALL(m) => self.clear(now, from, m.mission_type),
            // The end of a download: nothing is held for it.
            MavMessage::MISSION_ACK(_) => {}
            _ => return false,
        }
        true
    }

    fn request_list(&mut self, from: Partner<R>, t: MavMissionType) {
        let Some(i) = type_index(t) else {
            return self.send_ack(from, t, MavMissionResult::MAV_MISSION_UNSUPPORTED);
        };
        if self.types[i].upload.is_some() {
            return self.send_ack(from, t, MavMissionResult::MAV_MISSION_DENIED);
        }
        let n = self.types[i].items.len() as u16;
        self.send(from, count(from.sysid, from.compid, t, n));
    }

    #[allow(deprecated)]
    fn request_item(&mut self, from: Partner<R>, t: MavMissionType, seq: u16, int: bool) {
        let Some(i) = type_index(t) else {
            return self.send_ack(from, t, MavMissionResult::MAV_MISSION_UNSUPPORTED);
        };
        if self.types[i].upload.is_some() {
            return self.send_ack(from, t, MavMissionResult::MAV_MISSION_DENIED);
        }
        let Some(item) = self.types[i].items.get(usize::from(seq)) else {
            return self.send_ack(from, t, MavMissionResult::MAV_MISSION_INVALID_SEQUENCE);
        };
        let msg = if int {
            item_to(from.sysid, from.compid, item)
        } else {
            MavMessage::MISSION_ITEM(item_to_float(from.sysid, from.compid, item))
        };
        self.send(from, msg);
    }

    fn count(&mut self, now: Duration, from: Partner<R>, t: MavMissionType, n: u16) {
        let Some(i) = type_index(t) else {
            return self.send_ack(from, t, MavMissionResult::MAV_MISSION_UNSUPPORTED);
        };
        if let Some(u) = &self.types[i].upload {
            // Another partner's upload, or one already being decided, is not interrupted.
            if !u.partner.same(&from) || u.phase != Phase::Receiving {
                return self.send_ack(from, t, MavMissionResult::MAV_MISSION_DENIED);
            }
        }
        self.types[i].upload = None;
        if n > MAX_ITEMS_PER_TYPE {
            return self.send_ack(from, t, MavMissionResult::MAV_MISSION_NO_SPACE);
        }
        self.types[i].finished = None;
        if n == 0 {
            return self.complete(now, i, from, t, 0, Vec::new());
        }
        self.types[i].upload = Some(Upload {
            partner: from,
            count: n,
            items: Vec::with_capacity(usize::from(n)),
            phase: Phase::Receiving,
            last_sent: now,
            retries: 0,
        });
        self.send(from, request(from.sysid, from.compid, t, 0));
    }

    fn complete(
        &mut self,
        now: Duration,
        i: usize,
        from: Partner<R>,
        t: MavMissionType,
        n: u16,
        items: Vec<Item>,
    ) {
        let decision = self.decide(now, from, t);
        self.types[i].upload = Some(Upload {
            partner: from,
            count: n,
            items: items.clone(),
            phase: Phase::Deciding(decision),
            last_sent: now,
            retries: 0,
        });
        self.out.push(Output::Event(ServerEvent::Uploaded {
            decision,
            mission_type: t,
            items,
        }));
    }

    fn item(&mut self, now: Duration, from: Partner<R>, item: Item) {
        let t = item.mission_type;
        let Some(i) = type_index(t) else {
            return self.send_ack(from, t, MavMissionResult::MAV_MISSION_UNSUPPORTED);
        };
        let Some(u) = &mut self.types[i].upload else {
            // The last item again after the upload ended: its acknowledgement was lost.
            if let Some(f) = &self.types[i].finished
                && f.partner.same(&from)
                && item.seq.checked_add(1) == Some(f.count)
            {
                let result = f.result;
                return self.send_ack(from, t, result);
            }
            return self.send_ack(from, t, MavMissionResult::MAV_MISSION_ERROR);
        };
        if !u.partner.same(&from) {
            return self.send_ack(from, t, MavMissionResult::MAV_MISSION_DENIED);
        }
        if u.phase != Phase::Receiving {
            return; // the last item again while the owner decides: the answer is coming
        }
        let next = u.items.len() as u16;
        if item.seq != next {
            if item.seq.checked_add(1) == Some(next) {
                // The previous item again: our request for the next one was lost.
                u.last_sent = now;
                return self.send(from, request(from.sysid, from.compid, t, next));
            }
            return self.send_ack(from, t, MavMissionResult::MAV_MISSION_INVALID_SEQUENCE);
        }
        u.items.push(item);
        u.last_sent = now;
        u.retries = 0;
        let next = next + 1;
        if next < u.count {
            return self.send(from, request(from.sysid, from.compid, t, next));
        }
        let (n, items) = (u.count, std::mem::take(&mut u.items));
        self.complete(now, i, from, t, n, items);
    }

    fn clear(&mut self, now: Duration, from: Partner<R>, t: MavMissionType) {
        let busy = match type_index(t) {
            Some(i) => self.types[i].upload.is_some(),
            None => self.types.iter().any(|s| s.upload.is_some()),
        };
        if busy {
            return self.send_ack(from, t, MavMissionResult::MAV_MISSION_DENIED);
        }
        let decision = self.decide(now, from, t);
        self.out.push(Output::Event(ServerEvent::ClearRequested {
            decision,
            mission_type: t,
        }));
    }

    /// The partner who asked for `decision`, while it is pending.
    pub fn partner_of(&self, decision: Decision) -> Option<Partner<R>> {
        self.pending
            .iter()
            .find(|p| p.decision == decision)
            .map(|p| p.partner)
    }

    /// The owner's verdict on `decision`: the MISSION_ACK `result` to the partner who asked;
    /// on acceptance the uploaded items are in force (a clear empties the type). Returns the
    /// partner answered (None when the decision is not pending: answered, or timed out).
    pub fn answer(&mut self, decision: Decision, result: MavMissionResult) -> Option<Partner<R>> {
        let at = self.pending.iter().position(|p| p.decision == decision)?;
        let p = self.pending.remove(at);
        let accepted = result == MavMissionResult::MAV_MISSION_ACCEPTED;
        match type_index(p.mission_type) {
            Some(i) => {
                let state = &mut self.types[i];
                match state.upload.take() {
                    Some(u) if u.phase == Phase::Deciding(decision) => {
                        if accepted {
                            state.items = u.items;
                        }
                        state.finished = Some(Finished {
                            partner: p.partner,
                            count: u.count,
                            result,
                        });
                    }
                    // A clear of this type: no upload was under way.
                    other => {
                        state.upload = other;
                        if accepted {
                            state.items.clear();
                        }
                    }
                }
            }
            None if accepted => self.types.iter_mut().for_each(|s| s.items.clear()),
            None => {}
        }
        self.send_ack(p.partner, p.mission_type, result);
        Some(p.partner)
    }

    /// The timeouts: an item not received within [`ITEM_TIMEOUT`] is requested again, up to
    /// [`RETRIES`] times, then the upload is cancelled; a decision not made within
    /// [`DECISION_TIMEOUT`] is answered ERROR.
    pub fn poll(&mut self, now: Duration) {
        for (i, t) in MISSION_TYPES.into_iter().enumerate() {
            let Some(u) = &mut self.types[i].upload else {
                continue;
            };
            if u.phase != Phase::Receiving || now.saturating_sub(u.last_sent) < ITEM_TIMEOUT {
                continue;
            }
            let partner = u.partner;
            if u.retries >= RETRIES {
                self.types[i].upload = None;
                self.send_ack(
                    partner,
                    t,
                    MavMissionResult::MAV_MISSION_OPERATION_CANCELLED,
                );
                continue;
            }
            u.retries += 1;
            u.last_sent = now;
            let next = u.items.len() as u16;
            self.send(partner, request(partner.sysid, partner.compid, t, next));
        }
        let late: Vec<Decision> = self
            .pending
            .iter()
            .filter(|p| now.saturating_sub(p.asked) >= DECISION_TIMEOUT)
            .map(|p| p.decision)
            .collect();
        for d in late {
            self.answer(d, MavMissionResult::MAV_MISSION_ERROR);
        }
    }
}

#[cfg(test)]
mod tests;
