//! The record of every change of tack ordered during a sail: how long it took, how many
//! attempts failed, and how much distance made good it cost.
//!
//! Distance made good is measured along the wind axis, in the direction the boat was making
//! progress before the order (upwind when beating, downwind when running): the loss is what the
//! boat would have made at its mean velocity made good of the 10 s before the order, minus what
//! it made during the manoeuvre.

use super::records::{AttemptEnd, AttemptRecord, OrderDecision, last_recorded};
use crate::helm::{HelmEvent, SelectionStrategy};
use sailing::Tack;
use serde::{Deserialize, Serialize};
use std::collections::VecDeque;

/// How far back the reference velocity made good looks, s.
const REFERENCE_WINDOW_S: f64 = 10.0;

/// One change of tack, from the order to its end.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TackOrderRecord {
    /// Time of the order, s.
    pub time: f64,
    /// The tack sought.
    pub to: Tack,
    /// The procedures tried, in order.
    pub procedures: Vec<String>,
    /// Attempts that timed out.
    pub failed_attempts: u32,
    /// Seconds from the order to completion (or to its end when it did not complete).
    pub duration: f64,
    /// How it ended.
    pub outcome: OrderOutcome,
    /// Distance made good lost along the wind axis, m.
    pub distance_lost: f64,
    /// True wind speed at the order, m/s.
    pub wind_speed: f64,
    /// Every attempt, in order (schema `windward.sim/2`; absent, as in /1, only when empty).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub attempts: Vec<AttemptRecord>,
    /// The selector's ranking, exploration and timeout at the order's start (`windward.sim/2`;
    /// absent, as in /1, only when never read).
    #[serde(default, skip_serializing_if = "OrderDecision::is_empty")]
    pub decision: OrderDecision,
}

/// How a tack order ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum OrderOutcome {
    /// The boat reached the new tack.
    Completed,
    /// Cut off by a new order or manual control.
    Abandoned,
    /// Still under way when the sail ended.
    Unfinished,
}

/// What the ledger needs of the boat at each step (ground truth in simulation).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LedgerSample {
    /// Time, s.
    pub time: f64,
    /// Position east, m.
    pub x: f64,
    /// Position north, m.
    pub y: f64,
    /// Direction the true wind comes from, degrees.
    pub wind_direction: f64,
    /// True wind speed, m/s.
    pub wind_speed: f64,
}

#[derive(Debug, Clone)]
struct Open {
    record: TackOrderRecord,
    start: LedgerSample,
    reference_vmg: f64,
    axis: (f64, f64),
    /// Where the attempt under way started.
    attempt_start: LedgerSample,
}

impl Open {
    /// Distance made good lost between two samples.
    fn lost(&self, from: LedgerSample, to: LedgerSample) -> f64 {
        let made = (to.x - from.x) * self.axis.0 + (to.y - from.y) * self.axis.1;
        self.reference_vmg * (to.time - from.time) - made
    }

    /// Ends the attempt under way, if any.
    fn end_attempt(&mut self, s: LedgerSample, end: AttemptEnd, recorded: Option<f64>) {
        let lost = self.lost(self.attempt_start, s);
        if let Some(a) = self.record.attempts.last_mut()
            && a.end_reason == AttemptEnd::Unfinished
        {
            a.end = s.time;
            a.end_reason = end;
            a.recorded = recorded;
            a.distance_lost = lost;
        }
    }
}

/// What the ledger still has to ask the selector after the step.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Ask {
    /// The ranking of the order numbered so.
    Decision { order: usize },
    /// The value recorded for this attempt (order, attempt, procedure).
    Recorded {
        order: usize,
        attempt: usize,
        procedure: usize,
    },
}

/// Collects the tack orders of one sail.
#[derive(Debug, Clone, Default)]
pub struct TackLedger {
    history: VecDeque<LedgerSample>,
    open: Option<Open>,
    records: Vec<TackOrderRecord>,
    asks: Vec<Ask>,
}

impl TackLedger {
    /// An empty ledger.
    pub fn new() -> Self {
        Self::default()
    }

    /// Feeds one step: the boat's sample and the helm's events of that step.
    pub fn step(&mut self, s: LedgerSample, events: &[HelmEvent]) {
        for e in events {
            match e {
                HelmEvent::AttemptStarted {
                    procedure,
                    to,
                    attempt,
                    index,
                    ..
                } => {
                    if *attempt == 1 {
                        self.close(s, OrderOutcome::Abandoned);
                        self.open_order(s, *to);
                        self.asks.push(Ask::Decision {
                            order: self.records.len(),
                        });
                    }
                    if let Some(o) = &mut self.open {
                        o.record.procedures.push((*procedure).to_string());
                        o.attempt_start = s;
                        o.record.attempts.push(AttemptRecord {
                            procedure: (*procedure).to_string(),
                            index: *index,
                            start: s.time,
                            end: s.time,
                            end_reason: AttemptEnd::Unfinished,
                            recorded: None,
                            distance_lost: 0.0,
                        });
                    }
                }
                HelmEvent::AttemptFailed {
                    recorded, in_irons, ..
                } => {
                    if let Some(o) = &mut self.open {
                        o.record.failed_attempts += 1;
                        let end = if *in_irons {
                            AttemptEnd::StallSeen
                        } else {
                            AttemptEnd::Timeout
                        };
                        o.end_attempt(s, end, Some(*recorded));
                    }
                }
                HelmEvent::AttemptAbandoned { reason, .. } => {
                    if let Some(o) = &mut self.open {
                        o.end_attempt(s, AttemptEnd::abandoned(*reason), None);
                    }
                    self.close(s, OrderOutcome::Abandoned);
                }
                HelmEvent::TackCompleted { .. } => self.close(s, OrderOutcome::Completed),
                HelmEvent::AttemptSucceeded { index, credit, .. } => {
                    let order = self.records.len();
                    if let Some(o) = &mut self.open {
                        o.end_attempt(s, AttemptEnd::Success, None);
                        let last = o.record.attempts.len().saturating_sub(1);
                        // A success credited to the attempt cut just before records nothing
                        // for itself: the cut attempt's value is amended instead.
                        let (attempt, procedure) = match credit {
                            Some(c) => (last.saturating_sub(1), c.index),
                            None => (last, *index),
                        };
                        self.asks.push(Ask::Recorded {
                            order,
                            attempt,
                            procedure,
                        });
                    }
                }
            }
        }
        self.history.push_back(s);
        while self
            .history
            .front()
            .is_some_and(|h| s.time - h.time > REFERENCE_WINDOW_S)
        {
            self.history.pop_front();
        }
    }

    /// Whether [`TackLedger::observe`] has something to ask the selector (after a step
    /// that began an order or ended an attempt with a success).
    pub fn wants_selector(&self) -> bool {
        !self.asks.is_empty()
    }

    /// Reads what the events of the last step do not say from the selector after that step:
    /// the ranking, exploration and timeout of an order just begun, the value recorded for a
    /// success. `names` are the helm's procedures in their initial order.
    pub fn observe(&mut self, selector: &dyn SelectionStrategy, names: &[&'static str]) {
        for ask in std::mem::take(&mut self.asks) {
            match ask {
                Ask::Decision { order } => {
                    if let Some(r) = self.order_mut(order) {
                        r.decision = OrderDecision::of(selector, names);
                    }
                }
                Ask::Recorded {
                    order,
                    attempt,
                    procedure,
                } => {
                    let value = last_recorded(selector, procedure);
                    if let Some(a) = self
                        .order_mut(order)
                        .and_then(|r| r.attempts.get_mut(attempt))
                    {
                        a.recorded = value;
                    }
                }
            }
        }
    }

    fn order_mut(&mut self, order: usize) -> Option<&mut TackOrderRecord> {
        if order < self.records.len() {
            return self.records.get_mut(order);
        }
        self.open
            .as_mut()
            .filter(|_| order == self.records.len())
            .map(|o| &mut o.record)
    }

    /// Ends the sail: an order still open is recorded as unfinished. Returns every record.
    pub fn finish(mut self, last: LedgerSample) -> Vec<TackOrderRecord> {
        if let Some(o) = &mut self.open {
            o.end_attempt(last, AttemptEnd::Unfinished, None);
        }
        self.close(last, OrderOutcome::Unfinished);
        self.records
    }

    fn open_order(&mut self, s: LedgerSample, to: Tack) {
        let upwind = {
            let r = s.wind_direction.to_radians();
            (r.sin(), r.cos())
        };
        let (vmg, axis) = match self.history.front() {
            Some(h) if s.time - h.time > 1.0 => {
                let dt = s.time - h.time;
                let v = ((s.x - h.x) / dt, (s.y - h.y) / dt);
                let up = v.0 * upwind.0 + v.1 * upwind.1;
                if up >= 0.0 {
                    (up, upwind)
                } else {
                    (-up, (-upwind.0, -upwind.1))
                }
            }
            _ => (0.0, upwind),
        };
        self.open = Some(Open {
            record: TackOrderRecord {
                time: s.time,
                to,
                procedures: Vec::new(),
                failed_attempts: 0,
                duration: 0.0,
                outcome: OrderOutcome::Unfinished,
                distance_lost: 0.0,
                wind_speed: s.wind_speed,
                attempts: Vec::new(),
                decision: OrderDecision::default(),
            },
            start: s,
            reference_vmg: vmg,
            axis,
            attempt_start: s,
        });
    }

    fn close(&mut self, s: LedgerSample, outcome: OrderOutcome) {
        if let Some(mut o) = self.open.take() {
            o.record.duration = s.time - o.start.time;
            o.record.outcome = outcome;
            o.record.distance_lost = o.lost(o.start, s);
            self.records.push(o.record);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample(t: f64, x: f64, y: f64) -> LedgerSample {
        LedgerSample {
            time: t,
            x,
            y,
            wind_direction: 0.0,
            wind_speed: 2.0,
        }
    }

    fn started(attempt: u32) -> HelmEvent {
        HelmEvent::AttemptStarted {
            time: 0.0,
            procedure: "BasicTack",
            index: 0,
            to: Tack::Starboard,
            attempt,
        }
    }

    #[test]
    fn measures_time_failures_and_distance_lost() {
        let mut l = TackLedger::new();
        // Beating at 0.5 m/s made good to the north for 10 s.
        for i in 0..=100 {
            let t = i as f64 * 0.1;
            l.step(sample(t, 0.3 * t, 0.5 * t), &[]);
        }
        l.step(sample(10.1, 3.03, 5.05), &[started(1)]);
        l.step(
            sample(12.0, 3.0, 5.2),
            &[
                HelmEvent::AttemptFailed {
                    time: 12.0,
                    procedure: "BasicTack",
                    index: 0,
                    duration: 2.0,
                    recorded: 3.0,
                    in_irons: false,
                },
                started(2),
            ],
        );
        // Done 5 s after the order, having made only 0.45 m north.
        l.step(
            sample(15.1, 2.9, 5.5),
            &[HelmEvent::TackCompleted {
                time: 15.1,
                to: Tack::Starboard,
                duration: 5.0,
                attempts: 2,
            }],
        );
        let r = l.finish(sample(20.0, 0.0, 0.0));
        assert_eq!(r.len(), 1);
        assert_eq!(r[0].outcome, OrderOutcome::Completed);
        assert_eq!(r[0].failed_attempts, 1);
        assert_eq!(r[0].procedures, ["BasicTack", "BasicTack"]);
        assert!((r[0].duration - 5.0).abs() < 1e-9);
        assert!(
            (r[0].distance_lost - (0.5 * 5.0 - 0.45)).abs() < 1e-6,
            "{r:?}"
        );
    }

    #[test]
    fn every_attempt_is_recorded_with_its_end_and_the_orders_loss_is_theirs() {
        let mut l = TackLedger::new();
        for i in 0..=100 {
            let t = i as f64 * 0.1;
            l.step(sample(t, 0.0, 0.5 * t), &[]);
        }
        l.step(sample(10.1, 0.0, 5.05), &[started(1)]);
        assert!(l.wants_selector(), "the order's ranking is asked for");
        let mut selector = crate::helm::selector::PaperSelector::new(1, 30.0, 0.0);
        let mut rng = crate::helm::selector::Scripted::new(vec![0.9]);
        selector.begin_order(&mut rng);
        l.observe(&selector, &["BasicTack"]);
        l.step(
            sample(13.0, 0.0, 5.2),
            &[
                HelmEvent::AttemptFailed {
                    time: 13.0,
                    procedure: "BasicTack",
                    index: 0,
                    duration: 2.9,
                    recorded: 45.0,
                    in_irons: true,
                },
                started(2),
            ],
        );
        selector.record_failure(crate::helm::selector::Failure::Stalled { elapsed_s: 2.9 });
        l.step(
            sample(15.1, 0.0, 5.5),
            &[
                HelmEvent::AttemptSucceeded {
                    time: 15.1,
                    procedure: "BasicTack",
                    index: 0,
                    duration: 2.1,
                    credit: None,
                },
                HelmEvent::TackCompleted {
                    time: 15.1,
                    to: Tack::Starboard,
                    duration: 5.0,
                    attempts: 2,
                },
            ],
        );
        selector.record_success(2.1);
        l.observe(&selector, &["BasicTack"]);
        assert!(!l.wants_selector());
        l.step(sample(20.0, 0.0, 6.0), &[started(1)]);
        l.step(
            sample(21.0, 0.0, 6.2),
            &[HelmEvent::AttemptAbandoned {
                time: 21.0,
                procedure: "BasicTack",
                index: 0,
                elapsed: 1.0,
                reason: crate::helm::AbandonReason::Manual,
            }],
        );
        let r = l.finish(sample(30.0, 0.0, 0.0));
        let a = &r[0].attempts;
        assert_eq!(a.len(), 2);
        assert_eq!(
            (a[0].start, a[0].end, a[0].end_reason, a[0].recorded),
            (10.1, 13.0, AttemptEnd::StallSeen, Some(45.0))
        );
        assert_eq!(
            (a[1].start, a[1].end, a[1].end_reason, a[1].recorded),
            (13.0, 15.1, AttemptEnd::Success, Some(2.1))
        );
        let sum: f64 = a.iter().map(|a| a.distance_lost).sum();
        assert!((sum - r[0].distance_lost).abs() < 1e-9, "{r:?}");
        assert_eq!(r[0].decision.timeout_s, 30.0);
        assert_eq!(r[0].decision.ranking[0].procedure, "BasicTack");
        let cut = &r[1].attempts[0];
        assert_eq!(
            (cut.end_reason, cut.recorded),
            (AttemptEnd::ManualControl, None)
        );
    }

    #[test]
    fn a_credited_success_amends_the_cut_attempts_record_and_records_nothing_itself() {
        use crate::helm::selector::{AgingParams, AgingSelector, Failure, Scripted};
        let names = ["BasicTack", "BasicJibe"];
        let mut l = TackLedger::new();
        let mut selector = AgingSelector::new(2, 30.0, 0.0, AgingParams::default());
        l.step(sample(10.0, 0.0, 0.0), &[started(1)]);
        selector.begin_order(&mut Scripted::new(vec![0.9]));
        l.observe(&selector, &names);
        l.step(
            sample(14.0, 0.0, 1.0),
            &[
                HelmEvent::AttemptFailed {
                    time: 14.0,
                    procedure: "BasicTack",
                    index: 0,
                    duration: 4.0,
                    recorded: 45.0,
                    in_irons: true,
                },
                HelmEvent::AttemptStarted {
                    time: 14.0,
                    procedure: "BasicJibe",
                    index: 1,
                    to: Tack::Starboard,
                    attempt: 2,
                },
            ],
        );
        selector.record_failure(Failure::Stalled { elapsed_s: 4.0 });
        l.observe(&selector, &names);
        l.step(
            sample(15.0, 0.0, 1.5),
            &[HelmEvent::AttemptSucceeded {
                time: 15.0,
                procedure: "BasicJibe",
                index: 1,
                duration: 1.0,
                credit: Some(crate::helm::Credit {
                    procedure: "BasicTack",
                    index: 0,
                    duration: 5.0,
                }),
            }],
        );
        assert!(selector.credit_cut(0, 5.0), "the strategy takes the credit");
        l.observe(&selector, &names);
        let amended = last_recorded(&selector, 0).expect("the cut tack's record");
        assert!(amended < 45.0, "{amended}");
        let r = l.finish(sample(20.0, 0.0, 2.0));
        let a = &r[0].attempts;
        assert_eq!(a[0].recorded, Some(amended), "{a:?}");
        assert_eq!(a[1].recorded, None, "{a:?}");
    }

    #[test]
    fn open_orders_end_unfinished() {
        let mut l = TackLedger::new();
        l.step(sample(0.0, 0.0, 0.0), &[started(1)]);
        let r = l.finish(sample(30.0, 0.0, 0.0));
        assert_eq!(r[0].outcome, OrderOutcome::Unfinished);
        assert_eq!(r[0].duration, 30.0);
        assert_eq!(r[0].attempts[0].end_reason, AttemptEnd::Unfinished);
        assert_eq!(r[0].attempts[0].end, 30.0);
    }
}
