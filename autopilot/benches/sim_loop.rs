//! Simulated seconds per wall second of the whole loop (physics, sensors, autopilot), on one core.
//!
//! Run with `cargo bench -p autopilot --bench sim_loop`. Each iteration sails 60 simulated
//! seconds of the paper's mission; the real-time factor is 60 s divided by the median printed.

use autopilot::config::BoatConfig;
use autopilot::sim::{self, Setup, SimOptions};
use std::path::Path;

fn main() {
    divan::main();
}

fn setup(scenario: &str) -> Setup {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("..")
        .join("assets");
    let boat = BoatConfig::load(root.join("boat.toml")).expect("boat.toml");
    Setup::load(
        &root.join(format!("scenarios/{scenario}.toml")),
        &root.join("missions/paper-trial.toml"),
        boat,
    )
    .expect("setup")
}

/// 60 simulated seconds at 10 Hz control.
#[divan::bench(args = ["light-chop", "medium-flat"], sample_count = 30)]
fn sixty_simulated_seconds(b: divan::Bencher, scenario: &str) {
    let s = setup(scenario);
    let mut seed = 0;
    b.bench_local(|| {
        seed += 1;
        let opts = SimOptions {
            seed,
            duration: 60.0,
            ..SimOptions::default()
        };
        divan::black_box(sim::run(&s, &opts).expect("run"))
    });
}
