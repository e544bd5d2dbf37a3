//! Helpers shared by Windward's end-to-end tests: paths to the assets and a quick way to sail.

use autopilot::config::BoatConfig;
use autopilot::sim::{Setup, SimOptions};
use std::path::PathBuf;

/// The repository's root.
pub fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .map(|p| p.to_path_buf())
        .unwrap_or_default()
}

/// A file under `assets/`.
pub fn asset(rel: &str) -> PathBuf {
    root().join("assets").join(rel)
}

/// A file under `tests/data/`.
pub fn data(rel: &str) -> PathBuf {
    root().join("tests").join("data").join(rel)
}

/// The default boat with a scenario and a mission from the assets.
pub fn setup(scenario: &str, mission: &str) -> Setup {
    setup_paths(
        asset(&format!("scenarios/{scenario}.toml")),
        asset(&format!("missions/{mission}.toml")),
    )
}

/// The default boat with a scenario and a mission given by path.
pub fn setup_paths(scenario: PathBuf, mission: PathBuf) -> Setup {
    let boat = BoatConfig::load(asset("boat.toml")).unwrap_or_else(|e| panic!("{e}"));
    Setup::load(&scenario, &mission, boat).unwrap_or_else(|e| panic!("{e}"))
}

/// Sail options for a seed and a duration, the paper's selector.
pub fn opts(seed: u64, duration: f64) -> SimOptions {
    SimOptions {
        seed,
        duration,
        ..SimOptions::default()
    }
}

/// A binary of the workspace, built (as `cargo build -p PACKAGE --bin NAME` in the profile of
/// this test) if need be: the end-to-end tests here drive `autopilot` and `windward` as a user
/// does.
pub fn binary(package: &str, name: &str) -> PathBuf {
    let exe = std::env::current_exe().unwrap_or_default();
    // target/<profile>/deps/<test> -> target/<profile>
    let dir = exe
        .parent()
        .and_then(|d| d.parent())
        .map(|d| d.to_path_buf())
        .unwrap_or_default();
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    let mut build = std::process::Command::new(cargo);
    build
        .current_dir(root())
        .args(["build", "--quiet", "-p", package, "--bin", name]);
    if dir.file_name().is_some_and(|n| n == "release") {
        build.arg("--release");
    }
    let status = build.status();
    assert!(
        status.as_ref().is_ok_and(|s| s.success()),
        "cargo build -p {package} --bin {name}: {status:?}"
    );
    dir.join(name)
}

/// Whether a program is on the PATH (run with `arg`, e.g. `-V`). In CI (`CI` set) a missing
/// one fails the test that needs it (`.ci/run` installs it); elsewhere the test says so and
/// checks nothing.
pub fn have(program: &str, arg: &str, install: &str) -> bool {
    available(
        std::process::Command::new(program).arg(arg),
        program,
        install,
    )
}

/// Whether python3 imports `module` (see [`have`] for CI).
pub fn have_python(module: &str, install: &str) -> bool {
    let import = format!("import {module}");
    let what = format!("Python's {module}");
    available(
        std::process::Command::new("python3").args(["-c", &import]),
        &what,
        install,
    )
}

fn available(probe: &mut std::process::Command, what: &str, install: &str) -> bool {
    let ok = probe.output().is_ok_and(|o| o.status.success());
    if !ok {
        assert!(
            std::env::var_os("CI").is_none(),
            "CI must have {what} ({install})"
        );
        eprintln!("{what} not installed ({install}): not checked here");
    }
    ok
}

/// Runs one of the Python checks of `tests/pymavlink/` against the `autopilot` binary; fails
/// with its output unless it ends with `N passed, 0 failed`. Returns its output.
pub fn python_check(script: &str) -> String {
    let autopilot = binary("autopilot", "autopilot");
    let out = std::process::Command::new("python3")
        .arg(root().join("tests/pymavlink").join(script))
        .arg(&autopilot)
        .arg(root())
        .output()
        .unwrap_or_else(|e| panic!("python3 {script}: {e}"));
    let stdout = String::from_utf8_lossy(&out.stdout).into_owned();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{script} failed:\n{stdout}\n{stderr}");
    let last = stdout.lines().last().unwrap_or_default();
    assert!(last.ends_with(" passed, 0 failed"), "{script}: {stdout}");
    println!("{stdout}");
    stdout
}
