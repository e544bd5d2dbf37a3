//! The report of one simulated sail: the summary `autopilot sim` prints, and the JSON document
//! of `autopilot sim --json` (its schema is documented in README.md; `schema` names its version).

use super::course::CourseFigures;
use super::ledger::{OrderOutcome, TackOrderRecord};
use super::{Setup, SimOptions};
use crate::helm::{Helm, HelmEvent};
use crate::pilot::health::FaultEvent;
use drivers::sim::TruthState;
use serde::{Deserialize, Serialize};
use std::fmt::Write;

/// The version of the JSON document (`windward.sim/1` is replaced; README says how to
/// migrate).
pub const SCHEMA: &str = "windward.sim/2";

/// Attempts of one procedure during the sail.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ProcedureSummary {
    /// Procedure name.
    pub name: String,
    /// Attempts started.
    pub attempts: u32,
    /// Attempts that succeeded.
    pub successes: u32,
    /// Attempts that timed out.
    pub failures: u32,
    /// Attempts cut off (new order, manual control, sensor fault), not recorded by the selector.
    pub abandoned: u32,
    /// Durations of the successful attempts, s.
    pub success_times_s: Vec<f64>,
    /// Mean of `success_times_s`, or null.
    pub mean_success_time_s: Option<f64>,
    /// The selector's weight at its last sort (lower is tried first).
    pub final_weight: Option<f64>,
}

/// The tack orders in figures.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct OrdersSummary {
    /// Orders given.
    pub count: usize,
    /// Completed.
    pub completed: usize,
    /// Cut off.
    pub abandoned: usize,
    /// Still under way at the end.
    pub unfinished: usize,
    /// Mean time from order to completion over the completed orders, s (fallbacks included).
    pub mean_time_s: Option<f64>,
    /// Failed attempts per completed order.
    pub failed_attempts_per_order: Option<f64>,
    /// Mean distance made good lost per completed order, m.
    pub mean_distance_lost_m: Option<f64>,
}

/// A mark reached.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MarkReached {
    /// Time, s.
    pub time: f64,
    /// Waypoint name.
    pub name: String,
}

/// Where the boat ended.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct FinalState {
    /// East of the mission's origin, m.
    pub x: f64,
    /// North of the mission's origin, m.
    pub y: f64,
    /// Heading, degrees.
    pub heading: f64,
    /// Speed through the water, m/s.
    pub speed: f64,
}

/// The report of one sail.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SimReport {
    /// `windward.sim/2`.
    pub schema: String,
    /// Scenario name.
    pub scenario: String,
    /// Mission name.
    pub mission: String,
    /// Seed.
    pub seed: u64,
    /// Simulated seconds.
    pub duration_s: f64,
    /// Control steps per second.
    pub control_hz: f64,
    /// Selection strategy: `aging`, `paper`, `adaptive` or `fixed:NAME`.
    pub strategy: String,
    /// Tack orders in figures.
    pub tack_orders: OrdersSummary,
    /// Per procedure, in the configured order.
    pub procedures: Vec<ProcedureSummary>,
    /// Every tack order.
    pub orders: Vec<TackOrderRecord>,
    /// Marks reached, in order.
    pub marks_reached: Vec<MarkReached>,
    /// Distance sailed over ground, m.
    pub distance_sailed_m: f64,
    /// Sensor faults raised and cleared.
    pub faults: Vec<FaultEvent>,
    /// Where the boat ended.
    pub final_state: FinalState,
    /// The mission's laps and the distance made good upwind (`windward.sim/2`; absent, as in
    /// /1, only when never measured).
    #[serde(default, skip_serializing_if = "CourseFigures::is_empty")]
    pub course: CourseFigures,
}

impl SimReport {
    /// An empty report for this run.
    pub fn new(setup: &Setup, opts: &SimOptions, procedures: &[String]) -> Self {
        Self {
            schema: SCHEMA.to_string(),
            scenario: setup.scenario.name.clone(),
            mission: setup.mission.name().to_string(),
            seed: opts.seed,
            duration_s: opts.duration,
            control_hz: opts.control_hz,
            strategy: opts.strategy.name(),
            tack_orders: OrdersSummary::default(),
            procedures: procedures
                .iter()
                .map(|n| ProcedureSummary {
                    name: n.clone(),
                    attempts: 0,
                    successes: 0,
                    failures: 0,
                    abandoned: 0,
                    success_times_s: Vec::new(),
                    mean_success_time_s: None,
                    final_weight: None,
                })
                .collect(),
            orders: Vec::new(),
            marks_reached: Vec::new(),
            distance_sailed_m: 0.0,
            faults: Vec::new(),
            final_state: FinalState::default(),
            course: CourseFigures::default(),
        }
    }

    /// Counts one helm event.
    pub fn record_helm_event(&mut self, e: &HelmEvent) {
        let (index, f): (usize, fn(&mut ProcedureSummary, &HelmEvent)) = match e {
            HelmEvent::AttemptStarted { index, .. } => (*index, |p, _| p.attempts += 1),
            HelmEvent::AttemptSucceeded { index, .. } => (*index, |p, e| {
                p.successes += 1;
                if let HelmEvent::AttemptSucceeded { duration, .. } = e {
                    p.success_times_s.push(*duration);
                }
            }),
            HelmEvent::AttemptFailed { index, .. } => (*index, |p, _| p.failures += 1),
            HelmEvent::AttemptAbandoned { index, .. } => (*index, |p, _| p.abandoned += 1),
            HelmEvent::TackCompleted { .. } => return,
        };
        if let Some(p) = self.procedures.get_mut(index) {
            f(p, e);
        }
    }

    /// Notes a mark reached.
    pub fn record_mark(&mut self, time: f64, name: &str) {
        self.marks_reached.push(MarkReached {
            time,
            name: name.to_string(),
        });
    }

    /// The report as `windward.sim/1` wrote it: the same document without what /2 added.
    pub fn as_v1(&self) -> Self {
        let mut r = self.clone();
        r.schema = "windward.sim/1".to_string();
        r.course = CourseFigures::default();
        for o in &mut r.orders {
            o.attempts.clear();
            o.decision = Default::default();
        }
        r
    }

    /// Closes the report with the tack orders, the final state and the selector's weights.
    pub fn finish(&mut self, orders: Vec<TackOrderRecord>, truth: &TruthState, helm: &Helm) {
        let done: Vec<&TackOrderRecord> = orders
            .iter()
            .filter(|o| o.outcome == OrderOutcome::Completed)
            .collect();
        let mean = |v: Vec<f64>| {
            if v.is_empty() {
                None
            } else {
                Some(v.iter().sum::<f64>() / v.len() as f64)
            }
        };
        self.tack_orders = OrdersSummary {
            count: orders.len(),
            completed: done.len(),
            abandoned: orders
                .iter()
                .filter(|o| o.outcome == OrderOutcome::Abandoned)
                .count(),
            unfinished: orders
                .iter()
                .filter(|o| o.outcome == OrderOutcome::Unfinished)
                .count(),
            mean_time_s: mean(done.iter().map(|o| o.duration).collect()),
            failed_attempts_per_order: mean(
                done.iter().map(|o| f64::from(o.failed_attempts)).collect(),
            ),
            mean_distance_lost_m: mean(done.iter().map(|o| o.distance_lost).collect()),
        };
        self.orders = orders;
        for p in &mut self.procedures {
            p.mean_success_time_s = mean(p.success_times_s.clone());
        }
        for r in helm.selector().ranking() {
            if let Some(p) = self.procedures.get_mut(r.procedure) {
                p.final_weight = Some(r.weight);
            }
        }
        self.final_state = FinalState {
            x: truth.x,
            y: truth.y,
            heading: truth.heading,
            speed: truth.speed_through_water,
        };
    }

    /// The human-readable summary.
    pub fn summary(&self) -> String {
        let mut s = String::new();
        let o = &self.tack_orders;
        let opt = |v: Option<f64>, unit: &str| match v {
            Some(x) => format!("{x:.1} {unit}"),
            None => "-".to_string(),
        };
        let _ = writeln!(
            s,
            "{} on {} (seed {}, {} s, strategy {})",
            self.mission, self.scenario, self.seed, self.duration_s, self.strategy
        );
        let _ = writeln!(
            s,
            "tack orders: {} ({} completed, {} cut off, {} unfinished); mean time {}, \
             failed attempts per order {}, distance made good lost {}",
            o.count,
            o.completed,
            o.abandoned,
            o.unfinished,
            opt(o.mean_time_s, "s"),
            o.failed_attempts_per_order
                .map(|v| format!("{v:.2}"))
                .unwrap_or_else(|| "-".into()),
            opt(o.mean_distance_lost_m, "m"),
        );
        let _ = writeln!(
            s,
            "{:<24} {:>8} {:>9} {:>8} {:>9} {:>10} {:>8}",
            "procedure", "attempts", "successes", "failures", "cut off", "mean time", "weight"
        );
        for p in &self.procedures {
            let _ = writeln!(
                s,
                "{:<24} {:>8} {:>9} {:>8} {:>9} {:>10} {:>8}",
                p.name,
                p.attempts,
                p.successes,
                p.failures,
                p.abandoned,
                opt(p.mean_success_time_s, "s"),
                p.final_weight
                    .map(|w| format!("{w:.2}"))
                    .unwrap_or_else(|| "-".into()),
            );
        }
        let marks: Vec<&str> = self.marks_reached.iter().map(|m| m.name.as_str()).collect();
        let _ = writeln!(s, "marks reached: {} [{}]", marks.len(), marks.join(" "));
        let _ = writeln!(s, "distance sailed: {:.0} m", self.distance_sailed_m);
        let raised = self
            .faults
            .iter()
            .filter(|f| matches!(f, FaultEvent::FaultRaised { .. }))
            .count();
        if raised > 0 {
            let _ = writeln!(s, "sensor faults raised: {raised}");
        }
        s
    }
}
