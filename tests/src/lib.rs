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
