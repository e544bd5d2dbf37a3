//! The full records of `autopilot sim --json` (schema `windward.sim/2`) are enough to re-check
//! the paper's Algorithm 1 from the document alone: every weight from the values recorded
//! before the order, the sort, the cyclic order of attempts, what a success and a failure
//! record, what a cut-off attempt does not.

use autopilot::config::BoatConfig;
use autopilot::helm::Strategy;
use autopilot::sim::{self, SimOptions};
use serde_json::Value;
use std::path::Path;

/// The paper's history length (the last 10 times per procedure); written here on purpose: the
/// check must not borrow the code it checks.
const PAPER_HISTORY: usize = 10;

fn sail_json(scenario: &str, seed: u64, duration: f64, strategy: Strategy) -> Value {
    sail_json_with(scenario, seed, duration, strategy, BoatConfig::default())
}

fn sail_json_with(
    scenario: &str,
    seed: u64,
    duration: f64,
    strategy: Strategy,
    boat: BoatConfig,
) -> Value {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let setup = sim::Setup::load(
        &root.join("assets/scenarios").join(scenario),
        &root.join("assets/missions/paper-trial.toml"),
        boat,
    )
    .expect("setup");
    let opts = SimOptions {
        seed,
        duration,
        strategy,
        ..SimOptions::default()
    };
    let report = sim::run(&setup, &opts).expect("sail");
    let text = serde_json::to_string(&report).expect("json");
    serde_json::from_str(&text).expect("parse")
}

fn num(v: &Value) -> f64 {
    v.as_f64().expect("a number")
}

/// Re-checks Algorithm 1 on one document; returns (orders, explored, failures) checked.
fn check_algorithm1(doc: &Value) -> (usize, usize, usize) {
    assert_eq!(doc["schema"], "windward.sim/2");
    assert_eq!(doc["strategy"], "paper");
    let n = doc["procedures"].as_array().expect("procedures").len();
    let mut history: Vec<Vec<f64>> = vec![Vec::new(); n];
    let (mut orders, mut explored, mut failures) = (0, 0, 0);
    for order in doc["orders"].as_array().expect("orders") {
        let d = &order["decision"];
        let timeout = num(&d["timeout_s"]);
        assert_eq!(timeout, 30.0, "the paper's timeout is fixed");
        let ranking = d["ranking"].as_array().expect("ranking");
        assert_eq!(ranking.len(), n, "{order}");
        let mut last = f64::NEG_INFINITY;
        for line in ranking {
            let i = line["index"].as_u64().expect("index") as usize;
            let w = num(&line["weight"]);
            let h = &history[i];
            if h.is_empty() {
                if line["explored"] == true {
                    explored += 1;
                    assert!((0.0..0.1).contains(&w), "explored weight {w}: {order}");
                } else {
                    assert_eq!(w, timeout + 0.01 * i as f64, "untried weight: {order}");
                }
            } else {
                assert_eq!(line["explored"], false, "only an untried one explores");
                let recent = &h[h.len().saturating_sub(PAPER_HISTORY)..];
                let mean = recent.iter().sum::<f64>() / recent.len() as f64;
                assert!(
                    (w - mean).abs() < 1e-9,
                    "weight {w} != mean {mean}: {order}"
                );
            }
            assert!(w >= last, "sorted by weight: {order}");
            last = w;
        }
        let explored_names: Vec<&Value> = ranking
            .iter()
            .filter(|l| l["explored"] == true)
            .map(|l| &l["procedure"])
            .collect();
        assert_eq!(
            d["explored"]
                .as_array()
                .map(|a| a.iter().collect::<Vec<_>>()),
            Some(explored_names)
        );
        let attempts = order["attempts"].as_array().expect("attempts");
        assert!(!attempts.is_empty());
        for (k, a) in attempts.iter().enumerate() {
            assert_eq!(
                a["procedure"],
                ranking[k % n]["procedure"],
                "tried in order, cyclically: {order}"
            );
            let i = a["index"].as_u64().expect("index") as usize;
            let ran = num(&a["end"]) - num(&a["start"]);
            match a["end_reason"].as_str().expect("end") {
                "success" => {
                    let r = num(&a["recorded"]);
                    assert!((r - ran).abs() < 1e-6, "a success records its time: {a}");
                    assert!(ran <= timeout + 1e-6);
                    history[i].push(r);
                }
                "timeout" => {
                    assert_eq!(num(&a["recorded"]), 1.5 * timeout, "{a}");
                    assert!((ran - timeout).abs() < 0.2, "cut at the timeout: {a}");
                    history[i].push(1.5 * timeout);
                    failures += 1;
                }
                "new_order" | "manual_control" | "parameter_change" | "unfinished" => {
                    assert!(a["recorded"].is_null(), "nothing recorded: {a}");
                }
                other => panic!("the paper's selector has no {other}: {a}"),
            }
        }
        let failed = attempts
            .iter()
            .filter(|a| a["end_reason"] == "timeout")
            .count();
        assert_eq!(order["failed_attempts"].as_u64(), Some(failed as u64));
        orders += 1;
    }
    (orders, explored, failures)
}

#[test]
fn the_papers_algorithm1_checks_out_from_the_json_alone() {
    let (mut orders, mut explored, mut failures) = (0, 0, 0);
    for (scenario, seed) in [
        ("light-chop.toml", 1),
        ("light-chop.toml", 2),
        ("shifty.toml", 3),
    ] {
        let (o, e, f) = check_algorithm1(&sail_json(scenario, seed, 900.0, Strategy::Paper));
        orders += o;
        explored += e;
        failures += f;
    }
    // The check saw every branch of the algorithm at work.
    assert!(orders > 20, "{orders} orders");
    assert!(explored > 0, "no exploration seen");
    assert!(failures > 0, "no failure seen");
}

#[test]
fn a_document_that_breaks_algorithm1_is_caught() {
    let mut doc = sail_json("light-chop.toml", 1, 400.0, Strategy::Paper);
    // A recorded time changed: the next order's weight no longer is the mean.
    let orders = doc["orders"].as_array_mut().expect("orders");
    let a = orders
        .iter_mut()
        .flat_map(|o| o["attempts"].as_array_mut().expect("attempts").iter_mut())
        .find(|a| a["end_reason"] == "timeout")
        .expect("a timeout");
    a["recorded"] = Value::from(44.0);
    let caught = std::panic::catch_unwind(|| check_algorithm1(&doc));
    assert!(caught.is_err(), "a wrong record must fail the check");
}

#[test]
fn other_strategies_record_stalls_and_costs() {
    // Without the sea's prior against tacks (which, in this chop, jibes from the first order
    // and never stalls), so that aging tacks and its stall watcher is seen.
    let mut boat = BoatConfig::default();
    boat.tack.aging.tack_sea_s = 0.0;
    let doc = sail_json_with("light-chop.toml", 1, 900.0, Strategy::Aging, boat);
    let attempts: Vec<&Value> = doc["orders"]
        .as_array()
        .expect("orders")
        .iter()
        .flat_map(|o| o["attempts"].as_array().expect("attempts").iter())
        .collect();
    assert!(
        attempts.iter().any(|a| a["end_reason"] == "stall_seen"),
        "aging's stall watcher is seen in the records"
    );
    for a in attempts.iter().filter(|a| a["end_reason"] == "success") {
        // aging records the time plus the distance term: never less than the time.
        let ran = num(&a["end"]) - num(&a["start"]);
        assert!(num(&a["recorded"]) >= ran - 1e-6, "{a}");
    }
}
