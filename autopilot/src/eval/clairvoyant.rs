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

/// Whether two yardsticks are the same, bit for bit (NaN equal to itself: `actual` is NaN for
/// an order that did not complete).
pub fn same_bits(a: &[OrderYardstick], b: &[OrderYardstick]) -> bool {
    let key = |o: &OrderYardstick| {
        (
            [o.time, o.actual, o.best_four, o.best_all].map(f64::to_bits),
            o.procedure.clone(),
            o.capped,
        )
    };
    a.len() == b.len() && a.iter().zip(b).all(|(x, y)| key(x) == key(y))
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
    branch_counted(world, setup, procedure, extra, bound).map(|(t, _)| t)
}

/// [`branch`], and the control steps it sailed.
fn branch_counted(
    world: &World,
    setup: &sim::Setup,
    procedure: ProcedureId,
    extra: &[ProcedureId],
    bound: f64,
) -> Result<(Option<f64>, u64), String> {
    let mut w = world.with_strategy(setup, Strategy::Fixed(procedure), extra)?;
    let (t0, out) = w.step();
    let mut steps = 1;
    if !sim::began_order(&out) {
        return Ok((None, steps));
    }
    let mut events = out.helm_events;
    loop {
        for e in &events {
            match e {
                HelmEvent::TackCompleted { time, .. } => return Ok((Some(time - t0), steps)),
                HelmEvent::AttemptAbandoned { .. } => return Ok((None, steps)),
                _ => {}
            }
        }
        let (t, out) = w.step();
        steps += 1;
        if t - t0 > bound {
            return Ok((None, steps));
        }
        events = out.helm_events;
    }
}

/// What the yardstick's branches cost, counted in control steps: per procedure (in
/// `helm::procedure::NAMES` order) the branches begun and the steps they sailed, and the
/// steps of the replay that carries the world from one order to the next.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct BranchCost {
    /// Orders measured.
    pub orders: u64,
    /// Branches begun, per procedure.
    pub branches: Vec<u64>,
    /// Control steps sailed in branches, per procedure.
    pub steps: Vec<u64>,
    /// Control steps of the replay.
    pub replay_steps: u64,
}

impl BranchCost {
    fn count(&mut self, p: ProcedureId, branches: u64, steps: u64) {
        let k = ProcedureId::all().position(|q| q == p).unwrap_or(0);
        let n = crate::helm::procedure::NAMES.len();
        self.branches.resize(n, 0);
        self.steps.resize(n, 0);
        self.branches[k] += branches;
        self.steps[k] += steps;
    }

    /// Control steps sailed in branches, all procedures.
    pub fn branch_steps(&self) -> u64 {
        self.steps.iter().sum()
    }

    /// Adds `other`'s counts to these.
    pub fn add(&mut self, other: &BranchCost) {
        self.orders += other.orders;
        self.replay_steps += other.replay_steps;
        for (k, p) in ProcedureId::all().enumerate() {
            let b = other.branches.get(k).copied().unwrap_or(0);
            let s = other.steps.get(k).copied().unwrap_or(0);
            if b > 0 || s > 0 {
                self.count(p, b, s);
            }
        }
    }
}

/// The order in which the branches of one order are listed (what breaks a tie between two
/// procedures of equal time: the first listed wins): the strategy's own successful procedure
/// first when it is one of the paper's four, then `candidates` (the four, then the rest).
pub fn branch_list(first: Option<ProcedureId>, candidates: &[ProcedureId]) -> Vec<ProcedureId> {
    let mut list: Vec<ProcedureId> = first.filter(is_four).into_iter().collect();
    for p in candidates {
        if !list.contains(p) {
            list.push(*p);
        }
    }
    list
}

fn is_four(p: &ProcedureId) -> bool {
    PAPER_NAMES.contains(&p.name())
}

/// The order's figures from each listed branch's time (`None`: it did not complete within
/// the cap): the minima over the four and over all, the first listed of the quickest.
fn figures(
    order: (f64, f64),
    cap: f64,
    list: &[ProcedureId],
    times: &[Option<f64>],
) -> OrderYardstick {
    let (mut four, mut all) = (f64::INFINITY, f64::INFINITY);
    let mut best = None;
    for (p, t) in list.iter().zip(times) {
        let Some(t) = *t else { continue };
        if is_four(p) && t < four {
            four = t;
        }
        if t < all {
            all = t;
            best = Some(*p);
        }
    }
    let capped = !all.is_finite();
    OrderYardstick {
        time: order.0,
        actual: order.1,
        best_four: if four.is_finite() { four } else { cap },
        best_all: if capped { cap } else { all },
        procedure: best.map_or("-", |p| p.name()).to_string(),
        capped,
    }
}

/// One branch of the lock-step: its world, the time of its first step, and where it stands.
struct Fork {
    world: World,
    t0: f64,
    four: bool,
    state: ForkState,
}

#[derive(Debug, Clone, Copy, PartialEq)]
enum ForkState {
    Sailing,
    /// It ended: its time when it completed the order, `None` when it was cut off.
    Ended(Option<f64>),
    /// Stopped: it could no longer beat (nor tie) the quickest of its group, or passed the cap.
    Stopped,
}

/// What a step's events say of a branch: completed (its time), abandoned, or sailing on.
fn ended(events: &[HelmEvent], t0: f64) -> Option<Option<f64>> {
    events.iter().find_map(|e| match e {
        HelmEvent::TackCompleted { time, .. } => Some(Some(time - t0)),
        HelmEvent::AttemptAbandoned { .. } => Some(None),
        _ => None,
    })
}

/// The clairvoyant times of one order, from `world` just before its first step. `actual` is
/// the strategy's time and `first` the procedure it completed with.
///
/// Every branch is sailed at once, one control step of each in turn (lock-step), so that the
/// bound is the quickest completion of the group wherever it stands in the list: a branch of
/// the four stops as soon as its time passes the quickest of the four completed so far, any
/// other as soon as its time passes the quickest of all, and each at the cap. A completion is
/// stamped with its step's time (the helm's input time), so a stopped branch could only have
/// completed later than the quickest: neither the minima nor which procedure is first listed
/// among the quickest can change. The figures are those of [`order_yardstick_sequential`]
/// (one branch after another, each bounded by those before it; a test pins them equal), at
/// the cost of each branch sailed only as long as the quickest of its group.
pub fn order_yardstick(
    world: &World,
    setup: &sim::Setup,
    order: (f64, f64),
    first: Option<ProcedureId>,
    candidates: &[ProcedureId],
    cost: &mut BranchCost,
) -> Result<OrderYardstick, String> {
    let cap = CAP_FACTOR * setup.boat.tack.timeout_s;
    let list = branch_list(first, candidates);
    let mut forks = Vec::with_capacity(list.len());
    for p in &list {
        let mut w = world.with_strategy(setup, Strategy::Fixed(*p), candidates)?;
        let (t0, out) = w.step();
        let state = if !sim::began_order(&out) {
            ForkState::Ended(None)
        } else {
            ended(&out.helm_events, t0).map_or(ForkState::Sailing, ForkState::Ended)
        };
        forks.push(Fork {
            world: w,
            t0,
            four: is_four(p),
            state,
        });
    }
    let mut steps = vec![1u64; list.len()];
    // The quickest completion so far, of the four and of all.
    let quickest = |forks: &[Fork], four_only: bool| {
        forks
            .iter()
            .filter(|f| f.four || !four_only)
            .filter_map(|f| match f.state {
                ForkState::Ended(Some(t)) => Some(t),
                _ => None,
            })
            .fold(f64::INFINITY, f64::min)
    };
    let (mut four, mut all) = (quickest(&forks, true), quickest(&forks, false));
    while forks.iter().any(|f| f.state == ForkState::Sailing) {
        for (k, f) in forks.iter_mut().enumerate() {
            if f.state != ForkState::Sailing {
                continue;
            }
            let bound = if f.four { four } else { all }.min(cap);
            let (t, out) = f.world.step();
            steps[k] += 1;
            if t - f.t0 > bound {
                f.state = ForkState::Stopped;
                continue;
            }
            if let Some(end) = ended(&out.helm_events, f.t0) {
                f.state = ForkState::Ended(end);
                if let Some(t) = end {
                    if f.four {
                        four = four.min(t);
                    }
                    all = all.min(t);
                }
            }
        }
    }
    cost.orders += 1;
    for (p, s) in list.iter().zip(&steps) {
        cost.count(*p, 1, *s);
    }
    let times: Vec<Option<f64>> = forks
        .iter()
        .map(|f| match f.state {
            ForkState::Ended(t) => t,
            _ => None,
        })
        .collect();
    Ok(figures(order, cap, &list, &times))
}

/// The clairvoyant times of one order as [`order_yardstick`] gives them, sailed one branch
/// after another ([`branch`]), each bounded by the quickest of the branches listed before it
/// (the way the yardstick sailed them first: its reference, and its cost before the
/// lock-step, side by side in `eval --bench`); its branches' steps counted in `cost`.
pub fn order_yardstick_sequential(
    world: &World,
    setup: &sim::Setup,
    order: (f64, f64),
    first: Option<ProcedureId>,
    candidates: &[ProcedureId],
    cost: &mut BranchCost,
) -> Result<OrderYardstick, String> {
    let cap = CAP_FACTOR * setup.boat.tack.timeout_s;
    let list = branch_list(first, candidates);
    let (mut four, mut all) = (f64::INFINITY, f64::INFINITY);
    let mut times = Vec::with_capacity(list.len());
    for p in &list {
        let bound = if is_four(p) { four } else { all }.min(cap);
        let (t, steps) = branch_counted(world, setup, *p, candidates, bound)?;
        cost.count(*p, 1, steps);
        if let Some(t) = t {
            if is_four(p) {
                four = four.min(t);
            }
            all = all.min(t);
        }
        times.push(t);
    }
    cost.orders += 1;
    Ok(figures(order, cap, &list, &times))
}

/// How [`yardstick_with`] measures each order.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Method {
    /// [`order_yardstick`]: every branch at once.
    LockStep,
    /// [`order_yardstick_sequential`]: one branch after another.
    Sequential,
}

/// Replays the run of `report` (sailed with `opts`, its orders begun at `order_steps`) and
/// measures each of its orders against the clairvoyant times.
pub fn yardstick(
    setup: &sim::Setup,
    opts: &SimOptions,
    report: &SimReport,
    order_steps: &[u64],
) -> Result<Vec<OrderYardstick>, String> {
    let mut cost = BranchCost::default();
    yardstick_with(
        setup,
        opts,
        report,
        order_steps,
        Method::LockStep,
        &mut cost,
    )
}

/// [`yardstick`] by `method`, its replay's and branches' steps counted in `cost`. The
/// replay is one world stepped from the run's start to each order in turn, forked there.
pub fn yardstick_with(
    setup: &sim::Setup,
    opts: &SimOptions,
    report: &SimReport,
    order_steps: &[u64],
    method: Method,
    cost: &mut BranchCost,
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
            cost.replay_steps += 1;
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
        let o = (order.time, actual);
        out.push(match method {
            Method::LockStep => order_yardstick(&world, setup, o, first, &candidates, cost)?,
            Method::Sequential => {
                order_yardstick_sequential(&world, setup, o, first, &candidates, cost)?
            }
        });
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

    /// An aging sail of a shipped scenario, traced.
    fn aging_sail(
        scenario: &str,
        seed: u64,
        duration: f64,
    ) -> (sim::Setup, SimOptions, SimReport, Vec<u64>) {
        let s = setup(scenario);
        let opts = SimOptions {
            seed,
            duration,
            strategy: Strategy::Aging,
            ..SimOptions::default()
        };
        let (report, steps) = sim::run_traced(&s, &opts).expect("sail");
        (s, opts, report, steps)
    }

    #[test]
    fn the_lock_step_gives_the_sequential_figures_bit_for_bit() {
        // Light chop: SeaJibe (not one of the four) wins most orders and the tacks fail, so
        // the four's minimum and the overall one differ and branches are cut at both bounds.
        let mut procedures = std::collections::BTreeSet::new();
        let mut split = 0;
        for (scenario, seed) in [("light-chop.toml", 1000), ("dying-breeze.toml", 1001)] {
            let (s, opts, report, steps) = aging_sail(scenario, seed, 300.0);
            let (mut a, mut b) = (BranchCost::default(), BranchCost::default());
            let lock = yardstick_with(&s, &opts, &report, &steps, Method::LockStep, &mut a)
                .expect("lock-step");
            let seq = yardstick_with(&s, &opts, &report, &steps, Method::Sequential, &mut b)
                .expect("sequential");
            assert!(lock.len() >= 3, "{scenario}: {} orders", lock.len());
            assert!(same_bits(&lock, &seq), "{scenario}\n{lock:?}\n{seq:?}");
            assert_eq!((a.orders, a.replay_steps), (b.orders, b.replay_steps));
            assert_eq!(a.orders, lock.len() as u64);
            assert!(a.branch_steps() <= b.branch_steps(), "{a:?} against {b:?}");
            procedures.extend(lock.iter().map(|o| o.procedure.clone()));
            split += lock.iter().filter(|o| o.best_all < o.best_four).count();
        }
        assert!(procedures.len() >= 2, "{procedures:?}");
        assert!(split > 0, "no order where a fifth procedure beat the four");
    }

    #[test]
    fn same_bits_tells_a_changed_figure_and_takes_nan_as_itself() {
        let o = OrderYardstick {
            time: 12.5,
            actual: f64::NAN,
            best_four: 4.0,
            best_all: 3.5,
            procedure: "SeaJibe".to_string(),
            capped: false,
        };
        let one = std::slice::from_ref(&o);
        assert!(same_bits(one, one));
        let mut other = o.clone();
        other.best_all = 3.5000000000000004;
        assert!(!same_bits(one, &[other]));
        let mut other = o.clone();
        other.procedure = "BasicJibe".to_string();
        assert!(!same_bits(one, &[other]));
        assert!(!same_bits(one, &[]));
    }

    #[test]
    fn no_branch_sails_past_the_quickest_of_its_group() {
        // Each branch stops one step after the quickest completion of its group (the four, or
        // all), whatever its place in the list, or at the cap.
        let (s, opts, report, steps) = aging_sail("light-chop.toml", 1002, 300.0);
        let candidates = candidates(&s.boat.helm_params().helm_procedures());
        let cap = CAP_FACTOR * s.boat.tack.timeout_s;
        let dt = 1.0 / opts.control_hz;
        let mut world = World::new(&s, &opts).expect("world");
        let mut at = 0;
        let mut checked = 0;
        for (order, &step) in report.orders.iter().zip(&steps) {
            while at < step {
                world.step();
                at += 1;
            }
            let first = order
                .attempts
                .iter()
                .find(|a| a.end_reason == sim::AttemptEnd::Success)
                .and_then(|a| ProcedureId::from_name(&a.procedure));
            let mut cost = BranchCost::default();
            let y = order_yardstick(&world, &s, (order.time, 0.0), first, &candidates, &mut cost)
                .expect("order");
            for p in &candidates {
                let k = ProcedureId::all().position(|q| q == *p).expect("known");
                assert_eq!(cost.branches[k], 1, "{p}");
                let limit = if is_four(p) { y.best_four } else { y.best_all }.min(cap);
                let sailed = cost.steps[k] as f64 * dt;
                assert!(
                    sailed <= limit + 2.0 * dt + 1e-9,
                    "{p}: {sailed} s, limit {limit} ({y:?})"
                );
            }
            checked += 1;
        }
        assert!(checked >= 3, "{checked} orders");
    }
}
