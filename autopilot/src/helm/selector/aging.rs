//! The paper's selector with the fixes its own future-work section asks for, kept as simple
//! as the original:
//!
//! - **Aging**: a procedure's weight is the mean of its last 10 costs weighted by recency
//!   (the newest counts 1, the one before `recency`, then `recency`², ...), so after a change
//!   of weather one or two attempts move it, where the paper's plain mean needs many failures
//!   to let go of a procedure that used to work (dying-breeze); and a procedure not recorded
//!   for `memory_orders` tack orders is forgotten, so one that failed long ago is untried
//!   again and the paper's exploration tries it again.
//! - **Adaptive timeout**: an attempt is given `timeout_factor` times the median of the last
//!   successful tacks (any procedure), within [`AgingSelector::MIN_TIMEOUT_S`] and the
//!   configured timeout (before any success, `cold_start` times the configured timeout, so the
//!   first exploration of a bad day is not paid 30 s a procedure); when a whole cycle of
//!   procedures fails in one order, the timeout is raised by half (up to twice the configured
//!   one) until a tack succeeds.
//! - **Failure seen, not waited for** (`in_irons`): a tack (a procedure that crosses head to
//!   wind) is watched by the helm's stall watcher (`helm::stall`); stalled in irons or fallen
//!   back onto the old tack, the attempt ends there as a [`Failure::Stalled`] and this
//!   selector hands the boat to the procedure a sailor uses after missing stays: InIronsRecovery when the helm carries it, else the best
//!   ranked jibe not yet tried in this order. A timeout, or a failed jibe, moves on to the
//!   next untried procedure of the order, as the paper's.
//! - **Distance made good**: a success costs its seconds plus a price per metre times the
//!   distance made good the helm estimates it lost; so a jibe as quick as a tack ranks
//!   behind it. The price is `distance_weight_s_per_m + distance_vmg_k / max(VMG, 0.2 m/s)`
//!   s/m, VMG the reference velocity made good the helm measured before the order
//!   ([`AgingSelector::price_s_per_m`]): a metre lost costs the time to sail it again, long
//!   in light air and short in a breeze (`distance_vmg_k` 0: the fixed price).
//! - **Censoring**: a timeout only says "longer than the timeout then in force": it is recorded
//!   as `1.5 x` the *configured* timeout (the penalty the paper uses) whatever the shorter
//!   adaptive timeout was, so a cut-short attempt never looks cheaper than a real one (a seen
//!   stall is recorded the same); an untried procedure keeps the paper's exploration
//!   (`explore_coef / number_untried`).

use super::history::{restore_into, state_of};
use super::paper::{algorithm1_order, ranking_of};
use super::{Conditions, Failure, History, RankedEntry, SelectionStrategy, UnitRandom};
use crate::helm::procedure::{Crossing, Traits};
use serde::{Deserialize, Serialize};
use std::collections::VecDeque;

const RECENT_SUCCESSES: usize = 5;

/// Parameters of the aging selector (`[tack.aging]`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct AgingParams {
    /// Weight of each older record relative to the next newer one, (0, 1] (1: the paper's mean).
    pub recency: f64,
    /// A procedure not recorded for this many tack orders is forgotten (0: never).
    pub memory_orders: u32,
    /// An attempt's timeout as a multiple of the median recent successful tack.
    pub timeout_factor: f64,
    /// Seconds counted per metre of distance made good lost, whatever the speed.
    pub distance_weight_s_per_m: f64,
    /// Metres of sailing counted per metre of distance made good lost: the price per metre
    /// adds this over the reference velocity made good before the order (at least
    /// [`AgingSelector::VMG_FLOOR_M_S`]), s/m; 0: the fixed price alone.
    pub distance_vmg_k: f64,
    /// Before any tack has succeeded, attempts get this fraction of the configured timeout
    /// (raised like any timeout while whole cycles fail).
    pub cold_start: f64,
    /// End a tack stalled in irons or fallen back at once (`[tack.in_irons]` says when) and
    /// hand the boat to the recovery or a jibe.
    pub in_irons: bool,
    /// The sea's prior against tacks: where the wave height the IMU's heave gives, per m/s
    /// of the speed before the order, is at least this (s; `Hs / speed`), and no tack has
    /// succeeded in alike conditions since, an untried tack is presumed to fail (0: never).
    pub tack_sea_s: f64,
}

impl Default for AgingParams {
    fn default() -> Self {
        Self {
            recency: 0.8,
            memory_orders: 40,
            timeout_factor: 3.0,
            distance_weight_s_per_m: 0.5,
            distance_vmg_k: 0.0,
            cold_start: 0.5,
            in_irons: true,
            tack_sea_s: 0.15,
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
    /// The last successes: their seconds and the speed before their order (m/s, NaN when
    /// unknown), so that the timeout scales with how fast the boat sails now.
    recent: VecDeque<(f64, f64)>,
    recent_tacks: VecDeque<f64>,
    order: Vec<usize>,
    weights: Vec<f64>,
    explored: Vec<bool>,
    cursor: Option<usize>,
    failed_in_order: usize,
    distance: f64,
    /// The reference velocity made good the distance lost was measured against, m/s.
    reference_vmg: f64,
    traits: Vec<Traits>,
    tried: Vec<bool>,
    orders: u64,
    last_recorded: Vec<u64>,
    /// The procedure whose failure was the last thing recorded in this order, if any (the
    /// one a credit after a cut may amend).
    last_failure: Option<usize>,
    /// The conditions of the order under way, as the helm measured them.
    conditions: Conditions,
    /// The last [`TACK_LOG`] outcomes of tacks (procedures through the wind): the
    /// conditions of their order, whether they succeeded and the order's number; a ring,
    /// oldest overwritten.
    tack_log: [Option<(Conditions, bool, u64)>; TACK_LOG],
    tack_log_next: usize,
}

/// How many tack outcomes the aging selector remembers with their conditions.
const TACK_LOG: usize = 8;
/// The newest tacks in conditions like today's failed, at least this many of them:
/// an untried tack is not explored, a failed tack hands over to a jibe, and a failed jibe is
/// sailed again rather than a tack. One: tacks through the wind share their failure mode (in
/// a chop the boat stops head to wind whichever way the sheet or the approach), so one
/// stalled tack is evidence against every other.
const TACKS_FAIL_AFTER: usize = 1;

impl AgingSelector {
    /// The name in configuration files.
    pub const NAME: &'static str = "aging";
    /// The shortest timeout an attempt is given, s.
    pub const MIN_TIMEOUT_S: f64 = 10.0;
    /// The reference velocity made good below which the price of a metre lost stops rising
    /// (and the one taken when the helm had none), m/s: a drifter's 0.25 m/s is above it.
    pub const VMG_FLOOR_M_S: f64 = 0.2;
    /// The highest price of a metre lost, s/m (the top of `distance_weight_s_per_m`'s range).
    pub const MAX_PRICE_S_PER_M: f64 = 100.0;

    /// A selector over `count` procedures, all taken for tacks; see
    /// [`AgingSelector::with_traits`].
    pub fn new(count: usize, timeout_s: f64, explore_coef: f64, params: AgingParams) -> Self {
        let count = count.max(1);
        Self {
            entries: (0..count).map(|_| History::with_room()).collect(),
            params,
            base_timeout: timeout_s,
            explore_coef,
            raise: 1.0,
            recent: VecDeque::with_capacity(RECENT_SUCCESSES),
            recent_tacks: VecDeque::with_capacity(RECENT_SUCCESSES),
            order: (0..count).collect(),
            weights: vec![0.0; count],
            explored: vec![false; count],
            cursor: None,
            failed_in_order: 0,
            distance: 0.0,
            reference_vmg: 0.0,
            traits: vec![Traits::TACK; count],
            tried: vec![false; count],
            orders: 0,
            last_recorded: vec![0; count],
            last_failure: None,
            conditions: Conditions::of_speed(f64::NAN),
            tack_log: [None; TACK_LOG],
            tack_log_next: 0,
        }
    }

    /// The same, told each procedure's traits (by position): which are jibes to go to after
    /// a stall, and which bear away first.
    pub fn with_traits(mut self, traits: &[Traits]) -> Self {
        for (slot, t) in self.traits.iter_mut().zip(traits) {
            *slot = *t;
        }
        self
    }

    /// The seconds a metre of distance made good lost is counted at, against a reference
    /// velocity made good of `reference_vmg` m/s: `distance_weight_s_per_m +
    /// distance_vmg_k / max(reference_vmg, VMG_FLOOR_M_S)`, at most
    /// [`AgingSelector::MAX_PRICE_S_PER_M`] (a reference not finite counts as the floor).
    pub fn price_s_per_m(&self, reference_vmg: f64) -> f64 {
        let k = self.params.distance_vmg_k;
        let per_vmg = if k > 0.0 {
            let vmg = if reference_vmg.is_finite() {
                reference_vmg.max(Self::VMG_FLOOR_M_S)
            } else {
                Self::VMG_FLOOR_M_S
            };
            k / vmg
        } else {
            0.0
        };
        (self.params.distance_weight_s_per_m + per_vmg).min(Self::MAX_PRICE_S_PER_M)
    }

    /// The cost of a success of `duration_s`: its seconds and the distance made good lost,
    /// at the price of the reference velocity made good it was measured against.
    fn cost(&self, duration_s: f64) -> f64 {
        duration_s + self.price_s_per_m(self.reference_vmg) * self.distance.max(0.0)
    }

    /// What a success of procedure `p` in `duration_s` teaches besides its cost.
    fn succeeded(&mut self, p: usize, duration_s: f64) {
        self.log_tack(p, true);
        self.last_recorded[p] = self.orders;
        self.last_failure = None;
        push_recent(&mut self.recent, (duration_s, self.conditions.speed));
        let t = self.traits[p];
        if t.crossing == Crossing::HeadToWind && t.lead_time_s <= 0.0 {
            push_recent(&mut self.recent_tacks, duration_s);
        }
        self.raise = 1.0;
    }

    /// The median of the recent successes' seconds, each scaled to the speed before this
    /// order ([`speed_scaled`]).
    fn median_recent(&self) -> Option<f64> {
        if self.recent.is_empty() {
            return None;
        }
        // On the stack: the helm asks for the timeout at every step of a tack.
        let mut v = [0.0; RECENT_SUCCESSES];
        let n = self.recent.len().min(RECENT_SUCCESSES);
        for (slot, (t, speed)) in v.iter_mut().zip(&self.recent) {
            *slot = speed_scaled(*t, *speed, self.conditions.speed);
        }
        let v = &mut v[..n];
        v.sort_by(f64::total_cmp);
        Some(v[n / 2])
    }

    fn current(&self) -> Option<usize> {
        self.cursor.map(|c| self.order[c])
    }

    /// Whether the attempt under way is a jibe taking over after a failure in this order:
    /// it starts from a boat the failed tack stopped, which must gather way before its
    /// rudder bites (light air: 15 to 30 s), so the timeout measured on manoeuvres begun at
    /// speed would cut it, only for the same jibe to be sailed again where tacks fail
    /// ([`AgingSelector::next_after_failure`]). It runs to the longest timeout instead.
    fn jibe_taking_over(&self) -> bool {
        self.failed_in_order > 0
            && self
                .current()
                .is_some_and(|p| self.traits[p].crossing == Crossing::Downwind)
    }

    /// Forgets the procedures not recorded for `memory_orders` orders.
    fn forget_old(&mut self) {
        let memory = u64::from(self.params.memory_orders);
        if memory == 0 {
            return;
        }
        for (h, last) in self.entries.iter_mut().zip(&self.last_recorded) {
            if !h.times.is_empty() && self.orders.saturating_sub(*last) > memory {
                h.times.clear();
            }
        }
    }

    /// Whether exploring each procedure could pay: not a tack where a tack's outcome in
    /// alike conditions is known ([`AgingSelector::newest_alike_tack`]): where the newest
    /// failed, tacks share its failure mode; where it succeeded, that tack is in the records,
    /// and another turns the same way through the wind with another trim or approach, which
    /// cannot be expected much quicker and risks the stall (light air, day seeds 2 to 5: the
    /// explored TackSheetOut and TackIncreaseAngleToWind stalled or timed out 46 times in
    /// 96 runs, 0.5 s an order and the jibe after each; neither is the per-segment oracle of
    /// any segment of any family, day seed 4). Nor a procedure that spends a lead time
    /// before it turns (TackIncreaseAngleToWind's bearing away) when that lead plus the
    /// quickest recent tack (a procedure through the wind at once, its seconds) is no quicker
    /// than the best procedure's weight (its cost): it would have to turn through more than a
    /// tack does, quicker than any tack did.
    fn worth_exploring(&self) -> impl Fn(usize) -> bool + use<'_> {
        let quickest = self.recent_tacks.iter().copied().reduce(f64::min);
        let recency = self.params.recency;
        let best = self
            .entries
            .iter()
            .filter_map(|h| h.recency_mean(recency))
            .reduce(f64::min);
        let tacks_known = self.newest_alike_tack().is_some() || self.sea_doubts_tacks();
        move |p| match (quickest, best, self.traits.get(p)) {
            (_, _, Some(t)) if t.crossing == Crossing::HeadToWind && tacks_known => false,
            (Some(q), Some(b), Some(t)) if t.lead_time_s > 0.0 => t.lead_time_s + q < b,
            _ => true,
        }
    }

    /// Whether tacks fail in conditions like the order's: among the remembered tack outcomes
    /// of orders whose conditions were alike ([`Conditions::alike`]), the newest
    /// [`TACKS_FAIL_AFTER`] are failures (a success since says tacks work again). Then an
    /// untried tack cannot plausibly beat the best: it is not explored (it is still tried
    /// when its turn comes in a cycle). An outcome older than `memory_orders` orders is
    /// forgotten, as the procedures' records are.
    fn tacks_fail_here(&self) -> bool {
        let memory = u64::from(self.params.memory_orders);
        let mut failed = 0;
        // Newest first.
        for k in 1..=TACK_LOG {
            let slot = (self.tack_log_next + TACK_LOG - k) % TACK_LOG;
            let Some((c, ok, order)) = self.tack_log[slot] else {
                continue;
            };
            if memory > 0 && self.orders.saturating_sub(order) > memory {
                break;
            }
            if !c.alike(&self.conditions) {
                continue;
            }
            if ok {
                return false;
            }
            failed += 1;
            if failed >= TACKS_FAIL_AFTER {
                return true;
            }
        }
        self.sea_doubts_tacks()
    }

    /// Whether the sea says a tack cannot plausibly succeed now, before any tack was sailed
    /// in alike conditions: the wave height the helm measured from the IMU's heave, per m/s
    /// of the speed before the order, is at least [`AgingParams::tack_sea_s`] (generated
    /// days of the six families, day seeds 2 to 5, seeds 1000 and 1001, 1,256 tacks: at
    /// `Hs / speed` under 0.2 s, 97 % of the tacks succeeded, at 0.2 s and over 33 %; the
    /// wave height alone does not tell, as a boat at speed carries its way through a chop
    /// that stops a slow one). The evidence wins over the prior: when the newest tack in
    /// alike conditions succeeded, the sea doubts nothing. Unknown wave height or speed
    /// (an IMU without free acceleration): no doubt, as before the IMU told the heave.
    fn sea_doubts_tacks(&self) -> bool {
        let c = self.conditions;
        let limit = self.params.tack_sea_s;
        limit > 0.0
            && c.wave_height.is_finite()
            && c.speed.is_finite()
            && c.wave_height >= RIPPLE_M
            && c.wave_height >= limit * c.speed.max(SLOW_MPS)
            && self.newest_alike_tack() != Some(true)
    }

    /// Where the sea doubts tacks ([`AgingSelector::sea_doubts_tacks`]), the untried tacks
    /// not explored are weighed as failures (`1.5 x timeout`, in their list order), behind
    /// every untried jibe: the order begins with a jibe, not a doomed tack. A tack with
    /// records keeps its weight.
    fn presume_tacks_fail(&mut self) {
        if !self.sea_doubts_tacks() {
            return;
        }
        let mut moved = false;
        for (p, h) in self.entries.iter().enumerate() {
            if h.times.is_empty()
                && !self.explored[p]
                && self.traits[p].crossing == Crossing::HeadToWind
            {
                self.weights[p] = 1.5 * self.base_timeout + 0.01 * p as f64;
                moved = true;
            }
        }
        if moved {
            let weights = &self.weights;
            self.order
                .sort_by(|&a, &b| weights[a].total_cmp(&weights[b]));
        }
    }

    /// The exploration coefficient handed to the sort, so that an untried procedure worth
    /// exploring is drawn as the paper would draw it among every untried one
    /// (`exploration / untried`): the untried not worth it are not counted by the sort, and
    /// the few left would otherwise be drawn more often (a jibe three times as often where
    /// the two other tacks are not explored; in light air a jibe loses 3 m a tack does not).
    fn explore_coef_for_the_worthy(&self) -> f64 {
        let worth = self.worth_exploring();
        let (mut untried, mut worthy) = (0_u32, 0_u32);
        for (p, h) in self.entries.iter().enumerate() {
            if h.times.is_empty() {
                untried += 1;
                worthy += u32::from(worth(p));
            }
        }
        if untried == 0 {
            return self.explore_coef;
        }
        self.explore_coef * f64::from(worthy) / f64::from(untried)
    }

    /// The outcome (success or not) of the newest remembered tack whose order's conditions
    /// were alike the order's ([`Conditions::alike`]), not older than `memory_orders` orders.
    fn newest_alike_tack(&self) -> Option<bool> {
        let memory = u64::from(self.params.memory_orders);
        (1..=TACK_LOG)
            .map(|k| self.tack_log[(self.tack_log_next + TACK_LOG - k) % TACK_LOG])
            .map_while(|slot| match slot {
                Some((_, _, order)) if memory > 0 && self.orders.saturating_sub(order) > memory => {
                    None
                }
                other => Some(other),
            })
            .flatten()
            .find(|(c, _, _)| c.alike(&self.conditions))
            .map(|(_, ok, _)| ok)
    }

    /// Remembers the outcome of an attempt of procedure `p` when it is a tack.
    fn log_tack(&mut self, p: usize, success: bool) {
        if self.traits[p].crossing == Crossing::HeadToWind {
            self.tack_log[self.tack_log_next] = Some((self.conditions, success, self.orders));
            self.tack_log_next = (self.tack_log_next + 1) % TACK_LOG;
        }
    }

    /// Starts the attempt at this cursor position.
    fn start(&mut self, cursor: usize) {
        self.cursor = Some(cursor);
        self.tried[self.order[cursor]] = true;
        self.distance = 0.0;
        self.reference_vmg = 0.0;
    }

    /// Where to go after a failure at cursor `c`: after a stall, the recovery or the best
    /// jibe not tried in this order; where tacks fail ([`AgingSelector::tacks_fail_here`]), a
    /// jibe not tried in this order, else the best-ranked jibe again; otherwise, or without
    /// one, the next untried procedure in the order; when every one was tried, the cycle
    /// starts again at the top.
    fn next_after_failure(&mut self, c: usize, stalled: bool) -> usize {
        let untried = |want: Crossing| {
            (0..self.order.len()).find(|&k| {
                self.traits[self.order[k]].crossing == want && !self.tried[self.order[k]]
            })
        };
        let tack_failed = self.traits[self.order[c]].crossing == Crossing::HeadToWind;
        if stalled
            && let Some(k) = untried(Crossing::Recovery).or_else(|| untried(Crossing::Downwind))
        {
            return k;
        }
        let tacks_fail = self.tacks_fail_here();
        if tack_failed
            && tacks_fail
            && let Some(k) = untried(Crossing::Downwind)
        {
            return k;
        }
        // Where tacks fail, a failed jibe (or a failed tack with every jibe tried) is followed
        // by the best-ranked jibe again: a slow jibe from a stopped boat still completes, an
        // untried tack there does not.
        if tacks_fail
            && let Some(k) = (0..self.order.len())
                .find(|&k| self.traits[self.order[k]].crossing == Crossing::Downwind)
        {
            return k;
        }
        let n = self.order.len();
        if let Some(k) = (1..=n)
            .map(|i| (c + i) % n)
            .find(|&k| !self.tried[self.order[k]])
        {
            return k;
        }
        self.tried.fill(false);
        0
    }
}

/// A boat turns as fast as the water flows past its rudder: a manoeuvre that took
/// `duration_s` at `then` m/s takes about `duration_s x then / now` at `now`. The ratio is
/// kept within [[`SPEED_SCALE_MIN`], [`SPEED_SCALE_MAX`]] (a near standstill says little) and
/// is 1 when either speed is unknown or below [`SLOW_MPS`].
fn speed_scaled(duration_s: f64, then: f64, now: f64) -> f64 {
    if !(then.is_finite() && now.is_finite()) || then.min(now) < SLOW_MPS {
        return duration_s;
    }
    duration_s * (then / now).clamp(SPEED_SCALE_MIN, SPEED_SCALE_MAX)
}

/// A sea under this significant height, m, never doubts a tack (a ripple: light-air days
/// with 0.02 to 0.04 m, 19 tacks in 20 succeeded, whatever the speed).
const RIPPLE_M: f64 = 0.06;

/// Below this speed before an order, m/s, the timeout is not scaled by speed.
const SLOW_MPS: f64 = 0.05;
/// The least a recent success's seconds are scaled by when the boat sails faster now.
const SPEED_SCALE_MIN: f64 = 0.5;
/// The most a recent success's seconds are scaled by when the boat sails slower now.
const SPEED_SCALE_MAX: f64 = 4.0;

/// Keeps the last [`RECENT_SUCCESSES`] values.
fn push_recent<T>(recent: &mut VecDeque<T>, value: T) {
    if recent.len() == RECENT_SUCCESSES {
        recent.pop_front();
    }
    recent.push_back(value);
}

impl SelectionStrategy for AgingSelector {
    fn observe(&mut self, conditions: Conditions) {
        self.conditions = conditions;
    }

    fn observed(&self) -> Option<Conditions> {
        Some(self.conditions)
    }

    fn begin_order(&mut self, rng: &mut dyn UnitRandom) -> usize {
        self.orders += 1;
        self.forget_old();
        let recency = self.params.recency;
        let mut order = std::mem::take(&mut self.order);
        let (mut weights, mut explored) = (
            std::mem::take(&mut self.weights),
            std::mem::take(&mut self.explored),
        );
        let explore_coef = self.explore_coef_for_the_worthy();
        algorithm1_order(
            &self.entries,
            |h| h.recency_mean(recency),
            self.worth_exploring(),
            self.base_timeout,
            explore_coef,
            rng,
            &mut weights,
            &mut explored,
            &mut order,
        );
        (self.order, self.weights, self.explored) = (order, weights, explored);
        self.presume_tacks_fail();
        self.tried.fill(false);
        self.failed_in_order = 0;
        self.last_failure = None;
        self.start(0);
        self.order[0]
    }

    fn record_success(&mut self, duration_s: f64) {
        if let Some(p) = self.current() {
            let cost = self.cost(duration_s);
            self.entries[p].record(cost, true);
            self.succeeded(p, duration_s);
        }
        self.cursor = None;
    }

    fn credit_cut(&mut self, procedure: usize, duration_s: f64) -> bool {
        if self.last_failure != Some(procedure) || self.cursor.is_none() {
            return false;
        }
        let cost = self.cost(duration_s);
        if !self.entries[procedure].amend_last_failure(cost) {
            return false;
        }
        // The failure logged at the cut was not one.
        if self.traits[procedure].crossing == Crossing::HeadToWind {
            self.tack_log_next = (self.tack_log_next + TACK_LOG - 1) % TACK_LOG;
            self.tack_log[self.tack_log_next] = None;
        }
        self.succeeded(procedure, duration_s);
        self.cursor = None;
        true
    }

    fn record_failure(&mut self, failure: Failure) -> (usize, f64) {
        let c = self.cursor.unwrap_or(0);
        let p = self.order[c];
        let penalty = 1.5 * self.base_timeout;
        self.entries[p].record(penalty, false);
        self.last_recorded[p] = self.orders;
        self.last_failure = Some(p);
        self.log_tack(p, false);
        self.failed_in_order += 1;
        if self.failed_in_order.is_multiple_of(self.order.len()) {
            // A whole cycle failed: the timeout is too short for today.
            self.raise = (self.raise * 1.5).min(2.0 * self.base_timeout / Self::MIN_TIMEOUT_S);
        }
        let next = self.next_after_failure(c, matches!(failure, Failure::Stalled { .. }));
        self.start(next);
        (self.order[next], penalty)
    }

    fn abandon(&mut self) {
        self.cursor = None;
    }

    fn ranking(&self) -> Vec<RankedEntry> {
        ranking_of(&self.order, &self.entries, &self.weights, &self.explored)
    }

    fn timeout(&self) -> f64 {
        if self.jibe_taking_over() {
            return self.longest_timeout();
        }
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

    /// A tack still turning runs up to the configured timeout (raised as any timeout while
    /// whole cycles fail), however short the adaptive one is.
    fn longest_timeout(&self) -> f64 {
        (self.base_timeout * self.raise).min(2.0 * self.base_timeout)
    }

    fn reset_statistics(&mut self) {
        self.entries.iter_mut().for_each(History::reset);
        self.tack_log = [None; TACK_LOG];
        self.recent.clear();
        self.recent_tacks.clear();
        self.raise = 1.0;
        self.cursor = None;
    }

    fn record_distance_lost(&mut self, metres: f64, reference_vmg: f64) {
        if metres.is_finite() {
            self.distance = metres;
            self.reference_vmg = reference_vmg;
        }
    }

    fn procedure_state(&self, procedure: usize) -> Option<serde_json::Value> {
        state_of(&self.entries, procedure)
    }

    fn restore_procedure(
        &mut self,
        procedure: usize,
        state: &serde_json::Value,
    ) -> Result<(), String> {
        restore_into(&mut self.entries, procedure, state)?;
        if let Some(last) = self.last_recorded.get_mut(procedure) {
            *last = self.orders;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::helm::selector::{Scripted, TIMED_OUT};

    const STALLED: Failure = Failure::Stalled { elapsed_s: 5.0 };

    const JIBE: Traits = Traits {
        crossing: Crossing::Downwind,
        lead_time_s: 0.0,
    };
    const RECOVERY: Traits = Traits {
        crossing: Crossing::Recovery,
        lead_time_s: 0.0,
    };
    const TACKS_AND_JIBE: [Traits; 4] = [Traits::TACK, Traits::TACK, Traits::TACK, JIBE];

    fn watched(traits: &[Traits]) -> AgingSelector {
        AgingSelector::new(traits.len(), 30.0, 0.0, AgingParams::default()).with_traits(traits)
    }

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
        s.record_failure(TIMED_OUT);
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
            s.record_failure(TIMED_OUT);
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
        assert_eq!(s.record_failure(TIMED_OUT).1, 45.0);
    }

    #[test]
    fn distance_lost_counts_in_the_cost() {
        let mut s = sel();
        let mut rng = Scripted::new(vec![0.9]);
        s.begin_order(&mut rng);
        s.record_distance_lost(3.0, 0.3);
        s.record_success(3.0);
        assert_eq!(s.ranking()[0].times, vec![4.5]);
    }

    #[test]
    fn the_price_of_a_metre_follows_the_reference_vmg() {
        let priced = |w: f64, k: f64| {
            AgingSelector::new(
                3,
                30.0,
                0.3,
                AgingParams {
                    distance_weight_s_per_m: w,
                    distance_vmg_k: k,
                    ..AgingParams::default()
                },
            )
        };
        // k = 0: the fixed price at any speed.
        let fixed = priced(0.5, 0.0);
        assert_eq!(fixed.price_s_per_m(0.25), 0.5);
        assert_eq!(fixed.price_s_per_m(f64::NAN), 0.5);
        // k = 1: the time to sail the metre again, 4 s in a drifter, 1 s at 1 m/s.
        let physical = priced(0.0, 1.0);
        assert_eq!(physical.price_s_per_m(0.25), 4.0);
        assert_eq!(physical.price_s_per_m(1.0), 1.0);
        // Below the floor, or unknown, it stops at 1 / 0.2 = 5 s/m; the sum is bounded.
        assert_eq!(physical.price_s_per_m(0.0), 5.0);
        assert_eq!(physical.price_s_per_m(f64::NAN), 5.0);
        assert_eq!(priced(99.0, 10.0).price_s_per_m(0.5), 100.0);
        // The same success costs more in light air than in a breeze.
        let cost_at = |vmg: f64| {
            let mut s = priced(0.0, 1.0);
            let mut rng = Scripted::new(vec![0.9]);
            s.begin_order(&mut rng);
            s.record_distance_lost(2.0, vmg);
            s.record_success(3.0);
            s.ranking()[0].times.clone()
        };
        assert_eq!(cost_at(0.25), vec![11.0]);
        assert_eq!(cost_at(1.0), vec![5.0]);
    }

    #[test]
    fn after_a_stall_the_jibe_sails_next() {
        let mut s = watched(&TACKS_AND_JIBE);
        let mut rng = Scripted::new(vec![0.9]);
        assert_eq!(s.begin_order(&mut rng), 0);
        // Not the next tack of the list: the jibe, which cannot stall head to wind; a seen
        // stall costs the configured timeout's penalty.
        let (next, recorded) = s.record_failure(STALLED);
        assert_eq!(next, 3);
        assert_eq!(recorded, 45.0);
        // When it times out as well, the untried tacks come next, in order.
        assert_eq!(s.record_failure(TIMED_OUT).0, 1);
        assert_eq!(s.record_failure(TIMED_OUT).0, 2);
    }

    #[test]
    fn a_jibe_taking_over_from_a_failed_tack_runs_to_the_longest_timeout() {
        let mut s = watched(&TACKS_AND_JIBE);
        let mut rng = Scripted::new(vec![0.9]);
        // Before any success: the cold-start timeout for the order's first attempt.
        assert_eq!(s.begin_order(&mut rng), 0);
        assert_eq!(s.timeout(), 15.0);
        // The tack stalls and the jibe takes over from a stopped boat: not cut at 15 s.
        assert_eq!(s.record_failure(STALLED).0, 3);
        assert_eq!(s.timeout(), 30.0);
        s.record_success(20.0);
        // Quick manoeuvres since: the next order's first attempt has the adaptive timeout,
        // and a tack taking over after a timeout keeps it; a jibe taking over does not.
        for _ in 0..3 {
            s.begin_order(&mut rng);
            s.record_success(3.0);
        }
        s.begin_order(&mut rng);
        assert_eq!(s.timeout(), 10.0);
        let (next, _) = s.record_failure(TIMED_OUT);
        assert_eq!(next, 1, "{:?}", s.ranking());
        assert_eq!(s.timeout(), 10.0);
    }

    #[test]
    fn a_timeout_moves_on_in_order() {
        let mut s = watched(&TACKS_AND_JIBE);
        let mut rng = Scripted::new(vec![0.9]);
        s.begin_order(&mut rng);
        assert_eq!(s.record_failure(TIMED_OUT).0, 1);
    }

    #[test]
    fn a_stall_goes_to_the_recovery_when_the_helm_carries_it() {
        let mut s = watched(&[Traits::TACK, JIBE, RECOVERY]);
        let mut rng = Scripted::new(vec![0.9]);
        s.begin_order(&mut rng);
        assert_eq!(s.record_failure(STALLED).0, 2);
    }

    #[test]
    fn a_procedure_that_failed_long_ago_is_tried_again() {
        let params = AgingParams {
            memory_orders: 5,
            ..AgingParams::default()
        };
        // Exploration 1: an untried procedure always jumps to the top (rng 0.9 < 1 / 1).
        let mut s = AgingSelector::new(2, 30.0, 1.0, params);
        let mut rng = Scripted::new(vec![0.9]);
        // Order 1: neither is drawn (0.9 >= 1 / 2); procedure 0 fails, 1 succeeds.
        assert_eq!(s.begin_order(&mut rng), 0);
        assert_eq!(s.record_failure(TIMED_OUT).0, 1);
        s.record_success(3.0);
        // Orders 2 to 6: procedure 0's failure keeps it behind.
        for order in 2..=6 {
            assert_eq!(s.begin_order(&mut rng), 1, "order {order}");
            s.record_success(3.0);
        }
        // Order 7: its failure is more than 5 orders old and forgotten: untried again, the
        // paper's exploration brings it back.
        assert_eq!(s.begin_order(&mut rng), 0);
        assert!(s.ranking()[0].explored);
    }

    const CHOP: Conditions = Conditions::of_speed(0.7);
    /// Other conditions: the boat twice as fast (a breeze on flat water).
    const BREEZE: Conditions = Conditions::of_speed(1.4);

    /// Three tacks and a jibe with exploration 1: an untried procedure worth it is drawn
    /// when rng < 1 / untried.
    fn exploring() -> AgingSelector {
        AgingSelector::new(4, 30.0, 1.0, AgingParams::default()).with_traits(&TACKS_AND_JIBE)
    }

    /// An [`exploring`] selector after one order in [`CHOP`] whose BasicTack succeeded.
    fn tack_succeeds_in_chop() -> AgingSelector {
        let mut s = exploring();
        s.observe(CHOP);
        assert_eq!(s.begin_order(&mut Scripted::new(vec![0.9])), 0);
        s.record_success(5.0);
        s
    }

    /// An order in `conditions` whose BasicTack stalls and whose jibe then succeeds.
    fn stall_then_jibe(s: &mut AgingSelector, conditions: Conditions) {
        let mut rng = Scripted::new(vec![0.9]);
        s.observe(conditions);
        assert_eq!(s.begin_order(&mut rng), 0);
        assert_eq!(s.record_failure(STALLED).0, 3);
        s.record_success(6.0);
    }

    /// The next order in `conditions` sails the jibe first and explores nothing, though rng
    /// 0.1 would draw each untried tack.
    fn jibes_first_exploring_nothing(s: &mut AgingSelector, conditions: Conditions) {
        let mut rng = Scripted::new(vec![0.1]);
        s.observe(conditions);
        assert_eq!(s.begin_order(&mut rng), 3);
        assert!(!s.ranking().iter().any(|r| r.explored), "{:?}", s.ranking());
    }

    #[test]
    fn where_tacks_fail_a_failed_tack_jibes_and_no_untried_tack_is_explored() {
        let mut s = exploring();
        let mut rng = Scripted::new(vec![0.9]);
        s.observe(CHOP);
        assert_eq!(s.begin_order(&mut rng), 0);
        // A tack timed out in this sea, none succeeded: the jibe next, not TackSheetOut.
        assert_eq!(s.record_failure(TIMED_OUT).0, 3);
        s.record_success(6.0);
        // Next order, same sea: neither untried tack is explored, the jibe goes first.
        jibes_first_exploring_nothing(&mut s, CHOP);
        s.record_success(6.0);
        // In a breeze those failures say nothing: an untried tack is explored.
        let mut rng = Scripted::new(vec![0.1]);
        s.observe(BREEZE);
        s.begin_order(&mut rng);
        let first = s.ranking()[0].clone();
        assert!(first.explored, "{:?}", s.ranking());
        assert!([1, 2].contains(&first.procedure), "{:?}", s.ranking());
    }

    #[test]
    fn one_stalled_tack_stops_the_exploration_of_the_other_tacks_in_alike_conditions() {
        let mut s = exploring();
        stall_then_jibe(&mut s, CHOP);
        // Tacks share their failure mode: after one stall head to wind in this sea, neither
        // TackSheetOut nor TackIncreaseAngleToWind is explored, and the known jibe sails
        // first.
        for _ in 0..5 {
            jibes_first_exploring_nothing(&mut s, CHOP);
            s.record_success(6.0);
        }
    }

    #[test]
    fn the_tacks_not_explored_do_not_make_the_jibe_likelier_to_be() {
        let mut s = tack_succeeds_in_chop();
        // Three untried, two of them tacks not worth exploring: the jibe is drawn with the
        // paper's 1 / 3, not 1 / 1 (rng 0.5 draws nothing; 0.3 draws it).
        s.observe(CHOP);
        assert_eq!(s.begin_order(&mut Scripted::new(vec![0.5])), 0);
        assert!(!s.ranking().iter().any(|r| r.explored), "{:?}", s.ranking());
        s.abandon();
        s.observe(CHOP);
        assert_eq!(s.begin_order(&mut Scripted::new(vec![0.3])), 3);
    }

    #[test]
    fn a_tack_success_before_the_newest_stall_does_not_keep_the_tacks_in_play() {
        // Exploration 0.3: the untried jibe is not drawn by rng 0.9 at the second order.
        let mut s =
            AgingSelector::new(4, 30.0, 0.3, AgingParams::default()).with_traits(&TACKS_AND_JIBE);
        let mut rng = Scripted::new(vec![0.9]);
        // A first tack succeeds (the boat gathering way at the start), the next stalls.
        s.observe(CHOP);
        assert_eq!(s.begin_order(&mut rng), 0);
        s.record_success(4.0);
        stall_then_jibe(&mut s, CHOP);
        // The newest tack in this sea failed: no untried tack is explored.
        jibes_first_exploring_nothing(&mut s, CHOP);
    }

    #[test]
    fn where_tacks_fail_a_timed_out_jibe_is_sailed_again() {
        let mut s = watched(&TACKS_AND_JIBE);
        let mut rng = Scripted::new(vec![0.9]);
        stall_then_jibe(&mut s, CHOP);
        // The jibe first; when it times out (a lull, the boat stopped), the jibe again, not
        // the untried tacks nor BasicTack, which stalled here.
        s.observe(CHOP);
        assert_eq!(s.begin_order(&mut rng), 3);
        assert_eq!(s.record_failure(TIMED_OUT).0, 3);
        assert_eq!(s.record_failure(TIMED_OUT).0, 3);
        // In other conditions the stall says nothing: the next in order.
        s.record_success(9.0);
        s.observe(BREEZE);
        assert_eq!(s.begin_order(&mut rng), 3);
        assert_eq!(s.record_failure(TIMED_OUT).0, 1);
    }

    #[test]
    fn the_timeout_scales_with_the_speed_before_the_order() {
        let mut s = sel();
        let mut rng = Scripted::new(vec![0.9]);
        let at = Conditions::of_speed;
        for _ in 0..3 {
            s.observe(at(1.0));
            s.begin_order(&mut rng);
            s.record_success(4.0);
        }
        // Tacks of 4 s at 1 m/s: 3 x 4 s at that speed.
        s.observe(at(1.0));
        assert_eq!(s.timeout(), 12.0);
        // The breeze dies and the boat sails at 0.5 m/s: the same tack takes about twice as
        // long, and the timeout follows (a 8 s tack is not cut at 12 s).
        s.observe(at(0.5));
        assert_eq!(s.timeout(), 24.0);
        // Within the configured timeout, however slow.
        s.observe(at(0.1));
        assert_eq!(s.timeout(), 30.0);
        // Faster now: shorter, at least 10 s; unknown or stopped: as measured.
        s.observe(at(2.0));
        assert_eq!(s.timeout(), 10.0);
        for speed in [f64::NAN, 0.0] {
            s.observe(at(speed));
            assert_eq!(s.timeout(), 12.0);
        }
    }

    #[test]
    fn a_tack_that_succeeded_in_alike_conditions_is_not_explored_against() {
        let mut s = tack_succeeds_in_chop();
        // The newest tack at this speed succeeded: no other tack is explored (rng 0.1 would
        // draw each, 0.1 < 1 / 3); only the untried jibe is.
        let mut rng = Scripted::new(vec![0.1]);
        s.observe(CHOP);
        s.begin_order(&mut rng);
        let explored: Vec<usize> = s
            .ranking()
            .iter()
            .filter(|r| r.explored)
            .map(|r| r.procedure)
            .collect();
        assert_eq!(explored, [3], "{:?}", s.ranking());
        s.record_success(5.0);
        // At a speed no tack was sailed at, nothing is known: explored as the paper's.
        s.observe(BREEZE);
        s.begin_order(&mut rng);
        assert!(s.ranking()[0].explored, "{:?}", s.ranking());
    }

    #[test]
    fn a_stall_older_than_the_memory_no_longer_stops_the_exploration() {
        let params = AgingParams {
            memory_orders: 5,
            ..AgingParams::default()
        };
        let mut s = AgingSelector::new(4, 30.0, 1.0, params).with_traits(&TACKS_AND_JIBE);
        stall_then_jibe(&mut s, CHOP);
        // Within the memory, the stall keeps the untried tacks unexplored (rng 0.1 would
        // draw them); older than it, it is forgotten as the procedures' records are.
        let mut rng = Scripted::new(vec![0.1]);
        let mut explored = Vec::new();
        for _ in 0..7 {
            s.observe(CHOP);
            s.begin_order(&mut rng);
            explored.push(s.ranking().iter().any(|r| r.explored));
            s.abandon();
        }
        assert_eq!(explored, [false, false, false, false, false, true, true]);
    }

    #[test]
    fn a_procedure_that_cannot_be_quicker_is_not_explored() {
        // Exploration 1: an untried procedure worth it is always drawn (rng 0.9 < 1 / 1).
        let slow = Traits {
            crossing: Crossing::HeadToWind,
            lead_time_s: 4.0,
        };
        let mut s = AgingSelector::new(2, 30.0, 1.0, AgingParams::default())
            .with_traits(&[Traits::TACK, slow]);
        let mut rng = Scripted::new(vec![0.9]);
        // Procedure 0 tacks in 3 s: bearing away 4 s first, 1 cannot do better than 7 s.
        assert_eq!(s.begin_order(&mut rng), 0);
        s.record_success(3.0);
        for _ in 0..5 {
            assert_eq!(s.begin_order(&mut rng), 0);
            assert!(!s.ranking().iter().any(|r| r.explored));
            s.record_success(3.0);
        }
        // When procedure 0 turns slow (12 s, the quickest recent tack still 3 s), 1 could pay
        // and is explored as soon as 0's weight exceeds 4 + 3 s: after three slow tacks
        // (weights 5.3, 6.9, then 8.1 s).
        let mut firsts = Vec::new();
        for _ in 0..4 {
            firsts.push(s.begin_order(&mut rng));
            s.record_success(12.0);
        }
        assert_eq!(firsts, vec![0, 0, 0, 1]);
        assert!(s.ranking()[0].explored);
    }

    /// Three tacks, then BasicJibe and SeaJibe (the default list's traits), exploring 0.3.
    fn default_list() -> AgingSelector {
        AgingSelector::new(5, 30.0, 0.3, AgingParams::default()).with_traits(&[
            Traits::TACK,
            Traits::TACK,
            Traits::TACK,
            JIBE,
            JIBE,
        ])
    }

    /// A 0.18 m chop at 0.6 m/s: `Hs / speed` 0.3 s, past `tack_sea_s`.
    const HEAVY: Conditions = Conditions {
        speed: 0.6,
        sea: f64::NAN,
        wave_height: 0.18,
    };
    /// Flat water (a 0.02 m ripple) at the same speed.
    const FLAT: Conditions = Conditions {
        speed: 0.6,
        sea: f64::NAN,
        wave_height: 0.02,
    };

    #[test]
    fn a_cold_start_in_a_heavy_sea_sails_a_jibe_first() {
        let mut s = default_list();
        s.observe(HEAVY);
        // rng 0.01 would explore any untried procedure worth it: only the jibes are.
        let first = s.begin_order(&mut Scripted::new(vec![0.01]));
        assert!([3, 4].contains(&first), "{:?}", s.ranking());
        let r = s.ranking();
        // The tacks are presumed failed: last, weighed as failures, none explored.
        for line in &r[2..] {
            assert!(
                line.procedure < 3 && line.weight >= 45.0 && !line.explored,
                "{r:?}"
            );
        }
        // Without exploration too: the first jibe of the list.
        let mut s = default_list();
        s.observe(HEAVY);
        assert_eq!(s.begin_order(&mut Scripted::new(vec![0.9])), 3);
        // A jibe that times out (a lull) is sailed again, not a doomed tack.
        assert_eq!(s.record_failure(TIMED_OUT).0, 3);
    }

    #[test]
    fn in_flat_water_or_an_unknown_sea_a_tack_goes_first() {
        for c in [FLAT, Conditions::of_speed(0.6)] {
            let mut s = default_list();
            s.observe(c);
            assert_eq!(s.begin_order(&mut Scripted::new(vec![0.9])), 0, "{c:?}");
            assert_eq!(s.ranking()[0].weight, 30.0);
        }
        // The prior off (0): as before, whatever the sea.
        let mut s = AgingSelector::new(
            5,
            30.0,
            0.3,
            AgingParams {
                tack_sea_s: 0.0,
                ..AgingParams::default()
            },
        )
        .with_traits(&[Traits::TACK, Traits::TACK, Traits::TACK, JIBE, JIBE]);
        s.observe(HEAVY);
        assert_eq!(s.begin_order(&mut Scripted::new(vec![0.9])), 0);
        // A boat at speed in the same sea: 0.18 m at 1.5 m/s is 0.12 s, under 0.15.
        let mut s = default_list();
        s.observe(Conditions {
            speed: 1.5,
            ..HEAVY
        });
        assert_eq!(s.begin_order(&mut Scripted::new(vec![0.9])), 0);
    }

    #[test]
    fn a_tack_that_succeeded_in_an_alike_sea_is_still_chosen() {
        let mut s = default_list();
        // Quick tacks were sailed in this sea (the boat got through): BasicTack succeeded.
        s.observe(HEAVY);
        s.abandon();
        s.entries[0].record(4.0, true);
        s.log_tack(0, true);
        s.observe(HEAVY);
        assert_eq!(s.begin_order(&mut Scripted::new(vec![0.9])), 0);
        s.record_success(4.0);
        s.observe(HEAVY);
        assert_eq!(s.begin_order(&mut Scripted::new(vec![0.9])), 0);
        // The untried tacks keep their untried weight (no prior against them: evidence).
        let r = s.ranking();
        assert!(r.iter().all(|l| l.weight < 45.0), "{r:?}");
        // Success on flat water says nothing of a heavy sea: the prior holds there.
        let mut s = default_list();
        s.observe(FLAT);
        assert_eq!(s.begin_order(&mut Scripted::new(vec![0.9])), 0);
        s.record_success(4.0);
        s.observe(HEAVY);
        assert_eq!(
            s.begin_order(&mut Scripted::new(vec![0.9])),
            0,
            "known tack"
        );
        s.abandon();
        let r = s.ranking();
        // BasicTack has records and keeps its weight; the untried tacks are presumed failed.
        assert!(
            r.iter()
                .filter(|l| [1, 2].contains(&l.procedure))
                .all(|l| l.weight >= 45.0)
        );
    }
}
