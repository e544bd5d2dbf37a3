//! A missed tack in light air, on the simulated boat: what the default helm does from the
//! moment a tack dies to the end of the order, and the bound it keeps.
//!
//! What happens (generated day light-air-3-1, a tuning day, seeds 1001-1003, the simulator's
//! truth): BasicTack is ordered at 0.28-0.35 m/s in a lull, gets through head to wind and
//! stops 20-25 degrees onto the new side, short of the completion window (50 degrees), the
//! bow creeping on at 1-2 degrees a second with no flow at the rudder. The GPS's speed over
//! ground of a boat at rest is the length of its velocity noise (0.06 m/s on average), above
//! the stall speed of such an order (a quarter of its speed), so the stall watcher does not
//! see it and the tack runs to the 30 s timeout; the jibe that takes over gets the bow off
//! in 10-16 s, by sternway with the rudder reversed (the sail eased, luffing: its drag is
//! what drives the boat astern). Cutting the tack earlier does not make the order cheaper:
//! the jibe then starts while the boat still creeps ahead, its reversed rudder turning the
//! bow back into the wind until the sternway comes (measured: a dead-stop cut after 3 s of
//! a still compass, day seeds 2 to 5, 8 seeds: -0.4 % to +0.8 % per order, noise), and
//! sheeting in or centring the rudder from the standstill was slower still.

mod common;

use autopilot::sim::OrderOutcome;
use autopilot::sim::{AttemptEnd, SimOptions, TackOrderRecord, run};

/// The orders of `seconds` of light-air-3-1 sailed by the default configuration with `seed`.
fn orders(seed: u64, seconds: f64) -> Vec<TackOrderRecord> {
    let setup = common::generated_day("light-air", 3, 1);
    let opts = SimOptions {
        seed,
        duration: seconds,
        strategy: setup.boat.tack.strategy,
        ..SimOptions::default()
    };
    run(&setup, &opts).expect("sail").orders
}

/// Every order whose first attempt was a tack that failed is got out of by a jibe within
/// 45 s of the order (measured 40.6 s and 42.2 s, seeds 1001 and 1002; since SeaJibe is the
/// first jibe of the default list it is the one that takes over), and there are at least two
/// such orders in the five sails (the check can fail).
#[test]
fn a_missed_light_air_tack_is_recovered_by_the_jibe_within_45_s() {
    let mut seen = 0;
    for seed in 1001..=1005 {
        let orders = orders(seed, 330.0);
        let missed: Vec<_> = orders
            .iter()
            .filter(|o| o.attempts.len() > 1 && o.outcome == OrderOutcome::Completed)
            .collect();
        seen += missed.len();
        for o in missed {
            let first = &o.attempts[0];
            let last = o.attempts.last().expect("attempts");
            assert_eq!(first.procedure, "BasicTack", "seed {seed}: {o:?}");
            assert!(
                matches!(
                    first.end_reason,
                    AttemptEnd::Timeout | AttemptEnd::StallSeen
                ),
                "seed {seed}: {o:?}"
            );
            assert!(
                last.procedure.ends_with("Jibe") && last.end_reason == AttemptEnd::Success,
                "seed {seed}: {o:?}"
            );
            assert!(o.duration < 45.0, "seed {seed}: {:.1} s: {o:?}", o.duration);
        }
    }
    assert!(seen >= 2, "only {seen} missed tacks in five sails");
}
