//! What the helm measures of the day before an order, from the boat's own motion: the speed
//! it sails at and how much that speed oscillates (the sea state as the hull feels it: in a
//! chop the boat surges on every wave, on flat water only the sensor's noise moves it).
//! A strategy is told these at every order ([`SelectionStrategy::observe`]) and may compare
//! the days its records come from.
//!
//! [`SelectionStrategy::observe`]: super::SelectionStrategy::observe

/// Time constant of the averages, s.
const TIME_CONSTANT_S: f64 = 10.0;
/// Two speeds within this ratio of each other are alike.
const SPEED_RATIO: f64 = 1.5;
/// Below this speed, m/s, two speeds are both a standstill.
const STANDSTILL_MPS: f64 = 0.05;

/// The conditions of an order, as the helm measured them in the seconds before it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Conditions {
    /// Mean speed, m/s.
    pub speed: f64,
    /// Standard deviation of the speed about that mean, m/s.
    pub sea: f64,
}

impl Conditions {
    /// Whether records made in `other` say something of these: speeds within a ratio of 1.5
    /// (or both a standstill). Unknown (not finite) conditions are like nothing.
    ///
    /// The sea is not compared: measured so (the speed's deviation about a 10 s mean), it is
    /// the boat's own accelerations as much as the waves, and does not tell chop from flat
    /// water (generated days, day seed 2, seed 1000: 0.07 to 0.24 m/s before the orders of
    /// a light-chop day, 0.08 to 0.21 on a shifty day of flat water to 0.08 m waves, 0.24
    /// to 0.55 at a first order while the boat gathers way); the tacks' own outcomes do.
    pub fn alike(&self, other: &Conditions) -> bool {
        let (a, b) = (self.speed, other.speed);
        a.is_finite()
            && b.is_finite()
            && ((a <= STANDSTILL_MPS && b <= STANDSTILL_MPS)
                || (a.max(b) <= SPEED_RATIO * a.min(b).max(f64::MIN_POSITIVE)))
    }
}

/// Running mean and variance of the speed (exponential, `TIME_CONSTANT_S`, 10 s).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SeaState {
    mean: f64,
    variance: f64,
    last: f64,
}

impl Default for SeaState {
    fn default() -> Self {
        Self::new()
    }
}

impl SeaState {
    /// Nothing measured yet.
    pub const fn new() -> Self {
        Self {
            mean: f64::NAN,
            variance: 0.0,
            last: f64::NAN,
        }
    }

    /// One step at `time` with the boat at `speed`.
    pub fn update(&mut self, time: f64, speed: f64) {
        if !(time.is_finite() && speed.is_finite()) {
            return;
        }
        if self.mean.is_nan() {
            self.mean = speed;
            self.variance = 0.0;
        } else {
            let dt = (time - self.last).clamp(0.0, TIME_CONSTANT_S);
            let a = dt / TIME_CONSTANT_S;
            let d = speed - self.mean;
            self.mean += a * d;
            self.variance = (1.0 - a) * (self.variance + a * d * d);
        }
        self.last = time;
    }

    /// The conditions measured so far (NaN speed before any step).
    pub fn conditions(&self) -> Conditions {
        Conditions {
            speed: self.mean,
            sea: self.variance.max(0.0).sqrt(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn measure(speed: impl Fn(f64) -> f64) -> Conditions {
        let mut s = SeaState::new();
        for i in 0..600 {
            let t = 0.1 * f64::from(i);
            s.update(t, speed(t));
        }
        s.conditions()
    }

    #[test]
    fn a_chop_shows_in_the_speed() {
        let flat = measure(|_| 0.8);
        assert!(
            (flat.speed - 0.8).abs() < 1e-9 && flat.sea < 1e-9,
            "{flat:?}"
        );
        // Surging 0.15 m/s either way on 1.3 s waves: a standard deviation of about 0.1.
        let chop = measure(|t| 0.7 + 0.15 * (t * std::f64::consts::TAU / 1.3).sin());
        assert!((chop.speed - 0.7).abs() < 0.02, "{chop:?}");
        assert!((0.08..0.13).contains(&chop.sea), "{chop:?}");
        // Alike by speed: within 1.5x, whatever the oscillation.
        assert!(flat.alike(&chop));
        assert!(chop.alike(&measure(|t| 0.8 + 0.1 * (t * 4.0).sin())));
        assert!(!chop.alike(&measure(|t| 0.3 + 0.15 * (t * 4.0).sin())));
        assert!(!flat.alike(&measure(|_| 0.4)));
    }

    #[test]
    fn unknown_conditions_are_like_nothing() {
        let unknown = SeaState::new().conditions();
        assert!(unknown.speed.is_nan());
        assert!(!unknown.alike(&unknown));
        let flat = measure(|_| 0.8);
        assert!(flat.alike(&flat) && !flat.alike(&unknown));
        let stopped = Conditions {
            speed: 0.0,
            sea: 0.0,
        };
        assert!(stopped.alike(&stopped));
    }
}
