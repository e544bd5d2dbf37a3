//! What the per-order target would cost the course: on every day where the default stands
//! past the per-segment oracle's margin, the mission time of the day's best fixed procedure
//! sailed all day (the `oracle:static` row, a real sail, where the per-segment oracle is a
//! splice of sails) against the default's. Per order a jibe can win where on the course the
//! tack's saved distance wins; this says, day by day, which the seeds show.

use super::table::{difference, estimate};
use super::targets::ORACLE_MARGIN_PCT;
use super::{Day, Summary};
use crate::stats::Estimate;
use std::fmt::Write;

/// The day's best fixed procedure (the static oracle) and its mission time.
#[derive(Debug, Clone, PartialEq)]
pub struct OracleCourse {
    /// The procedure, as the eval names it (the scenario's `oracle`).
    pub procedure: String,
    /// Its mission time sailed all day, s.
    pub mission: Estimate,
}

/// The static oracle's mission time against the default's: their difference (oracle minus
/// default, s) with an unpaired 95 % half width (the root of the sum of the squares, wider
/// than the paired one the seeds would give).
pub fn difference_of(oracle: &Estimate, default: &Estimate) -> Estimate {
    Estimate {
        mean: oracle.mean - default.mean,
        ci95: oracle.ci95.hypot(default.ci95),
        n: oracle.n.min(default.n),
    }
}

fn line(d: &Day, o: &OracleCourse, strategy: &str) -> String {
    let diff = difference_of(&o.mission, &d.mission[1]);
    let verdict = if diff.mean - diff.ci95 > 0.0 {
        "sailing it would lose the course"
    } else if diff.mean + diff.ci95 < 0.0 {
        "sailing it would win the course too"
    } else {
        "no difference the seeds can tell"
    };
    format!(
        "- {}: fixed {} {} s, {strategy} {} s: {} s, {verdict}",
        d.name,
        o.procedure,
        estimate(&o.mission, 1),
        estimate(&d.mission[1], 1),
        difference(&diff, 1)
    )
}

/// The report's section; empty when no day stands past the margin or no document carries the
/// static oracle's mission time.
pub fn report(s: &Summary) -> String {
    let lines: Vec<String> = s
        .days
        .iter()
        .filter(|d| d.vs_oracle_pct.mean > ORACLE_MARGIN_PCT)
        .filter_map(|d| d.oracle_course.as_ref().map(|o| line(d, o, &s.strategy)))
        .collect();
    if lines.is_empty() {
        return String::new();
    }
    let mut out = format!(
        "\nWhere {} stands past the oracle's {ORACLE_MARGIN_PCT} %, the day's best fixed \
         procedure sailed all day (`oracle:static`) against it on the course (mission s; \
         the difference unpaired, so its interval is wider than the seeds'):\n",
        s.strategy
    );
    for l in lines {
        let _ = writeln!(out, "{l}");
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn est(mean: f64, ci95: f64) -> Estimate {
        Estimate { mean, ci95, n: 10 }
    }

    #[test]
    fn the_difference_is_oracle_minus_default_with_the_unpaired_interval() {
        let d = difference_of(&est(415.0, 3.0), &est(390.0, 4.0));
        assert_eq!((d.mean, d.ci95, d.n), (25.0, 5.0, 10));
    }

    #[test]
    fn only_days_past_the_margin_with_the_static_oracle_are_reported() {
        let mut s = super::super::targets::tests::four_days();
        // light-air-5-0 is the one day past 8 %; its static oracle sails 60 +- 2 s, aging 58.
        let text = report(&s);
        assert_eq!(
            text.lines().filter(|l| l.starts_with("- ")).count(),
            1,
            "{text}"
        );
        assert!(
            text.contains(
                "- light-air-5-0: fixed BasicJibe 60.0 ± 2.0 s, aging 58.0 ± 2.0 s: +2.0 ± 2.8 s, \
                 no difference the seeds can tell"
            ),
            "{text}"
        );
        // Slower on the course beyond the interval, then quicker.
        let day = s
            .days
            .iter_mut()
            .find(|d| d.name == "light-air-5-0")
            .expect("day");
        day.oracle_course.as_mut().expect("oracle").mission = est(70.0, 1.0);
        assert!(report(&s).contains("sailing it would lose the course"));
        let day = s
            .days
            .iter_mut()
            .find(|d| d.name == "light-air-5-0")
            .expect("day");
        day.oracle_course.as_mut().expect("oracle").mission = est(50.0, 1.0);
        assert!(report(&s).contains("sailing it would win the course too"));
        // Without the static oracle's mission time (an older document), nothing.
        for d in &mut s.days {
            d.oracle_course = None;
        }
        assert_eq!(report(&s), "");
    }
}
