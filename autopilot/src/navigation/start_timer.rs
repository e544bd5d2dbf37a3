//! The start_timer task: arm a timer that, after N seconds, jumps to a labelled task.
//!
//! The task itself finishes at once (the next task starts at the same step); the timer runs in
//! the task runner, whatever task is current, and fires once. Arming a timer replaces any
//! timer still running. Typical use: a start sequence, keeping station near the line until the
//! gun, then jumping to the first mark of the course. Restarting the mission disarms the
//! timer; a timer task met again when the task list starts over arms it again.

use serde::{Deserialize, Serialize};

/// A running timer.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Timer {
    /// When it fires, seconds (the navigation's clock).
    pub fires_at_s: f64,
    /// The label it jumps to.
    pub jump_to: String,
    /// The index of the labelled task.
    pub target_index: usize,
}

impl Timer {
    /// A timer armed at `now_s` for `seconds`, jumping to task `target_index` labelled
    /// `jump_to`.
    pub fn arm(now_s: f64, seconds: f64, jump_to: impl Into<String>, target_index: usize) -> Self {
        Self {
            fires_at_s: now_s + seconds,
            jump_to: jump_to.into(),
            target_index,
        }
    }

    /// Whether it has fired by `now_s`.
    pub fn due(&self, now_s: f64) -> bool {
        now_s >= self.fires_at_s
    }

    /// Seconds left at `now_s` (0 once due).
    pub fn remaining(&self, now_s: f64) -> f64 {
        (self.fires_at_s - now_s).max(0.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fires_after_its_time() {
        let t = Timer::arm(100.0, 30.0, "go", 3);
        assert!(!t.due(129.9));
        assert!((t.remaining(110.0) - 20.0).abs() < 1e-9);
        assert!(t.due(130.0));
        assert_eq!(t.remaining(200.0), 0.0);
        assert_eq!(t.target_index, 3);
    }
}
