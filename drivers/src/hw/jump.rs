//! Position jumps caught: a fix further from the reference than the boat can have moved is
//! refused, and the reference is chosen by quality and by the consistency of what follows.
//!
//! Two fixes agree when they lie within `threshold` m, widened to three standard deviations of
//! their difference when their accuracies are known, plus the distance the boat could cover
//! at the measured speed (the larger of the two fixes' speeds over ground) in the time between
//! them.
//!
//! The reference is the last accepted fix. A *poor* fix (fewer than 4 satellites, or an
//! accuracy worse than [`Solution::POOR_ACCURACY_M`]) is accepted while it agrees with the
//! reference, or when there is none, but never holds out against a good one: a good fix that
//! disagrees with a poor reference replaces it at once. A good reference holds against
//! disagreeing fixes until `reanchor_after` of them in a row agree with each other: the
//! receiver is then believed (the boat really is there, or the reference was the outlier).

use super::solution::{Solution, SolutionSource};
use crate::boat::GpsFix;
use sailing::geo::{LatLon, LocalFrame};

/// What the jump detector made of a fix.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum JumpVerdict {
    /// Consistent with the previous accepted fix (or the first one).
    Accepted,
    /// Further from the previous accepted fix than the boat could have moved.
    Jump {
        /// Distance from the previous accepted fix, m.
        distance: f64,
        /// The largest distance allowed, m.
        allowed: f64,
    },
    /// This fix is the new reference: after consistent jumps in a row, or replacing a poor
    /// reference with a good fix.
    Reanchored {
        /// Distance from the previous accepted fix, m.
        distance: f64,
    },
}

#[derive(Debug, Clone, Copy)]
struct Point {
    fix: GpsFix,
    accuracy: Option<f64>,
    poor: bool,
}

impl Point {
    fn of(s: &Solution) -> Self {
        Self {
            fix: s.fix,
            accuracy: s.accuracy_m,
            poor: s.is_poor(),
        }
    }
}

/// The jump filter; see the module documentation.
#[derive(Debug, Clone)]
pub struct JumpDetector {
    threshold: f64,
    reanchor_after: u32,
    reference: Option<Point>,
    /// The last refused fix and how many refused fixes in a row agree with it.
    candidate: Option<(Point, u32)>,
}

impl JumpDetector {
    /// A detector allowing `threshold` m beyond the distance sailed.
    pub fn new(threshold: f64, reanchor_after: u32) -> Self {
        Self {
            threshold,
            reanchor_after,
            reference: None,
            candidate: None,
        }
    }

    /// Distance between two positions, m.
    pub fn distance(a: (f64, f64), b: (f64, f64)) -> f64 {
        let p = LocalFrame::new(LatLon::new(a.0, a.1)).to_local(LatLon::new(b.0, b.1));
        p.x.hypot(p.y)
    }

    /// The distance two fixes may lie apart and still agree, and how far apart they are.
    fn allowed(&self, a: &Point, b: &Point) -> (f64, f64) {
        let distance = Self::distance((a.fix.lat, a.fix.lon), (b.fix.lat, b.fix.lon));
        let dt = (b.fix.time - a.fix.time).abs();
        let speed = a
            .fix
            .speed_over_ground
            .max(b.fix.speed_over_ground)
            .max(0.0);
        let spread = match (a.accuracy, b.accuracy) {
            (Some(x), Some(y)) => 3.0 * x.hypot(y),
            _ => 0.0,
        };
        (distance, self.threshold.max(spread) + speed * dt)
    }

    /// Judges a fix of unknown accuracy (see [`JumpDetector::check_solution`]).
    pub fn check(&mut self, fix: &GpsFix) -> JumpVerdict {
        self.check_solution(&Solution {
            fix: *fix,
            utc: None,
            date: None,
            accuracy_m: None,
            source: SolutionSource::Nmea,
        })
    }

    /// Judges a solution with a position (others are always accepted and change nothing).
    pub fn check_solution(&mut self, s: &Solution) -> JumpVerdict {
        if !s.fix.quality.has_position() {
            return JumpVerdict::Accepted;
        }
        let p = Point::of(s);
        let Some(r) = self.reference else {
            self.reference = Some(p);
            return JumpVerdict::Accepted;
        };
        let (distance, allowed) = self.allowed(&r, &p);
        if distance <= allowed {
            self.reference = Some(p);
            self.candidate = None;
            return JumpVerdict::Accepted;
        }
        if r.poor && !p.poor {
            self.reference = Some(p);
            self.candidate = None;
            return JumpVerdict::Reanchored { distance };
        }
        let run = match self.candidate {
            Some((c, n))
                if {
                    let (d, a) = self.allowed(&c, &p);
                    d <= a
                } =>
            {
                n + 1
            }
            _ => 1,
        };
        if run > self.reanchor_after {
            self.reference = Some(p);
            self.candidate = None;
            return JumpVerdict::Reanchored { distance };
        }
        self.candidate = Some((p, run));
        JumpVerdict::Jump { distance, allowed }
    }
}
