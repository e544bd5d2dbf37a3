//! Scripted faults, human takeovers and the camera: what the readings show (the freshness
//! rule: latest sample with its timestamp, None until the first one).
mod common;
use common::*;
use drivers::{Boat, Commands, Controller, FixQuality, Scenario, SimObstacle, Simulator};

fn with(extra: &str) -> Scenario {
    let text = format!(
        "name = \"faults\"\n[weather.wind]\nspeed = 3.0\ndirection = 0.0\n\
         [sensors.gps]\ndropout_probability = 0.0\njump_probability = 0.0\n{extra}"
    );
    Scenario::from_toml_str(&text, "faults").unwrap_or_else(|e| panic!("{e}"))
}

fn run_to(sim: &mut Simulator, t_end: f64) {
    while sim.time() < t_end - 1e-9 {
        let t = sim.truth();
        sim.command(hold_heading(&t, 90.0));
        sim.advance(0.1);
    }
}

#[test]
fn a_sensor_dead_from_the_start_reads_none() {
    let sc = with("[[faults]]\nkind = \"gps_lost\"\nstart = 0\nend = 5\n");
    let mut sim = Simulator::new(&sc, start(90.0, 0.5), Vec::new(), 1);
    assert!(sim.readings().gps.is_none());
    assert!(sim.readings().imu.is_some() && sim.readings().vane.is_some());
    run_to(&mut sim, 4.9);
    assert!(sim.readings().gps.is_none());
    run_to(&mut sim, 5.5);
    let g = sim.readings().gps.expect("fix after the fault");
    assert!(g.time >= 5.0 && g.quality == FixQuality::Fix3d);
}

#[test]
fn gps_lost_goes_stale_then_recovers() {
    let sc = with("[[faults]]\nkind = \"gps_lost\"\nstart = 10\nend = 20\n");
    let mut sim = Simulator::new(&sc, start(90.0, 0.5), Vec::new(), 1);
    run_to(&mut sim, 19.0);
    let r = sim.readings();
    let g = r.gps.expect("last fix kept");
    assert!(
        g.time < 10.0 && r.time - g.time > 9.0,
        "{} {}",
        g.time,
        r.time
    );
    run_to(&mut sim, 21.0);
    let r = sim.readings();
    assert!(r.time - r.gps.expect("fix").time < 0.25);
}

#[test]
fn imu_gone_for_thirty_seconds() {
    let sc = with("[[faults]]\nkind = \"imu_lost\"\nstart = 10\nend = 40\n");
    let mut sim = Simulator::new(&sc, start(90.0, 0.5), Vec::new(), 1);
    run_to(&mut sim, 39.0);
    let r = sim.readings();
    assert!(r.imu.expect("last sample").time < 10.0);
    run_to(&mut sim, 40.5);
    let r = sim.readings();
    assert!(r.time - r.imu.expect("sample").time < 0.1);
}

#[test]
fn stuck_vane_keeps_talking_with_a_frozen_angle() {
    let sc = with("[[faults]]\nkind = \"vane_stuck\"\nstart = 10\nend = 30\n");
    let mut sim = Simulator::new(&sc, start(90.0, 0.5), Vec::new(), 1);
    run_to(&mut sim, 12.0);
    let a = sim.readings().vane.expect("vane");
    // Turn hard so that the true apparent wind changes a lot.
    for _ in 0..50 {
        sim.command(Commands {
            rudder_deg: 30.0,
            sheet: 0.5,
        });
        sim.advance(0.1);
    }
    let b = sim.readings().vane.expect("vane");
    assert_eq!(a.apparent_wind_angle, b.apparent_wind_angle);
    assert!(b.time > a.time + 4.0);
    let truth = sim.truth().apparent_wind.angle;
    assert!(
        sailing::signed_difference(truth, b.apparent_wind_angle).abs() > 20.0,
        "{truth}"
    );
    run_to(&mut sim, 31.0);
    let c = sim.readings().vane.expect("vane");
    assert!(
        (sailing::signed_difference(c.apparent_wind_angle, sim.truth().apparent_wind.angle)).abs()
            < 15.0
    );
}

#[test]
fn gps_no_fix_and_jumps() {
    let sc = with(
        "[[faults]]\nkind = \"gps_no_fix\"\nstart = 5\nend = 10\n\
         [[faults]]\nkind = \"gps_jumps\"\nstart = 20\nend = 30\nmagnitude = 20\n",
    );
    let mut sim = Simulator::new(&sc, start(90.0, 0.5), Vec::new(), 1);
    run_to(&mut sim, 8.0);
    let g = sim.readings().gps.expect("fix");
    assert_eq!(g.quality, FixQuality::NoFix);
    assert!(sim.time() - g.time < 0.25);
    let frame = sailing::geo::LocalFrame::new(sailing::geo::LatLon::new(
        drivers::SimStart::default().origin_lat,
        drivers::SimStart::default().origin_lon,
    ));
    let mut max_err: f64 = 0.0;
    let mut quiet_max: f64 = 0.0;
    for end in [12.0, 30.0] {
        let from = sim.time();
        while sim.time() < end {
            let next = sim.time() + 0.2;
            run_to(&mut sim, next);
            let g = sim.readings().gps.expect("fix");
            let sailing::geo::Point { x, y } =
                frame.to_local(sailing::geo::LatLon::new(g.lat, g.lon));
            let t = sim.truth();
            let err = (x - t.x).hypot(y - t.y);
            if from >= 12.0 && sim.time() > 20.5 {
                max_err = max_err.max(err);
            } else if from < 12.0 {
                quiet_max = quiet_max.max(err);
            }
        }
        run_to(&mut sim, 20.0);
    }
    assert!(max_err > 8.0 && max_err < 26.0, "jumps: {max_err}");
    assert!(quiet_max < 8.0, "no jumps: {quiet_max}");
}

#[test]
fn human_takeover_ignores_the_autopilot() {
    let sc = with("[[human_control]]\nstart = 10\nend = 20\n");
    let mut sim = Simulator::new(&sc, start(90.0, 0.8), Vec::new(), 1);
    run_to(&mut sim, 10.0);
    let heading = sim.truth().heading;
    for _ in 0..80 {
        assert_eq!(sim.readings().control, Controller::Human);
        sim.command(Commands {
            rudder_deg: 40.0,
            sheet: 1.0,
        });
        sim.advance(0.1);
    }
    // The human held the heading; the autopilot's full rudder never reached the servo.
    assert!(sailing::signed_difference(sim.truth().heading, heading).abs() < 15.0);
    assert!(sim.truth().rudder.abs() < 30.0);
    run_to(&mut sim, 20.5);
    assert_eq!(sim.readings().control, Controller::Autopilot);
}

#[test]
fn camera_sees_obstacles_ahead_within_range() {
    let sc = with("");
    let obstacles = vec![
        SimObstacle {
            x: 10.0,
            y: 0.0,
            radius: 1.0,
        }, // dead ahead (heading east), 9 m
        SimObstacle {
            x: 0.0,
            y: 10.0,
            radius: 1.0,
        }, // abeam to port: outside the view
        SimObstacle {
            x: 40.0,
            y: 0.0,
            radius: 1.0,
        }, // ahead but too far
    ];
    let mut sim = Simulator::new(&sc, start(90.0, 0.0), obstacles, 1);
    let r = sim.readings();
    assert_eq!(r.obstacles.len(), 1, "{:?}", r.obstacles);
    let o = r.obstacles[0];
    assert!(
        o.bearing.abs() < 5.0 && (o.range - 9.0).abs() < 1.5,
        "{o:?}"
    );
}

#[test]
fn battery_discharges() {
    let sc = with("");
    let mut sim = Simulator::new(&sc, start(90.0, 0.5), Vec::new(), 1);
    let v0 = sim.readings().battery.expect("battery").voltage;
    run_to(&mut sim, 600.0);
    let b = sim.readings().battery.expect("battery");
    assert!(
        b.voltage < v0 && b.voltage > 7.0 && b.current > 0.3,
        "{b:?} {v0}"
    );
}
