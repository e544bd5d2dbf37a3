use super::*;
#[allow(deprecated)]
use crate::dialect::generated::{
    MISSION_CLEAR_ALL_DATA, MISSION_COUNT_DATA, MISSION_REQUEST_DATA, MISSION_REQUEST_INT_DATA,
    MISSION_REQUEST_LIST_DATA,
};
use crate::mission::protocol::tests::waypoint;

const MISSION: MavMissionType = MavMissionType::MAV_MISSION_TYPE_MISSION;
const FENCE: MavMissionType = MavMissionType::MAV_MISSION_TYPE_FENCE;
const RALLY: MavMissionType = MavMissionType::MAV_MISSION_TYPE_RALLY;

const GCS: Partner<u8> = Partner {
    route: 1,
    sysid: 255,
    compid: 190,
};
const OTHER: Partner<u8> = Partner {
    route: 2,
    sysid: 254,
    compid: 1,
};

fn s(secs: f64) -> Duration {
    Duration::from_secs_f64(secs)
}

fn sent(server: &mut MissionServer<u8>) -> Vec<(Partner<u8>, MavMessage)> {
    server
        .take_output()
        .into_iter()
        .filter_map(|o| match o {
            Output::Send { to, msg } => Some((to, *msg)),
            Output::Event(_) => None,
        })
        .collect()
}

fn events(out: &[Output<u8>]) -> Vec<ServerEvent> {
    out.iter()
        .filter_map(|o| match o {
            Output::Event(e) => Some(e.clone()),
            Output::Send { .. } => None,
        })
        .collect()
}

fn acks(msgs: &[(Partner<u8>, MavMessage)]) -> Vec<(u8, MavMissionResult)> {
    msgs.iter()
        .filter_map(|(to, m)| match m {
            MavMessage::MISSION_ACK(a) => Some((to.route, a.mavtype)),
            _ => None,
        })
        .collect()
}

/// The one message sent, a MISSION_ACK: to which route, with what result.
fn only_ack(server: &mut MissionServer<u8>) -> (u8, MavMissionResult) {
    match acks(&sent(server)).as_slice() {
        [one] => *one,
        other => panic!("one MISSION_ACK expected: {other:?}"),
    }
}

/// A server with one waypoint of `t` in force.
fn serving_one(t: MavMissionType) -> MissionServer<u8> {
    let mut server = MissionServer::new();
    server.set_in_force(t, vec![waypoint(t, 0)]);
    server
}

/// A server the GCS has begun to upload `count` mission items to, its first request taken.
fn upload_begun(count: u16) -> MissionServer<u8> {
    let mut server = MissionServer::new();
    server.handle(s(0.0), GCS, &count_msg(MISSION, count));
    sent(&mut server);
    server
}

/// Asserts that the server sent exactly one MISSION_ACK since last asked, and that it is
/// `expected` (the partner's system, the result).
#[track_caller]
fn assert_only_ack(server: &mut MissionServer<u8>, expected: (u8, MavMissionResult)) {
    assert_eq!(only_ack(server), expected);
}

fn requests(msgs: &[(Partner<u8>, MavMessage)]) -> Vec<u16> {
    msgs.iter()
        .filter_map(|(_, m)| match m {
            MavMessage::MISSION_REQUEST_INT(r) => Some(r.seq),
            _ => None,
        })
        .collect()
}

fn count_msg(t: MavMissionType, n: u16) -> MavMessage {
    MavMessage::MISSION_COUNT(MISSION_COUNT_DATA {
        count: n,
        target_system: 1,
        target_component: 1,
        mission_type: t,
        opaque_id: 0,
    })
}

fn list_msg(t: MavMissionType) -> MavMessage {
    MavMessage::MISSION_REQUEST_LIST(MISSION_REQUEST_LIST_DATA {
        target_system: 1,
        target_component: 1,
        mission_type: t,
    })
}

fn item_msg(t: MavMissionType, seq: u16) -> MavMessage {
    MavMessage::MISSION_ITEM_INT(waypoint(t, seq).to_message(1, 1))
}

/// Uploads `n` waypoints of `t` from GCS, in order, and returns the server's output of the
/// last item.
fn upload(server: &mut MissionServer<u8>, t: MavMissionType, n: u16) -> Vec<Output<u8>> {
    assert!(server.handle(s(0.0), GCS, &count_msg(t, n)));
    let mut out = server.take_output();
    for seq in 0..n {
        server.handle(s(0.1), GCS, &item_msg(t, seq));
        out = server.take_output();
    }
    out
}

fn decision(out: &[Output<u8>]) -> Decision {
    match events(out).as_slice() {
        [ServerEvent::Uploaded { decision, .. }] => *decision,
        [ServerEvent::ClearRequested { decision, .. }] => *decision,
        other => panic!("one decision expected, got {other:?}"),
    }
}

#[test]
fn an_upload_requests_every_item_in_order_and_the_owner_decides() {
    let mut server = MissionServer::new();
    server.handle(s(0.0), GCS, &count_msg(MISSION, 3));
    let first = sent(&mut server);
    assert_eq!(requests(&first), vec![0]);
    assert_eq!(first[0].0, GCS);
    let mut asked = Vec::new();
    for seq in 0..3 {
        server.handle(s(0.1), GCS, &item_msg(MISSION, seq));
        let out = server.take_output();
        if seq < 2 {
            asked.extend(requests(
                &out.iter()
                    .filter_map(|o| match o {
                        Output::Send { to, msg } => Some((*to, (**msg).clone())),
                        Output::Event(_) => None,
                    })
                    .collect::<Vec<_>>(),
            ));
            assert!(events(&out).is_empty(), "no decision before the last item");
        } else {
            match events(&out).as_slice() {
                [
                    ServerEvent::Uploaded {
                        mission_type,
                        items,
                        decision,
                    },
                ] => {
                    assert_eq!(*mission_type, MISSION);
                    assert_eq!(items.len(), 3);
                    assert_eq!(items[2], waypoint(MISSION, 2));
                    // Not in force until the owner accepts it.
                    assert!(server.in_force(MISSION).is_empty());
                    assert_eq!(
                        server.answer(*decision, MavMissionResult::MAV_MISSION_ACCEPTED),
                        Some(GCS)
                    );
                }
                other => panic!("{other:?}"),
            }
        }
    }
    assert_eq!(asked, vec![1, 2]);
    let done = sent(&mut server);
    assert_eq!(
        acks(&done),
        vec![(1, MavMissionResult::MAV_MISSION_ACCEPTED)]
    );
    assert_eq!(server.in_force(MISSION).len(), 3);
    assert!(!server.uploading(MISSION));
}

#[test]
fn a_refused_upload_leaves_the_mission_in_force() {
    let mut server = serving_one(MISSION);
    let out = upload(&mut server, MISSION, 2);
    let d = decision(&out);
    server.answer(d, MavMissionResult::MAV_MISSION_INVALID_PARAM2);
    assert_eq!(
        acks(&sent(&mut server)),
        vec![(1, MavMissionResult::MAV_MISSION_INVALID_PARAM2)]
    );
    assert_eq!(server.in_force(MISSION).len(), 1);
    // Answered once: a second answer is no answer.
    assert_eq!(
        server.answer(d, MavMissionResult::MAV_MISSION_ACCEPTED),
        None
    );
}

#[test]
#[allow(deprecated)]
fn a_download_returns_the_items_in_force_to_the_asker() {
    let mut server = MissionServer::new();
    server.set_in_force(FENCE, vec![waypoint(FENCE, 0), waypoint(FENCE, 1)]);
    server.handle(s(0.0), OTHER, &list_msg(FENCE));
    let out = sent(&mut server);
    match out.as_slice() {
        [(to, MavMessage::MISSION_COUNT(c))] => {
            assert_eq!(*to, OTHER);
            assert_eq!((c.count, c.mission_type, c.target_system), (2, FENCE, 254));
        }
        other => panic!("{other:?}"),
    }
    let req = |seq| {
        MavMessage::MISSION_REQUEST_INT(MISSION_REQUEST_INT_DATA {
            seq,
            target_system: 1,
            target_component: 1,
            mission_type: FENCE,
        })
    };
    server.handle(s(0.0), OTHER, &req(1));
    match sent(&mut server).as_slice() {
        [(_, MavMessage::MISSION_ITEM_INT(i))] => {
            assert_eq!(Item::from(i), waypoint(FENCE, 1));
            assert_eq!((i.target_system, i.target_component), (254, 1));
        }
        other => panic!("{other:?}"),
    }
    // Beyond the count.
    server.handle(s(0.0), OTHER, &req(2));
    assert_only_ack(
        &mut server,
        (2, MavMissionResult::MAV_MISSION_INVALID_SEQUENCE),
    );
    // The old MISSION_REQUEST gets the old MISSION_ITEM, in float degrees.
    #[allow(deprecated)]
    let old = MavMessage::MISSION_REQUEST(MISSION_REQUEST_DATA {
        seq: 0,
        target_system: 1,
        target_component: 1,
        mission_type: FENCE,
    });
    server.handle(s(0.0), OTHER, &old);
    match sent(&mut server).as_slice() {
        #[allow(deprecated)]
        [(_, MavMessage::MISSION_ITEM(i))] => assert!((i.x - 50.3).abs() < 1e-4, "{}", i.x),
        other => panic!("{other:?}"),
    }
}

#[test]
fn every_mission_type_is_answered_and_an_empty_one_has_count_zero() {
    let mut server = MissionServer::<u8>::new();
    for t in [MISSION, FENCE, RALLY] {
        server.handle(s(0.0), GCS, &list_msg(t));
        match sent(&mut server).as_slice() {
            [(_, MavMessage::MISSION_COUNT(c))] => assert_eq!((c.count, c.mission_type), (0, t)),
            other => panic!("{t:?}: {other:?}"),
        }
    }
    server.handle(s(0.0), GCS, &list_msg(MavMissionType::MAV_MISSION_TYPE_ALL));
    assert_only_ack(&mut server, (1, MavMissionResult::MAV_MISSION_UNSUPPORTED));
}

#[test]
fn a_lost_item_is_requested_again_then_the_upload_is_cancelled_and_nothing_kept() {
    let mut server = serving_one(MISSION);
    server.handle(s(0.0), GCS, &count_msg(MISSION, 3));
    server.handle(s(0.1), GCS, &item_msg(MISSION, 0));
    assert_eq!(requests(&sent(&mut server)), vec![0, 1]);
    // Just under the timeout: nothing.
    server.poll(s(0.1) + ITEM_TIMEOUT - Duration::from_millis(1));
    assert!(sent(&mut server).is_empty());
    let mut t = s(0.1);
    for _ in 0..RETRIES {
        t += ITEM_TIMEOUT;
        server.poll(t);
        assert_eq!(
            requests(&sent(&mut server)),
            vec![1],
            "re-requested at {t:?}"
        );
    }
    t += ITEM_TIMEOUT;
    server.poll(t);
    let out = server.take_output();
    assert!(
        events(&out).is_empty(),
        "a partial upload is never handed over"
    );
    let msgs: Vec<_> = out
        .into_iter()
        .filter_map(|o| match o {
            Output::Send { to, msg } => Some((to, *msg)),
            Output::Event(_) => None,
        })
        .collect();
    assert_eq!(
        acks(&msgs),
        vec![(1, MavMissionResult::MAV_MISSION_OPERATION_CANCELLED)]
    );
    assert!(!server.uploading(MISSION));
    assert_eq!(server.in_force(MISSION).len(), 1, "the old mission stays");
}

#[test]
fn an_item_out_of_order_is_invalid_sequence_and_the_upload_goes_on() {
    let mut server = upload_begun(3);
    server.handle(s(0.1), GCS, &item_msg(MISSION, 2));
    assert_only_ack(
        &mut server,
        (1, MavMissionResult::MAV_MISSION_INVALID_SEQUENCE),
    );
    assert!(server.uploading(MISSION));
    server.handle(s(0.2), GCS, &item_msg(MISSION, 0));
    assert_eq!(requests(&sent(&mut server)), vec![1]);
    // The previous item again (our request was lost): requested again at once.
    server.handle(s(0.3), GCS, &item_msg(MISSION, 0));
    assert_eq!(requests(&sent(&mut server)), vec![1]);
    server.handle(s(0.4), GCS, &item_msg(MISSION, 1));
    server.handle(s(0.5), GCS, &item_msg(MISSION, 2));
    match events(&server.take_output()).as_slice() {
        [ServerEvent::Uploaded { items, .. }] => {
            assert_eq!(
                items.iter().map(|i| i.seq).collect::<Vec<_>>(),
                vec![0, 1, 2]
            );
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn a_second_partner_is_denied_while_an_upload_runs_and_downloads_wait() {
    let mut server = upload_begun(2);
    server.handle(s(0.1), OTHER, &count_msg(MISSION, 1));
    server.handle(s(0.1), OTHER, &item_msg(MISSION, 0));
    server.handle(s(0.1), OTHER, &list_msg(MISSION));
    let out = sent(&mut server);
    assert_eq!(
        acks(&out),
        vec![(2, MavMissionResult::MAV_MISSION_DENIED); 3],
        "{out:?}"
    );
    // Another type is not busy.
    server.handle(s(0.1), OTHER, &count_msg(FENCE, 1));
    assert_eq!(requests(&sent(&mut server)), vec![0]);
    // The first partner's upload was not disturbed.
    server.handle(s(0.2), GCS, &item_msg(MISSION, 0));
    assert_eq!(requests(&sent(&mut server)), vec![1]);
}

#[test]
fn too_many_items_is_no_space() {
    let mut server = MissionServer::<u8>::new();
    server.handle(s(0.0), GCS, &count_msg(MISSION, MAX_ITEMS_PER_TYPE + 1));
    assert_only_ack(&mut server, (1, MavMissionResult::MAV_MISSION_NO_SPACE));
    assert!(!server.uploading(MISSION));
}

#[test]
fn an_item_with_no_upload_is_an_error_but_the_last_one_again_gets_its_ack_again() {
    let mut server = MissionServer::new();
    server.handle(s(0.0), GCS, &item_msg(MISSION, 0));
    assert_only_ack(&mut server, (1, MavMissionResult::MAV_MISSION_ERROR));
    let d = decision(&upload(&mut server, MISSION, 2));
    server.answer(d, MavMissionResult::MAV_MISSION_ACCEPTED);
    sent(&mut server);
    server.handle(s(1.0), GCS, &item_msg(MISSION, 1));
    assert_only_ack(&mut server, (1, MavMissionResult::MAV_MISSION_ACCEPTED));
}

#[test]
fn a_count_of_zero_and_a_clear_are_the_owners_to_decide() {
    let mut server = serving_one(RALLY);
    server.handle(s(0.0), GCS, &count_msg(RALLY, 0));
    let out = server.take_output();
    match events(&out).as_slice() {
        [ServerEvent::Uploaded { items, .. }] => assert!(items.is_empty()),
        other => panic!("{other:?}"),
    }
    server.answer(decision(&out), MavMissionResult::MAV_MISSION_ACCEPTED);
    assert!(server.in_force(RALLY).is_empty());

    server.set_in_force(MISSION, vec![waypoint(MISSION, 0)]);
    server.set_in_force(FENCE, vec![waypoint(FENCE, 0)]);
    let clear = |t| {
        MavMessage::MISSION_CLEAR_ALL(MISSION_CLEAR_ALL_DATA {
            target_system: 1,
            target_component: 1,
            mission_type: t,
        })
    };
    server.handle(s(0.0), GCS, &clear(MISSION));
    let out = server.take_output();
    server.answer(decision(&out), MavMissionResult::MAV_MISSION_DENIED);
    assert_eq!(
        server.in_force(MISSION).len(),
        1,
        "a refused clear clears nothing"
    );
    server.handle(s(0.0), GCS, &clear(MavMissionType::MAV_MISSION_TYPE_ALL));
    let out = server.take_output();
    server.answer(decision(&out), MavMissionResult::MAV_MISSION_ACCEPTED);
    assert!(server.in_force(MISSION).is_empty() && server.in_force(FENCE).is_empty());
    // A clear while an upload runs is denied.
    server.handle(s(0.0), GCS, &count_msg(MISSION, 2));
    sent(&mut server);
    server.handle(s(0.0), OTHER, &clear(MISSION));
    assert_only_ack(&mut server, (2, MavMissionResult::MAV_MISSION_DENIED));
}

#[test]
fn an_owner_that_never_decides_is_taken_for_an_error() {
    let mut server = MissionServer::new();
    let d = decision(&upload(&mut server, MISSION, 1));
    server.poll(s(0.1) + DECISION_TIMEOUT);
    assert_only_ack(&mut server, (1, MavMissionResult::MAV_MISSION_ERROR));
    assert!(!server.uploading(MISSION));
    assert_eq!(
        server.answer(d, MavMissionResult::MAV_MISSION_ACCEPTED),
        None
    );
    assert!(server.in_force(MISSION).is_empty());
}

#[test]
fn set_in_force_numbers_the_items_by_their_place() {
    let mut server = MissionServer::<u8>::new();
    server.set_in_force(MISSION, vec![waypoint(FENCE, 7), waypoint(FENCE, 9)]);
    let seqs: Vec<_> = server
        .in_force(MISSION)
        .iter()
        .map(|i| (i.seq, i.mission_type))
        .collect();
    assert_eq!(seqs, vec![(0, MISSION), (1, MISSION)]);
}
