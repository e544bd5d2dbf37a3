//! The command line as scripts use it: flags, the JSON documents, and errors that say where.

use std::path::Path;
use std::process::Command;

fn autopilot(args: &[&str]) -> std::process::Output {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    Command::new(env!("CARGO_BIN_EXE_autopilot"))
        .current_dir(root)
        .args(args)
        .output()
        .expect("run autopilot")
}

/// Runs `autopilot` and checks it succeeded (its standard error says why not).
fn autopilot_ok(args: &[&str]) -> std::process::Output {
    let out = autopilot(args);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    out
}

#[test]
fn sim_sails_a_generated_day_by_its_name_and_says_what_a_bad_name_lacks() {
    let out = autopilot_ok(&[
        "sim",
        "--day",
        "light-chop-3-1",
        "--mission",
        "assets/missions/paper-trial.toml",
        "--duration",
        "60",
        "--json",
    ]);
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).expect("one JSON document");
    assert_eq!(v["scenario"], "light-chop-3-1");
    let bad = autopilot(&[
        "sim",
        "--day",
        "light-chop-3",
        "--mission",
        "assets/missions/paper-trial.toml",
    ]);
    assert!(!bad.status.success());
    let err = String::from_utf8_lossy(&bad.stderr);
    assert!(
        err.contains("--day") && err.contains("FAMILY-DAYSEED-K"),
        "{err}"
    );
    let both = autopilot(&[
        "sim",
        "--day",
        "light-chop-3-1",
        "--scenario",
        "assets/scenarios/medium-flat.toml",
        "--mission",
        "assets/missions/paper-trial.toml",
    ]);
    assert!(!both.status.success(), "--day and --scenario together");
}

#[test]
fn sim_json_follows_its_schema() {
    let out = autopilot_ok(&[
        "sim",
        "--scenario",
        "assets/scenarios/medium-flat.toml",
        "--mission",
        "assets/missions/paper-trial.toml",
        "--duration",
        "120",
        "--seed",
        "3",
        "--json",
    ]);
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).expect("one JSON document");
    assert_eq!(v["schema"], "windward.sim/2");
    assert!(v["course"]["mission_time_s"].as_f64().is_some());
    assert_eq!(v["scenario"], "medium-flat");
    assert_eq!(v["seed"], 3);
    assert_eq!(v["duration_s"], 120.0);
    assert_eq!(v["procedures"].as_array().map(Vec::len), Some(5));
    for key in [
        "count",
        "completed",
        "abandoned",
        "unfinished",
        "mean_time_s",
    ] {
        assert!(v["tack_orders"].get(key).is_some(), "tack_orders.{key}");
    }
    assert!(v["orders"].is_array() && v["marks_reached"].is_array());
    assert!(v["distance_sailed_m"].as_f64().is_some_and(|d| d > 10.0));
}

#[test]
fn sim_summary_names_the_procedures() {
    let out = autopilot_ok(&[
        "sim",
        "--scenario",
        "assets/scenarios/light-chop.toml",
        "--mission",
        "assets/missions/paper-trial.toml",
        "--duration",
        "200",
    ]);
    let text = String::from_utf8_lossy(&out.stdout);
    for name in [
        "BasicTack",
        "TackSheetOut",
        "TackIncreaseAngleToWind",
        "BasicJibe",
    ] {
        assert!(text.contains(name), "{text}");
    }
    assert!(text.contains("tack orders:") && text.contains("marks reached:"));
}

#[test]
fn eval_json_compares_every_strategy_with_intervals() {
    let out = autopilot_ok(&[
        "eval",
        "--seeds",
        "3",
        "--duration",
        "120",
        "--threads",
        "2",
        "--json",
    ]);
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).expect("JSON");
    assert_eq!(v["schema"], "windward.eval/2");
    let scenarios = v["scenarios"].as_array().expect("scenarios");
    assert!(scenarios.len() >= 6);
    for sc in scenarios {
        let rows = sc["strategies"].as_array().expect("rows");
        let names: Vec<&str> = rows.iter().filter_map(|r| r["strategy"].as_str()).collect();
        assert_eq!(names.first(), Some(&"paper"));
        assert_eq!(names.last(), Some(&"oracle"));
        for want in [
            "aging",
            "adaptive",
            "fixed:BasicTack",
            "fixed:BasicJibe",
            "oracle:static",
        ] {
            assert!(names.contains(&want), "{want} missing: {names:?}");
        }
        assert_eq!(rows[0]["time_per_order"]["n"], 3);
        assert!(rows[1]["time_vs_paper"]["mean"].is_number());
        assert!(rows[1]["mission_time_s"]["mean"].is_number());
        assert!(rows[1]["upwind_per_min"]["n"].is_number());
        assert!(rows[1]["clairvoyant"].is_null(), "only with --clairvoyant");
    }
}

#[test]
fn eval_station_json_follows_its_schema() {
    let out = autopilot_ok(&[
        "eval",
        "--station",
        "--family",
        "shifty",
        "--days",
        "1",
        "--day-seed",
        "9",
        "--seeds",
        "2",
        "--first-seed",
        "1000",
        "--threads",
        "2",
        "--json",
    ]);
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).expect("JSON");
    assert_eq!(v["schema"], "windward.station/2");
    assert_eq!(v["mission"], "station-keeping");
    assert_eq!(v["radius_m"], 5.0);
    let cells = v["cells"].as_array().expect("cells");
    let names: Vec<&str> = cells
        .iter()
        .filter_map(|c| c["strategy"].as_str())
        .collect();
    assert_eq!(names, ["aging", "paper"]);
    for c in cells {
        assert_eq!(c["scenario"], "shifty-9-0");
        assert_eq!(
            c["runs"].as_u64().unwrap_or(0) + c["missing"].as_u64().unwrap_or(0),
            2
        );
        let inside = c["inside"]["mean"].as_f64().expect("inside");
        assert!((0.0..=1.0).contains(&inside), "{c}");
        assert!(c["farthest_max_m"].as_f64().expect("farthest") > 0.0, "{c}");
        assert!(c["orders_per_run"]["n"].is_number() && c["failed_per_order"].is_number());
        // A shifty day beats up well within 600 s: the shortest deadline, nobody late.
        assert_eq!(c["deadline_s"], 600.0, "{c}");
        assert_eq!(c["late"], 0, "{c}");
        assert!(
            c["arrival_s"]["mean"].as_f64().expect("arrival") < 600.0,
            "{c}"
        );
    }
    let out = autopilot(&["eval", "--station", "assets/missions/paper-trial.toml"]);
    assert!(!out.status.success());
    let e = String::from_utf8_lossy(&out.stderr);
    assert!(
        e.contains("--station: mission `paper-trial` has no keep_station task"),
        "{e}"
    );
}

#[test]
fn bad_input_is_refused_with_its_place() {
    let out = autopilot(&[
        "sim",
        "--scenario",
        "assets/scenarios/medium-flat.toml",
        "--mission",
        "assets/missions/nope.toml",
    ]);
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("nope.toml"), "{err}");

    let out = autopilot(&[
        "sim",
        "--scenario",
        "assets/scenarios/medium-flat.toml",
        "--mission",
        "assets/missions/paper-trial.toml",
        "--strategy",
        "fixed:Capsize",
    ]);
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("--strategy") && err.contains("Capsize"),
        "{err}"
    );
}

#[test]
fn numeric_flags_out_of_range_are_refused_with_the_flag() {
    // Each with a file that does not exist after it: refused by the flag first, or the test
    // sees the missing file's error instead.
    let sim = |flag: &str, value: &str| {
        autopilot(&[
            "sim",
            "--scenario",
            "assets/scenarios/medium-flat.toml",
            "--mission",
            "/nonexistent/mission.toml",
            flag,
            value,
        ])
    };
    let eval = |flag: &str, value: &str| {
        autopilot(&["eval", "--scenarios", "/nonexistent/scenarios", flag, value])
    };
    let cases = [
        (sim("--duration", "1e12"), "--duration"),
        (sim("--duration", "0"), "--duration"),
        (sim("--duration", "nan"), "--duration"),
        (sim("--control-hz", "1e-300"), "--control-hz"),
        (sim("--control-hz", "1e300"), "--control-hz"),
        (sim("--speed", "1e-300"), "--speed"),
        (eval("--threads", "18446744073709551615"), "--threads"),
        (eval("--threads", "100000"), "--threads"),
        (eval("--threads", "0"), "--threads"),
        (eval("--seeds", "18446744073709551615"), "--seeds"),
        (eval("--duration", "1e12"), "--duration"),
        (
            autopilot(&[
                "calibrate",
                "wind-vane",
                "--config",
                "/nonexistent/run.toml",
                "--seconds",
                "1e300",
            ]),
            "--seconds",
        ),
    ];
    for (out, flag) in cases {
        assert!(!out.status.success(), "{flag} accepted");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(
            err.contains(&format!("{flag}: must be")) && !err.contains("nonexistent"),
            "{err}"
        );
    }
}

#[test]
fn error_messages_cannot_drive_the_terminal() {
    let dir = std::env::temp_dir().join(format!("windward-cli-esc-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("dir");
    let bad = dir.join("boat.toml");
    // A file whose bytes the TOML reader quotes back: a title change and a screen clear.
    std::fs::write(&bad, "[helm]\nkp = \u{1b}]0;pwned\u{7}\u{1b}[2J\u{1b}[H\n").expect("write");
    let config = bad.display().to_string();
    let outs = [
        autopilot(&[
            "sim",
            "--scenario",
            "assets/scenarios/medium-flat.toml",
            "--mission",
            "assets/missions/paper-trial.toml",
            "--config",
            &config,
        ]),
        // A flag's value echoed by the command-line parser.
        autopilot(&[
            "sim",
            "--scenario",
            "x",
            "--mission",
            "y",
            "--seed",
            "\u{1b}[2J7",
        ]),
    ];
    for out in outs {
        assert!(!out.status.success());
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(
            !out.stderr.iter().any(|&b| b == 0x1b || b == 0x07),
            "raw escape in {err:?}"
        );
        assert!(err.contains("\\x1b[2J"), "shown escaped: {err}");
    }
    let _ = std::fs::remove_dir_all(&dir);
}
