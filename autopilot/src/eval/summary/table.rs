//! The per-day markdown table of `eval summary`, the one the README carries.

use super::{Day, Summary};
use crate::stats::Estimate;

/// `mean ± ci95` with `digits` decimals; `-` without a mean, `± inf` without an interval.
pub fn estimate(e: &Estimate, digits: usize) -> String {
    signed(e, digits, false)
}

/// The same with the mean's sign always written (a difference).
pub fn difference(e: &Estimate, digits: usize) -> String {
    signed(e, digits, true)
}

fn signed(e: &Estimate, digits: usize, sign: bool) -> String {
    if !e.mean.is_finite() {
        return "-".to_string();
    }
    let mean = if sign {
        format!("{:+.*}", digits, e.mean)
    } else {
        format!("{:.*}", digits, e.mean)
    };
    if e.ci95.is_finite() {
        format!("{mean} ± {:.*}", digits, e.ci95)
    } else {
        format!("{mean} ± inf")
    }
}

/// A percentage difference with `digits` decimals: `+14 ± 3 %`.
pub fn percent(e: &Estimate, digits: usize) -> String {
    match difference(e, digits).as_str() {
        "-" => "-".to_string(),
        text => format!("{text} %"),
    }
}

fn mean(e: &Estimate, digits: usize) -> String {
    if e.mean.is_finite() {
        format!("{:.*}", digits, e.mean)
    } else {
        "-".to_string()
    }
}

fn cells(d: &Day, clairvoyant: bool) -> Vec<String> {
    let opt = |e: &Option<Estimate>, f: &dyn Fn(&Estimate) -> String| {
        e.as_ref().map_or("-".to_string(), f)
    };
    let mut c = vec![
        format!(
            "{} ({}{})",
            d.name,
            d.seeds,
            if d.chop { ", chop" } else { "" }
        ),
        estimate(&d.paper, 2),
        estimate(&d.default, 2),
        match mean(&d.vs_paper_pct, 0).as_str() {
            "-" => difference(&d.vs_paper, 2),
            _ => format!(
                "{} ({:+.0} %)",
                difference(&d.vs_paper, 2),
                d.vs_paper_pct.mean
            ),
        },
        estimate(&d.oracle, 2),
        percent(&d.vs_oracle_pct, 0),
        opt(&d.oracle_four, &|e| estimate(e, 2)),
        opt(&d.vs_oracle_four_pct, &|e| percent(e, 0)),
    ];
    if clairvoyant {
        match &d.clairvoyant {
            Some(y) => c.extend([
                estimate(&y.time_four, 2),
                estimate(&y.time_all, 2),
                format!("{} %", estimate(&y.regret_four_pct, 0)),
                format!("{} %", estimate(&y.regret_all_pct, 0)),
            ]),
            None => c.extend(std::iter::repeat_n("-".to_string(), 4)),
        }
    }
    let [paper, default, paired] = &d.mission;
    c.push(format!(
        "{} / {} ({})",
        mean(paper, 0),
        mean(default, 0),
        difference(paired, 1)
    ));
    c.push(format!(
        "{} / {}",
        mean(&d.upwind[0], 1),
        mean(&d.upwind[1], 1)
    ));
    c
}

/// The table: one row per day; the clairvoyant columns when any day has them.
pub fn table(s: &Summary) -> String {
    let clairvoyant = s.days.iter().any(|d| d.clairvoyant.is_some());
    let k = &s.strategy;
    let mut head = vec![
        "day (seeds)".to_string(),
        "paper".to_string(),
        k.clone(),
        format!("{k} vs paper"),
        "oracle (segment)".to_string(),
        format!("{k} vs oracle"),
        "oracle /4 (segment)".to_string(),
        format!("{k} vs oracle /4"),
    ];
    if clairvoyant {
        head.extend(
            [
                "clairvoyant /4",
                "clairvoyant /all",
                "regret /4",
                "regret /all",
            ]
            .map(String::from),
        );
    }
    head.push(format!("mission s paper / {k} (paired)"));
    head.push(format!("upwind m/min paper / {k}"));
    let line = |c: &[String]| format!("| {} |\n", c.join(" | "));
    let mut out = line(&head);
    out.push_str(&line(&vec!["---".to_string(); head.len()]));
    for d in &s.days {
        out.push_str(&line(&cells(d, clairvoyant)));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn estimates_are_written_with_their_interval_or_a_dash() {
        let e = |mean, ci95| Estimate { mean, ci95, n: 10 };
        assert_eq!(estimate(&e(8.166, 0.704), 2), "8.17 ± 0.70");
        assert_eq!(difference(&e(0.54, 1.75), 2), "+0.54 ± 1.75");
        assert_eq!(percent(&e(-13.6, 2.2), 0), "-14 ± 2 %");
        assert_eq!(percent(&e(8.42, 5.04), 1), "+8.4 ± 5.0 %");
        assert_eq!(estimate(&e(3.0, f64::INFINITY), 1), "3.0 ± inf");
        assert_eq!(percent(&e(f64::NAN, 1.0), 0), "-");
    }
}
