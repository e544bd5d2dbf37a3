//! Scenarios: the weather, sea, boat rig, sensor quality and scripted faults of a simulated day,
//! read from TOML files (format documented in `assets/scenarios/README.md`).

use sailing::Bounds;
use sailing::bounds::show;
use serde::{Deserialize, Serialize};
use std::path::Path;

/// Why a scenario could not be loaded.
#[derive(Debug, thiserror::Error)]
pub enum ScenarioError {
    /// The file could not be read.
    #[error("{path}: cannot read: {source}")]
    Io {
        /// The file.
        path: String,
        /// The cause.
        source: std::io::Error,
    },
    /// The text is not valid TOML or does not match the format.
    #[error("{origin}: {message}")]
    Parse {
        /// The file (or other origin) of the text.
        origin: String,
        /// What the parser said, with its position.
        message: String,
    },
    /// A value is out of its range.
    #[error("{origin}: {key}: {message}")]
    Invalid {
        /// The file (or other origin) of the text.
        origin: String,
        /// The dotted key, e.g. `weather.wind.speed` or `faults[2].end`.
        key: String,
        /// What was expected and what was found.
        message: String,
    },
}

/// A whole scenario.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scenario {
    /// Short name, e.g. `light-chop`.
    pub name: String,
    /// What the scenario is for.
    #[serde(default)]
    pub description: String,
    /// Length of the simulated day, s (how long a batch run lasts).
    #[serde(default = "default_duration")]
    pub duration: f64,
    /// The rig and the servos.
    #[serde(default)]
    pub boat: BoatConfig,
    /// Wind, waves and their scripted changes.
    pub weather: WeatherConfig,
    /// Sensor rates and noise.
    #[serde(default)]
    pub sensors: SensorConfig,
    /// Scripted sensor faults.
    #[serde(default)]
    pub faults: Vec<Fault>,
    /// Intervals during which a human steers through the RC multiplexer.
    #[serde(default)]
    pub human_control: Vec<Interval>,
}

/// The length of a simulated day, s: from 1 s to a week. A scenario's `duration` and a run's
/// `--duration` are within it.
pub const DURATION_S: Bounds = Bounds::closed(1.0, 604_800.0);

fn default_duration() -> f64 {
    1800.0
}

/// The rig, the servos and the battery.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct BoatConfig {
    /// Sail area, m2: the Black Python's sets are 0.60, 0.41 and 0.27.
    pub sail_area: f64,
    /// Rudder servo speed, deg/s (the S3003 does 60 deg in about 0.2 s).
    pub rudder_rate: f64,
    /// Time for the sail winch to go from fully in to fully out, s.
    pub sheet_travel_time: f64,
    /// Battery capacity, Ah.
    pub battery_capacity: f64,
    /// Battery voltage when full, V.
    pub battery_full_voltage: f64,
    /// Battery voltage when empty, V.
    pub battery_empty_voltage: f64,
    /// Current drawn by the electronics with the servos still, A.
    pub idle_current: f64,
}

impl Default for BoatConfig {
    fn default() -> Self {
        Self {
            sail_area: 0.60,
            rudder_rate: 300.0,
            sheet_travel_time: 1.0,
            battery_capacity: 2.0,
            battery_full_voltage: 8.4,
            battery_empty_voltage: 7.0,
            idle_current: 0.45,
        }
    }
}

/// Wind, waves and their scripted changes.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WeatherConfig {
    /// The wind at the start of the day.
    pub wind: WindConfig,
    /// The waves at the start of the day (flat water when absent).
    #[serde(default)]
    pub waves: WavesConfig,
    /// Scripted changes: each keyframe sets some values at a time; values are interpolated
    /// linearly between keyframes (and from the start values to the first keyframe).
    #[serde(default)]
    pub keyframes: Vec<Keyframe>,
}

/// The wind and its random and periodic variations.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WindConfig {
    /// Mean speed, m/s.
    pub speed: f64,
    /// Mean direction the wind comes from, compass degrees.
    pub direction: f64,
    /// Standard deviation of the gusts (speed about the mean), m/s.
    #[serde(default)]
    pub gust_strength: f64,
    /// Correlation time of the gusts, s.
    #[serde(default = "default_gust_tau")]
    pub gust_time_constant: f64,
    /// Standard deviation of the random direction changes, deg.
    #[serde(default)]
    pub direction_noise: f64,
    /// Correlation time of the random direction changes, s.
    #[serde(default = "default_direction_tau")]
    pub direction_time_constant: f64,
    /// Amplitude of the oscillating shifts, deg.
    #[serde(default)]
    pub shift_amplitude: f64,
    /// Period of the oscillating shifts, s.
    #[serde(default = "default_shift_period")]
    pub shift_period: f64,
    /// Persistent shift, deg per hour (positive veers, i.e. turns clockwise).
    #[serde(default)]
    pub drift: f64,
}

fn default_gust_tau() -> f64 {
    8.0
}
fn default_direction_tau() -> f64 {
    30.0
}
fn default_shift_period() -> f64 {
    600.0
}

/// Waves: a sum of a few sinusoidal components of random phase.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct WavesConfig {
    /// Significant height, m (0 = flat water).
    pub height: f64,
    /// Peak period, s.
    pub period: f64,
    /// Direction the waves come from, compass degrees; the wind's direction when absent.
    pub direction: Option<f64>,
    /// Number of components.
    pub components: u32,
    /// Spread of the components' directions either side of the mean, deg.
    pub spread: f64,
}

impl Default for WavesConfig {
    fn default() -> Self {
        Self {
            height: 0.0,
            period: 1.3,
            direction: None,
            components: 3,
            spread: 20.0,
        }
    }
}

/// A scripted change of the weather at a time; absent values keep their course.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Keyframe {
    /// When, s since start.
    pub time: f64,
    /// Mean wind speed, m/s.
    #[serde(default)]
    pub wind_speed: Option<f64>,
    /// Mean wind direction, deg (interpolated the short way round).
    #[serde(default)]
    pub wind_direction: Option<f64>,
    /// Gust standard deviation, m/s.
    #[serde(default)]
    pub gust_strength: Option<f64>,
    /// Oscillating shift amplitude, deg.
    #[serde(default)]
    pub shift_amplitude: Option<f64>,
    /// Significant wave height, m.
    #[serde(default)]
    pub wave_height: Option<f64>,
    /// Wave period, s.
    #[serde(default)]
    pub wave_period: Option<f64>,
}

/// Rates and noise of every sensor.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SensorConfig {
    /// The GPS receiver.
    pub gps: GpsConfig,
    /// The IMU.
    pub imu: ImuConfig,
    /// The wind vane.
    pub vane: VaneConfig,
    /// The obstacle camera.
    pub camera: CameraConfig,
    /// The battery monitor.
    pub battery: BatteryMonitorConfig,
}

/// The GPS receiver.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct GpsConfig {
    /// Fixes per second.
    pub rate: f64,
    /// Standard deviation of the slowly wandering position error, m (each axis).
    pub position_noise: f64,
    /// Correlation time of the position error, s.
    pub position_time_constant: f64,
    /// Probability that a fix jumps away (an outlier), per fix.
    pub jump_probability: f64,
    /// Largest jump, m.
    pub jump_max: f64,
    /// Standard deviation of the velocity error, m/s (each axis).
    pub velocity_noise: f64,
    /// Probability that a fix is lost (a failed checksum), per fix.
    pub dropout_probability: f64,
    /// Satellites reported with a fix.
    pub satellites: u8,
}

impl Default for GpsConfig {
    fn default() -> Self {
        Self {
            rate: 5.0,
            position_noise: 1.5,
            position_time_constant: 30.0,
            jump_probability: 0.002,
            jump_max: 20.0,
            velocity_noise: 0.05,
            dropout_probability: 0.1,
            satellites: 9,
        }
    }
}

/// The IMU.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ImuConfig {
    /// Samples per second.
    pub rate: f64,
    /// Standard deviation of the heading noise, deg.
    pub heading_noise: f64,
    /// Standard deviation of the rate-of-turn noise, deg/s.
    pub rate_noise: f64,
    /// Standard deviation of the roll noise, deg.
    pub roll_noise: f64,
    /// Standard deviation of the pitch noise, deg.
    pub pitch_noise: f64,
    /// Standard deviation of the heave (free vertical) acceleration noise, m/s2.
    pub heave_noise: f64,
}

impl Default for ImuConfig {
    fn default() -> Self {
        Self {
            rate: 20.0,
            heading_noise: 0.5,
            rate_noise: 0.5,
            roll_noise: 0.5,
            pitch_noise: 0.3,
            heave_noise: 0.01,
        }
    }
}

/// The wind vane (and optionally an anemometer).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct VaneConfig {
    /// Samples per second.
    pub rate: f64,
    /// Standard deviation of the angle noise, deg.
    pub angle_noise: f64,
    /// Whether the boat reports the apparent wind speed (the real one has no anemometer).
    pub reports_speed: bool,
    /// Standard deviation of the speed noise, m/s.
    pub speed_noise: f64,
}

impl Default for VaneConfig {
    fn default() -> Self {
        Self {
            rate: 10.0,
            angle_noise: 3.0,
            reports_speed: false,
            speed_noise: 0.1,
        }
    }
}

/// The obstacle camera.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct CameraConfig {
    /// Frames per second.
    pub rate: f64,
    /// Half the field of view, deg either side of the bow.
    pub half_field_of_view: f64,
    /// Farthest range seen, m.
    pub range: f64,
    /// Standard deviation of the bearing noise, deg.
    pub bearing_noise: f64,
    /// Standard deviation of the range noise, m.
    pub range_noise: f64,
}

impl Default for CameraConfig {
    fn default() -> Self {
        Self {
            rate: 5.0,
            half_field_of_view: 30.0,
            range: 15.0,
            bearing_noise: 1.0,
            range_noise: 0.3,
        }
    }
}

/// The battery monitor.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct BatteryMonitorConfig {
    /// Samples per second.
    pub rate: f64,
    /// Standard deviation of the voltage noise, V.
    pub voltage_noise: f64,
    /// Standard deviation of the current noise, A.
    pub current_noise: f64,
}

impl Default for BatteryMonitorConfig {
    fn default() -> Self {
        Self {
            rate: 1.0,
            voltage_noise: 0.01,
            current_noise: 0.01,
        }
    }
}

/// What goes wrong in a fault.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum FaultKind {
    /// The GPS falls silent: the last fix stays, growing stale.
    GpsLost,
    /// The GPS keeps talking but has no fix: fresh fixes of quality `NoFix`.
    GpsNoFix,
    /// The GPS position jumps about: every fix is off by up to `magnitude` m (default 20).
    GpsJumps,
    /// The vane reports the same angle as when the fault began, with fresh timestamps.
    VaneStuck,
    /// The vane falls silent.
    VaneLost,
    /// The IMU falls silent (the MTi-3 did for 30-40 s).
    ImuLost,
    /// The camera falls silent: no new frames, the last one stays.
    CameraLost,
}

/// A fault from `start` to `end` (forever when `end` is absent).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Fault {
    /// What goes wrong.
    pub kind: FaultKind,
    /// When it begins, s since start.
    pub start: f64,
    /// When it ends, s since start.
    #[serde(default)]
    pub end: Option<f64>,
    /// Size of the fault where the kind has one (the jump size of `gps_jumps`, m).
    #[serde(default)]
    pub magnitude: Option<f64>,
}

impl Fault {
    /// Whether the fault is active at `t`.
    pub fn active(&self, t: f64) -> bool {
        Interval {
            start: self.start,
            end: self.end,
        }
        .contains(t)
    }
}

/// A time interval `[start, end)`, open-ended when `end` is absent.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Interval {
    /// Start, s since start.
    pub start: f64,
    /// End, s since start.
    #[serde(default)]
    pub end: Option<f64>,
}

impl Interval {
    /// Whether `t` lies in the interval.
    pub fn contains(&self, t: f64) -> bool {
        t >= self.start && self.end.is_none_or(|e| t < e)
    }
}

impl Scenario {
    /// Reads and validates a scenario file. Its `name` must be the file's stem: runs,
    /// reports and the evaluation know a scenario by its name, and two files of one name
    /// (or a name that is not the file's) would be mixed up.
    pub fn load(path: impl AsRef<Path>) -> Result<Self, ScenarioError> {
        let path = path.as_ref();
        let origin = path.display().to_string();
        let text = std::fs::read_to_string(path).map_err(|source| ScenarioError::Io {
            path: origin.clone(),
            source,
        })?;
        let scenario = Self::from_toml_str(&text, &origin)?;
        let stem = path.file_stem().map(|s| s.to_string_lossy());
        if stem.as_deref() != Some(scenario.name.as_str()) {
            return Err(ScenarioError::Invalid {
                origin,
                key: "name".into(),
                message: format!(
                    "must be the file's stem {:?}, got {:?}",
                    stem.unwrap_or_default(),
                    scenario.name
                ),
            });
        }
        Ok(scenario)
    }

    /// Parses and validates a scenario; `origin` names the text in errors (usually its path).
    pub fn from_toml_str(text: &str, origin: &str) -> Result<Self, ScenarioError> {
        let scenario: Scenario = toml::from_str(text).map_err(|e| ScenarioError::Parse {
            origin: origin.to_string(),
            message: e.to_string().trim_end().to_string(),
        })?;
        scenario
            .validate()
            .map_err(|(key, message)| ScenarioError::Invalid {
                origin: origin.to_string(),
                key,
                message,
            })?;
        Ok(scenario)
    }

    /// Checks every value's range; the error names the key and what was expected.
    pub fn validate(&self) -> Result<(), (String, String)> {
        let mut v = Validator::default();
        if self.name.trim().is_empty() {
            v.fail("name", "must not be empty".into());
        }
        let days = DURATION_S.hi();
        v.range("duration", self.duration, DURATION_S.lo(), days, true);
        let b = &self.boat;
        v.range("boat.sail_area", b.sail_area, 0.0, 2.0, false);
        v.range("boat.rudder_rate", b.rudder_rate, 0.0, 5000.0, false);
        v.range(
            "boat.sheet_travel_time",
            b.sheet_travel_time,
            0.0,
            60.0,
            false,
        );
        v.range(
            "boat.battery_capacity",
            b.battery_capacity,
            0.0,
            100.0,
            false,
        );
        v.range(
            "boat.battery_empty_voltage",
            b.battery_empty_voltage,
            0.0,
            100.0,
            false,
        );
        v.range(
            "boat.battery_full_voltage",
            b.battery_full_voltage,
            b.battery_empty_voltage,
            100.0,
            false,
        );
        v.range("boat.idle_current", b.idle_current, 0.0, 20.0, true);

        let w = &self.weather.wind;
        v.range("weather.wind.speed", w.speed, 0.0, 30.0, true);
        v.range("weather.wind.direction", w.direction, -360.0, 360.0, true);
        v.range(
            "weather.wind.gust_strength",
            w.gust_strength,
            0.0,
            15.0,
            true,
        );
        v.range(
            "weather.wind.gust_time_constant",
            w.gust_time_constant,
            0.0,
            3600.0,
            false,
        );
        v.range(
            "weather.wind.direction_noise",
            w.direction_noise,
            0.0,
            90.0,
            true,
        );
        v.range(
            "weather.wind.direction_time_constant",
            w.direction_time_constant,
            0.0,
            3600.0,
            false,
        );
        v.range(
            "weather.wind.shift_amplitude",
            w.shift_amplitude,
            0.0,
            90.0,
            true,
        );
        v.range("weather.wind.shift_period", w.shift_period, 0.0, 1e6, false);
        v.range("weather.wind.drift", w.drift, -360.0, 360.0, true);

        let s = &self.weather.waves;
        v.range("weather.waves.height", s.height, 0.0, 1.0, true);
        v.range("weather.waves.period", s.period, 0.3, 20.0, true);
        if let Some(d) = s.direction {
            v.range("weather.waves.direction", d, -360.0, 360.0, true);
        }
        v.range(
            "weather.waves.components",
            f64::from(s.components),
            1.0,
            super::waves::MAX_COMPONENTS as f64,
            true,
        );
        v.range("weather.waves.spread", s.spread, 0.0, 90.0, true);

        let mut last = f64::NEG_INFINITY;
        for (i, k) in self.weather.keyframes.iter().enumerate() {
            let key = |f: &str| format!("weather.keyframes[{i}].{f}");
            v.range(&key("time"), k.time, 0.0, days, true);
            if k.time.is_finite() && k.time <= last {
                v.fail(
                    &key("time"),
                    format!(
                        "must be later than the keyframe before ({last}), got {}",
                        k.time
                    ),
                );
            }
            last = k.time;
            let opt = |v: &mut Validator, f: &str, x: Option<f64>, lo: f64, hi: f64| {
                if let Some(x) = x {
                    v.range(&key(f), x, lo, hi, true);
                }
            };
            opt(&mut v, "wind_speed", k.wind_speed, 0.0, 30.0);
            opt(&mut v, "wind_direction", k.wind_direction, -360.0, 360.0);
            opt(&mut v, "gust_strength", k.gust_strength, 0.0, 15.0);
            opt(&mut v, "shift_amplitude", k.shift_amplitude, 0.0, 90.0);
            opt(&mut v, "wave_height", k.wave_height, 0.0, 1.0);
            opt(&mut v, "wave_period", k.wave_period, 0.3, 20.0);
        }

        let g = &self.sensors.gps;
        v.range("sensors.gps.rate", g.rate, 0.0, 40.0, false);
        v.range(
            "sensors.gps.position_noise",
            g.position_noise,
            0.0,
            1000.0,
            true,
        );
        v.range(
            "sensors.gps.position_time_constant",
            g.position_time_constant,
            0.0,
            1e5,
            false,
        );
        v.range(
            "sensors.gps.jump_probability",
            g.jump_probability,
            0.0,
            1.0,
            true,
        );
        v.range("sensors.gps.jump_max", g.jump_max, 0.0, 10_000.0, true);
        v.range(
            "sensors.gps.velocity_noise",
            g.velocity_noise,
            0.0,
            100.0,
            true,
        );
        v.range(
            "sensors.gps.dropout_probability",
            g.dropout_probability,
            0.0,
            1.0,
            true,
        );
        v.range(
            "sensors.gps.satellites",
            f64::from(g.satellites),
            4.0,
            64.0,
            true,
        );
        let m = &self.sensors.imu;
        v.range("sensors.imu.rate", m.rate, 0.0, 40.0, false);
        v.range(
            "sensors.imu.heading_noise",
            m.heading_noise,
            0.0,
            180.0,
            true,
        );
        v.range("sensors.imu.rate_noise", m.rate_noise, 0.0, 1000.0, true);
        v.range("sensors.imu.roll_noise", m.roll_noise, 0.0, 90.0, true);
        v.range("sensors.imu.pitch_noise", m.pitch_noise, 0.0, 90.0, true);
        v.range("sensors.imu.heave_noise", m.heave_noise, 0.0, 100.0, true);
        let a = &self.sensors.vane;
        v.range("sensors.vane.rate", a.rate, 0.0, 40.0, false);
        v.range("sensors.vane.angle_noise", a.angle_noise, 0.0, 180.0, true);
        v.range("sensors.vane.speed_noise", a.speed_noise, 0.0, 100.0, true);
        let c = &self.sensors.camera;
        v.range("sensors.camera.rate", c.rate, 0.0, 40.0, false);
        v.range(
            "sensors.camera.half_field_of_view",
            c.half_field_of_view,
            0.0,
            180.0,
            true,
        );
        v.range("sensors.camera.range", c.range, 0.0, 10_000.0, true);
        v.range(
            "sensors.camera.bearing_noise",
            c.bearing_noise,
            0.0,
            180.0,
            true,
        );
        v.range(
            "sensors.camera.range_noise",
            c.range_noise,
            0.0,
            1000.0,
            true,
        );
        let bm = &self.sensors.battery;
        v.range("sensors.battery.rate", bm.rate, 0.0, 40.0, false);
        v.range(
            "sensors.battery.voltage_noise",
            bm.voltage_noise,
            0.0,
            100.0,
            true,
        );
        v.range(
            "sensors.battery.current_noise",
            bm.current_noise,
            0.0,
            100.0,
            true,
        );

        for (i, f) in self.faults.iter().enumerate() {
            v.interval(&format!("faults[{i}]"), f.start, f.end);
            if let Some(m) = f.magnitude {
                v.range(&format!("faults[{i}].magnitude"), m, 0.0, 10_000.0, true);
            }
        }
        for (i, h) in self.human_control.iter().enumerate() {
            v.interval(&format!("human_control[{i}]"), h.start, h.end);
        }
        v.result()
    }
}

/// Collects the first validation failure.
#[derive(Default)]
struct Validator {
    error: Option<(String, String)>,
}

impl Validator {
    fn fail(&mut self, key: &str, message: String) {
        if self.error.is_none() {
            self.error = Some((key.to_string(), message));
        }
    }

    /// `lo < x <= hi`, or `lo <= x <= hi` when `inclusive`.
    fn range(&mut self, key: &str, x: f64, lo: f64, hi: f64, inclusive: bool) {
        let ok = x.is_finite() && x <= hi && if inclusive { x >= lo } else { x > lo };
        if !ok {
            let op = if inclusive { ">=" } else { ">" };
            let upper = if hi.is_finite() {
                format!(" and <= {hi}")
            } else {
                String::new()
            };
            self.fail(
                key,
                format!("must be a finite number {op} {lo}{upper}, got {}", show(x)),
            );
        }
    }

    fn interval(&mut self, key: &str, start: f64, end: Option<f64>) {
        let last = DURATION_S.hi();
        self.range(&format!("{key}.start"), start, 0.0, last, true);
        if let Some(e) = end
            && !(e.is_finite() && e > start && e <= last)
        {
            self.fail(
                &format!("{key}.end"),
                format!(
                    "must be a finite number > start ({start}) and <= {last}, got {}",
                    show(e)
                ),
            );
        }
    }

    fn result(self) -> Result<(), (String, String)> {
        match self.error {
            Some(e) => Err(e),
            None => Ok(()),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const MINIMAL: &str = r#"
name = "t"
[weather.wind]
speed = 3.0
direction = 0.0
"#;

    #[test]
    fn minimal_scenario_takes_defaults() {
        let s = Scenario::from_toml_str(MINIMAL, "t.toml").expect("valid");
        assert_eq!(s.boat.sail_area, 0.60);
        assert_eq!(s.weather.waves.height, 0.0);
        assert_eq!(s.sensors.gps.rate, 5.0);
        assert!(s.faults.is_empty());
    }

    #[test]
    fn negative_speed_is_refused_with_file_and_key() {
        let text = MINIMAL.replace("speed = 3.0", "speed = -1");
        let e = Scenario::from_toml_str(&text, "assets/scenarios/x.toml").expect_err("invalid");
        assert_eq!(
            e.to_string(),
            "assets/scenarios/x.toml: weather.wind.speed: must be a finite number >= 0 and <= 30, got -1"
        );
    }

    #[test]
    fn unknown_key_is_refused() {
        let text = format!("{MINIMAL}gusts = 3\n");
        let e = Scenario::from_toml_str(&text, "x.toml").expect_err("invalid");
        let msg = e.to_string();
        assert!(
            msg.starts_with("x.toml: ") && msg.contains("gusts"),
            "{msg}"
        );
    }

    #[test]
    fn keyframes_must_move_forward_and_faults_end_after_start() {
        let text =
            format!("{MINIMAL}[[weather.keyframes]]\ntime = 10\n[[weather.keyframes]]\ntime = 5\n");
        let e = Scenario::from_toml_str(&text, "x.toml").expect_err("invalid");
        assert!(e.to_string().contains("weather.keyframes[1].time"), "{e}");
        let text = format!("{MINIMAL}[[faults]]\nkind = \"imu_lost\"\nstart = 10\nend = 4\n");
        let e = Scenario::from_toml_str(&text, "x.toml").expect_err("invalid");
        assert!(e.to_string().contains("faults[0].end"), "{e}");
        let text = format!("{MINIMAL}[[faults]]\nkind = \"imu_gone\"\nstart = 10\n");
        let e = Scenario::from_toml_str(&text, "x.toml").expect_err("invalid");
        assert!(e.to_string().contains("imu_gone"), "{e}");
    }

    /// MINIMAL with `key = value` set, wherever the key lives.
    fn with(key: &str, value: &str) -> String {
        let (table, field) = key.rsplit_once('.').unwrap_or(("", key));
        let wind = |extra: &str| {
            format!("name = \"t\"\n{extra}[weather.wind]\nspeed = 3.0\ndirection = 0.0\n")
        };
        match table {
            "" => wind(&format!("{field} = {value}\n")),
            "weather.wind" => format!(
                "name = \"t\"\n[weather.wind]\n{}\n",
                ["speed", "direction"]
                    .iter()
                    .filter(|f| **f != field)
                    .map(|f| format!("{f} = 3.0\n"))
                    .chain([format!("{field} = {value}")])
                    .collect::<String>()
            ),
            "weather.keyframes[0]" if field == "time" => {
                format!("{}[[weather.keyframes]]\ntime = {value}\n", wind(""))
            }
            "weather.keyframes[0]" => {
                format!(
                    "{}[[weather.keyframes]]\ntime = 10\n{field} = {value}\n",
                    wind("")
                )
            }
            "faults[0]" if field == "start" => {
                format!(
                    "{}[[faults]]\nkind = \"gps_jumps\"\nstart = {value}\n",
                    wind("")
                )
            }
            "faults[0]" => format!(
                "{}[[faults]]\nkind = \"gps_jumps\"\nstart = 1\n{field} = {value}\n",
                wind("")
            ),
            "human_control[0]" if field == "start" => {
                format!("{}[[human_control]]\nstart = {value}\n", wind(""))
            }
            "human_control[0]" => {
                format!(
                    "{}[[human_control]]\nstart = 1\n{field} = {value}\n",
                    wind("")
                )
            }
            _ => format!("{}[{table}]\n{field} = {value}\n", wind("")),
        }
    }

    #[test]
    fn every_numeric_key_refuses_every_value_outside_its_range() {
        // (key, lowest, highest, lowest allowed, whole numbers only)
        let keys: &[(&str, f64, f64, bool, bool)] = &[
            ("duration", 1.0, 604_800.0, true, false),
            ("boat.sail_area", 0.0, 2.0, false, false),
            ("boat.rudder_rate", 0.0, 5000.0, false, false),
            ("boat.sheet_travel_time", 0.0, 60.0, false, false),
            ("boat.battery_capacity", 0.0, 100.0, false, false),
            // Below the full voltage (8.4 by default), which names itself when refused.
            ("boat.battery_empty_voltage", 0.0, 8.39, false, false),
            ("boat.battery_full_voltage", 7.0, 100.0, false, false),
            ("boat.idle_current", 0.0, 20.0, true, false),
            ("weather.wind.speed", 0.0, 30.0, true, false),
            ("weather.wind.direction", -360.0, 360.0, true, false),
            ("weather.wind.gust_strength", 0.0, 15.0, true, false),
            ("weather.wind.gust_time_constant", 0.0, 3600.0, false, false),
            ("weather.wind.direction_noise", 0.0, 90.0, true, false),
            (
                "weather.wind.direction_time_constant",
                0.0,
                3600.0,
                false,
                false,
            ),
            ("weather.wind.shift_amplitude", 0.0, 90.0, true, false),
            ("weather.wind.shift_period", 0.0, 1e6, false, false),
            ("weather.wind.drift", -360.0, 360.0, true, false),
            ("weather.waves.height", 0.0, 1.0, true, false),
            ("weather.waves.period", 0.3, 20.0, true, false),
            ("weather.waves.direction", -360.0, 360.0, true, false),
            ("weather.waves.components", 1.0, 8.0, true, true),
            ("weather.waves.spread", 0.0, 90.0, true, false),
            ("weather.keyframes[0].time", 0.0, 604_800.0, true, false),
            ("weather.keyframes[0].wind_speed", 0.0, 30.0, true, false),
            (
                "weather.keyframes[0].wind_direction",
                -360.0,
                360.0,
                true,
                false,
            ),
            ("weather.keyframes[0].gust_strength", 0.0, 15.0, true, false),
            (
                "weather.keyframes[0].shift_amplitude",
                0.0,
                90.0,
                true,
                false,
            ),
            ("weather.keyframes[0].wave_height", 0.0, 1.0, true, false),
            ("weather.keyframes[0].wave_period", 0.3, 20.0, true, false),
            ("sensors.gps.rate", 0.0, 40.0, false, false),
            ("sensors.gps.position_noise", 0.0, 1000.0, true, false),
            ("sensors.gps.position_time_constant", 0.0, 1e5, false, false),
            ("sensors.gps.jump_probability", 0.0, 1.0, true, false),
            ("sensors.gps.jump_max", 0.0, 10_000.0, true, false),
            ("sensors.gps.velocity_noise", 0.0, 100.0, true, false),
            ("sensors.gps.dropout_probability", 0.0, 1.0, true, false),
            ("sensors.gps.satellites", 4.0, 64.0, true, true),
            ("sensors.imu.rate", 0.0, 40.0, false, false),
            ("sensors.imu.heading_noise", 0.0, 180.0, true, false),
            ("sensors.imu.rate_noise", 0.0, 1000.0, true, false),
            ("sensors.imu.roll_noise", 0.0, 90.0, true, false),
            ("sensors.imu.pitch_noise", 0.0, 90.0, true, false),
            ("sensors.imu.heave_noise", 0.0, 100.0, true, false),
            ("sensors.vane.rate", 0.0, 40.0, false, false),
            ("sensors.vane.angle_noise", 0.0, 180.0, true, false),
            ("sensors.vane.speed_noise", 0.0, 100.0, true, false),
            ("sensors.camera.rate", 0.0, 40.0, false, false),
            ("sensors.camera.half_field_of_view", 0.0, 180.0, true, false),
            ("sensors.camera.range", 0.0, 10_000.0, true, false),
            ("sensors.camera.bearing_noise", 0.0, 180.0, true, false),
            ("sensors.camera.range_noise", 0.0, 1000.0, true, false),
            ("sensors.battery.rate", 0.0, 40.0, false, false),
            ("sensors.battery.voltage_noise", 0.0, 100.0, true, false),
            ("sensors.battery.current_noise", 0.0, 100.0, true, false),
            ("faults[0].start", 0.0, 604_800.0, true, false),
            ("faults[0].magnitude", 0.0, 10_000.0, true, false),
            ("human_control[0].start", 0.0, 604_800.0, true, false),
        ];
        let family = sailing::testkit::family(&[
            "1", "0.5", "3", "8", "9", "64", "65", "255", "359", "361", "-361",
        ]);
        for &(key, lo, hi, lo_in, whole) in keys {
            for &value in &family {
                let x: f64 = value.parse().expect("number");
                let inside = x.is_finite()
                    && x <= hi
                    && if lo_in { x >= lo } else { x > lo }
                    && (!whole || x.fract() == 0.0);
                match Scenario::from_toml_str(&with(key, value), "t.toml") {
                    Ok(_) => assert!(inside, "{key} = {value} accepted"),
                    Err(ScenarioError::Invalid {
                        key: k, message, ..
                    }) => {
                        assert!(!inside, "{key} = {value}: {k}: {message}");
                        // An empty voltage above the full one is refused as the full one's.
                        let pair =
                            key == "boat.battery_empty_voltage" && k == "boat.battery_full_voltage";
                        assert!(k == key || pair, "{key} = {value}: {k}: {message}");
                    }
                    Err(e) => assert!(!inside && whole, "{key} = {value}: {e}"),
                }
            }
        }
    }

    #[test]
    fn the_name_is_the_file_stem() {
        let dir = std::env::temp_dir().join(format!("windward-scenario-{}", std::process::id()));
        std::fs::create_dir_all(&dir).expect("dir");
        let p = dir.join("light-chop.toml");
        std::fs::write(
            &p,
            MINIMAL.replace("name = \"t\"", "name = \"medium-flat\""),
        )
        .expect("write");
        let e = Scenario::load(&p).expect_err("name differs from the stem");
        assert!(
            e.to_string().ends_with(
                "light-chop.toml: name: must be the file's stem \"light-chop\", got \"medium-flat\""
            ),
            "{e}"
        );
        std::fs::write(&p, MINIMAL.replace("name = \"t\"", "name = \"light-chop\""))
            .expect("write");
        assert_eq!(Scenario::load(&p).expect("same name").name, "light-chop");
        let e = Scenario::from_toml_str(&MINIMAL.replace("name = \"t\"", "name = \" \""), "x")
            .expect_err("empty name");
        assert!(e.to_string().contains("name: must not be empty"), "{e}");
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[test]
    fn intervals() {
        let f = Fault {
            kind: FaultKind::GpsLost,
            start: 10.0,
            end: Some(20.0),
            magnitude: None,
        };
        assert!(!f.active(9.9) && f.active(10.0) && f.active(19.9) && !f.active(20.0));
        let open = Interval {
            start: 5.0,
            end: None,
        };
        assert!(open.contains(1e9) && !open.contains(4.0));
    }
}
