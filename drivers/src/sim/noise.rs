//! Random numbers for the simulator: one portable generator per subsystem, Gaussian samples
//! and the Ornstein-Uhlenbeck process used for gusts, wind shifts and correlated GPS error.

use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// The random streams of the simulator, one per subsystem, so that adding a draw in one
/// (say, the GPS) does not change the weather of the same seed.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Stream {
    /// Gusts and shifts.
    Weather = 1,
    /// Wave phases and directions.
    Waves = 2,
    /// GPS noise, jumps and dropouts.
    Gps = 3,
    /// IMU noise.
    Imu = 4,
    /// Vane noise.
    Vane = 5,
    /// Battery monitor noise.
    Battery = 6,
    /// Camera noise.
    Camera = 7,
    /// Noise of the IMU's pitch and heave acceleration: a stream of its own, added after the
    /// others, so that the heading, rate and roll noise (and every other stream) of a seed
    /// are what they were before the IMU reported the sea.
    ImuMotion = 8,
}

/// A generator for one subsystem of a run seeded with `seed`.
pub fn stream_rng(seed: u64, stream: Stream) -> ChaCha8Rng {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    rng.set_stream(stream as u64);
    rng
}

/// A uniform sample in `[0, 1)`.
pub fn uniform(rng: &mut ChaCha8Rng) -> f64 {
    rng.random::<f64>()
}

/// A standard normal sample (Box-Muller, one of the pair).
pub fn gaussian(rng: &mut ChaCha8Rng) -> f64 {
    GaussianDraw::take(rng).value()
}

/// The two uniform draws of one [`gaussian`] sample, taken now and turned into the sample
/// later (or never): the same bits as `gaussian` of the same stream, without its logarithm
/// and cosine until they are asked for.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct GaussianDraw {
    /// `1 - u`, in (0, 1], so the logarithm is finite.
    u1: f64,
    u2: f64,
}

impl GaussianDraw {
    /// Draws the pair from `rng` (two uniform samples, as [`gaussian`] does).
    pub fn take(rng: &mut ChaCha8Rng) -> Self {
        let u1 = 1.0 - uniform(rng);
        let u2 = uniform(rng);
        Self { u1, u2 }
    }

    /// The standard normal sample (Box-Muller, one of the pair).
    pub fn value(&self) -> f64 {
        (-2.0 * self.u1.ln()).sqrt() * (std::f64::consts::TAU * self.u2).cos()
    }
}

/// An Ornstein-Uhlenbeck process: a mean-reverting random walk with a stationary standard
/// deviation `sigma` and a correlation time `tau`, updated exactly for any step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OrnsteinUhlenbeck {
    /// Current value (zero mean).
    pub value: f64,
    /// The last step's `(dt, tau)` (by their bits) and its `e^(-dt / tau)` and
    /// `sqrt(1 - e^(-2 dt / tau))`: every caller steps with the same `dt` and `tau`, so the
    /// exponential and the root are computed once, the same bits as computed each time.
    memo: Option<((u64, u64), f64, f64)>,
}

impl OrnsteinUhlenbeck {
    /// A process started at a draw from its stationary distribution.
    pub fn new(sigma: f64, rng: &mut ChaCha8Rng) -> Self {
        Self {
            value: sigma * gaussian(rng),
            memo: None,
        }
    }

    /// Advances by `dt` seconds; `tau <= 0` makes it white noise of deviation `sigma`.
    pub fn step(&mut self, sigma: f64, tau: f64, dt: f64, rng: &mut ChaCha8Rng) -> f64 {
        let n = gaussian(rng);
        if tau <= 0.0 {
            self.value = sigma * n;
        } else {
            let key = (dt.to_bits(), tau.to_bits());
            let (decay, root) = match self.memo {
                Some((k, decay, root)) if k == key => (decay, root),
                _ => {
                    let decay = (-dt / tau).exp();
                    let root = (1.0 - decay * decay).sqrt();
                    self.memo = Some((key, decay, root));
                    (decay, root)
                }
            };
            self.value = self.value * decay + sigma * root * n;
        }
        self.value
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn gaussian_has_unit_variance() {
        let mut rng = stream_rng(7, Stream::Weather);
        let n = 20_000;
        let xs: Vec<f64> = (0..n).map(|_| gaussian(&mut rng)).collect();
        let mean = xs.iter().sum::<f64>() / n as f64;
        let var = xs.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / n as f64;
        assert!(mean.abs() < 0.03, "{mean}");
        assert!((var - 1.0).abs() < 0.05, "{var}");
    }

    #[test]
    fn a_draw_turned_into_a_sample_later_is_the_gaussian_bit_for_bit() {
        let (mut a, mut b) = (stream_rng(5, Stream::Imu), stream_rng(5, Stream::Imu));
        let draws: Vec<GaussianDraw> = (0..1000).map(|_| GaussianDraw::take(&mut a)).collect();
        for d in draws {
            assert_eq!(d.value().to_bits(), gaussian(&mut b).to_bits());
        }
        // Both streams moved on alike.
        assert_eq!(uniform(&mut a).to_bits(), uniform(&mut b).to_bits());
    }

    #[test]
    fn the_remembered_decay_is_the_computed_one_for_every_step() {
        // The same draws through a process that steps with changing dt and tau (the memo
        // misses, then hits) and through the formula computed afresh each time.
        let (mut a, mut b) = (
            stream_rng(9, Stream::Weather),
            stream_rng(9, Stream::Weather),
        );
        let mut p = OrnsteinUhlenbeck::new(1.0, &mut a);
        let mut value = gaussian(&mut b);
        for i in 0..300 {
            let (dt, tau): (f64, f64) = if i % 50 < 25 { (0.1, 5.0) } else { (0.2, 30.0) };
            let n = gaussian(&mut b);
            let decay = (-dt / tau).exp();
            value = value * decay + 1.3 * (1.0 - decay * decay).sqrt() * n;
            assert_eq!(
                p.step(1.3, tau, dt, &mut a).to_bits(),
                value.to_bits(),
                "{i}"
            );
        }
    }

    #[test]
    fn streams_differ_and_repeat() {
        let a = uniform(&mut stream_rng(1, Stream::Gps));
        let b = uniform(&mut stream_rng(1, Stream::Imu));
        assert_ne!(a, b);
        assert_eq!(a, uniform(&mut stream_rng(1, Stream::Gps)));
    }

    #[test]
    fn ou_keeps_its_deviation_and_correlation() {
        let mut rng = stream_rng(3, Stream::Weather);
        let mut p = OrnsteinUhlenbeck::new(2.0, &mut rng);
        let xs: Vec<f64> = (0..50_000)
            .map(|_| p.step(2.0, 5.0, 0.1, &mut rng))
            .collect();
        let var = xs.iter().map(|x| x * x).sum::<f64>() / xs.len() as f64;
        assert!((var.sqrt() - 2.0).abs() < 0.25, "{}", var.sqrt());
        // Lag of one time constant (50 steps): correlation about e^-1.
        let lag = 50;
        let cov = xs.windows(lag + 1).map(|w| w[0] * w[lag]).sum::<f64>() / xs.len() as f64;
        let rho = cov / var;
        assert!((rho - (-1f64).exp()).abs() < 0.12, "{rho}");
    }
}
