//! The scenario's scripted faults and the RC multiplexer's human takeovers, looked up by time.

use super::scenario::{Fault, FaultKind, Interval};

/// The faults of a scenario.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct FaultSchedule {
    faults: Vec<Fault>,
}

impl FaultSchedule {
    /// A schedule of the given faults.
    pub fn new(faults: &[Fault]) -> Self {
        Self {
            faults: faults.to_vec(),
        }
    }

    /// The first fault of `kind` active at `t`.
    pub fn find(&self, kind: FaultKind, t: f64) -> Option<&Fault> {
        self.faults.iter().find(|f| f.kind == kind && f.active(t))
    }

    /// Whether a fault of `kind` is active at `t`.
    pub fn active(&self, kind: FaultKind, t: f64) -> bool {
        self.find(kind, t).is_some()
    }
}

/// When a human holds the transmitter.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct HumanSchedule {
    intervals: Vec<Interval>,
}

impl HumanSchedule {
    /// A schedule of the given intervals.
    pub fn new(intervals: &[Interval]) -> Self {
        Self {
            intervals: intervals.to_vec(),
        }
    }

    /// Whether a human is in control at `t`.
    pub fn human_at(&self, t: f64) -> bool {
        self.intervals.iter().any(|i| i.contains(t))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lookups_by_kind_and_time() {
        let s = FaultSchedule::new(&[
            Fault {
                kind: FaultKind::ImuLost,
                start: 10.0,
                end: Some(40.0),
                magnitude: None,
            },
            Fault {
                kind: FaultKind::GpsJumps,
                start: 0.0,
                end: None,
                magnitude: Some(5.0),
            },
        ]);
        assert!(s.active(FaultKind::ImuLost, 20.0));
        assert!(!s.active(FaultKind::ImuLost, 40.0));
        assert!(!s.active(FaultKind::GpsLost, 20.0));
        assert_eq!(
            s.find(FaultKind::GpsJumps, 1e6).and_then(|f| f.magnitude),
            Some(5.0)
        );
        let h = HumanSchedule::new(&[Interval {
            start: 5.0,
            end: Some(6.0),
        }]);
        assert!(h.human_at(5.5) && !h.human_at(6.5));
    }
}
