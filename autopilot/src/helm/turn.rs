//! How far a tack has turned, and whether it is still turning: what tells a slow light-air
//! tack from a stall, what lets a tack still turning run past a short timeout, and what
//! decides whom a quick success after a cut is credited to.
//!
//! The measure ([`progress_angle`]) is how far the bow has come round, from the apparent wind
//! angle signed towards the tack sought (positive on the new side,
//! `helm::stall`'s new-side angle): a tack climbs from about 130 degrees
//! (close hauled on the old tack) through [`HALFWAY_DEG`] (head to wind) to 230 (close hauled
//! on the new one); a jibe from 50 through 180 (dead downwind) to 240 (the window's far
//! edge). The bow is *turning* while the measure has beaten its best by [`PROGRESS_DEG`]
//! within the last [`PROGRESS_WINDOW_S`]: a tack at 2 degrees a second in a drifter is
//! turning, a boat hanging head to wind and swinging in the waves is not (its best stops
//! rising).

use super::procedure::Crossing;

/// Head to wind for a tack, dead downwind for a jibe: half the turn, degrees.
pub const HALFWAY_DEG: f64 = 180.0;

/// How far the bow of a procedure that crosses so has come round, degrees, when the new-side
/// angle is `side`; `None` for the recovery, which handles a stall itself.
pub fn progress_angle(crossing: Crossing, side: f64) -> Option<f64> {
    match crossing {
        Crossing::HeadToWind => Some(HALFWAY_DEG + side),
        Crossing::Downwind => Some((-side).rem_euclid(360.0)),
        Crossing::Recovery => None,
    }
}

/// The angle must beat its best by this much to count as progress, degrees.
pub const PROGRESS_DEG: f64 = 2.0;
/// Progress within this many seconds means the bow is still turning, s.
pub const PROGRESS_WINDOW_S: f64 = 1.5;

/// One attempt's progress through the wind.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TurnProgress {
    best: f64,
    improved_at: f64,
}

impl Default for TurnProgress {
    fn default() -> Self {
        Self::new()
    }
}

impl TurnProgress {
    /// Nothing seen yet.
    pub const fn new() -> Self {
        Self {
            best: f64::NAN,
            improved_at: f64::NAN,
        }
    }

    /// One step: the attempt is `elapsed` s old and the new-side angle is `side` degrees.
    /// Returns whether this step beat the best by [`PROGRESS_DEG`] (the first step counts).
    pub fn update(&mut self, elapsed: f64, side: f64) -> bool {
        if !(elapsed.is_finite() && side.is_finite()) {
            return false;
        }
        if self.best.is_nan() || side >= self.best + PROGRESS_DEG {
            self.best = side;
            self.improved_at = elapsed;
            return true;
        }
        false
    }

    /// Whether the bow is still turning towards the new tack at `elapsed`: progress within
    /// the last [`PROGRESS_WINDOW_S`].
    pub fn turning(&self, elapsed: f64) -> bool {
        self.turning_within(elapsed, PROGRESS_WINDOW_S)
    }

    /// Whether the measure beat its best within the last `window_s` at `elapsed`.
    pub fn turning_within(&self, elapsed: f64, window_s: f64) -> bool {
        elapsed - self.improved_at <= window_s
    }

    /// The best new-side angle seen, degrees (NaN before any step).
    pub fn best(&self) -> f64 {
        self.best
    }

    /// Whether the bow has been more than half way round ([`HALFWAY_DEG`]: through head to
    /// wind for a tack, past dead downwind for a jibe).
    pub fn past_halfway(&self) -> bool {
        self.best > HALFWAY_DEG
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_slow_steady_turn_is_turning_and_a_swing_head_to_wind_is_not() {
        // 3 degrees a second, a drifter's tack: turning all the way.
        let mut slow = TurnProgress::new();
        for i in 0..200 {
            let t = 0.1 * f64::from(i);
            slow.update(t, 135.0 + 3.0 * t);
            assert!(slow.turning(t), "at {t} s");
        }
        assert!(slow.past_halfway());
        // Head to wind, swinging 8 degrees either way: not turning once the swing has been
        // seen at its widest.
        let mut stuck = TurnProgress::new();
        let mut turning = Vec::new();
        for i in 0..100 {
            let t = 0.1 * f64::from(i);
            stuck.update(t, 175.0 + 8.0 * (t * 2.0).sin());
            turning.push(stuck.turning(t));
        }
        assert!(turning[..10].iter().all(|&x| x));
        assert!(turning[40..].iter().all(|&x| !x), "{turning:?}");
        assert!(stuck.past_halfway(), "the swing reached the new side");
    }

    #[test]
    fn nothing_seen_is_neither_turning_nor_across() {
        let mut p = TurnProgress::new();
        assert!(!p.turning(0.0));
        assert!(!p.past_halfway());
        assert!(!p.update(f64::NAN, 3.0));
        assert!(!p.update(1.0, f64::NAN));
        assert!(p.best().is_nan());
        assert!(p.update(1.0, 150.0));
        assert!(p.turning(2.5) && !p.turning(2.6));
        assert!(!p.past_halfway());
    }

    #[test]
    fn a_tack_and_a_jibe_are_measured_the_way_they_turn() {
        let tack = |side| progress_angle(Crossing::HeadToWind, side);
        let jibe = |side| progress_angle(Crossing::Downwind, side);
        // A tack from close hauled on the old side, head to wind, close hauled on the new.
        assert_eq!(
            [tack(-50.0), tack(0.0), tack(50.0)],
            [Some(130.0), Some(180.0), Some(230.0)]
        );
        // A jibe: bearing away on the old side, dead downwind, reaching on the new side.
        assert_eq!(
            [jibe(-50.0), jibe(-120.0), jibe(180.0), jibe(120.0)],
            [Some(50.0), Some(120.0), Some(180.0), Some(240.0)]
        );
        assert_eq!(progress_angle(Crossing::Recovery, 0.0), None);
    }
}
