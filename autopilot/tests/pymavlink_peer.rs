//! Interoperability with a real MAVLink peer: tests/pymavlink/e2e.py drives
//! `autopilot sim --realtime` with pymavlink (heartbeat and mode, parameters, manual takeover
//! and RC override, tack command and events, signing: unsigned and replayed commands refused; the .tlog the boat wrote).
//!
//! CI installs pymavlink (`.ci/run`); there the test fails without it. Elsewhere, without
//! Python or pymavlink, it says so and passes without checking anything.

use std::path::Path;
use std::process::Command;

#[test]
fn pymavlink_drives_the_simulated_boat() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let have = Command::new("python3")
        .args(["-c", "import pymavlink"])
        .status()
        .is_ok_and(|s| s.success());
    if !have {
        assert!(
            std::env::var_os("CI").is_none(),
            "CI must have pymavlink (pip install pymavlink)"
        );
        eprintln!("pymavlink not installed: interoperability not checked here");
        return;
    }
    let out = Command::new("python3")
        .arg(root.join("tests/pymavlink/e2e.py"))
        .arg(env!("CARGO_BIN_EXE_autopilot"))
        .arg(&root)
        .output()
        .expect("python3");
    let stdout = String::from_utf8_lossy(&out.stdout);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        out.status.success(),
        "pymavlink end-to-end failed:\n{stdout}\n{stderr}"
    );
    assert!(stdout.contains("30 passed, 0 failed"), "{stdout}");
}
