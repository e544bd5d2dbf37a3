//! The documented range of a number a user gives (a configuration key, a flag), with the rule
//! said the same way everywhere: `must be within (0, 1], got 1.5`.
//!
//! A value is inside only when it is finite: NaN and the infinities are always refused, so a
//! file cannot smuggle `nan` or `inf` past a bound.

use std::fmt;

/// An interval of the real line, each end open or closed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Bounds {
    lo: f64,
    lo_open: bool,
    hi: f64,
    hi_open: bool,
}

impl Bounds {
    /// `[lo, hi]`.
    pub const fn closed(lo: f64, hi: f64) -> Self {
        Self {
            lo,
            lo_open: false,
            hi,
            hi_open: false,
        }
    }

    /// `(lo, hi]`: above `lo`, at most `hi`.
    pub const fn above(lo: f64, hi: f64) -> Self {
        Self {
            lo,
            lo_open: true,
            hi,
            hi_open: false,
        }
    }

    /// `[lo, hi)`: at least `lo`, below `hi`.
    pub const fn below(lo: f64, hi: f64) -> Self {
        Self {
            lo,
            lo_open: false,
            hi,
            hi_open: true,
        }
    }

    /// `(lo, hi)`.
    pub const fn open(lo: f64, hi: f64) -> Self {
        Self {
            lo,
            lo_open: true,
            hi,
            hi_open: true,
        }
    }

    /// The lower end.
    pub const fn lo(&self) -> f64 {
        self.lo
    }

    /// The upper end.
    pub const fn hi(&self) -> f64 {
        self.hi
    }

    /// Whether `v` is finite and inside.
    pub fn contains(&self, v: f64) -> bool {
        let above_lo = if self.lo_open {
            v > self.lo
        } else {
            v >= self.lo
        };
        let below_hi = if self.hi_open {
            v < self.hi
        } else {
            v <= self.hi
        };
        v.is_finite() && above_lo && below_hi
    }

    /// `Ok` when `v` is inside, else the rule broken: `must be within [1, 600], got 1e-300`.
    pub fn check(&self, v: f64) -> Result<(), String> {
        if self.contains(v) {
            Ok(())
        } else {
            Err(format!("must be within {self}, got {}", show(v)))
        }
    }
}

/// A number as an error message shows it: plainly (`1.5`, `600`, `NaN`), or in exponent
/// notation when it is very large or very small (`1e12`, `1e-300`), where the plain form
/// would be hundreds of digits long.
pub fn show(v: f64) -> String {
    if v != 0.0 && v.is_finite() && !(1e-6..1e9).contains(&v.abs()) {
        format!("{v:e}")
    } else {
        format!("{v}")
    }
}

impl fmt::Display for Bounds {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "{}{}, {}{}",
            if self.lo_open { '(' } else { '[' },
            show(self.lo),
            show(self.hi),
            if self.hi_open { ')' } else { ']' }
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ends_open_and_closed() {
        let cases = [
            (Bounds::closed(1.0, 600.0), "[1, 600]", [true, true]),
            (Bounds::above(0.0, 1.0), "(0, 1]", [false, true]),
            (Bounds::below(15.0, 100.0), "[15, 100)", [true, false]),
            (Bounds::open(0.0, 180.0), "(0, 180)", [false, false]),
        ];
        for (b, shown, [lo_in, hi_in]) in cases {
            assert_eq!(b.to_string(), shown);
            assert_eq!(b.contains(b.lo()), lo_in, "{b}");
            assert_eq!(b.contains(b.hi()), hi_in, "{b}");
            assert!(b.contains((b.lo() + b.hi()) / 2.0), "{b}");
        }
    }

    #[test]
    fn non_finite_and_extreme_values_are_outside() {
        let b = Bounds::closed(-1e308, 1e308);
        for v in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            assert!(!b.contains(v), "{v}");
        }
        let t = Bounds::closed(1.0, 600.0);
        for v in [0.0, -1.0, 1e-300, 1e300, 600.000_001, 0.999_999] {
            assert!(!t.contains(v), "{v}");
        }
        assert_eq!(
            t.check(1e-300),
            Err("must be within [1, 600], got 1e-300".to_string())
        );
        assert_eq!(
            t.check(1e300),
            Err("must be within [1, 600], got 1e300".to_string())
        );
        assert_eq!(
            t.check(f64::NAN),
            Err("must be within [1, 600], got NaN".to_string())
        );
        assert_eq!(t.check(1.5), Ok(()));
        assert_eq!(show(-0.5), "-0.5");
        assert_eq!(show(604_800.0), "604800");
        assert_eq!(show(-1.7e308), "-1.7e308");
    }
}
