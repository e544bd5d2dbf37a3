//! Memos of the pure functions the physics asks again and again with the same argument: the
//! sine and cosine of the heading (the hull step at the start of a step, the truth after it),
//! of the rudder angle (the servo holds it for many steps) and the air's velocity of a wind
//! that changes ten times a second while the physics runs fifty.
//!
//! A memo answers exactly what the function answers (it keeps the function's own result for
//! the argument's exact bits), so no run changes by a bit; it only skips the call.

use sailing::{TrueWind, Velocity};

/// `x.sin_cos()` of the last `x` asked (by its bits).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct SinCos {
    key: Option<u64>,
    sin: f64,
    cos: f64,
}

impl SinCos {
    /// `x.sin_cos()`, from the memo when `x` is the last argument, bit for bit.
    pub fn sin_cos(&mut self, x: f64) -> (f64, f64) {
        if let Some(v) = self.get(x) {
            return v;
        }
        let (sin, cos) = x.sin_cos();
        *self = Self {
            key: Some(x.to_bits()),
            sin,
            cos,
        };
        (sin, cos)
    }

    /// `x.sin_cos()` when the memo holds it, else `None` (for a caller that cannot update it).
    pub fn get(&self, x: f64) -> Option<(f64, f64)> {
        (self.key == Some(x.to_bits())).then_some((self.sin, self.cos))
    }

    /// `x.sin_cos()`, from the memo when it holds it, without updating it.
    pub fn peek(&self, x: f64) -> (f64, f64) {
        self.get(x).unwrap_or_else(|| x.sin_cos())
    }
}

/// The air's velocity over ground of the last true wind asked (by the bits of its direction
/// and speed).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct AirVelocity {
    key: Option<(u64, u64)>,
    air: Velocity,
}

impl AirVelocity {
    /// `wind.air_velocity()`, from the memo when `wind` is the last asked, bit for bit.
    pub fn of(&mut self, wind: &TrueWind) -> Velocity {
        let key = Some((wind.direction.to_bits(), wind.speed.to_bits()));
        if self.key != key {
            *self = Self {
                key,
                air: wind.air_velocity(),
            };
        }
        self.air
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn bits((s, c): (f64, f64)) -> (u64, u64) {
        (s.to_bits(), c.to_bits())
    }

    #[test]
    fn the_sine_and_cosine_are_the_functions_own_bit_for_bit() {
        let mut m = SinCos::default();
        assert_eq!(m.get(0.0), None);
        for x in [0.0, -0.0, 1e-300, 0.3, 3.0, 6.2, -2.5, 1e6, f64::NAN, 0.3] {
            assert_eq!(bits(m.sin_cos(x)), bits(x.sin_cos()), "{x}");
            assert_eq!(m.get(x).map(bits), Some(bits(x.sin_cos())), "{x}");
            assert_eq!(bits(m.peek(x)), bits(x.sin_cos()), "{x}");
        }
        // Zero and minus zero are different arguments: each gets its own answer.
        m.sin_cos(0.0);
        assert_eq!(m.get(-0.0), None);
        assert_eq!(bits(m.peek(-0.0)), bits((-0.0f64).sin_cos()));
    }

    #[test]
    fn the_air_velocity_is_the_winds_own_and_follows_a_change() {
        let mut m = AirVelocity::default();
        let a = TrueWind {
            direction: 350.0,
            speed: 2.0,
        };
        let b = TrueWind {
            direction: 350.0,
            speed: 2.1,
        };
        assert_eq!(m.of(&a), a.air_velocity());
        assert_eq!(m.of(&a), a.air_velocity());
        assert_eq!(m.of(&b), b.air_velocity());
        assert_ne!(m.of(&b), a.air_velocity());
        let zero = TrueWind {
            direction: 0.0,
            speed: 0.0,
        };
        let minus = TrueWind {
            direction: -0.0,
            speed: 0.0,
        };
        assert_eq!(
            m.of(&zero).east.to_bits(),
            zero.air_velocity().east.to_bits()
        );
        assert_eq!(
            m.of(&minus).east.to_bits(),
            minus.air_velocity().east.to_bits()
        );
    }
}
