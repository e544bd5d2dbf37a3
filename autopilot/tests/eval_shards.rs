//! `autopilot eval --shard K/N` then `autopilot eval merge`: the merged results are the
//! one-run results byte for byte; a wrong set of shards is refused, naming the file.

#[path = "support/autopilot_bin.rs"]
mod autopilot_bin;

use autopilot_bin::{autopilot, ok};

const PLAN: &[&str] = &[
    "--family",
    "light-air",
    "--family",
    "light-chop",
    "--days",
    "1",
    "--day-seed",
    "5",
    "--seeds",
    "3",
    "--first-seed",
    "11",
    "--duration",
    "150",
    "--clairvoyant",
    "--threads",
    "2",
];

#[test]
fn merged_shards_are_the_one_run_byte_for_byte() {
    let dir = std::env::temp_dir().join(format!("windward-shards-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    let mut whole = vec!["eval", "--json"];
    whole.extend_from_slice(PLAN);
    let one = ok(&whole);
    let doc: serde_json::Value = serde_json::from_slice(&one).expect("json");
    assert_eq!(doc["schema"], "windward.eval/2");
    assert_eq!(doc["first_seed"], 11);
    let aging = &doc["scenarios"][0]["strategies"][1];
    assert_eq!(aging["strategy"], "aging");
    assert!(
        aging["clairvoyant"]["regret_all"]["mean"].is_number(),
        "{aging}"
    );
    assert!(aging["mission_time_s"]["mean"].is_number(), "{aging}");
    let mut files = Vec::new();
    for k in 1..=3 {
        let shard = format!("{k}/3");
        let mut args = vec!["eval", "--shard", shard.as_str()];
        args.extend_from_slice(PLAN);
        let path = dir.join(format!("shard-{k}.json"));
        std::fs::write(&path, ok(&args)).expect("write shard");
        files.push(path.display().to_string());
    }
    let mut merge = vec!["eval", "merge", "--json"];
    // In any order.
    merge.extend(files.iter().rev().map(String::as_str));
    assert!(ok(&merge) == one, "merged results differ from the one run");

    // Two of three: the missing one is named.
    let out = autopilot(&["eval", "merge", &files[0], &files[2]]);
    assert!(!out.status.success());
    let e = String::from_utf8_lossy(&out.stderr);
    assert!(e.contains("shard 2/3 is missing"), "{e}");
    // The same one twice.
    let out = autopilot(&["eval", "merge", &files[0], &files[0], &files[1]]);
    let e = String::from_utf8_lossy(&out.stderr);
    assert!(e.contains("shard: 1/3 given twice"), "{e}");
    // A shard of another plan.
    let mut other = vec!["eval", "--shard", "2/3"];
    other.extend_from_slice(PLAN);
    other.extend_from_slice(&["--mission", "assets/missions/triangle.toml"]);
    let path = dir.join("other.json");
    std::fs::write(&path, ok(&other)).expect("write");
    let p = path.display().to_string();
    let out = autopilot(&["eval", "merge", &files[0], &p, &files[2]]);
    let e = String::from_utf8_lossy(&out.stderr);
    assert!(e.contains(&format!("{p}: plan: not the plan of")), "{e}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn bad_shards_and_families_are_refused_naming_the_flag() {
    let out = autopilot(&["eval", "--shard", "4/3"]);
    let e = String::from_utf8_lossy(&out.stderr);
    assert!(
        !out.status.success() && e.contains("--shard: expected K/N"),
        "{e}"
    );
    let out = autopilot(&["eval", "--family", "calm", "--seeds", "1"]);
    let e = String::from_utf8_lossy(&out.stderr);
    assert!(e.contains("--family: unknown family \"calm\""), "{e}");
}
