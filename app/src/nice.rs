//! Round numbers for axes and scale bars: 1, 2 or 5 times a power of ten.

/// The round numbers around `v` (> 0), from the power of ten at or below it up to ten times.
fn steps(v: f64) -> [f64; 4] {
    let p = 10f64.powf(v.log10().floor());
    [1.0, 2.0, 5.0, 10.0].map(|m| m * p)
}

/// The least round number at least `v`: an axis's end (1 for nothing to show).
pub fn round_up(v: f64) -> f64 {
    if !(v.is_finite() && v > 0.0) {
        return 1.0;
    }
    steps(v).into_iter().find(|&b| b >= v).unwrap_or(v)
}

/// The largest round number not over `v`: a scale bar's length (1 for nothing to show).
pub fn round_down(v: f64) -> f64 {
    if !(v.is_finite() && v > 0.0) {
        return 1.0;
    }
    steps(v).into_iter().rev().find(|&b| b <= v).unwrap_or(v)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_are_rounded_to_one_two_or_five() {
        assert_eq!(round_up(42.5), 50.0);
        assert_eq!(round_up(3.1), 5.0);
        assert_eq!(round_up(1.0), 1.0);
        assert_eq!(round_up(0.0), 1.0);
        assert_eq!(round_up(f64::NAN), 1.0);
        assert_eq!(round_up(101.0), 200.0);
        assert_eq!(round_down(37.0), 20.0);
        assert_eq!(round_down(7.0), 5.0);
        assert_eq!(round_down(0.13), 0.1);
        assert_eq!(round_down(1000.0), 1000.0);
        assert_eq!(round_down(-3.0), 1.0);
    }
}
