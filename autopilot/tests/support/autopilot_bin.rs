//! Running the `autopilot` binary from the workspace's root, for the tests of its commands.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// The workspace's root (where `assets/` is).
fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

/// Runs `autopilot ARGS...` from the root.
pub fn autopilot(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_autopilot"))
        .current_dir(root())
        .args(args)
        .output()
        .expect("run autopilot")
}

/// Runs it, asserts it succeeded (showing its standard error if not) and returns its output.
pub fn ok(args: &[&str]) -> Vec<u8> {
    let out = autopilot(args);
    assert!(
        out.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    out.stdout
}
