//! The driver's fixes against gpsd's on real receivers' recordings: every log shipped in
//! `tests/data/gpsd` and every `*.log` (with its `.chk`) in the folder named by the
//! environment variable `WINDWARD_GPSD_DIR`. The same bounds hold for every log: nothing
//! here knows one file from another. `cargo run -p drivers --example gpsd_compare -- DIR`
//! prints the table.

mod gpsd_compare;

use gpsd_compare::{Comparison, HEADER, compare, logs_in, row};
use std::path::PathBuf;

/// Checks one comparison against the family's bounds; returns what is wrong.
fn problems(c: &Comparison) -> Vec<String> {
    let mut v = Vec::new();
    let mut check = |ok: bool, what: &str| {
        if !ok {
            v.push(format!("{}: {what}", c.name));
        }
    };
    check(c.gpsd > 0, "gpsd has no fix: not a usable log");
    // Every epoch gpsd made a fix of, but a twentieth (gpsd and we may differ on an epoch
    // left half-sent at the start or the end of a recording).
    check(
        c.matched * 20 >= c.gpsd * 19,
        "fewer than 95 % of gpsd's fixes",
    );
    check(
        c.extra <= 2.max(c.gpsd / 20),
        "more than 5 % of our fixes unknown to gpsd",
    );
    check(c.position_m.0 <= 0.05, "median position error above 5 cm");
    check(c.position_m.1 <= 0.25, "position error above 25 cm");
    check(c.speed_ms.1 <= 0.05, "speed error above 0.05 m/s");
    check(c.course_max_deg <= 1.0, "course error above 1 deg");
    check(c.course_invented == 0, "a course where gpsd knows none");
    check(
        c.course_missing * 10 <= c.matched,
        "no course on more than 10 % of epochs gpsd has one for",
    );
    v
}

fn run(dir: &std::path::Path) -> usize {
    let logs = logs_in(dir);
    let mut bad = Vec::new();
    let mut table = vec![HEADER.to_string()];
    for log in &logs {
        let c = compare(log);
        table.push(row(&c));
        bad.extend(problems(&c));
    }
    let table = table.join("\n");
    assert!(bad.is_empty(), "{}\n{table}", bad.join("\n"));
    println!("{table}");
    logs.len()
}

#[test]
fn shipped_logs_match_gpsd() {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/data/gpsd");
    assert_eq!(run(&dir), 7);
}

#[test]
fn logs_named_by_the_environment_match_gpsd() {
    let Some(dir) = std::env::var_os("WINDWARD_GPSD_DIR") else {
        eprintln!("WINDWARD_GPSD_DIR not set: no further logs checked");
        return;
    };
    let n = run(&PathBuf::from(&dir));
    assert!(n > 0, "no *.log with a .chk in {}", dir.to_string_lossy());
}
