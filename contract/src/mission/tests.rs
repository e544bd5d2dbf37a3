//! The mission file's tests: every rule, with the place and the words of its refusal.

use std::path::Path;

use sailing::Bounds;
use sailing::geo::{LatLon, LocalFrame, Point};

use super::*;

const GOOD: &str = r#"
name = "test"
accept_radius = 2.0

[waypoints]
A = { lat = 50.0, lon = -1.0 }
B = { lat = 50.001, lon = -1.0 }

[[tasks]]
kind = "to_waypoint"
waypoint = "A"
label = "first"

[[tasks]]
kind = "keep_station"
waypoint = "B"
linger = 60

[[tasks]]
kind = "start_timer"
seconds = 30
jump_to = "first"

[safety_zone]
margin = 5
points = [
  { lat = 49.999, lon = -1.002 },
  { lat = 49.999, lon = -0.998 },
  { lat = 50.002, lon = -0.998 },
  { lat = 50.002, lon = -1.002 },
]

[tack]
timeout_s = 30
exploration = 0.3
procedures = ["BasicTack", "BasicJibe"]
"#;

fn invalid(text: &str) -> Vec<Problem> {
    match Mission::from_toml_str(text, "bad.toml") {
        Err(e @ MissionError::Invalid { .. }) => {
            assert!(
                e.to_string().starts_with("bad.toml: invalid mission:"),
                "{e}"
            );
            e.problems().to_vec()
        }
        Err(e) => panic!("not a validation error: {e}"),
        Ok(_) => panic!("accepted"),
    }
}

fn has(problems: &[Problem], place: &str, why: &str) -> bool {
    problems
        .iter()
        .any(|p| p.place == place && p.why.contains(why))
}

#[test]
fn good_mission_parses_with_defaults() {
    let m = Mission::from_toml_str(GOOD, "good.toml").expect("valid");
    assert_eq!(m.name(), "test");
    assert_eq!(m.tasks().len(), 3);
    match &m.tasks()[1] {
        TaskSpec::KeepStation {
            linger,
            radius,
            wind_angle,
            ..
        } => {
            assert_eq!((*linger, *radius, *wind_angle), (60.0, 5.0, 75.0));
        }
        other => panic!("{other:?}"),
    }
    assert_eq!(m.task_index("first"), Some(0));
    let a = m.waypoint_local("A").expect("A");
    let b = m.waypoint_local("B").expect("B");
    assert!((a.distance_to(b) - 111.2).abs() < 0.5);
    assert!((a.bearing_to(b) - 0.0).abs() < 1e-6);
    assert_eq!(m.tack().and_then(|t| t.timeout_s), Some(30.0));
}

#[test]
fn unknown_waypoint_is_named_with_its_place() {
    let p = invalid(&GOOD.replace("waypoint = \"B\"", "waypoint = \"C\""));
    assert!(
        has(&p, "tasks[1].waypoint", "unknown waypoint `C`"),
        "{p:?}"
    );
}

#[test]
fn coordinates_out_of_range_or_nan() {
    let p = invalid(&GOOD.replace("lat = 50.001", "lat = 91.0"));
    assert!(has(&p, "waypoints.B.lat", "not within [-90, 90]"), "{p:?}");
    let p = invalid(&GOOD.replace("lon = -1.0 }\nB", "lon = nan }\nB"));
    assert!(
        has(&p, "waypoints.A.lon", "not within [-180, 180]"),
        "{p:?}"
    );
    let p = invalid(&GOOD.replace("lat = 50.001", "lat = 5.001"));
    assert!(has(&p, "waypoints.B", "typing error"), "{p:?}");
}

#[test]
fn empty_task_list() {
    let text = r#"
accept_radius = 2.0
tasks = []
[waypoints]
A = { lat = 50.0, lon = -1.0 }
"#;
    let p = invalid(text);
    assert!(has(&p, "tasks", "empty"), "{p:?}");
}

#[test]
fn zone_of_two_points_and_negative_margin() {
    let text = GOOD.replace(
        "  { lat = 50.002, lon = -0.998 },\n  { lat = 50.002, lon = -1.002 },\n",
        "",
    );
    let p = invalid(&text);
    assert!(
        has(&p, "safety_zone.points", "at least 3 points, not 2"),
        "{p:?}"
    );
    let p = invalid(&GOOD.replace("margin = 5", "margin = -1"));
    assert!(has(&p, "safety_zone.margin", "within [0, 1000]"), "{p:?}");
}

#[test]
fn zone_too_small_or_crossed() {
    let p = invalid(&GOOD.replace("margin = 5", "margin = 80"));
    assert!(has(&p, "safety_zone.points", "centroid"), "{p:?}");
    let crossed = GOOD.replace(
        "  { lat = 50.002, lon = -0.998 },\n  { lat = 50.002, lon = -1.002 },\n",
        "  { lat = 50.002, lon = -1.002 },\n  { lat = 50.002, lon = -0.998 },\n",
    );
    let p = invalid(&crossed);
    assert!(has(&p, "safety_zone.points", "simple polygon"), "{p:?}");
}

#[test]
fn negative_radius() {
    let p = invalid(&GOOD.replace("linger = 60", "linger = 60\nradius = -5"));
    assert!(
        has(&p, "tasks[1].radius", "must be within (0, 1000]"),
        "{p:?}"
    );
    let p = invalid(&GOOD.replace("accept_radius = 2.0", "accept_radius = -2.0"));
    assert!(
        has(&p, "accept_radius", "must be within (0, 1000]"),
        "{p:?}"
    );
}

/// The mission's `GOOD` with the text `from` replaced by `to` (which must be there).
fn edit(from: &str, to: &str) -> String {
    assert!(GOOD.contains(from), "{from}");
    GOOD.replacen(from, to, 1)
}

#[test]
fn every_numeric_key_refuses_every_value_outside_its_range() {
    type Make = fn(&str) -> String;
    let keys: [(&str, Make, Bounds); 16] = [
        (
            "accept_radius",
            |v| edit("accept_radius = 2.0", &format!("accept_radius = {v}")),
            DISTANCE_M,
        ),
        (
            "tasks[0].accept_radius",
            |v| {
                edit(
                    "label = \"first\"",
                    &format!("label = \"first\"\naccept_radius = {v}"),
                )
            },
            DISTANCE_M,
        ),
        (
            "tasks[1].linger",
            |v| edit("linger = 60", &format!("linger = {v}")),
            TIME_S,
        ),
        (
            "tasks[1].radius",
            |v| edit("linger = 60", &format!("linger = 60\nradius = {v}")),
            DISTANCE_M,
        ),
        (
            "tasks[1].wind_angle",
            |v| edit("linger = 60", &format!("linger = 60\nwind_angle = {v}")),
            Bounds::closed(30.0, 150.0),
        ),
        (
            "tasks[2].seconds",
            |v| edit("seconds = 30", &format!("seconds = {v}")),
            TIME_S,
        ),
        (
            "safety_zone.margin",
            |v| edit("margin = 5", &format!("margin = {v}")),
            Bounds::closed(0.0, 1000.0),
        ),
        (
            "tack.timeout_s",
            |v| edit("timeout_s = 30", &format!("timeout_s = {v}")),
            Bounds::closed(1.0, 600.0),
        ),
        (
            "tack.exploration",
            |v| edit("exploration = 0.3", &format!("exploration = {v}")),
            Bounds::closed(0.0, 1.0),
        ),
        (
            "obstacles[0].radius",
            |v| format!("{GOOD}\n[[obstacles]]\nlat = 50.0005\nlon = -1.0\nradius = {v}\n"),
            DISTANCE_M,
        ),
        (
            "start.heading",
            |v| format!("{GOOD}\n[start]\nlat = 50.0\nlon = -1.0\nheading = {v}\n"),
            Bounds::below(0.0, 360.0),
        ),
        (
            "navigation.beating_angle",
            |v| format!("{GOOD}\n[navigation]\nbeating_angle = {v}\n"),
            Bounds::open(20.0, 90.0),
        ),
        (
            "navigation.tack_voting_radius",
            |v| format!("{GOOD}\n[navigation]\ntack_voting_radius = {v}\n"),
            Bounds::closed(0.0, 1000.0),
        ),
        (
            "navigation.tack_vote_fraction",
            |v| format!("{GOOD}\n[navigation]\ntack_vote_fraction = {v}\n"),
            Bounds::above(0.5, 1.0),
        ),
        (
            "navigation.min_tack_interval_s",
            |v| format!("{GOOD}\n[navigation]\nmin_tack_interval_s = {v}\n"),
            Bounds::closed(0.0, 600.0),
        ),
        (
            "navigation.tack_hysteresis",
            |v| format!("{GOOD}\n[navigation]\ntack_hysteresis = {v}\n"),
            Bounds::below(0.0, 50.0),
        ),
    ];
    let family = sailing::testkit::family(&[
        "1", "0.75", "2", "25", "100", "359.9", "360", "601", "1001", "86400",
    ]);
    for (place, make, bounds) in keys {
        for &value in &family {
            let x: f64 = value.parse().expect("number");
            match Mission::from_toml_str(&make(value), "bad.toml") {
                Ok(_) => assert!(bounds.contains(x), "{place} = {value} accepted"),
                Err(e @ MissionError::Invalid { .. }) => {
                    let here = e.problems().iter().any(|p| p.place == place);
                    assert_eq!(here, !bounds.contains(x), "{place} = {value}: {e}");
                }
                Err(e) => assert!(!bounds.contains(x), "{place} = {value}: {e}"),
            }
        }
    }
}

#[test]
fn the_named_absurd_values_are_refused() {
    let p = invalid(&edit("accept_radius = 2.0", "accept_radius = 1e300"));
    assert!(
        has(&p, "accept_radius", "must be within (0, 1000], not 1e300"),
        "{p:?}"
    );
    let p = invalid(&edit("timeout_s = 30", "timeout_s = 1e-300"));
    assert!(
        has(&p, "tack.timeout_s", "must be within [1, 600], not 1e-300"),
        "{p:?}"
    );
    let p = invalid(&format!("{GOOD}\n[navigation]\ntack_vote_samples = 0\n"));
    assert!(
        has(&p, "navigation.tack_vote_samples", "1..=10000"),
        "{p:?}"
    );
    let many: String = (0..=MAX_ITEMS)
        .map(|i| format!("\n[[tasks]]\nkind = \"to_waypoint\"\nwaypoint = \"A\"\n# {i}\n"))
        .collect();
    let p = invalid(&format!("{GOOD}{many}"));
    assert!(has(&p, "tasks", "at most 1000 entries"), "{p:?}");
}

/// A mission of two marks 100 m apart (south to north) at `lat`, `lon`.
fn pair_at(lat: f64, lon: f64) -> String {
    let north = (lat + 100.0 / 111_195.0).min(90.0);
    format!(
        "accept_radius = 2.0\n[waypoints]\nA = {{ lat = {lat:?}, lon = {lon:?} }}\n\
         B = {{ lat = {north:?}, lon = {lon:?} }}\n[[tasks]]\nkind = \"to_waypoint\"\n\
         waypoint = \"B\"\n"
    )
}

#[test]
fn missions_near_the_poles_are_refused() {
    for lat in [-90.0, -89.99, -85.0, -80.01, 80.0001, 85.0, 89.0, 89.999] {
        let p = invalid(&pair_at(lat, 10.0));
        assert!(has(&p, "waypoints.A.lat", "near a pole"), "{lat}: {p:?}");
    }
    for lat in [-80.0, -60.0, -1.0, 0.0, 45.0, 79.99] {
        for lon in [-180.0, -1.0, 0.0, 179.9999, 180.0] {
            Mission::from_toml_str(&pair_at(lat, lon), "ok.toml")
                .unwrap_or_else(|e| panic!("{lat}, {lon}: {e}"));
        }
    }
    // Every kind of point is held to the bound, not only the marks.
    let text = format!("{GOOD}\n[start]\nlat = 81.0\nlon = -1.0\nheading = 0\n");
    assert!(has(&invalid(&text), "start.lat", "near a pole"));
    let text = format!("{GOOD}\n[[obstacles]]\nlat = -85.0\nlon = -1.0\nradius = 1\n");
    assert!(has(&invalid(&text), "obstacles[0].lat", "near a pole"));
}

/// The point `d` metres from `p` along the great circle of initial bearing `bearing`.
fn destination(p: LatLon, bearing: f64, d: f64) -> LatLon {
    let (lat, lon, b) = (p.lat.to_radians(), p.lon.to_radians(), bearing.to_radians());
    let a = d / sailing::geo::EARTH_RADIUS_M;
    let lat2 = (lat.sin() * a.cos() + lat.cos() * a.sin() * b.cos()).asin();
    let lon2 = lon + (b.sin() * a.sin() * lat.cos()).atan2(a.cos() - lat.sin() * lat2.sin());
    LatLon::new(lat2.to_degrees(), sailing::wrap_180(lon2.to_degrees()))
}

/// The flat frame centred at `lat`, `lon` against the sphere, to points `MAX_EXTENT_M`
/// away in eight directions: the largest relative error of the distance and the largest
/// error of the bearing, degrees.
fn frame_errors(lat: f64, lon: f64) -> (f64, f64) {
    let o = LatLon::new(lat, lon);
    let frame = LocalFrame::new(o);
    (0..8).fold((0.0, 0.0), |(dist, bearing), k| {
        let b = 45.0 * f64::from(k);
        let p = frame.to_local(destination(o, b, MAX_EXTENT_M));
        let d = (p.distance_to(Point::default()) - MAX_EXTENT_M).abs() / MAX_EXTENT_M;
        let e = sailing::signed_difference(Point::default().bearing_to(p), b).abs();
        (f64::max(dist, d), f64::max(bearing, e))
    })
}

#[test]
fn the_latitude_bound_keeps_the_flat_frame_true() {
    // Within the bound, over a whole mission's extent, the frame is good to 1 % and 1
    // degree, across the antimeridian too; towards the pole it is not.
    for lat in [-80.0, -45.0, 0.0, 30.0, 60.0, 80.0] {
        for lon in [-180.0, -179.95, 0.0, 179.95] {
            let (d, b) = frame_errors(lat, lon);
            assert!(
                d < 0.01 && b < 1.0,
                "{lat}, {lon}: {:.2} %, {b:.2} deg",
                d * 100.0
            );
        }
    }
    let (d, b) = frame_errors(89.0, 0.0);
    assert!(d > 0.03 && b > 5.0, "{:.2} %, {b:.2} deg", d * 100.0);
}

#[test]
fn a_mission_across_the_antimeridian_sails_the_short_way() {
    let text = "accept_radius = 2.0\n[waypoints]\nW = { lat = -16.5, lon = 179.9995 }\n\
                E = { lat = -16.5, lon = -179.9995 }\n[[tasks]]\nkind = \"to_waypoint\"\n\
                waypoint = \"E\"\n";
    let m = Mission::from_toml_str(text, "fiji.toml").expect("across the antimeridian");
    let (w, e) = (
        m.waypoint_local("W").expect("W"),
        m.waypoint_local("E").expect("E"),
    );
    let want = 0.001 * 111_195.0 * 16.5f64.to_radians().cos();
    assert!(
        (w.distance_to(e) - want).abs() < 0.5,
        "{}",
        w.distance_to(e)
    );
    assert!((w.bearing_to(e) - 90.0).abs() < 0.1, "E is east of W");
}

#[test]
fn unknown_or_duplicate_label() {
    let p = invalid(&GOOD.replace("jump_to = \"first\"", "jump_to = \"nowhere\""));
    assert!(
        has(&p, "tasks[2].jump_to", "unknown label `nowhere`"),
        "{p:?}"
    );
    let p = invalid(&GOOD.replace("linger = 60", "linger = 60\nlabel = \"first\""));
    assert!(has(&p, "tasks[1].label", "earlier task"), "{p:?}");
}

#[test]
fn tack_overrides_are_checked() {
    let p = invalid(&GOOD.replace("exploration = 0.3", "exploration = 1.5"));
    assert!(has(&p, "tack.exploration", "[0, 1]"), "{p:?}");
    let p = invalid(&GOOD.replace("\"BasicJibe\"]", "\"BasicTack\"]"));
    assert!(has(&p, "tack.procedures[1]", "twice"), "{p:?}");
    let p = invalid(&GOOD.replace("\"BasicJibe\"]", "\"BasicJive\"]"));
    assert!(
        has(
            &p,
            "tack.procedures[1]",
            "unknown tack procedure `BasicJive`"
        ),
        "{p:?}"
    );
}

#[test]
fn several_problems_are_all_reported() {
    let text = GOOD
        .replace("waypoint = \"A\"", "waypoint = \"Z\"")
        .replace("seconds = 30", "seconds = -30");
    let p = invalid(&text);
    assert!(has(&p, "tasks[0].waypoint", "unknown"), "{p:?}");
    assert!(has(&p, "tasks[2].seconds", "within (0, 604800]"), "{p:?}");
}

#[test]
fn unknown_keys_and_kinds_are_refused_by_the_parser() {
    for (text, needle) in [
        (
            GOOD.replace("linger = 60", "linger = 60\nlingr = 3"),
            "lingr",
        ),
        (
            GOOD.replace("kind = \"keep_station\"", "kind = \"keep_stations\""),
            "keep_stations",
        ),
        (GOOD.replace("name = \"test\"", "nme = \"test\""), "nme"),
    ] {
        match Mission::from_toml_str(&text, "bad.toml") {
            Err(e @ MissionError::Parse { .. }) => {
                let s = e.to_string();
                assert!(s.starts_with("bad.toml: ") && s.contains(needle), "{s}");
            }
            other => panic!("{other:?}"),
        }
    }
}

/// The repository's mission directory.
pub(crate) fn missions_dir() -> std::path::PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../assets/missions")
}

#[test]
fn every_mission_in_the_assets_loads() {
    let mut names = Vec::new();
    for entry in std::fs::read_dir(missions_dir()).expect("assets/missions") {
        let path = entry.expect("entry").path();
        if path.extension().is_some_and(|e| e == "toml") {
            let m = Mission::load(&path).unwrap_or_else(|e| panic!("{e}"));
            assert!(
                m.start().is_some(),
                "{}: the simulator needs a start",
                m.source()
            );
            names.push(m.name().to_string());
        }
    }
    names.sort();
    for want in [
        "obstacle",
        "paper-trial",
        "safety-zone",
        "station-keeping",
        "timer",
        "triangle",
    ] {
        assert!(
            names.iter().any(|n| n == want),
            "{want} missing from {names:?}"
        );
    }
}

#[test]
fn the_paper_trial_is_the_papers() {
    let m = Mission::load(missions_dir().join("paper-trial.toml")).expect("paper trial");
    assert_eq!(m.accept_radius(), 1.5);
    let a = m.waypoint_local("A").expect("A");
    let b = m.waypoint_local("B").expect("B");
    assert!(
        (a.distance_to(b) - 20.0).abs() < 0.05,
        "{}",
        a.distance_to(b)
    );
    assert!(
        a.bearing_to(b).min(360.0 - a.bearing_to(b)) < 0.5,
        "B due north of A"
    );
    let t = m.tack().expect("[tack]");
    assert_eq!(t.timeout_s, Some(30.0));
    assert_eq!(t.exploration, Some(0.3));
    // The procedure list is the boat's; eval's `paper` row sails the paper's four.
    assert_eq!(t.procedures, None);
}

#[test]
fn load_names_the_file() {
    match Mission::load("/nonexistent/mission.toml") {
        Err(e @ MissionError::Io { .. }) => {
            assert!(
                e.to_string().starts_with("/nonexistent/mission.toml: "),
                "{e}"
            )
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn every_mission_in_the_assets_writes_as_toml_and_reads_back_the_same() {
    for entry in std::fs::read_dir(missions_dir()).expect("assets/missions") {
        let path = entry.expect("entry").path();
        if path.extension().is_none_or(|x| x != "toml") {
            continue;
        }
        let m = Mission::load(&path).expect("a shipped mission loads");
        let text = m.to_toml_string().expect("writes");
        let back = Mission::from_toml_str(&text, m.source())
            .unwrap_or_else(|e| panic!("{}: {e}\n{text}", path.display()));
        assert_eq!(back, m, "{}\n{text}", path.display());
        assert_eq!(
            Mission::from_file(m.to_file(), m.source()).expect("valid"),
            m
        );
    }
}

#[test]
fn from_file_refuses_by_the_same_rules_as_the_toml_reader() {
    let m = Mission::from_toml_str(GOOD, "good.toml").expect("good");
    let mut file = m.to_file();
    file.accept_radius = -1.0;
    let e = Mission::from_file(file, "items").expect_err("refused");
    assert!(has(e.problems(), "accept_radius", "must be within"), "{e}");
    assert!(e.to_string().starts_with("items: invalid mission"), "{e}");
}
