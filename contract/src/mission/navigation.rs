//! The navigation's settings (the boat configuration's `[navigation]` table) and a mission's
//! overrides of them (its `[navigation]` table): declared here, with their defaults and rules,
//! because a mission file carries them and the console must refuse what the boat refuses.

use serde::{Deserialize, Serialize};

/// Settings of the navigation layer (part of the boat's configuration; a mission may override
/// some of them in its `[navigation]` table).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct NavConfig {
    /// Close-hauled angle between the heading and the wind, degrees (50 in the paper's trials,
    /// 45 later). Beats are sailed at wind +- this angle.
    pub beating_angle: f64,
    /// Within this distance of the mark, tack decisions go through the rolling vote, metres.
    pub tack_voting_radius: f64,
    /// Number of samples in the tack vote (one per step).
    pub tack_vote_samples: usize,
    /// Fraction of the vote's samples that must ask for the other tack before it is chosen.
    pub tack_vote_fraction: f64,
    /// No new change of tack is decided sooner than this after the previous decision, seconds.
    pub min_tack_interval_s: f64,
    /// A boat found this many degrees over on the other side of the wind without any order
    /// (a gust, a wave, the human on the sticks) is taken to be on that tack, degrees.
    pub tack_hysteresis: f64,
}

impl Default for NavConfig {
    fn default() -> Self {
        Self {
            beating_angle: 50.0,
            tack_voting_radius: 20.0,
            tack_vote_samples: 50,
            tack_vote_fraction: 0.7,
            min_tack_interval_s: 5.0,
            tack_hysteresis: 15.0,
        }
    }
}

impl NavConfig {
    /// The problems of this configuration as (field, why) pairs; empty when valid.
    pub fn problems(&self) -> Vec<(&'static str, String)> {
        let mut out = Vec::new();
        if !(self.beating_angle.is_finite()
            && self.beating_angle > 20.0
            && self.beating_angle < 90.0)
        {
            out.push((
                "beating_angle",
                format!("{} is not within (20, 90) degrees", self.beating_angle),
            ));
        }
        if !(self.tack_voting_radius.is_finite() && self.tack_voting_radius >= 0.0) {
            out.push((
                "tack_voting_radius",
                format!("{} is not a distance >= 0", self.tack_voting_radius),
            ));
        }
        if self.tack_vote_samples == 0 || self.tack_vote_samples > 10_000 {
            out.push((
                "tack_vote_samples",
                format!("{} is not within 1..=10000", self.tack_vote_samples),
            ));
        }
        if !(self.tack_vote_fraction.is_finite()
            && self.tack_vote_fraction > 0.5
            && self.tack_vote_fraction <= 1.0)
        {
            out.push((
                "tack_vote_fraction",
                format!(
                    "{} is not within (0.5, 1] (a majority is needed to tack)",
                    self.tack_vote_fraction
                ),
            ));
        }
        if !(self.min_tack_interval_s.is_finite() && self.min_tack_interval_s >= 0.0) {
            out.push((
                "min_tack_interval_s",
                format!("{} is not a duration >= 0", self.min_tack_interval_s),
            ));
        }
        if !(self.tack_hysteresis.is_finite()
            && self.tack_hysteresis >= 0.0
            && self.tack_hysteresis < self.beating_angle.min(90.0))
        {
            out.push((
                "tack_hysteresis",
                format!(
                    "{} is not within [0, beating_angle) degrees",
                    self.tack_hysteresis
                ),
            ));
        }
        out
    }

    /// Number of votes for the other tack needed to change tack.
    pub fn votes_needed(&self) -> usize {
        let n = self.tack_vote_samples.max(1);
        ((self.tack_vote_fraction * n as f64).ceil() as usize).clamp(1, n)
    }
}

/// Overrides of the navigation settings ([`NavConfig`]) for this mission.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct NavOverride {
    /// See [`NavConfig::beating_angle`].
    #[serde(default)]
    pub beating_angle: Option<f64>,
    /// See [`NavConfig::tack_voting_radius`].
    #[serde(default)]
    pub tack_voting_radius: Option<f64>,
    /// See [`NavConfig::tack_vote_samples`].
    #[serde(default)]
    pub tack_vote_samples: Option<usize>,
    /// See [`NavConfig::tack_vote_fraction`].
    #[serde(default)]
    pub tack_vote_fraction: Option<f64>,
    /// See [`NavConfig::min_tack_interval_s`].
    #[serde(default)]
    pub min_tack_interval_s: Option<f64>,
    /// See [`NavConfig::tack_hysteresis`].
    #[serde(default)]
    pub tack_hysteresis: Option<f64>,
}

impl NavOverride {
    /// `base` with the fields given here replaced.
    pub fn apply(&self, base: NavConfig) -> NavConfig {
        NavConfig {
            beating_angle: self.beating_angle.unwrap_or(base.beating_angle),
            tack_voting_radius: self.tack_voting_radius.unwrap_or(base.tack_voting_radius),
            tack_vote_samples: self.tack_vote_samples.unwrap_or(base.tack_vote_samples),
            tack_vote_fraction: self.tack_vote_fraction.unwrap_or(base.tack_vote_fraction),
            min_tack_interval_s: self.min_tack_interval_s.unwrap_or(base.min_tack_interval_s),
            tack_hysteresis: self.tack_hysteresis.unwrap_or(base.tack_hysteresis),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn default_config_is_valid_and_votes() {
        let c = NavConfig::default();
        assert!(c.problems().is_empty());
        assert_eq!(c.votes_needed(), 35);
        let bad = NavConfig {
            beating_angle: 95.0,
            tack_vote_fraction: 0.5,
            ..NavConfig::default()
        };
        let p = bad.problems();
        assert!(p.iter().any(|(f, _)| *f == "beating_angle"), "{p:?}");
        assert!(p.iter().any(|(f, _)| *f == "tack_vote_fraction"), "{p:?}");
    }
}
