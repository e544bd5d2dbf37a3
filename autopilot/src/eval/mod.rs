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
//!
//! With `--clairvoyant` the learning strategies' runs are measured against the clairvoyant
//! yardstick as well ([`clairvoyant`]): every order's best procedure sailed from the order's
//! exact state. Modules: [`plan`] (the jobs), [`figures`] (what a run keeps), [`results`] (the
//! means, intervals, oracles and the table), [`shard`] (`--shard K/N` and the merge),
//! [`summary`] (`eval summary`: issue 15's targets judged from results), [`station`]
//! (`eval --station`: station keeping per day), [`exact`] (numbers that read back bit for bit).

pub mod bench;
pub mod clairvoyant;
pub mod exact;
pub mod figures;
pub mod plan;
pub mod results;
pub mod shard;
pub mod station;
pub mod summary;
pub mod tune;

pub use figures::{RunData, RunFigures, counted_orders, figures_of};
pub use plan::{Plan, PlanHeader};
pub use results::{EvalResults, SCHEMA, ScenarioResult, StrategyResult};
pub use shard::{Shard, ShardFile};

use crate::config::BoatConfig;
use crate::sim::{self, SimOptions};
use drivers::sim::Scenario;
use figures::RunData as Run;
use std::io::IsTerminal;
use std::path::Path;
use std::sync::Mutex;
use std::sync::atomic::{AtomicBool, AtomicU64, AtomicUsize, Ordering};

/// Length of the segments in which the oracle picks its procedure, s.
pub const ORACLE_SEGMENT_S: f64 = 300.0;

/// How to evaluate.
#[derive(Debug, Clone, PartialEq)]
pub struct EvalOptions {
    /// Seeds per scenario and strategy (seeds `first_seed ..= first_seed + seeds - 1`).
    pub seeds: u64,
    /// The first seed.
    pub first_seed: u64,
    /// Simulated seconds per run; `None`: each scenario's own `duration`.
    pub duration: Option<f64>,
    /// Worker threads.
    pub threads: usize,
    /// Show progress on standard error when it is a terminal.
    pub progress: bool,
    /// Measure the learning strategies against the clairvoyant yardstick.
    pub clairvoyant: bool,
    /// Run only this share of the plan.
    pub shard: Option<Shard>,
}

impl Default for EvalOptions {
    fn default() -> Self {
        Self {
            seeds: 100,
            first_seed: 1,
            duration: None,
            threads: 1,
            progress: false,
            clairvoyant: false,
            shard: None,
        }
    }
}

/// Seconds the workers spent on a core (wall-clock where the system does not say), summed
/// over them: in the plain sails, and in the
/// clairvoyant yardstick's replays and branches (`--clairvoyant`).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct EvalCost {
    /// The plain sails, s.
    pub plain_s: f64,
    /// The yardstick, s.
    pub yardstick_s: f64,
    /// Plain sails of the strategies the yardstick measured, s (what its cost compares to).
    pub measured_plain_s: f64,
}

impl EvalCost {
    /// The line the command prints.
    pub fn summary(&self) -> String {
        if self.yardstick_s > 0.0 {
            format!(
                "clairvoyant yardstick: {:.1} s beside {:.1} s for the same runs plain ({:.2}x their cost); \
                 {:.1} s of plain runs in all",
                self.yardstick_s,
                self.measured_plain_s,
                self.yardstick_s / self.measured_plain_s.max(1e-9),
                self.plain_s
            )
        } else {
            format!("{:.1} s of plain runs", self.plain_s)
        }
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

fn check(opts: &EvalOptions) -> Result<(), String> {
    let (lo, hi) = crate::limits::SEEDS;
    if !(lo..=hi).contains(&opts.seeds) {
        return Err(format!(
            "--seeds: must be a whole number within [{lo}, {hi}], got {}",
            opts.seeds
        ));
    }
    if opts.first_seed.checked_add(opts.seeds).is_none() {
        return Err(format!(
            "--first-seed: {} + {} seeds passes the largest seed",
            opts.first_seed, opts.seeds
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
    Ok(())
}

/// Runs the evaluation over the scenario files of `scenarios_dir`.
pub fn run(
    scenarios_dir: &Path,
    mission: &Path,
    boat: &BoatConfig,
    opts: &EvalOptions,
) -> Result<EvalResults, String> {
    check(opts)?;
    let scenarios = plan::load_folder(scenarios_dir)?;
    let plan = plan_of(scenarios, mission, boat, opts)?;
    let (runs, _) = execute(&plan, opts)?;
    let runs = runs.into_iter().map(|(_, r)| r).collect::<Vec<_>>();
    results::aggregate(&plan.header, &runs)
}

/// The plan of an evaluation over `scenarios` (options checked first).
pub fn plan_of(
    scenarios: Vec<Scenario>,
    mission: &Path,
    boat: &BoatConfig,
    opts: &EvalOptions,
) -> Result<Plan, String> {
    check(opts)?;
    Plan::new(
        scenarios,
        mission,
        boat,
        (opts.first_seed, opts.seeds),
        opts.duration,
        opts.clairvoyant,
    )
}

/// One job: the sail, and the yardstick when the plan measures its strategy.
fn run_job(plan: &Plan, job: plan::Job, cost: &[AtomicU64; 3]) -> Result<Run, String> {
    let setup = plan.setup(job.scenario, job.strategy);
    let o = SimOptions {
        seed: job.seed,
        duration: plan.header.scenarios[job.scenario].duration_s,
        strategy: plan.strategies[job.strategy],
        ..SimOptions::default()
    };
    let started = bench::Stopwatch::start();
    let (report, steps) = sim::run_traced(setup, &o)?;
    let plain = (started.seconds() * 1e9) as u64;
    cost[0].fetch_add(plain, Ordering::Relaxed);
    let mut run = Run::of(&report, setup.boat.tack.timeout_s);
    if plan.measures(job.strategy) {
        let started = bench::Stopwatch::start();
        run.yardstick = Some(clairvoyant::yardstick(setup, &o, &report, &steps)?);
        cost[1].fetch_add((started.seconds() * 1e9) as u64, Ordering::Relaxed);
        cost[2].fetch_add(plain, Ordering::Relaxed);
    }
    Ok(run)
}

/// Runs `f` on every job on `threads` threads (no more than there are jobs), and returns the
/// results in the jobs' order; the first error is returned. `tick` is told how many are done
/// after each one.
pub fn parallel_map<J, R, F>(
    threads: usize,
    jobs: &[J],
    tick: &(dyn Fn(usize) + Sync),
    f: F,
) -> Result<Vec<R>, String>
where
    J: Sync,
    R: Send,
    F: Fn(&J) -> Result<R, String> + Sync,
{
    let results: Mutex<Vec<Option<Result<R, String>>>> =
        Mutex::new(std::iter::repeat_with(|| None).take(jobs.len()).collect());
    let next = AtomicUsize::new(0);
    let done = AtomicUsize::new(0);
    let cancel = AtomicBool::new(false);
    let work = || {
        while !cancel.load(Ordering::Relaxed) {
            let i = next.fetch_add(1, Ordering::Relaxed);
            let Some(job) = jobs.get(i) else {
                break;
            };
            let r = f(job);
            if let Ok(mut v) = results.lock() {
                v[i] = Some(r);
            }
            tick(done.fetch_add(1, Ordering::Relaxed) + 1);
        }
    };
    run_workers(
        threads.min(jobs.len()).max(1),
        std::thread::Builder::new,
        &cancel,
        &work,
    )?;
    results
        .into_inner()
        .map_err(|_| "a worker thread panicked".to_string())?
        .into_iter()
        .map(|r| r.unwrap_or_else(|| Err("a run did not finish".to_string())))
        .collect()
}

/// Runs the plan's jobs (the shard's share of them with `opts.shard`) on `opts.threads`
/// threads; returns each with its position in the plan, in order, and what it cost.
pub fn execute(plan: &Plan, opts: &EvalOptions) -> Result<(Vec<(usize, Run)>, EvalCost), String> {
    let jobs: Vec<(usize, plan::Job)> = plan
        .jobs()
        .into_iter()
        .enumerate()
        .filter(|(i, _)| opts.shard.is_none_or(|s| s.takes(*i)))
        .collect();
    let cost = [AtomicU64::new(0), AtomicU64::new(0), AtomicU64::new(0)];
    let show = opts.progress && std::io::stderr().is_terminal();
    let total = jobs.len();
    let tick = |d: usize| {
        if show && (d.is_multiple_of(10) || d == total) {
            eprint!("\reval: {d}/{total} runs");
        }
    };
    let runs = parallel_map(opts.threads, &jobs, &tick, |&(i, job)| {
        run_job(plan, job, &cost).map(|r| (i, r))
    });
    if show {
        eprintln!();
    }
    let runs = runs?;
    let secs = |a: &AtomicU64| a.load(Ordering::Relaxed) as f64 * 1e-9;
    Ok((
        runs,
        EvalCost {
            plain_s: secs(&cost[0]),
            yardstick_s: secs(&cost[1]),
            measured_plain_s: secs(&cost[2]),
        },
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parallel_map_keeps_the_jobs_order_and_reports_an_error() {
        let jobs: Vec<u64> = (0..50).collect();
        let ticks = AtomicUsize::new(0);
        let tick = |_: usize| {
            ticks.fetch_add(1, Ordering::Relaxed);
        };
        let squares = parallel_map(3, &jobs, &tick, |&j| Ok(j * j)).expect("all ran");
        assert_eq!(squares, jobs.iter().map(|j| j * j).collect::<Vec<_>>());
        assert_eq!(ticks.load(Ordering::Relaxed), 50);
        let e = parallel_map(2, &jobs, &|_| {}, |&j| {
            if j == 7 {
                Err(format!("job {j} failed"))
            } else {
                Ok(j)
            }
        })
        .expect_err("one failed");
        assert_eq!(e, "job 7 failed");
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
            threads: 2,
            ..EvalOptions::default()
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
}
