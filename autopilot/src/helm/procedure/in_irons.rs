//! InIronsRecovery: a tack that knows what to do when the boat stalls head to wind.
//!
//! A boat "in irons" has lost its way with the bow near the wind: the rudder has no flow and
//! full helm does nothing. The procedure tacks as BasicTack until [`InIronsDetector`] sees the
//! stall (or starts in it, when the selector hands over a stalled attempt), then:
//! 1. **luff and drift**: the sheet fully eased so the sail stops driving, the rudder reversed
//!    (a boat drifting astern steers backwards), until the bow falls off one side;
//! 2. **bear away**: on the new side, hold a reaching wind angle on the new tack until the
//!    completion window is reached; fallen back onto the old side (or no fall-off within the
//!    luff time), bear away through downwind, that is complete by a jibe, sheet eased.

use super::{Demand, ManoeuvreState, Steer, TackProcedure, jibe_rudder, tack_rudder};
use sailing::{Tack, wrap_180};
use serde::{Deserialize, Serialize};

/// When a boat counts as in irons, and how the recovery sails out of it.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct InIronsParams {
    /// Speed below which the boat has lost its way, m/s (0.15), when the speed at the order
    /// is not known (see `speed_fraction`).
    pub speed_mps: f64,
    /// Below this fraction of the boat's speed when the change of tack was ordered, the boat
    /// has lost its way (0.25): a drift that means in irons in a breeze is a light-air tack's
    /// normal pace.
    pub speed_fraction: f64,
    /// The apparent wind within this angle of the bow, degrees (50).
    pub awa_deg: f64,
    /// Both must hold this long, seconds (2).
    pub dwell_s: f64,
    /// Not before this many seconds into an attempt (the boat slows in every tack), s (3).
    pub min_elapsed_s: f64,
    /// Fallen back: after the bow came within 15 degrees of the wind, the apparent wind
    /// again this far on the old side, degrees (30).
    pub fall_back_deg: f64,
    /// Longest luff waiting for the bow to fall off, s (6).
    pub luff_s: f64,
    /// Apparent wind angle held on the new tack while bearing away, degrees (75).
    pub bear_away_deg: f64,
    /// Sheet offset of the luff (1: fully eased).
    pub luff_sheet_offset: f64,
    /// Sheet offset of the jibe that completes from the old side (0.2, as BasicJibe).
    pub jibe_sheet_offset: f64,
}

impl Default for InIronsParams {
    fn default() -> Self {
        Self {
            speed_mps: 0.15,
            speed_fraction: 0.25,
            awa_deg: 50.0,
            dwell_s: 2.0,
            min_elapsed_s: 3.0,
            fall_back_deg: 30.0,
            luff_s: 6.0,
            bear_away_deg: 75.0,
            luff_sheet_offset: 1.0,
            jibe_sheet_offset: 0.2,
        }
    }
}

/// The bow within this angle of the wind counts as head to wind (for the fall-back test).
const HEAD_TO_WIND_DEG: f64 = 15.0;
/// Beyond this angle on the old side the boat has not fallen back but borne away (a jibe).
const FALL_BACK_LIMIT_DEG: f64 = 100.0;
/// The new-side wind angle must beat its best by this much to count as progress, degrees.
const PROGRESS_DEG: f64 = 2.0;
/// Time out of a stall is taken off the stall time at this rate (a moment of speed in a
/// gust does not start the count again).
const UNSTALL_RATE: f64 = 2.0;
/// Lowest stall speed whatever the speed at the order, m/s.
const MIN_STALL_SPEED_MPS: f64 = 0.05;

/// Watches an attempt for the two ways a tack fails.
///
/// - **Stalled in irons** ([`InIronsDetector::update`]): slow (below `speed_fraction` of the
///   speed at the order, or `speed_mps` when that is not known) with the apparent wind within
///   `awa_deg` of the bow and the bow not turning onto the new side, for `dwell_s` in all
///   after `min_elapsed_s`; a moment out of it takes twice its time off the count.
/// - **Fallen back** ([`InIronsDetector::fell_back`]): the bow came within 15 degrees of the
///   wind, then the wind is back on the old side by more than `fall_back_deg`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct InIronsDetector {
    params: InIronsParams,
    reference_speed: Option<f64>,
    last: Option<f64>,
    counting: bool,
    stalled_for: f64,
    best_side: f64,
    reached_wind: bool,
}

impl InIronsDetector {
    /// A detector with these thresholds.
    pub fn new(params: InIronsParams) -> Self {
        Self {
            params,
            reference_speed: None,
            last: None,
            counting: false,
            stalled_for: 0.0,
            best_side: f64::NAN,
            reached_wind: false,
        }
    }

    /// Forgets the attempt watched so far (the reference speed stays).
    pub fn reset(&mut self) {
        *self = Self {
            reference_speed: self.reference_speed,
            ..Self::new(self.params)
        };
    }

    /// The boat's speed when the change of tack was ordered: the stall speed becomes
    /// `speed_fraction` of it. A speed that is not a finite positive number clears it (the
    /// absolute `speed_mps` applies again).
    pub fn set_reference_speed(&mut self, speed: f64) {
        self.reference_speed = (speed.is_finite() && speed > 0.0).then_some(speed);
    }

    /// The speed below which the boat has lost its way, m/s.
    pub fn stall_speed(&self) -> f64 {
        match self.reference_speed {
            Some(v) => (self.params.speed_fraction * v).max(MIN_STALL_SPEED_MPS),
            None => self.params.speed_mps,
        }
    }

    /// Whether the state alone (no dwell) looks stalled head to wind.
    pub fn looks_stalled(&self, state: &ManoeuvreState) -> bool {
        state.speed.is_finite()
            && state.speed < self.stall_speed()
            && wrap_180(state.apparent_wind_angle).abs() < self.params.awa_deg
    }

    /// Feeds one step of the attempt; true once the boat has been stalled for the dwell time.
    pub fn update(&mut self, state: &ManoeuvreState) -> bool {
        if !state.elapsed.is_finite() {
            return false;
        }
        if self.last.is_some_and(|t| state.elapsed < t) {
            // A new attempt (elapsed went back): start over.
            self.reset();
        }
        let dt = self.last.map_or(0.0, |t| state.elapsed - t);
        self.last = Some(state.elapsed);
        let side = new_side_angle(state);
        let progress = side >= self.best_side + PROGRESS_DEG;
        if progress || self.best_side.is_nan() {
            self.best_side = side;
        }
        if state.elapsed < self.params.min_elapsed_s {
            self.counting = false;
            self.stalled_for = 0.0;
            return false;
        }
        if !self.looks_stalled(state) || progress {
            self.stalled_for = (self.stalled_for - UNSTALL_RATE * dt).max(0.0);
            self.counting = false;
            return false;
        }
        if self.counting {
            self.stalled_for += dt;
        }
        self.counting = true;
        self.stalled_for >= self.params.dwell_s
    }

    /// Feeds one step of the attempt; true when the boat, having come head to wind, has
    /// fallen back onto the old tack.
    pub fn fell_back(&mut self, state: &ManoeuvreState) -> bool {
        let side = new_side_angle(state);
        if !side.is_finite() {
            return false;
        }
        if side.abs() < HEAD_TO_WIND_DEG {
            self.reached_wind = true;
        }
        self.reached_wind && side < -self.params.fall_back_deg && side > -FALL_BACK_LIMIT_DEG
    }
}

/// The apparent wind angle signed so that positive is on the side of the tack sought.
fn new_side_angle(state: &ManoeuvreState) -> f64 {
    wrap_180(state.apparent_wind_angle) * state.to.sign()
}

#[derive(Debug, Clone, Copy, PartialEq)]
enum Phase {
    Tacking,
    Luffing { since: f64 },
    BearingAway,
    Jibing,
}

/// A tack that recovers from irons: see the module documentation.
#[derive(Debug, Clone, Copy)]
pub struct InIronsRecovery {
    params: InIronsParams,
    detector: InIronsDetector,
    phase: Phase,
    first_step: bool,
}

impl InIronsRecovery {
    /// The name in configuration files.
    pub const NAME: &'static str = "InIronsRecovery";

    /// A recovery with these thresholds and angles.
    pub fn new(params: InIronsParams) -> Self {
        Self {
            params,
            detector: InIronsDetector::new(params),
            phase: Phase::Tacking,
            first_step: true,
        }
    }

    /// Whether the procedure is past its tack and recovering (for tests and telemetry).
    pub fn recovering(&self) -> bool {
        self.phase != Phase::Tacking
    }
}

impl TackProcedure for InIronsRecovery {
    fn name(&self) -> &'static str {
        Self::NAME
    }

    fn begin(&mut self, _to: Tack) {
        self.detector.reset();
        self.phase = Phase::Tacking;
        self.first_step = true;
    }

    fn step(&mut self, state: &ManoeuvreState) -> Demand {
        let side = new_side_angle(state);
        if self.first_step {
            self.first_step = false;
            // Handed a boat already stalled: recover at once.
            if self.detector.looks_stalled(state) {
                self.phase = Phase::Luffing {
                    since: state.elapsed,
                };
            }
        }
        if self.phase == Phase::Tacking && self.detector.update(state) {
            self.phase = Phase::Luffing {
                since: state.elapsed,
            };
        }
        if self.phase == Phase::BearingAway && self.detector.update(state) {
            // Stalled again (it fell back while gathering way): luff and drift once more.
            self.phase = Phase::Luffing {
                since: state.elapsed,
            };
        }
        if let Phase::Luffing { since } = self.phase {
            if side >= self.params.awa_deg.min(self.params.bear_away_deg) * 0.7 {
                // The bow fell off onto the new side: sail out of it on the new tack.
                self.phase = Phase::BearingAway;
            } else if -side >= self.params.awa_deg || state.elapsed - since >= self.params.luff_s {
                // Fallen back onto the old tack, or stuck: bear away through downwind.
                self.phase = Phase::Jibing;
            }
        }
        match self.phase {
            Phase::Tacking => Demand {
                steer: Steer::Rudder(tack_rudder(state.to)),
                sheet_offset: 0.0,
            },
            Phase::Luffing { .. } => Demand {
                // Drifting astern the rudder works backwards: reversed, it turns the bow the
                // way the tack wanted.
                steer: Steer::Rudder(jibe_rudder(state.to)),
                sheet_offset: self.params.luff_sheet_offset,
            },
            Phase::BearingAway if state.speed < self.params.speed_mps => Demand {
                // Still drifting: rudder centred (it may be going astern), sail trimmed so
                // that it gathers way on the new tack.
                steer: Steer::Rudder(0.0),
                sheet_offset: 0.0,
            },
            Phase::BearingAway => Demand {
                steer: Steer::WindAngle(state.to.sign() * self.params.bear_away_deg),
                sheet_offset: 0.0,
            },
            Phase::Jibing => Demand {
                steer: Steer::Rudder(jibe_rudder(state.to)),
                sheet_offset: self.params.jibe_sheet_offset,
            },
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    use crate::helm::procedure::port_step as state;

    /// The thresholds the timing tests are written for: 2.5 s of stall after 4 s.
    fn timed() -> InIronsParams {
        InIronsParams {
            dwell_s: 2.5,
            min_elapsed_s: 4.0,
            ..InIronsParams::default()
        }
    }

    #[test]
    fn detector_needs_the_dwell_and_ignores_the_first_seconds() {
        let mut d = InIronsDetector::new(timed());
        assert!(!d.update(&state(0.5, 10.0, 0.05)));
        assert!(!d.update(&state(3.0, 30.0, 0.1)));
        assert!(!d.update(&state(5.0, 30.0, 0.1)));
        assert!(!d.update(&state(7.4, 30.0, 0.1)));
        assert!(d.update(&state(7.6, 30.0, 0.1)));
        // Moving again, or the wind abeam: not in irons.
        assert!(!d.update(&state(7.7, 30.0, 0.5)));
        assert!(!d.update(&state(9.0, 90.0, 0.1)));
        assert!(!d.update(&state(11.0, 90.0, 0.1)));
    }

    /// Port tack sought (new side: wind over port, negative angles), 0.1 s steps.
    fn steps(from: f64, to: f64) -> impl Iterator<Item = f64> {
        let n = ((to - from) / 0.1).round() as i32;
        (0..=n).map(move |i| from + 0.1 * f64::from(i))
    }

    #[test]
    fn a_moment_of_speed_does_not_restart_the_stall_count() {
        let mut d = InIronsDetector::new(timed());
        let mut fired = None;
        for t in steps(0.0, 9.0) {
            // Stalled 10 degrees off the bow, but for one step at 5 s a wave pushes it to 0.3.
            let speed = if (t - 5.0).abs() < 0.05 { 0.3 } else { 0.1 };
            if d.update(&state(t, 10.0, speed)) && fired.is_none() {
                fired = Some(t);
            }
        }
        // 2.5 s of stall counted from 4 s, the moment out of it costing twice its 0.1 s:
        // about 6.9 s, where starting the count again would wait until 7.6 s.
        let fired = fired.expect("stalled");
        assert!((6.8..7.0).contains(&fired), "fired at {fired}");
    }

    #[test]
    fn turning_onto_the_new_side_is_progress_not_a_stall() {
        let mut d = InIronsDetector::new(InIronsParams::default());
        // Slow (light air) but the bow keeps turning, 10 degrees a second, onto port tack.
        for t in steps(0.0, 9.0) {
            let awa = 40.0 - 10.0 * t;
            assert!(!d.update(&state(t, awa, 0.1)), "at {t}: {awa}");
        }
    }

    #[test]
    fn the_stall_speed_is_a_fraction_of_the_speed_at_the_order() {
        let mut d = InIronsDetector::new(InIronsParams::default());
        // Unknown speed at the order: the absolute 0.15 m/s.
        assert!(!d.looks_stalled(&state(5.0, 10.0, 0.25)));
        // Ordered at 1.2 m/s in a breeze: drifting at 0.25 m/s is in irons.
        d.set_reference_speed(1.2);
        assert!((d.stall_speed() - 0.3).abs() < 1e-12);
        assert!(d.looks_stalled(&state(5.0, 10.0, 0.25)));
        // Ordered at 0.3 m/s in light air: 0.1 m/s through the wind is a tack's pace.
        d.set_reference_speed(0.3);
        assert!(!d.looks_stalled(&state(5.0, 10.0, 0.1)));
        // Not a speed: ignored.
        d.set_reference_speed(f64::NAN);
        assert_eq!(d.stall_speed(), 0.15);
    }

    #[test]
    fn falling_back_after_head_to_wind_is_seen_at_once() {
        let mut d = InIronsDetector::new(InIronsParams::default());
        // Port tack sought: the old side is positive. Bearing away first is not falling back.
        assert!(!d.fell_back(&state(0.0, 45.0, 1.0)));
        assert!(!d.fell_back(&state(1.0, 80.0, 1.0)));
        // Head to wind, then back a little: not yet.
        assert!(!d.fell_back(&state(5.0, 5.0, 0.3)));
        assert!(!d.fell_back(&state(6.0, 20.0, 0.2)));
        // 35 degrees on the old side: fallen back, whatever the speed.
        assert!(d.fell_back(&state(7.0, 35.0, 0.6)));
        // A new attempt starts clean.
        d.reset();
        assert!(!d.fell_back(&state(0.0, 35.0, 0.6)));
    }

    #[test]
    fn bearing_away_through_downwind_is_not_falling_back() {
        let mut d = InIronsDetector::new(InIronsParams::default());
        // Head to wind first (port tack sought: the old side is positive)...
        assert!(!d.fell_back(&state(1.0, 5.0, 0.1)));
        // ... then beyond 100 degrees on the old side and round through downwind: bearing
        // away (a jibe out of irons), not falling back.
        for awa in [120.0, 150.0, 179.0, -179.0, -150.0, -100.0, -60.0] {
            assert!(!d.fell_back(&state(2.0, awa, 1.0)), "{awa}");
        }
        // The limit is what tells them apart: 60 degrees on the old side is falling back.
        assert!(d.fell_back(&state(3.0, 60.0, 1.0)));
    }

    #[test]
    fn a_step_without_a_time_is_skipped() {
        let mut d = InIronsDetector::new(timed());
        assert!(!d.update(&state(f64::NAN, 10.0, 0.1)));
        for t in steps(0.0, 7.0) {
            d.update(&state(t, 10.0, 0.1));
        }
        assert!(d.update(&state(7.1, 10.0, 0.1)), "the stall is still seen");
    }

    #[test]
    fn tacks_then_luffs_then_jibes_from_the_old_side() {
        let mut p = InIronsRecovery::new(InIronsParams::default());
        p.begin(Tack::Port);
        // Port tack sought: the new side is negative. Sailing, it tacks.
        let d = p.step(&state(0.0, 40.0, 0.6));
        assert_eq!(d.steer, Steer::Rudder(tack_rudder(Tack::Port)));
        // Stalled at 35 deg on the old side for 2.5 s: luff, rudder reversed, sheet out.
        for i in 0..=25 {
            p.step(&state(4.0 + 0.1 * f64::from(i), 35.0, 0.1));
        }
        let d = p.step(&state(6.6, 35.0, 0.1));
        assert_eq!(d.steer, Steer::Rudder(jibe_rudder(Tack::Port)));
        assert_eq!(d.sheet_offset, 1.0);
        // The bow falls off on the old side: jibe.
        let d = p.step(&state(8.0, 60.0, 0.1));
        assert_eq!(d.steer, Steer::Rudder(jibe_rudder(Tack::Port)));
        assert_eq!(d.sheet_offset, 0.2);
        assert!(p.recovering());
    }

    #[test]
    fn handed_a_stalled_boat_it_recovers_onto_the_new_side() {
        let mut p = InIronsRecovery::new(InIronsParams::default());
        p.begin(Tack::Port);
        let d = p.step(&state(0.0, -5.0, 0.05));
        assert_eq!(d.sheet_offset, 1.0);
        // The bow falls off onto the new (port) side: reach on the new tack.
        let d = p.step(&state(2.0, -40.0, 0.1));
        assert_eq!(d.steer, Steer::Rudder(0.0));
        assert_eq!(d.sheet_offset, 0.0);
        // Under way again: bear away to a reach on the new tack.
        let d = p.step(&state(3.0, -45.0, 0.4));
        assert_eq!(d.steer, Steer::WindAngle(-75.0));
    }
}
