//! Small eval documents for the summary's tests: every figure chosen by the test.

use crate::eval::results::{EvalResults, OracleFour, SCHEMA, ScenarioResult, StrategyResult};
use crate::stats::Estimate;

/// An estimate over 10 seeds.
pub fn est(mean: f64, ci95: f64) -> Estimate {
    Estimate { mean, ci95, n: 10 }
}

fn row(strategy: &str, time: f64) -> StrategyResult {
    StrategyResult {
        strategy: strategy.to_string(),
        time_per_order: est(time, 0.1),
        failed_per_order: est(0.5, 0.1),
        distance_lost_m: est(2.0, 0.2),
        orders_per_run: est(20.0, 1.0),
        time_vs_paper: None,
        time_vs_paper_pct: None,
        time_vs_oracle_pct: None,
        time_vs_oracle_four_pct: None,
        mission_time_s: Some(est(60.0, 2.0)),
        mission_vs_paper: None,
        upwind_per_min: Some(est(25.0, 1.0)),
        clairvoyant: None,
    }
}

/// A day where the paper's takes `paper` s per order and aging `aging` s, the oracles 5 %
/// below aging, every paired interval a tenth of its mean's size, aging's mission 2 s
/// shorter than the paper's 60 s.
pub fn scenario(name: &str, paper: f64, aging: f64) -> ScenarioResult {
    let oracle = aging / 1.05;
    let mut k = row("aging", aging);
    let pct = |a: f64, b: f64| 100.0 * (a / b - 1.0);
    let tenth = |m: f64| est(m, m.abs() / 10.0);
    k.time_vs_paper = Some(tenth(aging - paper));
    k.time_vs_paper_pct = Some(tenth(pct(aging, paper)));
    k.time_vs_oracle_pct = Some(tenth(pct(aging, oracle)));
    k.time_vs_oracle_four_pct = Some(tenth(pct(aging, oracle)));
    k.mission_time_s = Some(est(58.0, 2.0));
    k.mission_vs_paper = Some(est(-2.0, 0.5));
    let mut o = row("oracle", oracle);
    o.mission_time_s = None;
    o.upwind_per_min = None;
    ScenarioResult {
        scenario: name.to_string(),
        oracle: "BasicJibe".to_string(),
        oracle_segments: vec!["BasicJibe".to_string()],
        strategies: vec![row("paper", paper), k, row("oracle:static", oracle), o],
        oracle_four: Some(OracleFour {
            segments: vec!["BasicJibe".to_string()],
            time_per_order: est(oracle, 0.1),
        }),
    }
}

/// A document of these days, aging the default, 10 seeds from 1000, no yardstick.
pub fn doc(scenarios: Vec<ScenarioResult>) -> EvalResults {
    EvalResults {
        schema: SCHEMA.to_string(),
        mission: "paper-trial".to_string(),
        seeds: 10,
        first_seed: 1000,
        duration_s: None,
        clairvoyant: false,
        default_strategy: Some("aging".to_string()),
        scenarios,
    }
}

/// The default's row of a day.
pub fn aging(sc: &mut ScenarioResult) -> &mut StrategyResult {
    &mut sc.strategies[1]
}
