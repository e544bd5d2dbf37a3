//! Choosing which tack procedure to try, and in what order.
//!
//! A strategy sorts the configured procedures when the navigation orders a change of tack, is
//! told the outcome of every attempt, and names the next procedure after a failure. The paper's
//! Algorithm 1 is [`PaperSelector`]; other strategies implement the same [`SelectionStrategy`].

mod adaptive;
mod aging;
mod fixed;
mod history;
mod paper;
mod random;
pub mod survival;

pub use adaptive::{AdaptiveParams, AdaptiveSelector, ArmEstimate};
pub use aging::{AgingParams, AgingSelector};
pub use fixed::FixedSelector;
pub use history::History;
pub use paper::{HISTORY_LEN, PaperSelector};
pub use random::{Scripted, UnitRandom};

use super::procedure::{ManoeuvreState, traits};
use crate::config::BoatConfig;
use serde::{Deserialize, Serialize};

/// The names of the strategies a boat configuration can choose (`tack.strategy`).
pub const STRATEGY_NAMES: &[&str] = &[AgingSelector::NAME, AdaptiveSelector::NAME, PAPER];

/// The name of the paper's strategy in configuration files.
pub const PAPER: &str = "paper";

/// What a strategy makes of one step of the attempt under way.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Verdict {
    /// Let the attempt run (until it completes or times out).
    Continue,
    /// The attempt has failed already (the boat is in irons): end it now as a failure.
    GiveUp,
}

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
    /// One step of the attempt under way, before the helm checks completion and timeout.
    /// A strategy may end the attempt early; the paper's never does.
    fn observe(&mut self, _state: &ManoeuvreState) -> Verdict {
        Verdict::Continue
    }
    /// The distance made good the attempt now ending lost, m (the helm's estimate); called
    /// just before [`SelectionStrategy::record_success`] or
    /// [`SelectionStrategy::record_failure`]. The paper's selector counts only time.
    fn record_distance_lost(&mut self, _metres: f64) {}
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

/// The aging selector over the helm's procedures ([`BoatConfig::helm_procedures`]), told their
/// traits, with the configuration's parameters.
pub fn aging_from_config(config: &BoatConfig) -> AgingSelector {
    let t = &config.tack;
    let names = config.helm_procedures();
    let params = config.procedure_params();
    let traits: Vec<_> = names.iter().map(|n| traits(n, &params)).collect();
    AgingSelector::new(names.len(), t.timeout_s, t.exploration, t.aging)
        .watching(&traits, t.in_irons)
}

/// The strategy the configuration names (`tack.strategy`), over the helm's procedures
/// ([`BoatConfig::helm_procedures`]); an unknown name (validation prevents it) gives the
/// paper's.
pub fn from_config(config: &BoatConfig) -> Box<dyn SelectionStrategy> {
    let t = &config.tack;
    if t.strategy == AgingSelector::NAME {
        Box::new(aging_from_config(config))
    } else if t.strategy == AdaptiveSelector::NAME {
        Box::new(AdaptiveSelector::new(
            config.helm_procedures().len(),
            config.recovery_index(),
            t.timeout_s,
            t.adaptive,
            t.in_irons,
        ))
    } else {
        Box::new(PaperSelector::new(
            t.procedures.len(),
            t.timeout_s,
            t.exploration,
        ))
    }
}
