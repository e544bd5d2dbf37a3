//! What one run of the evaluation keeps: its counted tack orders, the course figures and, with
//! the clairvoyant yardstick, each order against its clairvoyant times. Every number is
//! written exactly ([`super::exact`]), so a sharded evaluation merges bit for bit.

use super::clairvoyant::OrderYardstick;
use crate::sim::{self, OrderOutcome, SimReport};
use serde::{Deserialize, Serialize};

/// One counted tack order.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct OrderData {
    /// Time of the order, s.
    #[serde(with = "super::exact")]
    pub time: f64,
    /// Seconds from the order to completion (or to the end, a lower bound).
    #[serde(with = "super::exact")]
    pub duration: f64,
    /// Failed attempts.
    pub failed: u32,
    /// Distance made good lost, m.
    #[serde(with = "super::exact")]
    pub distance_lost: f64,
}

/// What a run gives the evaluation.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RunData {
    /// Its counted orders ([`counted_orders`]).
    pub orders: Vec<OrderData>,
    /// The time to sail the whole mission, s (`course.mission_time_s`).
    #[serde(with = "super::exact")]
    pub mission_time_s: f64,
    /// Distance made good upwind per minute of beating, m (NaN without beating).
    #[serde(with = "super::exact")]
    pub upwind_per_min: f64,
    /// Each order against its clairvoyant times, when the yardstick ran.
    pub yardstick: Option<Vec<OrderYardstick>>,
}

impl OrderData {
    /// What the evaluation keeps of an order.
    pub fn of(o: &sim::TackOrderRecord) -> Self {
        Self {
            time: o.time,
            duration: o.duration,
            failed: o.failed_attempts,
            distance_lost: o.distance_lost,
        }
    }
}

impl RunData {
    /// The run's data from its report, orders counted against `timeout`.
    pub fn of(report: &SimReport, timeout: f64) -> Self {
        Self {
            orders: counted_orders(&report.orders, timeout)
                .iter()
                .map(OrderData::of)
                .collect(),
            mission_time_s: report.course.mission_time_s,
            upwind_per_min: report.course.upwind_made_good_per_min.unwrap_or(f64::NAN),
            yardstick: None,
        }
    }
}

/// The figures of one run.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct RunFigures {
    /// Mean seconds from order to completion (NaN without an order).
    pub time_per_order: f64,
    /// Failed attempts per order.
    pub failed_per_order: f64,
    /// Distance made good lost per order, m.
    pub distance_lost: f64,
    /// Orders counted.
    pub orders: f64,
}

/// The orders of a report that count. An order still under way at the end counts (with the
/// time it had run, a lower bound) once it has run longer than the timeout, so that a strategy
/// stuck on a hopeless manoeuvre is not flattered by leaving it unfinished.
pub fn counted_orders(orders: &[sim::TackOrderRecord], timeout: f64) -> Vec<sim::TackOrderRecord> {
    orders
        .iter()
        .filter(|o| {
            o.outcome == OrderOutcome::Completed
                || (o.outcome == OrderOutcome::Unfinished && o.duration >= timeout)
        })
        .cloned()
        .collect()
}

/// The figures of a run from its counted orders.
pub fn figures_of(counted: &[OrderData]) -> RunFigures {
    let n = counted.len() as f64;
    let mean = |f: &dyn Fn(&OrderData) -> f64| {
        if counted.is_empty() {
            f64::NAN
        } else {
            counted.iter().map(f).sum::<f64>() / n
        }
    };
    RunFigures {
        time_per_order: mean(&|o| o.duration),
        failed_per_order: mean(&|o| f64::from(o.failed)),
        distance_lost: mean(&|o| o.distance_lost),
        orders: n,
    }
}

/// A run's orders against the clairvoyant times: the mean regret per completed order over
/// the four and over every procedure, s, and the same as a percentage of the clairvoyant
/// time (100 x (sum of the strategy's times / sum of the clairvoyant ones - 1)); NaN
/// without a completed order.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RunRegret {
    /// Mean clairvoyant time over the four, s.
    pub time_four: f64,
    /// Mean clairvoyant time over every procedure, s.
    pub time_all: f64,
    /// Mean regret against the four, s.
    pub regret_four: f64,
    /// Mean regret against every procedure, s.
    pub regret_all: f64,
    /// Regret against the four, %.
    pub pct_four: f64,
    /// Regret against every procedure, %.
    pub pct_all: f64,
    /// Orders no branch completed within the cap.
    pub capped: usize,
    /// Completed orders measured.
    pub orders: usize,
}

/// The regret of one run's yardstick.
pub fn regret_of(y: &[OrderYardstick]) -> RunRegret {
    let done: Vec<&OrderYardstick> = y.iter().filter(|o| o.actual.is_finite()).collect();
    let sum = |f: fn(&OrderYardstick) -> f64| done.iter().map(|o| f(o)).sum::<f64>();
    let n = done.len() as f64;
    let (actual, four, all) = (sum(|o| o.actual), sum(|o| o.best_four), sum(|o| o.best_all));
    let per = |v: f64| if done.is_empty() { f64::NAN } else { v / n };
    let pct = |best: f64| {
        if done.is_empty() || best <= 0.0 {
            f64::NAN
        } else {
            100.0 * (actual / best - 1.0)
        }
    };
    RunRegret {
        time_four: per(four),
        time_all: per(all),
        regret_four: per(actual - four),
        regret_all: per(actual - all),
        pct_four: pct(four),
        pct_all: pct(all),
        capped: y.iter().filter(|o| o.capped).count(),
        orders: done.len(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sim::TackOrderRecord;
    use sailing::Tack;

    fn order(duration: f64, failed: u32, outcome: OrderOutcome) -> TackOrderRecord {
        TackOrderRecord {
            time: 0.0,
            to: Tack::Port,
            procedures: vec!["BasicTack".into()],
            failed_attempts: failed,
            duration,
            outcome,
            distance_lost: duration / 10.0,
            wind_speed: 2.0,
            attempts: Vec::new(),
            decision: Default::default(),
        }
    }

    fn data(orders: &[TackOrderRecord]) -> Vec<OrderData> {
        orders.iter().map(OrderData::of).collect()
    }

    #[test]
    fn orders_cut_off_do_not_count_and_hopeless_ones_do() {
        let orders = [
            order(4.0, 0, OrderOutcome::Completed),
            order(40.0, 1, OrderOutcome::Completed),
            order(3.0, 0, OrderOutcome::Abandoned),
            // Still under way at the end: counted only past the timeout, as a lower bound.
            order(5.0, 0, OrderOutcome::Unfinished),
            order(90.0, 2, OrderOutcome::Unfinished),
        ];
        let f = figures_of(&data(&counted_orders(&orders, 30.0)));
        assert_eq!(f.orders, 3.0);
        assert_eq!(f.time_per_order, (4.0 + 40.0 + 90.0) / 3.0);
        assert_eq!(f.failed_per_order, 1.0);
        assert!(figures_of(&[]).time_per_order.is_nan());
    }

    #[test]
    fn regret_is_against_each_oracle_over_completed_orders() {
        let y = |actual: f64, four: f64, all: f64, capped: bool| OrderYardstick {
            time: 0.0,
            actual,
            best_four: four,
            best_all: all,
            procedure: "BasicTack".into(),
            capped,
        };
        let r = regret_of(&[
            y(6.0, 4.0, 3.0, false),
            y(4.0, 4.0, 3.0, false),
            y(f64::NAN, 90.0, 90.0, true),
        ]);
        assert_eq!(r.orders, 2);
        assert_eq!(r.capped, 1);
        assert_eq!((r.time_four, r.time_all), (4.0, 3.0));
        assert_eq!((r.regret_four, r.regret_all), (1.0, 2.0));
        assert_eq!((r.pct_four, r.pct_all), (25.0, 100.0 * (10.0 / 6.0 - 1.0)));
        assert!(regret_of(&[]).regret_all.is_nan());
    }
}
