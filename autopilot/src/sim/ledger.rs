//! The record of every change of tack ordered during a sail: how long it took, how many
//! attempts failed, and how much distance made good it cost.
//!
//! Distance made good is measured along the wind axis, in the direction the boat was making
//! progress before the order (upwind when beating, downwind when running): the loss is what the
//! boat would have made at its mean velocity made good of the 10 s before the order, minus what
//! it made during the manoeuvre.

use crate::helm::HelmEvent;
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
}

/// Collects the tack orders of one sail.
#[derive(Debug, Clone, Default)]
pub struct TackLedger {
    history: VecDeque<LedgerSample>,
    open: Option<Open>,
    records: Vec<TackOrderRecord>,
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
                    ..
                } => {
                    if *attempt == 1 {
                        self.close(s, OrderOutcome::Abandoned);
                        self.open_order(s, *to);
                    }
                    if let Some(o) = &mut self.open {
                        o.record.procedures.push((*procedure).to_string());
                    }
                }
                HelmEvent::AttemptFailed { .. } => {
                    if let Some(o) = &mut self.open {
                        o.record.failed_attempts += 1;
                    }
                }
                HelmEvent::AttemptAbandoned { .. } => self.close(s, OrderOutcome::Abandoned),
                HelmEvent::TackCompleted { .. } => self.close(s, OrderOutcome::Completed),
                HelmEvent::AttemptSucceeded { .. } => {}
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

    /// Ends the sail: an order still open is recorded as unfinished. Returns every record.
    pub fn finish(mut self, last: LedgerSample) -> Vec<TackOrderRecord> {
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
            },
            start: s,
            reference_vmg: vmg,
            axis,
        });
    }

    fn close(&mut self, s: LedgerSample, outcome: OrderOutcome) {
        if let Some(mut o) = self.open.take() {
            let duration = s.time - o.start.time;
            let made = (s.x - o.start.x) * o.axis.0 + (s.y - o.start.y) * o.axis.1;
            o.record.duration = duration;
            o.record.outcome = outcome;
            o.record.distance_lost = o.reference_vmg * duration - made;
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
    fn open_orders_end_unfinished() {
        let mut l = TackLedger::new();
        l.step(sample(0.0, 0.0, 0.0), &[started(1)]);
        let r = l.finish(sample(30.0, 0.0, 0.0));
        assert_eq!(r[0].outcome, OrderOutcome::Unfinished);
        assert_eq!(r[0].duration, 30.0);
    }
}
