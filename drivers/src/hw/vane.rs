//! The wind vane: magnets on the vane turn above the LSM303D, and the angle of the field in
//! the plane of two of its axes is the vane's angle.
//!
//! Each axis is calibrated while the vane turns through full circles: offset
//! = (max + min) / 2 and scale = max - min, so the calibrated components lie on a unit-ish
//! circle; the raw angle is `atan2(v, u)` of the calibrated components. The angle offset is the
//! raw angle with the vane pointing at the bow (wind from dead ahead), so that the apparent
//! wind angle is `sign * (raw - angle_offset)`, wrapped to `(-180, 180]`. Readings are smoothed
//! by a circular mean over a window (0.5 s on the Black Python).

use std::collections::VecDeque;

use serde::{Deserialize, Serialize};
use thiserror::Error;

/// Which two magnetometer axes lie in the plane the vane's magnets turn in.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "lowercase")]
pub enum VaneAxes {
    /// X and Y (the chip flat under the vane).
    #[default]
    Xy,
    /// X and Z.
    Xz,
    /// Y and Z.
    Yz,
}

impl VaneAxes {
    /// The two components `(u, v)` of a sample `[x, y, z]`.
    pub fn pick(self, s: [f64; 3]) -> (f64, f64) {
        match self {
            Self::Xy => (s[0], s[1]),
            Self::Xz => (s[0], s[2]),
            Self::Yz => (s[1], s[2]),
        }
    }
}

/// The wind vane's calibration, stored in the boat config.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct VaneCalibration {
    /// The two axes used.
    pub axes: VaneAxes,
    /// Offset of the first component, (max + min) / 2, raw units.
    pub offset_u: f64,
    /// Offset of the second component.
    pub offset_v: f64,
    /// Scale of the first component, max - min (> 0).
    pub scale_u: f64,
    /// Scale of the second component.
    pub scale_v: f64,
    /// The raw angle, deg, with the vane at the bow.
    pub angle_offset: f64,
    /// Whether the raw angle grows as the wind moves to port (then the sign is flipped so the
    /// apparent wind angle is positive over starboard).
    pub reversed: bool,
}

impl Default for VaneCalibration {
    /// An identity calibration: no offset, unit scales.
    fn default() -> Self {
        Self {
            axes: VaneAxes::Xy,
            offset_u: 0.0,
            offset_v: 0.0,
            scale_u: 1.0,
            scale_v: 1.0,
            angle_offset: 0.0,
            reversed: false,
        }
    }
}

/// Wraps an angle to `(-180, 180]`. Not `sailing::wrap_180`: this one rounds a wind from
/// right astern to 180 where that one may give -179.99999999999997, and the vane's calibration
/// is written (and tested) against it.
pub fn wrap180(deg: f64) -> f64 {
    let d = (deg + 180.0).rem_euclid(360.0) - 180.0;
    if d <= -180.0 { d + 360.0 } else { d }
}

impl VaneCalibration {
    /// The raw angle, deg, of a sample after offset and scale: `atan2(v, u)`.
    pub fn raw_angle(&self, sample: [f64; 3]) -> f64 {
        let (u, v) = self.axes.pick(sample);
        let u = (u - self.offset_u) / self.scale_u;
        let v = (v - self.offset_v) / self.scale_v;
        v.atan2(u).to_degrees()
    }

    /// The apparent wind angle, `(-180, 180]`, positive over starboard.
    pub fn apparent_wind_angle(&self, sample: [f64; 3]) -> f64 {
        let a = wrap180(self.raw_angle(sample) - self.angle_offset);
        if self.reversed { wrap180(-a) } else { a }
    }

    /// Checks the numbers are usable (finite, scales positive).
    pub fn validate(&self) -> Result<(), CalibrationError> {
        let all = [
            self.offset_u,
            self.offset_v,
            self.scale_u,
            self.scale_v,
            self.angle_offset,
        ];
        if all.iter().any(|v| !v.is_finite()) {
            return Err(CalibrationError::NotFinite);
        }
        if self.scale_u <= 0.0 || self.scale_v <= 0.0 {
            return Err(CalibrationError::FlatAxis);
        }
        Ok(())
    }
}

/// Why a calibration could not be made.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum CalibrationError {
    /// Too few samples.
    #[error("only {got} samples, at least {need} needed")]
    TooFewSamples {
        /// Samples taken.
        got: usize,
        /// Samples needed.
        need: usize,
    },
    /// An axis did not change while the vane turned.
    #[error("an axis barely changed: the vane did not turn or the magnet is too weak")]
    FlatAxis,
    /// The vane did not go all the way round.
    #[error("the vane covered only {covered} of {sectors} sectors: turn it through full circles")]
    NotFullCircle {
        /// Sectors covered.
        covered: usize,
        /// Sectors in a circle.
        sectors: usize,
    },
    /// A value is NaN or infinite.
    #[error("calibration values are not finite")]
    NotFinite,
}

/// Accumulates samples while the vane is turned by hand, then makes the [`VaneCalibration`].
///
/// Use: [`VaneCalibrator::push`] every sample while turning the vane through a few full
/// circles, then [`VaneCalibrator::finish`] with a sample taken with the vane at the bow.
#[derive(Debug, Clone)]
pub struct VaneCalibrator {
    axes: VaneAxes,
    reversed: bool,
    min: (f64, f64),
    max: (f64, f64),
    samples: Vec<(f64, f64)>,
}

impl VaneCalibrator {
    /// Samples needed at least.
    pub const MIN_SAMPLES: usize = 50;
    /// The circle is checked in this many sectors, each of which must be visited.
    pub const SECTORS: usize = 8;
    /// Samples kept for the coverage check at most.
    pub const MAX_SAMPLES: usize = 100_000;
    /// An axis whose span is below this fraction of the other's is flat.
    pub const MIN_SPAN_RATIO: f64 = 0.05;

    /// A calibrator for the given axes and direction.
    pub fn new(axes: VaneAxes, reversed: bool) -> Self {
        Self {
            axes,
            reversed,
            min: (f64::INFINITY, f64::INFINITY),
            max: (f64::NEG_INFINITY, f64::NEG_INFINITY),
            samples: Vec::new(),
        }
    }

    /// Samples taken.
    pub fn len(&self) -> usize {
        self.samples.len()
    }

    /// Whether no sample was taken.
    pub fn is_empty(&self) -> bool {
        self.samples.is_empty()
    }

    /// Takes one sample `[x, y, z]`; non-finite samples are ignored.
    pub fn push(&mut self, sample: [f64; 3]) {
        let (u, v) = self.axes.pick(sample);
        if !u.is_finite() || !v.is_finite() {
            return;
        }
        self.min = (self.min.0.min(u), self.min.1.min(v));
        self.max = (self.max.0.max(u), self.max.1.max(v));
        if self.samples.len() < Self::MAX_SAMPLES {
            self.samples.push((u, v));
        }
    }

    /// The offsets and scales so far, with no angle offset.
    pub fn partial(&self) -> Result<VaneCalibration, CalibrationError> {
        if self.samples.len() < Self::MIN_SAMPLES {
            return Err(CalibrationError::TooFewSamples {
                got: self.samples.len(),
                need: Self::MIN_SAMPLES,
            });
        }
        let su = self.max.0 - self.min.0;
        let sv = self.max.1 - self.min.1;
        if su <= Self::MIN_SPAN_RATIO * sv || sv <= Self::MIN_SPAN_RATIO * su || su <= 0.0 {
            return Err(CalibrationError::FlatAxis);
        }
        let cal = VaneCalibration {
            axes: self.axes,
            offset_u: (self.max.0 + self.min.0) / 2.0,
            offset_v: (self.max.1 + self.min.1) / 2.0,
            scale_u: su,
            scale_v: sv,
            angle_offset: 0.0,
            reversed: self.reversed,
        };
        let mut seen = [false; Self::SECTORS];
        for &(u, v) in &self.samples {
            let a = ((v - cal.offset_v) / sv).atan2((u - cal.offset_u) / su);
            let k = ((a.to_degrees().rem_euclid(360.0)) / (360.0 / Self::SECTORS as f64)) as usize;
            seen[k.min(Self::SECTORS - 1)] = true;
        }
        let covered = seen.iter().filter(|&&s| s).count();
        if covered < Self::SECTORS {
            return Err(CalibrationError::NotFullCircle {
                covered,
                sectors: Self::SECTORS,
            });
        }
        cal.validate()?;
        Ok(cal)
    }

    /// The calibration, with the angle offset taken from `bow_sample` (the vane at the bow).
    pub fn finish(&self, bow_sample: [f64; 3]) -> Result<VaneCalibration, CalibrationError> {
        let mut cal = self.partial()?;
        cal.angle_offset = cal.raw_angle(bow_sample);
        cal.validate()?;
        Ok(cal)
    }
}

/// A circular mean of angles over a sliding time window.
#[derive(Debug, Clone)]
pub struct CircularMean {
    window: f64,
    samples: VecDeque<(f64, f64, f64)>,
}

impl CircularMean {
    /// A mean over the last `window` s.
    pub fn new(window: f64) -> Self {
        Self {
            window,
            samples: VecDeque::new(),
        }
    }

    /// Adds an angle (deg) measured at `time` (s) and forgets samples older than the window.
    pub fn push(&mut self, time: f64, deg: f64) {
        if !deg.is_finite() {
            return;
        }
        let r = deg.to_radians();
        self.samples.push_back((time, r.sin(), r.cos()));
        while let Some(&(t, _, _)) = self.samples.front() {
            if time - t > self.window {
                self.samples.pop_front();
            } else {
                break;
            }
        }
    }

    /// Forgets everything.
    pub fn clear(&mut self) {
        self.samples.clear();
    }

    /// Samples in the window.
    pub fn len(&self) -> usize {
        self.samples.len()
    }

    /// Whether the window is empty.
    pub fn is_empty(&self) -> bool {
        self.samples.is_empty()
    }

    /// The mean angle, `(-180, 180]`; `None` when empty or the angles cancel out.
    pub fn mean(&self) -> Option<f64> {
        let (s, c) = self
            .samples
            .iter()
            .fold((0.0, 0.0), |(s, c), &(_, si, co)| (s + si, c + co));
        if s.hypot(c) < 1e-9 * self.samples.len().max(1) as f64 {
            return None;
        }
        Some(wrap180(s.atan2(c).to_degrees()))
    }
}
