//! Signing timestamps against restarts and bad clocks: restarts add nothing, a timestamp from
//! the future is refused and never stored, and one stored earlier is pulled back. The figures
//! the tests print (`cargo test -p link --test signing_clock -- --nocapture`) are the ones the
//! hardening note quotes.

use std::path::PathBuf;
use std::time::Duration;

use link::dialect::Message;
use link::dialect::command::{CommandLong, MAV_CMD_WINDWARD_TACK_NOW};
use link::frame::{Header, encode_v2};
use link::signing::{
    BoatClock, FUTURE_SLACK, FileTimestampStore, MAX_TIMESTAMP, MemoryTimestampStore, Refusal,
    Signing, SigningConfig, SigningKey, TimestampStore, UNITS_PER_SECOND, Verdict,
    timestamp_from_unix,
};
use link::{Frame, FrameParser};

const S: Duration = Duration::from_secs(1);
const DAY: Duration = Duration::from_secs(86_400);
/// 2026-05-01 00:00 UTC: a correct, trusted clock.
const REAL: Duration = Duration::from_secs(1_777_593_600);

fn key() -> SigningKey {
    SigningKey::from_passphrase("windward sails")
}

fn temp_dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("windward-clock-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).expect("temp dir");
    d
}

/// The boat's signing with `store`, its system clock at `unix`.
fn boat(store: Box<dyn TimestampStore>, clock: BoatClock, unix: Duration) -> Signing {
    let config = SigningConfig {
        clock,
        ..SigningConfig::new(key())
    };
    Signing::new(config, store, unix).expect("store")
}

/// A ground station (sysid `sysid`) whose clock says `unix`; it never trusts its own clock, so
/// it signs with whatever it says.
fn station(unix: Duration) -> Signing {
    let config = SigningConfig {
        clock: BoatClock::with_floor(Duration::MAX),
        ..SigningConfig::new(key())
    };
    Signing::new(config, Box::new(MemoryTimestampStore::new()), unix).expect("store")
}

/// A station whose next timestamp is exactly `ts`.
fn station_at_timestamp(ts: u64) -> Signing {
    let store = MemoryTimestampStore::new();
    store.clone().store(ts - 1).expect("memory");
    let config = SigningConfig {
        clock: BoatClock::with_floor(Duration::MAX),
        ..SigningConfig::new(key())
    };
    Signing::new(config, Box::new(store), Duration::ZERO).expect("store")
}

/// A TACK_NOW command signed by `st` (system `sysid`) at its clock `unix`.
fn signed_command(st: &mut Signing, sysid: u8, unix: Duration) -> Frame {
    let m = Message::CommandLong(CommandLong {
        target_system: 1,
        target_component: 1,
        command: MAV_CMD_WINDWARD_TACK_NOW,
        confirmation: 0,
        params: [0.0; 7],
    });
    let header = Header {
        seq: 0,
        sysid,
        compid: 190,
    };
    let mut sign = |part: &[u8]| st.sign(unix, part);
    let bytes = encode_v2(header, m.id(), &m.encode(), Some(&mut sign)).expect("known");
    FrameParser::new()
        .parse_all(&bytes)
        .into_iter()
        .next()
        .and_then(Result::ok)
        .expect("one frame")
}

fn ts_of(f: &Frame) -> u64 {
    f.signature.map(|s| s.timestamp).unwrap_or_default()
}

fn seconds_ahead(ts: u64, unix: Duration) -> f64 {
    (ts as f64 - timestamp_from_unix(unix) as f64) / UNITS_PER_SECOND as f64
}

/// One run of the boat: starts at `unix`, sends telemetry for `frames` frames, polls the
/// persistence, and shuts down cleanly when `clean` (else it crashes).
fn run_once(path: &std::path::Path, unix: Duration, frames: usize, clean: bool) -> Signing {
    let mut b = boat(
        Box::new(FileTimestampStore::new(path)),
        BoatClock::new(),
        unix,
    );
    b.maybe_persist(Duration::ZERO).expect("persist");
    for i in 0..frames {
        b.sign(unix + Duration::from_millis(i as u64), b"telemetry");
    }
    b.maybe_persist(Duration::from_millis(500))
        .expect("persist");
    if clean {
        b.persist().expect("shutdown");
    }
    b
}

#[test]
fn twenty_quick_restarts_then_a_correct_station_is_accepted_at_once() {
    for (case, clean, frames) in [
        ("clean, quiet", true, 0),
        ("clean, telemetry", true, 50),
        ("crash, telemetry", false, 50),
    ] {
        let d = temp_dir(&format!("restarts-{}", case.replace([',', ' '], "")));
        let path = d.join("key.timestamp");
        let mut unix = REAL;
        let mut last_ts = 0;
        for _ in 0..20 {
            let b = run_once(&path, unix, frames, clean);
            assert!(b.timestamp() >= last_ts, "{case}: never goes back");
            last_ts = b.timestamp();
            unix += 2 * S; // a systemd restart loop
        }
        let stored = FileTimestampStore::new(&path)
            .load()
            .expect("load")
            .expect("stored");
        let mut b = boat(
            Box::new(FileTimestampStore::new(&path)),
            BoatClock::new(),
            unix,
        );
        let mut gcs = station(unix);
        let verdict = b.check(&signed_command(&mut gcs, 255, unix), unix);
        println!(
            "20 restarts ({case}): stored timestamp {:+.3} s from the clock; a correct station: {verdict:?}",
            seconds_ahead(stored, unix)
        );
        assert_eq!(verdict, Ok(Verdict::Signed), "{case}");
        assert!(
            stored <= timestamp_from_unix(unix),
            "{case}: restarts alone pushed the stored value ahead of the clock by {} s",
            seconds_ahead(stored, unix)
        );
    }
}

#[test]
fn timestamps_from_the_future_are_refused_and_change_nothing() {
    let cases: [(&str, Signing, Duration); 4] = [
        (
            "2^48 - 2",
            station_at_timestamp(MAX_TIMESTAMP - 1),
            Duration::ZERO,
        ),
        ("one day ahead", station(REAL + DAY), REAL + DAY),
        ("one hour ahead", station(REAL + 3600 * S), REAL + 3600 * S),
        ("61 s ahead", station(REAL + 61 * S), REAL + 61 * S),
    ];
    for (case, mut bad, bad_unix) in cases {
        let store = MemoryTimestampStore::new();
        let mut b = boat(Box::new(store.clone()), BoatClock::new(), REAL);
        let before = b.timestamp();
        let f = signed_command(&mut bad, 250, bad_unix);
        let verdict = b.check(&f, REAL);
        println!(
            "a correctly signed frame {case} (timestamp {}, {:+.0} s): {verdict:?}",
            ts_of(&f),
            seconds_ahead(ts_of(&f), REAL)
        );
        assert_eq!(verdict, Err(Refusal::Future), "{case}");
        assert_eq!(b.refusals().future, 1);
        assert_eq!(b.timestamp(), before, "{case}: our clock did not move");
        b.persist().expect("memory");
        assert_eq!(store.get(), Some(before), "{case}: not stored");
        // Every other station is still obeyed, now and after a restart.
        let mut gcs = station(REAL + S);
        assert_eq!(
            b.check(&signed_command(&mut gcs, 255, REAL + S), REAL + S),
            Ok(Verdict::Signed)
        );
        let mut b2 = boat(Box::new(store.clone()), BoatClock::new(), REAL + 2 * S);
        let mut other = station(REAL + 2 * S);
        assert_eq!(
            b2.check(&signed_command(&mut other, 254, REAL + 2 * S), REAL + 2 * S),
            Ok(Verdict::Signed),
            "{case}: after a restart"
        );
    }
}

#[test]
fn a_little_ahead_is_within_the_slack() {
    let mut b = boat(
        Box::new(MemoryTimestampStore::new()),
        BoatClock::new(),
        REAL,
    );
    let mut ahead = station(REAL + 59 * S);
    assert_eq!(
        b.check(&signed_command(&mut ahead, 250, REAL + 59 * S), REAL),
        Ok(Verdict::Signed)
    );
    // And a correct station is still within the new-stream window of our clock.
    let mut gcs = station(REAL);
    assert_eq!(
        b.check(&signed_command(&mut gcs, 255, REAL), REAL),
        Ok(Verdict::Signed)
    );
}

#[test]
fn a_future_timestamp_stored_earlier_is_pulled_back_at_start() {
    for (case, stored) in [
        ("2^48 - 2", MAX_TIMESTAMP - 1),
        ("one day ahead", timestamp_from_unix(REAL + DAY)),
        ("61 s ahead", timestamp_from_unix(REAL + 61 * S)),
    ] {
        let d = temp_dir(&format!("pullback-{}", stored));
        let path = d.join("key.timestamp");
        FileTimestampStore::new(&path).store(stored).expect("store");
        let mut b = boat(
            Box::new(FileTimestampStore::new(&path)),
            BoatClock::new(),
            REAL,
        );
        let limit = timestamp_from_unix(REAL) + FUTURE_SLACK;
        let p = b.start_pull_back().expect("pulled back");
        println!("{case}: {p}");
        assert_eq!((p.from, p.to), (stored, limit), "{case}");
        assert!(p.to_string().contains("pulled back"), "{p}");
        assert_eq!(b.timestamp(), limit);
        assert_eq!(b.refusals().pulled_back, 1);
        // The pulled-back value is persisted at the first poll: the file heals itself.
        assert!(b.maybe_persist(Duration::ZERO).expect("persist"));
        assert_eq!(
            FileTimestampStore::new(&path).load().expect("load"),
            Some(limit)
        );
        // A station with a correct clock is obeyed at once.
        let mut gcs = station(REAL);
        assert_eq!(
            b.check(&signed_command(&mut gcs, 255, REAL), REAL),
            Ok(Verdict::Signed),
            "{case}"
        );
    }
    // Within the slack there is nothing to pull back.
    let store = MemoryTimestampStore::new();
    store
        .clone()
        .store(timestamp_from_unix(REAL + 30 * S))
        .expect("memory");
    let b = boat(Box::new(store), BoatClock::new(), REAL);
    assert_eq!(b.start_pull_back(), None);
    assert_eq!(b.timestamp(), timestamp_from_unix(REAL + 30 * S));
}

#[test]
fn without_a_trusted_clock_the_stations_time_is_taken_then_pulled_back_by_gps() {
    // A Pi that says 1970 + 30 s, no GPS fix yet.
    let pi = 30 * S;
    let clock = BoatClock::new();
    let store = MemoryTimestampStore::new();
    let mut b = boat(Box::new(store.clone()), clock.clone(), pi);
    // The only time there is: the station's, taken as the spec says, and persisted at once.
    let mut gcs = station(REAL);
    let f = signed_command(&mut gcs, 255, REAL);
    assert_eq!(b.check(&f, pi), Ok(Verdict::Signed));
    assert_eq!(b.timestamp(), ts_of(&f));
    assert!(b.maybe_persist(Duration::from_millis(10)).expect("persist"));
    assert!(b.maybe_persist(Duration::from_millis(20)).is_ok_and(|w| !w));
    // A station a day ahead cannot be judged without a clock: accepted; the first one's next
    // frame is then stale.
    let mut bad = station(REAL + DAY);
    assert_eq!(
        b.check(&signed_command(&mut bad, 250, REAL + DAY), pi),
        Ok(Verdict::Signed)
    );
    // GPS gets a fix: the boat's time is known, the day-ahead value is pulled back, the good
    // station is obeyed again and the bad one refused.
    clock.set_reference(REAL + 5 * S, pi + 5 * S);
    let now = pi + 6 * S;
    let mut fresh = station(REAL + 6 * S);
    assert_eq!(
        b.check(&signed_command(&mut fresh, 253, REAL + 6 * S), now),
        Ok(Verdict::Signed)
    );
    assert_eq!(b.refusals().pulled_back, 1);
    assert!(b.timestamp() <= timestamp_from_unix(REAL + 6 * S) + FUTURE_SLACK);
    assert_eq!(
        b.check(&signed_command(&mut bad, 250, REAL + DAY + S), now),
        Err(Refusal::Future)
    );
    assert!(b.maybe_persist(Duration::from_millis(30)).expect("persist"));
    assert!(store.get() <= Some(timestamp_from_unix(REAL + 6 * S) + FUTURE_SLACK));
}

#[test]
fn gps_time_corrects_a_system_clock_that_is_wrong_but_plausible() {
    // The system clock is two hours behind (a fake-hwclock restore), GPS is right.
    let system = REAL - 7200 * S;
    let clock = BoatClock::new();
    let mut b = boat(Box::new(MemoryTimestampStore::new()), clock.clone(), system);
    let mut gcs = station(REAL);
    let first = signed_command(&mut gcs, 255, REAL);
    assert_eq!(b.check(&first, system), Err(Refusal::Future));
    clock.set_reference(REAL, system);
    assert_eq!(b.check(&first, system), Ok(Verdict::Signed));
    // What we sign follows GPS time too.
    let (_, ts, _) = b.sign(system + S, b"frame");
    assert!(ts >= timestamp_from_unix(REAL + S));
    let mut bad = station(REAL + DAY);
    assert_eq!(
        b.check(&signed_command(&mut bad, 250, REAL + DAY), system + S),
        Err(Refusal::Future)
    );
}

#[test]
fn the_timestamp_is_written_only_when_it_changed() {
    let store = MemoryTimestampStore::new();
    let mut b = boat(Box::new(store.clone()), BoatClock::new(), REAL);
    assert!(b.maybe_persist(Duration::ZERO).expect("first"));
    assert!(!b.maybe_persist(Duration::from_secs(30)).expect("not due"));
    assert!(
        !b.maybe_persist(Duration::from_secs(120))
            .expect("unchanged"),
        "nothing signed or seen: nothing to write"
    );
    b.sign(REAL + 100 * S, b"frame");
    assert!(b.maybe_persist(Duration::from_secs(130)).expect("changed"));
    assert_eq!(store.get(), Some(b.timestamp()));
}

/// A store whose disk is gone.
struct Broken;

impl TimestampStore for Broken {
    fn load(&mut self) -> std::io::Result<Option<u64>> {
        Ok(None)
    }
    fn store(&mut self, _: u64) -> std::io::Result<()> {
        Err(std::io::Error::other("read-only file system"))
    }
}

#[test]
fn a_failing_store_is_tried_once_an_interval_not_at_every_frame() {
    let pi = 30 * S; // no trusted clock: every station frame moves our timestamp a lot
    let mut b = boat(Box::new(Broken), BoatClock::new(), pi);
    let mut gcs = station(REAL);
    let mut attempts = 0;
    for i in 0..100u64 {
        let unix = REAL + Duration::from_secs(i * 70);
        let f = signed_command(&mut gcs, 255, unix);
        assert_eq!(b.check(&f, pi), Ok(Verdict::Signed));
        // Polled every 10 ms: 1 s of polls per frame.
        for p in 0..100u64 {
            let mono = Duration::from_millis(i * 1000 + p * 10);
            if b.maybe_persist(mono).is_err() {
                attempts += 1;
            }
        }
    }
    assert_eq!(
        attempts, 2,
        "100 s of polls: the first write and one a minute later"
    );
}
