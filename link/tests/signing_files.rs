//! Key files (formats, permissions) and timestamp persistence.

use std::os::unix::fs::PermissionsExt;
use std::path::PathBuf;
use std::time::Duration;

use link::signing::{
    EPOCH_2015_UNIX_S, FileTimestampStore, KeyError, MemoryTimestampStore, PERSIST_INTERVAL,
    Signing, SigningConfig, SigningKey, TimestampStore, timestamp_from_unix,
};

fn temp_dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("windward-link-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).expect("temp dir");
    d
}

fn write_key(dir: &std::path::Path, content: &[u8], mode: u32) -> PathBuf {
    let p = dir.join("key");
    std::fs::write(&p, content).expect("write");
    std::fs::set_permissions(&p, std::fs::Permissions::from_mode(mode)).expect("chmod");
    p
}

#[test]
fn key_formats() {
    let d = temp_dir("keys");
    let raw = [7u8; 32];
    assert_eq!(
        SigningKey::load(&write_key(&d, &raw, 0o600)).ok(),
        Some(SigningKey::from_bytes(raw))
    );
    let hex = format!("{}\n", "07".repeat(32));
    assert_eq!(
        SigningKey::load(&write_key(&d, hex.as_bytes(), 0o400)).ok(),
        Some(SigningKey::from_bytes(raw))
    );
    let pass = SigningKey::load(&write_key(&d, b"windward sails\n", 0o600)).expect("passphrase");
    assert_eq!(pass, SigningKey::from_passphrase("windward sails"));
    assert!(matches!(
        SigningKey::load(&write_key(&d, b"", 0o600)),
        Err(KeyError::Invalid { .. })
    ));
}

#[test]
fn readable_key_file_is_refused_with_its_name_and_mode() {
    let d = temp_dir("perm");
    let p = write_key(&d, &[1u8; 32], 0o644);
    let e = SigningKey::load(&p).expect_err("group/others may read it");
    let msg = e.to_string();
    assert!(matches!(e, KeyError::Permissions { mode: 0o644, .. }));
    assert!(
        msg.contains("0644") && msg.contains(&p.display().to_string()),
        "{msg}"
    );
    let p = write_key(&d, &[1u8; 32], 0o620);
    assert!(matches!(
        SigningKey::load(&p),
        Err(KeyError::Permissions { .. })
    ));
}

#[test]
fn key_never_shows() {
    let k = SigningKey::from_bytes([0xAB; 32]);
    let shown = format!("{k:?} {k} {:?}", SigningConfig::new(k.clone()));
    assert!(
        !shown.to_lowercase().contains("ab, ") && !shown.contains("171"),
        "{shown}"
    );
    assert!(shown.contains("redacted"));
}

#[test]
fn file_store_round_trips_atomically() {
    let d = temp_dir("ts");
    let mut s = FileTimestampStore::new(d.join("signing.ts"));
    assert_eq!(s.load().expect("load"), None);
    s.store(1234).expect("store");
    s.store(5678).expect("store");
    assert_eq!(s.load().expect("load"), Some(5678));
    assert!(!d.join("signing.ts.tmp").exists());
}

#[test]
fn timestamp_never_goes_back_across_restarts() {
    let store = MemoryTimestampStore::new();
    let key = SigningKey::from_passphrase("k");
    // Wall clock well after the stored value: wall clock wins.
    let unix = Duration::from_secs(EPOCH_2015_UNIX_S + 1_000_000);
    let mut s = Signing::new(
        SigningConfig::new(key.clone()),
        Box::new(store.clone()),
        unix,
    )
    .expect("new");
    let mut last = 0;
    for _ in 0..5 {
        let (_, ts, _) = s.sign(unix, b"frame");
        assert!(ts > last);
        last = ts;
    }
    assert!(s.maybe_persist(Duration::ZERO).expect("persist"));
    assert!(!s.maybe_persist(Duration::from_secs(30)).expect("not yet"));
    assert!(
        !s.maybe_persist(PERSIST_INTERVAL).expect("unchanged"),
        "nothing new to write"
    );
    let (_, ts, _) = s.sign(unix, b"frame");
    last = ts;
    assert!(s.maybe_persist(2 * PERSIST_INTERVAL).expect("changed"));
    s.persist().expect("shutdown");
    assert_eq!(store.get(), Some(last));
    // Restart with the wall clock set back a day (no RTC): resumes past the stored value, and
    // adds nothing to it.
    let earlier = unix - Duration::from_secs(86_400);
    let mut s2 =
        Signing::new(SigningConfig::new(key), Box::new(store.clone()), earlier).expect("new");
    assert_eq!(s2.timestamp(), last);
    let (_, ts, _) = s2.sign(earlier, b"frame");
    assert_eq!(ts, last + 1);
    assert!(ts > timestamp_from_unix(earlier));
}
