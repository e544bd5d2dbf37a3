//! Wrapping, signed differences and averaging of angles in degrees.

/// Wraps an angle to `[0, 360)`.
///
/// Non-finite input is returned unchanged so that a fault stays visible downstream.
pub fn wrap_360(deg: f64) -> f64 {
    // Already in range (nearly always): the remainder is `deg` itself, minus zero included,
    // so the division is skipped without changing a bit.
    if (0.0..360.0).contains(&deg) {
        return deg;
    }
    let r = deg.rem_euclid(360.0);
    // rem_euclid can return 360.0 for tiny negative inputs through rounding.
    if r >= 360.0 { 0.0 } else { r }
}

/// Wraps an angle to `(-180, 180]`.
pub fn wrap_180(deg: f64) -> f64 {
    let r = wrap_360(deg);
    if r > 180.0 { r - 360.0 } else { r }
}

/// The signed shortest rotation from `from` to `to`, in `(-180, 180]`.
///
/// Positive means `to` lies clockwise (to starboard) of `from`.
pub fn signed_difference(to: f64, from: f64) -> f64 {
    wrap_180(to - from)
}

/// Circular mean of angles, accumulated on their sines and cosines.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct CircularMean {
    sin: f64,
    cos: f64,
    count: usize,
}

impl CircularMean {
    /// An empty mean.
    pub fn new() -> Self {
        Self::default()
    }

    /// Adds one angle with weight 1.
    pub fn push(&mut self, deg: f64) {
        let r = deg.to_radians();
        self.sin += r.sin();
        self.cos += r.cos();
        self.count += 1;
    }

    /// Number of angles pushed.
    pub fn len(&self) -> usize {
        self.count
    }

    /// Whether no angle was pushed.
    pub fn is_empty(&self) -> bool {
        self.count == 0
    }

    /// The mean direction in `[0, 360)`, or `None` when empty or when the angles cancel out.
    pub fn mean(&self) -> Option<f64> {
        if self.count == 0 || (self.sin.abs() < 1e-12 && self.cos.abs() < 1e-12) {
            return None;
        }
        Some(wrap_360(self.sin.atan2(self.cos).to_degrees()))
    }

    /// Mean resultant length in `[0, 1]`: 1 when every angle is the same, near 0 when spread.
    pub fn concentration(&self) -> f64 {
        if self.count == 0 {
            return 0.0;
        }
        self.sin.hypot(self.cos) / self.count as f64
    }
}

impl FromIterator<f64> for CircularMean {
    fn from_iter<I: IntoIterator<Item = f64>>(iter: I) -> Self {
        let mut m = Self::new();
        for a in iter {
            m.push(a);
        }
        m
    }
}

/// A first-order low-pass filter of an angle, run on its sine and cosine so that it never
/// jumps across the 359 -> 0 wrap.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AngleLowPass {
    time_constant: f64,
    state: Option<(f64, f64)>,
}

impl AngleLowPass {
    /// A filter with the given time constant in seconds (0 passes the input through).
    pub fn new(time_constant_s: f64) -> Self {
        Self {
            time_constant: time_constant_s.max(0.0),
            state: None,
        }
    }

    /// A filter with the given cut-off frequency in hertz.
    pub fn with_cutoff_hz(hz: f64) -> Self {
        Self::new(1.0 / (2.0 * std::f64::consts::PI * hz))
    }

    /// Feeds one sample taken `dt_s` seconds after the previous one and returns the output.
    ///
    /// The first sample initialises the filter. Non-finite samples are ignored.
    pub fn update(&mut self, deg: f64, dt_s: f64) -> Option<f64> {
        if !deg.is_finite() {
            return self.value();
        }
        let r = deg.to_radians();
        let (s, c) = (r.sin(), r.cos());
        let next = match self.state {
            None => (s, c),
            Some((ps, pc)) => {
                let dt = if dt_s.is_finite() { dt_s.max(0.0) } else { 0.0 };
                let alpha = if self.time_constant <= 0.0 {
                    1.0
                } else {
                    dt / (self.time_constant + dt)
                };
                (ps + alpha * (s - ps), pc + alpha * (c - pc))
            }
        };
        self.state = Some(next);
        self.value()
    }

    /// The current output in `[0, 360)`, or `None` before the first sample.
    pub fn value(&self) -> Option<f64> {
        let (s, c) = self.state?;
        if s.abs() < 1e-12 && c.abs() < 1e-12 {
            return None;
        }
        Some(wrap_360(s.atan2(c).to_degrees()))
    }

    /// Forgets the state; the next sample initialises the filter again.
    pub fn reset(&mut self) {
        self.state = None;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn close(a: f64, b: f64) -> bool {
        signed_difference(a, b).abs() < 1e-9
    }

    #[test]
    fn wraps() {
        assert_eq!(wrap_360(360.0), 0.0);
        assert_eq!(wrap_360(-10.0), 350.0);
        assert_eq!(wrap_360(725.0), 5.0);
        assert_eq!(wrap_180(180.0), 180.0);
        assert_eq!(wrap_180(-180.0), 180.0);
        assert_eq!(wrap_180(190.0), -170.0);
        assert!(wrap_360(-1e-20) < 360.0);
    }

    #[test]
    fn signed_difference_takes_the_short_way() {
        assert_eq!(signed_difference(10.0, 350.0), 20.0);
        assert_eq!(signed_difference(350.0, 10.0), -20.0);
        assert_eq!(signed_difference(90.0, 270.0), 180.0);
    }

    #[test]
    fn circular_mean_across_north() {
        let m: CircularMean = [350.0, 10.0].into_iter().collect();
        assert!(close(m.mean().expect("mean"), 0.0));
        assert!(m.concentration() > 0.98);
        let opposite: CircularMean = [0.0, 180.0].into_iter().collect();
        assert_eq!(opposite.mean(), None);
        assert_eq!(CircularMean::new().mean(), None);
    }

    #[test]
    fn low_pass_does_not_jump_across_the_wrap() {
        let mut f = AngleLowPass::new(1.0);
        f.update(355.0, 0.1);
        for _ in 0..200 {
            let v = f.update(5.0, 0.1).expect("value");
            // Always on the short arc between 355 and 5.
            assert!(!(10.0..350.0).contains(&v), "jumped to {v}");
        }
        assert!(signed_difference(f.value().expect("value"), 5.0).abs() < 1e-6);
    }

    #[test]
    fn low_pass_time_constant() {
        let mut f = AngleLowPass::new(10.0);
        f.update(0.0, 0.0);
        let v = f.update(90.0, 1.0).expect("value");
        assert!(v > 0.0 && v < 20.0, "{v}");
        let mut pass = AngleLowPass::new(0.0);
        pass.update(0.0, 0.0);
        assert!(close(pass.update(123.0, 0.1).expect("value"), 123.0));
    }

    /// `wrap_360` as first written, without the in-range shortcut.
    fn wrap_360_by_remainder(deg: f64) -> f64 {
        let r = deg.rem_euclid(360.0);
        if r >= 360.0 { 0.0 } else { r }
    }

    #[test]
    fn the_in_range_shortcut_changes_no_bit() {
        for a in [
            0.0,
            -0.0,
            1e-300,
            -1e-300,
            359.99999999999994,
            360.0,
            -1e-20,
            f64::NAN,
        ] {
            assert_eq!(
                wrap_360(a).to_bits(),
                wrap_360_by_remainder(a).to_bits(),
                "{a}"
            );
        }
    }

    proptest! {
        #[test]
        fn wrap_360_is_the_remainder_bit_for_bit(a in -1e6f64..1e6) {
            prop_assert_eq!(wrap_360(a).to_bits(), wrap_360_by_remainder(a).to_bits());
        }

        #[test]
        fn wrap_ranges(a in -1e6f64..1e6) {
            let w = wrap_360(a);
            prop_assert!((0.0..360.0).contains(&w));
            let h = wrap_180(a);
            prop_assert!(h > -180.0 && h <= 180.0);
        }

        #[test]
        fn difference_adds_back(a in 0f64..360.0, b in 0f64..360.0) {
            prop_assert!(close(wrap_360(b + signed_difference(a, b)), a));
        }
    }
}
