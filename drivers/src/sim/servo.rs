//! Servos that take time to move: a position that follows its target at a limited rate.

/// A rate-limited servo position.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Servo {
    /// Current position.
    pub position: f64,
    /// Position asked for.
    pub target: f64,
    /// Largest speed, units per second.
    pub rate: f64,
    /// Lowest position.
    pub min: f64,
    /// Highest position.
    pub max: f64,
}

impl Servo {
    /// A servo at `position` moving at most `rate` per second within `[min, max]`.
    pub fn new(position: f64, rate: f64, min: f64, max: f64) -> Self {
        let position = position.clamp(min, max);
        Self {
            position,
            target: position,
            rate,
            min,
            max,
        }
    }

    /// Sets the target, clamped to the travel (a non-finite target is ignored).
    pub fn set_target(&mut self, target: f64) {
        if target.is_finite() {
            self.target = target.clamp(self.min, self.max);
        }
    }

    /// Moves towards the target for `dt` seconds and returns the new position.
    pub fn advance(&mut self, dt: f64) -> f64 {
        let step = self.rate * dt;
        let diff = self.target - self.position;
        self.position = if diff.abs() <= step {
            self.target
        } else {
            self.position + step.copysign(diff)
        };
        self.position
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn moves_at_its_rate_and_stops_at_the_target() {
        let mut s = Servo::new(0.0, 300.0, -40.0, 40.0);
        s.set_target(60.0);
        assert_eq!(s.target, 40.0);
        s.advance(0.1);
        assert!((s.position - 30.0).abs() < 1e-12);
        s.advance(0.1);
        assert_eq!(s.position, 40.0);
        s.set_target(f64::NAN);
        assert_eq!(s.target, 40.0);
        s.set_target(-40.0);
        s.advance(0.02);
        assert!((s.position - 34.0).abs() < 1e-12);
    }
}
