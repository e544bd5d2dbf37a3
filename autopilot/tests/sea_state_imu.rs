//! The helm's sea state from the simulated IMU's heave: the significant height it estimates
//! against the scenario's, sailing and drifting.

use autopilot::helm::sea::WaveMotion;
use drivers::{Boat, Commands, Scenario, SimStart, Simulator};

fn scenario(name: &str) -> Scenario {
    let path = format!(
        "{}/../assets/scenarios/{name}.toml",
        env!("CARGO_MANIFEST_DIR")
    );
    Scenario::load(&path).expect("scenario")
}

/// The estimate after `seconds` of the boat sailing `heading` with the rudder centred and
/// the sheet half out, the IMU read at 10 Hz (the control rate).
fn estimate(sc: &Scenario, heading: f64, seed: u64, seconds: u32) -> f64 {
    let start = SimStart {
        heading,
        speed: 0.6,
        ..SimStart::default()
    };
    let mut sim = Simulator::new(sc, start, Vec::new(), seed);
    sim.command(Commands::default());
    let mut waves = WaveMotion::new();
    for _ in 0..seconds * 10 {
        sim.advance(0.1);
        let r = sim.readings();
        let imu = r.imu.expect("an IMU sample");
        waves.update(imu.time, imu.heave_acceleration);
    }
    waves.wave_height(sim.time())
}

#[test]
fn the_heave_measures_the_scenarios_wave_height() {
    let chop = scenario("light-chop");
    let h = chop.weather.waves.height;
    assert!(h > 0.1, "{h}");
    for (heading, seed) in [(0.0, 1), (90.0, 2), (200.0, 3)] {
        let hs = estimate(&chop, heading, seed, 120);
        // Three components spread in period: the estimate (m2^2 / m4 <= m0) reads a little
        // under, and under more in a following sea, whose encounter frequencies spread
        // wider (0.134 m of 0.18 at heading 200, seed 3); within 30 %.
        assert!((hs - h).abs() < 0.3 * h, "heading {heading}: {hs} vs {h}");
    }
}

#[test]
fn flat_water_reads_flat() {
    let flat = scenario("medium-flat");
    assert_eq!(flat.weather.waves.height, 0.0);
    let hs = estimate(&flat, 45.0, 4, 60);
    assert!(hs < 0.02, "{hs}");
}
