//! The true wind over the course: a mean that follows the scenario's keyframes, gusts and
//! random veers as Ornstein-Uhlenbeck processes, oscillating shifts and a persistent drift.
//!
//! The wind is uniform over the (small) course; it changes in time only.

use super::noise::{OrnsteinUhlenbeck, Stream, stream_rng};
use super::scenario::{Keyframe, WeatherConfig, WindConfig};
use rand_chacha::ChaCha8Rng;
use sailing::{TrueWind, signed_difference, wrap_360};

/// A value that follows a piecewise-linear curve through `(time, value)` points, held constant
/// before the first and after the last.
#[derive(Debug, Clone, PartialEq)]
pub struct Schedule {
    points: Vec<(f64, f64)>,
    cursor: usize,
}

impl Schedule {
    /// A schedule starting at `start` (t = 0) and passing through the given later points.
    ///
    /// Points at or before an earlier one are ignored (scenarios are validated beforehand).
    pub fn new(start: f64, later: impl IntoIterator<Item = (f64, f64)>) -> Self {
        let mut points = vec![(0.0, start)];
        for (t, v) in later {
            let last_t = points.last().map_or(0.0, |p| p.0);
            if t > last_t {
                points.push((t, v));
            } else if t == 0.0 {
                points[0].1 = v;
            }
        }
        Self { points, cursor: 0 }
    }

    /// The value at `t`. Fastest when called with non-decreasing times.
    pub fn at(&mut self, t: f64) -> f64 {
        let n = self.points.len();
        if self.cursor >= n || self.points[self.cursor].0 > t {
            self.cursor = 0;
        }
        while self.cursor + 1 < n && self.points[self.cursor + 1].0 <= t {
            self.cursor += 1;
        }
        let (t0, v0) = self.points[self.cursor];
        match self.points.get(self.cursor + 1) {
            Some(&(t1, v1)) if t > t0 => v0 + (v1 - v0) * (t - t0) / (t1 - t0),
            _ => v0,
        }
    }
}

/// A schedule of one optional keyframe field.
fn schedule(start: f64, keys: &[Keyframe], field: impl Fn(&Keyframe) -> Option<f64>) -> Schedule {
    Schedule::new(
        start,
        keys.iter().filter_map(|k| field(k).map(|v| (k.time, v))),
    )
}

/// A direction schedule that turns the short way between keyframes (unwrapped values).
fn direction_schedule(start: f64, keys: &[Keyframe]) -> Schedule {
    let mut last = start;
    let points: Vec<(f64, f64)> = keys
        .iter()
        .filter_map(|k| {
            k.wind_direction.map(|d| {
                last += signed_difference(d, last);
                (k.time, last)
            })
        })
        .collect();
    Schedule::new(start, points)
}

/// How often the random processes are updated, s.
pub const WEATHER_STEP: f64 = 0.1;

/// The state of the wind.
#[derive(Debug, Clone)]
pub struct Weather {
    config: WindConfig,
    speed: Schedule,
    direction: Schedule,
    gust_strength: Schedule,
    shift_amplitude: Schedule,
    gust: OrnsteinUhlenbeck,
    veer: OrnsteinUhlenbeck,
    shift_phase: f64,
    rng: ChaCha8Rng,
    next_update: f64,
    current: TrueWind,
}

impl Weather {
    /// The weather of a scenario for a seed.
    pub fn new(config: &WeatherConfig, seed: u64) -> Self {
        let w = &config.wind;
        let keys = &config.keyframes;
        let mut rng = stream_rng(seed, Stream::Weather);
        // Both processes run with unit deviation and are scaled when evaluated, so that a
        // keyframe can script the gust strength.
        let gust = OrnsteinUhlenbeck::new(1.0, &mut rng);
        let veer = OrnsteinUhlenbeck::new(1.0, &mut rng);
        let shift_phase = super::noise::uniform(&mut rng) * std::f64::consts::TAU;
        let mut weather = Self {
            config: w.clone(),
            speed: schedule(w.speed, keys, |k| k.wind_speed),
            direction: direction_schedule(w.direction, keys),
            gust_strength: schedule(w.gust_strength, keys, |k| k.gust_strength),
            shift_amplitude: schedule(w.shift_amplitude, keys, |k| k.shift_amplitude),
            gust,
            veer,
            shift_phase,
            rng,
            next_update: 0.0,
            current: TrueWind {
                direction: wrap_360(w.direction),
                speed: w.speed,
            },
        };
        weather.current = weather.evaluate(0.0);
        weather
    }

    /// The mean wind direction (without gusts, veers or oscillating shifts) at `t`.
    pub fn mean_direction(&mut self, t: f64) -> f64 {
        wrap_360(self.direction.at(t) + self.config.drift * t / 3600.0)
    }

    fn evaluate(&mut self, t: f64) -> TrueWind {
        let mean = self.speed.at(t);
        let gust = self.gust.value * self.gust_strength.at(t);
        let shift = self.shift_amplitude.at(t)
            * (std::f64::consts::TAU * t / self.config.shift_period + self.shift_phase).sin();
        let direction =
            self.mean_direction(t) + shift + self.veer.value * self.config.direction_noise;
        TrueWind {
            direction: wrap_360(direction),
            speed: (mean + gust).max(0.0),
        }
    }

    /// Advances the random processes to time `t` (non-decreasing) and returns the wind there.
    pub fn update(&mut self, t: f64) -> TrueWind {
        if t < self.next_update {
            return self.current;
        }
        while t >= self.next_update {
            let w = &self.config;
            self.gust
                .step(1.0, w.gust_time_constant, WEATHER_STEP, &mut self.rng);
            self.veer
                .step(1.0, w.direction_time_constant, WEATHER_STEP, &mut self.rng);
            self.next_update += WEATHER_STEP;
        }
        self.current = self.evaluate(t);
        self.current
    }

    /// The wind at the last update.
    pub fn current(&self) -> TrueWind {
        self.current
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sim::scenario::WavesConfig;

    fn config(speed: f64, gusts: f64) -> WeatherConfig {
        WeatherConfig {
            wind: WindConfig {
                speed,
                direction: 350.0,
                gust_strength: gusts,
                gust_time_constant: 5.0,
                direction_noise: 0.0,
                direction_time_constant: 30.0,
                shift_amplitude: 0.0,
                shift_period: 600.0,
                drift: 0.0,
            },
            waves: WavesConfig::default(),
            keyframes: vec![],
        }
    }

    #[test]
    fn schedule_interpolates_and_holds() {
        let mut s = Schedule::new(3.0, [(100.0, 3.0), (200.0, 1.0)]);
        assert_eq!(s.at(50.0), 3.0);
        assert_eq!(s.at(150.0), 2.0);
        assert_eq!(s.at(1e6), 1.0);
        assert_eq!(s.at(0.0), 3.0);
    }

    #[test]
    fn keyframed_direction_turns_the_short_way() {
        let mut c = config(3.0, 0.0);
        c.keyframes = vec![Keyframe {
            time: 100.0,
            wind_speed: Some(1.0),
            wind_direction: Some(10.0),
            gust_strength: None,
            shift_amplitude: None,
            wave_height: None,
            wave_period: None,
        }];
        let mut w = Weather::new(&c, 1);
        let mid = w.update(50.0);
        assert!(signed_difference(mid.direction, 0.0).abs() < 1.0, "{mid:?}");
        assert!((mid.speed - 2.0).abs() < 1e-9);
    }

    #[test]
    fn gusts_vary_about_the_mean_and_never_go_negative() {
        let mut w = Weather::new(&config(2.0, 0.5), 9);
        let speeds: Vec<f64> = (0..20_000)
            .map(|i| w.update(i as f64 * 0.1).speed)
            .collect();
        let mean = speeds.iter().sum::<f64>() / speeds.len() as f64;
        let sd =
            (speeds.iter().map(|s| (s - mean).powi(2)).sum::<f64>() / speeds.len() as f64).sqrt();
        assert!((mean - 2.0).abs() < 0.1, "{mean}");
        assert!((sd - 0.5).abs() < 0.1, "{sd}");
        assert!(speeds.iter().all(|s| *s >= 0.0));
    }

    #[test]
    fn oscillating_shift_and_drift() {
        let mut c = config(3.0, 0.0);
        c.wind.shift_amplitude = 10.0;
        c.wind.shift_period = 100.0;
        c.wind.drift = 36.0;
        let mut w = Weather::new(&c, 2);
        let dirs: Vec<f64> = (0..1000)
            .map(|i| signed_difference(w.update(i as f64 * 0.1).direction, 350.0))
            .collect();
        let max = dirs.iter().cloned().fold(f64::MIN, f64::max);
        let min = dirs.iter().cloned().fold(f64::MAX, f64::min);
        assert!(
            max > 9.0 && max < 11.1 && min < -9.0 && min > -10.1,
            "{min} {max}"
        );
        assert!((w.mean_direction(100.0) - 351.0).abs() < 1e-9);
    }
}
