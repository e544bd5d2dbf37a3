//! How fast the simulator runs: physics, weather, waves and sensors.
//!
//! Each iteration simulates 10 s of light-chop (the costliest scenario: waves and gusts) at
//! the 0.1 s control period; simulated seconds per wall second = 10 / (time per iteration).

use drivers::{Boat, Commands, Scenario, SimStart, Simulator};
use std::path::PathBuf;

fn main() {
    divan::main();
}

fn scenario(name: &str) -> Scenario {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../assets/scenarios")
        .join(format!("{name}.toml"));
    match Scenario::load(&path) {
        Ok(s) => s,
        Err(e) => panic!("{e}"),
    }
}

#[divan::bench(args = ["light-chop", "medium-flat"])]
fn ten_simulated_seconds(bencher: divan::Bencher, name: &str) {
    let sc = scenario(name);
    let start = SimStart {
        heading: 45.0,
        speed: 0.7,
        ..SimStart::default()
    };
    let mut sim = Simulator::new(&sc, start, Vec::new(), 1);
    bencher.bench_local(|| {
        for i in 0..100 {
            let r = sim.readings();
            let rudder = if i % 20 < 10 { 3.0 } else { -3.0 };
            sim.command(Commands {
                rudder_deg: rudder,
                sheet: 0.1,
            });
            sim.advance(0.1);
            divan::black_box(&r);
        }
    });
}
