//! The mission protocol through the sans-IO link, in bytes: a ground station's
//! [`MissionClient`] against the boat's [`LinkCore`] and a scripted owner. Answers go to the
//! route that asked; the owner sees only whole uploads and decides them.

use link::core::{Downlink, LinkConfig, LinkCore, Now};
use link::dialect::Message;
use link::dialect::generated::{
    MISSION_REQUEST_LIST_DATA, MavMessage, MavMissionResult, MavMissionType,
};
use link::frame::{Header, encode_v2};
use link::mission::Item;
use link::mission::items::{NAV_WAYPOINT, POSITION_FRAME};
use link::mission::protocol::client::{ClientError, ClientEvent, MissionClient};
use link::testkit::{at, udp};
use link::{Dest, FrameParser, Route, Uplink};

const MISSION: MavMissionType = MavMissionType::MAV_MISSION_TYPE_MISSION;
const FENCE: MavMissionType = MavMissionType::MAV_MISSION_TYPE_FENCE;
const RALLY: MavMissionType = MavMissionType::MAV_MISSION_TYPE_RALLY;

fn header(sysid: u8) -> Header {
    Header {
        seq: 0,
        sysid,
        compid: 190,
    }
}

fn item(t: MavMissionType, seq: u16) -> Item {
    Item {
        seq,
        frame: POSITION_FRAME,
        params: [0.0, 2.5, 0.0, 0.0],
        x: 501_234_567 + i32::from(seq) * 100,
        y: -11_234_567,
        ..Item::new(t, NAV_WAYPOINT)
    }
}

fn items(t: MavMissionType, n: u16) -> Vec<Item> {
    (0..n).map(|s| item(t, s)).collect()
}

/// A ground station on its own UDP route.
struct Station {
    route: Route,
    sysid: u8,
    client: MissionClient,
    heard: Vec<MavMessage>,
}

impl Station {
    fn new(port: u16, sysid: u8) -> Self {
        Self {
            route: udp(port),
            sysid,
            client: MissionClient::new(1, 1),
            heard: Vec::new(),
        }
    }

    /// Starts an upload of `items` at `ms`, which the client must accept.
    fn upload(&mut self, t: MavMissionType, items: Vec<Item>, ms: u64) {
        self.client
            .upload(t, items, at(ms).mono)
            .expect("the client starts the upload");
    }

    fn send(&self, core: &mut LinkCore, now: Now, m: &Message) {
        let bytes = encode_v2(header(self.sysid), m.id(), &m.encode(), None).expect("known");
        core.receive_from(now, self.route, &mut FrameParser::new(), &bytes, true);
    }
}

/// The boat's link, its stations, and the owner's verdicts so far.
struct Boat {
    core: LinkCore,
    now: u64,
    uploads: Vec<(MavMissionType, Vec<Item>)>,
}

impl Boat {
    fn new(stations: &mut [Station]) -> Self {
        let mut boat = Self {
            core: LinkCore::new(LinkConfig::default(), None),
            now: 0,
            uploads: Vec::new(),
        };
        // Each station earns its place with a heartbeat.
        for s in stations.iter() {
            s.send(&mut boat.core, at(0), &link::connection::gcs_heartbeat());
        }
        boat.core.take_uplink();
        boat
    }

    /// The owner says `n` waypoints of `t` are in force.
    fn in_force(&mut self, t: MavMissionType, n: u16) {
        let d = Downlink::MissionInForce {
            mission_type: t,
            items: items(t, n),
        };
        self.core.downlink(at(self.now), d);
    }

    /// Runs `ms` in 20 ms steps; the owner answers every decision with `verdict`.
    fn run(
        &mut self,
        stations: &mut [Station],
        ms: u64,
        verdict: impl Fn(&[Item]) -> (MavMissionResult, Option<String>),
    ) -> Vec<(usize, ClientEvent)> {
        let mut events = Vec::new();
        let end = self.now + ms;
        while self.now < end {
            let now = at(self.now);
            for s in stations.iter_mut() {
                s.client.poll(now.mono);
                for m in s.client.take_outgoing() {
                    s.send(&mut self.core, now, &m.into());
                }
            }
            for u in self.core.take_uplink() {
                let (decision, answer) = match u {
                    Uplink::MissionUpload {
                        decision,
                        mission_type,
                        items,
                    } => {
                        let a = verdict(&items);
                        self.uploads.push((mission_type, items));
                        (decision, a)
                    }
                    Uplink::MissionClear { decision, .. } => (decision, verdict(&[])),
                    _ => continue,
                };
                self.core.downlink(
                    now,
                    Downlink::MissionAnswer {
                        decision,
                        result: answer.0,
                        text: answer.1,
                    },
                );
            }
            self.core.poll(now);
            for (dest, bytes) in self.core.take_routed() {
                for f in FrameParser::new().parse_all(&bytes) {
                    let Ok(Message::Common(m)) = f.expect("whole").message() else {
                        continue;
                    };
                    for s in stations.iter_mut() {
                        if dest == Dest::All || dest == Dest::To(s.route) {
                            s.client.feed(&m, now.mono);
                            s.heard.push((*m).clone());
                        }
                    }
                }
            }
            for (i, s) in stations.iter_mut().enumerate() {
                events.extend(s.client.take_events().into_iter().map(|e| (i, e)));
            }
            self.now += 20;
        }
        events
    }
}

/// A MISSION_REQUEST_LIST of `t` to the boat.
fn list(t: MavMissionType) -> MavMessage {
    MavMessage::MISSION_REQUEST_LIST(MISSION_REQUEST_LIST_DATA {
        target_system: 1,
        target_component: 1,
        mission_type: t,
    })
}

fn accept(_: &[Item]) -> (MavMissionResult, Option<String>) {
    (MavMissionResult::MAV_MISSION_ACCEPTED, None)
}

#[test]
fn every_mission_type_is_listed_not_met_with_silence() {
    // The fault: MISSION_REQUEST_LIST, of any type, got no answer at all.
    let mut st = [Station::new(14550, 255)];
    let mut boat = Boat::new(&mut st);
    boat.in_force(MISSION, 2);
    for t in [MISSION, FENCE, RALLY] {
        let list = list(t);
        st[0].send(&mut boat.core, at(0), &list.into());
        boat.run(&mut st, 20, accept);
        let counts: Vec<_> = st[0]
            .heard
            .drain(..)
            .filter_map(|m| match m {
                MavMessage::MISSION_COUNT(c) => Some((c.mission_type, c.count)),
                _ => None,
            })
            .collect();
        let n = if t == MISSION { 2 } else { 0 };
        assert_eq!(counts, vec![(t, n)], "{t:?}");
    }
}

#[test]
fn an_upload_is_sailed_only_when_whole_and_accepted_then_downloads_identical() {
    let mut st = [Station::new(14550, 255)];
    let mut boat = Boat::new(&mut st);
    let sent = items(MISSION, 7);
    st[0].upload(MISSION, sent.clone(), 0);
    let ev = boat.run(&mut st, 1000, accept);
    assert_eq!(
        ev,
        vec![(
            0,
            ClientEvent::Uploaded {
                mission_type: MISSION
            }
        )]
    );
    assert_eq!(boat.uploads.len(), 1, "one whole upload for the owner");
    st[0].client.download(MISSION, at(boat.now).mono).unwrap();
    match boat.run(&mut st, 1000, accept).as_slice() {
        [(0, ClientEvent::Downloaded { items, .. })] => {
            assert_eq!(items, &sent);
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn a_refused_upload_gets_the_owners_code_and_text_at_the_asker_alone() {
    let mut st = [Station::new(14550, 255), Station::new(14551, 254)];
    let mut boat = Boat::new(&mut st);
    boat.in_force(MISSION, 2);
    st[0].upload(MISSION, items(MISSION, 3), 0);
    let ev = boat.run(&mut st, 1000, |_| {
        (
            MavMissionResult::MAV_MISSION_INVALID_PARAM2,
            Some("mission item 1: acceptance radius 0 m: must be above 0".into()),
        )
    });
    assert_eq!(
        ev,
        vec![(
            0,
            ClientEvent::Failed {
                mission_type: MISSION,
                error: ClientError::Refused(MavMissionResult::MAV_MISSION_INVALID_PARAM2),
            }
        )]
    );
    let texts = |s: &Station| {
        s.heard
            .iter()
            .filter_map(|m| match m {
                MavMessage::STATUSTEXT(t) => Some(t.text.to_str().unwrap_or_default().to_owned()),
                _ => None,
            })
            .collect::<Vec<_>>()
    };
    assert!(
        texts(&st[0]).concat().contains("mission item 1"),
        "{:?}",
        texts(&st[0])
    );
    assert!(
        texts(&st[1]).is_empty(),
        "the other station hears no answer"
    );
    assert!(
        !st[1].heard.iter().any(|m| matches!(
            m,
            MavMessage::MISSION_ACK(_) | MavMessage::MISSION_REQUEST_INT(_)
        )),
        "nor any of the transfer"
    );
    // The mission in force is still the old one.
    st[1].client.download(MISSION, at(boat.now).mono).unwrap();
    match boat.run(&mut st, 1000, accept).as_slice() {
        [(1, ClientEvent::Downloaded { items, .. })] => assert_eq!(items.len(), 2),
        other => panic!("{other:?}"),
    }
}

#[test]
fn a_second_station_is_denied_while_the_first_uploads() {
    let mut st = [Station::new(14550, 255), Station::new(14551, 254)];
    let mut boat = Boat::new(&mut st);
    st[0].upload(FENCE, items(FENCE, 20), 0);
    boat.run(&mut st, 40, accept);
    st[1].upload(FENCE, items(FENCE, 1), boat.now);
    let ev = boat.run(&mut st, 1500, accept);
    assert!(
        ev.contains(&(
            1,
            ClientEvent::Failed {
                mission_type: FENCE,
                error: ClientError::Refused(MavMissionResult::MAV_MISSION_DENIED),
            }
        )),
        "{ev:?}"
    );
    assert!(ev.contains(&(
        0,
        ClientEvent::Uploaded {
            mission_type: FENCE
        }
    )));
    assert_eq!(boat.uploads.len(), 1);
    assert_eq!(boat.uploads[0].1.len(), 20);
}

#[test]
fn a_station_gone_silent_mid_upload_is_cancelled_and_the_owner_never_asked() {
    let mut st = [Station::new(14550, 255)];
    let mut boat = Boat::new(&mut st);
    st[0].upload(MISSION, items(MISSION, 5), 0);
    boat.run(&mut st, 40, accept);
    // The station stops answering (an idle client hears but sends nothing).
    st[0].client = MissionClient::new(1, 1);
    st[0].heard.clear();
    boat.run(&mut st, 12_000, accept);
    let requests = st[0]
        .heard
        .iter()
        .filter(|m| matches!(m, MavMessage::MISSION_REQUEST_INT(_)))
        .count();
    assert_eq!(
        requests,
        link::mission::protocol::RETRIES as usize,
        "re-requested"
    );
    let acks: Vec<_> = st[0]
        .heard
        .iter()
        .filter_map(|m| match m {
            MavMessage::MISSION_ACK(a) => Some(a.mavtype),
            _ => None,
        })
        .collect();
    assert_eq!(
        acks,
        vec![MavMissionResult::MAV_MISSION_OPERATION_CANCELLED]
    );
    assert!(
        boat.uploads.is_empty(),
        "a partial upload is never handed over"
    );
    // The boat is free again.
    st[0].client.download(MISSION, at(boat.now).mono).unwrap();
    match boat.run(&mut st, 1000, accept).as_slice() {
        [(0, ClientEvent::Downloaded { items, .. })] => assert!(items.is_empty()),
        other => panic!("{other:?}"),
    }
}

#[test]
fn item_reached_goes_to_everyone() {
    let mut st = [Station::new(14550, 255), Station::new(14551, 254)];
    let mut boat = Boat::new(&mut st);
    boat.core
        .downlink(at(0), Downlink::MissionItemReached { seq: 3 });
    boat.run(&mut st, 20, accept);
    for s in &st {
        assert!(
            s.heard
                .iter()
                .any(|m| matches!(m, MavMessage::MISSION_ITEM_REACHED(r) if r.seq == 3))
        );
    }
}

#[test]
fn a_download_is_paid_from_the_askers_budget() {
    let mut st = [Station::new(14550, 255)];
    let mut boat = Boat::new(&mut st);
    boat.in_force(MISSION, 3);
    let before = boat.core.stats().requests_limited;
    let list = Message::from(MavMessage::MISSION_REQUEST_LIST(
        MISSION_REQUEST_LIST_DATA {
            target_system: 1,
            target_component: 1,
            mission_type: MISSION,
        },
    ));
    // 100 frames at once: the 101st list request within the same instant is over budget.
    for _ in 0..101 {
        st[0].send(&mut boat.core, at(0), &list);
    }
    assert_eq!(boat.core.stats().requests_limited, before + 1);
}
