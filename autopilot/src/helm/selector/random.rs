//! The random source the selector draws from.

/// A source of uniform numbers in `[0, 1)`.
///
/// Every [`rand::Rng`] is one, so a seeded generator can be passed in; tests use [`Scripted`]
/// to fix each draw.
pub trait UnitRandom {
    /// The next uniform number in `[0, 1)`.
    fn unit(&mut self) -> f64;
}

impl<R: rand::Rng + ?Sized> UnitRandom for R {
    fn unit(&mut self) -> f64 {
        // 53 random bits, the standard construction of a uniform double in [0, 1).
        (self.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }
}

/// A random source that replays a fixed list of draws, then repeats its last value.
///
/// Used where a test or a replay must say exactly what the exploration draws were.
#[derive(Debug, Clone, PartialEq)]
pub struct Scripted {
    draws: Vec<f64>,
    next: usize,
}

impl Scripted {
    /// A source replaying `draws` in order (each must lie in `[0, 1)`).
    pub fn new(draws: Vec<f64>) -> Self {
        Self { draws, next: 0 }
    }

    /// How many draws were taken so far.
    pub fn taken(&self) -> usize {
        self.next
    }
}

impl UnitRandom for Scripted {
    fn unit(&mut self) -> f64 {
        let v = self
            .draws
            .get(self.next)
            .or(self.draws.last())
            .copied()
            .unwrap_or(0.5);
        self.next += 1;
        v
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;

    #[test]
    fn seeded_generators_are_uniform_and_repeatable() {
        let mut a = rand::rngs::StdRng::seed_from_u64(7);
        let mut b = rand::rngs::StdRng::seed_from_u64(7);
        let mut sum = 0.0;
        for _ in 0..10_000 {
            let x = a.unit();
            assert_eq!(x, b.unit());
            assert!((0.0..1.0).contains(&x));
            sum += x;
        }
        assert!((sum / 10_000.0 - 0.5).abs() < 0.02);
    }

    #[test]
    fn scripted_replays_then_repeats() {
        let mut s = Scripted::new(vec![0.1, 0.9]);
        assert_eq!(s.unit(), 0.1);
        assert_eq!(s.unit(), 0.9);
        assert_eq!(s.unit(), 0.9);
        assert_eq!(s.taken(), 3);
    }
}
