//! Choosing which tack procedure to try, and in what order.
//!
//! A strategy sorts the configured procedures when the navigation orders a change of tack, is
//! told the outcome of every attempt, and names the next procedure after a failure. The paper's
//! Algorithm 1 is [`PaperSelector`]; other strategies implement the same [`SelectionStrategy`].
//! Which one the helm uses is a [`Strategy`], read once at the edge and built by
//! [`Strategy::build`], the one factory. Strategies only rank: the helm watches the boat
//! (completion, timeout, a stall in irons) and tells the strategy how each attempt ended.

mod adaptive;
mod aging;
mod fixed;
mod history;
mod paper;
mod random;
mod strategy;
pub mod survival;

pub use adaptive::{AdaptiveParams, AdaptiveSelector, ArmEstimate};
pub use aging::{AgingParams, AgingSelector};
pub use fixed::FixedSelector;
pub use history::History;
pub use paper::{HISTORY_LEN, PaperSelector};
pub use random::{Scripted, UnitRandom};
pub use strategy::{Strategy, StrategyError};

use super::params::HelmParams;
use super::procedure::{Traits, traits};
pub use super::sea::Conditions;
use serde::{Deserialize, Serialize};

/// How an attempt failed, as the helm saw it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Failure {
    /// It ran out of time, `elapsed_s` s after its start.
    TimedOut {
        /// Seconds since the attempt started.
        elapsed_s: f64,
    },
    /// The helm's stall watcher saw the boat stalled in irons (or fallen back), `elapsed_s`
    /// s after its start.
    Stalled {
        /// Seconds since the attempt started.
        elapsed_s: f64,
    },
}

/// For tests: an attempt that ran out of its 30 s.
#[cfg(test)]
pub(crate) const TIMED_OUT: Failure = Failure::TimedOut { elapsed_s: 30.0 };

/// One procedure's line in the current ranking, for telemetry and the console.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RankedEntry {
    /// Index of the procedure in the configured list (its initial position).
    pub procedure: usize,
    /// The weight it was sorted by at the last sort (lower is tried first).
    pub weight: f64,
    /// Whether the exploration draw moved it to the top at the last sort.
    pub explored: bool,
    /// Its recorded times, oldest first, seconds (a failure counts as 1.5 x timeout).
    pub times: Vec<f64>,
    /// Attempts recorded since the statistics were last reset.
    pub attempts: u32,
    /// Successes among them.
    pub successes: u32,
    /// Failures (timeouts) among them.
    pub failures: u32,
}

/// A way of ordering the tack procedures from their past attempts.
pub trait SelectionStrategy: std::fmt::Debug + Send + CloneStrategy {
    /// The conditions the helm measured before the order about to begin
    /// ([`SelectionStrategy::begin_order`] follows). The paper's selector ignores them.
    fn observe(&mut self, _conditions: Conditions) {}
    /// The conditions last observed, when the strategy keeps them (for the records).
    fn observed(&self) -> Option<Conditions> {
        None
    }
    /// A new change of tack is ordered: sort the list and return the procedure to try first.
    fn begin_order(&mut self, rng: &mut dyn UnitRandom) -> usize;
    /// The current attempt succeeded in `duration_s`.
    fn record_success(&mut self, duration_s: f64);
    /// The current attempt failed (timed out, or stalled as the helm's watcher saw it):
    /// record it; returns the procedure to try next and the time recorded for the failure.
    fn record_failure(&mut self, failure: Failure) -> (usize, f64);
    /// The current attempt was cut off (new order, manual control): nothing is recorded.
    fn abandon(&mut self);
    /// The procedures in the order of the last sort, with their statistics.
    fn ranking(&self) -> Vec<RankedEntry>;
    /// The timeout of one attempt, seconds.
    fn timeout(&self) -> f64;
    /// The longest a tack still turning towards the new side (`helm::turn`) may run past
    /// [`SelectionStrategy::timeout`], seconds; the paper's strategy has one timeout.
    fn longest_timeout(&self) -> f64 {
        self.timeout()
    }
    /// Credit after a cut: the attempt of `procedure` that the last failure cut, recorded as
    /// a failure, is recorded instead as a success of `duration_s` (its seconds plus those of
    /// the attempt that took over and completed at once, whose own success is then not
    /// recorded). Returns whether the strategy did so; the paper's Algorithm 1 does not (it
    /// records both as they came), and the helm then records the success as usual.
    fn credit_cut(&mut self, _procedure: usize, _duration_s: f64) -> bool {
        false
    }
    /// Forgets every recorded time and counter.
    fn reset_statistics(&mut self);
    /// The distance made good the attempt now ending lost, m (the helm's estimate), and the
    /// reference velocity made good it was measured against (m/s, >= 0: the helm's before the
    /// order; 0 when it had none); called just before [`SelectionStrategy::record_success`]
    /// or [`SelectionStrategy::record_failure`]. The paper's selector counts only time.
    fn record_distance_lost(&mut self, _metres: f64, _reference_vmg: f64) {}
    /// What the strategy learned of one procedure (by initial position), to persist it.
    fn procedure_state(&self, procedure: usize) -> Option<serde_json::Value>;
    /// Restores what [`SelectionStrategy::procedure_state`] gave, for one procedure; a state
    /// of another strategy or a malformed one is refused and changes nothing.
    fn restore_procedure(
        &mut self,
        procedure: usize,
        state: &serde_json::Value,
    ) -> Result<(), String>;
}

/// A copy of a boxed strategy, its whole state included (the clairvoyant yardstick forks a
/// sail at each order): implemented for every strategy that is `Clone`.
pub trait CloneStrategy {
    /// A boxed copy.
    fn clone_box(&self) -> Box<dyn SelectionStrategy>;
}

impl<T: SelectionStrategy + Clone + 'static> CloneStrategy for T {
    fn clone_box(&self) -> Box<dyn SelectionStrategy> {
        Box::new(self.clone())
    }
}

impl Clone for Box<dyn SelectionStrategy> {
    fn clone(&self) -> Self {
        self.clone_box()
    }
}

/// What a selector may know of each of the helm's procedures
/// ([`HelmParams::helm_procedures`]), by position.
pub fn procedure_traits(params: &HelmParams) -> Vec<Traits> {
    params
        .helm_procedures()
        .iter()
        .map(|p| traits(p.name(), &params.procedure))
        .collect()
}
