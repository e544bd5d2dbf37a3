//! Lift and drag coefficients of the sail and of the underwater foils (keel fin, rudder).

/// Sail lift coefficient every 10 deg of angle of attack from 0 to 90 (ArduPilot's table).
const SAIL_LIFT: [f64; 10] = [0.0, 0.5, 1.0, 1.1, 0.95, 0.75, 0.6, 0.4, 0.2, 0.0];
/// Sail drag coefficient every 10 deg of angle of attack from 0 to 90 (ArduPilot's table).
const SAIL_DRAG: [f64; 10] = [0.1, 0.1, 0.2, 0.4, 0.8, 1.2, 1.5, 1.7, 1.9, 1.95];

fn table(values: &[f64; 10], aoa_deg: f64) -> f64 {
    let x = (aoa_deg / 10.0).clamp(0.0, 9.0);
    // x is in [0, 9], so the index is in 0..=8 once clamped.
    let i = (x as usize).min(8);
    let f = x - i as f64;
    values[i] + f * (values[i + 1] - values[i])
}

/// Lift and drag coefficients of the sail at an angle of attack in `[0, 180]` deg.
///
/// 0..90 comes from the table; beyond 90 the wind strikes the sail from behind its leech and
/// it acts as a flat plate: same drag as at `180 - aoa`, lift reversed.
pub fn sail_coefficients(aoa_deg: f64) -> (f64, f64) {
    let a = aoa_deg.abs().min(180.0);
    if a <= 90.0 {
        (table(&SAIL_LIFT, a), table(&SAIL_DRAG, a))
    } else {
        let m = 180.0 - a;
        (-table(&SAIL_LIFT, m), table(&SAIL_DRAG, m))
    }
}

/// An underwater foil (keel fin or rudder) with a linear lift range, then stall.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Foil {
    /// Planform area, m2.
    pub area: f64,
    /// Lift slope in the attached range, per radian.
    pub lift_slope: f64,
    /// Angle of attack where the flow separates, rad.
    pub stall: f64,
    /// Width of the collapse from attached flow to flat-plate flow past the stall, rad.
    pub stall_width: f64,
    /// Profile drag coefficient at zero lift.
    pub profile_drag: f64,
    /// Induced drag factor: CD_induced = k * CL^2.
    pub induced_drag: f64,
}

impl Foil {
    /// Lift and drag coefficients at a signed angle of attack in radians, `[-pi, pi]`.
    ///
    /// Lift is odd in the angle; beyond `pi/2` the foil is flown backwards and behaves as a flat
    /// plate (lift `0.9 sin 2a`, drag `1.2 sin^2 a`), which is also what a stalled foil tends to.
    pub fn coefficients(&self, aoa_rad: f64) -> (f64, f64) {
        let a = aoa_rad.abs();
        let sign = aoa_rad.signum();
        if a <= self.stall {
            let lift = self.lift_slope * a;
            return (
                sign * lift,
                self.profile_drag + self.induced_drag * lift * lift,
            );
        }
        let (s, c) = a.sin_cos();
        let plate_lift = 0.9 * 2.0 * s * c;
        let plate_drag = self.profile_drag + 1.2 * s * s;
        if a >= std::f64::consts::FRAC_PI_2 {
            return (sign * plate_lift, plate_drag);
        }
        let (lift, drag) = {
            // Collapse: blend from the stall point's attached values to the flat plate.
            let t = ((a - self.stall) / self.stall_width).min(1.0);
            let l0 = self.lift_slope * self.stall;
            let d0 = self.profile_drag + self.induced_drag * l0 * l0;
            (l0 + t * (plate_lift - l0), d0 + t * (plate_drag - d0))
        };
        (sign * lift, drag)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sail_table_interpolates() {
        assert_eq!(sail_coefficients(0.0), (0.0, 0.1));
        let (l, d) = sail_coefficients(25.0);
        assert!((l - 1.05).abs() < 1e-12 && (d - 0.3).abs() < 1e-12);
        assert_eq!(sail_coefficients(90.0), (0.0, 1.95));
        let (l, d) = sail_coefficients(150.0);
        assert!((l + 1.1).abs() < 1e-12 && (d - 0.4).abs() < 1e-12);
    }

    fn keel() -> Foil {
        Foil {
            area: 0.03,
            lift_slope: 4.5,
            stall: 12f64.to_radians(),
            stall_width: 4f64.to_radians(),
            profile_drag: 0.012,
            induced_drag: 0.06,
        }
    }

    #[test]
    fn lift_grows_then_collapses_past_stall() {
        let f = keel();
        let at = |deg: f64| f.coefficients(deg.to_radians());
        assert!(at(5.0).0 < at(10.0).0 && at(10.0).0 < at(12.0).0);
        assert!(
            at(20.0).0 < 0.7 * at(12.0).0,
            "{:?} {:?}",
            at(20.0),
            at(12.0)
        );
        assert!(at(20.0).1 > at(12.0).1);
        assert_eq!(at(-8.0).0, -at(8.0).0);
        assert_eq!(at(-8.0).1, at(8.0).1);
        // Flown backwards (flow from astern, 10 deg off): a weak flat plate, lift reversed.
        assert!(at(170.0).0 < 0.0 && at(170.0).0 > -0.4);
    }
}
