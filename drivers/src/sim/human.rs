//! The human on the transmitter while the RC multiplexer gives them the servos: a plain
//! helmsman who holds the heading the boat had at the takeover and trims by eye.

use super::TruthState;
use crate::boat::Commands;
use sailing::signed_difference;

/// Sheet by apparent wind angle (folded), the sail table of sets 2 and 3 (facts, section 1).
const TRIM: [(f64, f64); 9] = [
    (0.0, 0.0),
    (36.0, 0.0),
    (40.0, 0.0519),
    (53.0, 0.0889),
    (85.0, 0.2222),
    (105.0, 0.4444),
    (160.0, 0.7555),
    (178.0, 1.0),
    (180.0, 1.0),
];

/// The sheet a sailor sets for an apparent wind angle (linear between the table's points).
pub fn trim_for(apparent_wind_angle: f64) -> f64 {
    let a = sailing::wrap_180(apparent_wind_angle).abs();
    for w in TRIM.windows(2) {
        let ((a0, s0), (a1, s1)) = (w[0], w[1]);
        if a <= a1 {
            return s0 + (s1 - s0) * (a - a0) / (a1 - a0);
        }
    }
    1.0
}

/// A human helmsman.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HumanHelm {
    /// Heading held, compass degrees.
    pub heading: f64,
}

impl HumanHelm {
    /// Takes over, holding the current heading.
    pub fn take_over(heading: f64) -> Self {
        Self { heading }
    }

    /// The human's stick positions for the boat's state.
    pub fn steer(&self, truth: &TruthState) -> Commands {
        let error = signed_difference(self.heading, truth.heading);
        Commands {
            rudder_deg: (0.8 * error - 0.1 * truth.yaw_rate).clamp(-30.0, 30.0),
            sheet: trim_for(truth.apparent_wind.angle),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn trim_follows_the_table() {
        assert_eq!(trim_for(20.0), 0.0);
        assert!((trim_for(-85.0) - 0.2222).abs() < 1e-12);
        assert!((trim_for(95.0) - 0.3333).abs() < 1e-4);
        assert_eq!(trim_for(180.0), 1.0);
    }
}
