//! The helm's control step allocates nothing once running: over many changes of tack (orders,
//! attempts, timeouts and fallbacks, successes, a sort of the list per order), after a warm-up
//! that has seen each of them once, a counting global allocator sees no allocation. (The
//! binary's one test: the allocator counts every thread.)

use autopilot::config::BoatConfig;
use autopilot::helm::{Helm, HelmInput, Mode, Order};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use sailing::Tack;
use stats_alloc::{INSTRUMENTED_SYSTEM, Region, StatsAlloc};
use std::alloc::System;

#[global_allocator]
static GLOBAL: &StatsAlloc<System> = &INSTRUMENTED_SYSTEM;

/// A scripted boat: holds close-hauled on port, then on each order is told to tack to
/// starboard; the apparent wind swings onto the new side after `turn` steps (or never).
fn sail(helm: &mut Helm, rng: &mut ChaCha8Rng, orders: u64, from: u64) -> u64 {
    let mut i = from;
    for n in 0..orders {
        let to = if n % 2 == 0 {
            Tack::Starboard
        } else {
            Tack::Port
        };
        // A tack that fails twice (timeout then fallback), then completes; every third
        // order completes at once on its first attempt.
        let turn = if n % 3 == 0 { 40 } else { 400 };
        for k in 0..turn + 5 {
            i += 1;
            let on_new = k >= turn;
            let side = if on_new { to.sign() } else { -to.sign() };
            let t = i as f64 * 0.1;
            let input = HelmInput {
                time: t,
                heading: 45.0 + (t * 0.7).sin() * 5.0,
                apparent_wind_angle: side * (70.0 + (t * 1.3).sin() * 4.0),
                speed: 0.7,
                mode: Mode::Auto,
                order: Order::ChangeTack { to },
            };
            std::hint::black_box(helm.step(&input, rng));
        }
        for _ in 0..20 {
            i += 1;
            let t = i as f64 * 0.1;
            let input = HelmInput {
                time: t,
                heading: 45.0,
                apparent_wind_angle: to.sign() * 70.0,
                speed: 0.7,
                mode: Mode::Auto,
                order: Order::Hold { heading: 45.0 },
            };
            std::hint::black_box(helm.step(&input, rng));
        }
    }
    i
}

#[test]
fn the_tack_path_of_the_helm_step_allocates_nothing_once_running() {
    // `adaptive` (not the default) still allocates in its survival estimate at each order.
    for strategy in ["paper", "aging"] {
        let mut config = BoatConfig::default();
        config.tack.timeout_s = 15.0;
        config.tack.strategy = strategy.parse().expect("strategy");
        let mut helm = Helm::new(&config.helm_params()).expect("helm");
        let mut rng = ChaCha8Rng::seed_from_u64(1);
        // Warm-up: every path once, the histories filled.
        let i = sail(&mut helm, &mut rng, 30, 0);
        let region = Region::new(GLOBAL);
        sail(&mut helm, &mut rng, 30, i);
        let change = region.change();
        let n = change.allocations + change.reallocations;
        assert_eq!(
            n, 0,
            "{strategy}: {n} allocations in 30 orders after the warm-up"
        );
    }
}
