//! Answer budgets (sans-IO): token buckets counted in frames, so that no sender makes the boat
//! answer faster than a set rate.

use std::time::Duration;

/// How many answer frames a sender may cause: `burst` at once, `per_second` sustained.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BudgetRate {
    /// Most frames at once (the bucket's size).
    pub burst: f64,
    /// Frames per second refilled.
    pub per_second: f64,
}

impl Default for BudgetRate {
    /// 100 frames at once, 50 a second: a whole parameter list and then some for an honest
    /// ground station, a trickle for a flood.
    fn default() -> Self {
        Self {
            burst: 100.0,
            per_second: 50.0,
        }
    }
}

/// A token bucket of frames.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Budget {
    rate: BudgetRate,
    tokens: f64,
    at: Option<Duration>,
}

impl Budget {
    /// A full bucket of `rate` (a negative or non-finite figure counts as 0).
    pub fn new(rate: BudgetRate) -> Self {
        let clean = |x: f64| if x.is_finite() { x.max(0.0) } else { 0.0 };
        let rate = BudgetRate {
            burst: clean(rate.burst),
            per_second: clean(rate.per_second),
        };
        Self {
            rate,
            tokens: rate.burst,
            at: None,
        }
    }

    /// Takes `cost` frames at `now` (any monotonic clock) if the bucket holds them; false (and
    /// nothing taken) otherwise.
    pub fn take(&mut self, now: Duration, cost: f64) -> bool {
        if let Some(at) = self.at {
            let dt = now.saturating_sub(at).as_secs_f64();
            self.tokens = (self.tokens + dt * self.rate.per_second).min(self.rate.burst);
        }
        self.at = Some(now);
        if self.tokens >= cost {
            self.tokens -= cost;
            true
        } else {
            false
        }
    }

    /// Returns `cost` frames taken by a request refused elsewhere (never above the burst).
    pub fn give_back(&mut self, cost: f64) {
        self.tokens = (self.tokens + cost).min(self.rate.burst);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn s(x: f64) -> Duration {
        Duration::from_secs_f64(x)
    }

    #[test]
    fn a_burst_then_the_rate() {
        let mut b = Budget::new(BudgetRate {
            burst: 10.0,
            per_second: 5.0,
        });
        assert!(b.take(s(0.0), 10.0));
        assert!(!b.take(s(0.0), 1.0));
        assert!(!b.take(s(0.1), 1.0), "half a frame refilled");
        assert!(b.take(s(0.2), 1.0));
        // Never more than the burst, however long the wait.
        assert!(!b.take(s(100.0), 11.0));
        assert!(b.take(s(100.0), 10.0));
    }

    #[test]
    fn a_refused_take_costs_nothing() {
        let mut b = Budget::new(BudgetRate {
            burst: 3.0,
            per_second: 0.0,
        });
        assert!(!b.take(s(0.0), 4.0));
        assert!(b.take(s(0.0), 3.0));
    }

    #[test]
    fn bad_figures_give_an_empty_bucket() {
        let mut b = Budget::new(BudgetRate {
            burst: f64::NAN,
            per_second: -1.0,
        });
        assert!(!b.take(s(1.0), 1.0));
        assert!(b.take(s(2.0), 0.0));
    }
}
