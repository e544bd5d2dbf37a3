//! The link's mission protocol: mission messages to the [`MissionServer`], its answers to the
//! route that asked, its decisions to the owner, the owner's verdicts and items in force back.
//! Driven in bytes by `link/tests/mission.rs`.
//!
//! [`MissionServer`]: crate::mission::protocol::server::MissionServer

use crate::core::{Downlink, LinkCore, Now, for_us};
use crate::dialect::Message;
use crate::dialect::generated::{MISSION_ITEM_REACHED_DATA, MavMessage, MavMissionResult};
use crate::frame::Header;
use crate::mission::protocol::server::{Output, Partner, ServerEvent};
use crate::mission::protocol::target_of;
use crate::peers::{Dest, Route};
use crate::telemetry::Severity;
use crate::uplink::Uplink;

impl LinkCore {
    /// A mission message from `route` (already admitted): handled, and true; false when `m` is
    /// no mission message. One addressed to another system is dropped.
    pub(super) fn mission_message(
        &mut self,
        now: Now,
        route: Route,
        h: Header,
        m: &MavMessage,
    ) -> bool {
        let Some(target) = target_of(m) else {
            return false;
        };
        if for_us(target, self.system_id) {
            let from = Partner {
                route,
                sysid: h.sysid,
                compid: h.compid,
            };
            self.mission.handle(now.mono, from, m);
            self.flush_mission(now);
        }
        true
    }

    /// The server's messages sent, each to its partner's route; its decisions to the owner.
    fn flush_mission(&mut self, now: Now) {
        for o in self.mission.take_output() {
            match o {
                Output::Send { to, msg } => {
                    self.send_to(now, Dest::To(to.route), &Message::from(*msg));
                }
                Output::Event(ServerEvent::Uploaded {
                    decision,
                    mission_type,
                    items,
                }) => self.uplink.push(Uplink::MissionUpload {
                    decision,
                    mission_type,
                    items,
                }),
                Output::Event(ServerEvent::ClearRequested {
                    decision,
                    mission_type,
                }) => self.uplink.push(Uplink::MissionClear {
                    decision,
                    mission_type,
                }),
            }
        }
    }

    /// The owner's mission items: verdicts, items in force, items reached.
    pub(super) fn mission_downlink(&mut self, now: Now, d: Downlink) {
        match d {
            Downlink::MissionAnswer {
                decision,
                result,
                text,
            } => {
                let Some(partner) = self.mission.partner_of(decision) else {
                    self.stats.answers_unrouted += 1;
                    return;
                };
                if let Some(text) = text {
                    let severity = if result == MavMissionResult::MAV_MISSION_ACCEPTED {
                        Severity::Info
                    } else {
                        Severity::Warning
                    };
                    self.status(now, Dest::To(partner.route), severity, &text);
                }
                self.mission.answer(decision, result);
                self.flush_mission(now);
            }
            Downlink::MissionInForce {
                mission_type,
                items,
            } => self.mission.set_in_force(mission_type, items),
            Downlink::MissionItemReached { seq } => {
                let m = MavMessage::MISSION_ITEM_REACHED(MISSION_ITEM_REACHED_DATA { seq });
                self.send(now, &m.into());
            }
            _ => {}
        }
    }

    /// The mission protocol's timeouts (items requested again, uploads cancelled).
    pub(super) fn mission_poll(&mut self, now: Now) {
        self.mission.poll(now.mono);
        self.flush_mission(now);
    }
}
