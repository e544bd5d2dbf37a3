//! `autopilot eval --bench`: the speed of the whole loop (physics, sensors, autopilot) on one
//! core, in simulated seconds per second on a core, and the clairvoyant yardstick's cost beside a
//! plain run, measured in one command on one thread: the lock-step yardstick and the sequential
//! one it replaced, alternated day by day (their figures checked equal), and where the
//! branches' simulated time goes, per procedure.

use super::clairvoyant::{self, BranchCost, Method};
use crate::helm::Strategy;
use crate::sim::{self, Setup, SimOptions};
use std::fmt::Write;
use std::time::Instant;

/// What the bench measured for one scenario.
#[derive(Debug, Clone, PartialEq)]
pub struct BenchFigures {
    /// Scenario name.
    pub scenario: String,
    /// Mean seconds on a core of one sail of `loop_s` simulated seconds (the total over
    /// `loops` sails, long enough that the scheduler's tick does not matter, divided).
    pub loop_mean_s: f64,
    /// Simulated seconds per sail.
    pub loop_s: f64,
    /// Sails timed.
    pub loops: usize,
    /// Wall seconds of the plain whole-day sails (the default strategy).
    pub plain_s: f64,
    /// Wall seconds of their yardsticks (replay and branches).
    pub yardstick_s: f64,
    /// Wall seconds of the same yardsticks sailed one branch after another (the sequential
    /// reference, [`clairvoyant::order_yardstick_sequential`]).
    pub sequential_s: f64,
    /// Orders measured by the yardstick.
    pub orders: usize,
    /// The yardstick's steps: replay, and branches per procedure.
    pub cost: BranchCost,
    /// The sequential reference's.
    pub sequential_cost: BranchCost,
    /// The control step, s.
    pub dt: f64,
}

impl BenchFigures {
    /// Simulated seconds per wall second of the loop.
    pub fn real_time_factor(&self) -> f64 {
        self.loop_s / self.loop_mean_s
    }
}

/// A stopwatch of this thread's time on a core: the scheduler's run time
/// (`/proc/thread-self/schedstat`, ns) where Linux gives it, so that a loaded machine does
/// not slow the figures; wall-clock time elsewhere.
#[derive(Debug, Clone, Copy)]
pub struct Stopwatch {
    cpu: Option<u64>,
    wall: Instant,
}

fn thread_cpu_ns() -> Option<u64> {
    let text = std::fs::read_to_string("/proc/thread-self/schedstat").ok()?;
    text.split_whitespace().next()?.parse().ok()
}

impl Stopwatch {
    /// Started now.
    pub fn start() -> Self {
        Self {
            cpu: thread_cpu_ns(),
            wall: Instant::now(),
        }
    }

    /// Seconds since the start.
    pub fn seconds(&self) -> f64 {
        match (self.cpu, thread_cpu_ns()) {
            (Some(a), Some(b)) => b.saturating_sub(a) as f64 * 1e-9,
            _ => self.wall.elapsed().as_secs_f64(),
        }
    }

    /// Whether it counts time on a core (not wall-clock time).
    pub fn on_core() -> bool {
        thread_cpu_ns().is_some()
    }
}

/// Times `loops` sails of `loop_s` s (seeds 1..) and `days` whole-day sails with their
/// yardstick, on this thread.
pub fn bench(setup: &Setup, loop_s: f64, loops: usize, days: u64) -> Result<BenchFigures, String> {
    let strategy = setup.boat.tack.strategy;
    let loops = loops.max(1);
    let t = Stopwatch::start();
    for seed in 1..=loops as u64 {
        let opts = SimOptions {
            seed,
            duration: loop_s,
            strategy,
            ..SimOptions::default()
        };
        std::hint::black_box(sim::run(setup, &opts)?);
    }
    let loop_mean_s = t.seconds() / loops as f64;
    let (mut plain_s, mut yardstick_s, mut sequential_s, mut orders) = (0.0, 0.0, 0.0, 0);
    let (mut cost, mut sequential_cost) = (BranchCost::default(), BranchCost::default());
    let opts_of = |seed| SimOptions {
        seed,
        duration: setup.scenario.duration,
        strategy: Strategy::Aging,
        ..SimOptions::default()
    };
    for seed in 1..=days {
        let opts = opts_of(seed);
        let t = Stopwatch::start();
        let (report, steps) = sim::run_traced(setup, &opts)?;
        plain_s += t.seconds();
        // Alternated, so that a change in the machine's load falls on both alike.
        let timed = |method| -> Result<_, String> {
            let mut c = BranchCost::default();
            let t = Stopwatch::start();
            let y = clairvoyant::yardstick_with(setup, &opts, &report, &steps, method, &mut c)?;
            Ok((y, t.seconds(), c))
        };
        let ((lock, lock_s, c), (seq, seq_s, d)) = if seed % 2 == 1 {
            let a = timed(Method::LockStep)?;
            (a, timed(Method::Sequential)?)
        } else {
            let b = timed(Method::Sequential)?;
            (timed(Method::LockStep)?, b)
        };
        if !clairvoyant::same_bits(&lock, &seq) {
            return Err(format!(
                "bench: the lock-step yardstick differs from the sequential one on {} seed {seed}",
                setup.scenario.name
            ));
        }
        yardstick_s += lock_s;
        sequential_s += seq_s;
        orders += lock.len();
        cost.add(&c);
        sequential_cost.add(&d);
    }
    Ok(BenchFigures {
        scenario: setup.scenario.name.clone(),
        loop_mean_s,
        loop_s,
        loops,
        plain_s,
        yardstick_s,
        sequential_s,
        orders,
        cost,
        sequential_cost,
        dt: 1.0 / opts_of(1).control_hz,
    })
}

/// The printed table, then per scenario the simulated seconds per order of the yardstick's
/// branches, by procedure.
pub fn table(figures: &[BenchFigures]) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "{:<16} {:>12} {:>12} {:>12} {:>12} {:>8} {:>14} {:>8}",
        "scenario",
        "loop mean",
        "real time x",
        "plain day s",
        "yardstick s",
        "ratio",
        "sequential s",
        "ratio"
    );
    for f in figures {
        let plain = f.plain_s.max(1e-12);
        let _ = writeln!(
            s,
            "{:<16} {:>9.2} ms {:>12.0} {:>12.2} {:>12.2} {:>7.2}x {:>14.2} {:>7.2}x",
            f.scenario,
            f.loop_mean_s * 1e3,
            f.real_time_factor(),
            f.plain_s,
            f.yardstick_s,
            f.yardstick_s / plain,
            f.sequential_s,
            f.sequential_s / plain,
        );
    }
    let _ = writeln!(
        s,
        "(loop: mean of {} sails of {} s each, the configured strategy; yardstick: every order \
         of whole-day aging sails forked and each procedure sailed, lock-step, against those \
         sails plain; sequential: the same, one branch after another, alternated with it and \
         checked equal; one thread; {})",
        figures.first().map_or(0, |f| f.loops),
        figures.first().map_or(0.0, |f| f.loop_s),
        if Stopwatch::on_core() {
            "the thread's time on a core, from the scheduler"
        } else {
            "wall-clock time"
        }
    );
    for f in figures {
        for (method, cost) in [("yardstick", &f.cost), ("sequential", &f.sequential_cost)] {
            let per = |steps: u64| steps as f64 * f.dt / (cost.orders.max(1)) as f64;
            let _ = write!(
                s,
                "{} {method}: {} orders; simulated s per order: replay {:.1}, branches {:.1} (",
                f.scenario,
                cost.orders,
                per(cost.replay_steps),
                per(cost.branch_steps()),
            );
            let parts: Vec<String> = crate::helm::procedure::NAMES
                .iter()
                .zip(&cost.steps)
                .filter(|(_, n)| **n > 0)
                .map(|(name, n)| format!("{name} {:.1}", per(*n)))
                .collect();
            let _ = writeln!(s, "{})", parts.join(", "));
        }
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::BoatConfig;
    use std::path::Path;

    #[test]
    fn the_stopwatch_counts_time_spent_working() {
        let t = Stopwatch::start();
        let wall = Instant::now();
        let mut x = 0u64;
        while t.seconds() < 0.02 {
            x = x.wrapping_mul(6364136223846793005).wrapping_add(1);
            assert!(wall.elapsed().as_secs() < 30, "the stopwatch never moved");
        }
        std::hint::black_box(x);
        assert!(t.seconds() >= 0.02);
    }

    #[test]
    fn the_bench_times_the_loop_and_the_yardstick() {
        let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
        let setup = Setup::load(
            &root.join("assets/scenarios/medium-flat.toml"),
            &root.join("assets/missions/paper-trial.toml"),
            BoatConfig::default(),
        )
        .expect("setup");
        let mut short = setup.clone();
        short.scenario.duration = 120.0;
        let f = bench(&short, 5.0, 3, 1).expect("bench");
        assert_eq!((f.loops, f.loop_s), (3, 5.0));
        assert!(f.loop_mean_s >= 0.0 && f.plain_s >= 0.0, "{f:?}");
        assert!(f.orders > 0, "{f:?}");
        assert_eq!(f.cost.orders, f.orders as u64);
        assert!(
            f.cost.branch_steps() > 0 && f.cost.replay_steps > 0,
            "{f:?}"
        );
        let t = table(&[f]);
        assert!(
            t.contains("medium-flat") && t.contains("real time x") && t.contains("branches"),
            "{t}"
        );
    }
}
