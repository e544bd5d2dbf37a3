//! The cost of one helming step, the unit the simulator repeats millions of times.
//!
//! Run with `cargo bench -p autopilot --bench helm_step`; divan prints the median per step.

use autopilot::config::BoatConfig;
use autopilot::helm::{Helm, HelmInput, Mode, Order};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use sailing::Tack;

fn main() {
    divan::main();
}

fn input(i: u64, order: Order) -> HelmInput {
    let t = i as f64 * 0.1;
    HelmInput {
        time: t,
        heading: 45.0 + (t * 0.7).sin() * 5.0,
        apparent_wind_angle: -40.0 + (t * 1.3).sin() * 4.0,
        speed: 0.7,
        mode: Mode::Auto,
        order,
    }
}

/// Holding a heading: PID and sail table.
#[divan::bench]
fn hold_heading(b: divan::Bencher) {
    let mut helm = Helm::new(&BoatConfig::default().helm_params()).expect("helm");
    let mut rng = ChaCha8Rng::seed_from_u64(1);
    let mut i = 0u64;
    b.bench_local(|| {
        i += 1;
        let out = helm.step(
            divan::black_box(&input(i, Order::Hold { heading: 45.0 })),
            &mut rng,
        );
        divan::black_box(out)
    });
}

/// During a change of tack that never completes: procedure, completion check, timeouts and
/// fallbacks (a sort of the list every few hundred steps).
#[divan::bench]
fn change_tack(b: divan::Bencher) {
    let mut config = BoatConfig::default();
    config.tack.timeout_s = 15.0;
    let mut helm = Helm::new(&config.helm_params()).expect("helm");
    let mut rng = ChaCha8Rng::seed_from_u64(1);
    let mut i = 0u64;
    let order = Order::ChangeTack {
        to: Tack::Starboard,
    };
    b.bench_local(|| {
        i += 1;
        let out = helm.step(divan::black_box(&input(i, order)), &mut rng);
        divan::black_box(out)
    });
}
