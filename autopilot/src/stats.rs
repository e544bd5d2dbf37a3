//! Means and 95 % confidence intervals for the Monte Carlo evaluation.

use serde::{Deserialize, Serialize};

/// A sample's mean with the half width of its 95 % confidence interval (Student's t).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Estimate {
    /// The sample mean (written `null` when there is no value, read back as NaN).
    #[serde(deserialize_with = "nan_if_null")]
    pub mean: f64,
    /// Half width of the 95 % confidence interval; infinite with fewer than 2 values (JSON
    /// has no infinity: written `null`, read back as infinite).
    #[serde(deserialize_with = "infinite_if_null")]
    pub ci95: f64,
    /// Number of values.
    pub n: usize,
}

impl Estimate {
    /// The estimate of a sample's mean. Non-finite values are skipped.
    pub fn of(values: &[f64]) -> Self {
        let v: Vec<f64> = values.iter().copied().filter(|x| x.is_finite()).collect();
        let n = v.len();
        if n == 0 {
            return Self {
                mean: f64::NAN,
                ci95: f64::INFINITY,
                n,
            };
        }
        let mean = v.iter().sum::<f64>() / n as f64;
        if n < 2 {
            return Self {
                mean,
                ci95: f64::INFINITY,
                n,
            };
        }
        let var = v.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1) as f64;
        Self {
            mean,
            ci95: t95(n - 1) * (var / n as f64).sqrt(),
            n,
        }
    }

    /// Whether the interval excludes zero (for a paired difference: a significant one).
    pub fn excludes_zero(&self) -> bool {
        self.mean.abs() > self.ci95
    }
}

/// Reads a number that JSON wrote as `null` because it was not finite, as NaN.
fn nan_if_null<'de, D: serde::Deserializer<'de>>(d: D) -> Result<f64, D::Error> {
    Ok(Option::<f64>::deserialize(d)?.unwrap_or(f64::NAN))
}

/// Reads an interval's half width that JSON wrote as `null` (an infinite one).
fn infinite_if_null<'de, D: serde::Deserializer<'de>>(d: D) -> Result<f64, D::Error> {
    Ok(Option::<f64>::deserialize(d)?.unwrap_or(f64::INFINITY))
}

/// The two-sided 95 % quantile of Student's t with `df` degrees of freedom.
pub fn t95(df: usize) -> f64 {
    const TABLE: [f64; 30] = [
        12.706, 4.303, 3.182, 2.776, 2.571, 2.447, 2.365, 2.306, 2.262, 2.228, 2.201, 2.179, 2.160,
        2.145, 2.131, 2.120, 2.110, 2.101, 2.093, 2.086, 2.080, 2.074, 2.069, 2.064, 2.060, 2.056,
        2.052, 2.048, 2.045, 2.042,
    ];
    match df {
        0 => f64::INFINITY,
        1..=30 => TABLE[df - 1],
        31..=60 => 2.042 - (df - 30) as f64 * (2.042 - 2.000) / 30.0,
        61..=120 => 2.000 - (df - 60) as f64 * (2.000 - 1.980) / 60.0,
        _ => 1.960,
    }
}

/// The estimate of the mean paired difference `a[i] - b[i]` (common random numbers: the same
/// seed gave both), over the pairs where both are finite.
pub fn paired_difference(a: &[f64], b: &[f64]) -> Estimate {
    let d: Vec<f64> = a
        .iter()
        .zip(b)
        .filter(|(x, y)| x.is_finite() && y.is_finite())
        .map(|(x, y)| x - y)
        .collect();
    Estimate::of(&d)
}

/// The paired ratio of means `sum a / sum b` (common random numbers: the same seed gave
/// `a[i]` and `b[i]`) as a percentage change, `100 x (ratio - 1)`, over the pairs where both
/// are finite, with its 95 % interval by the ratio estimator's linearisation: the standard
/// error of the ratio is that of the residuals `a[i] - ratio x b[i]` over the mean of `b`.
/// NaN without a pair or when the `b` sum is not positive.
pub fn paired_ratio_pct(a: &[f64], b: &[f64]) -> Estimate {
    let pairs: Vec<(f64, f64)> = a
        .iter()
        .zip(b)
        .filter(|(x, y)| x.is_finite() && y.is_finite())
        .map(|(x, y)| (*x, *y))
        .collect();
    let n = pairs.len();
    let (sa, sb) = pairs
        .iter()
        .fold((0.0, 0.0), |(sa, sb), (x, y)| (sa + x, sb + y));
    if n == 0 || sb <= 0.0 {
        return Estimate {
            mean: f64::NAN,
            ci95: f64::INFINITY,
            n,
        };
    }
    let ratio = sa / sb;
    let residuals: Vec<f64> = pairs.iter().map(|(x, y)| x - ratio * y).collect();
    let spread = Estimate::of(&residuals).ci95;
    Estimate {
        mean: 100.0 * (ratio - 1.0),
        ci95: 100.0 * spread / (sb / n as f64),
        n,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn mean_and_interval() {
        let e = Estimate::of(&[1.0, 2.0, 3.0, 4.0, 5.0]);
        assert_eq!(e.mean, 3.0);
        // sd = 1.5811, se = 0.7071, t(4) = 2.776
        assert!(
            (e.ci95 - 2.776 * std::f64::consts::FRAC_1_SQRT_2).abs() < 1e-6,
            "{e:?}"
        );
        assert!(Estimate::of(&[2.0]).ci95.is_infinite());
        assert!(Estimate::of(&[]).mean.is_nan());
        assert_eq!(Estimate::of(&[1.0, f64::NAN, 3.0]).n, 2);
    }

    #[test]
    fn paired() {
        let d = paired_difference(&[10.0, 11.0, 12.0, 13.0], &[9.0, 10.1, 10.9, 12.0]);
        assert!(d.mean > 0.9 && d.excludes_zero(), "{d:?}");
        assert_eq!(t95(1000), 1.96);
        assert!(t95(45) < t95(30) && t95(45) > t95(61));
    }

    #[test]
    fn paired_ratio_is_the_ratio_of_sums_with_the_residuals_interval() {
        let a = [11.0, 9.0, 12.0, 8.0];
        let b = [10.0, 10.0, 10.0, 10.0];
        let r = paired_ratio_pct(&a, &b);
        assert_eq!(r.n, 4);
        assert!(r.mean.abs() < 1e-12, "{r:?}");
        // Residuals 1, -1, 2, -2 around a ratio of 1: their interval over the mean of b.
        let half = Estimate::of(&[1.0, -1.0, 2.0, -2.0]).ci95;
        assert!((r.ci95 - 100.0 * half / 10.0).abs() < 1e-9, "{r:?}");
        let r = paired_ratio_pct(&[6.0, 6.0, f64::NAN], &[5.0, 5.0, 1.0]);
        assert!(
            (r.mean - 20.0).abs() < 1e-9 && r.ci95 == 0.0 && r.n == 2,
            "{r:?}"
        );
        assert!(paired_ratio_pct(&[1.0], &[0.0]).mean.is_nan());
        assert!(paired_ratio_pct(&[], &[]).ci95.is_infinite());
    }

    #[test]
    fn an_estimate_written_with_nulls_reads_back() {
        let e = Estimate::of(&[2.0]);
        let text = serde_json::to_string(&e).expect("written");
        assert_eq!(text, r#"{"mean":2.0,"ci95":null,"n":1}"#);
        let back: Estimate = serde_json::from_str(&text).expect("read");
        assert_eq!((back.mean, back.ci95.is_infinite()), (2.0, true));
        let none: Estimate =
            serde_json::from_str(r#"{"mean":null,"ci95":null,"n":0}"#).expect("read");
        assert!(none.mean.is_nan());
    }
}
