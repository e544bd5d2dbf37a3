//! Properties of the paper's selector, over random histories.

use autopilot::helm::selector::{Failure, PaperSelector, SelectionStrategy, UnitRandom};
use proptest::prelude::*;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

const TIMEOUT: f64 = 30.0;

/// An operation on the selector.
#[derive(Debug, Clone)]
enum Op {
    Order,
    Success(f64),
    Failure,
    Abandon,
}

fn op() -> impl Strategy<Value = Op> {
    prop_oneof![
        Just(Op::Order),
        (0.5f64..29.0).prop_map(Op::Success),
        Just(Op::Failure),
        Just(Op::Abandon),
    ]
}

/// Applies the operations the way the helm does: outcomes only inside an order.
fn run(s: &mut PaperSelector, ops: &[Op], rng: &mut dyn UnitRandom) {
    let mut active = false;
    for o in ops {
        match o {
            Op::Order => {
                s.begin_order(rng);
                active = true;
            }
            Op::Success(t) if active => {
                s.record_success(*t);
                active = false;
            }
            Op::Failure if active => {
                s.record_failure(Failure::TimedOut { elapsed_s: TIMEOUT });
            }
            Op::Abandon if active => {
                s.abandon();
                active = false;
            }
            _ => {}
        }
    }
}

proptest! {
    #[test]
    fn untried_procedures_keep_their_initial_order(
        n in 2usize..7, coef in 0f64..=1.0, seed in any::<u64>(),
        ops in proptest::collection::vec(op(), 0..60),
    ) {
        let mut s = PaperSelector::new(n, TIMEOUT, coef);
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        run(&mut s, &ops, &mut rng);
        s.begin_order(&mut rng);
        let untried: Vec<usize> = s
            .ranking()
            .iter()
            .filter(|r| r.times.is_empty() && !r.explored)
            .map(|r| r.procedure)
            .collect();
        let mut sorted = untried.clone();
        sorted.sort();
        prop_assert_eq!(untried, sorted);
    }

    #[test]
    fn never_more_than_ten_times(
        n in 1usize..5, seed in any::<u64>(),
        ops in proptest::collection::vec(op(), 0..300),
    ) {
        let mut s = PaperSelector::new(n, TIMEOUT, 0.3);
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        run(&mut s, &ops, &mut rng);
        for p in 0..n {
            prop_assert!(s.times(p).len() <= 10);
        }
    }

    #[test]
    fn only_failures_sorts_behind_every_lower_mean(
        n in 2usize..6, seed in any::<u64>(),
        ops in proptest::collection::vec(op(), 0..120),
    ) {
        let mut s = PaperSelector::new(n, TIMEOUT, 0.3);
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        run(&mut s, &ops, &mut rng);
        s.begin_order(&mut rng);
        let ranking = s.ranking();
        let mean = |t: &[f64]| t.iter().sum::<f64>() / t.len() as f64;
        for (i, failed) in ranking.iter().enumerate() {
            let only_failures = !failed.times.is_empty()
                && failed.times.iter().all(|&t| t == 1.5 * TIMEOUT);
            if !only_failures {
                continue;
            }
            for (j, other) in ranking.iter().enumerate() {
                if !other.times.is_empty() && mean(&other.times) < mean(&failed.times) {
                    prop_assert!(j < i, "{:?} sorted before {:?}", failed, other);
                }
            }
        }
    }
}

/// Over many sorts of a fresh list, each untried procedure is explored with probability
/// explore_coef / number_untried.
#[test]
fn exploration_frequency_matches_the_coefficient() {
    let sorts = 40_000;
    for (n, coef, tried) in [(4usize, 0.3, 0usize), (3, 0.9, 1), (2, 0.5, 0), (5, 1.0, 2)] {
        let mut rng = ChaCha8Rng::seed_from_u64(n as u64 * 1000 + tried as u64);
        let mut s = PaperSelector::new(n, TIMEOUT, coef);
        for p in 0..tried {
            s.record_time(p, 5.0, true);
        }
        let untried = n - tried;
        let p = coef / untried as f64;
        let mut explored = vec![0u32; n];
        for _ in 0..sorts {
            s.begin_order(&mut rng);
            for r in s.ranking() {
                if r.explored {
                    explored[r.procedure] += 1;
                }
            }
            s.abandon();
        }
        let sigma = (p * (1.0 - p) / sorts as f64).sqrt();
        for (proc, &count) in explored.iter().enumerate() {
            let f = count as f64 / sorts as f64;
            if proc < tried {
                assert_eq!(count, 0);
            } else {
                assert!(
                    (f - p).abs() < 5.0 * sigma + 1e-12,
                    "n {n} coef {coef}: procedure {proc} explored {f}, expected {p}"
                );
            }
        }
    }
}
