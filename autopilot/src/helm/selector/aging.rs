//! The paper's selector with the three fixes its own future-work section asks for, kept as
//! simple as the original:
//!
//! - **Aging**: a procedure's weight is the mean of its last 10 costs weighted by recency
//!   (the newest counts 1, the one before `recency`, then `recency`², ...), so after a change
//!   of weather one or two attempts move it, where the paper's plain mean needs many failures
//!   to let go of a procedure that used to work (dying-breeze).
//! - **Adaptive timeout**: an attempt is given `timeout_factor` times the median of the last
//!   successful tacks (any procedure), within [`AgingSelector::MIN_TIMEOUT_S`] and the
//!   configured timeout (before any success, `cold_start` times the configured timeout, so the
//!   first exploration of a bad day is not paid 30 s a procedure); when a whole cycle of
//!   procedures fails in one order, the timeout is
//!   raised by half (up to twice the configured one) until a tack succeeds. Exploring a
//!   procedure that cannot tack today then costs about two tacks, not a 30 s timeout.
//! - **Distance made good**: a success costs its seconds plus `distance_weight_s_per_m` times
//!   the distance made good the helm estimates it lost; so a jibe as quick as a tack ranks
//!   behind it.
//! - **Censoring**: a timeout only says "longer than the timeout then in force": it is recorded
//!   as `1.5 x` the *configured* timeout (the penalty the paper uses) whatever the shorter
//!   adaptive timeout was, so a cut-short attempt never looks cheaper than a real one; and an
//!   untried procedure keeps the paper's exploration (`explore_coef / number_untried`).

use super::paper::{algorithm1_order, ranking_of};
use super::{History, RankedEntry, SelectionStrategy, UnitRandom};
use serde::{Deserialize, Serialize};
use std::collections::VecDeque;

const RECENT_SUCCESSES: usize = 5;

/// Parameters of the aging selector (`[tack.aging]`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct AgingParams {
    /// Weight of each older record relative to the next newer one, (0, 1] (1: the paper's mean).
    pub recency: f64,
    /// An attempt's timeout as a multiple of the median recent successful tack.
    pub timeout_factor: f64,
    /// Seconds counted per metre of distance made good lost.
    pub distance_weight_s_per_m: f64,
    /// Before any tack has succeeded, attempts get this fraction of the configured timeout
    /// (raised like any timeout while whole cycles fail).
    pub cold_start: f64,
}

impl Default for AgingParams {
    fn default() -> Self {
        Self {
            recency: 0.6,
            timeout_factor: 3.0,
            distance_weight_s_per_m: 0.5,
            cold_start: 0.5,
        }
    }
}

/// The aging selector; see the module documentation.
#[derive(Debug, Clone)]
pub struct AgingSelector {
    entries: Vec<History>,
    params: AgingParams,
    base_timeout: f64,
    explore_coef: f64,
    raise: f64,
    recent: VecDeque<f64>,
    order: Vec<usize>,
    weights: Vec<f64>,
    explored: Vec<bool>,
    cursor: Option<usize>,
    failed_in_order: usize,
    distance: f64,
}

impl AgingSelector {
    /// The name in configuration files.
    pub const NAME: &'static str = "aging";
    /// The shortest timeout an attempt is given, s.
    pub const MIN_TIMEOUT_S: f64 = 10.0;

    /// A selector over `count` procedures.
    pub fn new(count: usize, timeout_s: f64, explore_coef: f64, params: AgingParams) -> Self {
        let count = count.max(1);
        Self {
            entries: vec![History::default(); count],
            params,
            base_timeout: timeout_s,
            explore_coef,
            raise: 1.0,
            recent: VecDeque::new(),
            order: (0..count).collect(),
            weights: vec![0.0; count],
            explored: vec![false; count],
            cursor: None,
            failed_in_order: 0,
            distance: 0.0,
        }
    }

    fn median_recent(&self) -> Option<f64> {
        if self.recent.is_empty() {
            return None;
        }
        let mut v: Vec<f64> = self.recent.iter().copied().collect();
        v.sort_by(f64::total_cmp);
        Some(v[v.len() / 2])
    }

    fn current(&self) -> Option<usize> {
        self.cursor.map(|c| self.order[c])
    }
}

impl SelectionStrategy for AgingSelector {
    fn begin_order(&mut self, rng: &mut dyn UnitRandom) -> usize {
        let recency = self.params.recency;
        self.order = algorithm1_order(
            &self.entries,
            |h| h.recency_mean(recency),
            self.base_timeout,
            self.explore_coef,
            rng,
            &mut self.weights,
            &mut self.explored,
        );
        self.cursor = Some(0);
        self.failed_in_order = 0;
        self.distance = 0.0;
        self.order[0]
    }

    fn record_success(&mut self, duration_s: f64) {
        if let Some(p) = self.current() {
            let cost = duration_s + self.params.distance_weight_s_per_m * self.distance.max(0.0);
            self.entries[p].record(cost, true);
            if self.recent.len() == RECENT_SUCCESSES {
                self.recent.pop_front();
            }
            self.recent.push_back(duration_s);
            self.raise = 1.0;
        }
        self.cursor = None;
    }

    fn record_failure(&mut self) -> (usize, f64) {
        let c = self.cursor.unwrap_or(0);
        let p = self.order[c];
        let penalty = 1.5 * self.base_timeout;
        self.entries[p].record(penalty, false);
        self.failed_in_order += 1;
        if self.failed_in_order.is_multiple_of(self.order.len()) {
            // A whole cycle failed: the timeout is too short for today.
            self.raise = (self.raise * 1.5).min(2.0 * self.base_timeout / Self::MIN_TIMEOUT_S);
        }
        let next = (c + 1) % self.order.len();
        self.cursor = Some(next);
        self.distance = 0.0;
        (self.order[next], penalty)
    }

    fn abandon(&mut self) {
        self.cursor = None;
    }

    fn ranking(&self) -> Vec<RankedEntry> {
        ranking_of(&self.order, &self.entries, &self.weights, &self.explored)
    }

    fn timeout(&self) -> f64 {
        let base = match self.median_recent() {
            Some(m) => {
                (self.params.timeout_factor * m).clamp(Self::MIN_TIMEOUT_S, self.base_timeout)
            }
            None => (self.params.cold_start * self.base_timeout).clamp(
                Self::MIN_TIMEOUT_S.min(self.base_timeout),
                self.base_timeout,
            ),
        };
        (base * self.raise).min(2.0 * self.base_timeout)
    }

    fn reset_statistics(&mut self) {
        self.entries.fill(History::default());
        self.recent.clear();
        self.raise = 1.0;
        self.cursor = None;
    }

    fn record_distance_lost(&mut self, metres: f64) {
        if metres.is_finite() {
            self.distance = metres;
        }
    }

    fn procedure_state(&self, procedure: usize) -> Option<serde_json::Value> {
        self.entries.get(procedure)?.to_state()
    }

    fn restore_procedure(
        &mut self,
        procedure: usize,
        state: &serde_json::Value,
    ) -> Result<(), String> {
        let h = History::from_state(state)?;
        let slot = self
            .entries
            .get_mut(procedure)
            .ok_or_else(|| format!("no procedure {procedure}"))?;
        *slot = h;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::helm::selector::Scripted;

    fn sel() -> AgingSelector {
        AgingSelector::new(3, 30.0, 0.0, AgingParams::default())
    }

    #[test]
    fn aging_forgets_a_procedure_that_used_to_work() {
        let mut s = sel();
        let mut rng = Scripted::new(vec![0.9]);
        // BasicTack succeeds eight times in 3 s.
        for _ in 0..8 {
            assert_eq!(s.begin_order(&mut rng), 0);
            s.record_success(3.0);
        }
        // The weather changes: one failure is enough to let an untried procedure go first,
        // where the paper's mean ((7 x 3 + 45) / 8 = 8.3 s) would keep BasicTack on top.
        assert_eq!(s.begin_order(&mut rng), 0);
        s.record_failure();
        s.record_success(6.0);
        let first = s.begin_order(&mut rng);
        assert_eq!(first, 1, "weights {:?}", s.weights);
    }

    #[test]
    fn the_timeout_adapts() {
        let mut s = sel();
        let mut rng = Scripted::new(vec![0.9]);
        // Nothing known yet: half the configured timeout.
        assert_eq!(s.timeout(), 15.0);
        for _ in 0..3 {
            s.begin_order(&mut rng);
            s.record_success(4.0);
        }
        // Quick tacks bring it down to 3 x 4 s, at least 10 s.
        assert_eq!(s.timeout(), 12.0);
        // A whole cycle fails: raised by half.
        s.begin_order(&mut rng);
        for _ in 0..3 {
            s.record_failure();
        }
        assert_eq!(s.timeout(), 18.0);
        s.record_success(5.0);
        assert_eq!(s.timeout(), 12.0);
    }

    #[test]
    fn a_cut_short_timeout_is_censored_not_cheap() {
        let mut s = sel();
        let mut rng = Scripted::new(vec![0.9]);
        for _ in 0..3 {
            s.begin_order(&mut rng);
            s.record_success(4.0);
        }
        assert!(s.timeout() < 30.0);
        s.begin_order(&mut rng);
        // Cut at 12 s, but recorded as the configured timeout's penalty.
        assert_eq!(s.record_failure().1, 45.0);
    }

    #[test]
    fn distance_lost_counts_in_the_cost() {
        let mut s = sel();
        let mut rng = Scripted::new(vec![0.9]);
        s.begin_order(&mut rng);
        s.record_distance_lost(3.0);
        s.record_success(3.0);
        assert_eq!(s.ranking()[0].times, vec![4.5]);
    }
}
