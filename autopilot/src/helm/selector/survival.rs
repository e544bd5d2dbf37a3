//! Attempt times as survival data: a timeout is a right-censored observation.
//!
//! A success says "the tack took `d` seconds". A timeout says only "longer than `c`": once
//! the timeout has been raised above `c`, that attempt might have succeeded in the extra time,
//! so it is neither a success nor a failure at the new timeout. A stall (the boat detected in
//! irons) is a failure whatever the timeout. The weighted Kaplan-Meier estimator turns such
//! data into the probability of success within a timeout, the weights carrying the aging.

/// What one attempt showed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Outcome {
    /// Completed after the recorded time.
    Success,
    /// Timed out: only "longer than the recorded time" is known (right-censored).
    Censored,
    /// Given up as hopeless (in irons): it would not have completed.
    Stalled,
}

/// One attempt of a procedure.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Observation {
    /// Seconds the attempt ran: its duration, or its censoring time.
    pub time: f64,
    /// What it showed.
    pub outcome: Outcome,
    /// Its cost: seconds plus the distance made good lost, in seconds.
    pub cost: f64,
    /// Its weight in `(0, 1]`: 1 when recorded, multiplied by the discount at every order.
    pub weight: f64,
}

impl Observation {
    /// The time after which the procedure had not succeeded ("infinite" for a stall).
    fn horizon(&self) -> f64 {
        match self.outcome {
            Outcome::Stalled => f64::INFINITY,
            _ => self.time,
        }
    }
}

/// The weighted Kaplan-Meier survival `S(t)`: the probability that an attempt has not
/// succeeded after `t` seconds. Censored observations are at risk up to their time and then
/// leave the risk set without an event; stalls stay at risk forever.
///
/// Allocates nothing (the helm's step calls it): the distinct success times are visited in
/// increasing order by a scan for the next one, not sorted into a buffer.
pub fn survival(obs: &[Observation], t: f64) -> f64 {
    let mut s = 1.0;
    let mut after: Option<f64> = None;
    while let Some(d) = next_success_time(obs, t, after) {
        if let Some(f) = survival_factor(obs, d) {
            s *= f;
        }
        after = Some(d);
    }
    s
}

/// The Kaplan-Meier factor of the success time `d`: one minus the weight of the successes at
/// `d` over the weight at risk then; `None` when nothing is at risk.
fn survival_factor(obs: &[Observation], d: f64) -> Option<f64> {
    let at_risk: f64 = obs
        .iter()
        .filter(|o| o.horizon() >= d)
        .map(|o| o.weight)
        .sum();
    let events: f64 = obs
        .iter()
        .filter(|o| o.outcome == Outcome::Success && o.time == d)
        .map(|o| o.weight)
        .sum();
    (at_risk > 0.0).then(|| 1.0 - (events / at_risk).min(1.0))
}

/// The smallest success time no later than `t` and later than `after` (any when `None`).
fn next_success_time(obs: &[Observation], t: f64, after: Option<f64>) -> Option<f64> {
    obs.iter()
        .filter(|o| o.outcome == Outcome::Success && o.time <= t)
        .map(|o| o.time)
        .filter(|&d| after.is_none_or(|a| d > a))
        .fold(None, |best: Option<f64>, d| match best {
            Some(b) if b <= d => Some(b),
            _ => Some(d),
        })
}

/// Pseudo-counts of success and failure within `timeout`, for a Beta posterior.
///
/// Attempts whose outcome at `timeout` is known count as they are: successes no longer than
/// it, and failures (stalls, successes longer than it, timeouts at or beyond it). A timeout
/// shorter than `timeout` counts by the Kaplan-Meier chance that it would have succeeded in
/// the extra time, `1 - S(timeout) / S(c)`; when nothing observed beyond `c` informs that
/// chance, it counts for nothing.
pub fn success_counts(obs: &[Observation], timeout: f64) -> (f64, f64) {
    let mut succ = 0.0;
    let mut fail = 0.0;
    let s_t = survival(obs, timeout);
    for o in obs {
        match o.outcome {
            Outcome::Success if o.time <= timeout => succ += o.weight,
            Outcome::Success | Outcome::Stalled => fail += o.weight,
            Outcome::Censored if o.time >= timeout => fail += o.weight,
            Outcome::Censored => {
                let informed = obs
                    .iter()
                    .any(|p| p.outcome != Outcome::Censored && p.horizon() > o.time);
                let s_c = survival(obs, o.time);
                if informed && s_c > 0.0 {
                    let p = (1.0 - s_t / s_c).clamp(0.0, 1.0);
                    succ += o.weight * p;
                    fail += o.weight * (1.0 - p);
                }
            }
        }
    }
    (succ, fail)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn o(time: f64, outcome: Outcome) -> Observation {
        Observation {
            time,
            outcome,
            cost: time,
            weight: 1.0,
        }
    }

    #[test]
    fn without_censoring_it_is_the_empirical_distribution() {
        let obs = [o(2.0, Outcome::Success), o(4.0, Outcome::Success)];
        assert_eq!(survival(&obs, 1.0), 1.0);
        assert_eq!(survival(&obs, 3.0), 0.5);
        assert_eq!(survival(&obs, 4.0), 0.0);
    }

    /// The estimator as first written: the success times sorted and deduplicated in a buffer
    /// (each time's factor as the estimator computes it).
    fn survival_by_sorting(obs: &[Observation], t: f64) -> f64 {
        let mut times: Vec<f64> = obs
            .iter()
            .filter(|o| o.outcome == Outcome::Success && o.time <= t)
            .map(|o| o.time)
            .collect();
        times.sort_by(f64::total_cmp);
        times.dedup();
        let mut s = 1.0;
        for d in times {
            if let Some(f) = survival_factor(obs, d) {
                s *= f;
            }
        }
        s
    }

    #[test]
    fn the_allocation_free_scan_gives_the_sorted_estimate_bit_for_bit() {
        use rand::{RngExt, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
        // Ties (times drawn from a short list, both zeros among them) and weights < 1.
        let times = [-0.0, 0.0, 1.5, 3.0, 3.0, 4.25, 7.0, 12.0, 30.0];
        let outcomes = [Outcome::Success, Outcome::Censored, Outcome::Stalled];
        for _ in 0..2000 {
            let n = rng.random_range(0..40);
            let obs: Vec<Observation> = (0..n)
                .map(|_| Observation {
                    time: times[rng.random_range(0..times.len())],
                    outcome: outcomes[rng.random_range(0..outcomes.len())],
                    cost: 1.0,
                    weight: rng.random_range(0.001..=1.0),
                })
                .collect();
            for t in [0.0, 2.0, 3.0, 10.0, 45.0, f64::INFINITY] {
                assert_eq!(
                    survival(&obs, t).to_bits(),
                    survival_by_sorting(&obs, t).to_bits(),
                    "{obs:?} at {t}"
                );
            }
        }
    }

    #[test]
    fn a_stall_never_succeeds() {
        let obs = [o(2.0, Outcome::Success), o(5.0, Outcome::Stalled)];
        assert_eq!(survival(&obs, 100.0), 0.5);
        assert_eq!(success_counts(&obs, 100.0), (1.0, 1.0));
    }
}
