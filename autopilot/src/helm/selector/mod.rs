//! Choosing which tack procedure to try, and in what order.
//!
//! A strategy sorts the configured procedures when the navigation orders a change of tack, is
//! told the outcome of every attempt, and names the next procedure after a failure. The paper's
//! Algorithm 1 is [`PaperSelector`]; other strategies implement the same [`SelectionStrategy`].

mod fixed;
mod paper;
mod random;

pub use fixed::FixedSelector;
pub use paper::{HISTORY_LEN, PaperSelector};
pub use random::{Scripted, UnitRandom};

use serde::{Deserialize, Serialize};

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
pub trait SelectionStrategy: std::fmt::Debug + Send {
    /// A new change of tack is ordered: sort the list and return the procedure to try first.
    fn begin_order(&mut self, rng: &mut dyn UnitRandom) -> usize;
    /// The current attempt succeeded in `duration_s`.
    fn record_success(&mut self, duration_s: f64);
    /// The current attempt timed out: record it; returns the procedure to try next and the
    /// time recorded for the failure.
    fn record_failure(&mut self) -> (usize, f64);
    /// The current attempt was cut off (new order, manual control): nothing is recorded.
    fn abandon(&mut self);
    /// The procedures in the order of the last sort, with their statistics.
    fn ranking(&self) -> Vec<RankedEntry>;
    /// The timeout of one attempt, seconds.
    fn timeout(&self) -> f64;
    /// Forgets every recorded time and counter.
    fn reset_statistics(&mut self);
}
