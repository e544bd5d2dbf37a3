//! The statistics file through the autopilot binary: what every strategy learned is kept, an
//! entry that fails to load is kept, an unparsable file is set aside (never destroyed) and the
//! boat still sails; and the ground station is told (STATUSTEXT) of the file set aside, of a
//! failed save and of a flight log that cannot be opened.

use autopilot::persist::StatisticsFile;
use link::Message;
use link::dialect::generated::{MavMessage, MavSeverity};
use link::frame::Header;
use link::parser::FrameParser;
use std::net::UdpSocket;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Output, Stdio};
use std::time::{Duration, Instant};

fn temp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("windward-statfile-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).expect("dir");
    d
}

fn command(stats: &Path, extra: &[&str]) -> Command {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let mut c = Command::new(env!("CARGO_BIN_EXE_autopilot"));
    c.current_dir(root)
        .args([
            "sim",
            "--realtime",
            "--speed",
            "100",
            "--scenario",
            "assets/scenarios/medium-flat.toml",
            "--mission",
            "assets/missions/paper-trial.toml",
        ])
        .args(extra)
        .arg("--statistics")
        .arg(stats);
    c
}

/// Sails 300 s of boat time (3 s at speed 100), long enough for several recorded attempts.
fn sail(stats: &Path, extra: &[&str]) -> Output {
    let mut args = vec!["--duration", "300", "--link", "udpin:127.0.0.1:0"];
    args.extend_from_slice(extra);
    let out = command(stats, &args).output().expect("run autopilot");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    out
}

fn attempts(doc: &StatisticsFile, strategy: &str) -> u64 {
    doc.strategy(strategy).map_or(0, |s| s.attempts())
}

fn load(p: &Path) -> StatisticsFile {
    StatisticsFile::load(p)
        .expect("readable")
        .expect("the file exists")
}

#[test]
fn another_strategy_keeps_what_the_others_learned() {
    let d = temp("strategies");
    let stats = d.join("selector.json");
    sail(&stats, &[]);
    let aging = load(&stats).strategies["aging"].clone();
    let learned = attempts(&load(&stats), "aging");
    assert!(learned > 0, "the default strategy learned nothing");
    sail(&stats, &["--strategy", "paper"]);
    let doc = load(&stats);
    assert_eq!(
        doc.strategies["aging"], aging,
        "aging's statistics kept as they were"
    );
    assert!(attempts(&doc, "paper") > 0, "paper's saved beside them");
    // Back to aging: it goes on from what it had, and paper's stay.
    sail(&stats, &[]);
    let doc = load(&stats);
    assert!(attempts(&doc, "aging") > learned);
    assert!(attempts(&doc, "paper") > 0);
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn an_entry_that_fails_to_load_is_kept() {
    let d = temp("entry");
    let stats = d.join("selector.json");
    // A version 1 file (the previous format, still read) whose BasicTack entry aging refuses.
    let bad = serde_json::json!({"times": [-1.0], "attempts": 1, "successes": 0, "failures": 1});
    let v1 = serde_json::json!({
        "schema": "windward.selector/1",
        "strategy": "aging",
        "procedures": [{"name": "BasicTack", "state": bad}],
    });
    std::fs::write(&stats, v1.to_string()).expect("write");
    let out = sail(&stats, &[]);
    let doc = load(&stats);
    let kept = doc
        .unreadable
        .iter()
        .find(|e| e.strategy == "aging" && e.name == "BasicTack")
        .unwrap_or_else(|| panic!("the refused entry is kept: {doc:?}"));
    assert_eq!(kept.state, bad);
    assert!(attempts(&doc, "aging") > 0, "and the boat learned on");
    assert!(String::from_utf8_lossy(&out.stderr).contains("not restored"));
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn an_unparsable_file_is_set_aside_and_the_boat_sails() {
    let d = temp("aside");
    let stats = d.join("selector.json");
    let garbage = b"{\"schema\": \"windward.selector/2\", \"strategies\": {\"aging\": [tru";
    std::fs::write(&stats, garbage).expect("write");
    let out = sail(&stats, &[]);
    let aside: Vec<PathBuf> = std::fs::read_dir(&d)
        .expect("list")
        .filter_map(|e| e.ok())
        .map(|e| e.path())
        .filter(|p| p.to_string_lossy().contains("selector.json.unreadable-"))
        .collect();
    assert_eq!(aside.len(), 1, "{aside:?}");
    assert_eq!(std::fs::read(&aside[0]).expect("set aside"), garbage);
    assert!(
        attempts(&load(&stats), "aging") > 0,
        "learning started afresh"
    );
    assert!(String::from_utf8_lossy(&out.stderr).contains("set aside"));
    let _ = std::fs::remove_dir_all(&d);
}

/// A ground station's HEARTBEAT frame.
fn gcs_heartbeat(seq: u8) -> Vec<u8> {
    let h = Header {
        seq,
        ..link::testkit::GCS
    };
    link::testkit::frame(h, &link::connection::gcs_heartbeat())
}

/// Acting as a ground station on `sock` (a heartbeat to whoever sends to it, every 200 ms):
/// the STATUSTEXTs (severity, first chunk) the boat sends until `until` holds of them or the
/// time runs out.
fn status_texts(
    sock: &UdpSocket,
    within: Duration,
    until: impl Fn(&[(MavSeverity, String)]) -> bool,
) -> Vec<(MavSeverity, String)> {
    sock.set_read_timeout(Some(Duration::from_millis(100)))
        .expect("timeout");
    let mut texts = Vec::new();
    let mut buf = [0u8; 2048];
    let end = Instant::now() + within;
    let mut beat = Instant::now();
    let mut seq = 0u8;
    while Instant::now() < end && !until(&texts) {
        let Ok((n, from)) = sock.recv_from(&mut buf) else {
            continue;
        };
        if beat.elapsed() >= Duration::from_millis(200) {
            let _ = sock.send_to(&gcs_heartbeat(seq), from);
            seq = seq.wrapping_add(1);
            beat = Instant::now();
        }
        let mut p = FrameParser::new();
        for f in p.parse_all(&buf[..n]).into_iter().flatten() {
            if let Ok(Message::Common(m)) = f.message()
                && let MavMessage::STATUSTEXT(t) = &*m
                && t.chunk_seq == 0
            {
                texts.push((t.severity, t.text.to_str().unwrap_or("?").to_owned()));
            }
        }
    }
    texts
}

fn has(texts: &[(MavSeverity, String)], severity: MavSeverity, prefix: &str) -> bool {
    texts
        .iter()
        .any(|(s, t)| *s == severity && t.starts_with(prefix))
}

fn spawn_towards(sock: &UdpSocket, stats: &Path, extra: &[&str]) -> Child {
    let to = format!("udpout:{}", sock.local_addr().expect("addr"));
    let mut args = vec!["--duration", "100000", "--link", to.as_str()];
    args.extend_from_slice(extra);
    command(stats, &args)
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .expect("spawn autopilot")
}

/// Runs a boat sending to a socket of ours, acting as its ground station, until it sends a
/// STATUSTEXT of `severity` starting with `prefix` (or 30 s pass); whether it did.
fn told(stats: &Path, extra: &[&str], severity: MavSeverity, prefix: &str) -> bool {
    let sock = UdpSocket::bind("127.0.0.1:0").expect("bind");
    let mut child = spawn_towards(&sock, stats, extra);
    let texts = status_texts(&sock, Duration::from_secs(30), |t| has(t, severity, prefix));
    let _ = child.kill();
    let _ = child.wait();
    has(&texts, severity, prefix)
}

#[test]
fn the_ground_station_is_told_of_a_file_set_aside() {
    let d = temp("told-aside");
    let stats = d.join("selector.json");
    std::fs::write(&stats, b"\x00\x01 not json").expect("write");
    assert!(told(
        &stats,
        &[],
        MavSeverity::MAV_SEVERITY_WARNING,
        "statistics set aside as "
    ));
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn the_ground_station_is_told_of_a_flight_log_that_cannot_open() {
    let d = temp("told-tlog");
    // A flight log whose folder is a file.
    std::fs::write(d.join("not-a-dir"), b"").expect("write");
    let tlog = d.join("not-a-dir").join("flight.tlog");
    assert!(told(
        &d.join("selector.json"),
        &["--tlog", tlog.to_str().expect("utf-8")],
        MavSeverity::MAV_SEVERITY_ERROR,
        "no flight log: cannot open"
    ));
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn the_ground_station_is_told_of_a_failed_save() {
    let d = temp("told-save");
    // The statistics' folder is gone once the boat has started: every save fails.
    let gone = d.join("gone");
    std::fs::create_dir_all(&gone).expect("dir");
    let remover = {
        let gone = gone.clone();
        std::thread::spawn(move || {
            std::thread::sleep(Duration::from_millis(300));
            std::fs::remove_dir_all(&gone).expect("remove the folder");
        })
    };
    assert!(told(
        &gone.join("selector.json"),
        &[],
        MavSeverity::MAV_SEVERITY_ERROR,
        "statistics not saved: "
    ));
    remover.join().expect("remover");
    let _ = std::fs::remove_dir_all(&d);
}
