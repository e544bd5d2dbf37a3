//! The console's error messages cannot drive the terminal: a file's bytes quoted back by a
//! parser, or a flag's value echoed by the command line, are printed escaped.

use std::process::Command;

mod common;

fn windward(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_windward"))
        .args(args)
        .output()
        .expect("run windward")
}

#[test]
fn terminal_escapes_in_errors_are_shown_not_obeyed() {
    let dir = common::tmp_dir("esc");
    // A mission file whose bad line sets the terminal's title and clears the screen, and
    // flight logs whose very names do.
    let mission = common::file(
        &dir,
        "mission.toml",
        "accept_radius = \u{1b}]0;pwned\u{7}\u{1b}[2J\u{1b}[H\n",
    );
    let tlog = dir
        .join("\u{1b}]0;pwned\u{7}\u{1b}[2J.tlog")
        .display()
        .to_string();
    let ok_tlog = common::file(&dir, "empty.tlog", "");
    // (the run, whether its error quotes the escapes); a mission's error is the boat's own
    // (`contract::mission`), which quotes the bad line.
    let runs = [
        (windward(&["replay", &tlog]), true),
        (
            windward(&["export", &tlog, "--track", &format!("{tlog}.gpx")]),
            true,
        ),
        (windward(&["sim", "--seed", "\u{1b}[2J1"]), true),
        (windward(&["replay", &ok_tlog, "--mission", &mission]), true),
        (
            windward(&[
                "connect",
                "udpout:127.0.0.1:9",
                "--mission",
                &mission,
                "--no-tlog",
            ]),
            true,
        ),
    ];
    for (out, quotes) in runs {
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(!out.status.success(), "{err}");
        assert!(
            !out.stderr.iter().any(|&b| b == 0x1b || b == 0x07),
            "raw escape in {err:?}"
        );
        assert_eq!(err.contains("\\x1b[2J"), quotes, "shown escaped: {err}");
    }
    let _ = std::fs::remove_dir_all(&dir);
}
