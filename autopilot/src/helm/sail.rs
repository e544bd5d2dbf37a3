//! Sail trim: the sheet from a lookup table over the apparent wind angle.

use serde::{Deserialize, Serialize};

/// The sheet as a function of the apparent wind angle folded to `[0, 180]`, by linear
/// interpolation between points. 0 is fully sheeted in, 1 fully out.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "Vec<[f64; 2]>", into = "Vec<[f64; 2]>")]
pub struct SailTable {
    points: Vec<[f64; 2]>,
}

/// Why a sail table was refused.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SailTableError {
    /// Fewer than two points.
    #[error("needs at least 2 points [angle, sheet], got {0}")]
    TooShort(usize),
    /// A number that is NaN or infinite.
    #[error("point {index}: values must be finite numbers")]
    NotFinite {
        /// Index of the point.
        index: usize,
    },
    /// An angle outside `[0, 180]`.
    #[error("point {index}: angle {angle} must be within [0, 180] degrees")]
    AngleOutOfRange {
        /// Index of the point.
        index: usize,
        /// The angle given.
        angle: f64,
    },
    /// Angles not strictly increasing.
    #[error("point {index}: angle {angle} must be greater than the previous angle {previous}")]
    NotIncreasing {
        /// Index of the point.
        index: usize,
        /// The angle given.
        angle: f64,
        /// The previous point's angle.
        previous: f64,
    },
    /// A sheet outside `[0, 1]`.
    #[error("point {index}: sheet {sheet} must be within [0, 1]")]
    SheetOutOfRange {
        /// Index of the point.
        index: usize,
        /// The sheet given.
        sheet: f64,
    },
}

impl SailTable {
    /// A table from `[angle, sheet]` points, validated.
    pub fn new(points: Vec<[f64; 2]>) -> Result<Self, SailTableError> {
        if points.len() < 2 {
            return Err(SailTableError::TooShort(points.len()));
        }
        for (index, &[angle, sheet]) in points.iter().enumerate() {
            if !angle.is_finite() || !sheet.is_finite() {
                return Err(SailTableError::NotFinite { index });
            }
            if !(0.0..=180.0).contains(&angle) {
                return Err(SailTableError::AngleOutOfRange { index, angle });
            }
            if !(0.0..=1.0).contains(&sheet) {
                return Err(SailTableError::SheetOutOfRange { index, sheet });
            }
            if index > 0 {
                let previous = points[index - 1][0];
                if angle <= previous {
                    return Err(SailTableError::NotIncreasing {
                        index,
                        angle,
                        previous,
                    });
                }
            }
        }
        Ok(Self { points })
    }

    /// The points of the table.
    pub fn points(&self) -> &[[f64; 2]] {
        &self.points
    }

    /// The sheet for an apparent wind angle (any sign or range; folded to `[0, 180]`), plus an
    /// offset (0.2 for the procedures that sheet out), clamped to `[0, 1]`.
    pub fn sheet(&self, apparent_wind_angle_deg: f64, offset: f64) -> f64 {
        let a = sailing::wrap_180(apparent_wind_angle_deg).abs();
        let base = self.lookup(a);
        let s = base + offset;
        if s.is_finite() {
            s.clamp(0.0, 1.0)
        } else {
            base
        }
    }

    fn lookup(&self, a: f64) -> f64 {
        let pts = &self.points;
        let first = pts[0];
        if !a.is_finite() || a <= first[0] {
            return first[1];
        }
        for w in pts.windows(2) {
            let ([a0, s0], [a1, s1]) = (w[0], w[1]);
            if a <= a1 {
                return s0 + (s1 - s0) * (a - a0) / (a1 - a0);
            }
        }
        pts[pts.len() - 1][1]
    }
}

impl Default for SailTable {
    /// The reference implementation's table for sail sets 2 and 3 (facts.md §1).
    fn default() -> Self {
        Self {
            points: vec![
                [0.0, 0.0],
                [36.0, 0.0],
                [40.0, 0.0519],
                [53.0, 0.0889],
                [85.0, 0.2222],
                [105.0, 0.4444],
                [160.0, 0.7555],
                [178.0, 1.0],
                [180.0, 1.0],
            ],
        }
    }
}

impl TryFrom<Vec<[f64; 2]>> for SailTable {
    type Error = SailTableError;
    fn try_from(points: Vec<[f64; 2]>) -> Result<Self, Self::Error> {
        Self::new(points)
    }
}

impl From<SailTable> for Vec<[f64; 2]> {
    fn from(t: SailTable) -> Self {
        t.points
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn interpolates_and_folds() {
        let t = SailTable::default();
        assert_eq!(t.sheet(20.0, 0.0), 0.0);
        assert!((t.sheet(95.0, 0.0) - 0.3333).abs() < 1e-4);
        assert_eq!(t.sheet(-95.0, 0.0), t.sheet(95.0, 0.0));
        assert_eq!(t.sheet(265.0, 0.0), t.sheet(95.0, 0.0));
        assert_eq!(t.sheet(180.0, 0.0), 1.0);
    }

    #[test]
    fn offset_is_clamped() {
        let t = SailTable::default();
        assert!((t.sheet(53.0, 0.2) - 0.2889).abs() < 1e-9);
        assert_eq!(t.sheet(170.0, 0.2), 1.0);
        assert_eq!(t.sheet(0.0, -0.5), 0.0);
    }

    #[test]
    fn refuses_bad_tables() {
        assert_eq!(
            SailTable::new(vec![[0.0, 0.0]]),
            Err(SailTableError::TooShort(1))
        );
        assert!(matches!(
            SailTable::new(vec![[0.0, 0.0], [0.0, 0.5]]),
            Err(SailTableError::NotIncreasing { index: 1, .. })
        ));
        assert!(matches!(
            SailTable::new(vec![[0.0, 0.0], [90.0, 1.5]]),
            Err(SailTableError::SheetOutOfRange { index: 1, .. })
        ));
        assert!(matches!(
            SailTable::new(vec![[0.0, f64::NAN], [90.0, 1.0]]),
            Err(SailTableError::NotFinite { index: 0 })
        ));
        assert!(matches!(
            SailTable::new(vec![[0.0, 0.0], [200.0, 1.0]]),
            Err(SailTableError::AngleOutOfRange { index: 1, .. })
        ));
    }
}
