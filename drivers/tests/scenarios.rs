//! Every scenario file loads, and the strong one stays stable.
mod common;
use common::*;
use drivers::{Boat, Scenario, Simulator};

#[test]
fn every_scenario_file_loads() {
    let mut names = Vec::new();
    for entry in std::fs::read_dir(scenarios_dir()).expect("scenarios folder") {
        let path = entry.expect("entry").path();
        if path.extension().is_some_and(|e| e == "toml") {
            let sc = Scenario::load(&path).unwrap_or_else(|e| panic!("{e}"));
            let stem = path
                .file_stem()
                .and_then(|s| s.to_str())
                .unwrap_or_default();
            assert_eq!(sc.name, stem, "{}", path.display());
            names.push(sc.name);
        }
    }
    names.sort();
    for required in [
        "dying-breeze",
        "light-chop",
        "light-flat",
        "medium-flat",
        "shifty",
        "strong-gusty",
    ] {
        assert!(
            names.iter().any(|n| n == required),
            "{required} missing: {names:?}"
        );
    }
}

#[test]
fn a_missing_file_names_itself() {
    let e = Scenario::load("no/such/file.toml").expect_err("missing");
    assert!(
        e.to_string().starts_with("no/such/file.toml: cannot read"),
        "{e}"
    );
}

#[test]
fn dying_breeze_switches_at_nine_hundred_seconds() {
    let sc = scenario("dying-breeze");
    let mut sim = Simulator::new(&sc, start(90.0, 0.5), Vec::new(), 2);
    let mut before = (0.0, 0.0, 0.0);
    for i in 0..10_000 {
        let t = sim.truth();
        sim.command(hold_heading(&t, 90.0));
        sim.advance(0.1);
        let t = sim.truth();
        if (800.0..900.0).contains(&t.time) {
            before.0 += t.true_wind.speed;
            before.1 += t.wave_height;
            before.2 += 1.0;
        }
        if i == 9_999 {
            assert!(t.wave_height > 0.17, "{}", t.wave_height);
        }
    }
    let (speed, waves) = (before.0 / before.2, before.1 / before.2);
    assert!(speed > 3.0 && waves == 0.0, "{speed} {waves}");
}

#[test]
fn strong_gusty_stays_finite_for_ten_minutes() {
    let sc = scenario("strong-gusty");
    for seed in 0..3 {
        let mut sim = Simulator::new(&sc, start(310.0, 0.5), Vec::new(), seed);
        let mut max_speed: f64 = 0.0;
        let mut max_heel: f64 = 0.0;
        for i in 0..6000 {
            let t = sim.truth();
            // Alternate close hauled on each tack, a reach and a run, each for a minute.
            let target = [310.0, 50.0, 270.0, 160.0][(i / 600) % 4];
            sim.command(hold_heading(&t, target));
            sim.advance(0.1);
            let t = sim.truth();
            for v in [
                t.x,
                t.y,
                t.heading,
                t.speed_through_water,
                t.sway,
                t.yaw_rate,
                t.heel,
            ] {
                assert!(v.is_finite(), "seed {seed} at {}: {t:?}", t.time);
            }
            max_speed = max_speed.max(t.velocity_over_ground.speed());
            max_heel = max_heel.max(t.heel.abs());
        }
        assert!(max_speed < 2.5, "seed {seed}: {max_speed}");
        assert!(max_heel < 70.0, "seed {seed}: {max_heel}");
        let r = sim.readings();
        assert!(r.imu.is_some() && r.battery.is_some());
    }
}
