//! The paper's selector (Algorithm 1), reproduced exactly.
//!
//! Each entry keeps the times of its last 10 attempts and its initial position. When a change
//! of tack is ordered the list is sorted once, lowest weight first:
//! - tried before: the mean of its times;
//! - never tried: with probability `explore_coef / number_untried` a uniform weight in
//!   `[0, 0.1)` (it jumps to the top), otherwise `timeout + 0.01 * initial_position`, which
//!   keeps the untried procedures in their initial order, after the ones that succeeded and
//!   before the ones that failed.
//!
//! A success records the time it took, a timeout records `1.5 * timeout` and moves on to the
//! next entry, after the last the first again. An attempt cut off is not recorded.

use super::history::{restore_into, state_of};
use super::{Failure, History, RankedEntry, SelectionStrategy, UnitRandom};

/// How many times each entry remembers.
pub const HISTORY_LEN: usize = 10;

/// Weight span of an entry picked by exploration.
const EXPLORED_WEIGHT_SPAN: f64 = 0.1;

/// Factor of the timeout recorded for a failed attempt.
const FAILURE_FACTOR: f64 = 1.5;

/// Algorithm 1's `getWeight` for every procedure, in position order: `known` gives the weight
/// of a tried procedure (the paper: the mean of its times); an untried one is picked by
/// exploration with probability `explore_coef / number_untried` (a uniform weight in
/// `[0, 0.1)`), else weighs `timeout + 0.01 * position`. Fills `weights` and `explored` and
/// returns the order, lowest weight first (a stable sort: ties keep the initial order).
///
/// The aging selector sorts with it too, with its own `known`, and `explorable` false for an
/// untried procedure not worth exploring (it keeps its untried weight and is not counted in
/// `number_untried`); the paper's explores every one.
#[allow(clippy::too_many_arguments)]
pub fn algorithm1_order(
    histories: &[History],
    known: impl Fn(&History) -> Option<f64>,
    explorable: impl Fn(usize) -> bool,
    timeout: f64,
    explore_coef: f64,
    rng: &mut dyn UnitRandom,
    weights: &mut [f64],
    explored: &mut [bool],
    order: &mut Vec<usize>,
) {
    let untried = histories
        .iter()
        .enumerate()
        .filter(|(p, h)| h.times.is_empty() && explorable(*p))
        .count();
    let threshold = if untried > 0 {
        explore_coef / untried as f64
    } else {
        0.0
    };
    for (pos, h) in histories.iter().enumerate() {
        explored[pos] = false;
        weights[pos] = match known(h) {
            Some(w) => w,
            None => {
                if explorable(pos) && rng.unit() < threshold {
                    explored[pos] = true;
                    rng.unit() * EXPLORED_WEIGHT_SPAN
                } else {
                    timeout + 0.01 * pos as f64
                }
            }
        };
    }
    // Into the caller's buffer: no allocation once it has its length.
    order.clear();
    order.extend(0..histories.len());
    order.sort_by(|&a, &b| weights[a].total_cmp(&weights[b]));
}

/// The ranking of the last sort, for telemetry.
pub fn ranking_of(
    order: &[usize],
    histories: &[History],
    weights: &[f64],
    explored: &[bool],
) -> Vec<RankedEntry> {
    order
        .iter()
        .map(|&p| histories[p].ranked(p, weights[p], explored[p]))
        .collect()
}

/// The paper's Algorithm 1 over a list of procedures known by their initial positions.
#[derive(Debug, Clone)]
pub struct PaperSelector {
    entries: Vec<History>,
    timeout: f64,
    explore_coef: f64,
    order: Vec<usize>,
    weights: Vec<f64>,
    explored: Vec<bool>,
    cursor: Option<usize>,
}

impl PaperSelector {
    /// The name in configuration files.
    pub const NAME: &'static str = "paper";

    /// A selector over `count` procedures (initial positions `0..count`).
    ///
    /// `count` must be at least 1; the configuration guarantees it.
    pub fn new(count: usize, timeout_s: f64, explore_coef: f64) -> Self {
        let count = count.max(1);
        Self {
            entries: (0..count).map(|_| History::with_room()).collect(),
            timeout: timeout_s,
            explore_coef,
            order: (0..count).collect(),
            weights: (0..count).map(|i| timeout_s + 0.01 * i as f64).collect(),
            explored: vec![false; count],
            cursor: None,
        }
    }

    /// The exploration coefficient.
    pub fn explore_coef(&self) -> f64 {
        self.explore_coef
    }

    /// The order of the last sort, as initial positions.
    pub fn order(&self) -> &[usize] {
        &self.order
    }

    /// The weight of each procedure (by initial position) at the last sort.
    pub fn weights(&self) -> &[f64] {
        &self.weights
    }

    /// The recorded times of a procedure, oldest first.
    pub fn times(&self, procedure: usize) -> Vec<f64> {
        self.entries
            .get(procedure)
            .map(|e| e.times.clone())
            .unwrap_or_default()
    }

    /// The procedure of the attempt under way, if any.
    pub fn current(&self) -> Option<usize> {
        self.cursor.map(|c| self.order[c])
    }

    /// Records a time for a procedure directly, outside any attempt: for restoring saved
    /// statistics, or replaying what the reference implementation recorded.
    pub fn record_time(&mut self, procedure: usize, time_s: f64, success: bool) {
        if let Some(e) = self.entries.get_mut(procedure) {
            e.record(time_s, success);
        }
    }

    /// The time recorded for a failed attempt.
    pub fn failure_time(&self) -> f64 {
        FAILURE_FACTOR * self.timeout
    }
}

impl SelectionStrategy for PaperSelector {
    fn begin_order(&mut self, rng: &mut dyn UnitRandom) -> usize {
        algorithm1_order(
            &self.entries,
            History::mean,
            |_| true,
            self.timeout,
            self.explore_coef,
            rng,
            &mut self.weights,
            &mut self.explored,
            &mut self.order,
        );
        self.cursor = Some(0);
        self.order[0]
    }

    fn record_success(&mut self, duration_s: f64) {
        if let Some(p) = self.current() {
            self.record_time(p, duration_s, true);
        }
        self.cursor = None;
    }

    fn record_failure(&mut self, _failure: Failure) -> (usize, f64) {
        let c = self.cursor.unwrap_or(0);
        let failed = self.order[c];
        let t = self.failure_time();
        self.record_time(failed, t, false);
        let next = (c + 1) % self.order.len();
        self.cursor = Some(next);
        (self.order[next], t)
    }

    fn abandon(&mut self) {
        self.cursor = None;
    }

    fn ranking(&self) -> Vec<RankedEntry> {
        ranking_of(&self.order, &self.entries, &self.weights, &self.explored)
    }

    fn timeout(&self) -> f64 {
        self.timeout
    }

    fn reset_statistics(&mut self) {
        self.entries.iter_mut().for_each(History::reset);
        self.cursor = None;
    }

    fn procedure_state(&self, procedure: usize) -> Option<serde_json::Value> {
        state_of(&self.entries, procedure)
    }

    fn restore_procedure(
        &mut self,
        procedure: usize,
        state: &serde_json::Value,
    ) -> Result<(), String> {
        restore_into(&mut self.entries, procedure, state)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::helm::selector::{Scripted, TIMED_OUT};

    const BT: usize = 0;
    const TSO: usize = 1;
    const BJ: usize = 2;

    /// The paper's "Example of run": timeout 15 s, [BasicTack, TackSheetOut, BasicJibe], 0.3.
    #[test]
    fn papers_worked_example() {
        let mut s = PaperSelector::new(3, 15.0, 0.3);

        // 1. All untried; no exploration (threshold 0.1, draws 0.5): the user's order.
        let mut rng = Scripted::new(vec![0.5, 0.5, 0.5]);
        assert_eq!(s.begin_order(&mut rng), BT);
        assert_eq!(s.order(), &[BT, TSO, BJ]);
        s.record_success(7.0);

        // 2. BasicTack weighs 7; exploration (threshold 0.15) picks TackSheetOut, not BasicJibe.
        let mut rng = Scripted::new(vec![0.05, 0.4, 0.9]);
        assert_eq!(s.begin_order(&mut rng), TSO);
        assert_eq!(rng.taken(), 3);
        assert_eq!(s.order(), &[TSO, BT, BJ]);
        assert!((s.weights()[TSO] - 0.04).abs() < 1e-12);
        assert_eq!(s.record_failure(TIMED_OUT).0, BT);
        assert_eq!(s.times(TSO), vec![22.5]);
        s.record_success(8.0);

        // 3. No exploration (BasicJibe alone untried, threshold 0.3, draw 0.9).
        let mut rng = Scripted::new(vec![0.9]);
        assert_eq!(s.begin_order(&mut rng), BT);
        assert_eq!(s.order(), &[BT, BJ, TSO]);
        assert_eq!(s.record_failure(TIMED_OUT).0, BJ);
        s.record_success(9.0);

        // 4. Weights 12.5, 22.5 and 9; nothing untried, so nothing drawn.
        let mut rng = Scripted::new(vec![]);
        assert_eq!(s.begin_order(&mut rng), BJ);
        assert_eq!(rng.taken(), 0);
        assert_eq!(s.order(), &[BJ, BT, TSO]);
        assert_eq!(s.weights()[BT], 12.5);
        assert_eq!(s.weights()[TSO], 22.5);
        assert_eq!(s.weights()[BJ], 9.0);
        s.record_success(9.0);
        assert_eq!(s.times(BJ), vec![9.0, 9.0]);
    }

    /// The paper's sea trial: timeout 30 s, the four procedures, coefficient 0.3.
    ///
    /// The reference kept recording while a human steered, so a BasicTack failure (45 s) was
    /// recorded before the autonomous phase; it is replayed here with `record_time`. The text
    /// says exploration never picked an untried procedure, so every draw is above threshold.
    ///
    /// Only the first leg is checked: for the second leg the paper reports two
    /// TackIncreaseAngleToWind first, but by Algorithm 1 BasicJibe (mean 19 s) is then the
    /// lowest weight (TackIncreaseAngleToWind 32 s, TackSheetOut 33 s), so the text does not
    /// follow from the algorithm as described and determines nothing further.
    #[test]
    fn papers_sea_trial_first_leg() {
        const BT: usize = 0;
        const TSO: usize = 1;
        const TIA: usize = 2;
        const BJ: usize = 3;
        let mut s = PaperSelector::new(4, 30.0, 0.3);
        s.record_time(BT, 45.0, false);
        let mut never = Scripted::new(vec![0.99]);

        // Order 1: TackSheetOut first (BasicTack sent to the end), succeeds in 9 s.
        assert_eq!(s.begin_order(&mut never), TSO);
        assert_eq!(s.order(), &[TSO, TIA, BJ, BT]);
        s.record_success(9.0);

        // Order 2: TackSheetOut fails, TackIncreaseAngleToWind succeeds in 19 s.
        assert_eq!(s.begin_order(&mut never), TSO);
        assert_eq!(s.record_failure(TIMED_OUT).0, TIA);
        s.record_success(19.0);

        // Order 3: TackIncreaseAngleToWind fails, TackSheetOut fails, BasicJibe succeeds (19 s).
        assert_eq!(s.begin_order(&mut never), TIA);
        assert_eq!(s.order(), &[TIA, TSO, BJ, BT]);
        assert_eq!(s.record_failure(TIMED_OUT).0, TSO);
        assert_eq!(s.record_failure(TIMED_OUT).0, BJ);
        s.record_success(19.0);

        // What Algorithm 1 does next, and why the second leg's report cannot be reproduced.
        assert_eq!(s.begin_order(&mut never), BJ);
        assert_eq!(s.weights()[TIA], 32.0);
        assert_eq!(s.weights()[TSO], 33.0);
    }

    #[test]
    fn cycles_back_to_the_first_after_the_last() {
        let mut s = PaperSelector::new(2, 10.0, 0.0);
        let mut rng = Scripted::new(vec![0.5]);
        assert_eq!(s.begin_order(&mut rng), 0);
        assert_eq!(s.record_failure(TIMED_OUT).0, 1);
        assert_eq!(s.record_failure(TIMED_OUT).0, 0);
        assert_eq!(s.record_failure(TIMED_OUT).0, 1);
        assert_eq!(s.times(0), vec![15.0, 15.0]);
    }

    #[test]
    fn abandoned_attempts_are_not_recorded() {
        let mut s = PaperSelector::new(2, 10.0, 0.0);
        let mut rng = Scripted::new(vec![0.5]);
        s.begin_order(&mut rng);
        s.abandon();
        assert_eq!(s.current(), None);
        s.record_success(3.0);
        assert!(s.times(0).is_empty());
        assert!(s.ranking().iter().all(|r| r.attempts == 0));
    }

    #[test]
    fn reset_forgets_everything() {
        let mut s = PaperSelector::new(2, 10.0, 0.0);
        s.record_time(1, 3.0, true);
        s.reset_statistics();
        assert!(s.times(1).is_empty());
        let mut rng = Scripted::new(vec![0.5]);
        assert_eq!(s.begin_order(&mut rng), 0);
    }
}
