//! Steering from the console in a sailor's units: the rudder in degrees (positive turns the bow
//! to starboard), the sheet in percent out (0 fully in, 100 fully out). The pulses sent are
//! the link's mapping of them ([`link::rc::mapping`]), with the rudder's full deflection at the
//! boat's rudder limit (`HELM_RUD_LIM`, the value the boat reported, else its declared default),
//! as the boat reads the pulses back.

use link::rc::mapping::{rudder_to_us, sheet_to_us};

/// Rudder change per key press, degrees.
pub const RUDDER_STEP_DEG: f64 = 5.0;
/// Sheet change per key press (a tenth of its travel).
pub const SHEET_STEP: f64 = 0.1;

/// What the console steers with.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Steering {
    /// Rudder angle, degrees, within ± the rudder limit.
    pub rudder_deg: f64,
    /// Sheet, 0 fully in .. 1 fully out.
    pub sheet: f64,
}

impl Default for Steering {
    fn default() -> Self {
        Self {
            rudder_deg: 0.0,
            sheet: 0.5,
        }
    }
}

/// `x` moved by `steps` of `step` on the grid of `step` (a value off the grid first snaps to
/// it), kept within `[lo, hi]`.
fn stepped(x: f64, steps: i8, step: f64, lo: f64, hi: f64) -> f64 {
    // The small bias rounds a value half-way (0.15 of 0.1 steps) up however it was stored.
    let on_grid = (x / step + 1e-9).round() + f64::from(steps);
    (on_grid * step).clamp(lo, hi)
}

impl Steering {
    /// Centred rudder, the sheet where the boat had it (`sheet`, half out when unknown).
    pub fn taking_over(sheet: Option<f64>) -> Self {
        Self {
            rudder_deg: 0.0,
            sheet: sheet
                .filter(|s| s.is_finite())
                .map_or(0.5, |s| s.clamp(0.0, 1.0)),
        }
    }

    /// The rudder `steps` steps to starboard (negative: to port), within `±limit` degrees.
    pub fn step_rudder(&mut self, steps: i8, limit: f64) {
        self.rudder_deg = stepped(self.rudder_deg, steps, RUDDER_STEP_DEG, -limit, limit);
    }

    /// The sheet `steps` steps out (negative: in).
    pub fn step_sheet(&mut self, steps: i8) {
        self.sheet = stepped(self.sheet, steps, SHEET_STEP, 0.0, 1.0);
    }

    /// The rudder and sheet pulses, us, for a boat whose rudder limit is `limit` degrees.
    pub fn pulses(&self, limit: f64) -> (u16, u16) {
        (
            rudder_to_us(self.rudder_deg, limit),
            sheet_to_us(self.sheet),
        )
    }

    /// The sheet in percent out.
    pub fn sheet_pct(&self) -> f64 {
        self.sheet * 100.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn steps_are_degrees_and_tenths_and_clamp() {
        let mut s = Steering::taking_over(Some(0.15));
        s.step_rudder(1, 40.0);
        assert_eq!(s.rudder_deg, 5.0);
        for _ in 0..20 {
            s.step_rudder(1, 30.0);
        }
        assert_eq!(s.rudder_deg, 30.0);
        assert_eq!(s.pulses(30.0).0, 2000);
        s.step_rudder(-1, 30.0);
        assert_eq!(s.pulses(30.0).0, 1917);
        // 0.15 snaps to the grid first: one step out is 30 %.
        s.step_sheet(1);
        assert!((s.sheet_pct() - 30.0).abs() < 1e-9);
        for _ in 0..20 {
            s.step_sheet(-1);
        }
        assert_eq!((s.sheet, s.pulses(40.0).1), (0.0, 1000));
        assert_eq!(Steering::taking_over(Some(f64::NAN)).sheet, 0.5);
    }
}
