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

/// The simulated boat started at 0.6 m/s on `heading`, the rudder centred and the sheet half
/// out.
fn sailing(sc: &Scenario, heading: f64, seed: u64) -> Simulator {
    let start = SimStart {
        heading,
        speed: 0.6,
        ..SimStart::default()
    };
    let mut sim = Simulator::new(sc, start, Vec::new(), seed);
    sim.command(Commands::default());
    sim
}

/// The estimate after `seconds` of the boat sailing `heading` with the rudder centred and
/// the sheet half out, the IMU read at 10 Hz (the control rate).
fn estimate(sc: &Scenario, heading: f64, seed: u64, seconds: u32) -> f64 {
    let mut sim = sailing(sc, heading, seed);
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

/// The wave phase (`helm::sea::WavePhase`) from the simulated IMU's pitch and heave, 60 s
/// sailing `heading` at 10 Hz: the share of steps it was known after the first 10 s, and
/// how many of the four quarters of the encounter it was seen in.
fn phase_seen(sc: &Scenario, heading: f64, seed: u64) -> (f64, usize) {
    let mut sim = sailing(sc, heading, seed);
    let mut phase = autopilot::helm::sea::WavePhase::new();
    let (mut known, mut steps, mut quarters) = (0, 0, [false; 4]);
    for k in 0..600 {
        sim.advance(0.1);
        let r = sim.readings();
        let imu = r.imu.expect("an IMU sample");
        phase.update(imu.time, imu.pitch, imu.heave_acceleration);
        if k < 100 {
            continue;
        }
        steps += 1;
        let w = phase.reading(sim.time());
        if w.is_known() {
            known += 1;
            quarters[((w.phase_deg() / 90.0) as usize).min(3)] = true;
        }
    }
    (
        f64::from(known) / f64::from(steps),
        quarters.iter().filter(|q| **q).count(),
    )
}

#[test]
fn the_pitch_and_heave_give_a_phase_in_a_chop_and_none_on_flat_water() {
    let chop = scenario("light-chop");
    for (heading, seed) in [(0.0, 1), (135.0, 2)] {
        let (known, quarters) = phase_seen(&chop, heading, seed);
        assert!(
            known > 0.99 && quarters == 4,
            "{heading}: {known} {quarters}"
        );
    }
    // The IMU's noise alone is no wave.
    let (known, _) = phase_seen(&scenario("medium-flat"), 45.0, 4);
    assert_eq!(known, 0.0);
}

/// The pilot passes the IMU's pitch with its heave to the helm: sailing the paper's mission
/// in a chop, the helm knows the wave under the hull once settled; on flat water it does not.
#[test]
fn the_pilot_passes_pitch_and_heave_to_the_helm() {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    for (name, chop) in [("light-chop.toml", true), ("medium-flat.toml", false)] {
        let setup = autopilot::sim::Setup::load(
            &root.join("assets/scenarios").join(name),
            &root.join("assets/missions/paper-trial.toml"),
            autopilot::config::BoatConfig::default(),
        )
        .expect("setup");
        let opts = autopilot::sim::SimOptions {
            seed: 1000,
            duration: 30.0,
            ..autopilot::sim::SimOptions::default()
        };
        let mut world = autopilot::sim::World::new(&setup, &opts).expect("world");
        let mut t = 0.0;
        for _ in 0..200 {
            t = world.step().0;
        }
        let known = world.pilot().helm().wave_reading(t).is_known();
        assert_eq!(known, chop, "{name} at {t} s");
    }
}
