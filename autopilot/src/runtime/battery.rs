//! The charge left in the boat's pack from its voltage (SYS_STATUS and BATTERY_STATUS's
//! battery_remaining).
//!
//! The Black Python's pack is a 2S LiPo (8.4 V full, 7.0 V empty, as the simulator models it:
//! `drivers::sim`'s boat configuration). The curve is a LiPo cell's resting voltage against its
//! charge (the common hobby table), per cell, interpolated linearly and clamped; under load the
//! voltage sags, so the figure reads low while the winch works and recovers after.

/// Cells in series in the boat's pack.
pub const PACK_CELLS: f64 = 2.0;

/// A LiPo cell's resting voltage (V) at each charge (%), from empty to full.
const CELL_CURVE: [(f64, f64); 12] = [
    (3.50, 0.0),
    (3.69, 10.0),
    (3.73, 20.0),
    (3.77, 30.0),
    (3.80, 40.0),
    (3.84, 50.0),
    (3.87, 60.0),
    (3.95, 70.0),
    (4.02, 80.0),
    (4.11, 90.0),
    (4.18, 98.0),
    (4.20, 100.0),
];

/// The charge left, %, of a pack of [`PACK_CELLS`] at `voltage`; None for a voltage that is
/// not a positive number (no reading).
pub fn remaining_pct(voltage: f64) -> Option<u8> {
    if !(voltage.is_finite() && voltage > 0.0) {
        return None;
    }
    let cell = voltage / PACK_CELLS;
    let (first, last) = (CELL_CURVE[0], CELL_CURVE[CELL_CURVE.len() - 1]);
    if cell <= first.0 {
        return Some(0);
    }
    if cell >= last.0 {
        return Some(100);
    }
    let pct = CELL_CURVE
        .windows(2)
        .find(|w| cell <= w[1].0)
        .map(|w| {
            let ((v0, p0), (v1, p1)) = (w[0], w[1]);
            p0 + (cell - v0) / (v1 - v0) * (p1 - p0)
        })
        .unwrap_or(100.0);
    Some(pct.round().clamp(0.0, 100.0) as u8)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn full_empty_and_between() {
        assert_eq!(remaining_pct(8.4), Some(100));
        assert_eq!(remaining_pct(7.0), Some(0));
        assert_eq!(remaining_pct(6.0), Some(0));
        assert_eq!(remaining_pct(7.68), Some(50));
        assert_eq!(remaining_pct(f64::NAN), None);
        assert_eq!(remaining_pct(0.0), None);
        // Never falls as the voltage rises.
        let mut last = 0;
        for mv in (7000..=8400).step_by(10) {
            let p = remaining_pct(f64::from(mv) / 1000.0).expect("a reading");
            assert!(p >= last, "{mv} mV: {p} < {last}");
            last = p;
        }
    }
}
