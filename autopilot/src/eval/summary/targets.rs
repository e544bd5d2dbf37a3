//! Issue 15's targets judged from the days of an `eval summary`: each MET or MISSED, by how
//! much, on which days, and whether a miss is significant at 95 % (its whole interval beyond
//! the target).

use super::table::{difference, percent};
use super::{Day, Summary, family_of};
use crate::stats::Estimate;
use std::fmt::Write;

/// The default must be at least this much faster per tack order than the paper's, %,
/// averaged over all days.
pub const GAIN_VS_PAPER_PCT: f64 = 25.0;

/// The default must be within this much of the per-segment oracle on every day, %.
pub const ORACLE_MARGIN_PCT: f64 = 8.0;

/// A verdict.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Outcome {
    /// The target is met.
    Met,
    /// The target is missed.
    Missed,
    /// The input has no figure to judge it by.
    NotJudged,
}

impl Outcome {
    /// How the report writes it.
    pub fn label(self) -> &'static str {
        match self {
            Outcome::Met => "MET",
            Outcome::Missed => "MISSED",
            Outcome::NotJudged => "NOT JUDGED",
        }
    }
}

/// One day that misses a per-day target.
#[derive(Debug, Clone, PartialEq)]
pub struct Miss {
    /// The day.
    pub day: String,
    /// How far past the target its mean is (in the figure's unit).
    pub by: f64,
    /// Whether its 95 % interval lies wholly past the target.
    pub significant: bool,
    /// The figure, as written.
    pub figure: String,
}

/// One target's verdict.
#[derive(Debug, Clone, PartialEq)]
pub struct Verdict {
    /// The target, in the words.
    pub target: String,
    /// Met, missed or not judged.
    pub outcome: Outcome,
    /// The days that miss it (per-day targets).
    pub misses: Vec<Miss>,
    /// By how much, where, and how sure.
    pub detail: String,
}

/// A per-day target: the figure of each day must stay below `limit` (at or below when not
/// `strict`).
struct PerDay<'a> {
    target: String,
    limit: f64,
    strict: bool,
    unit: &'a str,
    figure: &'a dyn Fn(&Day) -> Option<(Estimate, String)>,
}

fn per_day(days: &[&Day], rule: &PerDay) -> Verdict {
    let mut misses = Vec::new();
    let (mut met, mut surely, mut unjudged) = (0, 0, Vec::new());
    let mut closest: Option<(f64, String)> = None;
    for d in days {
        let Some((e, figure)) = (rule.figure)(d).filter(|(e, _)| e.mean.is_finite()) else {
            unjudged.push(d.name.clone());
            continue;
        };
        let by = e.mean - rule.limit;
        let missed = by > 0.0 || (rule.strict && by == 0.0);
        if missed {
            misses.push(Miss {
                day: d.name.clone(),
                by,
                significant: e.mean - e.ci95 > rule.limit,
                figure,
            });
        } else {
            met += 1;
            surely += usize::from(e.mean + e.ci95 < rule.limit);
            if closest.as_ref().is_none_or(|(b, _)| by > *b) {
                closest = Some((by, format!("{} {figure}", d.name)));
            }
        }
    }
    let judged = met + misses.len();
    let mut detail = if judged == 0 {
        "no day with the figure".to_string()
    } else if misses.is_empty() {
        format!(
            "on all {judged} days, {surely} of them significantly; closest: {}",
            closest.map_or(String::new(), |(_, c)| c)
        )
    } else {
        let listed: Vec<String> = misses
            .iter()
            .map(|m| {
                format!(
                    "{} {} (past the target by {:.2}{}; {})",
                    m.day,
                    m.figure,
                    m.by,
                    rule.unit,
                    if m.significant {
                        "significant"
                    } else {
                        "not significant"
                    }
                )
            })
            .collect();
        let significant = misses.iter().filter(|m| m.significant).count();
        format!(
            "missed on {} of {judged} days, {significant} of them significantly: {}",
            misses.len(),
            listed.join(", ")
        )
    };
    if !unjudged.is_empty() {
        let _ = write!(detail, "; not judged on {}", unjudged.join(", "));
    }
    Verdict {
        target: rule.target.clone(),
        outcome: if judged == 0 {
            Outcome::NotJudged
        } else if misses.is_empty() {
            Outcome::Met
        } else {
            Outcome::Missed
        },
        misses,
        detail,
    }
}

/// The average over days of the default's paired % against the paper's, with the 95 %
/// half width from the days' own (days independent: the root of the sum of their squares,
/// over the number of days).
pub fn average_gain(days: &[&Day]) -> Option<Estimate> {
    let pct: Vec<&Estimate> = days
        .iter()
        .map(|d| &d.vs_paper_pct)
        .filter(|e| e.mean.is_finite())
        .collect();
    if pct.is_empty() {
        return None;
    }
    let n = pct.len() as f64;
    Some(Estimate {
        mean: pct.iter().map(|e| e.mean).sum::<f64>() / n,
        ci95: pct.iter().map(|e| e.ci95 * e.ci95).sum::<f64>().sqrt() / n,
        n: pct.len(),
    })
}

fn gain_verdict(days: &[&Day], strategy: &str) -> Verdict {
    let target = format!(
        "{strategy} at least {GAIN_VS_PAPER_PCT} % faster per tack order than the paper's, \
         averaged over all days"
    );
    let Some(avg) = average_gain(days) else {
        return Verdict {
            target,
            outcome: Outcome::NotJudged,
            misses: Vec::new(),
            detail: "no day with the figure".to_string(),
        };
    };
    let limit = -GAIN_VS_PAPER_PCT;
    let (outcome, how) = if avg.mean <= limit {
        let sure = avg.mean + avg.ci95 < limit;
        (
            Outcome::Met,
            format!(
                "by {:.1} points ({})",
                limit - avg.mean,
                if sure {
                    "significant"
                } else {
                    "not significant"
                }
            ),
        )
    } else {
        let sure = avg.mean - avg.ci95 > limit;
        (
            Outcome::Missed,
            format!(
                "short by {:.1} points ({})",
                avg.mean - limit,
                if sure {
                    "significant"
                } else {
                    "not significant"
                }
            ),
        )
    };
    let (generated, shipped): (Vec<&Day>, Vec<&Day>) =
        days.iter().partition(|d| family_of(&d.name).is_some());
    let groups = match (average_gain(&shipped), average_gain(&generated)) {
        (Some(a), Some(b)) => format!(
            "; the shipped days {} % ({}), the generated ones {} % ({})",
            difference(&a, 1),
            a.n,
            difference(&b, 1),
            b.n
        ),
        _ => String::new(),
    };
    Verdict {
        target,
        outcome,
        misses: Vec::new(),
        detail: format!(
            "{} % over {} days (the mean of each day's paired %; its interval from the days' \
             intervals, days independent), {how}{groups}",
            difference(&avg, 1),
            avg.n
        ),
    }
}

/// Every target the eval JSON can judge, then those it cannot (said so, with where they are
/// measured).
pub fn judge(s: &Summary) -> Vec<Verdict> {
    let all: Vec<&Day> = s.days.iter().collect();
    let chop: Vec<&Day> = s.days.iter().filter(|d| d.chop).collect();
    let k = &s.strategy;
    let vs_paper = |d: &Day| {
        Some((
            d.vs_paper,
            format!(
                "{} s ({:+.1} %)",
                difference(&d.vs_paper, 2),
                d.vs_paper_pct.mean
            ),
        ))
    };
    let vs_oracle = |d: &Day| Some((d.vs_oracle_pct, percent(&d.vs_oracle_pct, 1)));
    let mission = |d: &Day| Some((d.mission[2], format!("{} s", difference(&d.mission[2], 1))));
    let vs_four = |d: &Day| d.vs_oracle_four_pct.map(|e| (e, percent(&e, 1)));
    let mut v = vec![
        per_day(
            &all,
            &PerDay {
                target: format!("{k} never worse than the paper's on any day (time per order)"),
                limit: 0.0,
                strict: false,
                unit: " s",
                figure: &vs_paper,
            },
        ),
        gain_verdict(&all, k),
        per_day(
            &all,
            &PerDay {
                target: format!(
                    "{k} within {ORACLE_MARGIN_PCT} % of the per-segment oracle on every day"
                ),
                limit: ORACLE_MARGIN_PCT,
                strict: false,
                unit: " points",
                figure: &vs_oracle,
            },
        ),
        per_day(
            &all,
            &PerDay {
                target: format!("{k} lower mission time than the paper's on every day"),
                limit: 0.0,
                strict: true,
                unit: " s",
                figure: &mission,
            },
        ),
    ];
    let mut in_chop = per_day(
        &chop,
        &PerDay {
            target: format!(
                "in chop, {k} faster than the per-segment oracle over the paper's four"
            ),
            limit: 0.0,
            strict: true,
            unit: " points",
            figure: &vs_four,
        },
    );
    if chop.is_empty() {
        in_chop.detail = "no chop day in the input".to_string();
    }
    v.push(in_chop);
    for (target, where_) in [
        (
            "station keeping inside its 5 m circle far more than 76 % of the time",
            "not in the eval JSON: the station-keeping measure reports it",
        ),
        (
            "whole loop at least 30,000x real time in chop on one core",
            "not in the eval JSON: `autopilot eval --bench`",
        ),
        (
            "the control step allocates nothing once running",
            "not in the eval JSON: `cargo test -p autopilot --test helm_allocations`",
        ),
    ] {
        v.push(Verdict {
            target: target.to_string(),
            outcome: Outcome::NotJudged,
            misses: Vec::new(),
            detail: where_.to_string(),
        });
    }
    v
}

/// The verdicts as a markdown list.
pub fn report(verdicts: &[Verdict]) -> String {
    let mut s = String::from(
        "Targets (issue 15; 95 % intervals: a miss is significant when its whole interval lies \
         past the target):\n",
    );
    for v in verdicts {
        let _ = writeln!(s, "- **{}**: {}: {}", v.outcome.label(), v.target, v.detail);
    }
    s
}

#[cfg(test)]
pub(crate) mod tests {
    use super::super::fixture::{aging, doc, est, scenario};
    use super::super::{Document, summarize};
    use super::*;
    use crate::eval::results::ClairvoyantResult;

    /// Four days: light-chop and medium-flat met everywhere but chop; a light-air day
    /// worse than the paper's (not significantly), past the oracle by 12 ± 3 % and slower on
    /// the mission (both significant); a strong-gusty family day faster than the oracle over
    /// the four, not significantly.
    pub(crate) fn four_days() -> Summary {
        let mut air = scenario("light-air-5-0", 10.0, 11.0);
        let a = aging(&mut air);
        a.time_vs_paper = Some(est(1.0, 2.0));
        a.time_vs_oracle_pct = Some(est(12.0, 3.0));
        a.mission_vs_paper = Some(est(3.0, 1.0));
        let mut chop = scenario("light-chop", 9.0, 6.0);
        aging(&mut chop).clairvoyant = Some(ClairvoyantResult {
            time_four: est(5.5, 0.2),
            time_all: est(5.25, 0.2),
            regret_four: est(0.5, 0.1),
            regret_all: est(0.75, 0.1),
            regret_four_pct: est(9.0, 2.0),
            regret_all_pct: est(14.0, 2.0),
            orders: 200,
            capped: 0,
        });
        let mut gusty = scenario("strong-gusty-5-0", 5.0, 3.5);
        aging(&mut gusty).time_vs_oracle_four_pct = Some(est(-2.0, 3.0));
        let docs = [
            Document {
                source: "shipped.json".into(),
                results: doc(vec![chop, scenario("medium-flat", 3.3, 3.2)]),
            },
            Document {
                source: "families.json".into(),
                results: doc(vec![air, gusty]),
            },
        ];
        summarize(&docs).expect("summary")
    }

    fn outcomes(v: &[Verdict]) -> Vec<Outcome> {
        v.iter().map(|v| v.outcome).collect()
    }

    #[test]
    fn a_miss_a_met_and_a_miss_that_is_not_significant() {
        let v = judge(&four_days());
        use Outcome::*;
        assert_eq!(
            outcomes(&v),
            [
                Missed, Missed, Missed, Missed, Missed, NotJudged, NotJudged, NotJudged
            ]
        );
        // Worse than the paper's on the light-air day only, within its interval.
        assert_eq!(v[0].misses.len(), 1);
        assert_eq!(v[0].misses[0].day, "light-air-5-0");
        assert!(!v[0].misses[0].significant);
        // Past the oracle's 8 % by 4 points there, significantly.
        assert_eq!(v[2].misses.len(), 1);
        assert!((v[2].misses[0].by - 4.0).abs() < 1e-9 && v[2].misses[0].significant);
        assert!(v[3].misses[0].significant);
        // In chop: light-chop 5 % above the oracle over the four (a significant miss),
        // strong-gusty-5-0 below it: met there.
        assert_eq!(v[4].misses.len(), 1);
        assert_eq!(v[4].misses[0].day, "light-chop");
        assert!(
            v[4].detail
                .contains("missed on 1 of 2 days, 1 of them significantly")
        );
    }

    #[test]
    fn the_average_gain_takes_every_day_and_their_intervals() {
        let s = four_days();
        let days: Vec<&Day> = s.days.iter().collect();
        let avg = average_gain(&days).expect("days");
        let pct = [
            100.0 * (6.0 / 9.0 - 1.0),
            100.0 * (3.2 / 3.3 - 1.0),
            10.0,
            -30.0,
        ];
        assert!(
            (avg.mean - pct.iter().sum::<f64>() / 4.0).abs() < 1e-9,
            "{avg:?}"
        );
        let ci = pct.iter().map(|p| (p / 10.0).powi(2)).sum::<f64>().sqrt() / 4.0;
        assert!((avg.ci95 - ci).abs() < 1e-9, "{avg:?}");
        // Short of -25 % by about 11 points, the interval wholly above: significant.
        let v = gain_verdict(&days, "aging");
        assert_eq!(v.outcome, Outcome::Missed);
        assert!(
            v.detail.contains(
                "short by 10.9 points (significant); the shipped days -18.2 ± 1.7 % \
                 (2), the generated ones -10.0 ± 1.6 % (2)"
            ),
            "{}",
            v.detail
        );
        // Only the two big gains: met, by 6.7 points.
        let v = gain_verdict(&[&s.days[0], &s.days[3]], "aging");
        assert_eq!(v.outcome, Outcome::Met);
        assert!(
            v.detail
                .contains("by 6.7 points (significant); the shipped days -33.3"),
            "{}",
            v.detail
        );
    }

    #[test]
    fn every_day_met_says_so_with_the_closest_day() {
        let s = four_days();
        let met: Vec<&Day> = s
            .days
            .iter()
            .filter(|d| d.name != "light-air-5-0")
            .collect();
        let v = per_day(
            &met,
            &PerDay {
                target: "never worse".into(),
                limit: 0.0,
                strict: false,
                unit: " s",
                figure: &|d: &Day| Some((d.vs_paper, difference(&d.vs_paper, 2))),
            },
        );
        assert_eq!(v.outcome, Outcome::Met);
        assert_eq!(
            v.detail,
            "on all 3 days, 3 of them significantly; closest: medium-flat -0.10 ± 0.01"
        );
    }

    #[test]
    fn no_figure_and_no_chop_day_are_not_judged() {
        let mut s = four_days();
        s.days.retain(|d| !d.chop);
        s.days[0].vs_oracle_pct.mean = f64::NAN;
        let v = judge(&s);
        assert_eq!(v[4].outcome, Outcome::NotJudged);
        assert_eq!(v[4].detail, "no chop day in the input");
        assert!(
            v[2].detail.ends_with("; not judged on medium-flat"),
            "{}",
            v[2].detail
        );
    }
}
