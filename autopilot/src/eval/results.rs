//! The evaluation's results (`autopilot eval --json`, schema `windward.eval/2`) and how they
//! are made from the runs: per scenario and strategy the means over seeds with 95 %
//! confidence intervals, the paired differences against the paper's selector, the two
//! after-the-fact oracles, the sailor's figures and the clairvoyant regret.

use super::ORACLE_SEGMENT_S;
use super::figures::{OrderData, RunData, RunFigures, figures_of, regret_of};
use super::plan::PlanHeader;
use crate::helm::procedure::PAPER_NAMES;
use crate::stats::{Estimate, paired_difference, paired_ratio_pct};
use serde::{Deserialize, Serialize};
use std::fmt::Write;

/// The version of the JSON document.
pub const SCHEMA: &str = "windward.eval/2";

/// The clairvoyant yardstick's figures of one strategy on one scenario.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ClairvoyantResult {
    /// Mean clairvoyant time per order over the paper's four procedures, s.
    pub time_four: Estimate,
    /// Mean clairvoyant time per order over every procedure the helm can carry, s.
    pub time_all: Estimate,
    /// Mean regret per order against the four, s.
    pub regret_four: Estimate,
    /// Mean regret per order against every procedure, s.
    pub regret_all: Estimate,
    /// Regret against the four, % of the clairvoyant time.
    pub regret_four_pct: Estimate,
    /// Regret against every procedure, %.
    pub regret_all_pct: Estimate,
    /// Orders measured (completed), over every seed.
    pub orders: usize,
    /// Orders no branch completed within the cap (their clairvoyant time is the cap).
    pub capped: usize,
}

/// One strategy on one scenario.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct StrategyResult {
    /// `paper`, `aging`, `adaptive`, `fixed:NAME`, `oracle` or `oracle:static`.
    pub strategy: String,
    /// Mean time per tack order, s.
    pub time_per_order: Estimate,
    /// Failed attempts per tack order.
    pub failed_per_order: Estimate,
    /// Distance made good lost per tack order, m.
    pub distance_lost_m: Estimate,
    /// Tack orders per run.
    pub orders_per_run: Estimate,
    /// Paired difference of time per order against the paper's selector, s (negative: faster).
    pub time_vs_paper: Option<Estimate>,
    /// Time per order against the paper's selector, paired by seed, % (100 x (the ratio of
    /// the means - 1), [`paired_ratio_pct`]); null for `paper`.
    #[serde(default)]
    pub time_vs_paper_pct: Option<Estimate>,
    /// Time per order against the per-segment oracle over every procedure the plan sails,
    /// paired by seed, %; null for `oracle`.
    #[serde(default)]
    pub time_vs_oracle_pct: Option<Estimate>,
    /// Time per order against the per-segment oracle over the paper's four procedures
    /// ([`ScenarioResult::oracle_four`]), paired by seed, %; null for `oracle` and where
    /// the plan sails none of the four.
    #[serde(default)]
    pub time_vs_oracle_four_pct: Option<Estimate>,
    /// Time to sail the whole mission (mean lap), s; null for the segment oracle.
    pub mission_time_s: Option<Estimate>,
    /// Paired difference of the mission time against the paper's selector, s.
    pub mission_vs_paper: Option<Estimate>,
    /// Distance made good upwind per minute of beating, m; null for the segment oracle.
    pub upwind_per_min: Option<Estimate>,
    /// The clairvoyant yardstick (`--clairvoyant`; the learning strategies only).
    pub clairvoyant: Option<ClairvoyantResult>,
}

/// Every strategy on one scenario.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ScenarioResult {
    /// Scenario name.
    pub scenario: String,
    /// The fixed procedure `oracle:static` uses here.
    pub oracle: String,
    /// The procedure `oracle` uses in each segment of [`ORACLE_SEGMENT_S`], in time order.
    #[serde(default)]
    pub oracle_segments: Vec<String>,
    /// One row per strategy, then `oracle:static`, then `oracle` last.
    pub strategies: Vec<StrategyResult>,
    /// The per-segment oracle over the paper's four procedures only (`oracle` picks among
    /// every procedure the plan sails); null where the plan sails none of the four.
    #[serde(default)]
    pub oracle_four: Option<OracleFour>,
}

/// The per-segment oracle restricted to the paper's four procedures.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct OracleFour {
    /// The procedure it uses in each segment, in time order.
    pub segments: Vec<String>,
    /// Mean time per tack order, s.
    pub time_per_order: Estimate,
}

/// The document `autopilot eval --json` prints.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct EvalResults {
    /// `windward.eval/2`.
    pub schema: String,
    /// Mission name.
    pub mission: String,
    /// Seeds per cell.
    pub seeds: u64,
    /// The first seed (seeds `first_seed ..= first_seed + seeds - 1`).
    pub first_seed: u64,
    /// Simulated seconds per run (null: each scenario's own duration).
    pub duration_s: Option<f64>,
    /// Whether the clairvoyant yardstick ran.
    pub clairvoyant: bool,
    /// The strategy the configuration names (`tack.strategy`): the default judged against
    /// the paper's (`eval summary`). Null in documents merged from older shard files.
    #[serde(default)]
    pub default_strategy: Option<String>,
    /// Per scenario.
    pub scenarios: Vec<ScenarioResult>,
}

fn col<T>(runs: &[T], f: impl Fn(&T) -> f64) -> Vec<f64> {
    runs.iter().map(f).collect()
}

fn row(
    name: String,
    figures: &[RunFigures],
    runs: Option<&[&RunData]>,
    paper: (&[RunFigures], &[&RunData]),
    is_paper: bool,
) -> StrategyResult {
    let time = col(figures, |r| r.time_per_order);
    let mission = runs.map(|r| col(r, |d| d.mission_time_s));
    StrategyResult {
        strategy: name,
        time_per_order: Estimate::of(&time),
        failed_per_order: Estimate::of(&col(figures, |r| r.failed_per_order)),
        distance_lost_m: Estimate::of(&col(figures, |r| r.distance_lost)),
        orders_per_run: Estimate::of(&col(figures, |r| r.orders)),
        time_vs_paper: (!is_paper)
            .then(|| paired_difference(&time, &col(paper.0, |r| r.time_per_order))),
        time_vs_paper_pct: (!is_paper)
            .then(|| paired_ratio_pct(&time, &col(paper.0, |r| r.time_per_order))),
        time_vs_oracle_pct: None,
        time_vs_oracle_four_pct: None,
        mission_time_s: mission.as_deref().map(Estimate::of),
        mission_vs_paper: mission
            .as_deref()
            .filter(|_| !is_paper)
            .map(|m| paired_difference(m, &col(paper.1, |d| d.mission_time_s))),
        upwind_per_min: runs.map(|r| Estimate::of(&col(r, |d| d.upwind_per_min))),
        clairvoyant: runs.and_then(clairvoyant_of),
    }
}

fn clairvoyant_of(runs: &[&RunData]) -> Option<ClairvoyantResult> {
    let regrets: Vec<_> = runs
        .iter()
        .map(|r| r.yardstick.as_deref().map(regret_of))
        .collect::<Option<Vec<_>>>()?;
    Some(ClairvoyantResult {
        time_four: Estimate::of(&col(&regrets, |r| r.time_four)),
        time_all: Estimate::of(&col(&regrets, |r| r.time_all)),
        regret_four: Estimate::of(&col(&regrets, |r| r.regret_four)),
        regret_all: Estimate::of(&col(&regrets, |r| r.regret_all)),
        regret_four_pct: Estimate::of(&col(&regrets, |r| r.pct_four)),
        regret_all_pct: Estimate::of(&col(&regrets, |r| r.pct_all)),
        orders: regrets.iter().map(|r| r.orders).sum(),
        capped: regrets.iter().map(|r| r.capped).sum(),
    })
}

/// The results of the runs of `plan`, in its job order (scenario, strategy, seed).
pub fn aggregate(plan: &PlanHeader, runs: &[RunData]) -> Result<EvalResults, String> {
    let seeds = plan.seeds as usize;
    let k_count = plan.strategies.len();
    if runs.len() != plan.scenarios.len() * k_count * seeds {
        return Err(format!(
            "eval: {} runs for a plan of {}",
            runs.len(),
            plan.scenarios.len() * k_count * seeds
        ));
    }
    let strip = |n: &str| n.strip_prefix("fixed:").unwrap_or(n).to_string();
    let mut out = Vec::new();
    for (s, scenario) in plan.scenarios.iter().enumerate() {
        let cell: Vec<Vec<&RunData>> = (0..k_count)
            .map(|k| {
                (0..seeds)
                    .map(|seed| &runs[(s * k_count + k) * seeds + seed])
                    .collect()
            })
            .collect();
        let figures: Vec<Vec<RunFigures>> = cell
            .iter()
            .map(|runs| runs.iter().map(|r| figures_of(&r.orders)).collect())
            .collect();
        let paper = (figures[0].as_slice(), cell[0].as_slice());
        let mut rows: Vec<StrategyResult> = (0..k_count)
            .map(|k| {
                row(
                    plan.strategies[k].clone(),
                    &figures[k],
                    Some(&cell[k]),
                    paper,
                    k == 0,
                )
            })
            .collect();
        let fixed: Vec<usize> = (plan.first_fixed..k_count).collect();
        // The static oracle: the best fixed procedure here.
        let finite = |e: f64| if e.is_finite() { e } else { f64::INFINITY };
        let best_among = |ks: &[usize]| {
            ks.iter().copied().min_by(|&a, &b| {
                finite(rows[a].time_per_order.mean).total_cmp(&finite(rows[b].time_per_order.mean))
            })
        };
        let best = best_among(&fixed).unwrap_or(0);
        // The segment oracles: the best fixed procedure of each segment, seed by seed, among
        // every fixed procedure and among the paper's four.
        let segments = ((scenario.duration_s / ORACLE_SEGMENT_S).ceil() as usize).max(1);
        let (picks, segment_runs) = segment_oracle(&cell, &fixed, best, segments);
        let four: Vec<usize> = fixed
            .iter()
            .copied()
            .filter(|&k| PAPER_NAMES.contains(&strip(&rows[k].strategy).as_str()))
            .collect();
        let oracle_four =
            best_among(&four).map(|best_four| segment_oracle(&cell, &four, best_four, segments));
        let mut static_row = row(
            "oracle:static".to_string(),
            &figures[best],
            Some(&cell[best]),
            paper,
            false,
        );
        static_row.clairvoyant = None;
        rows.push(static_row);
        let times = |f: &[RunFigures]| col(f, |r| r.time_per_order);
        let oracle_times = times(&segment_runs);
        let four_times = oracle_four.as_ref().map(|(_, runs)| times(runs));
        for (k, r) in rows.iter_mut().enumerate() {
            let own = times(if k < k_count {
                &figures[k]
            } else {
                &figures[best]
            });
            r.time_vs_oracle_pct = Some(paired_ratio_pct(&own, &oracle_times));
            r.time_vs_oracle_four_pct = four_times.as_deref().map(|f| paired_ratio_pct(&own, f));
        }
        rows.push(row("oracle".to_string(), &segment_runs, None, paper, false));
        let names = |picks: &[usize]| picks.iter().map(|&k| strip(&rows[k].strategy)).collect();
        out.push(ScenarioResult {
            scenario: scenario.name.clone(),
            oracle: strip(&rows[best].strategy),
            oracle_segments: names(&picks),
            oracle_four: oracle_four.map(|(picks, runs)| OracleFour {
                segments: names(&picks),
                time_per_order: Estimate::of(&times(&runs)),
            }),
            strategies: rows,
        });
    }
    Ok(EvalResults {
        schema: SCHEMA.to_string(),
        mission: plan.mission.clone(),
        seeds: plan.seeds,
        first_seed: plan.first_seed,
        duration_s: plan.duration_s,
        clairvoyant: plan.clairvoyant,
        default_strategy: plan.default_strategy.clone(),
        scenarios: out,
    })
}

/// The per-segment oracle among the fixed strategies `candidates` (positions in `cell`, one
/// run per seed each): in each of `segments` segments of [`ORACLE_SEGMENT_S`] the candidate
/// with the lowest mean time per order there over every seed (`fallback` where none has an
/// order), and per seed the figures of the orders so composed.
fn segment_oracle(
    cell: &[Vec<&RunData>],
    candidates: &[usize],
    fallback: usize,
    segments: usize,
) -> (Vec<usize>, Vec<RunFigures>) {
    let segment =
        |o: &OrderData| ((o.time / ORACLE_SEGMENT_S).floor().max(0.0) as usize).min(segments - 1);
    let mut picks = Vec::with_capacity(segments);
    for g in 0..segments {
        let mean_in = |k: usize| {
            let d: Vec<f64> = cell[k]
                .iter()
                .flat_map(|run| run.orders.iter().filter(|o| segment(o) == g))
                .map(|o| o.duration)
                .collect();
            if d.is_empty() {
                f64::INFINITY
            } else {
                d.iter().sum::<f64>() / d.len() as f64
            }
        };
        let pick = candidates
            .iter()
            .copied()
            .min_by(|&a, &b| mean_in(a).total_cmp(&mean_in(b)))
            .unwrap_or(fallback);
        picks.push(if mean_in(pick).is_finite() {
            pick
        } else {
            fallback
        });
    }
    let seeds = cell.first().map_or(0, Vec::len);
    let runs = (0..seeds)
        .map(|seed| {
            let composed: Vec<OrderData> = (0..segments)
                .flat_map(|g| {
                    cell[picks[g]][seed]
                        .orders
                        .iter()
                        .filter(move |o| segment(o) == g)
                        .copied()
                })
                .collect();
            figures_of(&composed)
        })
        .collect();
    (picks, runs)
}

impl EvalResults {
    /// The human-readable table.
    pub fn table(&self) -> String {
        let mut s = String::new();
        let _ = writeln!(
            s,
            "{} seeds (from {}) x {} of `{}` per cell; means with 95 % confidence intervals",
            self.seeds,
            self.first_seed,
            self.duration_s
                .map(|d| format!("{d} s"))
                .unwrap_or_else(|| "each scenario's duration".to_string()),
            self.mission
        );
        let ci = |e: &Estimate, d: usize| {
            if e.mean.is_finite() {
                format!("{:.*} ± {:.*}", d, e.mean, d, e.ci95)
            } else {
                "-".to_string()
            }
        };
        let opt = |e: &Option<Estimate>, d: usize| e.as_ref().map_or("-".into(), |e| ci(e, d));
        for sc in &self.scenarios {
            let _ = writeln!(
                s,
                "\n{} (oracle:static: {}; oracle by {} s segment: {})",
                sc.scenario,
                sc.oracle,
                ORACLE_SEGMENT_S,
                sc.oracle_segments.join(", ")
            );
            let _ = write!(
                s,
                "  {:<32} {:>14} {:>12} {:>12} {:>7} {:>14} {:>14} {:>12}",
                "strategy",
                "time/order s",
                "failed/ord",
                "dmg lost m",
                "orders",
                "vs paper s",
                "mission s",
                "upwind m/min"
            );
            if self.clairvoyant {
                let _ = write!(s, " {:>14} {:>14}", "regret/4 %", "regret/all %");
            }
            s.push('\n');
            for r in &sc.strategies {
                let _ = write!(
                    s,
                    "  {:<32} {:>14} {:>12} {:>12} {:>7} {:>14} {:>14} {:>12}",
                    r.strategy,
                    ci(&r.time_per_order, 1),
                    ci(&r.failed_per_order, 2),
                    ci(&r.distance_lost_m, 1),
                    format!("{:.1}", r.orders_per_run.mean),
                    opt(&r.time_vs_paper, 1),
                    opt(&r.mission_time_s, 0),
                    opt(&r.upwind_per_min, 1),
                );
                if self.clairvoyant {
                    let (a, b) = r
                        .clairvoyant
                        .as_ref()
                        .map_or(("-".into(), "-".into()), |c| {
                            (ci(&c.regret_four_pct, 0), ci(&c.regret_all_pct, 0))
                        });
                    let _ = write!(s, " {a:>14} {b:>14}");
                }
                s.push('\n');
            }
        }
        s
    }
}

#[cfg(test)]
mod tests {
    use super::super::plan::ScenarioHead;
    use super::*;

    fn run(durations: [f64; 2]) -> RunData {
        let order = |time, duration| OrderData {
            time,
            duration,
            failed: 0,
            distance_lost: 1.0,
        };
        RunData {
            orders: vec![order(10.0, durations[0]), order(400.0, durations[1])],
            mission_time_s: 60.0,
            upwind_per_min: 20.0,
            yardstick: None,
        }
    }

    /// A fifth procedure quicker than the four in the first segment: `oracle` takes it there,
    /// `oracle_four` does not, and the default's paired % are against each.
    #[test]
    fn both_segment_oracles_and_the_paired_percentages_are_written() {
        let plan = PlanHeader {
            mission: "m".into(),
            seeds: 3,
            first_seed: 1,
            duration_s: None,
            clairvoyant: false,
            scenarios: vec![ScenarioHead {
                name: "day".into(),
                duration_s: 600.0,
            }],
            strategies: ["paper", "aging", "fixed:BasicTack", "fixed:SeaTack"]
                .map(String::from)
                .to_vec(),
            first_fixed: 2,
            default_strategy: Some("aging".into()),
        };
        let mut runs = Vec::new();
        for per_strategy in [
            |_: f64| [8.0, 8.0],
            |i: f64| [6.0 + i * 0.1, 6.0 + i * 0.1],
            |_: f64| [5.0, 9.0],
            |_: f64| [4.0, 10.0],
        ] {
            runs.extend((0..3).map(|i| run(per_strategy(f64::from(i)))));
        }
        let r = aggregate(&plan, &runs).expect("results");
        assert_eq!(r.default_strategy.as_deref(), Some("aging"));
        let sc = &r.scenarios[0];
        assert_eq!(sc.oracle_segments, ["SeaTack", "BasicTack"]);
        let four = sc.oracle_four.as_ref().expect("the four");
        assert_eq!(four.segments, ["BasicTack", "BasicTack"]);
        assert_eq!(four.time_per_order.mean, 7.0);
        let aging = &sc.strategies[1];
        let close = |e: Option<Estimate>, want: f64| {
            let e = e.expect("written");
            assert!((e.mean - want).abs() < 1e-9, "{e:?} against {want}");
            e
        };
        close(aging.time_vs_paper_pct, 100.0 * (6.1 / 8.0 - 1.0));
        close(aging.time_vs_oracle_pct, 100.0 * (6.1 / 6.5 - 1.0));
        let e = close(aging.time_vs_oracle_four_pct, 100.0 * (6.1 / 7.0 - 1.0));
        assert!(e.ci95 > 0.0 && e.ci95.is_finite() && e.n == 3, "{e:?}");
        let oracle = sc.strategies.last().expect("oracle");
        assert_eq!(oracle.strategy, "oracle");
        assert!(
            oracle.time_vs_oracle_pct.is_none() && sc.strategies[0].time_vs_paper_pct.is_none()
        );
        // Written and read back: the summary reads what the eval wrote.
        let text = serde_json::to_string(&r).expect("written");
        let back: EvalResults = serde_json::from_str(&text).expect("read back");
        assert_eq!(back.scenarios[0].oracle_four, sc.oracle_four);
    }
}
