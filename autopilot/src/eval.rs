//! `autopilot eval`: Monte Carlo comparison of the selection strategies over scenarios and seeds.
//!
//! Every strategy sails the same mission on every scenario with the same seeds, so each
//! comparison is paired on common random numbers: for a given seed the weather, the sea and the
//! sensor noise are the same whichever strategy helms. Per run the figures are means over its
//! tack orders; per scenario and strategy they are means over seeds with 95 % confidence
//! intervals, and differences against the paper's selector are paired by seed.
//!
//! Two oracles are chosen after the fact from the fixed runs. `oracle:static` is the fixed
//! procedure with the lowest mean time per order on the scenario. `oracle` knows the best
//! procedure for the weather at each tack: the run is cut into segments of
//! [`ORACLE_SEGMENT_S`], and in each segment it takes, seed by seed, the orders of the fixed
//! procedure with the lowest mean time per order there (over every seed). Where the weather
//! changes during the run (dying-breeze) it follows the change; elsewhere it is the static one
//! give or take the noise of its choice.

use crate::config::BoatConfig;
use crate::helm::Strategy;
use crate::sim::{self, OrderOutcome, SimOptions};
use crate::stats::{Estimate, paired_difference};
use serde::{Deserialize, Serialize};
use std::fmt::Write;
use std::io::IsTerminal;
use std::path::Path;
use std::sync::Mutex;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};

/// The version of the JSON document.
pub const SCHEMA: &str = "windward.eval/1";

/// Length of the segments in which the oracle picks its procedure, s.
pub const ORACLE_SEGMENT_S: f64 = 300.0;

/// How to evaluate.
#[derive(Debug, Clone, PartialEq)]
pub struct EvalOptions {
    /// Seeds per scenario and strategy (seeds 1..=N).
    pub seeds: u64,
    /// Simulated seconds per run; `None`: each scenario's own `duration`.
    pub duration: Option<f64>,
    /// Worker threads.
    pub threads: usize,
    /// Show progress on standard error when it is a terminal.
    pub progress: bool,
}

/// The figures of one run.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct RunFigures {
    /// Mean seconds from order to completion (NaN without an order).
    pub time_per_order: f64,
    /// Failed attempts per order.
    pub failed_per_order: f64,
    /// Distance made good lost per order, m.
    pub distance_lost: f64,
    /// Orders counted.
    pub orders: f64,
}

/// One strategy on one scenario.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct StrategyResult {
    /// `paper`, `adaptive`, `fixed:NAME`, `oracle` or `oracle:static`.
    pub strategy: String,
    /// Mean time per tack order, s.
    pub time_per_order: Estimate,
    /// Failed attempts per tack order.
    pub failed_per_order: Estimate,
    /// Distance made good lost per tack order, m.
    pub distance_lost_m: Estimate,
    /// Tack orders per run.
    pub orders_per_run: Estimate,
    /// Paired difference of time per order against the paper's selector, s (negative: faster).
    pub time_vs_paper: Option<Estimate>,
}

/// Every strategy on one scenario.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ScenarioResult {
    /// Scenario name.
    pub scenario: String,
    /// The fixed procedure `oracle:static` uses here.
    pub oracle: String,
    /// The procedure `oracle` uses in each segment of [`ORACLE_SEGMENT_S`], in time order.
    #[serde(default)]
    pub oracle_segments: Vec<String>,
    /// One row per strategy, then `oracle:static`, then `oracle` last.
    pub strategies: Vec<StrategyResult>,
}

/// The document `autopilot eval --json` prints.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct EvalResults {
    /// `windward.eval/1`.
    pub schema: String,
    /// Mission name.
    pub mission: String,
    /// Seeds per cell.
    pub seeds: u64,
    /// Simulated seconds per run (null: each scenario's own duration).
    pub duration_s: Option<f64>,
    /// Per scenario.
    pub scenarios: Vec<ScenarioResult>,
}

/// The orders of a report that count. An order still under way at the end counts (with the
/// time it had run, a lower bound) once it has run longer than the timeout, so that a strategy
/// stuck on a hopeless manoeuvre is not flattered by leaving it unfinished.
pub fn counted_orders(orders: &[sim::TackOrderRecord], timeout: f64) -> Vec<sim::TackOrderRecord> {
    orders
        .iter()
        .filter(|o| {
            o.outcome == OrderOutcome::Completed
                || (o.outcome == OrderOutcome::Unfinished && o.duration >= timeout)
        })
        .cloned()
        .collect()
}

/// The figures of a run from its counted orders.
pub fn figures_of(counted: &[sim::TackOrderRecord]) -> RunFigures {
    let n = counted.len() as f64;
    let mean = |f: &dyn Fn(&sim::TackOrderRecord) -> f64| {
        if counted.is_empty() {
            f64::NAN
        } else {
            counted.iter().map(f).sum::<f64>() / n
        }
    };
    RunFigures {
        time_per_order: mean(&|o| o.duration),
        failed_per_order: mean(&|o| f64::from(o.failed_attempts)),
        distance_lost: mean(&|o| o.distance_lost),
        orders: n,
    }
}

/// Runs `work` on `threads` scoped threads made by `builder`, and waits for them all.
///
/// A thread that cannot be started (the system's thread limit, memory) is an error naming
/// `--threads`, not a panic: `cancel` is then set, which `work` must watch to stop early, and
/// the error is returned once the threads already started have stopped.
pub fn run_workers<F>(
    threads: usize,
    builder: impl Fn() -> std::thread::Builder,
    cancel: &AtomicBool,
    work: &F,
) -> Result<(), String>
where
    F: Fn() + Sync,
{
    std::thread::scope(|scope| {
        for i in 0..threads.max(1) {
            if let Err(e) = builder()
                .name(format!("eval-{i}"))
                .spawn_scoped(scope, work)
            {
                cancel.store(true, Ordering::Relaxed);
                return Err(format!(
                    "--threads: cannot start worker thread {} of {threads}: {e}",
                    i + 1
                ));
            }
        }
        Ok(())
    })
}

/// Runs the evaluation.
pub fn run(
    scenarios_dir: &Path,
    mission: &Path,
    boat: &BoatConfig,
    opts: &EvalOptions,
) -> Result<EvalResults, String> {
    let (lo, hi) = crate::limits::SEEDS;
    if !(lo..=hi).contains(&opts.seeds) {
        return Err(format!(
            "--seeds: must be a whole number within [{lo}, {hi}], got {}",
            opts.seeds
        ));
    }
    let (lo, hi) = crate::limits::THREADS;
    if !(lo..=hi).contains(&(opts.threads as u64)) {
        return Err(format!(
            "--threads: must be a whole number within [{lo}, {hi}], got {}",
            opts.threads
        ));
    }
    if let Some(d) = opts.duration {
        crate::limits::DURATION_S
            .check(d)
            .map_err(|rule| format!("--duration: {rule}"))?;
    }
    let mut files: Vec<_> = std::fs::read_dir(scenarios_dir)
        .map_err(|e| format!("{}: cannot list: {e}", scenarios_dir.display()))?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
        .collect();
    files.sort();
    if files.is_empty() {
        return Err(format!(
            "{}: no scenario (*.toml) found",
            scenarios_dir.display()
        ));
    }
    let setups = files
        .iter()
        .map(|f| sim::Setup::load(f, mission, boat.clone()))
        .collect::<Result<Vec<_>, _>>()?;
    let config = &setups[0].boat;
    let mut strategies = vec![Strategy::Paper, Strategy::Aging, Strategy::Adaptive];
    let first_fixed = strategies.len();
    strategies.extend(
        config
            .helm_params()
            .helm_procedures()
            .into_iter()
            .map(Strategy::Fixed),
    );

    let jobs: Vec<(usize, usize, u64)> = (0..setups.len())
        .flat_map(|s| {
            (0..strategies.len()).flat_map(move |k| (1..=opts.seeds).map(move |seed| (s, k, seed)))
        })
        .collect();
    type Orders = Vec<sim::TackOrderRecord>;
    let results: Mutex<Vec<Option<Result<Orders, String>>>> = Mutex::new(vec![None; jobs.len()]);
    let next = AtomicUsize::new(0);
    let done = AtomicUsize::new(0);
    let show = opts.progress && std::io::stderr().is_terminal();
    let cancel = AtomicBool::new(false);
    let work = || {
        while !cancel.load(Ordering::Relaxed) {
            let i = next.fetch_add(1, Ordering::Relaxed);
            let Some(&(s, k, seed)) = jobs.get(i) else {
                break;
            };
            let setup = &setups[s];
            let o = SimOptions {
                seed,
                duration: opts.duration.unwrap_or(setup.scenario.duration),
                strategy: strategies[k],
                ..SimOptions::default()
            };
            let r = sim::run(setup, &o)
                .map(|rep| counted_orders(&rep.orders, setup.boat.tack.timeout_s));
            if let Ok(mut v) = results.lock() {
                v[i] = Some(r);
            }
            let d = done.fetch_add(1, Ordering::Relaxed) + 1;
            if show && (d.is_multiple_of(10) || d == jobs.len()) {
                eprint!("\reval: {d}/{} runs", jobs.len());
            }
        }
    };
    let workers = opts.threads.min(jobs.len());
    let started = run_workers(workers, std::thread::Builder::new, &cancel, &work);
    if show {
        eprintln!();
    }
    started?;
    let results = results
        .into_inner()
        .map_err(|_| "a worker thread panicked".to_string())?;

    let seeds = opts.seeds as usize;
    let mut out = Vec::new();
    for (s, setup) in setups.iter().enumerate() {
        let mut orders: Vec<Vec<&Orders>> = Vec::new();
        for k in 0..strategies.len() {
            let mut v = Vec::with_capacity(seeds);
            for seed in 0..seeds {
                let i = (s * strategies.len() + k) * seeds + seed;
                match &results[i] {
                    Some(Ok(f)) => v.push(f),
                    Some(Err(e)) => return Err(e.clone()),
                    None => return Err("a run did not finish".to_string()),
                }
            }
            orders.push(v);
        }
        let cell: Vec<Vec<RunFigures>> = orders
            .iter()
            .map(|runs| runs.iter().map(|o| figures_of(o)).collect())
            .collect();
        let col = |runs: &[RunFigures], f: fn(&RunFigures) -> f64| -> Vec<f64> {
            runs.iter().map(f).collect()
        };
        let row =
            |name: String, runs: &[RunFigures], paper: Option<&[RunFigures]>| StrategyResult {
                strategy: name,
                time_per_order: Estimate::of(&col(runs, |r| r.time_per_order)),
                failed_per_order: Estimate::of(&col(runs, |r| r.failed_per_order)),
                distance_lost_m: Estimate::of(&col(runs, |r| r.distance_lost)),
                orders_per_run: Estimate::of(&col(runs, |r| r.orders)),
                time_vs_paper: paper.map(|p| {
                    paired_difference(
                        &col(runs, |r| r.time_per_order),
                        &col(p, |r| r.time_per_order),
                    )
                }),
            };
        let mut rows: Vec<StrategyResult> = strategies
            .iter()
            .enumerate()
            .map(|(k, st)| {
                let paper = if k == 0 {
                    None
                } else {
                    Some(cell[0].as_slice())
                };
                row(st.name(), &cell[k], paper)
            })
            .collect();
        // The static oracle: the best fixed procedure here.
        let best = (first_fixed..strategies.len())
            .min_by(|&a, &b| {
                let m = |k: usize| {
                    let e = rows[k].time_per_order.mean;
                    if e.is_finite() { e } else { f64::INFINITY }
                };
                m(a).total_cmp(&m(b))
            })
            .unwrap_or(0);
        let oracle_name = rows[best].strategy.clone();
        let strip = |n: &str| n.strip_prefix("fixed:").unwrap_or(n).to_string();
        // The segment oracle: the best fixed procedure of each segment, seed by seed.
        let duration = opts.duration.unwrap_or(setup.scenario.duration);
        let segments = ((duration / ORACLE_SEGMENT_S).ceil() as usize).max(1);
        let segment = |o: &sim::TackOrderRecord| {
            ((o.time / ORACLE_SEGMENT_S).floor().max(0.0) as usize).min(segments - 1)
        };
        let mut picks = Vec::with_capacity(segments);
        for g in 0..segments {
            let mean_in = |k: usize| {
                let d: Vec<f64> = orders[k]
                    .iter()
                    .flat_map(|run| run.iter().filter(|o| segment(o) == g))
                    .map(|o| o.duration)
                    .collect();
                if d.is_empty() {
                    f64::INFINITY
                } else {
                    d.iter().sum::<f64>() / d.len() as f64
                }
            };
            let pick = (first_fixed..strategies.len())
                .min_by(|&a, &b| mean_in(a).total_cmp(&mean_in(b)))
                .unwrap_or(best);
            picks.push(if mean_in(pick).is_finite() {
                pick
            } else {
                best
            });
        }
        let segment_runs: Vec<RunFigures> = (0..seeds)
            .map(|seed| {
                let composed: Vec<sim::TackOrderRecord> = (0..segments)
                    .flat_map(|g| {
                        orders[picks[g]][seed]
                            .iter()
                            .filter(move |o| segment(o) == g)
                            .cloned()
                    })
                    .collect();
                figures_of(&composed)
            })
            .collect();
        rows.push(row(
            "oracle:static".to_string(),
            &cell[best],
            Some(cell[0].as_slice()),
        ));
        rows.push(row(
            "oracle".to_string(),
            &segment_runs,
            Some(cell[0].as_slice()),
        ));
        out.push(ScenarioResult {
            scenario: setup.scenario.name.clone(),
            oracle: strip(&oracle_name),
            oracle_segments: picks.iter().map(|&k| strip(&rows[k].strategy)).collect(),
            strategies: rows,
        });
    }
    Ok(EvalResults {
        schema: SCHEMA.to_string(),
        mission: setups[0].mission.name().to_string(),
        seeds: opts.seeds,
        duration_s: opts.duration,
        scenarios: out,
    })
}

impl EvalResults {
    /// The human-readable table.
    pub fn table(&self) -> String {
        let mut s = String::new();
        let _ = writeln!(
            s,
            "{} seeds x {} of `{}` per cell; means with 95 % confidence intervals",
            self.seeds,
            self.duration_s
                .map(|d| format!("{d} s"))
                .unwrap_or_else(|| "each scenario's duration".to_string()),
            self.mission
        );
        let ci = |e: &Estimate, d: usize| {
            if e.mean.is_finite() {
                format!("{:.*} ± {:.*}", d, e.mean, d, e.ci95)
            } else {
                "-".to_string()
            }
        };
        for sc in &self.scenarios {
            let _ = writeln!(
                s,
                "\n{} (oracle:static: {}; oracle by {} s segment: {})",
                sc.scenario,
                sc.oracle,
                ORACLE_SEGMENT_S,
                sc.oracle_segments.join(", ")
            );
            let _ = writeln!(
                s,
                "  {:<32} {:>16} {:>14} {:>14} {:>10} {:>18}",
                "strategy", "time/order s", "failed/order", "dmg lost m", "orders", "vs paper s"
            );
            for r in &sc.strategies {
                let _ = writeln!(
                    s,
                    "  {:<32} {:>16} {:>14} {:>14} {:>10} {:>18}",
                    r.strategy,
                    ci(&r.time_per_order, 1),
                    ci(&r.failed_per_order, 2),
                    ci(&r.distance_lost_m, 1),
                    format!("{:.1}", r.orders_per_run.mean),
                    r.time_vs_paper
                        .as_ref()
                        .map(|e| ci(e, 1))
                        .unwrap_or_else(|| "-".into()),
                );
            }
        }
        s
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sim::TackOrderRecord;
    use sailing::Tack;

    fn order(duration: f64, failed: u32, outcome: OrderOutcome) -> TackOrderRecord {
        TackOrderRecord {
            time: 0.0,
            to: Tack::Port,
            procedures: vec!["BasicTack".into()],
            failed_attempts: failed,
            duration,
            outcome,
            distance_lost: duration / 10.0,
            wind_speed: 2.0,
            attempts: Vec::new(),
            decision: Default::default(),
        }
    }

    #[test]
    fn a_thread_that_cannot_start_is_an_error_not_a_panic() {
        // The third thread asks for a stack larger than any address space.
        let made = AtomicUsize::new(0);
        let builder = || {
            let b = std::thread::Builder::new();
            if made.fetch_add(1, Ordering::Relaxed) == 2 {
                b.stack_size(1 << 50)
            } else {
                b
            }
        };
        let cancel = AtomicBool::new(false);
        let ran = AtomicUsize::new(0);
        let work = || {
            ran.fetch_add(1, Ordering::Relaxed);
            while !cancel.load(Ordering::Relaxed) {
                std::thread::yield_now();
            }
        };
        let e = run_workers(4, builder, &cancel, &work).expect_err("no third thread");
        assert!(
            e.starts_with("--threads: cannot start worker thread 3 of 4: "),
            "{e}"
        );
        assert!(cancel.load(Ordering::Relaxed));
        assert_eq!(ran.load(Ordering::Relaxed), 2, "the two started stopped");
        let cancel = AtomicBool::new(false);
        let count = AtomicUsize::new(0);
        let work = || {
            count.fetch_add(1, Ordering::Relaxed);
        };
        run_workers(3, std::thread::Builder::new, &cancel, &work).expect("three threads");
        assert_eq!(count.load(Ordering::Relaxed), 3);
    }

    #[test]
    fn numeric_options_are_bounded_before_anything_runs() {
        let boat = BoatConfig::default();
        let nowhere = Path::new("/nonexistent/scenarios");
        let mission = Path::new("/nonexistent/mission.toml");
        let ok = EvalOptions {
            seeds: 2,
            duration: None,
            threads: 2,
            progress: false,
        };
        let cases = [
            (
                EvalOptions {
                    threads: 0,
                    ..ok.clone()
                },
                "--threads: must be a whole number within [1, 256], got 0",
            ),
            (
                EvalOptions {
                    threads: 100_000,
                    ..ok.clone()
                },
                "--threads: must be a whole number within [1, 256], got 100000",
            ),
            (
                EvalOptions {
                    threads: usize::MAX,
                    ..ok.clone()
                },
                "--threads: must be",
            ),
            (
                EvalOptions {
                    seeds: 0,
                    ..ok.clone()
                },
                "--seeds: must be a whole number within [1, 10000], got 0",
            ),
            (
                EvalOptions {
                    seeds: u64::MAX,
                    ..ok.clone()
                },
                "--seeds: must be",
            ),
            (
                EvalOptions {
                    duration: Some(1e12),
                    ..ok.clone()
                },
                "--duration: must be within [1, 604800], got 1e12",
            ),
            (
                EvalOptions {
                    duration: Some(f64::NAN),
                    ..ok.clone()
                },
                "--duration: must be within",
            ),
            (
                EvalOptions {
                    duration: Some(-1.0),
                    ..ok.clone()
                },
                "--duration: must be within",
            ),
        ];
        for (opts, says) in cases {
            let e = run(nowhere, mission, &boat, &opts).expect_err("refused");
            assert!(e.starts_with(says), "{opts:?}: {e}");
        }
        let e = run(nowhere, mission, &boat, &ok).expect_err("no folder");
        assert!(e.contains("/nonexistent/scenarios"), "{e}");
    }

    #[test]
    fn orders_cut_off_do_not_count_and_hopeless_ones_do() {
        let orders = [
            order(4.0, 0, OrderOutcome::Completed),
            order(40.0, 1, OrderOutcome::Completed),
            order(3.0, 0, OrderOutcome::Abandoned),
            // Still under way at the end: counted only past the timeout, as a lower bound.
            order(5.0, 0, OrderOutcome::Unfinished),
            order(90.0, 2, OrderOutcome::Unfinished),
        ];
        let f = figures_of(&counted_orders(&orders, 30.0));
        assert_eq!(f.orders, 3.0);
        assert_eq!(f.time_per_order, (4.0 + 40.0 + 90.0) / 3.0);
        assert_eq!(f.failed_per_order, 1.0);
        assert!(figures_of(&[]).time_per_order.is_nan());
    }
}
