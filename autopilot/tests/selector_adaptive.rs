//! The adaptive selector's mechanisms, each alone: aging, the adaptive timeout, censoring,
//! and the in-irons detection and recovery on the simulated boat.

use autopilot::config::BoatConfig;
use autopilot::helm::HelmEvent;
use autopilot::helm::Strategy;
use autopilot::helm::selector::survival::{Observation, Outcome, success_counts, survival};
use autopilot::helm::selector::{AdaptiveParams, AdaptiveSelector, Failure, SelectionStrategy};
use autopilot::sim::{Sail, Setup, SimOptions};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use std::path::Path;

/// An attempt that ran out of time at its first step (the timeout in force is recorded).
const TIMED_OUT: Failure = Failure::TimedOut { elapsed_s: 0.0 };

fn selector(count: usize, timeout: f64) -> AdaptiveSelector {
    AdaptiveSelector::new(count, None, timeout, AdaptiveParams::default())
}

fn obs(time: f64, outcome: Outcome) -> Observation {
    Observation {
        time,
        outcome,
        cost: time,
        weight: 1.0,
    }
}

#[test]
fn aging_forgets_an_old_failure_and_tries_it_again() {
    let mut s = selector(2, 30.0);
    for _ in 0..5 {
        s.record(1, 6.0, Outcome::Stalled, 6.0);
    }
    // Five stalls, each new one discounting the older by attempt_discount (0.85).
    let fresh = s.estimate(1);
    let five: f64 = (0..5).map(|i| 0.85f64.powi(i)).sum();
    assert!((fresh.beta - (1.0 + five)).abs() < 1e-9, "{fresh:?}");
    // Procedure 0 works for a long time; procedure 1 is never tried.
    let mut rng = ChaCha8Rng::seed_from_u64(1);
    for _ in 0..400 {
        s.age();
    }
    let old = s.estimate(1);
    assert!(old.beta < 1.1 && old.weight < 0.1, "{old:?}");
    // Now procedure 0 starts failing: the old failure no longer keeps 1 at the back.
    for _ in 0..4 {
        s.record(0, 6.0, Outcome::Stalled, 6.0);
    }
    let picks = (0..200)
        .filter(|_| s.clone().begin_order(&mut rng) == 1)
        .count();
    assert!(picks > 110, "procedure 1 picked first {picks} times of 200");
    // Without aging (discount 1) the five failures would still weigh in full.
    let mut never = AdaptiveSelector::new(
        2,
        None,
        30.0,
        AdaptiveParams {
            discount: 1.0,
            ..AdaptiveParams::default()
        },
    );
    for _ in 0..5 {
        never.record(1, 6.0, Outcome::Stalled, 6.0);
    }
    for _ in 0..400 {
        never.age();
    }
    assert!((never.estimate(1).beta - (1.0 + five)).abs() < 1e-9);
}

#[test]
fn the_timeout_rises_when_a_cycle_fails_and_comes_back_when_tacks_are_quick() {
    let mut s = selector(2, 20.0);
    let mut rng = ChaCha8Rng::seed_from_u64(2);
    s.begin_order(&mut rng);
    assert_eq!(s.timeout(), 20.0);
    s.record_failure(TIMED_OUT);
    assert_eq!(s.timeout(), 20.0, "one failure is not a cycle");
    s.record_failure(TIMED_OUT);
    assert_eq!(s.timeout(), 30.0, "both failed: raised by 1.5");
    for _ in 0..4 {
        s.record_failure(TIMED_OUT);
    }
    assert_eq!(s.timeout(), 60.0, "never above timeout_max_s");
    // Quick tacks (3 s) bring it back towards max(10, 2.5 x 3) = 10, by halves.
    let mut last = s.timeout();
    for _ in 0..8 {
        s.begin_order(&mut rng);
        s.record_success(3.0);
        assert!(s.timeout() < last, "{} then {}", last, s.timeout());
        last = s.timeout();
    }
    assert!((s.timeout() - 10.0).abs() < 0.5, "{}", s.timeout());
    // A slow success raises it at once to 2.5 x its duration.
    s.begin_order(&mut rng);
    s.record_success(9.0);
    assert_eq!(s.timeout(), 22.5);
}

#[test]
fn timeouts_are_censored_not_a_fixed_penalty() {
    // Only timeouts at 10 s, judged at a 10 s timeout: known failures ...
    let mut s = selector(1, 10.0);
    for _ in 0..3 {
        s.record(0, 10.0, Outcome::Censored, 10.0);
    }
    let e = s.estimate(0);
    let three = 1.0 + 0.85 + 0.85 * 0.85;
    assert_eq!(e.alpha, 1.0);
    assert!((e.beta - (1.0 + three)).abs() < 1e-9, "{e:?}");
    // ... costing the time they ran (with the prior), not 1.5 x timeout.
    assert!((e.failure_cost - 10.0).abs() < 1e-9, "{e:?}");
    // Judged at a 20 s timeout they say nothing about (10, 20]: the prior, uncertain.
    let mut t = selector(1, 20.0);
    for _ in 0..3 {
        t.record(0, 10.0, Outcome::Censored, 10.0);
    }
    let e = t.estimate(0);
    assert_eq!((e.alpha, e.beta), (1.0, 1.0));
    assert_eq!(e.success_probability(), 0.5);
}

#[test]
fn kaplan_meier_redistributes_censored_attempts() {
    // Successes at 12 and 14 s, one timeout at 10 s.
    let o = [
        obs(10.0, Outcome::Censored),
        obs(12.0, Outcome::Success),
        obs(14.0, Outcome::Success),
    ];
    assert_eq!(survival(&o, 11.0), 1.0);
    assert_eq!(survival(&o, 13.0), 0.5);
    assert_eq!(survival(&o, 14.0), 0.0);
    // At 20 s the timeout at 10 s would have succeeded too (KM): 3 successes, 0 failures.
    let (s, f) = success_counts(&o, 20.0);
    assert!((s - 3.0).abs() < 1e-12 && f.abs() < 1e-12, "{s} {f}");
    // At 13 s: the 12 s success, the 14 s one is a failure, the censored one half each.
    let (s, f) = success_counts(&o, 13.0);
    assert!(
        (s - 1.5).abs() < 1e-12 && (f - 1.5).abs() < 1e-12,
        "{s} {f}"
    );
    // A timeout at or beyond the timeout in force is a plain failure.
    assert_eq!(success_counts(&o, 10.0), (0.0, 3.0));
}

#[test]
fn in_irons_is_detected_and_recovered_from_on_the_simulated_boat() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let setup = Setup::load(
        &root.join("assets/scenarios/light-chop.toml"),
        &root.join("assets/missions/paper-trial.toml"),
        BoatConfig {
            tack: autopilot::config::TackConfig {
                strategy: Strategy::Adaptive,
                in_irons_recovery: true,
                ..BoatConfig::default().tack
            },
            ..BoatConfig::default()
        },
    )
    .expect("setup");
    let mut early = 0;
    let mut recovered = 0;
    for seed in 1..=3 {
        let opts = SimOptions {
            seed,
            duration: 600.0,
            strategy: Strategy::Adaptive,
            ..SimOptions::default()
        };
        let mut sail = Sail::new(&setup, &opts).expect("sail");
        let mut recovering = false;
        for _ in 0..6000 {
            let out = sail.step();
            for e in &out.helm_events {
                match e {
                    HelmEvent::AttemptFailed { in_irons: true, .. } => early += 1,
                    HelmEvent::AttemptStarted { procedure, .. } => {
                        recovering = *procedure == "InIronsRecovery";
                    }
                    HelmEvent::AttemptSucceeded { .. } if recovering => recovered += 1,
                    _ => {}
                }
            }
        }
    }
    assert!(early > 0, "no stall detected before the timeout");
    assert!(recovered > 0, "the recovery never completed a tack");
}
