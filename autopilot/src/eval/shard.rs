//! Sharded evaluation: `--shard K/N` runs the jobs whose position in the plan is K-1 modulo N
//! and writes their raw runs (schema `windward.eval-shard/1`); `autopilot eval merge FILES...`
//! checks that the shards are of one plan and cover it exactly once, and makes the results,
//! bit for bit those of one run over the whole plan.

use super::figures::RunData;
use super::plan::PlanHeader;
use super::results::{EvalResults, aggregate};
use serde::{Deserialize, Serialize};
use std::path::Path;

/// The version of a shard file.
pub const SHARD_SCHEMA: &str = "windward.eval-shard/1";

/// The most shards a plan may be split into.
pub const MAX_SHARDS: usize = 100_000;

/// A share of the plan: shard `index` (0-based) of `count`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Shard {
    /// 0-based.
    pub index: usize,
    /// How many.
    pub count: usize,
}

impl Shard {
    /// Reads `K/N` (1 <= K <= N <= 100000); the error names `--shard`.
    pub fn parse(text: &str) -> Result<Self, String> {
        let bad = || {
            format!(
                "--shard: expected K/N with 1 <= K <= N <= {MAX_SHARDS} (e.g. 3/8), got {text:?}"
            )
        };
        let (k, n) = text.split_once('/').ok_or_else(bad)?;
        let k: usize = k.trim().parse().map_err(|_| bad())?;
        let n: usize = n.trim().parse().map_err(|_| bad())?;
        if !(1..=n).contains(&k) || n > MAX_SHARDS {
            return Err(bad());
        }
        Ok(Self {
            index: k - 1,
            count: n,
        })
    }

    /// Whether the job at `position` of the plan is this shard's.
    pub fn takes(&self, position: usize) -> bool {
        position % self.count == self.index
    }
}

/// One shard's file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ShardFile {
    /// `windward.eval-shard/1`.
    pub schema: String,
    /// `K/N`.
    pub shard: String,
    /// The plan it is a share of.
    pub plan: PlanHeader,
    /// Its runs: the job's position in the plan, and what it gave.
    pub runs: Vec<(usize, RunData)>,
}

impl ShardFile {
    /// The file of `shard`'s runs.
    pub fn new(shard: Shard, plan: PlanHeader, runs: Vec<(usize, RunData)>) -> Self {
        Self {
            schema: SHARD_SCHEMA.to_string(),
            shard: format!("{}/{}", shard.index + 1, shard.count),
            plan,
            runs,
        }
    }
}

/// Merges shard files (already read) into the results; every error names the file.
pub fn merge(files: &[(String, ShardFile)]) -> Result<EvalResults, String> {
    let (first_name, first) = files.first().ok_or("eval merge: no shard file given")?;
    let total =
        first.plan.scenarios.len() * first.plan.strategies.len() * first.plan.seeds as usize;
    let count = Shard::parse(&first.shard)
        .map_err(|e| format!("{first_name}: shard: {e}"))?
        .count;
    let mut runs: Vec<Option<RunData>> = vec![None; total];
    let mut seen = vec![false; count];
    for (name, f) in files {
        if f.schema != SHARD_SCHEMA {
            return Err(format!(
                "{name}: schema: expected {SHARD_SCHEMA:?}, got {:?}",
                f.schema
            ));
        }
        if f.plan != first.plan {
            return Err(format!(
                "{name}: plan: not the plan of {first_name} (other scenarios, seeds, mission, \
                 duration, strategies or yardstick)"
            ));
        }
        let shard = Shard::parse(&f.shard).map_err(|e| format!("{name}: shard: {e}"))?;
        if shard.count != count {
            return Err(format!(
                "{name}: shard: {} is not one of {count} shards like {first_name}",
                f.shard
            ));
        }
        if std::mem::replace(&mut seen[shard.index], true) {
            return Err(format!("{name}: shard: {} given twice", f.shard));
        }
        for (position, run) in &f.runs {
            if !shard.takes(*position) || *position >= total {
                return Err(format!(
                    "{name}: runs: job {position} is not shard {}'s",
                    f.shard
                ));
            }
            runs[*position] = Some(run.clone());
        }
    }
    if let Some(k) = seen.iter().position(|s| !s) {
        return Err(format!("eval merge: shard {}/{count} is missing", k + 1));
    }
    let runs = runs
        .into_iter()
        .enumerate()
        .map(|(i, r)| r.ok_or_else(|| format!("eval merge: job {i} is in no shard")))
        .collect::<Result<Vec<_>, _>>()?;
    aggregate(&first.plan, &runs)
}

/// Reads shard files and merges them.
pub fn merge_files(paths: &[impl AsRef<Path>]) -> Result<EvalResults, String> {
    let files = paths
        .iter()
        .map(|p| {
            let p = p.as_ref();
            let name = p.display().to_string();
            let text =
                std::fs::read_to_string(p).map_err(|e| format!("{name}: cannot read: {e}"))?;
            let f: ShardFile = serde_json::from_str(&text).map_err(|e| format!("{name}: {e}"))?;
            Ok((name, f))
        })
        .collect::<Result<Vec<_>, String>>()?;
    merge(&files)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_shard_is_k_of_n() {
        assert_eq!(Shard::parse("3/8"), Ok(Shard { index: 2, count: 8 }));
        assert!(Shard::parse("1/1").is_ok_and(|s| s.takes(0) && s.takes(7)));
        for bad in ["0/4", "5/4", "4", "a/b", "1/0", "1/1000000", ""] {
            let e = Shard::parse(bad).expect_err(bad);
            assert!(e.starts_with("--shard: expected K/N"), "{e}");
        }
        let s = Shard { index: 1, count: 3 };
        assert_eq!(
            (0..9).filter(|&i| s.takes(i)).collect::<Vec<_>>(),
            [1, 4, 7]
        );
    }
}
