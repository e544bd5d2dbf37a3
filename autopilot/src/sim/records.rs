//! The full record of a sail's tack orders (schema `windward.sim/2`): every attempt with how it
//! ended and what the selector recorded for it, and every order with the ranking the selector
//! sorted it by, what exploration promoted and the timeout in force at its start.

use crate::helm::{AbandonReason, SelectionStrategy};
use serde::{Deserialize, Serialize};

/// How an attempt ended: the helm's events, one to one.
///
/// | helm event | end |
/// |---|---|
/// | `attempt_succeeded` | `success` |
/// | `attempt_failed`, `in_irons: false` | `timeout` |
/// | `attempt_failed`, `in_irons: true` | `stall_seen` |
/// | `attempt_abandoned`, `reason: new_order` | `new_order` |
/// | `attempt_abandoned`, `reason: manual` | `manual_control` |
/// | `attempt_abandoned`, `reason: reconfigured` | `parameter_change` |
/// | (none: still under way when the sail ended) | `unfinished` |
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum AttemptEnd {
    /// On the new tack within the timeout.
    Success,
    /// Ran out of the timeout in force.
    Timeout,
    /// The helm's stall watcher saw the boat stalled in irons or fallen back.
    StallSeen,
    /// The navigation gave another order.
    NewOrder,
    /// A human took control.
    ManualControl,
    /// The helm's parameters changed during the attempt.
    ParameterChange,
    /// Still under way when the sail ended.
    Unfinished,
}

impl AttemptEnd {
    /// The end of an attempt the helm abandoned for `reason`.
    pub fn abandoned(reason: AbandonReason) -> Self {
        match reason {
            AbandonReason::NewOrder => Self::NewOrder,
            AbandonReason::Manual => Self::ManualControl,
            AbandonReason::Reconfigured => Self::ParameterChange,
        }
    }

    /// Whether the selector recorded a value for an attempt that ended so.
    pub fn is_recorded(self) -> bool {
        matches!(self, Self::Success | Self::Timeout | Self::StallSeen)
    }
}

/// One attempt of a procedure within a tack order.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct AttemptRecord {
    /// Procedure name.
    pub procedure: String,
    /// Its initial position in the helm's list.
    pub index: usize,
    /// Time it started, s.
    pub start: f64,
    /// Time it ended, s (the sail's last step when unfinished).
    pub end: f64,
    /// How it ended.
    pub end_reason: AttemptEnd,
    /// The value the selector recorded for it (its time, its cost with the distance term, or
    /// the failure penalty); null when nothing was recorded (cut off, unfinished) or the
    /// strategy keeps no value.
    pub recorded: Option<f64>,
    /// Distance made good lost during the attempt, m: the velocity made good of the 10 s before
    /// the order times the attempt's duration, minus the distance made good along the same
    /// axis during the attempt. The attempts of an order add up to the order's loss.
    pub distance_lost: f64,
}

/// One procedure's line of the ranking an order was sorted by.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RankedLine {
    /// Procedure name.
    pub procedure: String,
    /// Its initial position in the helm's list.
    pub index: usize,
    /// The weight it was sorted by (lower first).
    pub weight: f64,
    /// Whether exploration promoted it at this sort.
    pub explored: bool,
}

/// What the selector had decided at the start of an order.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct OrderDecision {
    /// The procedures in the order they are tried (cyclically), with their weights.
    pub ranking: Vec<RankedLine>,
    /// The procedures exploration promoted, by name.
    pub explored: Vec<String>,
    /// The timeout of one attempt in force at the order's start, s.
    pub timeout_s: f64,
    /// The speed the helm measured before the order, m/s, when the strategy keeps the
    /// conditions it was told (aging); absent otherwise or when unknown.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub speed_before: Option<f64>,
    /// The significant wave height the helm measured from the IMU's heave before the order,
    /// m (`helm::sea::WaveMotion`), when the strategy keeps it; absent when unknown.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub wave_height_m: Option<f64>,
}

impl OrderDecision {
    /// Whether nothing was read (no ranking).
    pub fn is_empty(&self) -> bool {
        self.ranking.is_empty()
    }

    /// What `selector` says now, its positions named from `names`.
    pub fn of(selector: &dyn SelectionStrategy, names: &[&'static str]) -> Self {
        let name = |i: usize| names.get(i).copied().unwrap_or("?").to_string();
        let conditions = selector.observed();
        let ranking: Vec<RankedLine> = selector
            .ranking()
            .into_iter()
            .map(|r| RankedLine {
                procedure: name(r.procedure),
                index: r.procedure,
                weight: r.weight,
                explored: r.explored,
            })
            .collect();
        Self {
            explored: ranking
                .iter()
                .filter(|r| r.explored)
                .map(|r| r.procedure.clone())
                .collect(),
            ranking,
            timeout_s: selector.timeout(),
            speed_before: conditions.map(|c| c.speed).filter(|v| v.is_finite()),
            wave_height_m: conditions.map(|c| c.wave_height).filter(|v| v.is_finite()),
        }
    }
}

/// The newest value `selector` holds for `procedure`: what it recorded for the attempt that
/// just ended.
pub fn last_recorded(selector: &dyn SelectionStrategy, procedure: usize) -> Option<f64> {
    selector
        .ranking()
        .into_iter()
        .find(|r| r.procedure == procedure)
        .and_then(|r| r.times.last().copied())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::helm::selector::PaperSelector;
    use crate::helm::selector::Scripted;

    #[test]
    fn every_abandon_reason_has_its_end() {
        assert_eq!(
            AttemptEnd::abandoned(AbandonReason::NewOrder),
            AttemptEnd::NewOrder
        );
        assert_eq!(
            AttemptEnd::abandoned(AbandonReason::Manual),
            AttemptEnd::ManualControl
        );
        assert_eq!(
            AttemptEnd::abandoned(AbandonReason::Reconfigured),
            AttemptEnd::ParameterChange
        );
        assert!(AttemptEnd::StallSeen.is_recorded());
        assert!(!AttemptEnd::NewOrder.is_recorded());
        assert_eq!(
            serde_json::to_string(&AttemptEnd::StallSeen)
                .ok()
                .as_deref(),
            Some("\"stall_seen\"")
        );
    }

    #[test]
    fn the_decision_names_the_ranking_and_what_exploration_promoted() {
        let mut s = PaperSelector::new(2, 30.0, 0.3);
        // Both untried: the first draw explores (below 0.3 / 2), weight 0.05 x 0.1.
        let mut rng = Scripted::new(vec![0.1, 0.05, 0.9]);
        s.begin_order(&mut rng);
        let d = OrderDecision::of(&s, &["BasicTack", "BasicJibe"]);
        assert_eq!(d.timeout_s, 30.0);
        assert_eq!(d.ranking.len(), 2);
        assert_eq!(d.explored, [d.ranking[0].procedure.clone()]);
        assert!(d.ranking[0].weight < 0.1, "{d:?}");
        s.record_success(4.5);
        assert_eq!(last_recorded(&s, d.ranking[0].index), Some(4.5));
    }
}
