//! tmux for the end-to-end tests that use the console as a person does: a detached session, its
//! screen, and waiting for a screen. Shared by the app's tests and `windward-tests` (included
//! by path: neither depends on the other's crate).
#![allow(dead_code)]

use std::process::Command;
use std::time::{Duration, Instant};

/// tmux with `args`; its standard output.
pub fn tmux(args: &[&str]) -> String {
    let out = Command::new("tmux").args(args).output().expect("tmux");
    String::from_utf8_lossy(&out.stdout).into_owned()
}

/// What the session shows now.
pub fn screen(session: &str) -> String {
    tmux(&["capture-pane", "-t", session, "-p"])
}

/// The first screen of which `what` holds within `limit`, if any.
pub fn wait_for(session: &str, what: &dyn Fn(&str) -> bool, limit: Duration) -> Option<String> {
    let start = Instant::now();
    while start.elapsed() < limit {
        let s = screen(session);
        if what(&s) {
            return Some(s);
        }
        std::thread::sleep(Duration::from_millis(250));
    }
    None
}

/// Waits for a screen of which `what` holds; panics with `failure` and the screen when none
/// comes within `limit`.
pub fn expect_screen(session: &str, what: &dyn Fn(&str) -> bool, limit: Duration, failure: &str) {
    if wait_for(session, what, limit).is_none() {
        panic!("{failure}:\n{}", screen(session));
    }
}

/// A tmux session closed when the test ends.
pub struct Session(pub String);

impl Session {
    /// A detached session `name` of 100x30 running the shell command `cmd`.
    pub fn start(name: &str, cmd: &str) -> Session {
        tmux(&[
            "new-session",
            "-d",
            "-s",
            name,
            "-x",
            "100",
            "-y",
            "30",
            cmd,
        ]);
        Session(name.to_owned())
    }
}

impl Drop for Session {
    fn drop(&mut self) {
        tmux(&["kill-session", "-t", &self.0]);
    }
}
