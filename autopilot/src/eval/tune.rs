//! `autopilot tune`: an honest search of the default strategy's (`aging`) parameters. The
//! candidates (the configured values first, then random draws within ranges) are scored on
//! training days and seeds; the best is then compared with the configured values on test days
//! (another day seed) and test seeds it never saw, and only that comparison is the result.
//!
//! The score of a candidate is the mean over runs of ln(mean time per tack order): every day
//! weighs the same whatever its tack times, and a difference of scores is a ratio of times.

use super::figures::RunData;
use super::parallel_map;
use crate::helm::Strategy;
use crate::sim::{self, Setup, SimOptions};
use crate::stats::{Estimate, paired_difference};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::fmt::Write;

/// The parameters searched, and their ranges (each within its configuration rule).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Candidate {
    /// `tack.aging.recency`, (0, 1].
    pub recency: f64,
    /// `tack.aging.timeout_factor`, [1, 20].
    pub timeout_factor: f64,
    /// `tack.aging.cold_start`, (0, 1].
    pub cold_start: f64,
    /// `tack.aging.distance_weight_s_per_m`, [0, 100].
    pub distance_weight: f64,
    /// `tack.exploration`, [0, 1].
    pub exploration: f64,
}

/// The ranges random candidates are drawn from.
pub const RANGES: [(&str, f64, f64); 5] = [
    ("recency", 0.5, 1.0),
    ("timeout_factor", 2.0, 5.0),
    ("cold_start", 0.4, 1.0),
    ("distance_weight_s_per_m", 0.0, 1.5),
    ("exploration", 0.05, 0.5),
];

impl Candidate {
    /// The values `setup` sails with.
    pub fn of(setup: &Setup) -> Self {
        let t = &setup.boat.tack;
        Self {
            recency: t.aging.recency,
            timeout_factor: t.aging.timeout_factor,
            cold_start: t.aging.cold_start,
            distance_weight: t.aging.distance_weight_s_per_m,
            exploration: t.exploration,
        }
    }

    /// A random candidate within [`RANGES`].
    pub fn draw(rng: &mut ChaCha8Rng) -> Self {
        let mut v = [0.0; 5];
        for (x, (_, lo, hi)) in v.iter_mut().zip(RANGES) {
            *x = lo + (hi - lo) * rng.random::<f64>();
        }
        Self {
            recency: v[0],
            timeout_factor: v[1],
            cold_start: v[2],
            distance_weight: v[3],
            exploration: v[4],
        }
    }

    /// `setup` sailing with these values.
    pub fn apply(&self, setup: &Setup) -> Setup {
        let mut s = setup.clone();
        let t = &mut s.boat.tack;
        t.aging.recency = self.recency;
        t.aging.timeout_factor = self.timeout_factor;
        t.aging.cold_start = self.cold_start;
        t.aging.distance_weight_s_per_m = self.distance_weight;
        t.exploration = self.exploration;
        s
    }

    /// As the configuration writes it.
    pub fn describe(&self) -> String {
        format!(
            "recency {:.2}, timeout_factor {:.2}, cold_start {:.2}, distance_weight_s_per_m {:.2}, \
             exploration {:.2}",
            self.recency,
            self.timeout_factor,
            self.cold_start,
            self.distance_weight,
            self.exploration
        )
    }
}

/// One side of the split: days and seeds.
#[derive(Debug, Clone)]
pub struct Split {
    /// The days (already with the boat and mission).
    pub setups: Vec<Setup>,
    /// The seeds.
    pub seeds: Vec<u64>,
    /// How the days were made, for the report.
    pub label: String,
}

/// How to tune.
#[derive(Debug, Clone)]
pub struct TuneOptions {
    /// Random candidates besides the configured values.
    pub candidates: usize,
    /// Seed of the candidates' draws.
    pub search_seed: u64,
    /// Worker threads.
    pub threads: usize,
}

/// ln(mean time per order) of every run of `candidate` over `split` (NaN for a run without
/// an order), in (day, seed) order.
pub fn scores(candidate: &Candidate, split: &Split, threads: usize) -> Result<Vec<f64>, String> {
    let setups: Vec<Setup> = split.setups.iter().map(|s| candidate.apply(s)).collect();
    let jobs: Vec<(usize, u64)> = (0..setups.len())
        .flat_map(|d| split.seeds.iter().map(move |&s| (d, s)))
        .collect();
    parallel_map(threads, &jobs, &|_| {}, |&(d, seed)| {
        let s = &setups[d];
        let opts = SimOptions {
            seed,
            duration: s.scenario.duration,
            strategy: Strategy::Aging,
            ..SimOptions::default()
        };
        sim::run(s, &opts).map(|rep| {
            let run = RunData::of(&rep, s.boat.tack.timeout_s);
            super::figures_of(&run.orders).time_per_order.ln()
        })
    })
}

fn mean(v: &[f64]) -> f64 {
    Estimate::of(v).mean
}

/// The tuning's result: every candidate's training score, the one chosen, and the test.
#[derive(Debug, Clone)]
pub struct TuneReport {
    /// Candidates with their training scores (mean ln time per order), the configured first.
    pub trained: Vec<(Candidate, f64)>,
    /// The best on the training split.
    pub best: usize,
    /// Test: the configured values' mean ln time per order.
    pub test_default: f64,
    /// Test: the chosen one's.
    pub test_best: f64,
    /// Test: paired difference chosen - configured of ln time per order.
    pub test_difference: Estimate,
    /// The split, for the report.
    pub labels: (String, String),
}

/// Searches on `train`, reports on `test`.
pub fn tune(train: &Split, test: &Split, opts: &TuneOptions) -> Result<TuneReport, String> {
    let base = train.setups.first().ok_or("tune: no training day")?;
    let mut rng = ChaCha8Rng::seed_from_u64(opts.search_seed);
    let mut candidates = vec![Candidate::of(base)];
    candidates.extend((0..opts.candidates).map(|_| Candidate::draw(&mut rng)));
    let mut trained = Vec::with_capacity(candidates.len());
    for c in candidates {
        let s = scores(&c, train, opts.threads)?;
        trained.push((c, mean(&s)));
    }
    let best = (0..trained.len())
        .min_by(|&a, &b| trained[a].1.total_cmp(&trained[b].1))
        .unwrap_or(0);
    let d = scores(&trained[0].0, test, opts.threads)?;
    let b = scores(&trained[best].0, test, opts.threads)?;
    Ok(TuneReport {
        test_default: mean(&d),
        test_best: mean(&b),
        test_difference: paired_difference(&b, &d),
        trained,
        best,
        labels: (train.label.clone(), test.label.clone()),
    })
}

impl TuneReport {
    /// The printed report.
    pub fn table(&self) -> String {
        let mut s = String::new();
        let _ = writeln!(s, "train: {}", self.labels.0);
        let _ = writeln!(s, "test:  {} (never seen by the search)", self.labels.1);
        let _ = writeln!(
            s,
            "\ncandidates (score: mean ln of time per tack order, lower is better)"
        );
        for (k, (c, score)) in self.trained.iter().enumerate() {
            let tag = match (k, k == self.best) {
                (0, true) => "configured, best",
                (0, false) => "configured",
                (_, true) => "best",
                _ => "",
            };
            let _ = writeln!(
                s,
                "  {k:>3} {score:>8.4} (x{:>6.3} s)  {}  {tag}",
                score.exp(),
                c.describe()
            );
        }
        let pct = |e: f64| 100.0 * (e.exp() - 1.0);
        let d = &self.test_difference;
        let _ = writeln!(
            s,
            "\ntest: configured {:.4}, chosen {:.4}: chosen against configured {:+.1} % per \
             tack order (95 % interval {:+.1} % to {:+.1} %, {} paired runs)",
            self.test_default,
            self.test_best,
            pct(d.mean),
            pct(d.mean - d.ci95),
            pct(d.mean + d.ci95),
            d.n
        );
        s
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::BoatConfig;
    use std::path::Path;

    fn days(seed: u64) -> Vec<Setup> {
        let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
        drivers::sim::family::family("light-chop")
            .expect("family")
            .days(seed, 1)
            .into_iter()
            .map(|mut d| {
                d.duration = 200.0;
                Setup::with_scenario(
                    d,
                    &root.join("assets/missions/paper-trial.toml"),
                    BoatConfig::default(),
                )
                .expect("setup")
            })
            .collect()
    }

    #[test]
    fn the_choice_is_made_on_training_days_and_judged_on_others() {
        let train = Split {
            setups: days(1),
            seeds: vec![1, 2],
            label: "light-chop day seed 1, seeds 1-2".into(),
        };
        let test = Split {
            setups: days(2),
            seeds: vec![101, 102],
            label: "light-chop day seed 2, seeds 101-102".into(),
        };
        let opts = TuneOptions {
            candidates: 2,
            search_seed: 3,
            threads: 2,
        };
        let r = tune(&train, &test, &opts).expect("tune");
        assert_eq!(r.trained.len(), 3);
        assert_eq!(r.trained[0].0, Candidate::of(&train.setups[0]));
        let best_train = r.trained[r.best].1;
        assert!(r.trained.iter().all(|(_, s)| *s >= best_train));
        assert_eq!(r.test_difference.n, 2);
        let t = r.table();
        assert!(
            t.contains("train: light-chop day seed 1") && t.contains("never seen"),
            "{t}"
        );
        for (c, _) in &r.trained {
            let s = c.apply(&train.setups[0]);
            assert!(s.boat.pilot_params().helm.selector.exploration == c.exploration);
        }
    }
}
