//! The heading controller: a PID on the signed heading error.

use contract::params::{HELM_I_LIM, HELM_KD, HELM_KI, HELM_KP};
use sailing::signed_difference;
use serde::{Deserialize, Serialize};

/// Gains and limits of the heading PID.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct PidGains {
    /// Proportional gain, degrees of rudder per degree of heading error.
    pub kp: f64,
    /// Integral gain, degrees of rudder per degree-second of error.
    pub ki: f64,
    /// Derivative gain, degrees of rudder per degree/second of turn.
    pub kd: f64,
    /// Bound on the integral term's contribution, degrees of rudder.
    pub integral_limit_deg: f64,
}

impl Default for PidGains {
    /// The reference implementation's gains (Kp 0.5, Ki 0, Kd 0.1, integral clamp 40 deg): the
    /// declared defaults of `HELM_KP`, `HELM_KI`, `HELM_KD` and `HELM_I_LIM`.
    fn default() -> Self {
        Self {
            kp: HELM_KP.default,
            ki: HELM_KI.default,
            kd: HELM_KD.default,
            integral_limit_deg: HELM_I_LIM.default,
        }
    }
}

/// A heading PID whose output is a rudder angle (positive turns the bow to starboard).
///
/// The error is the signed shortest turn from the heading to the goal, so crossing north never
/// produces a jump. The derivative acts on the measured heading (wrapped difference of two
/// headings), so neither the 359 -> 0 wrap nor a change of goal kicks the rudder. The time step
/// comes from the times passed in; the first step after a reset has no derivative term.
#[derive(Debug, Clone, PartialEq)]
pub struct HeadingPid {
    gains: PidGains,
    output_limit_deg: f64,
    integral: f64,
    last: Option<(f64, f64)>,
}

impl HeadingPid {
    /// A controller with these gains whose output is clamped to `±output_limit_deg`.
    pub fn new(gains: PidGains, output_limit_deg: f64) -> Self {
        Self {
            gains,
            output_limit_deg: output_limit_deg.abs(),
            integral: 0.0,
            last: None,
        }
    }

    /// The gains in use.
    pub fn gains(&self) -> PidGains {
        self.gains
    }

    /// Forgets the integral and the previous sample.
    pub fn reset(&mut self) {
        self.integral = 0.0;
        self.last = None;
    }

    /// One control step at `time_s`: the rudder angle that turns `heading` towards `goal`.
    pub fn update(&mut self, time_s: f64, goal_deg: f64, heading_deg: f64) -> f64 {
        let error = signed_difference(goal_deg, heading_deg);
        let mut derivative = 0.0;
        if let Some((t0, h0)) = self.last {
            let dt = time_s - t0;
            if dt > 0.0 && dt.is_finite() {
                let rate = signed_difference(heading_deg, h0) / dt;
                derivative = -rate;
                if self.gains.ki != 0.0 {
                    self.integral += error * dt;
                    let bound = self.gains.integral_limit_deg.abs() / self.gains.ki.abs();
                    self.integral = self.integral.clamp(-bound, bound);
                }
            }
        }
        self.last = Some((time_s, heading_deg));
        let out =
            self.gains.kp * error + self.gains.ki * self.integral + self.gains.kd * derivative;
        if out.is_finite() {
            out.clamp(-self.output_limit_deg, self.output_limit_deg)
        } else {
            0.0
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn pid() -> HeadingPid {
        HeadingPid::new(PidGains::default(), 40.0)
    }

    #[test]
    fn proportional_and_clamped() {
        let mut p = pid();
        assert_eq!(p.update(0.0, 20.0, 0.0), 10.0);
        let mut p = pid();
        assert_eq!(p.update(0.0, 170.0, 0.0), 40.0);
        let mut p = pid();
        assert_eq!(p.update(0.0, 190.0, 0.0), -40.0);
    }

    #[test]
    fn error_wraps_through_north() {
        let mut p = pid();
        // Goal 5, heading 355: turn 10 deg to starboard.
        assert_eq!(p.update(0.0, 5.0, 355.0), 5.0);
    }

    #[test]
    fn no_derivative_kick_across_the_wrap() {
        let mut p = pid();
        p.update(0.0, 0.0, 359.0);
        // The heading moved 2 deg to starboard in 0.1 s: rate 20 deg/s, not -3580.
        let out = p.update(0.1, 0.0, 1.0);
        let expected = -0.5 + 0.1 * -20.0;
        assert!((out - expected).abs() < 1e-9, "{out}");
    }

    #[test]
    fn derivative_uses_the_time_step_given() {
        let mut a = pid();
        a.update(0.0, 0.0, 0.0);
        let fast = a.update(0.1, 0.0, 1.0);
        let mut b = pid();
        b.update(0.0, 0.0, 0.0);
        let slow = b.update(1.0, 0.0, 1.0);
        assert!((fast - (-0.5 - 1.0)).abs() < 1e-9, "{fast}");
        assert!((slow - (-0.5 - 0.1)).abs() < 1e-9, "{slow}");
    }

    #[test]
    fn goal_change_does_not_kick() {
        let mut p = pid();
        p.update(0.0, 0.0, 0.0);
        let out = p.update(0.1, 30.0, 0.0);
        assert_eq!(out, 15.0);
    }

    #[test]
    fn integral_is_clamped() {
        let gains = PidGains {
            kp: 0.0,
            ki: 1.0,
            kd: 0.0,
            integral_limit_deg: 10.0,
        };
        let mut p = HeadingPid::new(gains, 40.0);
        let mut out = 0.0;
        for i in 0..100 {
            out = p.update(i as f64, 90.0, 0.0);
        }
        assert_eq!(out, 10.0);
        p.reset();
        assert_eq!(p.update(0.0, 90.0, 0.0), 0.0);
    }
}
