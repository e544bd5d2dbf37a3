//! The console as a person uses it, in tmux: `windward sim` shows the procedure list and a tack
//! event within a minute; the takeover key shows MANUAL at once and the autopilot reports it;
//! `q` while steering asks first (Esc goes on steering); a parameter the boat refuses (a
//! procedure already in the list) is shown REFUSED; `q` then `a` hands back and quits.
//!
//! CI installs tmux (`.ci/run`); there the test fails without it. Elsewhere, without tmux, it
//! says so and checks nothing.

use std::path::Path;
use std::process::Command;
use std::time::{Duration, Instant};

#[path = "common/tmux.rs"]
mod tmux;

use tmux::{Session, expect_screen, screen, tmux, wait_for};

#[test]
fn windward_sim_in_tmux() {
    if Command::new("tmux").arg("-V").output().is_err() {
        assert!(std::env::var_os("CI").is_none(), "CI must have tmux");
        eprintln!("tmux not installed: the console was not checked in a terminal");
        return;
    }
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let name = format!("windward-e2e-{}", std::process::id());
    let cmd = format!(
        "cd {} && {} sim --no-tlog --scenario assets/scenarios/medium-flat.toml 2>/dev/null",
        root.display(),
        env!("CARGO_BIN_EXE_windward")
    );
    let _session = Session::start(&name, &cmd);

    // The console comes up with the procedure list; a tack follows within a minute. On `m`, at
    // once the console shows the takeover it asked for; then the autopilot's heartbeat confirms
    // it (the log says who is in control).
    type Screen = (fn(&str) -> bool, u64, &'static str);
    let up: [Screen; 2] = [
        (
            |s| s.contains("Procedures") && s.contains("Basic") && s.contains("AUTO"),
            20,
            "no procedure list",
        ),
        (
            |s| s.contains("started") || s.contains("success"),
            60,
            "no tack event within a minute",
        ),
    ];
    let takeover: [Screen; 2] = [
        (|s| s.contains("MANUAL"), 2, "takeover not shown"),
        (
            |s| s.contains("ground station in control") || s.contains("mode MANUAL"),
            10,
            "autopilot never reported manual",
        ),
    ];
    for (keys, screens) in [(None, up), (Some("m"), takeover)] {
        if let Some(k) = keys {
            tmux(&["send-keys", "-t", &name, k]);
        }
        for (what, seconds, failure) in screens {
            expect_screen(&name, &what, Duration::from_secs(seconds), failure);
        }
    }

    // Quitting while steering asks first; Esc goes on steering.
    tmux(&["send-keys", "-t", &name, "q"]);
    let asked = wait_for(
        &name,
        &|s| s.contains("Quit while steering?") && s.contains("hand back to AUTO"),
        Duration::from_secs(3),
    );
    assert!(asked.is_some(), "no quit confirmation:\n{}", screen(&name));
    tmux(&["send-keys", "-t", &name, "Escape"]);
    let steering = wait_for(
        &name,
        &|s| !s.contains("Quit while steering?") && s.contains("RUDDER"),
        Duration::from_secs(3),
    );
    assert!(
        steering.is_some(),
        "cancel did not go on steering:\n{}",
        screen(&name)
    );

    // A value the boat refuses (BasicTack is already procedure 1) is shown refused.
    tmux(&["send-keys", "-t", &name, "p"]);
    let listed = wait_for(&name, &|s| s.contains("TACK_PROC2"), Duration::from_secs(5));
    assert!(listed.is_some(), "no parameter list:\n{}", screen(&name));
    for k in [
        "/", "P", "R", "O", "C", "2", "Enter", "Enter", "BSpace", "1", "Enter",
    ] {
        tmux(&["send-keys", "-t", &name, k]);
        std::thread::sleep(Duration::from_millis(100));
    }
    let refused = wait_for(&name, &|s| s.contains("REFUSED 1"), Duration::from_secs(5));
    assert!(refused.is_some(), "refusal not shown:\n{}", screen(&name));
    tmux(&["send-keys", "-t", &name, "Escape"]);
    tmux(&["send-keys", "-t", &name, "Escape"]);

    // Quit, handing back: the console exits.
    tmux(&["send-keys", "-t", &name, "q"]);
    let asked = wait_for(
        &name,
        &|s| s.contains("Quit while steering?"),
        Duration::from_secs(3),
    );
    assert!(asked.is_some(), "no quit confirmation:\n{}", screen(&name));
    tmux(&["send-keys", "-t", &name, "a"]);
    let start = Instant::now();
    while start.elapsed() < Duration::from_secs(10) {
        let alive = Command::new("tmux")
            .args(["has-session", "-t", &name])
            .status()
            .is_ok_and(|s| s.success());
        if !alive {
            return;
        }
        std::thread::sleep(Duration::from_millis(250));
    }
    panic!("the console did not quit after a:\n{}", screen(&name));
}
