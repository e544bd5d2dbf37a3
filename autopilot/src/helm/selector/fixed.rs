//! A strategy that always tries one procedure: the yardstick each procedure is measured by.

use super::{RankedEntry, SelectionStrategy, UnitRandom};

/// Always tries the same procedure, and tries it again after a timeout.
///
/// Keeps the same statistics as the paper's selector so that telemetry reads the same.
#[derive(Debug, Clone)]
pub struct FixedSelector {
    procedure: usize,
    count: usize,
    timeout: f64,
    times: Vec<Vec<f64>>,
    successes: Vec<u32>,
    failures: Vec<u32>,
    active: bool,
}

impl FixedSelector {
    /// Always `procedure` (an initial position below `count`), with this timeout.
    pub fn new(procedure: usize, count: usize, timeout_s: f64) -> Self {
        let count = count.max(procedure + 1);
        Self {
            procedure,
            count,
            timeout: timeout_s,
            times: vec![Vec::new(); count],
            successes: vec![0; count],
            failures: vec![0; count],
            active: false,
        }
    }

    fn push(&mut self, t: f64) {
        let v = &mut self.times[self.procedure];
        if v.len() == super::paper::HISTORY_LEN {
            v.remove(0);
        }
        v.push(t);
    }
}

impl SelectionStrategy for FixedSelector {
    fn begin_order(&mut self, _rng: &mut dyn UnitRandom) -> usize {
        self.active = true;
        self.procedure
    }

    fn record_success(&mut self, duration_s: f64) {
        if self.active {
            self.push(duration_s);
            self.successes[self.procedure] += 1;
        }
        self.active = false;
    }

    fn record_failure(&mut self) -> (usize, f64) {
        let t = 1.5 * self.timeout;
        self.push(t);
        self.failures[self.procedure] += 1;
        (self.procedure, t)
    }

    fn abandon(&mut self) {
        self.active = false;
    }

    fn ranking(&self) -> Vec<RankedEntry> {
        let mut order: Vec<usize> = vec![self.procedure];
        order.extend((0..self.count).filter(|&p| p != self.procedure));
        order
            .into_iter()
            .map(|p| {
                let times = self.times[p].clone();
                let weight = if times.is_empty() {
                    0.0
                } else {
                    times.iter().sum::<f64>() / times.len() as f64
                };
                RankedEntry {
                    procedure: p,
                    weight,
                    explored: false,
                    attempts: self.successes[p] + self.failures[p],
                    successes: self.successes[p],
                    failures: self.failures[p],
                    times,
                }
            })
            .collect()
    }

    fn timeout(&self) -> f64 {
        self.timeout
    }

    fn reset_statistics(&mut self) {
        *self = Self::new(self.procedure, self.count, self.timeout);
    }

    fn procedure_state(&self, procedure: usize) -> Option<serde_json::Value> {
        serde_json::to_value(super::PlainState {
            times: self.times.get(procedure)?.clone(),
            attempts: self.successes[procedure] + self.failures[procedure],
            successes: self.successes[procedure],
            failures: self.failures[procedure],
        })
        .ok()
    }

    fn restore_procedure(
        &mut self,
        procedure: usize,
        state: &serde_json::Value,
    ) -> Result<(), String> {
        let s = super::PlainState::parse(state)?;
        if procedure >= self.count {
            return Err(format!("no procedure {procedure}"));
        }
        self.times[procedure] = s.times;
        self.successes[procedure] = s.successes;
        self.failures[procedure] = s.failures;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::helm::selector::Scripted;

    #[test]
    fn always_the_same_procedure() {
        let mut s = FixedSelector::new(2, 4, 10.0);
        let mut rng = Scripted::new(vec![0.5]);
        assert_eq!(s.begin_order(&mut rng), 2);
        assert_eq!(s.record_failure(), (2, 15.0));
        s.record_success(4.0);
        let r = s.ranking();
        assert_eq!(r[0].procedure, 2);
        assert_eq!((r[0].successes, r[0].failures), (1, 1));
    }
}
