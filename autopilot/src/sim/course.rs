//! What a sailor counts of a sail: the time to sail the whole mission (a lap of its task list)
//! and the distance made good upwind per minute of beating.

use super::ledger::LedgerSample;
use serde::{Deserialize, Serialize};

/// The course figures of one sail (`course` in `windward.sim/2`).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct CourseFigures {
    /// The time of every complete lap of the mission's task list, s: from the start to the
    /// first restart of the list, then between restarts.
    pub laps_s: Vec<f64>,
    /// The time to sail the whole mission, s: the mean of `laps_s`, or, when no lap was
    /// completed, the sail's duration (a lower bound, so that a boat that never gets round is
    /// not flattered).
    pub mission_time_s: f64,
    /// Whether `mission_time_s` is that lower bound.
    pub mission_time_censored: bool,
    /// Seconds spent beating (the navigation sailing to a mark upwind, laylines shown),
    /// tacks included.
    pub beating_s: f64,
    /// Distance made good towards the true wind while beating, m (tacks and jibes included:
    /// a jibe on a beat loses what it loses).
    pub upwind_made_good_m: f64,
    /// `upwind_made_good_m` per minute of beating; null without any beating.
    pub upwind_made_good_per_min: Option<f64>,
}

impl CourseFigures {
    /// Whether nothing was measured (the default).
    pub fn is_empty(&self) -> bool {
        *self == Self::default()
    }
}

/// Collects the course figures step by step.
#[derive(Debug, Clone, Default)]
pub struct CourseLog {
    last_lap: f64,
    laps: Vec<f64>,
    beating_s: f64,
    upwind_m: f64,
}

impl CourseLog {
    /// The mission's list restarted at `time`: a lap is done.
    pub fn lap(&mut self, time: f64) {
        self.laps.push(time - self.last_lap);
        self.last_lap = time;
    }

    /// The boat moved from `from` to `to`; `beating` says whether it was sailing to a mark
    /// upwind. Progress is measured against the true wind at `from`.
    pub fn advance(&mut self, from: &LedgerSample, to: &LedgerSample, beating: bool) {
        if !beating {
            return;
        }
        let (sin, cos) = from.wind_direction.to_radians().sin_cos();
        self.upwind_m += (to.x - from.x) * sin + (to.y - from.y) * cos;
        self.beating_s += to.time - from.time;
    }

    /// The figures of a sail of `duration` s.
    pub fn figures(&self, duration: f64) -> CourseFigures {
        let censored = self.laps.is_empty();
        CourseFigures {
            mission_time_s: if censored {
                duration
            } else {
                self.laps.iter().sum::<f64>() / self.laps.len() as f64
            },
            mission_time_censored: censored,
            laps_s: self.laps.clone(),
            beating_s: self.beating_s,
            upwind_made_good_m: self.upwind_m,
            upwind_made_good_per_min: (self.beating_s > 0.0)
                .then(|| self.upwind_m / (self.beating_s / 60.0)),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn at(time: f64, x: f64, y: f64) -> LedgerSample {
        LedgerSample {
            time,
            x,
            y,
            wind_direction: 0.0,
            wind_speed: 2.0,
        }
    }

    #[test]
    fn laps_and_upwind_progress_while_beating_only() {
        let mut c = CourseLog::default();
        // 60 s beating, 30 m north (upwind) and 40 m east: 30 m made good.
        c.advance(&at(0.0, 0.0, 0.0), &at(60.0, 40.0, 30.0), true);
        // Running back: not counted.
        c.advance(&at(60.0, 40.0, 30.0), &at(90.0, 40.0, 0.0), false);
        c.lap(90.0);
        c.lap(200.0);
        let f = c.figures(300.0);
        assert_eq!(f.laps_s, [90.0, 110.0]);
        assert_eq!(f.mission_time_s, 100.0);
        assert!(!f.mission_time_censored);
        assert_eq!(f.beating_s, 60.0);
        assert!((f.upwind_made_good_m - 30.0).abs() < 1e-12);
        assert_eq!(f.upwind_made_good_per_min, Some(30.0));
    }

    #[test]
    fn no_lap_is_the_duration_as_a_lower_bound() {
        let f = CourseLog::default().figures(1800.0);
        assert_eq!(f.mission_time_s, 1800.0);
        assert!(f.mission_time_censored);
        assert_eq!(f.upwind_made_good_per_min, None);
    }
}
