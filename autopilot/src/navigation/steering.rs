//! What a task asks for, the settings of the navigation, and the geometry of sailing relative
//! to the wind shared by every task.

use sailing::{Tack, signed_difference, wrap_360};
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

/// What a task wants the boat to do at this step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Steer {
    /// Steer this compass heading. The runner first orders a change of tack when turning to it
    /// would take the bow through the wind, and never passes on a heading inside the no-go
    /// zone (it is moved out to close hauled on its own side).
    Heading(f64),
    /// Sail on this tack at this heading; a change of tack is ordered first when the boat is
    /// on the other one.
    OnTack {
        /// The tack wanted.
        tack: Tack,
        /// The heading on that tack, degrees.
        heading: f64,
    },
}

/// What the tasks know of the wind and of the boat's tack at this step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SailCtx {
    /// Planning wind direction (where it comes from), degrees.
    pub wind: f64,
    /// The tack the navigation holds the boat to be on (the tack sought while a change of tack
    /// is under way).
    pub tack: Tack,
    /// Whether a change of tack ordered by the navigation is under way.
    pub tacking: bool,
}

/// The close-hauled heading on `tack` in a wind from `wind`, degrees `[0, 360)`.
///
/// On starboard tack the wind comes over the starboard bow, so the heading is to port of the
/// wind: `wind - beating_angle`; on port tack `wind + beating_angle`.
pub fn close_hauled(tack: Tack, wind: f64, beating_angle: f64) -> f64 {
    wrap_360(wind - tack.sign() * beating_angle)
}

/// The heading at `angle` degrees off the wind on `tack`, `[0, 360)`.
pub fn heading_on_tack(tack: Tack, wind: f64, angle: f64) -> f64 {
    close_hauled(tack, wind, angle)
}

/// The signed angle of `heading` off the wind, `(-180, 180]`: positive when the heading is to
/// starboard (clockwise) of the wind's direction, i.e. on port tack.
pub fn off_wind(heading: f64, wind: f64) -> f64 {
    signed_difference(heading, wind)
}

/// `heading` moved out of the no-go zone: a heading closer than `beating_angle` to the wind
/// becomes close hauled on its own side; any other heading is returned unchanged.
pub fn out_of_no_go(heading: f64, wind: f64, beating_angle: f64) -> f64 {
    let off = off_wind(heading, wind);
    if off.abs() >= beating_angle {
        return wrap_360(heading);
    }
    let tack = Tack::from_heading(heading, wind);
    close_hauled(tack, wind, beating_angle)
}

/// The sailable heading on `tack` nearest to `bearing`: the bearing itself when it is on that
/// tack and out of the no-go zone, else close hauled or dead downwind, whichever is nearer.
pub fn clamp_to_tack(bearing: f64, tack: Tack, wind: f64, beating_angle: f64) -> f64 {
    let h = out_of_no_go(bearing, wind, beating_angle);
    if Tack::from_heading(h, wind) == tack {
        return h;
    }
    let close = heading_on_tack(tack, wind, beating_angle);
    let run = wrap_360(wind + 180.0);
    if signed_difference(bearing, close).abs() <= signed_difference(bearing, run).abs() {
        close
    } else {
        run
    }
}

/// Whether turning the shortest way from `from` to `to` takes the bow through the wind's eye.
///
/// A turn of exactly 180 degrees is taken clockwise, as [`signed_difference`] resolves it.
pub fn turn_crosses_wind(from: f64, to: f64, wind: f64) -> bool {
    let turn = signed_difference(to, from);
    let to_wind = signed_difference(wind, from);
    if turn == 0.0 || to_wind == 0.0 {
        return false;
    }
    turn.signum() == to_wind.signum() && to_wind.abs() < turn.abs()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn close_hauled_headings() {
        // Wind from the north: starboard tack heads north-west, port tack north-east.
        assert_eq!(close_hauled(Tack::Starboard, 0.0, 50.0), 310.0);
        assert_eq!(close_hauled(Tack::Port, 0.0, 50.0), 50.0);
        assert_eq!(Tack::from_heading(310.0, 0.0), Tack::Starboard);
        assert_eq!(Tack::from_heading(50.0, 0.0), Tack::Port);
        assert_eq!(close_hauled(Tack::Port, 350.0, 45.0), 35.0);
    }

    #[test]
    fn no_go_headings_are_moved_out() {
        assert_eq!(out_of_no_go(10.0, 0.0, 50.0), 50.0);
        assert_eq!(out_of_no_go(355.0, 0.0, 50.0), 310.0);
        assert_eq!(out_of_no_go(120.0, 0.0, 50.0), 120.0);
        assert_eq!(out_of_no_go(60.0, 0.0, 50.0), 60.0);
    }

    #[test]
    fn turns_through_the_wind() {
        assert!(turn_crosses_wind(310.0, 50.0, 0.0));
        assert!(turn_crosses_wind(50.0, 310.0, 0.0));
        assert!(
            !turn_crosses_wind(100.0, 260.0, 0.0),
            "a gybe, through downwind"
        );
        assert!(!turn_crosses_wind(310.0, 270.0, 0.0));
        assert!(
            turn_crosses_wind(310.0, 120.0, 0.0),
            "170 deg clockwise through north"
        );
        assert!(
            !turn_crosses_wind(0.0, 50.0, 0.0),
            "starting head to wind is no crossing"
        );
    }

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
