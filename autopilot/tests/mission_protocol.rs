//! The mission protocol on the boat, without sockets: a ground station's `MissionClient` in
//! bytes against the boat's link core, the vessel sailing the simulated boat, the runtime's
//! uplink handling and its mission store, as the control loop wires them. An upload is sailed,
//! survives a restart, and MISSION_CURRENT agrees with what a download gets.

use autopilot::runtime::Backend;
use autopilot::runtime::mission_store::MissionStore;
use autopilot::runtime::{SimBackend, handle_uplink, sim_vessel, telemetry};
use autopilot::vessel::Vessel;
use link::core::{Downlink, LinkConfig, LinkCore, Now};
use link::dialect::generated::{
    MISSION_REQUEST_LIST_DATA, MavMessage, MavMissionResult, MavMissionType,
};
use link::frame::{Header, encode_v2};
use link::mission::protocol::client::{ClientError, ClientEvent, MissionClient};
use link::mission::{Item, items::NAV_WAYPOINT, to_items};
use link::{FrameParser, Message};
use std::path::{Path, PathBuf};
use std::time::Duration;

const MISSION: MavMissionType = MavMissionType::MAV_MISSION_TYPE_MISSION;
const GCS: Header = Header {
    seq: 0,
    sysid: 255,
    compid: 190,
};

fn assets() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../assets")
}

struct Boat {
    vessel: Vessel,
    sim: SimBackend,
    missions: MissionStore,
    link: LinkCore,
    client: MissionClient,
    heard: Vec<MavMessage>,
    ms: u64,
}

impl Boat {
    /// The paper trial in medium-flat, its uploads persisted at `store`.
    fn start(store: &Path) -> Self {
        let (mut vessel, sim) = sim_vessel(
            &assets().join("scenarios/medium-flat.toml"),
            &assets().join("missions/paper-trial.toml"),
            &assets().join("boat.toml"),
            1,
            "config",
        )
        .expect("vessel");
        let missions = MissionStore::open(store, &mut vessel);
        let mut link = LinkCore::new(LinkConfig::default(), None);
        let now = Now::default();
        for d in missions.in_force() {
            link.downlink(now, d);
        }
        let mut boat = Self {
            vessel,
            sim,
            missions,
            link,
            client: MissionClient::new(1, 1),
            heard: Vec::new(),
            ms: 0,
        };
        boat.send(&link::connection::gcs_heartbeat());
        boat
    }

    fn now(&self) -> Now {
        Now {
            mono: Duration::from_millis(self.ms),
            unix: Duration::from_secs(1_800_000_000) + Duration::from_millis(self.ms),
        }
    }

    fn send(&mut self, m: &Message) {
        let bytes = encode_v2(GCS, m.id(), &m.encode(), None).expect("known");
        let now = self.now();
        self.link
            .receive_bytes(now, &mut FrameParser::new(), &bytes, true);
    }

    /// Runs `secs` of 100 ms control steps, as the control loop does; returns the client's
    /// events.
    fn run(&mut self, secs: f64) -> Vec<ClientEvent> {
        let mut events = Vec::new();
        let end = self.ms + (secs * 1000.0) as u64;
        while self.ms < end {
            self.client.poll(self.now().mono);
            for m in self.client.take_outgoing() {
                self.send(&m.into());
            }
            for u in self.link.take_uplink() {
                for d in handle_uplink(&mut self.vessel, &mut self.missions, u) {
                    let now = self.now();
                    self.link.downlink(now, d);
                }
            }
            let r = self.sim.readings();
            let step = self.vessel.step(&r);
            if let Some(c) = step.commands {
                self.sim.command(c);
            }
            self.sim.tick(0.1);
            let mut t = telemetry::telemetry(&self.vessel, &r, &step);
            self.missions.report(&mut t, &self.vessel);
            let now = self.now();
            self.link.downlink(now, Downlink::Telemetry(Box::new(t)));
            for d in self.missions.reached(&step) {
                self.link.downlink(now, d);
            }
            self.link.poll(now);
            for f in self
                .link
                .take_outgoing()
                .iter()
                .flat_map(|b| FrameParser::new().parse_all(b))
            {
                if let Ok(Message::Common(m)) = f.expect("whole frame").message() {
                    self.client.feed(&m, now.mono);
                    self.heard.push(*m);
                }
            }
            events.extend(self.client.take_events());
            self.ms += 100;
        }
        events
    }

    fn download(&mut self) -> Vec<Item> {
        self.client
            .download(MISSION, self.now().mono)
            .expect("idle");
        match self.run(3.0).as_slice() {
            [ClientEvent::Downloaded { items, .. }] => items.clone(),
            other => panic!("{other:?}"),
        }
    }
}

fn store(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("windward-mp-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).expect("temp dir");
    d.join("mission.toml")
}

#[test]
fn mission_current_counts_what_a_download_gets() {
    // The fault: MISSION_CURRENT said there were 2 tasks while MISSION_REQUEST_LIST got
    // silence.
    let mut boat = Boat::start(&store("current"));
    boat.send(
        &MavMessage::MISSION_REQUEST_LIST(MISSION_REQUEST_LIST_DATA {
            target_system: 1,
            target_component: 1,
            mission_type: MISSION,
        })
        .into(),
    );
    boat.run(2.5);
    let count = boat.heard.iter().find_map(|m| match m {
        MavMessage::MISSION_COUNT(c) => Some(c.count),
        _ => None,
    });
    let current = boat.heard.iter().rev().find_map(|m| match m {
        MavMessage::MISSION_CURRENT(c) => Some((c.seq, c.total)),
        _ => None,
    });
    let items = to_items(boat.vessel.mission());
    assert_eq!(count, Some(items.mission.len() as u16), "MISSION_COUNT");
    let task = boat.vessel.pilot().navigator().task_index();
    assert_eq!(
        current,
        Some((items.task_seqs()[task], items.mission.len() as u16)),
        "MISSION_CURRENT: the item of the task sailed, of the list served"
    );
}

#[test]
fn an_upload_is_sailed_and_survives_a_restart() {
    let path = store("restart");
    let mut boat = Boat::start(&path);
    let mut items = boat.download();
    // Mark B (item 2) moved 10 m east, and its acceptance radius set to 3 m.
    let b = items
        .iter_mut()
        .filter(|i| i.command == NAV_WAYPOINT)
        .nth(2)
        .expect("home, A, B");
    b.y += 1420;
    b.params[1] = 3.0;
    let b = *b;
    boat.client
        .upload(MISSION, items.clone(), boat.now().mono)
        .expect("idle");
    assert_eq!(
        boat.run(3.0),
        vec![ClientEvent::Uploaded {
            mission_type: MISSION
        }]
    );
    // Sailed: the vessel's mission has the moved mark; read back identical.
    let marks: Vec<_> = boat
        .vessel
        .mission()
        .waypoints()
        .values()
        .copied()
        .collect();
    assert!(marks.contains(&b.position()), "{marks:?}");
    assert_eq!(boat.download(), items);
    let mission = boat.vessel.mission().clone();

    // A restart: the persisted mission is sailed, not the configured one.
    drop(boat);
    let mut boat = Boat::start(&path);
    assert_eq!(boat.vessel.mission().waypoints(), mission.waypoints());
    assert_eq!(boat.vessel.mission().tasks(), mission.tasks());
    let after = boat.download();
    assert_eq!(after.len(), items.len());
    assert_eq!(after[2].position(), b.position());
    assert_eq!(after[2].params[1], 3.0);
}

#[test]
fn a_refused_upload_gets_its_code_and_the_item_named_and_the_boat_sails_on() {
    let path = store("refused");
    let mut boat = Boat::start(&path);
    let before = boat.vessel.mission().clone();
    let mut items = boat.download();
    items[1].params[1] = 5000.0; // acceptance radius 5 km
    boat.client
        .upload(MISSION, items, boat.now().mono)
        .expect("idle");
    let ev = boat.run(3.0);
    assert_eq!(
        ev,
        vec![ClientEvent::Failed {
            mission_type: MISSION,
            error: ClientError::Refused(MavMissionResult::MAV_MISSION_INVALID_PARAM2),
        }]
    );
    let said: String = boat
        .heard
        .iter()
        .filter_map(|m| match m {
            MavMessage::STATUSTEXT(t) => Some(t.text.to_str().unwrap_or_default().to_owned()),
            _ => None,
        })
        .collect();
    assert!(said.contains("MISSION item 1"), "{said}");
    assert_eq!(boat.vessel.mission(), &before);
    assert!(!path.exists());
}
