//! A strategy that always tries one procedure: the yardstick each procedure is measured by.

use super::history::{restore_into, state_of};
use super::{Failure, History, RankedEntry, SelectionStrategy, UnitRandom};

/// Always tries the same procedure, and tries it again after a timeout.
///
/// Keeps the same statistics as the paper's selector so that telemetry reads the same.
#[derive(Debug, Clone)]
pub struct FixedSelector {
    procedure: usize,
    timeout: f64,
    entries: Vec<History>,
    active: bool,
}

impl FixedSelector {
    /// Always `procedure` (an initial position below `count`), with this timeout.
    pub fn new(procedure: usize, count: usize, timeout_s: f64) -> Self {
        Self {
            procedure,
            timeout: timeout_s,
            entries: (0..count.max(procedure + 1))
                .map(|_| History::with_room())
                .collect(),
            active: false,
        }
    }
}

impl SelectionStrategy for FixedSelector {
    fn begin_order(&mut self, _rng: &mut dyn UnitRandom) -> usize {
        self.active = true;
        self.procedure
    }

    fn record_success(&mut self, duration_s: f64) {
        if self.active {
            self.entries[self.procedure].record(duration_s, true);
        }
        self.active = false;
    }

    fn record_failure(&mut self, _failure: Failure) -> (usize, f64) {
        let t = 1.5 * self.timeout;
        self.entries[self.procedure].record(t, false);
        (self.procedure, t)
    }

    fn abandon(&mut self) {
        self.active = false;
    }

    fn ranking(&self) -> Vec<RankedEntry> {
        let others = (0..self.entries.len()).filter(|&p| p != self.procedure);
        std::iter::once(self.procedure)
            .chain(others)
            .map(|p| {
                let h = &self.entries[p];
                h.ranked(p, h.mean().unwrap_or(0.0), false)
            })
            .collect()
    }

    fn timeout(&self) -> f64 {
        self.timeout
    }

    fn reset_statistics(&mut self) {
        self.entries.iter_mut().for_each(History::reset);
        self.active = false;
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

    #[test]
    fn always_the_same_procedure() {
        let mut s = FixedSelector::new(2, 4, 10.0);
        let mut rng = Scripted::new(vec![0.5]);
        assert_eq!(s.begin_order(&mut rng), 2);
        assert_eq!(s.record_failure(TIMED_OUT), (2, 15.0));
        s.record_success(4.0);
        let r = s.ranking();
        assert_eq!(r[0].procedure, 2);
        assert_eq!((r[0].successes, r[0].failures), (1, 1));
    }
}
