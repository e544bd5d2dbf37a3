//! What an evaluation will run: the scenarios, the strategies, the seeds, and the jobs
//! (scenario, strategy, seed) in their one order, which a shard takes a share of.

use crate::config::BoatConfig;
use crate::helm::Strategy;
use crate::helm::procedure::paper_list;
use crate::sim;
use drivers::sim::Scenario;
use serde::{Deserialize, Serialize};
use std::path::Path;

/// A scenario of the plan as its results need it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ScenarioHead {
    /// Its name.
    pub name: String,
    /// Simulated seconds per run.
    #[serde(with = "super::exact")]
    pub duration_s: f64,
}

/// Everything the results are made from besides the runs; two shards merge only when theirs
/// are equal.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PlanHeader {
    /// Mission name.
    pub mission: String,
    /// Seeds per cell.
    pub seeds: u64,
    /// The first seed.
    pub first_seed: u64,
    /// `--duration`, if given.
    pub duration_s: Option<f64>,
    /// Whether the clairvoyant yardstick runs.
    pub clairvoyant: bool,
    /// The scenarios, in order.
    pub scenarios: Vec<ScenarioHead>,
    /// The strategies' names, in order: the learning ones, then `fixed:NAME` for each
    /// procedure of the helm.
    pub strategies: Vec<String>,
    /// Where the fixed strategies begin.
    pub first_fixed: usize,
    /// The strategy the boat's configuration names (`tack.strategy`, after the mission's
    /// overrides): the default the results judge against the paper's. Absent from shard files
    /// written before it was added.
    #[serde(default)]
    pub default_strategy: Option<String>,
}

/// One run of the plan.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Job {
    /// Scenario position.
    pub scenario: usize,
    /// Strategy position.
    pub strategy: usize,
    /// The seed.
    pub seed: u64,
}

/// The plan: the loaded setups and the strategies.
#[derive(Debug, Clone)]
pub struct Plan {
    /// One per scenario.
    pub setups: Vec<sim::Setup>,
    /// One per scenario, the boat carrying the paper's four procedures only: what the `paper`
    /// row sails (the paper's system, Algorithm 1 over its four procedures, whatever else the
    /// configured list carries).
    pub papers: Vec<sim::Setup>,
    /// The strategies.
    pub strategies: Vec<Strategy>,
    /// What the results need.
    pub header: PlanHeader,
}

/// `setup` with the boat carrying the paper's four procedures, in the paper's order.
fn papers_setup(setup: &sim::Setup) -> sim::Setup {
    let mut s = setup.clone();
    s.boat.tack.procedures = paper_list();
    s
}

/// The strategies every evaluation compares, the learning ones first.
pub const LEARNERS: [Strategy; 3] = [Strategy::Paper, Strategy::Aging, Strategy::Adaptive];

impl Plan {
    /// The plan over `scenarios`, sailing `mission` with `boat`.
    pub fn new(
        scenarios: Vec<Scenario>,
        mission: &Path,
        boat: &BoatConfig,
        seeds: (u64, u64),
        duration: Option<f64>,
        clairvoyant: bool,
    ) -> Result<Self, String> {
        let setups = scenarios
            .into_iter()
            .map(|s| sim::Setup::with_scenario(s, mission, boat.clone()))
            .collect::<Result<Vec<_>, _>>()?;
        let first = setups.first().ok_or("eval: no scenario")?;
        let mut strategies = LEARNERS.to_vec();
        let first_fixed = strategies.len();
        strategies.extend(
            first
                .boat
                .helm_params()
                .helm_procedures()
                .into_iter()
                .map(Strategy::Fixed),
        );
        let header = PlanHeader {
            mission: first.mission.name().to_string(),
            seeds: seeds.1,
            first_seed: seeds.0,
            duration_s: duration,
            clairvoyant,
            scenarios: setups
                .iter()
                .map(|s| ScenarioHead {
                    name: s.scenario.name.clone(),
                    duration_s: duration.unwrap_or(s.scenario.duration),
                })
                .collect(),
            strategies: strategies.iter().map(Strategy::name).collect(),
            first_fixed,
            default_strategy: Some(first.boat.tack.strategy.name()),
        };
        let papers = setups.iter().map(papers_setup).collect();
        Ok(Self {
            setups,
            papers,
            strategies,
            header,
        })
    }

    /// The setup strategy `strategy` sails in scenario `scenario`: the paper's four
    /// procedures for `paper`, the configured list for every other.
    pub fn setup(&self, scenario: usize, strategy: usize) -> &sim::Setup {
        match self.strategies[strategy] {
            Strategy::Paper => &self.papers[scenario],
            _ => &self.setups[scenario],
        }
    }

    /// Every job, in the one order: scenario, then strategy, then seed.
    pub fn jobs(&self) -> Vec<Job> {
        let h = &self.header;
        (0..self.setups.len())
            .flat_map(|s| {
                (0..self.strategies.len()).flat_map(move |k| {
                    (0..h.seeds).map(move |i| Job {
                        scenario: s,
                        strategy: k,
                        seed: h.first_seed + i,
                    })
                })
            })
            .collect()
    }

    /// Whether the yardstick measures this strategy (the learning ones).
    pub fn measures(&self, strategy: usize) -> bool {
        self.header.clairvoyant && strategy < self.header.first_fixed
    }
}

/// The scenario files (`*.toml`) of a folder, in name order, loaded.
pub fn load_folder(dir: &Path) -> Result<Vec<Scenario>, String> {
    let mut files: Vec<_> = std::fs::read_dir(dir)
        .map_err(|e| format!("{}: cannot list: {e}", dir.display()))?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
        .collect();
    files.sort();
    if files.is_empty() {
        return Err(format!("{}: no scenario (*.toml) found", dir.display()));
    }
    files
        .iter()
        .map(|f| Scenario::load(f).map_err(|e| e.to_string()))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::helm::procedure::PAPER_NAMES;

    /// The `paper` row sails the paper's four whatever else the configured list carries; every
    /// other row sails the configured list, and the fixed rows are its procedures.
    #[test]
    fn the_papers_row_sails_the_papers_four_and_the_others_the_configured_list() {
        let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
        let scenario =
            Scenario::load(root.join("assets/scenarios/medium-flat.toml")).expect("scenario");
        let boat = BoatConfig::default();
        assert!(boat.tack.procedures.len() > PAPER_NAMES.len());
        let plan = Plan::new(
            vec![scenario],
            &root.join("assets/missions/paper-trial.toml"),
            &boat,
            (1, 1),
            Some(10.0),
            false,
        )
        .expect("plan");
        for (k, strategy) in plan.strategies.iter().enumerate() {
            let list = &plan.setup(0, k).boat.tack.procedures;
            if *strategy == Strategy::Paper {
                assert_eq!(list, PAPER_NAMES, "{strategy:?}");
            } else {
                assert_eq!(list, &boat.tack.procedures, "{strategy:?}");
            }
        }
        let fixed = plan.strategies.len() - plan.header.first_fixed;
        assert_eq!(fixed, boat.tack.procedures.len());
    }
}
