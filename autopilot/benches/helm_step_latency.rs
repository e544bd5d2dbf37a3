//! The distribution of one helming step's cost, step by step: the median says what a step
//! usually costs, the tail (p99, p99.9, the slowest) whether some step of the tack path
//! stalls (an allocation, a sort, a survival estimate at an order's start).
//!
//! Run with `cargo bench -p autopilot --bench helm_step_latency [-- STEPS]` (default 1,000,000
//! steps per case). Each step is timed on its own (`Instant`, whose own cost is printed and
//! is included in every figure); the slowest steps are listed with what the helm did in them.

use autopilot::config::BoatConfig;
use autopilot::helm::{Helm, HelmInput, HelmOutput, Mode, Order};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use sailing::Tack;
use std::time::Instant;

/// Steps timed per case when no count is given.
const DEFAULT_STEPS: usize = 1_000_000;
/// Steps sailed before timing (every path once, the records filled).
const WARM_UP_STEPS: u64 = 20_000;
/// Slowest steps listed per case.
const LISTED: usize = 3;

/// Steps of one scripted change of tack, the hold after it included.
const ORDER_STEPS: u64 = 330;
/// Steps held on the new tack after each order.
const HOLD_STEPS: u64 = 20;

/// The helm's input at step `i`: a sea-state wobble on heading and wind, and for the tack path
/// a change of tack ordered every [`ORDER_STEPS`] steps to the other side, the wind swinging
/// onto the new side after 40 steps every third order (a quick success) and after 250 steps
/// otherwise (timeouts and fallbacks first), then held.
fn input(i: u64, tacking: bool) -> HelmInput {
    let t = i as f64 * 0.1;
    let wobble_heading = 45.0 + (t * 0.7).sin() * 5.0;
    let wobble_wind = 40.0 + (t * 1.3).sin() * 4.0;
    if !tacking {
        return HelmInput {
            time: t,
            heading: wobble_heading,
            apparent_wind_angle: -wobble_wind,
            speed: 0.7,
            mode: Mode::Auto,
            order: Order::Hold { heading: 45.0 },
        };
    }
    let n = i / ORDER_STEPS;
    let k = i % ORDER_STEPS;
    let to = if n.is_multiple_of(2) {
        Tack::Starboard
    } else {
        Tack::Port
    };
    let swing = if n.is_multiple_of(3) { 40 } else { 250 };
    let side = if k >= swing { to.sign() } else { -to.sign() };
    let order = if k < ORDER_STEPS - HOLD_STEPS {
        Order::ChangeTack { to }
    } else {
        Order::Hold { heading: 45.0 }
    };
    HelmInput {
        time: t,
        heading: wobble_heading,
        apparent_wind_angle: side * wobble_wind,
        speed: 0.7,
        mode: Mode::Auto,
        order,
    }
}

/// One case: a strategy, and whether the helm is ordered to tack or holds a heading.
struct Case {
    name: &'static str,
    strategy: &'static str,
    tacking: bool,
}

/// Per-step nanoseconds of `steps` steps after the warm-up, and a note of what each did.
fn time_steps(case: &Case, steps: usize) -> Result<(Vec<u64>, Vec<&'static str>), String> {
    let mut config = BoatConfig::default();
    config.tack.timeout_s = 15.0;
    config.tack.strategy = case
        .strategy
        .parse()
        .map_err(|e| format!("strategy {}: {e}", case.strategy))?;
    let mut helm = Helm::new(&config.helm_params()).map_err(|e| e.to_string())?;
    let mut rng = ChaCha8Rng::seed_from_u64(1);
    for i in 0..WARM_UP_STEPS {
        std::hint::black_box(helm.step(&input(i, case.tacking), &mut rng));
    }
    let mut ns = Vec::with_capacity(steps);
    let mut what = Vec::with_capacity(steps);
    for k in 0..steps as u64 {
        let inp = input(WARM_UP_STEPS + k, case.tacking);
        let start = Instant::now();
        let out = std::hint::black_box(helm.step(std::hint::black_box(&inp), &mut rng));
        let elapsed = start.elapsed();
        ns.push(u64::try_from(elapsed.as_nanos()).unwrap_or(u64::MAX));
        what.push(describe(&out));
    }
    Ok((ns, what))
}

/// What a step did, by its events.
fn describe(out: &HelmOutput) -> &'static str {
    use autopilot::helm::HelmEvent as E;
    let events = out.events.as_slice();
    if events.iter().any(|e| matches!(e, E::AttemptFailed { .. })) {
        "attempt failed, next started"
    } else if events
        .iter()
        .any(|e| matches!(e, E::AttemptStarted { attempt: 1, .. }))
    {
        "order began (the sort)"
    } else if events.iter().any(|e| matches!(e, E::TackCompleted { .. })) {
        "tack completed"
    } else if events
        .iter()
        .any(|e| matches!(e, E::AttemptAbandoned { .. }))
    {
        "attempt abandoned"
    } else if events.is_empty() {
        "steering"
    } else {
        "other event"
    }
}

/// The `q` quantile of sorted values (nearest rank).
fn quantile(sorted: &[u64], q: f64) -> u64 {
    if sorted.is_empty() {
        return 0;
    }
    let rank = (q * sorted.len() as f64).ceil() as usize;
    sorted[rank.clamp(1, sorted.len()) - 1]
}

/// The cost of the timer itself: the median of timing nothing.
fn timer_overhead_ns() -> u64 {
    let mut v: Vec<u64> = (0..100_000)
        .map(|_| {
            let s = Instant::now();
            u64::try_from(std::hint::black_box(s).elapsed().as_nanos()).unwrap_or(u64::MAX)
        })
        .collect();
    v.sort_unstable();
    quantile(&v, 0.5)
}

fn main() -> Result<(), String> {
    // `cargo bench` passes `--bench`; a plain number is the step count.
    let steps = std::env::args()
        .skip(1)
        .find(|a| !a.starts_with('-'))
        .map(|a| a.parse::<usize>().map_err(|e| format!("STEPS: {a:?}: {e}")))
        .transpose()?
        .unwrap_or(DEFAULT_STEPS)
        .max(1);
    let cases = [
        Case {
            name: "hold heading",
            strategy: "aging",
            tacking: false,
        },
        Case {
            name: "tack, paper",
            strategy: "paper",
            tacking: true,
        },
        Case {
            name: "tack, aging",
            strategy: "aging",
            tacking: true,
        },
        Case {
            name: "tack, adaptive",
            strategy: "adaptive",
            tacking: true,
        },
    ];
    println!(
        "{steps} steps per case after {WARM_UP_STEPS} of warm-up; timer overhead {} ns \
         (included below)",
        timer_overhead_ns()
    );
    println!(
        "{:<16} {:>8} {:>8} {:>8} {:>9} {:>10} {:>8}",
        "case", "p50 ns", "p99 ns", "p99.9 ns", "p99.99 ns", "max ns", ">10 us"
    );
    let mut slowest = Vec::new();
    for case in &cases {
        let (ns, what) = time_steps(case, steps)?;
        let mut sorted = ns.clone();
        sorted.sort_unstable();
        let over = ns.iter().filter(|&&n| n > 10_000).count();
        println!(
            "{:<16} {:>8} {:>8} {:>8} {:>9} {:>10} {:>8}",
            case.name,
            quantile(&sorted, 0.5),
            quantile(&sorted, 0.99),
            quantile(&sorted, 0.999),
            quantile(&sorted, 0.9999),
            sorted.last().copied().unwrap_or(0),
            over
        );
        let mut by_cost: Vec<usize> = (0..ns.len()).collect();
        by_cost.sort_unstable_by(|&a, &b| ns[b].cmp(&ns[a]));
        for &k in by_cost.iter().take(LISTED) {
            slowest.push(format!(
                "  {:<16} step {:>8}: {:>8} ns ({})",
                case.name, k, ns[k], what[k]
            ));
        }
        // The tail by kind of step: is it the work, or the machine?
        let mut kinds: Vec<&str> = what.clone();
        kinds.sort_unstable();
        kinds.dedup();
        for kind in kinds {
            let mut of_kind: Vec<u64> = ns
                .iter()
                .zip(&what)
                .filter(|(_, w)| **w == kind)
                .map(|(n, _)| *n)
                .collect();
            of_kind.sort_unstable();
            slowest.push(format!(
                "  {:<16} {:<28} n {:>8}  p50 {:>6} ns  p99 {:>6} ns  max {:>8} ns",
                case.name,
                kind,
                of_kind.len(),
                quantile(&of_kind, 0.5),
                quantile(&of_kind, 0.99),
                of_kind.last().copied().unwrap_or(0)
            ));
        }
    }
    println!("slowest steps and the steps by what they did:");
    for line in slowest {
        println!("{line}");
    }
    Ok(())
}
