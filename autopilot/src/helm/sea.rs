//! What the helm measures of the day before an order, from the boat's own motion: the speed
//! it sails at and how much that speed oscillates, and the waves it rides, from the IMU's
//! heave (free vertical) acceleration ([`WaveMotion`]): the significant height
//! `Hs = 4 sigma_z`, the elevation's deviation `sigma_z = sigma_v^2 / sigma_a` from the
//! deviations of the heave acceleration and of its integral, the heave velocity (both seen
//! at the encounter frequency as the boat moves, so their ratio is the height whatever the
//! boat's speed and course through the waves). The speed's oscillation does not
//! tell chop from flat water; the heave does (it is the sea's, not the boat's surging).
//! A strategy is told these at every order ([`SelectionStrategy::observe`]) and may compare
//! the days its records come from.
//!
//! [`SelectionStrategy::observe`]: super::SelectionStrategy::observe

/// Time constant of the averages, s.
const TIME_CONSTANT_S: f64 = 10.0;
/// Two speeds within this ratio of each other are alike.
const SPEED_RATIO: f64 = 1.5;
/// Below this speed, m/s, two speeds are both a standstill.
const STANDSTILL_MPS: f64 = 0.05;

/// Time constant of the wave averages, s.
const WAVE_TIME_CONSTANT_S: f64 = 15.0;
/// The heave is known after this long of the velocity's deviation, s (a few waves).
const WAVE_WARM_UP_S: f64 = 6.0;
/// The heave velocity's deviation is counted from this long after the first sample, s (two
/// leaks of [`HEAVE_LEAK_S`]): the integral starts from rest at a random phase of the waves
/// and the acceleration's mean from one sample, and their transient read 0.10-0.34 m on the
/// first orders of the shipped shifty day (0.06 m waves; seeds 1000-1011, 10-19 s after
/// the start), which sent its cold start to a jibe where tacks succeed.
const WAVE_SETTLE_S: f64 = 2.0 * HEAVE_LEAK_S;
/// A heave sample older than this says nothing of the sea now, s.
const WAVE_STALE_S: f64 = 2.0;
/// Two wave heights within this ratio of each other are alike...
const WAVE_RATIO: f64 = 1.5;
/// ... or within this difference, m (the estimate's own scatter on a flat day).
const WAVE_DIFFERENCE_M: f64 = 0.06;

/// The conditions of an order, as the helm measured them in the seconds before it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Conditions {
    /// Mean speed, m/s.
    pub speed: f64,
    /// Standard deviation of the speed about that mean, m/s.
    pub sea: f64,
    /// Significant wave height the IMU's heave gives, m ([`WaveMotion`]); NaN when unknown
    /// (no free acceleration from the IMU, not yet measured, or the IMU silent): never zero.
    pub wave_height: f64,
}

impl Conditions {
    /// Conditions of a speed only: the sea unknown.
    pub const fn of_speed(speed: f64) -> Self {
        Self {
            speed,
            sea: f64::NAN,
            wave_height: f64::NAN,
        }
    }

    /// Whether records made in `other` say something of these: speeds within a ratio of 1.5
    /// (or both a standstill), and, when both wave heights are known, wave heights within a
    /// ratio of 1.5 or 0.06 m of each other (a tack that succeeded on flat water says nothing
    /// of one in a 0.18 m chop at the same speed). An unknown wave height does not tell seas
    /// apart: the speed decides, as it did before the IMU reported the heave. Unknown (not
    /// finite) speeds are like nothing.
    ///
    /// The speed's oscillation (`sea`) is not compared: it is the boat's own accelerations as
    /// much as the waves, and does not tell chop from flat water (generated days, day seed 2,
    /// seed 1000: 0.07 to 0.24 m/s before the orders of a light-chop day, 0.08 to 0.21 on a
    /// shifty day of flat water to 0.08 m waves); the heave does.
    pub fn alike(&self, other: &Conditions) -> bool {
        let (a, b) = (self.speed, other.speed);
        let speeds = a.is_finite()
            && b.is_finite()
            && ((a <= STANDSTILL_MPS && b <= STANDSTILL_MPS)
                || (a.max(b) <= SPEED_RATIO * a.min(b).max(f64::MIN_POSITIVE)));
        speeds && waves_alike(self.wave_height, other.wave_height)
    }
}

/// Whether two wave heights are alike ([`Conditions::alike`]); true when either is unknown.
fn waves_alike(a: f64, b: f64) -> bool {
    !(a.is_finite() && b.is_finite())
        || (a - b).abs() <= WAVE_DIFFERENCE_M
        || a.max(b) <= WAVE_RATIO * a.min(b)
}

/// Running mean and variance of a reading: a plain mean until the average spans its time
/// constant, then exponential over it (the weight of a sample is `max(dt / tau, 1 / n)`).
/// The one kernel of [`WaveMotion`]'s heave acceleration and velocity and of
/// [`WavePhase`]'s heave and pitch.
#[derive(Debug, Clone, Copy, PartialEq)]
struct RunningStats {
    mean: f64,
    variance: f64,
    samples: u32,
}

impl RunningStats {
    const fn new() -> Self {
        Self {
            mean: 0.0,
            variance: 0.0,
            samples: 0,
        }
    }

    /// Starts again from one sample `x`: its mean `x`, no variance.
    fn start(&mut self, x: f64) {
        *self = Self {
            mean: x,
            variance: 0.0,
            samples: 1,
        };
    }

    /// Adds `x`, `dt` s after the last sample, averaging over `tau` s.
    fn add(&mut self, x: f64, dt: f64, tau: f64) {
        self.samples = self.samples.saturating_add(1);
        let alpha = (dt / tau).max(1.0 / f64::from(self.samples));
        let d = x - self.mean;
        self.mean += alpha * d;
        self.variance = (1.0 - alpha) * (self.variance + alpha * d * d);
    }

    /// The standard deviation.
    fn sigma(&self) -> f64 {
        self.variance.max(0.0).sqrt()
    }
}

/// The waves as the IMU feels them: running mean and variance of the heave (free vertical)
/// acceleration `a` and the variance of the heave velocity `v`, `a` integrated with a leak
/// of [`HEAVE_LEAK_S`] (which removes the drift of the sensor's bias and noise and passes
/// periods up to 5 s within 1.5 %), all exponential over 15 s (a plain mean over the first
/// 15 s). For a sea of one frequency `w`, `sigma_v = w sigma_z` and `sigma_a = w^2 sigma_z`,
/// so the elevation's deviation is `sigma_v^2 / sigma_a` whatever the frequency (the
/// encounter frequency as the boat moves), and `Hs = 4 sigma_v^2 / sigma_a`; for a spread of
/// frequencies it is a little under (`m2^2 / m4 <= m0`). The sensor's white noise counts
/// little: integrated once, it weighs `sigma_n^2 dt tau / 2` in `sigma_v^2` (a 0.01 m/s2
/// noise sampled at 10 Hz reads as 0.01 m on flat water). Sans-IO: samples come in with their
/// times; one whose time is not newer than the last is ignored (the helm steps faster than
/// the IMU may sample).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WaveMotion {
    /// The heave acceleration's.
    acceleration: RunningStats,
    velocity: f64,
    /// The heave velocity's, counted from [`WAVE_SETTLE_S`] after the first sample.
    velocity_stats: RunningStats,
    last: f64,
    first: f64,
}

/// The leak of the heave velocity's integral, s.
pub const HEAVE_LEAK_S: f64 = 5.0;

impl Default for WaveMotion {
    fn default() -> Self {
        Self::new()
    }
}

impl WaveMotion {
    /// Nothing measured yet.
    pub const fn new() -> Self {
        Self {
            acceleration: RunningStats::new(),
            velocity: 0.0,
            velocity_stats: RunningStats::new(),
            last: f64::NAN,
            first: f64::NAN,
        }
    }

    /// One IMU sample at `time` with the heave acceleration `heave` (m/s2, up), if the IMU
    /// reports one; a sample without adds nothing.
    pub fn update(&mut self, time: f64, heave: Option<f64>) {
        let Some(a) = heave else {
            return;
        };
        if !(time.is_finite() && a.is_finite()) || time <= self.last {
            return;
        }
        if self.acceleration.samples == 0 {
            *self = Self {
                first: time,
                last: time,
                ..Self::new()
            };
            self.acceleration.start(a);
            return;
        }
        let dt = (time - self.last).clamp(0.0, WAVE_TIME_CONSTANT_S);
        self.acceleration.add(a, dt, WAVE_TIME_CONSTANT_S);
        // The free acceleration has no mean but the sensor's bias: the integral takes it
        // whole (a mean of the first samples, off by a part of a wave, would integrate into
        // an offset larger than the waves' velocity), the leak bounds what a bias adds, and
        // the velocity's deviation is taken about its own mean.
        self.velocity = self.velocity * (-dt / HEAVE_LEAK_S).exp() + a * dt;
        if time - self.first >= WAVE_SETTLE_S {
            self.velocity_stats
                .add(self.velocity, dt, WAVE_TIME_CONSTANT_S);
        }
        self.last = time;
    }

    /// The significant wave height at `now`, m: NaN before [`WAVE_SETTLE_S`] and then
    /// [`WAVE_WARM_UP_S`] of samples,
    /// or when the last sample is older than [`WAVE_STALE_S`] (the IMU silent, or sending
    /// no heave).
    pub fn wave_height(&self, now: f64) -> f64 {
        if self.acceleration.samples == 0
            || self.last - self.first < WAVE_SETTLE_S + WAVE_WARM_UP_S
            || now - self.last > WAVE_STALE_S
        {
            return f64::NAN;
        }
        let sigma_a = self.acceleration.sigma();
        if sigma_a <= 0.0 {
            return 0.0;
        }
        4.0 * self.velocity_stats.variance.max(0.0) / sigma_a
    }
}

/// Time constant of the wave phase's running means and deviations, s.
const PHASE_TIME_CONSTANT_S: f64 = 10.0;
/// The phase is known after this long of samples of both pitch and heave, s (a few waves).
const PHASE_WARM_UP_S: f64 = 5.0;
/// A reading older than this says nothing of the wave under the hull now, s (a third of a
/// short chop's encounter period).
const PHASE_STALE_S: f64 = 0.3;
/// Below this deviation of the heave acceleration the water is flat, m/s2 (five times the
/// simulated IMU's noise, 0.01; a 2 cm sea at 1 s reads 0.2).
const HEAVE_FLOOR: f64 = 0.05;
/// Below this deviation of the pitch the water is flat, deg (the simulated IMU's noise is
/// 0.3; a 0.25 m swell at 3 s reads 1.5).
const PITCH_FLOOR_DEG: f64 = 0.6;

/// The wave under the hull now, as the IMU feels it, each reading in its own deviations
/// (dimensionless, about +-1.4 on a regular sea): what a procedure needs to time a turn.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WaveReading {
    /// The elevation: the heave acceleration's deviation from its mean, sign reversed (a
    /// point riding a wave accelerates down under a crest): positive on a crest. NaN when
    /// unknown.
    pub elevation: f64,
    /// The bow's pitch from its mean, positive bow up: heading into the waves, positive as
    /// the boat climbs to a crest, negative once it is past it. NaN when unknown.
    pub slope: f64,
}

impl WaveReading {
    /// Nothing known of the waves (no IMU, or not yet settled): NaN in both.
    pub const UNKNOWN: WaveReading = WaveReading {
        elevation: f64::NAN,
        slope: f64::NAN,
    };

    /// Whether both readings are known.
    pub fn is_known(&self) -> bool {
        self.elevation.is_finite() && self.slope.is_finite()
    }

    /// The phase of the encounter, degrees in `[0, 360)`, heading into the waves: 0 on a
    /// crest, 90 half way down its back (bow pitching down), 180 in the trough, 270 climbing
    /// the next; NaN when unknown. For a wave from ahead, `z = A cos(w t)` under the hull and
    /// the slope along the bow is `-k A sin(w t)`, so the phase `w t` is
    /// `atan2(-slope, elevation)` in deviations.
    pub fn phase_deg(&self) -> f64 {
        if !self.is_known() {
            return f64::NAN;
        }
        sailing::wrap_360((-self.slope).atan2(self.elevation).to_degrees())
    }

    /// The size of the wave under the hull, in deviations: `sqrt(elevation^2 + slope^2)`,
    /// about 1.4 on a regular sea, smaller in a lull between groups; NaN when unknown.
    pub fn envelope(&self) -> f64 {
        self.elevation.hypot(self.slope)
    }
}

/// Running mean and deviation of one IMU reading, exponential over
/// [`PHASE_TIME_CONSTANT_S`] (a plain mean at first), with the time of its first and last
/// samples.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Deviation {
    stats: RunningStats,
    value: f64,
    first: f64,
    last: f64,
}

impl Deviation {
    const fn new() -> Self {
        Self {
            stats: RunningStats::new(),
            value: f64::NAN,
            first: f64::NAN,
            last: f64::NAN,
        }
    }

    fn update(&mut self, time: f64, x: f64) {
        if !(time.is_finite() && x.is_finite()) || time <= self.last {
            return;
        }
        if self.stats.samples == 0 {
            *self = Self {
                value: x,
                first: time,
                last: time,
                ..Self::new()
            };
            self.stats.start(x);
            return;
        }
        let dt = (time - self.last).clamp(0.0, PHASE_TIME_CONSTANT_S);
        self.stats.add(x, dt, PHASE_TIME_CONSTANT_S);
        self.value = x;
        self.last = time;
    }

    /// The last sample in deviations from the mean, NaN when not settled, stale or flat
    /// (the deviation under `floor`, the sensor's noise).
    fn normalised(&self, now: f64, floor: f64) -> f64 {
        let sigma = self.stats.sigma();
        if self.stats.samples == 0
            || self.last - self.first < PHASE_WARM_UP_S
            || now - self.last > PHASE_STALE_S
            || sigma <= floor.max(0.0)
        {
            return f64::NAN;
        }
        (self.value - self.stats.mean) / sigma
    }
}

/// The wave phase from the IMU's pitch and heave acceleration ([`WaveReading`]). Sans-IO:
/// samples come in with their times; one not newer than the last of its kind is ignored.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WavePhase {
    heave: Deviation,
    pitch: Deviation,
}

impl Default for WavePhase {
    fn default() -> Self {
        Self::new()
    }
}

impl WavePhase {
    /// Nothing measured yet.
    pub const fn new() -> Self {
        Self {
            heave: Deviation::new(),
            pitch: Deviation::new(),
        }
    }

    /// One IMU sample at `time`: the pitch, deg bow up, and the heave acceleration, m/s2 up
    /// (`None`: the IMU reports none); a non-finite value adds nothing.
    pub fn update(&mut self, time: f64, pitch: f64, heave: Option<f64>) {
        self.pitch.update(time, pitch);
        if let Some(a) = heave {
            self.heave.update(time, a);
        }
    }

    /// The wave under the hull at `now` ([`WaveReading::UNKNOWN`] until both readings have
    /// [`PHASE_WARM_UP_S`] of samples, when either is older than [`PHASE_STALE_S`], or on
    /// flat water: deviations within the sensor's noise, [`HEAVE_FLOOR`] and
    /// [`PITCH_FLOOR_DEG`]).
    pub fn reading(&self, now: f64) -> WaveReading {
        let elevation = -self.heave.normalised(now, HEAVE_FLOOR);
        let slope = self.pitch.normalised(now, PITCH_FLOOR_DEG);
        if elevation.is_finite() && slope.is_finite() {
            WaveReading { elevation, slope }
        } else {
            WaveReading::UNKNOWN
        }
    }
}

/// Running mean and variance of the speed (exponential, `TIME_CONSTANT_S`, 10 s).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SeaState {
    mean: f64,
    variance: f64,
    last: f64,
}

impl Default for SeaState {
    fn default() -> Self {
        Self::new()
    }
}

impl SeaState {
    /// Nothing measured yet.
    pub const fn new() -> Self {
        Self {
            mean: f64::NAN,
            variance: 0.0,
            last: f64::NAN,
        }
    }

    /// One step at `time` with the boat at `speed`.
    pub fn update(&mut self, time: f64, speed: f64) {
        if !(time.is_finite() && speed.is_finite()) {
            return;
        }
        if self.mean.is_nan() {
            self.mean = speed;
            self.variance = 0.0;
        } else {
            let dt = (time - self.last).clamp(0.0, TIME_CONSTANT_S);
            let a = dt / TIME_CONSTANT_S;
            let d = speed - self.mean;
            self.mean += a * d;
            self.variance = (1.0 - a) * (self.variance + a * d * d);
        }
        self.last = time;
    }

    /// The conditions measured so far (NaN speed before any step), with the wave height
    /// `waves` gives (NaN: unknown).
    pub fn conditions(&self, wave_height: f64) -> Conditions {
        Conditions {
            speed: self.mean,
            sea: self.variance.max(0.0).sqrt(),
            wave_height,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn measure(speed: impl Fn(f64) -> f64) -> Conditions {
        let mut s = SeaState::new();
        for i in 0..600 {
            let t = 0.1 * f64::from(i);
            s.update(t, speed(t));
        }
        s.conditions(f64::NAN)
    }

    #[test]
    fn a_chop_shows_in_the_speed() {
        let flat = measure(|_| 0.8);
        assert!(
            (flat.speed - 0.8).abs() < 1e-9 && flat.sea < 1e-9,
            "{flat:?}"
        );
        // Surging 0.15 m/s either way on 1.3 s waves: a standard deviation of about 0.1.
        let chop = measure(|t| 0.7 + 0.15 * (t * std::f64::consts::TAU / 1.3).sin());
        assert!((chop.speed - 0.7).abs() < 0.02, "{chop:?}");
        assert!((0.08..0.13).contains(&chop.sea), "{chop:?}");
        // Alike by speed: within 1.5x, whatever the oscillation.
        assert!(flat.alike(&chop));
        assert!(chop.alike(&measure(|t| 0.8 + 0.1 * (t * 4.0).sin())));
        assert!(!chop.alike(&measure(|t| 0.3 + 0.15 * (t * 4.0).sin())));
        assert!(!flat.alike(&measure(|_| 0.4)));
    }

    #[test]
    fn unknown_conditions_are_like_nothing() {
        let unknown = SeaState::new().conditions(f64::NAN);
        assert!(unknown.speed.is_nan());
        assert!(!unknown.alike(&unknown));
        let flat = measure(|_| 0.8);
        assert!(flat.alike(&flat) && !flat.alike(&unknown));
        let stopped = Conditions::of_speed(0.0);
        assert!(stopped.alike(&stopped));
    }

    #[test]
    fn the_heave_gives_the_height_of_one_sine_at_any_encounter_frequency() {
        // Hs 0.2 m (sigma_z 0.05 m) at 1.3 s and, as the boat sails into it, at 0.9 s:
        // the acceleration is w^2 larger, the estimate the same, within 10 % (sampled at
        // 10 Hz, the sum reads the integral 1 % high at 0.9 s).
        for period in [1.3, 0.9, 4.0] {
            let w = std::f64::consts::TAU / period;
            let mut m = WaveMotion::new();
            for i in 0..1200 {
                let t = 0.1 * f64::from(i);
                let a = -w * w * 0.05 * std::f64::consts::SQRT_2 * (w * t).cos();
                m.update(t, Some(a));
            }
            let hs = m.wave_height(119.9);
            assert!((hs - 0.2).abs() < 0.02, "{period} s: {hs}");
        }
    }

    #[test]
    fn no_heave_is_an_unknown_sea_never_a_calm_one() {
        let mut m = WaveMotion::new();
        assert!(m.wave_height(0.0).is_nan());
        for i in 0..100 {
            m.update(0.1 * f64::from(i), None);
        }
        assert!(m.wave_height(10.0).is_nan());
        // Measured, then the IMU falls silent: unknown after 2 s.
        for i in 0..200 {
            m.update(0.1 * f64::from(i), Some(0.0));
        }
        assert_eq!(m.wave_height(19.9), 0.0);
        assert!(m.wave_height(22.5).is_nan());
        // A repeated sample (the helm stepping faster than the IMU) counts once.
        let before = m;
        m.update(19.9, Some(5.0));
        assert_eq!(m, before);
    }

    #[test]
    fn seas_are_alike_within_a_ratio_or_a_few_centimetres_and_unknown_ones_do_not_differ() {
        let at = |h: f64| Conditions {
            wave_height: h,
            ..Conditions::of_speed(0.8)
        };
        assert!(at(0.18).alike(&at(0.14)));
        assert!(at(0.0).alike(&at(0.05)));
        assert!(!at(0.02).alike(&at(0.15)));
        assert!(!at(0.08).alike(&at(0.2)));
        assert!(at(f64::NAN).alike(&at(0.2)) && at(0.2).alike(&at(f64::NAN)));
        // The speed still decides first.
        assert!(!at(0.18).alike(&Conditions {
            wave_height: 0.18,
            ..Conditions::of_speed(0.3)
        }));
    }

    /// The start-up transient is not read as a sea: on 0.06 m of waves begun at any phase
    /// the height stays unknown while the integral settles, and its first known values are
    /// no more than 30 % high (before the settling, 0.10-0.34 m on the shipped shifty day).
    #[test]
    fn the_first_heights_known_are_not_the_integrals_start_up() {
        let (hs, period) = (0.06, 1.0);
        let w = std::f64::consts::TAU / period;
        let amplitude = hs / 4.0 * std::f64::consts::SQRT_2;
        for k in 0..8 {
            let phase = std::f64::consts::TAU * f64::from(k) / 8.0;
            let mut m = WaveMotion::new();
            let mut first_known = None;
            for i in 0..400 {
                let t = 0.1 * f64::from(i);
                m.update(t, Some(-w * w * amplitude * (w * t + phase).cos()));
                let h = m.wave_height(t);
                if t < WAVE_SETTLE_S + WAVE_WARM_UP_S - 0.2 {
                    assert!(h.is_nan(), "phase {phase}: {h} at {t} s");
                } else if !h.is_nan() {
                    first_known.get_or_insert(t);
                    assert!(h < 1.3 * hs, "phase {phase}: {h} m at {t} s");
                }
            }
            assert!(first_known.is_some_and(|t| t < 17.0), "phase {phase}");
        }
    }
    /// A regular head sea: the heave acceleration and the pitch of a wave from ahead, as
    /// the simulated IMU gives them (`drivers::sim::waves::Waves::surface_at`).
    fn head_sea(t: f64, period: f64) -> (f64, f64) {
        let w = std::f64::consts::TAU / period;
        let (a, k) = (0.05, w * w / 9.81);
        // z = a cos(w t): the acceleration -w^2 z, the slope along the bow -k a sin(w t).
        let pitch = (-k * a * (w * t).sin()).atan().to_degrees();
        (pitch, -w * w * a * (w * t).cos())
    }

    #[test]
    fn the_phase_of_a_head_sea_is_its_encounter_phase() {
        let period = 1.3;
        let mut m = WavePhase::new();
        for i in 0..400 {
            let t = 0.05 * f64::from(i);
            let (pitch, heave) = head_sea(t, period);
            m.update(t, pitch, Some(heave));
            let r = m.reading(t);
            if t < PHASE_WARM_UP_S {
                assert!(!r.is_known(), "{t}: {r:?}");
                continue;
            }
            let expected = sailing::wrap_360((t / period * 360.0) % 360.0);
            let error = sailing::wrap_180(r.phase_deg() - expected).abs();
            assert!(error < 10.0, "{t} s: {} against {expected}", r.phase_deg());
            assert!(
                (r.envelope() - std::f64::consts::SQRT_2).abs() < 0.15,
                "{r:?}"
            );
        }
        // On a crest the elevation is high; half way down its back the bow points down.
        let crest = 16.0 * period;
        m.update(
            crest,
            head_sea(crest, period).0,
            Some(head_sea(crest, period).1),
        );
        assert!(m.reading(crest).elevation > 1.2);
        let back = crest + 0.25 * period;
        m.update(
            back,
            head_sea(back, period).0,
            Some(head_sea(back, period).1),
        );
        assert!(m.reading(back).slope < -1.2);
    }

    #[test]
    fn no_imu_or_a_silent_one_is_an_unknown_phase() {
        let mut m = WavePhase::new();
        assert!(m.reading(0.0).phase_deg().is_nan());
        // Pitch alone (no heave from the IMU): unknown.
        for i in 0..200 {
            let t = 0.05 * f64::from(i);
            m.update(t, head_sea(t, 1.3).0, None);
        }
        assert!(!m.reading(9.95).is_known());
        for i in 200..400 {
            let t = 0.05 * f64::from(i);
            let (p, h) = head_sea(t, 1.3);
            m.update(t, p, Some(h));
        }
        assert!(m.reading(19.95).is_known());
        // Silent for more than 0.3 s: unknown again.
        assert!(!m.reading(20.5).is_known());
        // Flat water (the sensor's noise only) is no phase either.
        let mut flat = WavePhase::new();
        for i in 0..400 {
            let noise = if i % 2 == 0 { 1.0 } else { -1.0 };
            flat.update(0.05 * f64::from(i), 0.3 * noise, Some(0.01 * noise));
        }
        assert!(!flat.reading(19.95).is_known());
    }
}
