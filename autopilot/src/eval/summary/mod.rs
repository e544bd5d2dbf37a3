//! `autopilot eval summary FILE...`: issue 15's targets checked by a program from eval JSON
//! (schema `windward.eval/2`), not by hand.
//!
//! Each file holds one or more documents (`eval --json` or `eval merge --json` outputs, e.g.
//! the shipped scenarios and the generated families); their days are put together (a day in
//! two documents is refused) and the configured default strategy (the documents'
//! `default_strategy`, which must agree) is judged against `paper`. Nothing is recomputed
//! from runs: every figure is one the eval wrote. [`table`] prints the per-day table the
//! README carries; [`targets`] each target with its verdict; [`course`] what sailing the
//! oracle's procedure would do to the course where the default misses its margin.

pub mod course;
pub mod table;
pub mod targets;

use super::results::{ClairvoyantResult, EvalResults, SCHEMA, ScenarioResult, StrategyResult};
use crate::stats::Estimate;
use std::path::Path;

/// The shipped chop days; the days of the families of the same names are chop days too.
pub const CHOP_DAYS: [&str; 2] = ["light-chop", "strong-gusty"];

/// The rule that makes a chop day, as the summary states it.
pub fn chop_rule() -> String {
    let each = |f: fn(&str) -> String| CHOP_DAYS.map(f).join(", ");
    format!(
        "chop days: the shipped {} and every day of their families ({})",
        each(|d| d.to_string()),
        each(|d| format!("{d}-*"))
    )
}

/// The family of a generated day (`F-S-k`: family `F`, day seed `S`, day `k`); None for
/// another name (a shipped scenario).
pub fn family_of(name: &str) -> Option<&str> {
    let mut parts = name.rsplitn(3, '-');
    let (k, seed, family) = (parts.next()?, parts.next()?, parts.next()?);
    let number = |p: &str| !p.is_empty() && p.bytes().all(|b| b.is_ascii_digit());
    (number(k) && number(seed) && !family.is_empty()).then_some(family)
}

/// Whether a day is a chop day: a shipped chop scenario, or a day of a chop family.
pub fn is_chop_day(name: &str) -> bool {
    CHOP_DAYS.contains(&name) || family_of(name).is_some_and(|f| CHOP_DAYS.contains(&f))
}

/// One document read, with where it came from.
#[derive(Debug, Clone)]
pub struct Document {
    /// The file, and `#K` for the K-th document of a file that holds several.
    pub source: String,
    /// What it says.
    pub results: EvalResults,
}

/// What the summary needs of one day: the default's, the paper's and the oracles' figures.
#[derive(Debug, Clone, PartialEq)]
pub struct Day {
    /// The day's (scenario's) name.
    pub name: String,
    /// The document it came from.
    pub source: String,
    /// Seeds per strategy.
    pub seeds: u64,
    /// Whether it is a chop day ([`is_chop_day`]).
    pub chop: bool,
    /// The paper's time per order, s.
    pub paper: Estimate,
    /// The default's time per order, s.
    pub default: Estimate,
    /// The default against the paper's, paired by seed, s.
    pub vs_paper: Estimate,
    /// The same, %.
    pub vs_paper_pct: Estimate,
    /// The per-segment oracle's time per order (every procedure the eval sailed), s.
    pub oracle: Estimate,
    /// The default against it, paired, %.
    pub vs_oracle_pct: Estimate,
    /// The per-segment oracle over the paper's four, s (None: the eval sailed none of them).
    pub oracle_four: Option<Estimate>,
    /// The default against it, paired, %.
    pub vs_oracle_four_pct: Option<Estimate>,
    /// The default against the clairvoyant yardstick (`--clairvoyant`).
    pub clairvoyant: Option<ClairvoyantResult>,
    /// Mission time, s: the paper's, the default's, and their paired difference.
    pub mission: [Estimate; 3],
    /// Distance made good upwind per minute of beating, m: the paper's and the default's.
    pub upwind: [Estimate; 2],
    /// The day's best fixed procedure and its mission time (None: the document has no
    /// `oracle:static` mission time).
    pub oracle_course: Option<course::OracleCourse>,
}

/// The days of every document, the strategy judged and where they came from.
#[derive(Debug, Clone, PartialEq)]
pub struct Summary {
    /// The default strategy judged against `paper`.
    pub strategy: String,
    /// The mission every document sailed.
    pub mission: String,
    /// Per document: its source, days, seeds, first seed and whether the yardstick ran.
    pub sources: Vec<String>,
    /// Every day, in the documents' order.
    pub days: Vec<Day>,
}

/// Reads the documents of every file (each may hold several, one after the other).
pub fn read_files(paths: &[impl AsRef<Path>]) -> Result<Vec<Document>, String> {
    let mut docs = Vec::new();
    for p in paths {
        let name = p.as_ref().display().to_string();
        let text = std::fs::read_to_string(p).map_err(|e| format!("{name}: cannot read: {e}"))?;
        docs.extend(parse(&name, &text)?);
    }
    Ok(docs)
}

/// The documents of one file's text; errors name the file (and the document when it holds
/// several) and the key.
pub fn parse(name: &str, text: &str) -> Result<Vec<Document>, String> {
    let values = serde_json::Deserializer::from_str(text)
        .into_iter::<serde_json::Value>()
        .collect::<Result<Vec<_>, _>>()
        .map_err(|e| format!("{name}: not JSON: {e}"))?;
    if values.is_empty() {
        return Err(format!("{name}: no eval document (expected {SCHEMA:?})"));
    }
    let several = values.len() > 1;
    values
        .into_iter()
        .enumerate()
        .map(|(i, v)| {
            let source = if several {
                format!("{name}#{}", i + 1)
            } else {
                name.to_string()
            };
            match v.get("schema").and_then(|s| s.as_str()) {
                Some(SCHEMA) => {}
                other => {
                    return Err(format!(
                        "{source}: schema: expected {SCHEMA:?} (autopilot eval --json), got {}",
                        other.map_or("nothing".to_string(), |s| format!("{s:?}"))
                    ));
                }
            }
            let results: EvalResults =
                serde_json::from_value(v).map_err(|e| format!("{source}: {e}"))?;
            Ok(Document { source, results })
        })
        .collect()
}

/// Puts the documents' days together. Refused, naming the document and the key: no
/// document, a document without `default_strategy`, documents of other defaults or missions,
/// a day given twice, a day without the default's, the paper's or the oracle's row, or a
/// row without a figure the targets need.
pub fn summarize(docs: &[Document]) -> Result<Summary, String> {
    let first = docs.first().ok_or("eval summary: no eval document given")?;
    let strategy_of = |d: &Document| {
        d.results.default_strategy.clone().ok_or_else(|| {
            format!(
                "{}: default_strategy: missing (written by an eval before `eval summary`): run \
                 the eval again with this build",
                d.source
            )
        })
    };
    let strategy = strategy_of(first)?;
    if strategy == "paper" {
        return Err(format!(
            "{}: default_strategy: \"paper\": the targets compare the default with the \
             paper's selector, so there is nothing to judge",
            first.source
        ));
    }
    let mut days: Vec<Day> = Vec::new();
    let mut sources = Vec::new();
    for d in docs {
        let r = &d.results;
        let theirs = strategy_of(d)?;
        if theirs != strategy {
            return Err(format!(
                "{}: default_strategy: {theirs:?}, but {} judges {strategy:?}: summarize one \
                 default at a time",
                d.source, first.source
            ));
        }
        if r.mission != first.results.mission {
            return Err(format!(
                "{}: mission: {:?}, but {} sailed {:?}",
                d.source, r.mission, first.source, first.results.mission
            ));
        }
        for (i, sc) in r.scenarios.iter().enumerate() {
            if let Some(other) = days.iter().find(|x| x.name == sc.scenario) {
                return Err(format!(
                    "{}: scenarios[{i}]: day {:?} is in {} too",
                    d.source, sc.scenario, other.source
                ));
            }
            let at = format!("{}: scenarios[{i}] ({})", d.source, sc.scenario);
            days.push(day_of(&at, d, sc, &strategy)?);
        }
        sources.push(format!(
            "{} ({} days, {} seeds from {}{})",
            d.source,
            r.scenarios.len(),
            r.seeds,
            r.first_seed,
            if r.clairvoyant { ", clairvoyant" } else { "" }
        ));
    }
    Ok(Summary {
        strategy,
        mission: first.results.mission.clone(),
        sources,
        days,
    })
}

fn day_of(at: &str, d: &Document, sc: &ScenarioResult, strategy: &str) -> Result<Day, String> {
    let row = |name: &str| {
        sc.strategies
            .iter()
            .find(|r| r.strategy == name)
            .ok_or_else(|| format!("{at}: strategies: no {name:?} row"))
    };
    let (paper, default, oracle) = (row("paper")?, row(strategy)?, row("oracle")?);
    let oracle_course = sc
        .strategies
        .iter()
        .find(|r| r.strategy == "oracle:static")
        .and_then(|r| r.mission_time_s)
        .map(|mission| course::OracleCourse {
            procedure: sc.oracle.clone(),
            mission,
        });
    let need = |r: &StrategyResult, key: &str, e: Option<Estimate>| {
        e.ok_or_else(|| {
            format!(
                "{at}: {}: {key}: missing (written by an eval before `eval summary`): run the \
                 eval again with this build",
                r.strategy
            )
        })
    };
    let mission = |r: &StrategyResult| need(r, "mission_time_s", r.mission_time_s);
    let upwind = |r: &StrategyResult| need(r, "upwind_per_min", r.upwind_per_min);
    let oracle_four = sc.oracle_four.as_ref().map(|o| o.time_per_order);
    let vs_oracle_four_pct = match (oracle_four, default.time_vs_oracle_four_pct) {
        (Some(_), None) => Err(format!(
            "{at}: {strategy}: time_vs_oracle_four_pct: missing beside oracle_four"
        )),
        (_, pct) => Ok(pct),
    }?;
    Ok(Day {
        name: sc.scenario.clone(),
        source: d.source.clone(),
        seeds: d.results.seeds,
        chop: is_chop_day(&sc.scenario),
        paper: paper.time_per_order,
        default: default.time_per_order,
        vs_paper: need(default, "time_vs_paper", default.time_vs_paper)?,
        vs_paper_pct: need(default, "time_vs_paper_pct", default.time_vs_paper_pct)?,
        oracle: oracle.time_per_order,
        vs_oracle_pct: need(default, "time_vs_oracle_pct", default.time_vs_oracle_pct)?,
        oracle_four,
        vs_oracle_four_pct,
        clairvoyant: default.clairvoyant.clone(),
        mission: [
            mission(paper)?,
            mission(default)?,
            need(default, "mission_vs_paper", default.mission_vs_paper)?,
        ],
        upwind: [upwind(paper)?, upwind(default)?],
        oracle_course,
    })
}

impl Summary {
    /// The whole report: what was read, the per-day table and the verdicts.
    pub fn render(&self) -> String {
        format!(
            "default `{}` (tack.strategy of the eval's configuration) against `paper`, mission \
             `{}`\ninputs: {}\n{}\n\n{}\n{}{}",
            self.strategy,
            self.mission,
            self.sources.join("; "),
            chop_rule(),
            table::table(self),
            targets::report(&targets::judge(self)),
            course::report(self)
        )
    }
}

#[cfg(test)]
pub(crate) mod fixture;

#[cfg(test)]
mod tests {
    use super::fixture::{doc, scenario};
    use super::*;

    /// The whole report of a small document, line for line (`golden.md` beside this file):
    /// the table, a miss, a met target and a miss that is not significant.
    #[test]
    fn the_report_of_four_days_is_the_golden_one() {
        let got = super::targets::tests::four_days().render();
        let want = include_str!("golden.md");
        for (k, (g, w)) in got.lines().zip(want.lines()).enumerate() {
            assert_eq!(g, w, "line {}", k + 1);
        }
        assert_eq!(got, want);
    }

    #[test]
    fn chop_days_are_the_shipped_two_and_their_families() {
        for yes in [
            "light-chop",
            "strong-gusty",
            "light-chop-5-0",
            "strong-gusty-101-12",
        ] {
            assert!(is_chop_day(yes), "{yes}");
        }
        assert_eq!(family_of("light-air-101-3"), Some("light-air"));
        assert_eq!(family_of("medium-flat"), None);
        assert_eq!(family_of("-1-2"), None);
        for no in [
            "light-flat",
            "light-chop-x",
            "light-chop-5",
            "light-choppy-5-0",
            "mixed-5-0",
            "light-air-5-0",
        ] {
            assert!(!is_chop_day(no), "{no}");
        }
        assert_eq!(
            chop_rule(),
            "chop days: the shipped light-chop, strong-gusty and every day of their families \
             (light-chop-*, strong-gusty-*)"
        );
    }

    #[test]
    fn documents_of_one_file_and_of_several_are_put_together() {
        let a = serde_json::to_string(&doc(vec![scenario("light-chop", 6.0, 5.0)])).expect("a");
        let b = serde_json::to_string(&doc(vec![scenario("medium-flat", 3.3, 3.2)])).expect("b");
        let docs = parse("two.json", &format!("{a}\n{b}\n")).expect("two documents");
        assert_eq!(docs[1].source, "two.json#2");
        let s = summarize(&docs).expect("summary");
        assert_eq!(s.strategy, "aging");
        assert_eq!(
            s.days
                .iter()
                .map(|d| (d.name.as_str(), d.chop))
                .collect::<Vec<_>>(),
            [("light-chop", true), ("medium-flat", false)]
        );
    }

    #[test]
    fn bad_documents_are_refused_naming_the_file_and_key() {
        let one = doc(vec![scenario("light-chop", 6.0, 5.0)]);
        let text = |d: &EvalResults| serde_json::to_string(d).expect("written");
        let err = |docs: Result<Vec<Document>, String>| {
            docs.and_then(|d| summarize(&d).map(drop))
                .expect_err("refused")
        };
        assert_eq!(
            err(parse("f.json", "")),
            "f.json: no eval document (expected \"windward.eval/2\")"
        );
        assert!(err(parse("f.json", "{")).starts_with("f.json: not JSON: "));
        let shard = r#"{"schema": "windward.eval-shard/1"}"#;
        assert_eq!(
            err(parse("s.json", shard)),
            "s.json: schema: expected \"windward.eval/2\" (autopilot eval --json), got \
             \"windward.eval-shard/1\""
        );
        let mut old = one.clone();
        old.default_strategy = None;
        assert!(
            err(parse("old.json", &text(&old))).starts_with("old.json: default_strategy: missing"),
        );
        let mut no_pct = one.clone();
        no_pct.scenarios[0].strategies[1].time_vs_oracle_pct = None;
        assert!(
            err(parse("p.json", &text(&no_pct))).starts_with(
                "p.json: scenarios[0] (light-chop): aging: time_vs_oracle_pct: missing"
            ),
        );
        let mut no_paper = one.clone();
        no_paper.scenarios[0].strategies.remove(0);
        assert_eq!(
            err(parse("n.json", &text(&no_paper))),
            "n.json: scenarios[0] (light-chop): strategies: no \"paper\" row"
        );
        let twice = format!("{}{}", text(&one), text(&one));
        assert_eq!(
            err(parse("t.json", &twice)),
            "t.json#2: scenarios[0]: day \"light-chop\" is in t.json#1 too"
        );
        let mut other = one.clone();
        other.mission = "station".into();
        other.scenarios[0].scenario = "shifty".into();
        assert_eq!(
            err(parse("m.json", &format!("{}{}", text(&one), text(&other)))),
            "m.json#2: mission: \"station\", but m.json#1 sailed \"paper-trial\""
        );
        assert_eq!(
            summarize(&[]).expect_err("none"),
            "eval summary: no eval document given"
        );
    }
}
