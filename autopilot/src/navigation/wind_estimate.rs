//! The wind used for planning: where it comes from, averaged over tens of seconds.
//!
//! Each sample gives a direction:
//! - when the apparent wind speed and the velocity over ground are both known, the true wind
//!   (the apparent wind vector plus the boat's velocity, [`ApparentWind::to_true`]);
//! - otherwise heading + apparent wind angle, the reference implementation's estimate. It is
//!   the *apparent* wind direction, drawn forward of the true wind by the boat's own speed
//!   (by about 10 to 15 degrees close hauled on a 1 m yacht), which errs on the safe side for
//!   tacking decisions.
//!
//! The estimate is the circular mean of the sample directions over a sliding window (40 s by
//! default, as the reference), and the mean true wind speed over the samples that had one.

use std::collections::VecDeque;

use sailing::{ApparentWind, Velocity, wrap_180};

/// One reading of the wind instruments with the boat's motion.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WindSample {
    /// Time of the reading, seconds (any monotonic origin).
    pub time_s: f64,
    /// Apparent wind angle from the bow, degrees, positive over starboard.
    pub apparent_angle_deg: f64,
    /// Apparent wind speed, m/s, when the boat has an anemometer.
    pub apparent_speed: Option<f64>,
    /// Compass heading of the bow, degrees.
    pub heading_deg: f64,
    /// Velocity over ground (GPS), when known.
    pub velocity: Option<Velocity>,
}

/// The planning wind.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WindEstimate {
    /// Direction the wind comes from, degrees `[0, 360)`.
    pub direction: f64,
    /// Mean true wind speed, m/s, when the samples in the window carried one.
    pub speed: Option<f64>,
    /// Mean resultant length of the directions in the window, `[0, 1]`: near 1 for a steady
    /// wind, near 0 when the directions are spread (a dying wind, a spinning vane).
    pub concentration: f64,
    /// Number of samples in the window.
    pub samples: usize,
}

/// Settings of the [`WindEstimator`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WindEstimatorConfig {
    /// Length of the averaging window, seconds (40 in the reference).
    pub window_s: f64,
    /// The estimate is withheld until the samples span at least this long, seconds, so that a
    /// single gust or a vane still settling does not steer the first decisions.
    pub warmup_s: f64,
}

impl Default for WindEstimatorConfig {
    fn default() -> Self {
        Self {
            window_s: 40.0,
            warmup_s: 5.0,
        }
    }
}

#[derive(Debug, Clone, Copy)]
struct Entry {
    time_s: f64,
    sin: f64,
    cos: f64,
    speed: Option<f64>,
}

impl Entry {
    fn new(time_s: f64, direction: f64, speed: Option<f64>) -> Self {
        let (sin, cos) = direction.to_radians().sin_cos();
        Self {
            time_s,
            sin,
            cos,
            speed,
        }
    }
}

/// Running sums over the window, so that each reading costs O(1) and not O(window).
#[derive(Debug, Clone, Copy, Default)]
struct Sums {
    sin: f64,
    cos: f64,
    speed: f64,
    speeds: usize,
}

impl Sums {
    fn add(&mut self, e: &Entry) {
        self.sin += e.sin;
        self.cos += e.cos;
        if let Some(v) = e.speed {
            self.speed += v;
            self.speeds += 1;
        }
    }

    fn remove(&mut self, e: &Entry) {
        self.sin -= e.sin;
        self.cos -= e.cos;
        if let Some(v) = e.speed {
            self.speed -= v;
            self.speeds -= 1;
        }
    }
}

/// The running sums are recomputed from the window this often, so rounding never accumulates.
const RESUM_EVERY: u32 = 1024;

/// Sliding-window estimator of the planning wind. Feed it every reading with
/// [`WindEstimator::update`].
#[derive(Debug, Clone)]
pub struct WindEstimator {
    config: WindEstimatorConfig,
    entries: VecDeque<Entry>,
    sums: Sums,
    since_resum: u32,
    /// Time of the first sample since the last reset (for the warm-up).
    since_s: Option<f64>,
}

impl WindEstimator {
    /// An empty estimator.
    pub fn new(config: WindEstimatorConfig) -> Self {
        Self {
            config,
            entries: VecDeque::new(),
            sums: Sums::default(),
            since_resum: 0,
            since_s: None,
        }
    }

    /// Forgets every sample.
    pub fn reset(&mut self) {
        self.entries.clear();
        self.sums = Sums::default();
        self.since_resum = 0;
        self.since_s = None;
    }

    /// Adds a reading and returns the estimate.
    ///
    /// Readings with a non-finite time, angle or heading are ignored. A reading older than
    /// the newest one (the clock went back) resets the estimator first.
    pub fn update(&mut self, s: WindSample) -> Option<WindEstimate> {
        if !(s.time_s.is_finite() && s.apparent_angle_deg.is_finite() && s.heading_deg.is_finite())
        {
            return self.estimate();
        }
        if let Some(last) = self.entries.back()
            && s.time_s < last.time_s
        {
            self.reset();
        }
        let true_wind = match (s.apparent_speed, s.velocity) {
            (Some(speed), Some(v))
                if speed.is_finite()
                    && speed >= 0.0
                    && v.east.is_finite()
                    && v.north.is_finite() =>
            {
                let aw = ApparentWind {
                    angle: wrap_180(s.apparent_angle_deg),
                    speed,
                };
                Some(aw.to_true(s.heading_deg, v))
            }
            _ => None,
        };
        let entry = match true_wind {
            Some(tw) => Entry::new(s.time_s, tw.direction, Some(tw.speed)),
            None => Entry::new(
                s.time_s,
                sailing::wrap_360(s.heading_deg + s.apparent_angle_deg),
                None,
            ),
        };
        self.since_s.get_or_insert(s.time_s);
        self.sums.add(&entry);
        self.entries.push_back(entry);
        let oldest_kept = s.time_s - self.config.window_s;
        while let Some(e) = self.entries.front().copied() {
            if e.time_s >= oldest_kept {
                break;
            }
            self.sums.remove(&e);
            self.entries.pop_front();
        }
        self.since_resum += 1;
        if self.since_resum >= RESUM_EVERY {
            self.since_resum = 0;
            let mut sums = Sums::default();
            for e in &self.entries {
                sums.add(e);
            }
            self.sums = sums;
        }
        self.estimate()
    }

    /// The current estimate, or `None` before the warm-up is over, when the window is empty
    /// or when the directions cancel out.
    pub fn estimate(&self) -> Option<WindEstimate> {
        let newest = self.entries.back()?;
        let since = self.since_s?;
        if newest.time_s - since < self.config.warmup_s {
            return None;
        }
        let n = self.entries.len() as f64;
        let Sums {
            sin,
            cos,
            speed,
            speeds,
        } = self.sums;
        if sin.abs() < 1e-9 * n && cos.abs() < 1e-9 * n {
            return None;
        }
        let direction = sailing::wrap_360(sin.atan2(cos).to_degrees());
        let speed = (speeds > 0).then(|| speed / speeds as f64);
        Some(WindEstimate {
            direction,
            speed,
            concentration: (sin.hypot(cos) / n).min(1.0),
            samples: self.entries.len(),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use sailing::{TrueWind, signed_difference};

    fn sample(t: f64, tw: TrueWind, heading: f64, boat: Velocity, with_speed: bool) -> WindSample {
        let aw = tw.to_apparent(heading, boat);
        WindSample {
            time_s: t,
            apparent_angle_deg: aw.angle,
            apparent_speed: with_speed.then_some(aw.speed),
            heading_deg: heading,
            velocity: with_speed.then_some(boat),
        }
    }

    #[test]
    fn true_wind_from_apparent_and_velocity() {
        let tw = TrueWind {
            direction: 20.0,
            speed: 3.0,
        };
        let mut est = WindEstimator::new(WindEstimatorConfig::default());
        let mut out = None;
        for i in 0..100 {
            let heading = if i % 40 < 20 { 70.0 } else { 330.0 };
            out = est.update(sample(
                i as f64 * 0.1,
                tw,
                heading,
                Velocity::from_course(heading, 0.8),
                true,
            ));
        }
        let out = out.expect("estimate after warm-up");
        assert!(
            signed_difference(out.direction, 20.0).abs() < 1e-6,
            "{out:?}"
        );
        assert!((out.speed.expect("speed") - 3.0).abs() < 1e-6);
        assert!(out.concentration > 0.999);
    }

    #[test]
    fn without_speed_it_uses_heading_plus_apparent_angle() {
        // Moving boat, no anemometer: the estimate is the apparent wind direction, drawn
        // towards the bow; still a clean circular mean across north.
        let mut est = WindEstimator::new(WindEstimatorConfig::default());
        let mut out = None;
        for i in 0..100 {
            out = est.update(WindSample {
                time_s: i as f64 * 0.1,
                apparent_angle_deg: if i % 2 == 0 { -45.0 } else { -25.0 },
                apparent_speed: None,
                heading_deg: 35.0,
                velocity: Some(Velocity::from_course(35.0, 0.7)),
            });
        }
        let out = out.expect("estimate");
        assert!(
            signed_difference(out.direction, 0.0).abs() < 1e-6,
            "{out:?}"
        );
        assert_eq!(out.speed, None);
    }

    #[test]
    fn warm_up_then_window_forgets_old_wind() {
        let cfg = WindEstimatorConfig {
            window_s: 40.0,
            warmup_s: 5.0,
        };
        let mut est = WindEstimator::new(cfg);
        let north = TrueWind {
            direction: 0.0,
            speed: 2.0,
        };
        let still = Velocity::default();
        assert_eq!(est.update(sample(0.0, north, 90.0, still, true)), None);
        assert_eq!(est.update(sample(4.9, north, 90.0, still, true)), None);
        assert!(est.update(sample(5.0, north, 90.0, still, true)).is_some());
        let mut t = 5.0;
        while t < 40.0 {
            t += 0.1;
            est.update(sample(t, north, 90.0, still, true));
        }
        // The wind veers to 090 for good: after a full window the estimate follows it.
        let east = TrueWind {
            direction: 90.0,
            speed: 2.0,
        };
        let start = t;
        let mut halfway = None;
        while t < start + 41.0 {
            t += 0.1;
            let e = est
                .update(sample(t, east, 90.0, still, true))
                .expect("estimate");
            if halfway.is_none() && t >= start + 20.0 {
                halfway = Some(e.direction);
            }
        }
        let halfway = halfway.expect("sampled halfway");
        assert!(halfway > 10.0 && halfway < 80.0, "smoothed: {halfway}");
        let end = est.estimate().expect("estimate");
        assert!(
            signed_difference(end.direction, 90.0).abs() < 1e-6,
            "{end:?}"
        );
    }

    #[test]
    fn clock_going_back_resets_and_nan_is_ignored() {
        let mut est = WindEstimator::new(WindEstimatorConfig {
            window_s: 40.0,
            warmup_s: 0.0,
        });
        let w = TrueWind {
            direction: 180.0,
            speed: 2.0,
        };
        est.update(sample(100.0, w, 0.0, Velocity::default(), true));
        let mut bad = sample(101.0, w, 0.0, Velocity::default(), true);
        bad.apparent_angle_deg = f64::NAN;
        assert_eq!(est.update(bad).expect("kept").samples, 1);
        let w2 = TrueWind {
            direction: 270.0,
            speed: 2.0,
        };
        let e = est
            .update(sample(10.0, w2, 0.0, Velocity::default(), true))
            .expect("estimate");
        assert_eq!(e.samples, 1);
        assert!(signed_difference(e.direction, 270.0).abs() < 1e-6);
    }

    #[test]
    fn opposite_directions_give_no_estimate() {
        let mut est = WindEstimator::new(WindEstimatorConfig {
            window_s: 40.0,
            warmup_s: 0.0,
        });
        est.update(WindSample {
            time_s: 0.0,
            apparent_angle_deg: 0.0,
            apparent_speed: None,
            heading_deg: 0.0,
            velocity: None,
        });
        let e = est.update(WindSample {
            time_s: 1.0,
            apparent_angle_deg: 180.0,
            apparent_speed: None,
            heading_deg: 0.0,
            velocity: None,
        });
        assert_eq!(e, None);
    }
}
