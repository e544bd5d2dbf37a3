//! `autopilot eval summary`: the targets judged from what `eval --json` wrote, across two
//! documents; a file that is not an eval document is refused, naming it.

#[path = "support/autopilot_bin.rs"]
mod autopilot_bin;

use autopilot_bin::{autopilot, ok};

fn eval_json(family: &str) -> Vec<u8> {
    ok(&[
        "eval",
        "--family",
        family,
        "--days",
        "1",
        "--day-seed",
        "3",
        "--seeds",
        "2",
        "--first-seed",
        "1000",
        "--duration",
        "150",
        "--threads",
        "2",
        "--json",
    ])
}

#[test]
fn two_eval_documents_give_one_table_and_every_verdict() {
    let dir = std::env::temp_dir().join(format!("windward-summary-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    let chop = dir.join("chop.json");
    let shifty = dir.join("shifty.json");
    let written = eval_json("light-chop");
    let doc: serde_json::Value = serde_json::from_slice(&written).expect("eval JSON");
    assert_eq!(doc["default_strategy"], "aging");
    assert!(doc["scenarios"][0]["oracle_four"]["time_per_order"]["n"].is_number());
    assert!(doc["scenarios"][0]["strategies"][1]["time_vs_oracle_four_pct"]["mean"].is_number());
    std::fs::write(&chop, written).expect("write");
    std::fs::write(&shifty, eval_json("shifty")).expect("write");
    let text = String::from_utf8(ok(&[
        "eval",
        "summary",
        chop.to_str().expect("path"),
        shifty.to_str().expect("path"),
    ]))
    .expect("text");
    assert!(text.starts_with("default `aging`"), "{text}");
    assert!(text.contains("| light-chop-3-0 (2, chop) |"), "{text}");
    assert!(text.contains("| shifty-3-0 (2) |"), "{text}");
    for target in [
        "never worse than the paper's on any day",
        "at least 25 % faster per tack order than the paper's, averaged over all days",
        "within 8 % of the per-segment oracle on every day",
        "lower mission time than the paper's on every day",
        "in chop, aging faster than the per-segment oracle over the paper's four",
    ] {
        let line = text
            .lines()
            .find(|l| l.contains(target))
            .unwrap_or_else(|| panic!("{target}: {text}"));
        assert!(
            line.starts_with("- **MET**") || line.starts_with("- **MISSED**"),
            "{line}"
        );
    }

    let bad = dir.join("bad.json");
    std::fs::write(&bad, r#"{"schema": "windward.sim/2"}"#).expect("write");
    let out = autopilot(&["eval", "summary", bad.to_str().expect("path")]);
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("bad.json: schema: expected \"windward.eval/2\""),
        "{err}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}
