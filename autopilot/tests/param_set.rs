//! The parameter protocol end to end, without sockets: PARAM_SET frames into the link's core,
//! what it forwards handled by the vessel (`runtime::handle_uplink`), the vessel's answer back
//! into the link, and the PARAM_VALUE / STATUSTEXT frames that come out.

use autopilot::config::BoatConfig;
use autopilot::helm::Strategy;
use autopilot::modes::ModeConfig;
use autopilot::navigation::mission::Mission;
use autopilot::runtime::mission_store::MissionStore;
use autopilot::runtime::{handle_uplink, params_table::param_table};
use autopilot::vessel::Vessel;
use link::core::{LinkConfig, LinkCore, Now};
use link::testkit::{
    GCS, frame, messages, param_request_list, param_set, param_values, status_texts,
};
use link::{FrameParser, Message};
use std::path::Path;
use std::time::Duration;

struct Boat {
    vessel: Vessel,
    link: LinkCore,
    ms: u64,
}

impl Boat {
    fn new() -> Self {
        let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../assets");
        let boat = BoatConfig::load(root.join("boat.toml")).expect("boat");
        let mission = Mission::load(root.join("missions/paper-trial.toml")).expect("mission");
        let vessel =
            Vessel::new(boat, ModeConfig::default(), mission, Strategy::Paper, 1).expect("vessel");
        let link = LinkCore::new(
            LinkConfig {
                params: param_table(vessel.params()).expect("table"),
                ..LinkConfig::default()
            },
            None,
        );
        Self {
            vessel,
            link,
            ms: 0,
        }
    }

    fn now(&mut self) -> Now {
        self.ms += 10;
        Now {
            mono: Duration::from_millis(self.ms),
            unix: Duration::from_secs(1_800_000_000) + Duration::from_millis(self.ms),
        }
    }

    /// Sends a message from the ground station; the vessel handles what goes up, the link
    /// what comes back; returns the messages the boat sent.
    fn send(&mut self, msg: Message) -> Vec<Message> {
        let bytes = frame(GCS, &msg);
        let now = self.now();
        self.link
            .receive_bytes(now, &mut FrameParser::new(), &bytes, true);
        let mut missions = MissionStore::in_memory(&self.vessel);
        for u in self.link.take_uplink() {
            for d in handle_uplink(&mut self.vessel, &mut missions, u) {
                let now = self.now();
                self.link.downlink(now, d);
            }
        }
        for _ in 0..5 {
            let now = self.now();
            self.link.poll(now);
        }
        messages(&self.link.take_outgoing())
            .into_iter()
            .filter(|m| matches!(m.name(), "PARAM_VALUE" | "STATUSTEXT"))
            .collect()
    }

    fn set(&mut self, name: &str, value: f32) -> Vec<Message> {
        self.send(param_set(name, value))
    }

    /// Every parameter as a ground station reads it (PARAM_REQUEST_LIST).
    fn read_all(&mut self) -> Vec<(String, f32)> {
        values(&self.send(param_request_list()))
    }

    fn slots(&mut self) -> Vec<f32> {
        self.read_all()
            .into_iter()
            .filter(|(n, _)| n.starts_with("TACK_PROC"))
            .map(|(_, v)| v)
            .collect()
    }
}

/// The PARAM_VALUEs among `ms`: (name, value).
fn values(ms: &[Message]) -> Vec<(String, f32)> {
    param_values(ms)
        .into_iter()
        .map(|(name, value, ..)| (name, value))
        .collect()
}

/// Each value the vessel refuses after the link's own range check is answered by exactly one
/// PARAM_VALUE, the old value, and a STATUSTEXT saying why; on main the new value was echoed
/// first, as if accepted (`[(name, new), (name, old)]`).
#[test]
fn a_refused_param_set_has_one_answer_the_old_value_and_why() {
    /// Values set first; the parameter, the value refused, the old value, why.
    type Case = (
        &'static [(&'static str, f32)],
        &'static str,
        f32,
        f32,
        &'static str,
    );
    let cases: &[Case] = &[
        (
            &[],
            "FS_GCS_ACTION",
            7.0,
            10.0,
            "must be one of 0 none, 4 Hold, 10 Auto",
        ),
        (
            &[],
            "TACK_PROC2",
            1.0,
            2.0,
            "BasicTack is already procedure 1",
        ),
        (
            &[("TACK_PROC5", 0.0)],
            "TACK_PROC6",
            5.0,
            0.0,
            "fill slot 5 first",
        ),
        (
            &[("HELM_BEAT_ANG", 70.0)],
            "HELM_DONE_MAX",
            65.0,
            120.0,
            "completion_max_deg",
        ),
    ];
    for (before, name, value, old, why) in cases {
        let mut boat = Boat::new();
        for (n, v) in *before {
            boat.set(n, *v);
        }
        let out = boat.set(name, *value);
        assert_eq!(
            values(&out),
            vec![(name.to_string(), *old)],
            "{name} = {value}"
        );
        // One text (in 50-byte chunks), saying why.
        let t = status_texts(&out).concat();
        assert!(
            t.starts_with("param refused: ") && t.contains(why),
            "{name}: {t}"
        );
        assert_eq!(t.matches("param refused").count(), 1, "{t}");
    }
}

#[test]
fn an_accepted_param_set_has_one_answer_the_new_value() {
    let mut boat = Boat::new();
    let out = boat.set("TACK_TIMEOUT", 20.0);
    assert_eq!(values(&out), vec![("TACK_TIMEOUT".to_string(), 20.0)]);
    assert!(status_texts(&out).is_empty());
    assert_eq!(boat.vessel.params().get("TACK_TIMEOUT"), Some(20.0));
    // Refused by the link's table (the declared range) without asking the vessel.
    let out = boat.set("HELM_RUD_LIM", 60.0);
    assert_eq!(values(&out), vec![("HELM_RUD_LIM".to_string(), 40.0)]);
    assert_eq!(status_texts(&out).len(), 1);
}

/// TACK_PROC1=0 then TACK_PROC2=1: the parameters once read [0, 1, 3, 4, 0, 0] while the boat
/// sailed [TackSheetOut, BasicTack, BasicJibe] (the default list then the paper's four); then a refused TACK_PROC1=1 answered 2 where
/// the link's table held 0. Now the slots always read the list the boat sails.
#[test]
fn procedure_slots_read_back_the_list_the_boat_sails() {
    let mut boat = Boat::new();
    assert_eq!(boat.slots(), [1.0, 2.0, 3.0, 7.0, 4.0, 0.0]);
    let out = boat.set("TACK_PROC1", 0.0);
    // The answer first (the value now in force), then the slots that moved up.
    assert_eq!(
        values(&out),
        vec![
            ("TACK_PROC1".to_string(), 2.0),
            ("TACK_PROC2".to_string(), 3.0),
            ("TACK_PROC3".to_string(), 7.0),
            ("TACK_PROC4".to_string(), 4.0),
            ("TACK_PROC5".to_string(), 0.0),
        ]
    );
    boat.set("TACK_PROC2", 1.0);
    assert_eq!(
        boat.vessel.helm().procedure_names(),
        ["TackSheetOut", "BasicTack", "SeaJibe", "BasicJibe"]
    );
    assert_eq!(boat.slots(), [2.0, 1.0, 7.0, 4.0, 0.0, 0.0]);
    let out = boat.set("TACK_PROC1", 1.0);
    assert_eq!(values(&out), vec![("TACK_PROC1".to_string(), 2.0)]);
    assert_eq!(boat.slots(), [2.0, 1.0, 7.0, 4.0, 0.0, 0.0]);
}
