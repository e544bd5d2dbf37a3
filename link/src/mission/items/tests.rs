//! The mapping's tests: families of random missions through the items and back, the shipped
//! missions, and every refusal with its item and MAV_MISSION_RESULT.

use std::collections::BTreeMap;
use std::path::Path;

use contract::mission::{
    DEFAULT_WIND_ANGLE_DEG, Mission, MissionFile, NavOverride, PROCEDURE_NAMES, SafetyZoneSpec,
    SimObstacle, Start, TackOverride, TaskSpec,
};
use proptest::prelude::*;
use sailing::geo::LatLon;

use super::*;
use crate::dialect::generated::{MavFrame, MavMissionResult, MavMissionType};

const MISSION: MavMissionType = MavMissionType::MAV_MISSION_TYPE_MISSION;
const FENCE: MavMissionType = MavMissionType::MAV_MISSION_TYPE_FENCE;

fn missions_dir() -> std::path::PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../assets/missions")
}

fn shipped() -> Vec<Mission> {
    let mut out = Vec::new();
    for entry in std::fs::read_dir(missions_dir()).expect("assets/missions") {
        let path = entry.expect("entry").path();
        if path.extension().is_some_and(|x| x == "toml") {
            out.push(Mission::load(&path).expect("a shipped mission loads"));
        }
    }
    assert!(out.len() >= 5, "the shipped missions: {}", out.len());
    out
}

const SIMPLE: &str = r#"
accept_radius = 2.5
[waypoints]
A = { lat = 50.9350000, lon = -1.3960000 }
B = { lat = 50.9351799, lon = -1.3960000 }
[[tasks]]
kind = "to_waypoint"
waypoint = "A"
[[tasks]]
kind = "keep_station"
waypoint = "B"
linger = 60
"#;

fn simple_items() -> MissionItems {
    to_items(&Mission::from_toml_str(SIMPLE, "simple.toml").expect("valid"))
}

fn refused(items: &MissionItems) -> ItemError {
    from_items(items, "test").expect_err("refused")
}

/// The item `k` of the MISSION list, changed by `edit`.
fn edited(k: usize, edit: impl FnOnce(&mut Item)) -> MissionItems {
    let mut items = simple_items();
    edit(&mut items.mission[k]);
    items
}

#[test]
fn a_simple_mission_is_home_its_tasks_and_its_settings() {
    let items = simple_items();
    let commands: Vec<u16> = items.mission.iter().map(|i| i.command).collect();
    assert_eq!(
        commands,
        [
            NAV_WAYPOINT,
            NAV_WAYPOINT,
            NAV_LOITER_TIME,
            WINDWARD_MISSION
        ]
    );
    let seqs: Vec<u16> = items.mission.iter().map(|i| i.seq).collect();
    assert_eq!(seqs, [0, 1, 2, 3]);
    let wp = items.mission[1];
    assert_eq!((wp.x, wp.y), (509_350_000, -13_960_000));
    assert_eq!(wp.frame, MavFrame::MAV_FRAME_GLOBAL_RELATIVE_ALT);
    assert_eq!(wp.params[1], 0.0, "no radius of its own: the mission's");
    assert_eq!(items.mission[2].params[0], 60.0, "linger");
    assert_eq!(
        items.mission[2].params[2], 5.0,
        "the default station radius"
    );
    assert_eq!(
        items.mission[3].params[0], 2.5,
        "the mission's acceptance radius"
    );
    assert!(items.mission[3].params[1].is_nan(), "no zone: no margin");
    assert!(items.fence.is_empty() && items.rally.is_empty());
    assert_eq!(items.task_seqs(), [1, 2]);
    assert_eq!(items.task_of_seq(2), Some(1));
    assert_eq!(items.task_of_seq(0), None, "home");
    assert_eq!(items.task_of_seq(3), None, "the settings");
}

#[test]
fn every_shipped_mission_goes_through_the_items_and_back() {
    for m in shipped() {
        let items = to_items(&m);
        let back = from_items(&items, m.source()).unwrap_or_else(|e| panic!("{}: {e}", m.source()));
        // What items carry comes back exactly; names and labels are the items' own.
        assert_eq!(to_items(&back), items, "{}", m.source());
        assert_eq!(back.tasks().len(), m.tasks().len());
        assert_eq!(back.accept_radius(), m.accept_radius());
        assert_eq!(back.safety_zone(), m.safety_zone());
        assert_eq!(back.obstacles(), m.obstacles());
        assert_eq!(back.start(), m.start());
        assert_eq!(back.tack(), m.tack());
        assert_eq!(back.navigation(), m.navigation());
        for (a, b) in m.tasks().iter().zip(back.tasks()) {
            assert_eq!(a.kind_name(), b.kind_name(), "{}", m.source());
        }
    }
}

#[test]
fn the_obstacle_mission_maps_its_alternative_and_its_timer() {
    let load = |name: &str| to_items(&Mission::load(missions_dir().join(name)).expect(name));
    let first = |items: &MissionItems, command: u16| {
        items.mission.iter().position(|i| i.command == command)
    };
    let items = load("obstacle.toml");
    let alt = first(&items, WINDWARD_OBSTACLE_ALTERNATIVE).expect("an alternative");
    assert_eq!(items.mission[alt - 1].command, NAV_WAYPOINT);
    assert!(first(&items, WINDWARD_SIM_OBSTACLE).is_some());
    let items = load("timer.toml");
    let t = &items.mission[first(&items, WINDWARD_START_TIMER).expect("a timer")];
    let target = t.params[1] as u16;
    assert!(
        items.task_seqs().contains(&target),
        "jumps to a task's item"
    );
}

// ---- families of random missions -------------------------------------------------------

/// A random mission as its generator writes it, in the items' own naming: marks `wp1`, ...
/// in order of first use, labels only on jump targets, `item<seq>`.
/// A `[tack]` table: timeout, exploration in hundredths, procedures by index.
type TackPlan = (Option<u32>, Option<u32>, Option<Vec<usize>>);
/// A `[navigation]` table's six fields, in whole units (the fraction in hundredths).
type NavPlan = [Option<u32>; 6];
/// An edit of an item, the result it must get and words of its message.
type Case = (
    usize,
    Box<dyn Fn(&mut Item)>,
    MavMissionResult,
    &'static str,
);

#[derive(Debug, Clone)]
struct Plan {
    base: (i32, i32),
    marks: Vec<(i32, i32)>,
    tasks: Vec<(u8, usize, usize, u32, u32, u32)>,
    zone: Option<(usize, u32, u32)>,
    obstacles: Vec<(i32, i32, u32)>,
    start: Option<(i32, i32, u32)>,
    tack: Option<TackPlan>,
    nav: NavPlan,
    accept: u32,
}

fn plan() -> impl Strategy<Value = Plan> {
    let base = (
        -700_000_000..700_000_000i32,
        -1_790_000_000..1_790_000_000i32,
    );
    let marks = prop::collection::vec((-50_000..50_000i32, -50_000..50_000i32), 2..6);
    let task = (
        0..4u8,
        0..6usize,
        0..6usize,
        1..4000u32,
        1..100_000u32,
        0..120u32,
    );
    let tasks = prop::collection::vec(task, 1..9);
    let zone = prop::option::of((3..9usize, 1000..10_000u32, 0..40u32));
    let obstacles =
        prop::collection::vec((-50_000..50_000i32, -50_000..50_000i32, 1..4000u32), 0..3);
    let start = prop::option::of((-50_000..50_000i32, -50_000..50_000i32, 0..720u32));
    let procs = Just((0..PROCEDURE_NAMES.len()).collect::<Vec<_>>())
        .prop_shuffle()
        .prop_flat_map(|v| (1..=v.len()).prop_map(move |n| v[..n].to_vec()));
    let tack = prop::option::of((
        prop::option::of(1..601u32),
        prop::option::of(0..101u32),
        prop::option::of(procs),
    ));
    let o = |r: std::ops::Range<u32>| prop::option::of(r);
    let nav = (
        o(21..90),
        o(0..21),
        o(0..601),
        o(0..1001),
        o(1..10_001),
        o(51..101),
    )
        .prop_map(|(a, b, c, d, e, f)| [a, b, c, d, e, f]);
    let layout = (base, marks, tasks, zone);
    (layout, obstacles, start, tack, nav, 1..4000u32).prop_map(
        |((base, marks, tasks, zone), obstacles, start, tack, nav, accept)| Plan {
            base,
            marks,
            tasks,
            zone,
            obstacles,
            start,
            tack,
            nav,
            accept,
        },
    )
}

fn at(base: (i32, i32), d: (i32, i32)) -> LatLon {
    LatLon::new(f64::from(base.0 + d.0) / 1e7, f64::from(base.1 + d.1) / 1e7)
}

/// The mission file of a plan, named as the items name things.
fn file_of(p: &Plan) -> MissionFile {
    let mut marks = p.marks.clone();
    marks.sort_unstable();
    marks.dedup();
    let mut names: Vec<(usize, String)> = Vec::new();
    let mut waypoints = BTreeMap::new();
    let mut name = |i: usize, waypoints: &mut BTreeMap<String, LatLon>| {
        let i = i % marks.len();
        if let Some((_, n)) = names.iter().find(|(k, _)| *k == i) {
            return n.clone();
        }
        let n = format!("wp{}", names.len() + 1);
        names.push((i, n.clone()));
        waypoints.insert(n.clone(), at(p.base, marks[i]));
        n
    };
    let quarter = |v: u32| f64::from(v) * 0.25;
    let mut tasks = Vec::new();
    let mut seqs = Vec::new();
    let mut seq = 1u16;
    for (i, &(kind, a, b, r, t, angle)) in p.tasks.iter().enumerate() {
        // The first task sails to a mark: a mission needs one.
        let kind = if i == 0 { kind % 2 } else { kind };
        seqs.push(seq);
        let radius = (r % 3 != 0).then(|| quarter(r));
        let task = match kind {
            0 => TaskSpec::ToWaypoint {
                waypoint: name(a, &mut waypoints),
                label: None,
                accept_radius: radius,
            },
            1 => TaskSpec::KeepStation {
                waypoint: name(a, &mut waypoints),
                label: None,
                linger: f64::from(t),
                radius: quarter(r),
                wind_angle: if angle % 4 == 0 {
                    DEFAULT_WIND_ANGLE_DEG
                } else {
                    30.0 + f64::from(angle)
                },
            },
            2 if marks.len() > 1 && a % marks.len() != b % marks.len() => {
                TaskSpec::ObstacleWaypoints {
                    normal: name(a, &mut waypoints),
                    alternative: name(b, &mut waypoints),
                    label: None,
                    accept_radius: radius,
                    detect_range: quarter(r.max(2) / 2),
                }
            }
            _ => TaskSpec::StartTimer {
                seconds: f64::from(t) * 0.5,
                jump_to: String::new(),
                label: None,
            },
        };
        seq += match &task {
            TaskSpec::ObstacleWaypoints { .. } => 2,
            TaskSpec::KeepStation { wind_angle, .. } if *wind_angle != DEFAULT_WIND_ANGLE_DEG => 2,
            _ => 1,
        };
        tasks.push(task);
    }
    let n = tasks.len();
    for i in 0..n {
        if let TaskSpec::StartTimer { .. } = tasks[i] {
            let target = p.tasks[i].1 % n;
            let label = format!("item{}", seqs[target]);
            if let TaskSpec::StartTimer { jump_to, .. } = &mut tasks[i] {
                *jump_to = label.clone();
            }
            match &mut tasks[target] {
                TaskSpec::ToWaypoint { label: l, .. }
                | TaskSpec::KeepStation { label: l, .. }
                | TaskSpec::ObstacleWaypoints { label: l, .. }
                | TaskSpec::StartTimer { label: l, .. } => *l = Some(label),
            }
        }
    }
    let safety_zone = p.zone.map(|(corners, size, margin)| {
        // Round in metres, not in degrees: a degree of longitude shrinks with the latitude,
        // and a zone squashed by it can be too narrow for its margin (the validator refuses it).
        let stretch = 1.0 / (f64::from(p.base.0) / 1e7).to_radians().cos();
        let points = (0..corners)
            .map(|k| {
                let a = std::f64::consts::TAU * k as f64 / corners as f64;
                let d = f64::from(size) * 10.0;
                at(
                    p.base,
                    ((d * a.cos()) as i32, (d * a.sin() * stretch) as i32),
                )
            })
            .collect();
        SafetyZoneSpec {
            points,
            margin: f64::from(margin) * 0.5,
        }
    });
    let tack = p
        .tack
        .as_ref()
        .map(|(timeout, explore, procs)| TackOverride {
            timeout_s: timeout.map(f64::from),
            exploration: explore.map(|e| f64::from(e) / 100.0),
            procedures: procs.as_ref().map(|list| {
                list.iter()
                    .map(|i| PROCEDURE_NAMES[*i].to_string())
                    .collect()
            }),
        });
    let [beat, hyst, interval, vote_r, samples, fraction] = p.nav;
    let navigation = NavOverride {
        beating_angle: beat.map(f64::from),
        tack_hysteresis: hyst.map(f64::from),
        min_tack_interval_s: interval.map(f64::from),
        tack_voting_radius: vote_r.map(f64::from),
        tack_vote_samples: samples.map(|s| s as usize),
        tack_vote_fraction: fraction.map(|f| f64::from(f) / 100.0),
    };
    MissionFile {
        name: None,
        description: None,
        accept_radius: quarter(p.accept),
        waypoints,
        tasks,
        safety_zone,
        obstacles: p
            .obstacles
            .iter()
            .map(|&(x, y, r)| {
                let c = at(p.base, (x, y));
                SimObstacle {
                    lat: c.lat,
                    lon: c.lon,
                    radius: quarter(r),
                }
            })
            .collect(),
        start: p.start.map(|(x, y, h)| {
            let c = at(p.base, (x, y));
            Start {
                lat: c.lat,
                lon: c.lon,
                heading: f64::from(h) * 0.5,
            }
        }),
        tack,
        navigation: (navigation != NavOverride::default()).then_some(navigation),
    }
}

proptest! {
    #[test]
    fn random_missions_come_back_the_same_through_the_items(p in plan()) {
        let mission = Mission::from_file(file_of(&p), "random")
            .unwrap_or_else(|e| panic!("the generator made an invalid mission: {e}"));
        let items = to_items(&mission);
        let back = from_items(&items, "random").map_err(|e| TestCaseError::fail(e.to_string()))?;
        prop_assert_eq!(back, mission);
    }

    #[test]
    fn any_command_outside_the_mapping_is_refused_unsupported_with_its_item(
        command in 0..u16::MAX,
        k in 1..3usize,
    ) {
        let known = [
            NAV_WAYPOINT, NAV_LOITER_UNLIM, NAV_LOITER_TIME, WINDWARD_MISSION, WINDWARD_TACK,
            WINDWARD_PROCEDURES, WINDWARD_NAVIGATION, WINDWARD_TACK_VOTE, WINDWARD_STATION,
            WINDWARD_START_TIMER, WINDWARD_OBSTACLE_ALTERNATIVE, WINDWARD_SIM_OBSTACLE,
            WINDWARD_SIM_START,
        ];
        prop_assume!(!known.contains(&command));
        let e = refused(&edited(k, |i| i.command = command));
        prop_assert_eq!(e.result, MavMissionResult::MAV_MISSION_UNSUPPORTED);
        prop_assert_eq!(e.seq, Some(k as u16));
        prop_assert_eq!(e.mission_type, MISSION);
    }
}

// ---- refusals ---------------------------------------------------------------------------

#[test]
fn a_position_in_a_local_frame_is_an_unsupported_frame() {
    let e = refused(&edited(1, |i| i.frame = MavFrame::MAV_FRAME_LOCAL_NED));
    assert_eq!(e.result, MavMissionResult::MAV_MISSION_UNSUPPORTED_FRAME);
    assert_eq!(e.seq, Some(1));
    assert!(e.to_string().starts_with("MISSION item 1: frame"), "{e}");
    // Every global frame is a position; home (item 0) is not read at all.
    #[allow(deprecated)]
    let global = MavFrame::MAV_FRAME_GLOBAL_INT;
    assert!(from_items(&edited(1, |i| i.frame = global), "t").is_ok());
    assert!(from_items(&edited(0, |i| i.frame = MavFrame::MAV_FRAME_LOCAL_NED), "t").is_ok());
}

#[test]
fn bad_params_are_named_by_their_number() {
    let cases: [Case; 6] = [
        (
            1,
            Box::new(|i| i.params[0] = 3.0),
            MavMissionResult::MAV_MISSION_INVALID_PARAM1,
            "hold time",
        ),
        (
            1,
            Box::new(|i| i.params[1] = -2.0),
            MavMissionResult::MAV_MISSION_INVALID_PARAM2,
            "acceptance radius",
        ),
        (
            2,
            Box::new(|i| i.params[0] = f32::NAN),
            MavMissionResult::MAV_MISSION_INVALID_PARAM1,
            "linger",
        ),
        (
            2,
            Box::new(|i| i.params[0] = 1e7),
            MavMissionResult::MAV_MISSION_INVALID_PARAM1,
            "linger",
        ),
        (
            1,
            Box::new(|i| i.x = 950_000_000),
            MavMissionResult::MAV_MISSION_INVALID_PARAM5_X,
            "latitude",
        ),
        (
            3,
            Box::new(|i| i.params[0] = 0.0),
            MavMissionResult::MAV_MISSION_INVALID_PARAM1,
            "acceptance radius",
        ),
    ];
    for (k, edit, result, words) in cases {
        let e = refused(&edited(k, edit));
        assert_eq!(e.result, result, "{e}");
        assert_eq!(e.seq, Some(k as u16), "{e}");
        assert!(e.message.contains(words), "{e}");
    }
}

#[test]
fn a_longitude_beyond_the_mission_extent_is_param6() {
    // The far mark moves the centre: the first mark found too far is named, by its item.
    let e = refused(&edited(2, |i| i.y += 10_000_000));
    assert!(matches!(e.seq, Some(1 | 2)), "{e}");
    assert_eq!(e.result, MavMissionResult::MAV_MISSION_INVALID, "{e}");
    assert!(e.message.contains("km"), "{e}");
    let e = refused(&edited(2, |i| i.y = 1_900_000_000));
    assert_eq!(
        e.result,
        MavMissionResult::MAV_MISSION_INVALID_PARAM6_Y,
        "{e}"
    );
}

#[test]
fn a_modifier_out_of_place_or_a_setting_twice_is_invalid() {
    let mut items = simple_items();
    items
        .mission
        .insert(1, Item::new(MISSION, WINDWARD_STATION).with(1, 60.0));
    let items = MissionItems {
        mission: numbered(items.mission),
        ..items
    };
    let e = refused(&items);
    assert_eq!(
        (e.seq, e.result),
        (Some(1), MavMissionResult::MAV_MISSION_INVALID),
        "{e}"
    );
    assert!(e.message.contains("must follow the NAV_LOITER_TIME"), "{e}");

    let mut items = simple_items();
    items
        .mission
        .push(Item::new(MISSION, WINDWARD_MISSION).with(1, 3.0));
    let items = MissionItems {
        mission: numbered(items.mission),
        ..items
    };
    let e = refused(&items);
    assert_eq!(e.seq, Some(4), "{e}");
    assert!(e.message.contains("given twice (first as item 3)"), "{e}");
}

#[test]
fn wrong_numbering_or_list_is_refused() {
    let e = refused(&edited(2, |i| i.seq = 7));
    assert_eq!(e.result, MavMissionResult::MAV_MISSION_INVALID_SEQUENCE);
    let e = refused(&edited(2, |i| i.mission_type = FENCE));
    assert_eq!(
        (e.seq, e.result),
        (Some(2), MavMissionResult::MAV_MISSION_INVALID)
    );
    let e = refused(&MissionItems::default());
    assert_eq!(
        (e.seq, e.result),
        (None, MavMissionResult::MAV_MISSION_INVALID)
    );
    // Home alone: the mission's own validation says there is no task.
    let mut items = simple_items();
    items.mission.truncate(1);
    let e = refused(&items);
    assert!(
        e.message
            .contains("at least one waypoint is needed (and 1 more)"),
        "{e}"
    );
}

#[test]
fn a_timer_must_jump_to_the_start_of_a_task() {
    let text =
        format!("{SIMPLE}\n[[tasks]]\nkind = \"start_timer\"\nseconds = 9\njump_to = \"x\"\n")
            .replace(
                "kind = \"to_waypoint\"\nwaypoint = \"A\"",
                "kind = \"to_waypoint\"\nwaypoint = \"A\"\nlabel = \"x\"",
            );
    let m = Mission::from_toml_str(&text, "t.toml").expect("valid");
    let items = to_items(&m);
    assert_eq!(items.mission[3].command, WINDWARD_START_TIMER);
    assert_eq!(items.mission[3].params[1], 1.0, "jumps to item 1");
    let back = from_items(&items, "t").expect("valid");
    assert_eq!(back.tasks()[0].label(), Some("item1"));
    for target in [0.0, 4.0, 99.0, 1.5, -1.0] {
        let mut bad = items.clone();
        bad.mission[3].params[1] = target;
        let e = refused(&bad);
        assert_eq!(
            (e.seq, e.result),
            (Some(3), MavMissionResult::MAV_MISSION_INVALID_PARAM2),
            "{target}: {e}"
        );
    }
}

#[test]
fn loiter_unlimited_is_a_station_kept_for_a_week() {
    let items = edited(2, |i| {
        i.command = NAV_LOITER_UNLIM;
        i.params = [0.0, 0.0, -8.0, f32::NAN];
    });
    let m = from_items(&items, "t").expect("valid");
    match &m.tasks()[1] {
        TaskSpec::KeepStation { linger, radius, .. } => {
            assert_eq!(*linger, contract::mission::TIME_S.hi());
            assert_eq!(*radius, 8.0, "counter-clockwise is a radius all the same");
        }
        t => panic!("{t:?}"),
    }
}

#[test]
fn the_safety_zone_is_the_fence_polygon_and_nothing_else() {
    let m = Mission::load(missions_dir().join("safety-zone.toml")).expect("safety-zone.toml");
    let items = to_items(&m);
    let n = items.fence.len();
    assert!(n >= 3);
    assert!(
        items
            .fence
            .iter()
            .all(|i| i.command == FENCE_POLYGON_INCLUSION
                && i.params[0] == n as f32
                && i.mission_type == FENCE)
    );
    let margin = items
        .mission
        .iter()
        .find(|i| i.command == WINDWARD_MISSION)
        .expect("settings");
    assert_eq!(
        f64::from(margin.params[1]),
        m.safety_zone().expect("zone").margin
    );

    let mut circle = items.clone();
    circle.fence[1].command =
        crate::dialect::generated::MavCmd::MAV_CMD_NAV_FENCE_CIRCLE_EXCLUSION as u16;
    let e = refused(&circle);
    assert_eq!(
        (e.mission_type, e.seq, e.result),
        (FENCE, Some(1), MavMissionResult::MAV_MISSION_UNSUPPORTED),
        "{e}"
    );
    assert!(e.message.contains("one inclusion polygon"), "{e}");

    let mut count = items.clone();
    count.fence[0].params[0] = 3.0 + n as f32;
    let e = refused(&count);
    assert_eq!(
        (e.seq, e.result),
        (Some(0), MavMissionResult::MAV_MISSION_INVALID_PARAM1),
        "{e}"
    );

    let mut crossed = items.clone();
    crossed.fence.swap(0, 1);
    let crossed = MissionItems {
        fence: numbered(crossed.fence),
        ..crossed
    };
    if n >= 4 {
        let e = refused(&crossed);
        assert_eq!((e.mission_type, e.seq), (FENCE, Some(0)), "{e}");
        assert!(e.message.contains("cross"), "{e}");
    }
}

#[test]
fn rally_points_are_refused() {
    let mut items = simple_items();
    items.rally.push(Item::at(
        MavMissionType::MAV_MISSION_TYPE_RALLY,
        crate::dialect::generated::MavCmd::MAV_CMD_NAV_RALLY_POINT as u16,
        LatLon::new(50.0, -1.0),
    ));
    let e = refused(&items);
    assert_eq!(e.result, MavMissionResult::MAV_MISSION_UNSUPPORTED);
    assert!(e.to_string().starts_with("RALLY item 0"), "{e}");
}

#[test]
fn a_plan_of_standard_items_only_takes_the_defaults() {
    let mut items = simple_items();
    items.mission.truncate(3);
    let m = from_items(&items, "qgc.plan").expect("valid");
    assert_eq!(m.accept_radius(), read::DEFAULT_ACCEPT_RADIUS_M);
    assert_eq!(m.name(), "qgc");
    assert_eq!(m.waypoints().len(), 2);
}

#[test]
fn item_and_message_convert_both_ways() {
    let item = simple_items().mission[2];
    let msg = item.to_message(1, 1);
    assert_eq!(
        (msg.target_system, msg.seq, msg.command),
        (1, 2, NAV_LOITER_TIME)
    );
    assert_eq!(Item::from(&msg), item);
}
