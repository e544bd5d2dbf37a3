//! Families of generated days: a wider weather library than the shipped scenarios, drawn from a
//! seed. A family is a set of ranges (wind 0.5 to 7 m/s, flat water to 0.25 m waves, short
//! chop to long swell, steady to shifty) and of changes at random times; day `k` of family `F`
//! with day seed `S` is always the same scenario, named `F-S-k`, so that a tuning can be
//! trained on some days and tested on others it never saw.
//!
//! | family | wind m/s | waves m | period s | shifts | changes |
//! |---|---|---|---|---|---|
//! | `light-air` | 0.5-1.2 | flat or a 0.01-0.04 ripple | 0.5-0.9 | 0-10 deg | 0-2 |
//! | `light-chop` | 1.5-2.5 | 0.12-0.22 | 1.1-1.5 | 0-5 deg | 0-1 |
//! | `strong-gusty` | 5.0-7.0 | 0.08-0.15 | 1.0-1.3 | 0-8 deg | 0-1 |
//! | `swell` | 1.5-4.0 | 0.10-0.25 | 2.5-5.0 | 0-8 deg | 0-1 |
//! | `shifty` | 2.0-4.5 | flat to 0.08 | 0.8-1.2 | 8-25 deg | 0-2 |
//! | `mixed` | 0.5-7.0 | flat to 0.25 | 0.5-5.0 | 0-25 deg | 0-3 |
//!
//! Gusts are a fraction of the wind (0.1 to 0.3), direction noise 2 to 12 deg. A change ramps,
//! over 30 to 120 s from a random time, the wind speed, gusts, shifts and waves to new values of
//! the family's ranges. The rig follows the wind at the start: 0.60 m2 below 4 m/s, 0.41 to
//! 5.5 m/s, 0.27 above (the Black Python's three sets).

use super::noise::uniform;
use super::scenario::{
    BoatConfig, Keyframe, Scenario, SensorConfig, WavesConfig, WeatherConfig, WindConfig,
};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

/// Length of a generated day, s (the shipped scenarios' too).
pub const DAY_S: f64 = 1800.0;

/// A family's ranges.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Family {
    /// Its name.
    pub name: &'static str,
    /// Mean wind speed, m/s.
    pub wind: (f64, f64),
    /// Chance of flat water.
    pub flat: f64,
    /// Significant wave height when not flat, m.
    pub waves: (f64, f64),
    /// Wave period, s.
    pub period: (f64, f64),
    /// Oscillating shift amplitude, deg.
    pub shift: (f64, f64),
    /// How many changes a day has, at most (at least the first).
    pub changes: (u32, u32),
}

/// Every family.
pub const FAMILIES: &[Family] = &[
    Family {
        name: "light-air",
        wind: (0.5, 1.2),
        flat: 0.5,
        waves: (0.01, 0.04),
        period: (0.5, 0.9),
        shift: (0.0, 10.0),
        changes: (0, 2),
    },
    Family {
        name: "light-chop",
        wind: (1.5, 2.5),
        flat: 0.0,
        waves: (0.12, 0.22),
        period: (1.1, 1.5),
        shift: (0.0, 5.0),
        changes: (0, 1),
    },
    Family {
        name: "strong-gusty",
        wind: (5.0, 7.0),
        flat: 0.0,
        waves: (0.08, 0.15),
        period: (1.0, 1.3),
        shift: (0.0, 8.0),
        changes: (0, 1),
    },
    Family {
        name: "swell",
        wind: (1.5, 4.0),
        flat: 0.0,
        waves: (0.10, 0.25),
        period: (2.5, 5.0),
        shift: (0.0, 8.0),
        changes: (0, 1),
    },
    Family {
        name: "shifty",
        wind: (2.0, 4.5),
        flat: 0.3,
        waves: (0.02, 0.08),
        period: (0.8, 1.2),
        shift: (8.0, 25.0),
        changes: (0, 2),
    },
    Family {
        name: "mixed",
        wind: (0.5, 7.0),
        flat: 0.3,
        waves: (0.02, 0.25),
        period: (0.5, 5.0),
        shift: (0.0, 25.0),
        changes: (0, 3),
    },
];

/// The family of this name; the error names `--family` and lists them all.
pub fn family(name: &str) -> Result<&'static Family, String> {
    FAMILIES.iter().find(|f| f.name == name).ok_or_else(|| {
        let known: Vec<&str> = FAMILIES.iter().map(|f| f.name).collect();
        format!(
            "--family: unknown family {name:?}; expected one of {}",
            known.join(", ")
        )
    })
}

/// The generated day named `F-S-k` (day `k` of family `F` for day seed `S`, as `--family`
/// days are named in eval's tables), e.g. `light-air-101-0`; the error names `--day` and says
/// what was expected.
pub fn day_named(name: &str) -> Result<Scenario, String> {
    let bad = || {
        format!(
            "--day: {name:?} is not a generated day's name; expected FAMILY-DAYSEED-K, e.g. \
             light-air-101-0"
        )
    };
    let mut parts = name.rsplitn(3, '-');
    let k = parts
        .next()
        .and_then(|k| k.parse::<u64>().ok())
        .ok_or_else(bad)?;
    let seed = parts
        .next()
        .and_then(|s| s.parse::<u64>().ok())
        .ok_or_else(bad)?;
    let fam = parts.next().ok_or_else(bad)?;
    Ok(family(fam)
        .map_err(|e| format!("--day {name:?}: {e}"))?
        .day(seed, k))
}

fn within(rng: &mut ChaCha8Rng, (lo, hi): (f64, f64)) -> f64 {
    lo + (hi - lo) * uniform(rng)
}

/// One moment's weather values of a day.
#[derive(Debug, Clone, Copy)]
struct State {
    wind: f64,
    gust: f64,
    shift: f64,
    height: f64,
    period: f64,
}

impl Family {
    fn state(&self, rng: &mut ChaCha8Rng) -> State {
        let wind = within(rng, self.wind);
        let flat = uniform(rng) < self.flat;
        let height = within(rng, self.waves);
        State {
            wind,
            gust: wind * within(rng, (0.1, 0.3)),
            shift: within(rng, self.shift),
            height: if flat { 0.0 } else { height },
            period: within(rng, self.period),
        }
    }

    fn keyframe(time: f64, s: &State) -> Keyframe {
        Keyframe {
            time,
            wind_speed: Some(s.wind),
            wind_direction: None,
            gust_strength: Some(s.gust),
            shift_amplitude: Some(s.shift),
            wave_height: Some(s.height),
            wave_period: Some(s.period),
        }
    }

    /// Day `k` of this family for `day_seed`.
    pub fn day(&self, day_seed: u64, k: u64) -> Scenario {
        let tag = self.name.bytes().fold(0xcbf2_9ce4_8422_2325_u64, |h, b| {
            (h ^ u64::from(b)).wrapping_mul(0x0100_0000_01b3)
        });
        let mut rng = ChaCha8Rng::seed_from_u64(day_seed ^ tag);
        rng.set_stream(k);
        let start = self.state(&mut rng);
        let direction_noise = within(&mut rng, (2.0, 12.0));
        let shift_period = within(&mut rng, (180.0, 600.0));
        let (lo, hi) = self.changes;
        let count = lo + ((f64::from(hi - lo + 1) * uniform(&mut rng)) as u32).min(hi - lo);
        let mut times: Vec<f64> = (0..count)
            .map(|_| within(&mut rng, (100.0, DAY_S - 250.0)))
            .collect();
        times.sort_by(f64::total_cmp);
        let mut keyframes = Vec::new();
        let mut now = start;
        let mut last = f64::NEG_INFINITY;
        for t in times {
            let t = t.max(last + 1.0);
            let ramp = within(&mut rng, (30.0, 120.0));
            let next = self.state(&mut rng);
            keyframes.push(Self::keyframe(t, &now));
            keyframes.push(Self::keyframe(t + ramp, &next));
            last = t + ramp;
            now = next;
        }
        let sail_area = match start.wind {
            w if w < 4.0 => 0.60,
            w if w < 5.5 => 0.41,
            _ => 0.27,
        };
        Scenario {
            name: format!("{}-{day_seed}-{k}", self.name),
            description: format!(
                "Generated: day {k} of family {} for day seed {day_seed}.",
                self.name
            ),
            duration: DAY_S,
            boat: BoatConfig {
                sail_area,
                ..BoatConfig::default()
            },
            weather: WeatherConfig {
                wind: WindConfig {
                    speed: start.wind,
                    direction: 0.0,
                    gust_strength: start.gust,
                    gust_time_constant: within(&mut rng, (6.0, 20.0)),
                    direction_noise,
                    direction_time_constant: within(&mut rng, (15.0, 40.0)),
                    shift_amplitude: start.shift,
                    shift_period,
                    drift: 0.0,
                },
                waves: WavesConfig {
                    height: start.height,
                    period: start.period,
                    ..WavesConfig::default()
                },
                keyframes,
            },
            sensors: SensorConfig::default(),
            faults: Vec::new(),
            human_control: Vec::new(),
        }
    }

    /// Days `0..days` of this family for `day_seed`.
    pub fn days(&self, day_seed: u64, days: u64) -> Vec<Scenario> {
        (0..days).map(|k| self.day(day_seed, k)).collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_day_is_found_again_by_its_name() {
        let d = family("light-air").map(|f| f.day(101, 3)).unwrap();
        let again = day_named("light-air-101-3").unwrap();
        assert_eq!(again.name, d.name);
        assert_eq!(format!("{again:?}"), format!("{d:?}"));
        for bad in [
            "light-air",
            "light-air-101",
            "light-air-x-0",
            "nope-1-0",
            "-1-0",
        ] {
            let e = day_named(bad).unwrap_err();
            assert!(e.contains("--day"), "{bad}: {e}");
        }
    }

    fn speeds(s: &Scenario) -> Vec<f64> {
        std::iter::once(s.weather.wind.speed)
            .chain(s.weather.keyframes.iter().filter_map(|k| k.wind_speed))
            .collect()
    }

    #[test]
    fn every_day_is_valid_and_within_its_familys_ranges() {
        for f in FAMILIES {
            for k in 0..40 {
                let s = f.day(7, k);
                assert!(s.validate().is_ok(), "{}: {:?}", s.name, s.validate());
                for w in speeds(&s) {
                    assert!((f.wind.0..=f.wind.1).contains(&w), "{}: {w}", s.name);
                }
                let waves = std::iter::once(s.weather.waves.height)
                    .chain(s.weather.keyframes.iter().filter_map(|k| k.wave_height));
                for h in waves {
                    assert!(h == 0.0 || (f.waves.0..=f.waves.1).contains(&h), "{h}");
                }
                assert!(s.weather.keyframes.len() as u32 <= 2 * f.changes.1);
            }
        }
    }

    #[test]
    fn the_wide_library_spans_light_air_to_a_strong_breeze_and_flat_to_chop() {
        let days = family("mixed").expect("known").days(1, 200);
        let winds: Vec<f64> = days.iter().map(|d| d.weather.wind.speed).collect();
        let waves: Vec<f64> = days.iter().map(|d| d.weather.waves.height).collect();
        let periods: Vec<f64> = days.iter().map(|d| d.weather.waves.period).collect();
        let max = |v: &[f64]| v.iter().copied().fold(f64::MIN, f64::max);
        let min = |v: &[f64]| v.iter().copied().fold(f64::MAX, f64::min);
        assert!(min(&winds) < 1.0 && max(&winds) > 6.5, "{winds:?}");
        assert!(min(&waves) == 0.0 && max(&waves) > 0.2);
        assert!(min(&periods) < 1.0 && max(&periods) > 4.0);
        assert!(days.iter().any(|d| d.weather.keyframes.is_empty()));
        assert!(days.iter().any(|d| d.weather.keyframes.len() >= 4));
        let light = family("light-air").expect("known").days(1, 40);
        assert!(light.iter().any(|d| d.weather.waves.height == 0.0));
        assert!(light.iter().any(|d| d.weather.waves.height > 0.0));
    }

    #[test]
    fn a_day_is_its_seed_and_number() {
        let f = family("swell").expect("known");
        assert_eq!(f.day(3, 5), f.day(3, 5));
        assert_ne!(f.day(3, 5), f.day(4, 5));
        assert_ne!(f.day(3, 5), f.day(3, 6));
        assert_eq!(f.day(3, 5).name, "swell-3-5");
        let e = family("calm").expect_err("unknown");
        assert!(e.starts_with("--family: unknown family \"calm\"; expected one of light-air"));
    }
}
