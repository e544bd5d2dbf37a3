use super::*;
use crate::dialect::Message;
use crate::mission::protocol::server::{MissionServer, Output, Partner, ServerEvent};
use crate::mission::protocol::tests::waypoint;

const MISSION: MavMissionType = MavMissionType::MAV_MISSION_TYPE_MISSION;
const FENCE: MavMissionType = MavMissionType::MAV_MISSION_TYPE_FENCE;

const GCS: Partner<()> = Partner {
    route: (),
    sysid: 255,
    compid: 190,
};

/// A client and a server joined by a link that drops the messages `drop` says to, each way,
/// and an owner that answers every decision with `verdict`.
struct Wire {
    client: MissionClient,
    server: MissionServer<()>,
    now: Duration,
    up: usize,
    down: usize,
    verdict: MavMissionResult,
}

impl Wire {
    fn new() -> Self {
        Self {
            client: MissionClient::new(1, 1),
            server: MissionServer::new(),
            now: Duration::ZERO,
            up: 0,
            down: 0,
            verdict: MavMissionResult::MAV_MISSION_ACCEPTED,
        }
    }

    /// Runs for `secs` in steps of 50 ms; `drop_up(n)` / `drop_down(n)` drop the nth message
    /// of each direction. Returns the client's events.
    fn run(
        &mut self,
        secs: f64,
        drop_up: impl Fn(usize) -> bool,
        drop_down: impl Fn(usize) -> bool,
    ) -> Vec<ClientEvent> {
        let mut events = Vec::new();
        let end = self.now + Duration::from_secs_f64(secs);
        while self.now < end {
            for m in self.client.take_outgoing() {
                self.up += 1;
                // Every message goes through the wire's own bytes, as on a link.
                let m = through_bytes(&m);
                if !drop_up(self.up) {
                    self.server.handle(self.now, GCS, &m);
                }
            }
            for o in self.server.take_output() {
                match o {
                    Output::Send { msg, .. } => {
                        self.down += 1;
                        if !drop_down(self.down) {
                            self.client.feed(&through_bytes(&msg), self.now);
                        }
                    }
                    Output::Event(ServerEvent::Uploaded { decision, .. })
                    | Output::Event(ServerEvent::ClearRequested { decision, .. }) => {
                        self.server.answer(decision, self.verdict);
                    }
                }
            }
            events.extend(self.client.take_events());
            self.now += Duration::from_millis(50);
            self.client.poll(self.now);
            self.server.poll(self.now);
        }
        events
    }
}

fn through_bytes(m: &MavMessage) -> MavMessage {
    let msg = Message::from(m.clone());
    match Message::decode(msg.id(), &msg.encode()) {
        Ok(Message::Common(m)) => *m,
        other => panic!("{other:?}"),
    }
}

fn items(t: MavMissionType, n: u16) -> Vec<Item> {
    (0..n).map(|seq| waypoint(t, seq)).collect()
}

#[test]
fn upload_then_download_reads_back_identical() {
    let mut w = Wire::new();
    let sent = items(MISSION, 5);
    w.client.upload(MISSION, sent.clone(), w.now).unwrap();
    let ev = w.run(1.0, |_| false, |_| false);
    assert_eq!(
        ev,
        vec![ClientEvent::Uploaded {
            mission_type: MISSION
        }]
    );
    assert_eq!(w.server.in_force(MISSION), &sent[..]);
    w.client.download(MISSION, w.now).unwrap();
    match w.run(1.0, |_| false, |_| false).as_slice() {
        [
            ClientEvent::Downloaded {
                mission_type,
                items,
            },
        ] => {
            assert_eq!(*mission_type, MISSION);
            assert_eq!(items, &sent[..]);
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn lost_messages_both_ways_are_sent_again_and_the_transfer_completes() {
    for lost in 1..12 {
        let mut w = Wire::new();
        let sent = items(FENCE, 4);
        w.client.upload(FENCE, sent.clone(), w.now).unwrap();
        let ev = w.run(8.0, |n| n == lost, |n| n == lost);
        assert_eq!(
            ev,
            vec![ClientEvent::Uploaded {
                mission_type: FENCE
            }],
            "message {lost} lost"
        );
        assert_eq!(w.server.in_force(FENCE), &sent[..]);
        w.client.download(FENCE, w.now).unwrap();
        let (up, down) = (w.up, w.down);
        let ev = w.run(8.0, |n| n == up + lost, |n| n == down + lost);
        match ev.as_slice() {
            [ClientEvent::Downloaded { items, .. }] => assert_eq!(items, &sent),
            other => panic!("message {lost} lost: {other:?}"),
        }
    }
}

#[test]
fn a_silent_boat_times_the_client_out_after_its_retries() {
    let mut w = Wire::new();
    w.client.download(MISSION, w.now).unwrap();
    let ev = w.run(1.5 * (RETRIES + 2) as f64, |_| true, |_| false);
    assert_eq!(
        ev,
        vec![ClientEvent::Failed {
            mission_type: MISSION,
            error: ClientError::TimedOut("MISSION_COUNT"),
        }]
    );
    assert_eq!(
        w.up,
        1 + RETRIES as usize,
        "sent once and retried {RETRIES} times"
    );
    assert!(!w.client.busy());
}

#[test]
fn a_client_gone_silent_mid_upload_is_cancelled_by_the_boat_and_nothing_applied() {
    let mut w = Wire::new();
    w.server.set_in_force(MISSION, items(MISSION, 2));
    w.client.upload(MISSION, items(MISSION, 6), w.now).unwrap();
    // Everything after the third message up is lost: the boat re-requests, then cancels.
    let ev = w.run(15.0, |n| n > 3, |_| false);
    assert_eq!(
        ev,
        vec![ClientEvent::Failed {
            mission_type: MISSION,
            error: ClientError::Refused(MavMissionResult::MAV_MISSION_OPERATION_CANCELLED),
        }]
    );
    assert_eq!(
        w.server.in_force(MISSION).len(),
        2,
        "the partial upload is not applied"
    );
    assert!(!w.server.uploading(MISSION));
}

#[test]
fn a_refused_upload_is_reported_with_the_boats_result() {
    let mut w = Wire::new();
    w.verdict = MavMissionResult::MAV_MISSION_INVALID_PARAM2;
    w.client.upload(MISSION, items(MISSION, 3), w.now).unwrap();
    assert_eq!(
        w.run(1.0, |_| false, |_| false),
        vec![ClientEvent::Failed {
            mission_type: MISSION,
            error: ClientError::Refused(MavMissionResult::MAV_MISSION_INVALID_PARAM2),
        }]
    );
    assert!(w.server.in_force(MISSION).is_empty());
}

#[test]
fn clear_and_an_empty_download() {
    let mut w = Wire::new();
    w.server.set_in_force(FENCE, items(FENCE, 3));
    w.client.clear(FENCE, w.now).unwrap();
    assert_eq!(
        w.run(1.0, |_| false, |_| false),
        vec![ClientEvent::Cleared {
            mission_type: FENCE
        }]
    );
    w.client.download(FENCE, w.now).unwrap();
    assert_eq!(
        w.run(1.0, |_| false, |_| false),
        vec![ClientEvent::Downloaded {
            mission_type: FENCE,
            items: Vec::new(),
        }]
    );
}

#[test]
fn one_transfer_at_a_time_and_items_must_be_numbered() {
    let mut c = MissionClient::new(1, 1);
    c.download(MISSION, Duration::ZERO).unwrap();
    assert_eq!(c.download(FENCE, Duration::ZERO), Err(ClientError::Busy));
    let mut c = MissionClient::new(1, 1);
    let mut bad = items(MISSION, 3);
    bad[1].seq = 5;
    assert_eq!(
        c.upload(MISSION, bad, Duration::ZERO),
        Err(ClientError::BadItems)
    );
    assert_eq!(
        c.upload(FENCE, items(MISSION, 1), Duration::ZERO),
        Err(ClientError::BadItems)
    );
    assert!(!c.busy());
}

#[test]
fn a_busy_boat_denies_a_second_ground_station() {
    let mut server = MissionServer::new();
    let mut first = MissionClient::new(1, 1);
    let mut second = MissionClient::new(1, 1);
    let other = Partner { sysid: 254, ..GCS };
    first
        .upload(MISSION, items(MISSION, 3), Duration::ZERO)
        .unwrap();
    for m in first.take_outgoing() {
        server.handle(Duration::ZERO, GCS, &m);
    }
    server.take_output();
    second
        .upload(MISSION, items(MISSION, 1), Duration::ZERO)
        .unwrap();
    for m in second.take_outgoing() {
        server.handle(Duration::ZERO, other, &m);
    }
    for o in server.take_output() {
        if let Output::Send { to, msg } = o {
            assert_eq!(to, other);
            second.feed(&msg, Duration::ZERO);
        }
    }
    assert_eq!(
        second.take_events(),
        vec![ClientEvent::Failed {
            mission_type: MISSION,
            error: ClientError::Refused(MavMissionResult::MAV_MISSION_DENIED),
        }]
    );
    assert_eq!(
        describe(&ClientEvent::Uploaded {
            mission_type: FENCE
        }),
        "fence upload accepted"
    );
}
