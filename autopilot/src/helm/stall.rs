//! The in-irons stall watcher: one piece of the helm beside the completion window.
//!
//! While an attempt runs, the helm asks the completion window whether the boat is on the new
//! tack and this watcher whether it has stalled head to wind (an [`InIronsDetector`], which
//! InIronsRecovery also steers by); a stall
//! ends the attempt at once as a [`Failure::Stalled`](super::selector::Failure) and the
//! strategy, told so, ranks what to try next. Strategies only rank: none watches the boat.
//!
//! What is watched depends on the strategy configured ([`StallRule`]): the aging selector's
//! tacks (with `tack.aging.in_irons`), or every procedure but InIronsRecovery under the
//! adaptive selector; the paper's and the fixed strategies wait for the timeout.

use super::params::HelmParams;
use super::procedure::{Crossing, InIronsParams, ManoeuvreState, Traits};
use super::selector::{Strategy, procedure_traits};
use super::turn::{HALFWAY_DEG, TurnProgress};
use sailing::wrap_180;

/// Which attempts are watched, and for what.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum StallRule {
    /// Procedures that cross head to wind, from the end of their lead time (a bear-away is
    /// not a tack yet), slow against the speed at the order, stalled or fallen back onto the
    /// old tack. A jibe cannot stall head to wind; InIronsRecovery handles a stall itself.
    Tacks,
    /// Every procedure but InIronsRecovery, from the start of the attempt, slow against the
    /// absolute stall speed, stalled only.
    AllButRecovery,
}

impl StallRule {
    /// The rule of the strategy these parameters name, if it watches at all.
    pub fn of(params: &HelmParams) -> Option<Self> {
        match params.selector.strategy {
            Strategy::Aging if params.selector.aging.in_irons => Some(Self::Tacks),
            Strategy::Adaptive => Some(Self::AllButRecovery),
            _ => None,
        }
    }
}

/// Watches the attempt under way for a stall in irons.
#[derive(Debug, Clone, PartialEq)]
pub struct StallWatcher {
    rule: StallRule,
    detector: InIronsDetector,
    traits: Vec<Traits>,
    order_speed: Option<f64>,
}

impl StallWatcher {
    /// The watcher these parameters ask for, if any, over the helm's procedures.
    pub fn of(params: &HelmParams) -> Option<Self> {
        StallRule::of(params).map(|rule| Self {
            rule,
            detector: InIronsDetector::new(params.selector.in_irons),
            traits: procedure_traits(params),
            order_speed: None,
        })
    }

    /// The rule it watches by.
    pub fn rule(&self) -> StallRule {
        self.rule
    }

    /// A new change of tack: the speed at the order is not known yet.
    pub fn begin_order(&mut self) {
        self.order_speed = None;
        self.detector.set_reference_speed(f64::NAN);
    }

    /// A new attempt: forgets what it watched of the last.
    pub fn begin_attempt(&mut self) {
        self.detector.reset();
    }

    /// One step of the attempt of the procedure at `procedure` (a position among the helm's
    /// procedures); true when the boat has stalled.
    pub fn stalled(&mut self, procedure: usize, state: &ManoeuvreState) -> bool {
        if self.order_speed.is_none() && state.speed.is_finite() {
            // The first step of the order: the speed the boat had before the change of tack.
            self.order_speed = Some(state.speed);
        }
        let t = self.traits.get(procedure).copied().unwrap_or(Traits::TACK);
        match self.rule {
            StallRule::Tacks => {
                if t.crossing != Crossing::HeadToWind || state.elapsed < t.lead_time_s {
                    return false;
                }
                self.detector
                    .set_reference_speed(self.order_speed.unwrap_or(f64::NAN));
                // Watched as a tack from the end of its lead time.
                let tack = ManoeuvreState {
                    elapsed: state.elapsed - t.lead_time_s,
                    ..*state
                };
                let stalled = self.detector.update(&tack);
                let fell_back = self.detector.fell_back(&tack);
                stalled || fell_back
            }
            StallRule::AllButRecovery => {
                t.crossing != Crossing::Recovery && self.detector.update(state)
            }
        }
    }
}

/// The bow within this angle of the wind counts as head to wind (for the fall-back test).
const HEAD_TO_WIND_DEG: f64 = 15.0;
/// Beyond this angle on the old side the boat has not fallen back but borne away (a jibe).
const FALL_BACK_LIMIT_DEG: f64 = 100.0;
/// Progress within this long means the bow is turning, for the stall count, s.
const STALL_PROGRESS_WINDOW_S: f64 = 0.5;
/// Time out of a stall is taken off the stall time at this rate (a moment of speed in a
/// gust does not start the count again).
const UNSTALL_RATE: f64 = 2.0;
/// Below this fraction of the speed at the order the boat is dead in the water: the bow's
/// progress does not hold the stall count (it is the momentum of the turn and the waves'
/// swing, not a tack still turning). A light-air BasicTack that succeeds keeps 0.16 to 0.30
/// of its way at the slowest (generated light-air days, day seed 2, seeds 1000 and 1001,
/// the simulator's truth); a tack stopped by a chop falls to the GPS's noise. Chosen on
/// generated days of day seed 2 (0.10, 0.15, 0.20 tried; README, "Beyond the paper").
const DEAD_FRACTION: f64 = 0.15;
/// Lowest stall speed whatever the speed at the order, m/s.
const MIN_STALL_SPEED_MPS: f64 = 0.05;

/// Watches an attempt for the two ways a tack fails.
///
/// - **Stalled in irons** ([`InIronsDetector::update`]): slow (below `speed_fraction` of the
///   speed at the order, or `speed_mps` when that is not known) with the apparent wind within
///   `awa_deg` of the bow and the bow not turning onto the new side (no progress of
///   [`PROGRESS_DEG`](super::turn::PROGRESS_DEG) within half a second: a light-air tack
///   turning at 5 degrees a second is not in irons, unless the boat is dead in the water,
///   [`InIronsDetector::dead_in_the_water`]), for `dwell_s` in all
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
    turn: TurnProgress,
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
            turn: TurnProgress::new(),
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

    /// Whether the boat has all but stopped: below `DEAD_FRACTION` (0.15) of the speed at the
    /// order (false when that is not known).
    pub fn dead_in_the_water(&self, state: &ManoeuvreState) -> bool {
        self.reference_speed
            .is_some_and(|v| state.speed.is_finite() && state.speed < DEAD_FRACTION * v)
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
        self.turn
            .update(state.elapsed, HALFWAY_DEG + new_side_angle(state));
        // Still turning towards the new tack (2 degrees within half a second): a slow tack,
        // not a stall. A boat crawling towards the wind slower than that while it loses its
        // way is stalling (in a chop it does, and a longer window only delays the jibe); so
        // is one dead in the water, whose bow still creeps on its momentum and swings with
        // the waves ([`DEAD_FRACTION`]).
        let progress = !self.dead_in_the_water(state)
            && self
                .turn
                .turning_within(state.elapsed, STALL_PROGRESS_WINDOW_S);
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
pub(crate) fn new_side_angle(state: &ManoeuvreState) -> f64 {
    wrap_180(state.apparent_wind_angle) * state.to.sign()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::helm::procedure::port_step as at;

    const JIBE: Traits = Traits {
        crossing: Crossing::Downwind,
        lead_time_s: 0.0,
    };
    const RECOVERY: Traits = Traits {
        crossing: Crossing::Recovery,
        lead_time_s: 0.0,
    };

    fn watcher(rule: StallRule, traits: &[Traits]) -> StallWatcher {
        let mut w = StallWatcher {
            rule,
            detector: InIronsDetector::new(InIronsParams::default()),
            traits: traits.to_vec(),
            order_speed: None,
        };
        w.begin_order();
        w.begin_attempt();
        w
    }

    /// Feeds a stall head to wind (after sailing at 1 m/s) to procedure `p` until the watcher
    /// says stalled; returns when it did.
    fn stall(w: &mut StallWatcher, p: usize) -> Option<f64> {
        (0..150).map(|i| 0.1 * f64::from(i)).find(|&t| {
            let speed = if t < 1.0 { 1.0 } else { 0.1 };
            w.stalled(p, &at(t, 10.0, speed))
        })
    }

    #[test]
    fn a_tack_stalled_in_irons_is_seen_after_the_dwell() {
        let mut w = watcher(StallRule::Tacks, &[Traits::TACK, JIBE]);
        let t = stall(&mut w, 0).expect("stalled");
        // Not before 3 s, then 2 s of stall.
        assert!((4.9..=5.1).contains(&t), "{t}");
    }

    #[test]
    fn a_jibe_and_the_recovery_are_not_watched_as_tacks() {
        for p in [1, 2] {
            let mut w = watcher(StallRule::Tacks, &[Traits::TACK, JIBE, RECOVERY]);
            assert_eq!(stall(&mut w, p), None, "procedure {p}");
        }
        let mut w = watcher(StallRule::AllButRecovery, &[Traits::TACK, JIBE, RECOVERY]);
        assert!(
            stall(&mut w, 1).is_some(),
            "the adaptive rule watches the jibe"
        );
        let mut w = watcher(StallRule::AllButRecovery, &[Traits::TACK, JIBE, RECOVERY]);
        assert_eq!(stall(&mut w, 2), None, "the recovery handles irons itself");
    }

    #[test]
    fn a_timeout_without_a_stall_is_not_a_stall() {
        let mut w = watcher(StallRule::Tacks, &[Traits::TACK]);
        for i in 0..300 {
            assert!(
                !w.stalled(0, &at(0.1 * f64::from(i), 80.0, 0.8)),
                "step {i}"
            );
        }
    }

    #[test]
    fn bearing_away_first_is_not_taken_for_falling_back() {
        let bear_away_first = Traits {
            crossing: Crossing::HeadToWind,
            lead_time_s: 4.0,
        };
        let mut w = watcher(StallRule::Tacks, &[bear_away_first]);
        // Bearing away: the wind goes aft on the old side, far more than the fall-back angle.
        for (t, awa) in [(0.0, 40.0), (1.0, 60.0), (2.0, 80.0), (3.9, 80.0)] {
            assert!(!w.stalled(0, &at(t, awa, 0.6)), "at {t} s");
        }
        // Then the tack: up to head to wind and back onto the old side: fallen back.
        let mut seen = Vec::new();
        for (i, awa) in [60.0, 30.0, 5.0, 20.0, 45.0].into_iter().enumerate() {
            seen.push(w.stalled(0, &at(4.0 + f64::from(i as u8), awa, 0.6)));
        }
        assert_eq!(seen.last(), Some(&true), "{seen:?}");
    }

    #[test]
    fn the_stall_speed_is_not_carried_over_from_the_last_order() {
        let mut w = watcher(StallRule::Tacks, &[Traits::TACK]);
        // An order given at 4 m/s: 1 m/s would be a stall.
        assert!(!w.stalled(0, &at(0.0, 40.0, 4.0)));
        // The next order is given at 0.4 m/s, with no reading at its first step: 0.2 m/s
        // through the wind is this light-air tack's pace, not a stall.
        w.begin_order();
        w.begin_attempt();
        for i in 0..150 {
            let speed = match i {
                0 => f64::NAN,
                1 => 0.4,
                _ => 0.2,
            };
            assert!(
                !w.stalled(0, &at(0.1 * f64::from(i), 10.0, speed)),
                "step {i}"
            );
        }
        // Without the new order's speed, the old one's would have made it a stall.
        let mut stale = watcher(StallRule::Tacks, &[Traits::TACK]);
        assert!(!stale.stalled(0, &at(0.0, 40.0, 4.0)));
        stale.begin_attempt();
        assert!(
            (1..150).any(|i| stale.stalled(0, &at(0.1 * f64::from(i), 10.0, 0.2))),
            "the check can fail"
        );
    }

    #[test]
    fn the_strategy_decides_the_rule() {
        let mut p = crate::config::BoatConfig::default().helm_params();
        for (strategy, in_irons, rule) in [
            (Strategy::Aging, true, Some(StallRule::Tacks)),
            (Strategy::Aging, false, None),
            (Strategy::Adaptive, true, Some(StallRule::AllButRecovery)),
            (Strategy::Paper, true, None),
        ] {
            p.selector.strategy = strategy;
            p.selector.aging.in_irons = in_irons;
            assert_eq!(StallRule::of(&p), rule, "{strategy} in_irons {in_irons}");
            assert_eq!(StallWatcher::of(&p).map(|w| w.rule()), rule);
        }
    }

    /// The events of a helm told to tack onto port while the boat stalls head to wind.
    fn sail_into_irons(strategy: Strategy) -> Vec<crate::helm::HelmEvent> {
        use crate::helm::{Helm, HelmInput, Mode, Order, selector::Scripted};
        let mut p = crate::config::BoatConfig::default().helm_params();
        p.selector.strategy = strategy;
        p.selector.exploration = 0.0;
        let mut helm = Helm::new(&p).expect("helm");
        let mut rng = Scripted::new(vec![0.9]);
        let mut events = Vec::new();
        for i in 0..250 {
            let ordered = i >= 100;
            let input = HelmInput {
                time: 0.1 * f64::from(i),
                heading: 0.0,
                // Close hauled on starboard tack, then head to wind and stopped.
                apparent_wind_angle: if ordered { 10.0 } else { 45.0 },
                speed: if i < 110 { 1.0 } else { 0.1 },
                mode: Mode::Auto,
                order: if ordered {
                    Order::ChangeTack {
                        to: sailing::Tack::Port,
                    }
                } else {
                    Order::Hold { heading: 0.0 }
                },
            };
            events.extend(helm.step(&input, &mut rng).events);
        }
        events
    }

    #[test]
    fn the_helm_ends_a_stalled_tack_and_the_aging_strategy_ranks_the_jibe_next() {
        use crate::helm::HelmEvent;
        let events = sail_into_irons(Strategy::Aging);
        let failed: Vec<_> = events
            .iter()
            .filter_map(|e| match e {
                HelmEvent::AttemptFailed {
                    procedure,
                    duration,
                    in_irons,
                    ..
                } => Some((*procedure, *duration, *in_irons)),
                _ => None,
            })
            .collect();
        let (procedure, duration, in_irons) = failed.first().copied().expect("a failure");
        assert_eq!(procedure, "BasicTack");
        assert!(in_irons && duration < 8.0, "{failed:?}");
        let started: Vec<_> = events
            .iter()
            .filter_map(|e| match e {
                HelmEvent::AttemptStarted { procedure, .. } => Some(*procedure),
                _ => None,
            })
            .collect();
        assert_eq!(started.get(..2), Some(&["BasicTack", "SeaJibe"][..]));
    }

    #[test]
    fn the_papers_strategy_waits_for_the_timeout() {
        let events = sail_into_irons(Strategy::Paper);
        assert!(
            !events
                .iter()
                .any(|e| matches!(e, crate::helm::HelmEvent::AttemptFailed { .. })),
            "{events:?}"
        );
    }
}

#[cfg(test)]
mod detector_tests {
    use super::*;
    use crate::helm::procedure::{port_step as state, steps};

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

    /// A tack stopped by a chop: ordered at `v0`, the way lost in about 3 s (the GPS reading
    /// a surge of the waves on top), the bow across the wind by 2.5 s, then creeping on at
    /// 3 deg/s for 3 s and swinging 6 deg either way with waves of period `p`. When the
    /// detector first says stalled, if it does within 12 s.
    fn chop_stall(v0: f64, p: f64) -> Option<f64> {
        let mut d = InIronsDetector::new(InIronsParams::default());
        d.set_reference_speed(v0);
        let tau = std::f64::consts::TAU;
        steps(0.0, 12.0).into_iter().find(|&t| {
            let speed = v0 * (-t).exp() + 0.04 * (tau * t / p).sin().abs();
            let creep = 3.0 * (t - 2.5).clamp(0.0, 3.0);
            let side = if t < 2.5 {
                -45.0 + 20.0 * t
            } else {
                5.0 + creep + 6.0 * (tau * t / p).sin()
            };
            // Port tack sought: the new side is negative apparent wind.
            d.update(&state(t, -side, speed))
        })
    }

    #[test]
    fn a_tack_dead_in_the_water_is_cut_though_its_bow_still_creeps_and_swings() {
        for v0 in [0.6, 0.8, 1.0] {
            for p in [1.1, 1.3, 1.5] {
                let cut = chop_stall(v0, p);
                // 3 s before anything is watched, 2 s of stall: cut soon after 5 s (it was
                // not before 8 s while the creep and the swing counted as turning).
                assert!(
                    cut.is_some_and(|t| (4.9..6.0).contains(&t)),
                    "v0 {v0} period {p}: cut at {cut:?}"
                );
            }
        }
    }

    #[test]
    fn a_slow_light_air_tack_keeps_its_way_and_is_not_cut() {
        // Ordered at 0.25 to 0.5 m/s, through the wind at 0.16 to 0.3 of that (below the
        // stall speed, a quarter of it, but above the dead-in-the-water fraction), turning at
        // 3 or 5 deg/s from close hauled to close hauled: 19 to 32 s, never a stall.
        for v0 in [0.25, 0.35, 0.5] {
            for f in [0.16, 0.2, 0.3] {
                for rate in [3.0, 5.0] {
                    let mut d = InIronsDetector::new(InIronsParams::default());
                    d.set_reference_speed(v0);
                    let end = 95.0 / rate;
                    for t in steps(0.0, end) {
                        let side = -45.0 + rate * t;
                        assert!(
                            !d.update(&state(t, -side, f * v0)),
                            "v0 {v0} fraction {f} rate {rate}: cut at {t}"
                        );
                    }
                }
            }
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
}
