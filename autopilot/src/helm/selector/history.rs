//! One procedure's record, as the paper's, the aging and the fixed strategies keep it: its last
//! [`HISTORY_LEN`] values (times, or costs) and its counters. It is also what they persist.

use super::{HISTORY_LEN, RankedEntry};
use serde::{Deserialize, Serialize};

/// The last values recorded for a procedure, oldest first, and its counters.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct History {
    /// Recorded values, oldest first (seconds, or seconds of cost).
    pub times: Vec<f64>,
    /// Attempts.
    pub attempts: u32,
    /// Successes.
    pub successes: u32,
    /// Failures.
    pub failures: u32,
}

/// The persisted form of procedure `procedure`'s record, for the strategies that keep one
/// [`History`] per procedure.
pub fn state_of(entries: &[History], procedure: usize) -> Option<serde_json::Value> {
    entries.get(procedure)?.to_state()
}

/// Restores procedure `procedure`'s record from its persisted form; a malformed state or an
/// unknown procedure is refused and changes nothing.
pub fn restore_into(
    entries: &mut [History],
    procedure: usize,
    state: &serde_json::Value,
) -> Result<(), String> {
    let h = History::from_state(state)?;
    let slot = entries
        .get_mut(procedure)
        .ok_or_else(|| format!("no procedure {procedure}"))?;
    *slot = h;
    // Room for every value, so that recording after a restore does not allocate either.
    slot.times
        .reserve(HISTORY_LEN.saturating_sub(slot.times.len()));
    Ok(())
}

impl History {
    /// An empty record with room for its [`HISTORY_LEN`] values, so that recording never
    /// allocates once running.
    pub fn with_room() -> Self {
        Self {
            times: Vec::with_capacity(HISTORY_LEN),
            ..Self::default()
        }
    }

    /// Forgets everything, keeping the room the values had.
    pub fn reset(&mut self) {
        self.times.clear();
        self.attempts = 0;
        self.successes = 0;
        self.failures = 0;
    }

    /// Records one attempt: its value, and whether it succeeded.
    pub fn record(&mut self, value: f64, success: bool) {
        if self.times.len() == HISTORY_LEN {
            self.times.remove(0);
        }
        self.times.push(value);
        self.attempts += 1;
        if success {
            self.successes += 1;
        } else {
            self.failures += 1;
        }
    }

    /// Replaces the last value, a failure, by a success of `value` (credit after a cut);
    /// false, and nothing changed, when the last record is not a failure.
    pub fn amend_last_failure(&mut self, value: f64) -> bool {
        match self.times.last_mut() {
            Some(last) if self.failures > 0 => {
                *last = value;
                self.failures -= 1;
                self.successes += 1;
                true
            }
            _ => false,
        }
    }

    /// The mean of the values, `None` when never tried (the paper's weight).
    pub fn mean(&self) -> Option<f64> {
        (!self.times.is_empty()).then(|| self.times.iter().sum::<f64>() / self.times.len() as f64)
    }

    /// The mean with the newest value weighted 1, the one before `recency`, then
    /// `recency`², ...; `recency` 1 is the plain mean.
    pub fn recency_mean(&self, recency: f64) -> Option<f64> {
        let (mut sum, mut w, mut k) = (0.0, 0.0, 1.0);
        for v in self.times.iter().rev() {
            sum += k * v;
            w += k;
            k *= recency;
        }
        (w > 0.0).then(|| sum / w)
    }

    /// The line of the ranking for this procedure.
    pub fn ranked(&self, procedure: usize, weight: f64, explored: bool) -> RankedEntry {
        RankedEntry {
            procedure,
            weight,
            explored,
            times: self.times.clone(),
            attempts: self.attempts,
            successes: self.successes,
            failures: self.failures,
        }
    }

    /// As persisted.
    pub fn to_state(&self) -> Option<serde_json::Value> {
        serde_json::to_value(self).ok()
    }

    /// Parses and checks a persisted record.
    pub fn from_state(v: &serde_json::Value) -> Result<Self, String> {
        let s: History = serde_json::from_value(v.clone()).map_err(|e| e.to_string())?;
        if s.times.len() > HISTORY_LEN {
            return Err(format!("more than {HISTORY_LEN} times"));
        }
        if s.times.iter().any(|t| !t.is_finite() || *t < 0.0) {
            return Err("a time is not a finite number >= 0".into());
        }
        Ok(s)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn keeps_the_last_ten_and_counts() {
        let mut h = History::default();
        for i in 0..12 {
            h.record(f64::from(i), i % 3 != 0);
        }
        assert_eq!(h.times, (2..12).map(f64::from).collect::<Vec<_>>());
        assert_eq!((h.attempts, h.successes, h.failures), (12, 8, 4));
        assert_eq!(h.mean(), Some(6.5));
    }

    #[test]
    fn recency_weights_the_newest() {
        let mut h = History::default();
        assert_eq!(h.recency_mean(0.5), None);
        h.record(10.0, true);
        h.record(4.0, true);
        assert_eq!(h.recency_mean(0.5), Some((4.0 + 0.5 * 10.0) / 1.5));
        assert_eq!(h.recency_mean(1.0), Some(7.0));
    }

    #[test]
    fn persisted_records_are_checked() {
        let h = History {
            times: vec![7.0],
            attempts: 1,
            successes: 1,
            failures: 0,
        };
        assert_eq!(History::from_state(&h.to_state().expect("json")), Ok(h));
        let bad =
            serde_json::json!({"times": [-1.0], "attempts": 1, "successes": 0, "failures": 1});
        assert!(History::from_state(&bad).is_err());
        let long = serde_json::json!({"times": vec![1.0; 11], "attempts": 11, "successes": 11, "failures": 0});
        assert!(History::from_state(&long).is_err());
    }

    #[test]
    fn a_record_with_room_keeps_it_through_recording_and_reset() {
        let mut h = History::with_room();
        let room = h.times.as_ptr();
        for k in 0..3 * HISTORY_LEN {
            h.record(k as f64, k % 2 == 0);
        }
        h.reset();
        h.record(1.0, true);
        assert_eq!(h.times.as_ptr(), room);
        assert_eq!((h.attempts, h.successes, h.failures), (1, 1, 0));
    }
}
