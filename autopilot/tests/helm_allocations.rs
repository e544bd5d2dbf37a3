//! The helm's control step allocates nothing once running: over many changes of tack (orders,
//! attempts, timeouts and fallbacks, stalls seen in irons, successes, a sort of the list per
//! order), after a warm-up that has seen each of them, a counting global allocator sees no
//! allocation, for every strategy. (The binary's one test: the allocator counts every thread.)

use autopilot::config::BoatConfig;
use autopilot::helm::procedure::paper_list;
use autopilot::helm::{Helm, HelmEvent, HelmInput, Mode, Order};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use sailing::Tack;
use stats_alloc::{INSTRUMENTED_SYSTEM, Region, StatsAlloc};
use std::alloc::System;

#[global_allocator]
static GLOBAL: &StatsAlloc<System> = &INSTRUMENTED_SYSTEM;

/// Orders sailed to warm up: every path once, the records filled.
const WARM_UP_ORDERS: u64 = 30;
/// Orders sailed while counting: enough for every record to wrap round (adaptive keeps up to
/// 64 observations per procedure, the others 10 values).
const COUNTED_ORDERS: u64 = 240;

/// How a scripted order goes.
#[derive(Clone, Copy)]
enum Script {
    /// The apparent wind swings onto the new side after this many steps.
    TurnsAfter(u64),
    /// The boat slows head to wind on the old side for this many steps (the stall watcher
    /// sees it in irons), then falls onto the new side.
    StallsFor(u64),
}

/// Every third order completes at once; the others time out and fall back (twice) or stall in
/// irons, then complete.
fn script(n: u64) -> Script {
    match n % 3 {
        0 => Script::TurnsAfter(40),
        1 => Script::TurnsAfter(400),
        _ => Script::StallsFor(200),
    }
}

/// The paths of the step a stretch of sailing went through.
#[derive(Debug, Default)]
struct Paths {
    successes: u32,
    timeouts: u32,
    stalls: u32,
}

impl Paths {
    fn count(&mut self, events: &[HelmEvent]) {
        for e in events {
            match e {
                HelmEvent::AttemptSucceeded { .. } => self.successes += 1,
                HelmEvent::AttemptFailed { in_irons: true, .. } => self.stalls += 1,
                HelmEvent::AttemptFailed { .. } => self.timeouts += 1,
                _ => {}
            }
        }
    }
}

/// A scripted boat: holds close-hauled, then on each order is told to tack to the other side,
/// and the wind and speed follow `script`. Returns the step count reached.
fn sail(helm: &mut Helm, rng: &mut ChaCha8Rng, orders: u64, from: u64, paths: &mut Paths) -> u64 {
    let mut i = from;
    for n in 0..orders {
        let to = if n % 2 == 0 {
            Tack::Starboard
        } else {
            Tack::Port
        };
        let (steps, on_new_after) = match script(n) {
            Script::TurnsAfter(k) | Script::StallsFor(k) => (k + 5, k),
        };
        let stalls = matches!(script(n), Script::StallsFor(_));
        for k in 0..steps {
            i += 1;
            let on_new = k >= on_new_after;
            let side = if on_new { to.sign() } else { -to.sign() };
            let t = i as f64 * 0.1;
            let (angle, speed) = if stalls && !on_new {
                (15.0, 0.02)
            } else {
                (70.0 + (t * 1.3).sin() * 4.0, 0.7)
            };
            let input = HelmInput {
                time: t,
                heading: 45.0 + (t * 0.7).sin() * 5.0,
                apparent_wind_angle: side * angle,
                speed,
                mode: Mode::Auto,
                order: Order::ChangeTack { to },
            };
            let out = std::hint::black_box(helm.step(&input, rng));
            paths.count(out.events.as_slice());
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

/// Allocations and reallocations of `COUNTED_ORDERS` orders after the warm-up, and the paths
/// those orders went through.
fn allocations_once_running(config: &BoatConfig) -> (usize, Paths) {
    let mut helm = Helm::new(&config.helm_params()).expect("helm");
    let mut rng = ChaCha8Rng::seed_from_u64(1);
    let i = sail(
        &mut helm,
        &mut rng,
        WARM_UP_ORDERS,
        0,
        &mut Paths::default(),
    );
    let mut paths = Paths::default();
    let region = Region::new(GLOBAL);
    sail(&mut helm, &mut rng, COUNTED_ORDERS, i, &mut paths);
    let change = region.change();
    (change.allocations + change.reallocations, paths)
}

#[test]
fn the_tack_path_of_the_helm_step_allocates_nothing_once_running() {
    // The paper's four (where aging meets every path: tacks stall, then it jibes), and the
    // default list with SeaJibe (where aging, once a tack stalled, only jibes: no stall then).
    let four = paper_list();
    let default_list = BoatConfig::default().tack.procedures;
    let cases = [
        ("paper", false, &four, true),
        ("aging", false, &four, true),
        ("aging", false, &default_list, false),
        ("adaptive", false, &four, true),
        // adaptive's recovery after a stall and as the last resort.
        ("adaptive", true, &four, true),
        ("adaptive", false, &default_list, false),
    ];
    for (strategy, recovery, list, every_path) in cases {
        let mut config = BoatConfig::default();
        config.tack.procedures = list.clone();
        config.tack.timeout_s = 15.0;
        config.tack.strategy = strategy.parse().expect("strategy");
        config.tack.in_irons_recovery = recovery;
        let (n, paths) = allocations_once_running(&config);
        println!(
            "{strategy} (in-irons recovery {recovery}, {} procedures): {n} allocations, {paths:?}",
            list.len()
        );
        // The paper's selector watches for no stall: its attempts time out.
        let watched = strategy != "paper";
        assert!(
            paths.successes > 0
                && paths.timeouts + paths.stalls > 0
                && (!every_path || (paths.stalls > 0) == watched),
            "{strategy} (in-irons recovery {recovery}): not every path sailed: {paths:?}"
        );
        assert_eq!(
            n, 0,
            "{strategy} (in-irons recovery {recovery}): {n} allocations in {COUNTED_ORDERS} \
             orders after the warm-up"
        );
    }
}
