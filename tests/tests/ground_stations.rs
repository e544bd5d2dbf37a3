//! The boat with software no one here wrote, as a ground-station user meets it:
//! - the serial radio end to end: the boat on one end of a socat pseudo-terminal pair at
//!   57,600 baud, pymavlink on the other (`tests/pymavlink/serial_e2e.py`: heartbeat,
//!   parameters, mode, RC override, mission upload and read back, a QGroundControl `.plan`
//!   converted and uploaded);
//! - MAVProxy scripted (`tests/pymavlink/mavproxy_e2e.py`: `param fetch`, `mode MANUAL`,
//!   `rc 1 1800`, `mode AUTO`, `wp load`, `wp list`, its output checked, each step timed);
//! - the console, `windward connect serial:...`, over the same kind of radio, in tmux.
//!
//! CI installs socat, pymavlink, MAVProxy and tmux (`.ci/run`); there a missing one fails the
//! test. Elsewhere each test says what is missing and checks nothing.

use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

use windward_tests::{binary, have, have_python, python_check, root};

#[path = "../../app/tests/common/tmux.rs"]
mod tmux;

use tmux::{Session, expect_screen, tmux};

#[test]
fn serial_radio_with_pymavlink() {
    if !have("socat", "-V", "apt-get install socat")
        || !have_python("pymavlink", "pip install pymavlink")
    {
        return;
    }
    let out = python_check("serial_e2e.py");
    for step in [
        "ok   serial 57600: heartbeat seen",
        "ok   serial 57600: parameters listed",
        "ok   serial 57600: mode changed to Manual",
        "ok   serial 57600: RC override moves SERVO_OUTPUT_RAW",
        "ok   mission uploaded over the radio",
        "ok   mission read back identical",
        "ok   the .plan converts with its tasks and fence",
        "ok   .plan mission read back: the same tasks",
        "ok   an item Windward cannot sail is refused INVALID_PARAM1",
    ] {
        assert!(out.contains(step), "{step}:\n{out}");
    }
}

#[test]
fn mavproxy_scripted() {
    if !have("mavproxy.py", "--version", "pip install MAVProxy")
        || !have_python("pymavlink", "pip install pymavlink")
    {
        return;
    }
    let out = python_check("mavproxy_e2e.py");
    for step in [
        "ok   MAVProxy received every parameter declared",
        "ok   MAVProxy `mode MANUAL`: mode change seen",
        "ok   MAVProxy `rc 1 1800`: the rudder servo at 1800 us",
        "ok   MAVProxy `mode AUTO`: mode change seen",
        "ok   MAVProxy `wp load`: the boat accepts the mission",
        "ok   MAVProxy lists the marks A and B",
    ] {
        assert!(out.contains(step), "{step}:\n{out}");
    }
}

/// A child process killed when the test ends, however it ends.
struct Killed(Child);

impl Drop for Killed {
    fn drop(&mut self) {
        let _ = self.0.kill();
        let _ = self.0.wait();
    }
}

/// A socat pseudo-terminal pair at 57,600 baud under `dir`: the boat's end and the station's.
fn radio(dir: &Path) -> (Killed, PathBuf, PathBuf) {
    let (boat, gcs) = (dir.join("boat-radio"), dir.join("gcs-radio"));
    let end = |p: &Path| format!("pty,raw,echo=0,b57600,link={}", p.display());
    let socat = Command::new("socat")
        .args([end(&boat), end(&gcs)])
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .expect("socat");
    let start = Instant::now();
    while !(boat.exists() && gcs.exists()) && start.elapsed() < Duration::from_secs(10) {
        std::thread::sleep(Duration::from_millis(50));
    }
    assert!(boat.exists() && gcs.exists(), "socat made no pty pair");
    (Killed(socat), boat, gcs)
}

#[test]
fn the_console_over_a_serial_radio_in_tmux() {
    if !have("socat", "-V", "apt-get install socat") || !have("tmux", "-V", "apt-get install tmux")
    {
        return;
    }
    let dir = std::env::temp_dir().join(format!("windward-radio-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    let (_socat, boat_end, gcs_end) = radio(&dir);
    let autopilot = binary("autopilot", "autopilot");
    let windward = binary("app", "windward");
    let _boat = Killed(
        Command::new(&autopilot)
            .current_dir(root())
            .args([
                "sim",
                "--realtime",
                "--duration",
                "120",
                "--scenario",
                "assets/scenarios/medium-flat.toml",
                "--mission",
                "assets/missions/paper-trial.toml",
                "--link",
                &format!("serial:{}:57600", boat_end.display()),
            ])
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .spawn()
            .expect("autopilot"),
    );
    let name = format!("windward-radio-{}", std::process::id());
    let cmd = format!(
        "cd {} && {} connect serial:{}:57600 --no-tlog 2>/dev/null",
        root().display(),
        windward.display(),
        gcs_end.display()
    );
    let _session = Session::start(&name, &cmd);
    expect_screen(
        &name,
        &|s| s.contains("AUTO") && s.contains("LINK up") && s.contains(" hb "),
        Duration::from_secs(30),
        "no heartbeat nor mode over the radio",
    );
    // The console steers over the radio too: the takeover is confirmed by the boat.
    tmux(&["send-keys", "-t", &name, "m"]);
    expect_screen(
        &name,
        &|s| s.contains("ground station in control") || s.contains("mode MANUAL"),
        Duration::from_secs(15),
        "the boat never reported the takeover",
    );
    tmux(&["send-keys", "-t", &name, "q"]);
    let _ = std::fs::remove_dir_all(&dir);
}
