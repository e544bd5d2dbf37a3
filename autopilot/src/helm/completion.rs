//! When a change of tack is complete.

use sailing::{Tack, wrap_180};

/// The window of angles to the wind in which a change of tack counts as complete.
///
/// The boat is on the new tack when its angle to the wind is on the new side and within
/// `[beating_angle, max_angle]`. The upper bound (120 deg by default) is what lets a jibe finish.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CompletionWindow {
    /// Lower bound, degrees (the beating angle, 50 by default).
    pub beating_angle_deg: f64,
    /// Upper bound, degrees (120 by default).
    pub max_angle_deg: f64,
}

impl CompletionWindow {
    /// Whether a boat whose signed angle to the wind is `wind_angle_deg` (positive over
    /// starboard) has completed a change to tack `to`.
    pub fn is_complete(&self, wind_angle_deg: f64, to: Tack) -> bool {
        let a = wrap_180(wind_angle_deg) * to.sign();
        a >= self.beating_angle_deg && a <= self.max_angle_deg
    }
}

impl Default for CompletionWindow {
    fn default() -> Self {
        Self {
            beating_angle_deg: 50.0,
            max_angle_deg: 120.0,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn window_on_the_new_side() {
        let w = CompletionWindow::default();
        assert!(w.is_complete(50.0, Tack::Starboard));
        assert!(w.is_complete(120.0, Tack::Starboard));
        assert!(!w.is_complete(49.9, Tack::Starboard));
        assert!(!w.is_complete(121.0, Tack::Starboard));
        assert!(!w.is_complete(60.0, Tack::Port));
        assert!(w.is_complete(-60.0, Tack::Port));
        assert!(w.is_complete(300.0, Tack::Port));
        assert!(!w.is_complete(180.0, Tack::Port));
    }
}
