//! Waves: a sum of a few deep-water sinusoidal components of random phase, their horizontal
//! orbital velocity at any point and depth, and their height for the added resistance.
//!
//! A component of amplitude `a` and angular frequency `w` has the wavenumber `k = w^2 / g`
//! (deep water) and a horizontal orbital velocity of amplitude `a w e^(-k z)` at depth `z`,
//! along its direction of travel. With `n` equal components the significant height is
//! `Hs = 4 sqrt(n a^2 / 2)`, so the RMS orbital speed at the surface is `pi Hs / (2 T)` and
//! its peaks reach about `pi Hs / T`.

use super::noise::{Stream, stream_rng, uniform};
use super::scenario::WavesConfig;
use super::weather::Schedule;

/// Gravity, m/s2.
pub const G: f64 = 9.81;

/// Relative periods of the components: spread about the peak period.
const PERIOD_FACTORS: [f64; 8] = [1.0, 0.86, 1.17, 0.93, 1.08, 0.8, 1.25, 0.97];

#[derive(Debug, Clone, Copy, PartialEq)]
struct Component {
    /// Unit vector of travel (east, north).
    dir: (f64, f64),
    period_factor: f64,
    phase: f64,
    /// Angular frequency now, rad/s.
    omega: f64,
    /// Wavenumber now, rad/m.
    k: f64,
    /// The field's amplitude times `omega` now (the orbital speed's amplitude at the surface),
    /// kept by [`Waves::advance`]: the product the orbital velocities multiply their cosine
    /// by, the same bits as `amplitude * omega` computed there.
    amp_omega: f64,
    /// `e^(-k z)` at the cached depths.
    decay: [f64; DEPTH_CACHE],
}

/// How many depths keep their decay factors cached.
const DEPTH_CACHE: usize = 4;

/// The wave field.
#[derive(Debug, Clone)]
pub struct Waves {
    components: Vec<Component>,
    height: Schedule,
    period: Schedule,
    amplitude: f64,
    omega: f64,
    /// Unit vector of the mean travel (east, north).
    travel: (f64, f64),
    /// Depths whose decay factors are cached (NaN: unused slot).
    depths: [f64; DEPTH_CACHE],
    /// `sqrt(n / 2)` of the `n` components, which the significant height and the amplitude
    /// relate by (computed once: the same bits every step).
    root_half_n: f64,
}

/// The sea at one point of the hull at one instant.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct OrbitalVelocity {
    /// East, m/s.
    pub east: f64,
    /// North, m/s.
    pub north: f64,
}

/// The water surface under the hull at one instant, as the IMU feels it (a sensor's view:
/// the hull's dynamics never read it).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct SurfaceMotion {
    /// Elevation of the surface above its mean, m.
    pub elevation: f64,
    /// Slope of the surface along the bow, rise per metre forward (positive: the bow lifted).
    pub slope: f64,
    /// Vertical acceleration of a point riding the surface at the boat's velocity (each
    /// component seen at its encounter frequency), m/s2, positive up.
    pub vertical_acceleration: f64,
}

/// The most components a wave field has (`weather.waves.components` is validated against
/// it, [`Waves::new`] clamps to it, and a [`SurfaceSnapshot`] holds that many).
pub const MAX_COMPONENTS: usize = 8;

/// One component of a [`SurfaceSnapshot`].
#[derive(Debug, Clone, Copy, PartialEq, Default)]
struct SnapshotComponent {
    dir: (f64, f64),
    phase: f64,
    omega: f64,
    k: f64,
}

/// The wave field at one instant ([`Waves::snapshot`]): what the surface under the hull was
/// then, to be evaluated when (and if) it is asked for.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SurfaceSnapshot {
    amplitude: f64,
    /// Components in use (none when the sea is flat).
    len: usize,
    components: [SnapshotComponent; MAX_COMPONENTS],
}

impl SurfaceSnapshot {
    /// The surface at `(x, y)` (m east, north) under a hull whose bow points along the unit
    /// vector `bow` (east, north) and which moves over the ground at `velocity` (m/s east,
    /// north). A component `a cos(k d.p - phase)` gives the elevation, its slope
    /// `-a k (d.bow) sin(..)` along the bow, and, seen from the moving hull at the encounter
    /// frequency `w_e = w - k d.velocity`, the vertical acceleration `-a w_e^2 cos(..)` (the
    /// hull's own acceleration neglected).
    pub fn surface_at(
        &self,
        x: f64,
        y: f64,
        bow: (f64, f64),
        velocity: (f64, f64),
    ) -> SurfaceMotion {
        let mut out = SurfaceMotion::default();
        if self.amplitude <= 0.0 {
            return out;
        }
        for c in self.components.iter().take(self.len) {
            let theta = c.k * (c.dir.0 * x + c.dir.1 * y) - c.phase;
            let (sin, cos) = theta.sin_cos();
            let encounter = c.omega - c.k * (c.dir.0 * velocity.0 + c.dir.1 * velocity.1);
            out.elevation += self.amplitude * cos;
            out.slope -= self.amplitude * c.k * (c.dir.0 * bow.0 + c.dir.1 * bow.1) * sin;
            out.vertical_acceleration -= self.amplitude * encounter * encounter * cos;
        }
        out
    }
}

impl Waves {
    /// The waves of a scenario; `wind_from` is used when the waves have no direction of their own.
    pub fn new(
        config: &WavesConfig,
        keyframes: &[super::scenario::Keyframe],
        wind_from: f64,
        seed: u64,
    ) -> Self {
        let mut rng = stream_rng(seed, Stream::Waves);
        let from = config.direction.unwrap_or(wind_from);
        let n = (config.components as usize).clamp(1, MAX_COMPONENTS);
        let components = (0..n)
            .map(|i| {
                let off = if n == 1 {
                    0.0
                } else {
                    config.spread * (2.0 * uniform(&mut rng) - 1.0)
                };
                // Travel is away from where the waves come from.
                let towards = (from + 180.0 + off).to_radians();
                Component {
                    dir: (towards.sin(), towards.cos()),
                    period_factor: PERIOD_FACTORS[i],
                    phase: uniform(&mut rng) * std::f64::consts::TAU,
                    omega: 0.0,
                    k: 0.0,
                    amp_omega: 0.0,
                    decay: [1.0; DEPTH_CACHE],
                }
            })
            .collect();
        let height = Schedule::new(
            config.height,
            keyframes
                .iter()
                .filter_map(|k| k.wave_height.map(|h| (k.time, h))),
        );
        let period = Schedule::new(
            config.period,
            keyframes
                .iter()
                .filter_map(|k| k.wave_period.map(|p| (k.time, p))),
        );
        let towards = (from + 180.0).to_radians();
        let mut w = Self {
            components,
            height,
            period,
            amplitude: 0.0,
            omega: 0.0,
            travel: (towards.sin(), towards.cos()),
            depths: [f64::NAN; DEPTH_CACHE],
            root_half_n: (n as f64 / 2.0).sqrt(),
        };
        w.advance(0.0, 0.0);
        w
    }

    /// Caches the decay factors of up to four depths that will be asked for at every step
    /// (the hull's, keel's and rudder's), so that [`Waves::orbital_velocities_at`] need not
    /// compute exponentials for them.
    pub fn cache_depths(&mut self, depths: &[f64]) {
        for (slot, d) in self.depths.iter_mut().zip(depths) {
            *slot = *d;
        }
        self.update_decay();
    }

    fn update_decay(&mut self) {
        for c in &mut self.components {
            for (f, d) in c.decay.iter_mut().zip(&self.depths) {
                *f = if d.is_nan() { 1.0 } else { (-c.k * d).exp() };
            }
        }
    }

    /// Moves the field on by `dt` to time `t`: phases advance at each component's frequency, so
    /// a scripted change of period never makes the sea jump.
    pub fn advance(&mut self, t: f64, dt: f64) {
        let hs = self.height.at(t);
        let period = self.period.at(t).max(0.1);
        self.amplitude = hs / (4.0 * self.root_half_n);
        let omega = std::f64::consts::TAU / period;
        if omega != self.omega {
            self.omega = omega;
            for c in &mut self.components {
                c.omega = omega / c.period_factor;
                c.k = c.omega * c.omega / G;
            }
            self.update_decay();
        }
        let amplitude = self.amplitude;
        for c in &mut self.components {
            c.amp_omega = amplitude * c.omega;
            c.phase += c.omega * dt;
            if c.phase > std::f64::consts::TAU {
                c.phase -= std::f64::consts::TAU;
            }
        }
    }

    /// Unit vector (east, north) of the waves' mean travel.
    pub fn travel(&self) -> (f64, f64) {
        self.travel
    }

    /// Whether there are waves at all now.
    pub fn is_flat(&self) -> bool {
        self.amplitude <= 0.0
    }

    /// The significant height now, m.
    pub fn height(&self) -> f64 {
        self.amplitude * 4.0 * self.root_half_n
    }

    /// The surface at `(x, y)` (m east, north) under a hull whose bow points along the unit
    /// vector `bow` (east, north) and which moves over the ground at `velocity` (m/s east,
    /// north): [`SurfaceSnapshot::surface_at`] of the field now. Reads the field only.
    pub fn surface_at(
        &self,
        x: f64,
        y: f64,
        bow: (f64, f64),
        velocity: (f64, f64),
    ) -> SurfaceMotion {
        self.snapshot().surface_at(x, y, bow, velocity)
    }

    /// The field's state now, as much of it as [`Waves::surface_at`] reads: a sensor that
    /// samples now can evaluate the surface later (only if it is read), the same bits.
    pub fn snapshot(&self) -> SurfaceSnapshot {
        let mut out = SurfaceSnapshot {
            amplitude: self.amplitude,
            len: 0,
            components: [SnapshotComponent::default(); MAX_COMPONENTS],
        };
        if self.is_flat() {
            return out;
        }
        for (slot, c) in out.components.iter_mut().zip(&self.components) {
            *slot = SnapshotComponent {
                dir: c.dir,
                phase: c.phase,
                omega: c.omega,
                k: c.k,
            };
            out.len += 1;
        }
        out
    }

    /// Horizontal orbital velocity at `(x, y)` (m east, north) and `depth` m below the surface:
    /// the per-point reference [`Waves::orbital_velocities_at`] is tested against, bit for bit
    /// (the hull asks for its four points in one pass).
    #[cfg(test)]
    pub fn orbital_velocity(&self, x: f64, y: f64, depth: f64) -> OrbitalVelocity {
        self.orbital_velocities(x, y, &[depth])[0]
    }

    /// Horizontal orbital velocities at `(x, y)` and several depths below it (one phase
    /// evaluation per component for all the depths): the reference of the tests, as
    /// [`Waves::orbital_velocity`].
    #[cfg(test)]
    pub fn orbital_velocities<const N: usize>(
        &self,
        x: f64,
        y: f64,
        depths: &[f64; N],
    ) -> [OrbitalVelocity; N] {
        let mut out = [OrbitalVelocity::default(); N];
        if self.is_flat() {
            return out;
        }
        // Cached slot of each depth, if any.
        let mut slots = [usize::MAX; N];
        for (slot, d) in slots.iter_mut().zip(depths) {
            if let Some(i) = self.depths.iter().position(|c| c == d) {
                *slot = i;
            }
        }
        for c in &self.components {
            let u = c.amp_omega * (c.k * (c.dir.0 * x + c.dir.1 * y) - c.phase).cos();
            for ((v, depth), slot) in out.iter_mut().zip(depths).zip(&slots) {
                let decay = match c.decay.get(*slot) {
                    Some(f) => *f,
                    None => (-c.k * depth).exp(),
                };
                let s = u * decay;
                v.east += s * c.dir.0;
                v.north += s * c.dir.1;
            }
        }
        out
    }

    /// Horizontal orbital velocities at several `(x, y, depth)` points in one pass over the
    /// components (the hull step's keel, bow, stern and rudder): each answer is the same, bit
    /// for bit, as the per-point formula (the tests' `orbital_velocities`) at its point and
    /// depth, and a point whose `x` and `y` have the same bits as the previous one's shares
    /// its phase evaluation (one cosine per component for both).
    pub fn orbital_velocities_at<const M: usize>(
        &self,
        points: &[(f64, f64, f64); M],
    ) -> [OrbitalVelocity; M] {
        let mut out = [OrbitalVelocity::default(); M];
        if self.is_flat() {
            return out;
        }
        // Cached slot of each depth, if any, and whether the point repeats the previous one.
        let mut slots = [usize::MAX; M];
        let mut repeats = [false; M];
        let mut previous: Option<(u64, u64)> = None;
        for ((slot, repeat), (x, y, d)) in slots.iter_mut().zip(&mut repeats).zip(points) {
            if let Some(i) = self.depths.iter().position(|c| c == d) {
                *slot = i;
            }
            let bits = (x.to_bits(), y.to_bits());
            *repeat = previous == Some(bits);
            previous = Some(bits);
        }
        for c in &self.components {
            let mut u = 0.0;
            for (((v, (x, y, depth)), slot), repeat) in
                out.iter_mut().zip(points).zip(&slots).zip(&repeats)
            {
                if !repeat {
                    u = c.amp_omega * (c.k * (c.dir.0 * x + c.dir.1 * y) - c.phase).cos();
                }
                let decay = match c.decay.get(*slot) {
                    Some(f) => *f,
                    None => (-c.k * depth).exp(),
                };
                let s = u * decay;
                v.east += s * c.dir.0;
                v.north += s * c.dir.1;
            }
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn waves(h: f64, t: f64) -> Waves {
        let c = WavesConfig {
            height: h,
            period: t,
            direction: Some(0.0),
            components: 3,
            spread: 0.0,
        };
        Waves::new(&c, &[], 90.0, 4)
    }

    #[test]
    fn cached_depths_give_the_same_velocities() {
        let mut w = waves(0.18, 1.3);
        w.advance(3.3, 0.02);
        let before = w.orbital_velocities(1.0, -2.0, &[0.1, 0.2]);
        w.cache_depths(&[0.2, 0.1]);
        let after = w.orbital_velocities(1.0, -2.0, &[0.1, 0.2]);
        for (a, b) in before.iter().zip(&after) {
            assert!((a.north - b.north).abs() < 1e-12 && (a.east - b.east).abs() < 1e-12);
        }
    }

    fn bits(v: &OrbitalVelocity) -> (u64, u64) {
        (v.east.to_bits(), v.north.to_bits())
    }

    #[test]
    fn the_hulls_points_in_one_pass_are_each_points_own_bit_for_bit() {
        let c = WavesConfig {
            height: 0.2,
            period: 1.4,
            direction: Some(30.0),
            components: 8,
            spread: 40.0,
        };
        let mut w = Waves::new(&c, &[], 0.0, 11);
        w.cache_depths(&[0.03, 0.2, 0.1]);
        for i in 0..500 {
            w.advance(f64::from(i) * 0.02, 0.02);
            let (x, y) = (f64::from(i) * 0.013 - 3.0, 7.0 - f64::from(i) * 0.021);
            let stern = (x - 0.3, y + 0.1);
            let points = [
                (x, y, 0.2),
                (x + 0.3, y - 0.1, 0.03),
                (stern.0, stern.1, 0.03),
                (stern.0, stern.1, 0.1),
                // An uncached depth, and a point that differs from the last in y only.
                (stern.0, stern.1 + 1e-9, 0.5),
            ];
            let fused = w.orbital_velocities_at(&points);
            for (v, (px, py, d)) in fused.iter().zip(&points) {
                assert_eq!(bits(v), bits(&w.orbital_velocity(*px, *py, *d)), "{i}");
            }
        }
        let flat = waves(0.0, 1.3);
        assert_eq!(
            flat.orbital_velocities_at(&[(1.0, 2.0, 0.1), (1.0, 2.0, 0.2)]),
            [OrbitalVelocity::default(); 2]
        );
    }

    #[test]
    fn a_snapshot_keeps_the_surface_of_its_instant() {
        let c = WavesConfig {
            height: 0.15,
            period: 1.2,
            direction: Some(200.0),
            components: 5,
            spread: 30.0,
        };
        let mut w = Waves::new(&c, &[], 0.0, 3);
        w.advance(1.0, 0.02);
        let (p, bow, vel) = ((2.0, -1.0), (0.6, 0.8), (0.3, 0.4));
        let now = w.surface_at(p.0, p.1, bow, vel);
        let snap = w.snapshot();
        w.advance(1.02, 0.02);
        let later = snap.surface_at(p.0, p.1, bow, vel);
        assert_eq!(now.slope.to_bits(), later.slope.to_bits());
        assert_eq!(
            now.vertical_acceleration.to_bits(),
            later.vertical_acceleration.to_bits()
        );
        assert_ne!(w.surface_at(p.0, p.1, bow, vel), now);
    }

    #[test]
    fn flat_water_has_no_orbital_velocity() {
        let w = waves(0.0, 1.3);
        assert_eq!(
            w.orbital_velocity(1.0, 2.0, 0.0),
            OrbitalVelocity::default()
        );
        assert!(w.is_flat());
    }

    #[test]
    fn orbital_speed_matches_pi_h_over_t_and_decays_with_depth() {
        let mut w = waves(0.18, 1.3);
        let (mut sum2, mut sum2_deep, mut peak) = (0.0, 0.0, 0.0f64);
        let n = 20_000;
        for i in 0..n {
            w.advance(i as f64 * 0.02, 0.02);
            let v = w.orbital_velocity(0.0, 0.0, 0.0);
            // Waves from the north travel south: velocity along north only.
            assert!(v.east.abs() < 1e-12);
            sum2 += v.north * v.north;
            let d = w.orbital_velocity(0.0, 0.0, 0.3);
            sum2_deep += d.north * d.north;
            peak = peak.max(v.north.abs());
        }
        let rms = (sum2 / n as f64).sqrt();
        let expected = std::f64::consts::PI * 0.18 / (2.0 * 1.3);
        assert!(
            (rms - expected).abs() < 0.1 * expected,
            "{rms} vs {expected}"
        );
        assert!(peak > 1.5 * expected, "{peak}");
        let rms_deep = (sum2_deep / n as f64).sqrt();
        // k at 1.3 s is about 2.4 /m: e^(-0.7) ~ 0.5 at 0.3 m.
        assert!(
            rms_deep < 0.6 * rms && rms_deep > 0.35 * rms,
            "{rms_deep} {rms}"
        );
        assert!((w.height() - 0.18).abs() < 1e-12);
    }

    #[test]
    fn the_surface_under_a_still_hull_has_the_height_and_its_acceleration_the_frequency() {
        // One component, 0.2 m, 1.3 s, from the north: at a still point the elevation's
        // deviation is Hs / 4 and the vertical acceleration is -w^2 times the elevation; the
        // slope along a bow facing north (into the waves) is -k times the elevation's
        // quadrature, so of deviation k Hs / 4.
        let c = WavesConfig {
            height: 0.2,
            period: 1.3,
            direction: Some(0.0),
            components: 1,
            spread: 0.0,
        };
        let mut w = Waves::new(&c, &[], 0.0, 9);
        let omega = std::f64::consts::TAU / 1.3;
        let k = omega * omega / G;
        let (mut z2, mut s2) = (0.0, 0.0);
        let n = 10_000;
        for i in 0..n {
            w.advance(i as f64 * 0.02, 0.02);
            let m = w.surface_at(0.5, -1.0, (0.0, 1.0), (0.0, 0.0));
            assert!((m.vertical_acceleration + omega * omega * m.elevation).abs() < 1e-9);
            z2 += m.elevation * m.elevation;
            s2 += m.slope * m.slope;
        }
        let (sz, ss) = ((z2 / n as f64).sqrt(), (s2 / n as f64).sqrt());
        assert!((sz - 0.05).abs() < 0.003, "{sz}");
        assert!((ss - k * 0.05).abs() < 0.003 * k, "{ss}");
        // Sailing into the waves at 1 m/s raises the encounter frequency: w + k.
        let m = w.surface_at(0.5, -1.0, (0.0, 1.0), (0.0, 1.0));
        let fast = omega + k;
        assert!((m.vertical_acceleration + fast * fast * m.elevation).abs() < 1e-9);
        // A bow across the waves feels no slope; flat water, nothing.
        assert!(w.surface_at(0.5, -1.0, (1.0, 0.0), (0.0, 0.0)).slope.abs() < 1e-12);
        let flat = waves(0.0, 1.3);
        assert_eq!(
            flat.surface_at(0.0, 0.0, (0.0, 1.0), (0.0, 1.0)),
            SurfaceMotion::default()
        );
    }
}
