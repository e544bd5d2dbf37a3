//! Helpers shared by the integration tests: scenarios, a heading-holding helmsman, and the
//! emulated tack and jibe procedures of the reference implementation.
#![allow(dead_code)]

use drivers::sim::human::trim_for;
use drivers::{Boat, Commands, Scenario, SimStart, Simulator, TruthState};
use sailing::signed_difference;
use std::path::PathBuf;

/// The scenarios folder.
pub fn scenarios_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../assets/scenarios")
}

/// A scenario from assets/scenarios by name.
pub fn scenario(name: &str) -> Scenario {
    let path = scenarios_dir().join(format!("{name}.toml"));
    Scenario::load(&path).unwrap_or_else(|e| panic!("{e}"))
}

/// A steady wind from the north, no gusts, no shifts, optional regular-ish waves.
pub fn steady(speed: f64, sail_area: f64, wave_height: f64, wave_period: f64) -> Scenario {
    let text = format!(
        "name = \"steady\"\n[boat]\nsail_area = {sail_area}\n[weather.wind]\nspeed = {speed}\n\
         direction = 0.0\n[weather.waves]\nheight = {wave_height}\nperiod = {wave_period}\n"
    );
    Scenario::from_toml_str(&text, "steady").unwrap_or_else(|e| panic!("{e}"))
}

/// A start at the origin on a heading with a speed.
pub fn start(heading: f64, speed: f64) -> SimStart {
    SimStart {
        heading,
        speed,
        ..SimStart::default()
    }
}

/// A PD heading controller on the truth, sheet from the sail table.
pub fn hold_heading(truth: &TruthState, heading: f64) -> Commands {
    let e = signed_difference(heading, truth.heading);
    Commands {
        rudder_deg: (1.0 * e - 0.3 * truth.yaw_rate).clamp(-25.0, 25.0),
        sheet: trim_for(truth.apparent_wind.angle),
    }
}

/// Steers `heading`, wind from the north, and returns the mean speed over the last 30 s of
/// `seconds`, with the mean |rudder| there.
pub fn steady_speed(sc: &Scenario, heading: f64, seconds: f64, seed: u64) -> (f64, f64) {
    let mut sim = Simulator::new(sc, start(heading, 0.5), Vec::new(), seed);
    let (mut sum, mut rudder, mut n) = (0.0, 0.0, 0.0);
    let steps = (seconds / 0.1).round() as usize;
    for i in 0..steps {
        let t = sim.truth();
        sim.command(hold_heading(&t, heading));
        sim.advance(0.1);
        if i as f64 * 0.1 >= seconds - 30.0 {
            let t = sim.truth();
            sum += t.speed_through_water;
            rudder += t.rudder.abs();
            n += 1.0;
        }
    }
    (sum / n, rudder / n)
}

/// Which way a manoeuvre turns.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Manoeuvre {
    /// Full rudder towards the wind, sheet from the table.
    BasicTack,
    /// Bear away to 80 deg apparent for 4 s, then as BasicTack.
    TackIncreaseAngleToWind,
    /// Full rudder away from the wind, sheet from the table + 0.2.
    BasicJibe,
}

/// The outcome of one manoeuvre: the time it took, or None on a timeout.
pub fn manoeuvre(sim: &mut Simulator, kind: Manoeuvre, timeout: f64) -> Option<f64> {
    let first = sim.readings();
    let awa0 = first
        .vane
        .map_or(sim.truth().apparent_wind.angle, |v| v.apparent_wind_angle);
    let old_sign = awa0.signum();
    let t0 = first.time;
    let mut bear_away_until = match kind {
        Manoeuvre::TackIncreaseAngleToWind => Some(f64::NAN),
        _ => None,
    };
    loop {
        let r = sim.readings();
        let elapsed = r.time - t0;
        if elapsed > timeout {
            return None;
        }
        let truth = sim.truth();
        let awa = r
            .vane
            .map_or(truth.apparent_wind.angle, |v| v.apparent_wind_angle);
        let c = match (kind, bear_away_until) {
            (Manoeuvre::TackIncreaseAngleToWind, Some(until)) => {
                // Hold 80 deg apparent on the old side for 4 s (from when it is reached).
                let target = old_sign * 80.0;
                // Wind over starboard (positive angles): turning to port (negative rudder)
                // brings it aft; and mirrored on port.
                let rudder = (0.7 * (awa - target)).clamp(-40.0, 40.0);
                let until = if until.is_nan() && (awa - target).abs() < 10.0 {
                    r.time + 4.0
                } else {
                    until
                };
                if !until.is_nan() && r.time >= until {
                    bear_away_until = None;
                } else {
                    bear_away_until = Some(until);
                }
                Commands {
                    rudder_deg: rudder,
                    sheet: trim_for(awa),
                }
            }
            (Manoeuvre::BasicJibe, _) => {
                // Wind over starboard (positive): bear away = turn to port (negative rudder).
                if elapsed > 0.0 && awa.signum() != old_sign && (50.0..=120.0).contains(&awa.abs())
                {
                    return Some(elapsed);
                }
                Commands {
                    rudder_deg: -old_sign * 40.0,
                    sheet: (trim_for(awa) + 0.2).min(1.0),
                }
            }
            _ => {
                if elapsed > 0.0 && awa.signum() != old_sign && (50.0..=120.0).contains(&awa.abs())
                {
                    return Some(elapsed);
                }
                Commands {
                    rudder_deg: old_sign * 40.0,
                    sheet: trim_for(awa),
                }
            }
        };
        sim.command(c);
        sim.advance(0.1);
    }
}

/// Sails close hauled on starboard tack (wind over starboard) for `settle` s, then runs the
/// manoeuvre; returns its duration or None.
pub fn trial(sc: &Scenario, kind: Manoeuvre, seed: u64, settle: f64) -> Option<f64> {
    // Wind from the north; starboard tack close hauled: heading 360 - 50.
    let heading = 310.0;
    let mut sim = Simulator::new(sc, start(heading, 0.6), Vec::new(), seed);
    let steps = (settle / 0.1).round() as usize;
    for _ in 0..steps {
        let t = sim.truth();
        // Hold 50 deg off the (mean) wind.
        sim.command(hold_heading(&t, heading));
        sim.advance(0.1);
    }
    manoeuvre(&mut sim, kind, 30.0)
}

/// Success rate and mean time of a manoeuvre over seeds.
pub fn success_rate(sc: &Scenario, kind: Manoeuvre, seeds: std::ops::Range<u64>) -> (f64, f64) {
    let n = seeds.end - seeds.start;
    let results: Vec<Option<f64>> = seeds.map(|s| trial(sc, kind, s, 20.0)).collect();
    let ok: Vec<f64> = results.iter().flatten().copied().collect();
    let mean = if ok.is_empty() {
        f64::NAN
    } else {
        ok.iter().sum::<f64>() / ok.len() as f64
    };
    (ok.len() as f64 / n as f64, mean)
}
