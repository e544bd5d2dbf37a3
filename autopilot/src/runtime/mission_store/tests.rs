use super::*;
use crate::config::BoatConfig;
use crate::helm::Strategy;
use crate::modes::ModeConfig;
use link::mission::items::NAV_WAYPOINT;
use std::path::Path;

const MISSION: MavMissionType = MavMissionType::MAV_MISSION_TYPE_MISSION;
const FENCE: MavMissionType = MavMissionType::MAV_MISSION_TYPE_FENCE;

fn assets() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../assets")
}

fn vessel(mission: &str) -> Vessel {
    let boat = BoatConfig::load(assets().join("boat.toml")).expect("boat");
    let mission = Mission::load(assets().join("missions").join(mission)).expect("mission");
    let boat = boat.with_mission_overrides(&mission).expect("overrides");
    Vessel::new(boat, ModeConfig::default(), mission, Strategy::Paper, 1).expect("vessel")
}

fn store_path(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("windward-store-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).expect("temp dir");
    d.join("uploaded-mission.toml")
}

fn result(d: &Downlink) -> (MavMissionResult, String) {
    match d {
        Downlink::MissionAnswer { result, text, .. } => (*result, text.clone().unwrap_or_default()),
        other => panic!("{other:?}"),
    }
}

/// The paper trial's MISSION items with waypoint B moved 10 m east.
fn moved_b(v: &Vessel) -> Vec<Item> {
    let mut items = to_items(v.mission()).mission;
    let b = items
        .iter_mut()
        .filter(|i| i.command == NAV_WAYPOINT)
        .nth(2)
        .expect("item 0 home, then A, then B");
    b.y += 1420; // about 10 m at 51 degrees north
    items
}

#[test]
fn an_accepted_upload_is_sailed_persisted_whole_and_sailed_again_after_a_restart() {
    let path = store_path("accept");
    let mut v = vessel("paper-trial.toml");
    let mut store = MissionStore::open(&path, &mut v);
    assert!(!path.exists(), "nothing written before an upload");
    let before = v.mission().waypoints()["B"];
    let items = moved_b(&v);
    let (r, text) = result(&store.upload(&mut v, Decision(1), MISSION, items.clone()));
    assert_eq!(r, MavMissionResult::MAV_MISSION_ACCEPTED, "{text}");
    assert!(text.contains("sailing 2 tasks"), "{text}");
    // Sailed now: the mark moved.
    let sailed: Vec<_> = v.mission().waypoints().values().copied().collect();
    assert!(!sailed.contains(&before), "{sailed:?}");
    // Served as uploaded.
    match &store.in_force()[0] {
        Downlink::MissionInForce { items: served, .. } => assert_eq!(served, &items),
        other => panic!("{other:?}"),
    }
    // Persisted as a mission file the contract reads, and sailed after a restart.
    let persisted = Mission::load(&path).expect("a whole mission file");
    assert_eq!(persisted.tasks(), v.mission().tasks());
    let mut restarted = vessel("paper-trial.toml");
    let _ = MissionStore::open(&path, &mut restarted);
    assert_eq!(
        restarted.mission().waypoints().values().collect::<Vec<_>>(),
        v.mission().waypoints().values().collect::<Vec<_>>()
    );
    assert!(
        restarted
            .notices()
            .iter()
            .any(|n| n.text.contains("sailing the uploaded mission")),
        "{:?}",
        restarted.notices()
    );
}

#[test]
fn a_refused_upload_names_the_item_and_changes_nothing() {
    let path = store_path("refuse");
    let mut v = vessel("paper-trial.toml");
    let mut store = MissionStore::open(&path, &mut v);
    let mission_before = v.mission().clone();
    let mut items = to_items(v.mission()).mission;
    // An acceptance radius of 5 km on item 1 (at most 1 km).
    items[1].params[1] = 5000.0;
    let (r, text) = result(&store.upload(&mut v, Decision(2), MISSION, items));
    assert_ne!(r, MavMissionResult::MAV_MISSION_ACCEPTED);
    assert!(text.contains("MISSION item 1"), "{text}");
    assert_eq!(v.mission(), &mission_before);
    assert!(!path.exists(), "a refused mission is never written");
}

#[test]
fn clearing_the_mission_is_denied_the_fence_may_be_cleared() {
    let mut v = vessel("safety-zone.toml");
    assert!(v.mission().safety_zone().is_some());
    let mut store = MissionStore::in_memory(&v);
    let (r, _) = result(&store.clear(&mut v, Decision(3), MISSION));
    assert_eq!(r, MavMissionResult::MAV_MISSION_DENIED);
    let (r, _) = result(&store.clear(&mut v, Decision(4), MavMissionType::MAV_MISSION_TYPE_ALL));
    assert_eq!(r, MavMissionResult::MAV_MISSION_DENIED);
    assert!(v.mission().safety_zone().is_some());
    let (r, text) = result(&store.clear(&mut v, Decision(5), FENCE));
    assert_eq!(r, MavMissionResult::MAV_MISSION_ACCEPTED, "{text}");
    assert!(v.mission().safety_zone().is_none());
}

#[test]
fn mission_current_speaks_in_items_of_the_list_served() {
    // The fault: MISSION_CURRENT said "task 0 of 2" while a download of the list got nothing.
    let v = vessel("paper-trial.toml");
    let store = MissionStore::in_memory(&v);
    let items = to_items(v.mission());
    let seqs = items.task_seqs();
    assert_eq!(seqs.len(), 2);
    let p = store.progress(1, true);
    assert_eq!(p.total as usize, items.mission.len());
    assert_eq!(p.current, seqs[1]);
    assert!(p.current > 1, "item 0 is home");
    assert_eq!(store.task_of_seq(seqs[1]), Some(1));
    assert_eq!(store.task_of_seq(0), Some(0), "home is the first task");
    assert_eq!(store.task_of_seq(items.mission.len() as u16 + 5), None);
}

#[test]
fn an_unreadable_store_is_said_and_the_configured_mission_sailed() {
    let path = store_path("unreadable");
    std::fs::write(&path, "name = \"half a mis").expect("write");
    let mut v = vessel("paper-trial.toml");
    let configured = v.mission().clone();
    let _ = MissionStore::open(&path, &mut v);
    assert_eq!(v.mission(), &configured);
    assert!(
        v.notices()
            .iter()
            .any(|n| n.level == NoticeLevel::Error && n.text.contains("not sailed")),
        "{:?}",
        v.notices()
    );
    // Left alone for a person to look at.
    assert!(path.exists());
}
