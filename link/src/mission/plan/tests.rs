//! The plan file: one written as QGroundControl writes it, the round trip, and the errors.

use contract::mission::{Mission, TaskSpec};

use super::*;
use crate::mission::format::{Format, read_mission, write_mission};
use crate::mission::items::{from_items, to_items};

/// A plan as QGroundControl 4 saves one (keys sorted, `null` for NaN, the altitude keys of
/// SimpleMissionItem, an inclusion fence polygon): three marks, a loiter, a fence.
const QGC: &str = include_str!("../../../../tests/data/qgc/three-marks.plan");

#[test]
fn a_plan_written_by_qgroundcontrol_is_read() {
    let (items, places) = parse(QGC, "three-marks.plan").expect("reads");
    assert_eq!(items.mission.len(), 4, "home and three items");
    assert_eq!(
        (items.mission[0].x, items.mission[0].y),
        (509_349_101, -13_960_000)
    );
    assert!(items.mission[1].params[3].is_nan(), "null is NaN");
    assert_eq!(items.mission[1].x, 509_350_000);
    assert_eq!(items.mission[3].y, -13_955_000);
    assert_eq!(items.fence.len(), 4);
    assert!(items.fence.iter().all(|f| f.params[0] == 4.0));
    assert!(items.rally.is_empty());
    assert_eq!(places.mission[2], "mission.items[1]");
    assert_eq!(places.fence[3], "geoFence.polygons[0].polygon[3]");

    let m = from_items(&items, "three-marks.plan").expect("a Windward mission");
    assert_eq!(m.name(), "three-marks");
    assert_eq!(m.tasks().len(), 3);
    assert!(matches!(
        &m.tasks()[1],
        TaskSpec::KeepStation { linger, radius, .. } if *linger == 60.0 && *radius == 5.0
    ));
    assert!(matches!(
        &m.tasks()[2],
        TaskSpec::ToWaypoint { accept_radius: Some(r), .. } if *r == 3.0
    ));
    assert_eq!(m.safety_zone().expect("the fence").points.len(), 4);
}

#[test]
fn every_shipped_mission_goes_through_a_plan_file_and_back() {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/../assets/missions");
    for entry in std::fs::read_dir(dir).expect("assets/missions") {
        let path = entry.expect("entry").path();
        if path.extension().is_none_or(|x| x != "toml") {
            continue;
        }
        let m = Mission::load(&path).expect("loads");
        let items = to_items(&m);
        let text = write(&items);
        let (back, _) = parse(&text, "m.plan").unwrap_or_else(|e| panic!("{e}\n{text}"));
        assert_eq!(back, items, "{}", path.display());
        let value: Value = serde_json::from_str(&text).expect("JSON");
        assert_eq!(value["fileType"], "Plan");
        assert_eq!(value["mission"]["items"][0]["type"], "SimpleItem");
    }
}

#[test]
fn a_plan_converts_to_toml_and_back_to_the_same_plan() {
    let m = read_mission(QGC, "three-marks.plan", Format::Plan).expect("reads");
    let toml = write_mission(&m, "three-marks.toml", Format::Toml).expect("writes");
    let again = read_mission(&toml, "three-marks.toml", Format::Toml).expect("reads the TOML");
    assert_eq!(to_items(&again), to_items(&m));
    let plan = write_mission(&again, "out.plan", Format::Plan).expect("writes");
    let (items, _) = parse(&plan, "out.plan").expect("reads");
    assert_eq!(items, to_items(&m));
}

#[test]
fn errors_name_the_file_and_the_place() {
    let cases = [
        ("{", "f.plan: line 1 column 1: not JSON"),
        (
            r#"{"fileType": "Mission", "version": 1}"#,
            "f.plan: fileType: \"Mission\"",
        ),
        (
            r#"{"fileType": "Plan", "version": 2}"#,
            "f.plan: version: 2: only version 1",
        ),
        (
            r#"{"fileType": "Plan", "version": 1}"#,
            "f.plan: no `mission`",
        ),
    ];
    for (text, words) in cases {
        let e = parse(text, "f.plan").expect_err(text).to_string();
        assert!(e.starts_with(words), "{e}");
    }
    let edits = [
        (
            "\"SimpleItem\"",
            "\"ComplexItem\"",
            "f.plan: mission.items[0].type: \"ComplexItem\": only SimpleItem",
        ),
        (
            "\"frame\": 3",
            "\"frame\": 99",
            "f.plan: mission.items[0].frame: 99 is not a MAV_FRAME",
        ),
        (
            "\"command\": 19",
            "\"command\": -19",
            "f.plan: mission.items[1].command: must be a whole number",
        ),
        (
            "60,\n",
            "\"sixty\",\n",
            "f.plan: mission.items[1].params[0]: must be a number",
        ),
        (
            "-1.3988\n",
            "\"w\"\n",
            "f.plan: geoFence.polygons[0].polygon[0][1]: must be a number",
        ),
    ];
    for (from, to, words) in edits {
        let e = parse(&QGC.replacen(from, to, 1), "f.plan")
            .expect_err(to)
            .to_string();
        assert!(e.starts_with(words), "{e}");
    }
}

#[test]
fn what_windward_cannot_sail_is_read_and_refused_by_its_place() {
    let edit = |from: &str, to: &str| QGC.replacen(from, to, 1);
    let circle = edit(
        "\"circles\": [\n        ]",
        "\"circles\": [ { \"circle\": { \"center\": [50.935, -1.396], \"radius\": 10 }, \
         \"inclusion\": false, \"version\": 1 } ]",
    );
    let rally = edit(
        "\"points\": [\n        ]",
        "\"points\": [ [50.935, -1.396, 0] ]",
    );
    let hold = edit(
        "0,\n                    0,\n                    0,\n                    null",
        "5,\n                    0,\n                    0,\n                    null",
    );
    for (text, name, expected) in [
        (
            &circle,
            "c.plan",
            "c.plan: geoFence.circles[0]: FENCE item 4: command 5004",
        ),
        (
            &rally,
            "r.plan",
            "r.plan: rallyPoints.points[0]: RALLY item 0",
        ),
        (
            &hold,
            "h.plan",
            "h.plan: mission.items[0]: MISSION item 1: hold time 5 s",
        ),
    ] {
        let e = read_mission(text, name, Format::Plan)
            .expect_err("refused")
            .to_string();
        assert!(e.starts_with(expected), "{e}");
    }
    let (items, _) = parse(&circle, "c.plan").expect("reads");
    assert!(
        write(&items).contains("\"radius\": 10.0"),
        "circles are written back"
    );
}
