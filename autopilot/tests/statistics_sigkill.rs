//! The selector's statistics survive a SIGKILL at any moment: every attempt recorded before the
//! kill is in the file, the file is always whole, and a restart continues from it.

use autopilot::persist::StatisticsFile;
use std::io::{BufRead, BufReader};
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

fn spawn(stats: &Path) -> Child {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    Command::new(env!("CARGO_BIN_EXE_autopilot"))
        .current_dir(root)
        .args([
            "sim",
            "--realtime",
            "--speed",
            "50",
            "--duration",
            "100000",
            "--scenario",
            "assets/scenarios/medium-flat.toml",
            "--mission",
            "assets/missions/paper-trial.toml",
            "--link",
            "udpin:127.0.0.1:0",
            "--statistics",
        ])
        .arg(stats)
        .stdout(Stdio::piped())
        .stderr(Stdio::null())
        .spawn()
        .expect("spawn autopilot")
}

fn attempts_in(path: &Path) -> u64 {
    StatisticsFile::load(path)
        .expect("the file is always whole")
        .expect("the file exists")
        .strategy("aging")
        .expect("the default strategy's statistics")
        .attempts()
}

/// Runs until `saves` saves were reported (or `after` elapsed), kills with SIGKILL, and returns
/// the number of attempts the last reported save held.
fn run_and_kill(stats: &Path, saves: usize, after: Option<Duration>) -> u64 {
    let mut child = spawn(stats);
    let out = child.stdout.take().expect("stdout");
    let (tx, rx) = std::sync::mpsc::channel();
    std::thread::spawn(move || {
        for line in BufReader::new(out).lines().map_while(Result::ok) {
            if let Some(n) = line
                .strip_prefix("statistics saved: ")
                .and_then(|r| r.strip_suffix(" attempts"))
                .and_then(|n| n.parse::<u64>().ok())
                && tx.send(n).is_err()
            {
                break;
            }
        }
    });
    let start = Instant::now();
    let mut last = 0;
    let mut seen = 0;
    while seen < saves && start.elapsed() < Duration::from_secs(60) {
        if let Some(a) = after
            && start.elapsed() >= a
        {
            break;
        }
        if let Ok(n) = rx.recv_timeout(Duration::from_millis(5)) {
            last = n;
            seen += 1;
        }
    }
    child.kill().expect("SIGKILL");
    let _ = child.wait();
    // Saves reported between our last read and the kill count too.
    while let Ok(n) = rx.try_recv() {
        last = n;
    }
    last
}

fn temp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("windward-kill-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).expect("dir");
    d.join("selector.json")
}

#[test]
fn no_recorded_attempt_is_lost_to_a_sigkill() {
    let stats = temp("a");
    let mut before = 0;
    for (k, saves) in [3usize, 1, 4].into_iter().enumerate() {
        let reported = run_and_kill(&stats, saves, None);
        let on_disk = attempts_in(&stats);
        assert!(
            on_disk >= reported,
            "run {k}: {reported} attempts reported saved, {on_disk} on disk"
        );
        // A restart continues from the file: the count only grows.
        assert!(on_disk > before, "run {k}: {on_disk} after {before}");
        before = on_disk;
    }
    // Killed at arbitrary moments, possibly in the middle of a write.
    for ms in [350u64, 820, 1290] {
        let reported = run_and_kill(&stats, usize::MAX, Some(Duration::from_millis(ms)));
        let on_disk = attempts_in(&stats);
        assert!(on_disk >= reported && on_disk >= before);
        before = on_disk;
    }
    let dir = stats.parent().expect("dir");
    let leftovers: Vec<_> = std::fs::read_dir(dir)
        .expect("list")
        .filter_map(|e| e.ok())
        .filter(|e| e.file_name() != "selector.json")
        .collect();
    // A kill mid-write may leave a temporary file; it never replaces the good one.
    assert!(leftovers.len() <= 1, "{leftovers:?}");
    let _ = std::fs::remove_dir_all(dir);
}
