//! Per-procedure tack statistics from tack events: each attempt's time against the wind speed
//! and the success rate. One computation for the console's statistics pane
//! ([`crate::ui::stats`]) and the report's picture (`windward export --plot`,
//! [`crate::export::plot`]).
//!
//! An attempt counts when it ends: `succeeded` is a success; `failed` (timed out) and
//! `in_irons` are failures; `abandoned` (cut off by a new order or by manual control, which
//! the selector does not record either), `started` and `completed` are not attempts' ends.

use link::dialect::TackEventKind;

/// How an attempt ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Outcome {
    /// Completed within the timeout.
    Success,
    /// Timed out, or given up in irons.
    Failure,
}

impl Outcome {
    /// The outcome an event ends an attempt with, None for events that end none.
    pub fn of(kind: TackEventKind) -> Option<Self> {
        match kind {
            TackEventKind::Succeeded => Some(Self::Success),
            TackEventKind::Failed | TackEventKind::InIrons => Some(Self::Failure),
            TackEventKind::Started | TackEventKind::Abandoned | TackEventKind::Completed => None,
        }
    }
}

/// One attempt's end.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Point {
    /// True wind speed then, m/s (NaN when unknown).
    pub wind_speed: f64,
    /// The attempt's time, s.
    pub time: f64,
    /// How it ended.
    pub outcome: Outcome,
    /// Its number among every procedure's attempts, in order, from 1.
    pub order: usize,
}

/// One procedure's attempts.
#[derive(Debug, Clone, PartialEq)]
pub struct ProcedureStats {
    /// The procedure's name.
    pub name: String,
    /// Its attempts' ends, in order.
    pub points: Vec<Point>,
}

impl ProcedureStats {
    /// Attempts that ended.
    pub fn attempts(&self) -> usize {
        self.points.len()
    }

    /// Successful attempts.
    pub fn successes(&self) -> usize {
        self.points
            .iter()
            .filter(|p| p.outcome == Outcome::Success)
            .count()
    }

    /// Successes over attempts, None before any attempt.
    pub fn success_rate(&self) -> Option<f64> {
        (self.attempts() > 0).then(|| self.successes() as f64 / self.attempts() as f64)
    }

    /// The median time of the successful attempts, s.
    pub fn median_success_time(&self) -> Option<f64> {
        let mut t: Vec<f64> = self
            .points
            .iter()
            .filter(|p| p.outcome == Outcome::Success)
            .map(|p| p.time)
            .collect();
        t.sort_by(f64::total_cmp);
        let n = t.len();
        match n {
            0 => None,
            _ if n % 2 == 1 => Some(t[n / 2]),
            _ => Some((t[n / 2 - 1] + t[n / 2]) / 2.0),
        }
    }
}

/// Groups attempts' ends, `(procedure, event kind, duration s, wind speed m/s)`, by procedure
/// in the order the procedures first appear; events that end no attempt are left out.
pub fn by_procedure<'a>(
    events: impl IntoIterator<Item = (&'a str, TackEventKind, f64, Option<f64>)>,
) -> Vec<ProcedureStats> {
    let mut out: Vec<ProcedureStats> = Vec::new();
    let mut order = 0;
    for (name, kind, time, wind) in events {
        let Some(outcome) = Outcome::of(kind) else {
            continue;
        };
        order += 1;
        let point = Point {
            wind_speed: wind.unwrap_or(f64::NAN),
            time,
            outcome,
            order,
        };
        match out.iter_mut().find(|s| s.name == name) {
            Some(s) => s.points.push(point),
            None => out.push(ProcedureStats {
                name: name.to_owned(),
                points: vec![point],
            }),
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use TackEventKind as K;

    #[test]
    fn attempts_are_grouped_and_counted_by_their_end() {
        let s = by_procedure([
            ("BasicTack", K::Started, 0.0, Some(3.0)),
            ("BasicTack", K::Failed, 30.0, Some(3.0)),
            ("TackSheetOut", K::Started, 0.0, Some(3.1)),
            ("TackSheetOut", K::Succeeded, 12.5, Some(3.1)),
            ("", K::Completed, 42.5, Some(3.1)),
            ("BasicTack", K::Succeeded, 14.0, None),
            ("BasicTack", K::Abandoned, 3.0, None),
            ("BasicTack", K::InIrons, 9.0, Some(2.0)),
            ("BasicTack", K::Succeeded, 16.0, Some(2.5)),
        ]);
        assert_eq!(s.len(), 2);
        assert_eq!(s[0].name, "BasicTack");
        assert_eq!((s[0].attempts(), s[0].successes()), (4, 2));
        assert_eq!(s[0].success_rate(), Some(0.5));
        assert_eq!(s[0].median_success_time(), Some(15.0));
        assert!(s[0].points[1].wind_speed.is_nan());
        assert_eq!(
            s[0].points.iter().map(|p| p.order).collect::<Vec<_>>(),
            [1, 3, 4, 5]
        );
        assert_eq!(s[1].success_rate(), Some(1.0));
        assert_eq!(by_procedure([]).len(), 0);
    }
}
