//! Missions sailed by the whole autopilot on the simulated boat.

use autopilot::eval::station::{Station, sail_station};
use autopilot::helm::Strategy;
use autopilot::helm::procedure::{ProcedureId, paper_list};
use autopilot::navigation::events::NavEvent;
use autopilot::sim::{self, Sail};
use windward_tests::{asset, data, opts, setup, setup_paths};

#[test]
fn same_scenario_mission_and_seed_give_the_same_run_bit_for_bit() {
    let s = setup("light-chop", "paper-trial");
    for strategy in [Strategy::Paper, s.boat.tack.strategy] {
        let o = |seed| sim::SimOptions {
            strategy,
            ..opts(seed, 300.0)
        };
        let a = sim::run(&s, &o(7)).expect("run");
        let b = sim::run(&s, &o(7)).expect("run");
        let ja = serde_json::to_string(&a).expect("json");
        let jb = serde_json::to_string(&b).expect("json");
        assert_eq!(ja, jb, "{strategy:?}");
        // Bit for bit, down to the final position.
        assert_eq!(a.final_state.x.to_bits(), b.final_state.x.to_bits());
        assert!(a.tack_orders.count > 0, "no tack in 300 s: {}", a.summary());
        let c = sim::run(&s, &o(8)).expect("run");
        assert_ne!(a.final_state.x.to_bits(), c.final_state.x.to_bits());
    }
}

#[test]
fn the_papers_mission_is_sailed_in_medium_flat() {
    let r = sim::run(&setup("medium-flat", "paper-trial"), &opts(1, 600.0)).expect("run");
    let a = r.marks_reached.iter().filter(|m| m.name == "A").count();
    let b = r.marks_reached.iter().filter(|m| m.name == "B").count();
    assert!(a >= 3 && b >= 3, "{}", r.summary());
    assert!(r.tack_orders.completed >= 5, "{}", r.summary());
    // At most the order the sail's end caught mid-tack.
    assert!(r.tack_orders.unfinished <= 1, "{}", r.summary());
}

/// Station keeping on the real physics: the boat shuttles on reaches on the windward side of
/// the mark and turns back through downwind where that way is no longer (navigation's
/// `keep_station`); a tack back upwind sometimes ends in irons and the boat drifts until the
/// helm falls back; the GPS wanders by about 1.5 m too. Measured over 5 seeds (seed: share of
/// the time inside 5 m, farthest) with the boat configuration's selector and list (the
/// paper's four, then SeaJibe): 0.86 / 9.0 m, 0.95 / 8.5 m, 0.84 / 7.3 m, 0.98 / 5.7 m,
/// 0.87 / 7.5 m; with the paper's selector over the same list, which waits out its timeouts:
/// 0.86 / 10.0 m, 0.89 / 8.5 m, 0.87 / 8.8 m, 0.96 / 6.2 m, 0.86 / 7.8 m (before the reaches
/// kept to windward: 0.69-0.82 and 0.60-0.83). The window opens 20 s after the first arrival
/// (`eval::station`; this test's own copy of the measure restarted it at every arrival).
#[test]
fn station_keeping_stays_inside_its_radius() {
    let s = setup("medium-flat", "station-keeping");
    let configured = s.boat.tack.strategy;
    for (strategy, farthest, share) in [(configured, 13.0, 0.85), (Strategy::Paper, 16.0, 0.8)] {
        let shares = station_keeping_shares(&s, &strategy, farthest);
        let mean = shares.iter().sum::<f64>() / shares.len() as f64;
        assert!(
            mean > share,
            "{strategy:?}: inside the 5 m radius {mean:.2} of the time: {shares:?}"
        );
    }
}

/// Per seed (1 to 5), the share of the time inside the station's 5 m from 20 s to 290 s
/// after reaching it (`eval::station`'s window), checking the boat never strays `farthest` m
/// or more.
fn station_keeping_shares(s: &sim::Setup, strategy: &Strategy, farthest: f64) -> Vec<f64> {
    let station = Station::of(s).expect("a station");
    (1..=5)
        .map(|seed| {
            let run = sail_station(s, &station, *strategy, seed).expect("sail");
            assert!(
                run.arrived_s.is_some(),
                "{strategy:?} seed {seed}: never reached the station"
            );
            assert!(
                run.farthest_m < farthest,
                "{strategy:?} seed {seed}: strayed {:.1} m",
                run.farthest_m
            );
            run.inside
        })
        .collect()
}

#[test]
fn an_obstacle_sends_the_boat_to_the_alternative_mark() {
    let s = setup("medium-flat", "obstacle");
    let mut sail = Sail::new(&s, &opts(2, 300.0)).expect("sail");
    let mut avoided = false;
    let mut reached = Vec::new();
    for _ in 0..3000 {
        let out = sail.step();
        for e in &out.nav.events {
            match e {
                NavEvent::ObstacleAvoided { .. } => avoided = true,
                NavEvent::MarkReached { name } => reached.push(name.clone()),
                _ => {}
            }
        }
    }
    assert!(avoided, "the obstacle was never seen");
    assert_eq!(
        reached.first().map(String::as_str),
        Some("ALT"),
        "{reached:?}"
    );
    assert!(!reached.iter().any(|m| m == "N"));
}

#[test]
fn the_safety_zone_brings_the_boat_back() {
    let s = setup("medium-flat", "safety-zone");
    let mut sail = Sail::new(&s, &opts(4, 400.0)).expect("sail");
    let (mut left, mut back) = (None, None);
    for _ in 0..4000 {
        let out = sail.step();
        for e in &out.nav.events {
            match e {
                NavEvent::LeftSafetyZone => left = left.or(Some(sail.truth().time)),
                NavEvent::ReenteredSafetyZone => back = back.or(Some(sail.truth().time)),
                _ => {}
            }
        }
    }
    let (l, b) = (left.expect("never outside"), back.expect("never came back"));
    assert!(b > l && b - l < 200.0, "left at {l}, back at {b}");
}

#[test]
fn basic_tack_succeeds_clearly_less_often_in_light_chop() {
    let rate = |scenario: &str| {
        let s = setup(scenario, "paper-trial");
        let (mut ok, mut all) = (0u32, 0u32);
        for seed in 1..=8 {
            let o = autopilot::sim::SimOptions {
                strategy: Strategy::Fixed(ProcedureId::from_name("BasicTack").expect("known")),
                ..opts(seed, 300.0)
            };
            let r = sim::run(&s, &o).expect("run");
            let p = &r.procedures[0];
            assert_eq!(p.name, "BasicTack");
            ok += p.successes;
            all += p.successes + p.failures;
        }
        assert!(all >= 8, "too few attempts in {scenario}: {all}");
        f64::from(ok) / f64::from(all)
    };
    let chop = rate("light-chop");
    let flat = rate("medium-flat");
    assert!(flat > 0.9, "medium-flat {flat:.2}");
    assert!(
        chop < flat - 0.25,
        "light-chop {chop:.2} vs medium-flat {flat:.2}"
    );
}

#[test]
fn scripted_sensor_faults_are_reported_and_the_boat_stays_safe() {
    let s = setup_paths(data("faults.toml"), asset("missions/paper-trial.toml"));
    let mut sail = Sail::new(&s, &opts(5, 600.0)).expect("sail");
    let mut raised = std::collections::BTreeSet::new();
    let mut cleared = std::collections::BTreeSet::new();
    let mut max_dist: f64 = 0.0;
    let mut marks_after = 0;
    for _ in 0..6000 {
        let out = sail.step();
        for f in &out.faults {
            match f {
                autopilot::pilot::health::FaultEvent::FaultRaised { sensor, .. } => {
                    raised.insert(sensor.name());
                }
                autopilot::pilot::health::FaultEvent::FaultCleared { sensor, .. } => {
                    cleared.insert(sensor.name());
                }
            }
        }
        let t = sail.truth();
        assert!(t.x.is_finite() && t.y.is_finite());
        max_dist = max_dist.max(t.x.hypot(t.y));
        if t.time > 450.0 {
            marks_after += out
                .nav
                .events
                .iter()
                .filter(|e| matches!(e, NavEvent::MarkReached { .. }))
                .count();
        }
    }
    for s in ["imu", "gps", "vane"] {
        assert!(raised.contains(s), "{s} fault not reported: {raised:?}");
        assert!(
            cleared.contains(s),
            "{s} recovery not reported: {cleared:?}"
        );
    }
    // A safe course: the boat never ran off, and it went back to work after the faults.
    assert!(max_dist < 80.0, "wandered {max_dist:.0} m from the course");
    assert!(marks_after > 0, "no mark reached after the faults cleared");
}

/// A fingerprint of a report's exact text ([`sailing::fingerprint::fnv1a64`]).
fn fingerprint(text: &str) -> u64 {
    sailing::fingerprint::fnv1a64(text.as_bytes())
}

/// The whole loop's results are pinned, not only repeatable: a refactor of the autopilot that
/// changes one decision fails here. A deliberate change updates the fingerprints (printed with
/// `--nocapture`) and the figures measured with it. x86-64 only (another libm may round a last
/// bit differently).
#[cfg(target_arch = "x86_64")]
#[test]
fn reports_match_their_recorded_fingerprints() {
    let s = setup("light-chop", "paper-trial");
    // Re-recorded when the navigation took the simulator's Earth radius (6,371,000 m, was
    // 6,371,008.8 m; `sailing::geo`): the same orders, procedures, outcomes and times; distances
    // moved by the radii's ratio (1.4e-6: 0.2 mm of 400 m sailed, under 6 um per tack).
    let recorded = [
        ("paper", 0xcee7_534d_599c_1767),
        // Re-recorded when the aging helm learned light air, credit after a cut and where
        // tacks fail (issue 15), and again when one failed tack at an alike speed stopped
        // the exploration of the others, the timeout followed the speed and a boat dead in
        // the water was cut (issue 15, closing the gap to the oracle), again when a jibe
        // taking over ran to the longest timeout and no tack was explored where an alike
        // tack's outcome is known, the jibe drawn as often as before (issue 15, light air),
        // and when the default list took SeaJibe fifth: the paper's, sailed over its four,
        // is unchanged; and when aging read the sea from the IMU's heave and presumed untried
        // tacks failed where `Hs / speed >= tack_sea_s` (issue 15, seasense): light-chop's
        // cold start jibes; and when the default list took SeaJibe fourth, before BasicJibe
        // (the jibe such a cold start sails first).
        ("config", 0xd8d9_4ee4_1bfd_d02a),
    ];
    // The paper's system sails the paper's four procedures (as eval's `paper` row does), the
    // configured one the boat's list (the paper's three tacks, SeaJibe, BasicJibe).
    let mut papers = s.clone();
    papers.boat.tack.procedures = paper_list();
    let mut now = Vec::new();
    for (name, _) in recorded {
        let o = sim::SimOptions {
            strategy: s.boat.strategy_flag(name).expect("strategy"),
            ..opts(7, 600.0)
        };
        let setup = if name == "paper" { &papers } else { &s };
        // The fingerprint of the report as schema /1 wrote it: /2 only adds records.
        let r = sim::run(setup, &o).expect("run").as_v1();
        now.push((name, fingerprint(&serde_json::to_string(&r).expect("json"))));
    }
    println!("{now:#x?}");
    assert_eq!(now, recorded);
}
