//! The clairvoyant yardstick: at every tack order of a run, the whole simulated world (boat,
//! weather, waves, sensors, every random stream, the autopilot) is forked and every procedure
//! is sailed from that exact state, the same random numbers driving the weather, the sea and
//! the sensors, until the order completes; the quickest is the order's clairvoyant time.
//!
//! A branch sails one procedure as `fixed:NAME` does (retried on a timeout, no stall watcher)
//! and stops at [`CAP_FACTOR`] x the configured timeout, or as soon as it can no longer beat
//! the best branch so far (branch and bound: only the minimum is wanted). The paper's four
//! procedures are sailed first, so that the minimum over them is exact as well as the minimum
//! over every procedure the helm can carry (`helm::procedure::NAMES`). An order no branch
//! completes within the cap counts the cap, a lower bound, and is flagged.

use crate::helm::procedure::{PAPER_NAMES, ProcedureId};
use crate::helm::{HelmEvent, Strategy};
use crate::sim::{self, OrderOutcome, SimOptions, SimReport, World};
use serde::{Deserialize, Serialize};

/// A branch stops after this many configured timeouts.
pub const CAP_FACTOR: f64 = 3.0;

/// One tack order of a run against its clairvoyant times.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct OrderYardstick {
    /// Time of the order, s.
    #[serde(with = "super::exact")]
    pub time: f64,
    /// The strategy's own time for it, s (NaN when it did not complete).
    #[serde(with = "super::exact")]
    pub actual: f64,
    /// The quickest of the paper's four procedures from the order's state, s.
    #[serde(with = "super::exact")]
    pub best_four: f64,
    /// The quickest of every procedure the helm can carry, s.
    #[serde(with = "super::exact")]
    pub best_all: f64,
    /// The procedure that gave `best_all`.
    pub procedure: String,
    /// No branch completed within the cap: the times are the cap, a lower bound.
    pub capped: bool,
}

/// The procedures a branch may sail, the paper's four first: the helm's own list, then every
/// other procedure `build` knows.
pub fn candidates(helm: &[ProcedureId]) -> Vec<ProcedureId> {
    let mut all: Vec<ProcedureId> = helm.to_vec();
    for p in ProcedureId::all() {
        if !all.contains(&p) {
            all.push(p);
        }
    }
    let four = |p: &ProcedureId| PAPER_NAMES.contains(&p.name());
    let (mut first, rest): (Vec<_>, Vec<_>) = all.into_iter().partition(four);
    first.extend(rest);
    first
}

/// Sails `procedure` from `world` (forked just before the step that begins the order) until
/// the order completes, and returns its time; `None` when it did not complete within `bound`
/// seconds (or the order was cut off).
pub fn branch(
    world: &World,
    setup: &sim::Setup,
    procedure: ProcedureId,
    extra: &[ProcedureId],
    bound: f64,
) -> Result<Option<f64>, String> {
    let mut w = world.with_strategy(setup, Strategy::Fixed(procedure), extra)?;
    let (t0, out) = w.step();
    if !sim::began_order(&out) {
        return Ok(None);
    }
    let mut events = out.helm_events;
    loop {
        for e in &events {
            match e {
                HelmEvent::TackCompleted { time, .. } => return Ok(Some(time - t0)),
                HelmEvent::AttemptAbandoned { .. } => return Ok(None),
                _ => {}
            }
        }
        let (t, out) = w.step();
        if t - t0 > bound {
            return Ok(None);
        }
        events = out.helm_events;
    }
}

/// The clairvoyant times of one order, from `world` just before its first step. `actual` is
/// the strategy's time and `first` the procedure it completed with, sailed first so that the
/// bound is tight from the start.
pub fn order_yardstick(
    world: &World,
    setup: &sim::Setup,
    order: (f64, f64),
    first: Option<ProcedureId>,
    candidates: &[ProcedureId],
) -> Result<OrderYardstick, String> {
    let cap = CAP_FACTOR * setup.boat.tack.timeout_s;
    let is_four = |p: &ProcedureId| PAPER_NAMES.contains(&p.name());
    let mut list: Vec<ProcedureId> = first.filter(is_four).into_iter().collect();
    for p in candidates {
        if !list.contains(p) {
            list.push(*p);
        }
    }
    let (mut four, mut all) = (f64::INFINITY, f64::INFINITY);
    let mut best = None;
    for p in list {
        let bound = if is_four(&p) { four } else { all }.min(cap);
        if let Some(t) = branch(world, setup, p, candidates, bound)? {
            if is_four(&p) && t < four {
                four = t;
            }
            if t < all {
                all = t;
                best = Some(p);
            }
        }
    }
    let capped = !all.is_finite();
    Ok(OrderYardstick {
        time: order.0,
        actual: order.1,
        best_four: if four.is_finite() { four } else { cap },
        best_all: if capped { cap } else { all },
        procedure: best.map_or("-", |p| p.name()).to_string(),
        capped,
    })
}

/// Replays the run of `report` (sailed with `opts`, its orders begun at `order_steps`) and
/// measures each of its orders against the clairvoyant times.
pub fn yardstick(
    setup: &sim::Setup,
    opts: &SimOptions,
    report: &SimReport,
    order_steps: &[u64],
) -> Result<Vec<OrderYardstick>, String> {
    if order_steps.len() != report.orders.len() {
        return Err(format!(
            "clairvoyant yardstick: {} order steps for {} orders",
            order_steps.len(),
            report.orders.len()
        ));
    }
    let helm = setup.boat.helm_params().helm_procedures();
    let candidates = candidates(&helm);
    let mut world = World::new(setup, opts)?;
    let mut out = Vec::with_capacity(order_steps.len());
    let mut step = 0u64;
    for (order, &at) in report.orders.iter().zip(order_steps) {
        while step < at {
            world.step();
            step += 1;
        }
        let actual = if order.outcome == OrderOutcome::Completed {
            order.duration
        } else {
            f64::NAN
        };
        let first = order
            .attempts
            .iter()
            .rev()
            .find(|a| a.end_reason == sim::AttemptEnd::Success)
            .and_then(|a| ProcedureId::from_name(&a.procedure));
        out.push(order_yardstick(
            &world,
            setup,
            (order.time, actual),
            first,
            &candidates,
        )?);
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::BoatConfig;
    use std::path::Path;

    fn setup(scenario: &str) -> sim::Setup {
        let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
        sim::Setup::load(
            &root.join("assets/scenarios").join(scenario),
            &root.join("assets/missions/paper-trial.toml"),
            BoatConfig::default(),
        )
        .expect("setup")
    }

    /// A sail of `fixed:NAME` on a shipped scenario, traced.
    fn fixed_sail(
        scenario: &str,
        name: &str,
        seed: u64,
        duration: f64,
    ) -> (sim::Setup, SimOptions, SimReport, Vec<u64>) {
        let s = setup(scenario);
        let opts = SimOptions {
            seed,
            duration,
            strategy: Strategy::Fixed(ProcedureId::from_name(name).expect("known")),
            ..SimOptions::default()
        };
        let (report, steps) = sim::run_traced(&s, &opts).expect("sail");
        (s, opts, report, steps)
    }

    #[test]
    fn the_four_come_first_and_every_known_procedure_is_a_candidate() {
        let helm: Vec<ProcedureId> = PAPER_NAMES
            .iter()
            .rev()
            .filter_map(|n| ProcedureId::from_name(n))
            .collect();
        let c = candidates(&helm);
        assert_eq!(c.len(), crate::helm::procedure::NAMES.len());
        for (k, p) in c.iter().enumerate() {
            assert_eq!(PAPER_NAMES.contains(&p.name()), k < PAPER_NAMES.len());
        }
    }

    #[test]
    fn a_fixed_strategys_order_is_no_quicker_than_its_own_branch() {
        // Sailing fixed:BasicTack, the BasicTack branch from each order's state is the same
        // sail, step for step: the same time. The clairvoyant time is never longer.
        let (s, opts, report, steps) = fixed_sail("medium-flat.toml", "BasicTack", 4, 240.0);
        let y = yardstick(&s, &opts, &report, &steps).expect("yardstick");
        assert!(y.len() >= 3, "{} orders", y.len());
        let completed = y.iter().filter(|o| o.actual.is_finite()).count();
        assert!(completed >= 3, "{y:?}");
        for o in y.iter().filter(|o| o.actual.is_finite()) {
            assert!(o.best_four <= o.actual + 1e-9, "{o:?}");
            assert!(o.best_all <= o.best_four, "{o:?}");
            assert!(!o.capped);
        }
    }

    #[test]
    fn the_branch_of_the_strategys_own_procedure_repeats_its_time() {
        let (s, opts, report, steps) = fixed_sail("light-flat.toml", "BasicJibe", 2, 200.0);
        let jibe = ProcedureId::from_name("BasicJibe").expect("known");
        let candidates = candidates(&s.boat.helm_params().helm_procedures());
        let mut world = World::new(&s, &opts).expect("world");
        let order = report
            .orders
            .iter()
            .position(|o| o.outcome == OrderOutcome::Completed)
            .expect("an order completed");
        for _ in 0..steps[order] {
            world.step();
        }
        let t = branch(&world, &s, jibe, &candidates, 1000.0)
            .expect("branch")
            .expect("completes");
        assert!(
            (t - report.orders[order].duration).abs() < 1e-9,
            "branch {t} against the run's {}",
            report.orders[order].duration
        );
    }
}
