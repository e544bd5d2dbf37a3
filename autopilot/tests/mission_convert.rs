//! `autopilot mission convert`: between Windward's TOML, QGroundControl's `.plan` and the
//! `QGC WPL 110` waypoint file, as a user runs it; every refusal names the file and the place.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use contract::mission::Mission;
use link::mission::to_items;

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

fn convert(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_autopilot"))
        .current_dir(root())
        .args(["mission", "convert"])
        .args(args)
        .output()
        .expect("run autopilot")
}

fn ok(args: &[&str]) -> String {
    let out = convert(args);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8_lossy(&out.stdout).into_owned()
}

fn refused(args: &[&str]) -> String {
    let out = convert(args);
    assert!(!out.status.success(), "{args:?} converted");
    String::from_utf8_lossy(&out.stderr).into_owned()
}

fn temp(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("windward-convert-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    dir.join(name)
}

#[test]
fn toml_to_plan_to_waypoints_to_toml_keeps_every_item() {
    let original = Mission::load(root().join("assets/missions/obstacle.toml")).expect("loads");
    let plan = temp("obstacle.plan");
    let wpl = temp("obstacle.waypoints");
    let toml = temp("obstacle.toml");
    let said = ok(&[
        "assets/missions/obstacle.toml",
        plan.to_str().expect("utf-8"),
    ]);
    assert!(
        said.contains(&format!("obstacle.plan: {} tasks", original.tasks().len())),
        "{said}"
    );
    ok(&[plan.to_str().expect("utf-8"), wpl.to_str().expect("utf-8")]);
    ok(&[wpl.to_str().expect("utf-8"), toml.to_str().expect("utf-8")]);
    let back = Mission::load(&toml).expect("the TOML written is a mission file");
    assert_eq!(to_items(&back), to_items(&original));
    let text = std::fs::read_to_string(&wpl).expect("written");
    assert!(text.starts_with("QGC WPL 110\n"), "{text}");
}

#[test]
fn a_qgroundcontrol_plan_converts_with_its_fence() {
    let out = temp("three-marks.toml");
    let said = ok(&[
        "tests/data/qgc/three-marks.plan",
        out.to_str().expect("utf-8"),
    ]);
    assert!(
        said.contains("3 tasks, 3 marks, a safety zone of 4 corners"),
        "{said}"
    );
    let m = Mission::load(&out).expect("loads");
    assert_eq!(m.name(), "three-marks");
    // The waypoint file has no fence: refused, not dropped.
    let e = refused(&[
        "tests/data/qgc/three-marks.plan",
        temp("x.waypoints").to_str().expect("utf-8"),
    ]);
    assert!(
        e.contains("x.waypoints: a QGC WPL 110 file holds the mission items only"),
        "{e}"
    );
}

#[test]
fn formats_by_flag_and_refusals_that_say_where() {
    let out = temp("paper.json");
    ok(&[
        "assets/missions/paper-trial.toml",
        out.to_str().expect("utf-8"),
        "--to",
        "plan",
    ]);
    let back = temp("paper.toml");
    ok(&[
        out.to_str().expect("utf-8"),
        back.to_str().expect("utf-8"),
        "--from",
        "plan",
    ]);

    let e = refused(&["assets/missions/paper-trial.toml", "x.kml"]);
    assert!(
        e.contains("x.kml: unknown format") && e.contains("--to"),
        "{e}"
    );
    let e = refused(&["assets/missions/paper-trial.toml", "x.toml", "--to", "kml"]);
    assert!(
        e.contains("`kml` is not a mission format (toml, plan, waypoints)"),
        "{e}"
    );

    let bad = temp("bad.plan");
    let text = std::fs::read_to_string(root().join("tests/data/qgc/three-marks.plan"))
        .expect("fixture")
        .replacen("\"command\": 19", "\"command\": 21", 1);
    std::fs::write(&bad, text).expect("write");
    let e = refused(&[bad.to_str().expect("utf-8"), "y.toml"]);
    assert!(
        e.contains("bad.plan: mission.items[1]: MISSION item 2: command 21 (MAV_CMD_NAV_LAND)"),
        "{e}"
    );
    assert!(e.contains("MAV_MISSION_UNSUPPORTED"), "{e}");
    let missing = refused(&["nowhere.toml", "y.plan"]);
    assert!(missing.contains("nowhere.toml: cannot read"), "{missing}");
}
