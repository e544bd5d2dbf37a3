//! TackIncreaseAngleToWind: bear away to build speed, then tack.

use super::{Demand, ManoeuvreState, Steer, TackProcedure, tack_rudder};
use sailing::Tack;

/// First hold a wide apparent wind angle on the old tack (80 deg for 4 s by default) with the
/// heading controller, to gain momentum; then full rudder through the wind as BasicTack.
#[derive(Debug, Clone, Copy)]
pub struct TackIncreaseAngleToWind {
    angle_deg: f64,
    duration_s: f64,
}

impl TackIncreaseAngleToWind {
    /// The name in configuration files.
    pub const NAME: &'static str = "TackIncreaseAngleToWind";

    /// Bear away to `angle_deg` of apparent wind for `duration_s` before tacking.
    pub fn new(angle_deg: f64, duration_s: f64) -> Self {
        Self {
            angle_deg,
            duration_s,
        }
    }
}

impl TackProcedure for TackIncreaseAngleToWind {
    fn name(&self) -> &'static str {
        Self::NAME
    }

    fn begin(&mut self, _to: Tack) {}

    fn step(&mut self, state: &ManoeuvreState) -> Demand {
        let steer = if state.elapsed < self.duration_s {
            // Still on the old tack: its wind angles have the opposite sign of the new one's.
            Steer::WindAngle(state.to.opposite().sign() * self.angle_deg)
        } else {
            Steer::Rudder(tack_rudder(state.to))
        };
        Demand {
            steer,
            sheet_offset: 0.0,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bears_away_then_tacks() {
        let mut p = TackIncreaseAngleToWind::new(80.0, 4.0);
        p.begin(Tack::Starboard);
        let mut s = ManoeuvreState {
            heading: 50.0,
            apparent_wind_angle: -50.0,
            speed: 0.7,
            elapsed: 0.0,
            to: Tack::Starboard,
            wave: crate::helm::procedure::WaveReading::UNKNOWN,
        };
        assert_eq!(p.step(&s).steer, Steer::WindAngle(-80.0));
        s.elapsed = 3.9;
        assert_eq!(p.step(&s).steer, Steer::WindAngle(-80.0));
        s.elapsed = 4.0;
        assert_eq!(p.step(&s).steer, Steer::Rudder(-1.0));
    }
}
