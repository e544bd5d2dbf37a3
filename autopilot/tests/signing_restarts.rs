//! The boat's signing across restarts, end to end through `open_link` and the real UDP link:
//! twenty quick restarts, then a station with a correct clock is obeyed at once; a timestamp
//! stored from the future is pulled back at start and the station obeyed too.

use std::os::unix::fs::PermissionsExt;
use std::path::{Path, PathBuf};
use std::time::Duration;

use autopilot::runtime::{LinkOptions, LoopOptions, OpenLink, control_loop, open_link};
use link::FrameParser;
use link::dialect::command::{CommandLong, MAV_CMD_DO_SET_MODE};
use link::dialect::{CommandResult, Message};
use link::frame::encode_message;
use link::signing::{
    FUTURE_SLACK, FileTimestampStore, MAX_TIMESTAMP, SigningKey, TimestampStore,
    timestamp_from_unix,
};
use link::testkit::GCS;

const PASSPHRASE: &str = "windward restarts";

mod common;

fn temp_dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("windward-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).expect("temp dir");
    d
}

fn options(key: &Path) -> LinkOptions {
    LinkOptions {
        addresses: vec!["udpin:127.0.0.1:0".to_string()],
        signing_key: Some(key.to_owned()),
        ..LinkOptions::default()
    }
}

fn sim() -> (autopilot::vessel::Vessel, autopilot::runtime::SimBackend) {
    common::shipped_vessel("light-chop.toml")
}

fn runtime() -> tokio::runtime::Runtime {
    tokio::runtime::Builder::new_current_thread()
        .enable_all()
        .build()
        .expect("runtime")
}

/// Starts the boat's link, lets it poll a few times, and stops it cleanly.
fn quick_restart(key: &Path) {
    runtime().block_on(async {
        let (mut v, _) = sim();
        let (tx, rx) = tokio::sync::oneshot::channel::<()>();
        let open = open_link(&mut v, &options(key), async {
            let _ = rx.await;
        })
        .await
        .expect("link");
        tokio::time::sleep(Duration::from_millis(30)).await;
        let _ = tx.send(());
        let _ = open.task.await;
    });
}

/// Runs the boat and has a station with a correct clock ask for Hold, signed; the result
/// acknowledged, if any within 3 s.
fn station_asks_for_hold(key: &Path) -> Option<CommandResult> {
    runtime().block_on(async {
        let (mut v, mut boat) = sim();
        let (tx, rx) = tokio::sync::oneshot::channel::<()>();
        let OpenLink {
            mut handle,
            task,
            udp_addr,
            clock,
        } = open_link(&mut v, &options(key), async {
            let _ = rx.await;
        })
        .await
        .expect("link");
        let (stop_tx, stop_rx) = tokio::sync::oneshot::channel::<()>();
        let control = tokio::spawn(async move {
            let opts = LoopOptions {
                clock: Some(clock),
                ..LoopOptions::default()
            };
            control_loop(&mut v, &mut boat, &mut handle, &opts, async {
                let _ = stop_rx.await;
            })
            .await;
        });
        let sock = tokio::net::UdpSocket::bind("127.0.0.1:0")
            .await
            .expect("bind");
        let boat_addr = udp_addr.expect("bound");
        let key = SigningKey::from_passphrase(PASSPHRASE);
        let mut station = link::testkit::signing(&key, 0, link::unix_now());
        let m = Message::CommandLong(CommandLong {
            target_system: 1,
            target_component: 1,
            command: MAV_CMD_DO_SET_MODE,
            confirmation: 0,
            params: [1.0, 4.0, 0.0, 0.0, 0.0, 0.0, 0.0],
        });
        let mut result = None;
        let deadline = tokio::time::Instant::now() + Duration::from_secs(3);
        let mut buf = vec![0u8; 2048];
        'outer: while tokio::time::Instant::now() < deadline {
            let bytes =
                encode_message(GCS, &m, Some(&mut station), link::unix_now()).expect("known");
            sock.send_to(&bytes, boat_addr).await.expect("send");
            let until = tokio::time::Instant::now() + Duration::from_millis(300);
            while let Ok(Ok((n, _))) =
                tokio::time::timeout_at(until, sock.recv_from(&mut buf)).await
            {
                for f in FrameParser::new()
                    .parse_all(&buf[..n])
                    .into_iter()
                    .flatten()
                {
                    if let Ok(Message::CommandAck(a)) = f.message()
                        && a.command == MAV_CMD_DO_SET_MODE
                    {
                        result = Some(a.result);
                        break 'outer;
                    }
                }
            }
        }
        let _ = stop_tx.send(());
        let _ = control.await;
        let _ = tx.send(());
        let _ = task.await;
        result
    })
}

fn key_file(dir: &Path) -> PathBuf {
    let key = dir.join("boat.key");
    std::fs::write(&key, format!("{PASSPHRASE}\n")).expect("write");
    std::fs::set_permissions(&key, std::fs::Permissions::from_mode(0o600)).expect("chmod");
    key
}

#[test]
fn twenty_quick_restarts_then_a_correct_station_is_obeyed_at_once() {
    let d = temp_dir("restarts");
    let key = key_file(&d);
    for _ in 0..20 {
        quick_restart(&key);
    }
    let stored = FileTimestampStore::new(key.with_extension("timestamp"))
        .load()
        .expect("load")
        .expect("stored");
    let ahead_s = (stored as f64 - timestamp_from_unix(link::unix_now()) as f64) / 100_000.0;
    let result = station_asks_for_hold(&key);
    println!(
        "after 20 restarts: stored timestamp {ahead_s:+.2} s from the clock; Hold: {result:?}"
    );
    assert!(
        ahead_s <= 0.0,
        "restarts pushed the timestamp {ahead_s} s ahead"
    );
    assert_eq!(result, Some(CommandResult::Accepted));
}

#[test]
fn a_timestamp_stored_from_the_future_is_pulled_back_and_the_station_obeyed() {
    let d = temp_dir("future-stored");
    let key = key_file(&d);
    let ts = key.with_extension("timestamp");
    FileTimestampStore::new(&ts)
        .store(MAX_TIMESTAMP - 1)
        .expect("store");
    let result = station_asks_for_hold(&key);
    let stored = FileTimestampStore::new(&ts)
        .load()
        .expect("load")
        .expect("stored");
    println!("2^48 - 2 stored: now {stored}; Hold: {result:?}");
    assert_eq!(result, Some(CommandResult::Accepted));
    assert!(stored <= timestamp_from_unix(link::unix_now()) + FUTURE_SLACK);
}
