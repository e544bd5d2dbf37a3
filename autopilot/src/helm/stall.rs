//! The in-irons stall watcher: one piece of the helm beside the completion window.
//!
//! While an attempt runs, the helm asks the completion window whether the boat is on the new
//! tack and this watcher whether it has stalled head to wind (an [`InIronsDetector`]); a stall
//! ends the attempt at once as a [`Failure::Stalled`](super::selector::Failure) and the
//! strategy, told so, ranks what to try next. Strategies only rank: none watches the boat.
//!
//! What is watched depends on the strategy configured ([`StallRule`]): the aging selector's
//! tacks (with `tack.aging.in_irons`), or every procedure but InIronsRecovery under the
//! adaptive selector; the paper's and the fixed strategies wait for the timeout.

use super::params::HelmParams;
use super::procedure::{Crossing, InIronsDetector, ManoeuvreState, Traits};
use super::selector::{Strategy, procedure_traits};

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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::helm::procedure::{InIronsParams, port_step as at};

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
        assert_eq!(started.get(..2), Some(&["BasicTack", "BasicJibe"][..]));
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
