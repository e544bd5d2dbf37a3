//! The adaptive selector (`tack.strategy = "adaptive"`): discounted Thompson sampling on a
//! censored survival model, with an adaptive timeout, a cost that counts distance made good,
//! and in-irons recovery as the last resort.
//!
//! - **Aging**: at every tack order every recorded attempt's weight is multiplied by
//!   `discount` (by tack count, as discounted Thompson sampling), so a procedure that failed
//!   long ago drifts back to the prior and is tried again once the others do worse than that;
//!   and at every new attempt of a procedure its older records are multiplied by
//!   `attempt_discount`, so the procedure in use follows a change of weather within a few
//!   attempts.
//! - **Censoring**: attempts are survival data ([`super::survival`]): a timeout says only
//!   "longer than the timeout then in force", a stall says "failed". The probability of success
//!   within the current timeout comes from the weighted Kaplan-Meier estimate, as Beta
//!   pseudo-counts; no fixed penalty time is recorded.
//! - **Exploration**: at each order a success probability is drawn from each procedure's Beta
//!   posterior (prior Beta(1, 1)); the procedures are tried in increasing order of expected
//!   cost per success, `(q c_s + (1 - q) c_f) / q`, which for independent attempts is the
//!   order that minimises the expected cost of the search (the ratio rule).
//! - **Cost**: a success costs its seconds plus `distance_weight_s_per_m` times the distance
//!   made good it lost (the helm reports it), so a jibe that is as quick as a tack but loses
//!   3 m ranks behind it. A failure costs the seconds it ran, plus its distance.
//! - **Timeout**: starts at the configured one; when a whole cycle of procedures fails it is
//!   raised by `timeout_raise` (up to `timeout_max_s`); after each success it moves towards
//!   `timeout_factor` times the longest of the last successes (at least `timeout_min_s`):
//!   up at once, down by half the gap.
//! - **In irons**: while an attempt runs, the helm's stall watcher (`helm::stall`) watches it;
//!   a stall ends the attempt early as a [`Failure::Stalled`] and this selector hands over to
//!   the recovery procedure, which is also the
//!   last resort after a cycle of failures, and is ranked like any other once it has a record.

use super::survival::{Observation, Outcome, success_counts};
use super::{Failure, RankedEntry, SelectionStrategy, UnitRandom};
use serde::{Deserialize, Serialize};

/// Observations lighter than this are forgotten.
const MIN_WEIGHT: f64 = 1e-3;
/// Observations kept per procedure at most.
const MAX_OBSERVATIONS: usize = 64;
/// Successes remembered for the timeout.
const RECENT_SUCCESSES: usize = 10;
/// Weight of the prior cost in the cost means.
const PRIOR_WEIGHT: f64 = 1.0;
/// Smallest success probability used in the ratio rule.
const MIN_PROBABILITY: f64 = 1e-3;

/// Parameters of the adaptive selector (`[tack.adaptive]`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct AdaptiveParams {
    /// Weight kept by every record at each tack order, in (0, 1] (0.98: a memory of about
    /// 50 orders; 1: never forget). Brings procedures not tried for long back to the prior.
    pub discount: f64,
    /// Weight kept by a procedure's records at each new attempt of that procedure, in (0, 1]
    /// (0.75: its last 4 or so attempts count). Lets the procedure in use react to a change.
    pub attempt_discount: f64,
    /// Seconds counted per metre of distance made good lost (0.5: a jibe's extra 3 m cost
    /// 1.5 s, enough to prefer a tack as quick, not enough to prefer a tack that fails).
    pub distance_weight_s_per_m: f64,
    /// Prior cost of a success of an untried procedure, s (10).
    pub prior_duration_s: f64,
    /// The timeout never goes below this, s (10).
    pub timeout_min_s: f64,
    /// Nor above this, s (60).
    pub timeout_max_s: f64,
    /// Target timeout as a multiple of the longest recent success (2.5).
    pub timeout_factor: f64,
    /// Factor applied to the timeout when a whole cycle fails (1.5).
    pub timeout_raise: f64,
}

impl Default for AdaptiveParams {
    fn default() -> Self {
        Self {
            discount: 0.99,
            attempt_discount: 0.85,
            distance_weight_s_per_m: 0.5,
            prior_duration_s: 15.0,
            timeout_min_s: 10.0,
            timeout_max_s: 60.0,
            timeout_factor: 2.5,
            timeout_raise: 1.5,
        }
    }
}

/// What the selector believes of one procedure at a timeout.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ArmEstimate {
    /// Beta posterior of the success probability within the timeout: successes + 1.
    pub alpha: f64,
    /// Failures + 1.
    pub beta: f64,
    /// Expected cost of a success, s.
    pub success_cost: f64,
    /// Expected cost of a failure, s.
    pub failure_cost: f64,
    /// Total weight of its records.
    pub weight: f64,
}

impl ArmEstimate {
    /// The posterior mean success probability.
    pub fn success_probability(&self) -> f64 {
        self.alpha / (self.alpha + self.beta)
    }

    /// Expected cost per success at success probability `q` (the ratio rule's index).
    pub fn index(&self, q: f64) -> f64 {
        let q = q.clamp(MIN_PROBABILITY, 1.0);
        (q * self.success_cost + (1.0 - q) * self.failure_cost) / q
    }
}

/// One procedure's records. `obs` keeps room for [`MAX_OBSERVATIONS`] from the start (and in
/// a copy), so recording never allocates once running; persisted as a plain list.
#[derive(Debug, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
struct Arm {
    obs: Vec<Observation>,
    attempts: u32,
    successes: u32,
    failures: u32,
}

impl Default for Arm {
    fn default() -> Self {
        Self {
            obs: Vec::with_capacity(MAX_OBSERVATIONS),
            attempts: 0,
            successes: 0,
            failures: 0,
        }
    }
}

impl Clone for Arm {
    fn clone(&self) -> Self {
        let mut obs = Vec::with_capacity(MAX_OBSERVATIONS.max(self.obs.len()));
        obs.extend_from_slice(&self.obs);
        Self {
            obs,
            attempts: self.attempts,
            successes: self.successes,
            failures: self.failures,
        }
    }
}

impl Arm {
    /// Forgets everything, keeping the room.
    fn clear(&mut self) {
        self.obs.clear();
        self.attempts = 0;
        self.successes = 0;
        self.failures = 0;
    }
}

/// The last successful durations, oldest first, at most [`RECENT_SUCCESSES`], in a fixed array
/// (the step allocates nothing).
#[derive(Debug, Clone, Copy, Default)]
struct RecentSuccesses {
    times: [f64; RECENT_SUCCESSES],
    len: usize,
}

impl RecentSuccesses {
    /// Adds one, forgetting the oldest when full.
    fn push(&mut self, duration: f64) {
        if self.len == RECENT_SUCCESSES {
            self.times.copy_within(1.., 0);
            self.len -= 1;
        }
        self.times[self.len] = duration;
        self.len += 1;
    }

    /// The longest, 0 when empty.
    fn longest(&self) -> f64 {
        self.times[..self.len].iter().copied().fold(0.0, f64::max)
    }

    fn clear(&mut self) {
        self.len = 0;
    }
}

/// The adaptive selector; see the module documentation.
#[derive(Debug, Clone)]
pub struct AdaptiveSelector {
    arms: Vec<Arm>,
    recovery: Option<usize>,
    params: AdaptiveParams,
    initial_timeout: f64,
    timeout: f64,
    order: Vec<usize>,
    weights: Vec<f64>,
    explored: Vec<bool>,
    tried: Vec<bool>,
    current: Option<usize>,
    distance: f64,
    recent: RecentSuccesses,
}

impl AdaptiveSelector {
    /// The name in configuration files.
    pub const NAME: &'static str = "adaptive";

    /// A selector over `count` procedures, `recovery` the position of InIronsRecovery among
    /// them if any, starting from `timeout_s`.
    pub fn new(
        count: usize,
        recovery: Option<usize>,
        timeout_s: f64,
        params: AdaptiveParams,
    ) -> Self {
        let count = count.max(1);
        let recovery = recovery.filter(|&r| r < count);
        let timeout = timeout_s.clamp(params.timeout_min_s, params.timeout_max_s);
        Self {
            arms: vec![Arm::default(); count],
            recovery,
            params,
            initial_timeout: timeout,
            timeout,
            order: (0..count).collect(),
            weights: vec![0.0; count],
            explored: vec![false; count],
            tried: vec![false; count],
            current: None,
            distance: 0.0,
            recent: RecentSuccesses::default(),
        }
    }

    /// The procedure of the attempt under way, if any.
    pub fn current(&self) -> Option<usize> {
        self.current
    }

    /// The order of the last sort, as initial positions (the recovery last unless ranked).
    pub fn order(&self) -> &[usize] {
        &self.order
    }

    /// The records of a procedure, oldest first.
    pub fn observations(&self, procedure: usize) -> Vec<Observation> {
        self.arms
            .get(procedure)
            .map(|a| a.obs.clone())
            .unwrap_or_default()
    }

    /// Records an attempt directly, outside any order (restoring saved statistics, tests).
    pub fn record(&mut self, procedure: usize, time_s: f64, outcome: Outcome, cost: f64) {
        let d = self.params.attempt_discount;
        if let Some(a) = self.arms.get_mut(procedure) {
            for o in &mut a.obs {
                o.weight *= d;
            }
            a.obs.retain(|o| o.weight >= MIN_WEIGHT);
            if a.obs.len() == MAX_OBSERVATIONS {
                a.obs.remove(0);
            }
            a.obs.push(Observation {
                time: time_s,
                outcome,
                cost,
                weight: 1.0,
            });
            a.attempts += 1;
            if outcome == Outcome::Success {
                a.successes += 1;
            } else {
                a.failures += 1;
            }
        }
    }

    /// Ages every record by one tack order.
    pub fn age(&mut self) {
        let d = self.params.discount;
        for a in &mut self.arms {
            for o in &mut a.obs {
                o.weight *= d;
            }
            a.obs.retain(|o| o.weight >= MIN_WEIGHT);
        }
    }

    /// What the selector believes of `procedure` at the current timeout.
    pub fn estimate(&self, procedure: usize) -> ArmEstimate {
        let obs: &[Observation] = self.arms.get(procedure).map_or(&[], |a| &a.obs);
        let t = self.timeout;
        let (succ, fail) = success_counts(obs, t);
        let mean = |prior: f64, f: &dyn Fn(&Observation) -> bool| {
            let (sw, sc) = obs.iter().filter(|o| f(o)).fold((0.0, 0.0), |(w, c), o| {
                (w + o.weight, c + o.weight * o.cost)
            });
            (PRIOR_WEIGHT * prior + sc) / (PRIOR_WEIGHT + sw)
        };
        ArmEstimate {
            alpha: 1.0 + succ,
            beta: 1.0 + fail,
            success_cost: mean(self.params.prior_duration_s, &|o| {
                o.outcome == Outcome::Success && o.time <= t
            }),
            failure_cost: mean(t, &|o| o.outcome != Outcome::Success),
            weight: obs.iter().map(|o| o.weight).sum(),
        }
    }

    /// Whether the recovery takes part in the ranking: once it has a record.
    fn ranked(&self, p: usize) -> bool {
        Some(p) != self.recovery || self.arms[p].obs.iter().any(|o| o.weight > 0.05)
    }

    fn next_after_failure(&mut self, stalled: bool) -> usize {
        if stalled
            && let Some(r) = self.recovery
            && !self.tried[r]
        {
            return r;
        }
        if let Some(&p) = self.order.iter().find(|&&p| !self.tried[p]) {
            return p;
        }
        if let Some(r) = self.recovery
            && !self.tried[r]
        {
            return r;
        }
        // A whole cycle failed: the timeout may be too short.
        self.timeout = (self.timeout * self.params.timeout_raise)
            .clamp(self.params.timeout_min_s, self.params.timeout_max_s);
        self.tried.iter_mut().for_each(|t| *t = false);
        self.order[0]
    }

    fn start(&mut self, p: usize) {
        self.current = Some(p);
        self.tried[p] = true;
        self.distance = 0.0;
    }

    fn adapt_timeout_after(&mut self, duration: f64) {
        self.recent.push(duration);
        let longest = self.recent.longest();
        let target = (self.params.timeout_factor * longest)
            .clamp(self.params.timeout_min_s, self.params.timeout_max_s);
        self.timeout = if target > self.timeout {
            target
        } else {
            self.timeout - 0.5 * (self.timeout - target)
        };
    }
}

impl SelectionStrategy for AdaptiveSelector {
    fn begin_order(&mut self, rng: &mut dyn UnitRandom) -> usize {
        self.age();
        let n = self.arms.len();
        for p in 0..n {
            let e = self.estimate(p);
            let q = sample_beta(e.alpha, e.beta, rng);
            self.weights[p] = e.index(q);
            self.explored[p] = q > e.success_probability();
        }
        // The list is rebuilt in place (its room is kept): the step allocates nothing.
        let mut order = std::mem::take(&mut self.order);
        order.clear();
        order.extend((0..n).filter(|&p| self.ranked(p)));
        if order.is_empty() {
            order.extend(0..n);
        }
        let weights = &self.weights;
        order.sort_by(|&a, &b| weights[a].total_cmp(&weights[b]));
        self.order = order;
        self.tried.iter_mut().for_each(|t| *t = false);
        let first = self.order[0];
        self.start(first);
        first
    }

    fn record_success(&mut self, duration_s: f64) {
        if let Some(p) = self.current.take() {
            let cost = duration_s + self.params.distance_weight_s_per_m * self.distance.max(0.0);
            self.record(p, duration_s, Outcome::Success, cost);
            self.adapt_timeout_after(duration_s);
        }
    }

    fn record_failure(&mut self, failure: Failure) -> (usize, f64) {
        let failed = self.current.unwrap_or(self.order[0]);
        let (time, outcome) = match failure {
            Failure::Stalled { elapsed_s } => (elapsed_s, Outcome::Stalled),
            Failure::TimedOut { elapsed_s } => (elapsed_s.max(self.timeout), Outcome::Censored),
        };
        let cost = time + self.params.distance_weight_s_per_m * self.distance.max(0.0);
        self.record(failed, time, outcome, cost);
        self.tried[failed] = true;
        let next = self.next_after_failure(matches!(failure, Failure::Stalled { .. }));
        self.start(next);
        (next, time)
    }

    fn abandon(&mut self) {
        self.current = None;
    }

    fn ranking(&self) -> Vec<RankedEntry> {
        let mut order = self.order.clone();
        order.extend((0..self.arms.len()).filter(|p| !self.order.contains(p)));
        order
            .into_iter()
            .map(|p| {
                let a = &self.arms[p];
                RankedEntry {
                    procedure: p,
                    weight: self.weights[p],
                    explored: self.explored[p],
                    times: a.obs.iter().map(|o| o.time).collect(),
                    attempts: a.attempts,
                    successes: a.successes,
                    failures: a.failures,
                }
            })
            .collect()
    }

    fn timeout(&self) -> f64 {
        self.timeout
    }

    fn reset_statistics(&mut self) {
        for a in &mut self.arms {
            a.clear();
        }
        self.recent.clear();
        self.timeout = self.initial_timeout;
        self.current = None;
    }

    fn record_distance_lost(&mut self, metres: f64, _reference_vmg: f64) {
        if metres.is_finite() {
            self.distance = metres;
        }
    }

    fn procedure_state(&self, procedure: usize) -> Option<serde_json::Value> {
        serde_json::to_value(self.arms.get(procedure)?).ok()
    }

    fn restore_procedure(
        &mut self,
        procedure: usize,
        state: &serde_json::Value,
    ) -> Result<(), String> {
        let mut arm: Arm = serde_json::from_value(state.clone()).map_err(|e| e.to_string())?;
        if arm.obs.len() > MAX_OBSERVATIONS {
            return Err(format!("more than {MAX_OBSERVATIONS} observations"));
        }
        arm.obs.reserve_exact(MAX_OBSERVATIONS - arm.obs.len());
        let bad = arm.obs.iter().any(|o| {
            !(o.time.is_finite()
                && o.time >= 0.0
                && o.cost.is_finite()
                && o.weight > 0.0
                && o.weight <= 1.0)
        });
        if bad {
            return Err("an observation is out of range".into());
        }
        let slot = self
            .arms
            .get_mut(procedure)
            .ok_or_else(|| format!("no procedure {procedure}"))?;
        *slot = arm;
        Ok(())
    }
}

/// A draw from Beta(a, b), a, b > 0, as the ratio of two gamma draws.
pub fn sample_beta(a: f64, b: f64, rng: &mut dyn UnitRandom) -> f64 {
    let x = sample_gamma(a, rng);
    let y = sample_gamma(b, rng);
    if x + y > 0.0 { x / (x + y) } else { 0.5 }
}

/// A draw from Gamma(shape, 1) by Marsaglia and Tsang's method (shape < 1 boosted by
/// `U^(1/shape)`).
fn sample_gamma(shape: f64, rng: &mut dyn UnitRandom) -> f64 {
    if !(shape.is_finite() && shape > 0.0) {
        return 0.0;
    }
    if shape < 1.0 {
        let u = rng.unit().max(f64::MIN_POSITIVE);
        return sample_gamma(shape + 1.0, rng) * u.powf(1.0 / shape);
    }
    let d = shape - 1.0 / 3.0;
    let c = 1.0 / (9.0 * d).sqrt();
    // Bounded: the acceptance rate is above 95 %, so 64 rounds practically never run out.
    for _ in 0..64 {
        let z = normal(rng);
        let v = (1.0 + c * z).powi(3);
        if v <= 0.0 {
            continue;
        }
        let u = rng.unit().max(f64::MIN_POSITIVE);
        if u.ln() < 0.5 * z * z + d - d * v + d * v.ln() {
            return d * v;
        }
    }
    shape
}

/// A standard normal draw (Box-Muller).
fn normal(rng: &mut dyn UnitRandom) -> f64 {
    let u1 = rng.unit().max(f64::MIN_POSITIVE);
    let u2 = rng.unit();
    (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;

    #[test]
    fn a_restored_record_longer_than_the_memory_is_refused() {
        let mut s = AdaptiveSelector::new(2, None, 30.0, AdaptiveParams::default());
        let o = serde_json::json!({"time": 5.0, "outcome": "success", "cost": 5.0, "weight": 1.0});
        let state = |n: usize| serde_json::json!({"obs": vec![o.clone(); n], "attempts": n, "successes": n, "failures": 0});
        assert_eq!(s.restore_procedure(0, &state(MAX_OBSERVATIONS)), Ok(()));
        assert_eq!(s.observations(0).len(), MAX_OBSERVATIONS);
        let err = s
            .restore_procedure(1, &state(MAX_OBSERVATIONS + 1))
            .expect_err("too long");
        assert!(err.contains("more than 64 observations"), "{err}");
        assert!(s.observations(1).is_empty());
    }

    #[test]
    fn recent_successes_keep_the_last_ten() {
        let mut r = RecentSuccesses::default();
        assert_eq!(r.longest(), 0.0);
        for d in 1..=12 {
            r.push(f64::from(d));
        }
        assert_eq!(r.len, RECENT_SUCCESSES);
        assert_eq!(r.times[0], 3.0);
        assert_eq!(r.longest(), 12.0);
        r.push(1.0);
        assert_eq!(r.longest(), 12.0);
        r.clear();
        assert_eq!(r.longest(), 0.0);
    }

    #[test]
    fn beta_draws_have_the_right_mean() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(1);
        for (a, b) in [(1.0, 1.0), (0.5, 3.0), (20.0, 2.0)] {
            let n = 20_000;
            let m = (0..n).map(|_| sample_beta(a, b, &mut rng)).sum::<f64>() / n as f64;
            assert!((m - a / (a + b)).abs() < 0.01, "Beta({a}, {b}): {m}");
        }
    }
}
