//! `autopilot run --simulate`: the boat's runtime on the simulated boat, its GPS and IMU
//! emulated on pseudo-terminals and read through the real serial drivers, end to end.

use std::path::{Path, PathBuf};
use std::process::Command;

fn assets() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../assets")
}

struct TempDir(PathBuf);

impl Drop for TempDir {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

/// A run configuration for the simulator in its own folder: the shipped boat and mission,
/// the link on a free loopback port, the devices' links in the folder.
fn setup(name: &str) -> (TempDir, PathBuf) {
    let dir = std::env::temp_dir().join(format!("windward-hil-run-{name}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    let a = assets();
    let text = format!(
        "boat = {boat:?}\nmission = {mission:?}\ncontrol_hz = 10.0\n\
         [link]\naddresses = [\"udpin:127.0.0.1:0\"]\n\
         [hardware.gps]\ntransport = \"serial\"\nserial_port = {gps:?}\n\
         [hardware.imu]\nport = {imu:?}\n",
        boat = a.join("boat.toml"),
        mission = a.join("missions/paper-trial.toml"),
        gps = dir.join("gps"),
        imu = dir.join("imu"),
    );
    let config = dir.join("hil.toml");
    std::fs::write(&config, text).expect("write the run configuration");
    (TempDir(dir), config)
}

fn run(config: &Path, scenario: &Path, duration: f64) -> (bool, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_autopilot"))
        .arg("run")
        .arg("--config")
        .arg(config)
        .arg("--simulate")
        .arg(scenario)
        .args(["--speed", "20", "--duration", &duration.to_string()])
        .output()
        .expect("run the autopilot");
    (
        out.status.success(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

#[test]
fn the_boat_reaches_its_first_mark_on_the_serial_drivers() {
    let (_dir, config) = setup("mark");
    let (ok, err) = run(&config, &assets().join("scenarios/medium-flat.toml"), 45.0);
    assert!(ok, "{err}");
    assert!(err.contains("mark A reached"), "{err}");
    let summary = err
        .lines()
        .find(|l| l.contains("hardware in the loop:"))
        .unwrap_or_else(|| panic!("no summary: {err}"));
    for part in [
        "0 checksum errors, opened 1 times, 0 failures",
        "configuration Some(Done)",
        "IMU: ",
    ] {
        assert!(summary.contains(part), "{part:?} not in {summary}");
    }
    assert!(
        summary.contains("samples read, opened 1 times, 0 failures"),
        "{summary}"
    );
}

#[test]
fn silent_devices_are_reported_reopened_and_sail_on() {
    let (dir, config) = setup("reopen");
    let base = std::fs::read_to_string(assets().join("scenarios/medium-flat.toml"))
        .expect("read the scenario");
    // A scenario's name is its file's stem: the faulty copy keeps the name.
    let scenario = dir.0.join("medium-flat.toml");
    std::fs::write(
        &scenario,
        format!(
            "{base}\n[[faults]]\nkind = \"imu_lost\"\nstart = 8.0\nend = 14.0\n\
             [[faults]]\nkind = \"gps_lost\"\nstart = 16.0\nend = 23.0\n"
        ),
    )
    .expect("write the scenario");
    let (ok, err) = run(&config, &scenario, 32.0);
    assert!(ok, "{err}");
    for line in [
        "IMU driver: closed: IMU silent",
        "IMU driver: port opened (2 times)",
        "GPS driver: closed: GPS silent",
        "GPS driver: port opened (2 times)",
    ] {
        assert!(err.contains(line), "{line:?} not in {err}");
    }
    // Back to work after each: the IMU's and the GPS's last "back" come after their faults.
    let back_at = |what: &str| {
        err.lines()
            .filter(|l| l.contains(what))
            .filter_map(|l| l.rsplit("time=").next()?.parse::<f64>().ok())
            .fold(f64::NEG_INFINITY, f64::max)
    };
    assert!(back_at("imu back") >= 14.0, "{err}");
    assert!(back_at("gps back") >= 23.0, "{err}");
}

#[test]
fn the_boats_own_configuration_is_refused_naming_the_key() {
    let (ok, err) = run(
        &assets().join("black-python.toml"),
        &assets().join("scenarios/medium-flat.toml"),
        1.0,
    );
    assert!(!ok);
    assert!(
        err.contains("black-python.toml: hardware.gps.transport: must be \"serial\""),
        "{err}"
    );
    let out = Command::new(env!("CARGO_BIN_EXE_autopilot"))
        .args(["run", "--config", "x.toml", "--seed", "3"])
        .output()
        .expect("run");
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("--simulate"));
}
