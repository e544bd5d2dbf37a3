//! The driver's fixes against gpsd's decoding of the same receiver recording.
//!
//! A gpsd regression log (`NAME.log`: `#` header lines, then the receiver's raw bytes) is fed
//! byte by byte through a [`GpsReceiver`]; every accepted fix is kept with the UTC time of its
//! epoch. gpsd's decoding (`NAME.log.chk`, JSON lines) gives one reference per epoch: the last
//! `TPV` object of that time with a 2D or 3D fix. Fixes are matched by their time of day.
//! Shared by the test `gpsd_logs.rs` and the example `gpsd_compare`.
#![allow(dead_code)]

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use drivers::hw::gps::{GpsReceiver, GpsReceiverSettings, JumpDetector};

/// One epoch's fix, ours or gpsd's.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EpochFix {
    /// UTC time of day of the epoch, ms.
    pub tod_ms: i64,
    /// Latitude, degrees.
    pub lat: f64,
    /// Longitude, degrees.
    pub lon: f64,
    /// Speed over ground, m/s, when known.
    pub speed: Option<f64>,
    /// Course over ground, degrees, when known.
    pub course: Option<f64>,
}

/// The comparison of one log.
#[derive(Debug, Clone, PartialEq)]
pub struct Comparison {
    /// The log's name (file stem).
    pub name: String,
    /// Epochs with a position in gpsd's decoding.
    pub gpsd: usize,
    /// Epochs with a position in ours.
    pub ours: usize,
    /// Epochs in both.
    pub matched: usize,
    /// Our epochs gpsd has no fix for.
    pub extra: usize,
    /// Median and largest position error over matched epochs, m.
    pub position_m: (f64, f64),
    /// Median and largest speed error where both know the speed, m/s.
    pub speed_ms: (f64, f64),
    /// Largest course error where both know the course, degrees.
    pub course_max_deg: f64,
    /// Matched epochs where gpsd knows no course but we claim one.
    pub course_invented: usize,
    /// Matched epochs where gpsd knows a course and we do not.
    pub course_missing: usize,
}

/// The `*.log` files of a folder that have a `.chk` beside them, sorted.
pub fn logs_in(dir: &Path) -> Vec<PathBuf> {
    let mut v: Vec<PathBuf> = std::fs::read_dir(dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "log"))
        .filter(|p| chk_path(p).exists())
        .collect();
    v.sort();
    v
}

fn chk_path(log: &Path) -> PathBuf {
    let mut s = log.as_os_str().to_owned();
    s.push(".chk");
    PathBuf::from(s)
}

/// The log's bytes after its leading `#` header lines.
pub fn receiver_bytes(raw: &[u8]) -> &[u8] {
    let mut rest = raw;
    while rest.first() == Some(&b'#') {
        match rest.iter().position(|&b| b == b'\n') {
            Some(i) => rest = &rest[i + 1..],
            None => return &[],
        }
    }
    rest
}

fn tod_ms_of_iso(t: &str) -> Option<i64> {
    // 2020-03-18T13:28:25.600Z
    let time = t.split('T').nth(1)?.trim_end_matches('Z');
    let mut it = time.split(':');
    let h: i64 = it.next()?.parse().ok()?;
    let m: i64 = it.next()?.parse().ok()?;
    let s: f64 = it.next()?.parse().ok()?;
    Some(h * 3_600_000 + m * 60_000 + (s * 1000.0).round() as i64)
}

/// gpsd's epochs with a position, by time of day.
pub fn gpsd_epochs(chk: &str) -> BTreeMap<i64, EpochFix> {
    let mut out: BTreeMap<i64, EpochFix> = BTreeMap::new();
    for line in chk.lines() {
        let Ok(v) = serde_json::from_str::<serde_json::Value>(line) else {
            continue;
        };
        if v["class"] != "TPV" || v["mode"].as_i64().unwrap_or(0) < 2 {
            continue;
        }
        let (Some(t), Some(lat), Some(lon)) = (
            v["time"].as_str().and_then(tod_ms_of_iso),
            v["lat"].as_f64(),
            v["lon"].as_f64(),
        ) else {
            continue;
        };
        let prev = out.get(&t).copied();
        out.insert(
            t,
            EpochFix {
                tod_ms: t,
                lat,
                lon,
                speed: v["speed"].as_f64().or(prev.and_then(|p| p.speed)),
                course: v["track"].as_f64().or(prev.and_then(|p| p.course)),
            },
        );
    }
    out
}

/// Our epochs with a position: the receiver fed one byte at a time, the host clock following
/// the receiver's own UTC time (as if each sentence arrived when it was made).
pub fn our_epochs(bytes: &[u8]) -> BTreeMap<i64, EpochFix> {
    let mut rx = GpsReceiver::new(GpsReceiverSettings::default());
    let mut out = BTreeMap::new();
    let mut now = 0.0;
    for &b in bytes {
        if rx.push_bytes(&[b], now) > 0
            && let Some(e) = latest(&rx)
        {
            out.insert(e.tod_ms, e);
        }
        if let Some(t) = rx.utc().1 {
            now = t.seconds_of_day();
        }
    }
    out
}

/// The latest accepted fix with its epoch's time, when it has a position.
fn latest(rx: &GpsReceiver) -> Option<EpochFix> {
    let s = rx.latest_solution()?;
    let (f, t) = (s.fix, s.utc?);
    f.quality.has_position().then(|| EpochFix {
        tod_ms: (t.seconds_of_day() * 1000.0).round() as i64,
        lat: f.lat,
        lon: f.lon,
        speed: Some(f.speed_over_ground),
        course: f.course_over_ground,
    })
}

fn median_max(mut v: Vec<f64>) -> (f64, f64) {
    if v.is_empty() {
        return (0.0, 0.0);
    }
    v.sort_by(f64::total_cmp);
    (v[v.len() / 2], v[v.len() - 1])
}

/// Compares one log with its `.chk`.
pub fn compare(log: &Path) -> Comparison {
    let raw = std::fs::read(log).unwrap_or_else(|e| panic!("{}: {e}", log.display()));
    let chk = std::fs::read_to_string(chk_path(log))
        .unwrap_or_else(|e| panic!("{}.chk: {e}", log.display()));
    let theirs = gpsd_epochs(&chk);
    let ours = our_epochs(receiver_bytes(&raw));
    let (mut pos, mut speed) = (Vec::new(), Vec::new());
    let (mut course_max, mut invented, mut missing, mut matched) = (0.0f64, 0, 0, 0);
    for (t, o) in &ours {
        let Some(g) = theirs.get(t) else { continue };
        matched += 1;
        pos.push(JumpDetector::distance((g.lat, g.lon), (o.lat, o.lon)));
        if let (Some(a), Some(b)) = (o.speed, g.speed) {
            speed.push((a - b).abs());
        }
        match (o.course, g.course) {
            (Some(a), Some(b)) => {
                course_max = course_max.max(sailing::signed_difference(a, b).abs());
            }
            (Some(_), None) => invented += 1,
            (None, Some(_)) => missing += 1,
            (None, None) => {}
        }
    }
    Comparison {
        name: log
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_default(),
        gpsd: theirs.len(),
        ours: ours.len(),
        matched,
        extra: ours.len() - matched,
        position_m: median_max(pos),
        speed_ms: median_max(speed),
        course_max_deg: course_max,
        course_invented: invented,
        course_missing: missing,
    }
}

/// The table's header, Markdown.
pub const HEADER: &str = "| log | gpsd fixes | ours | matched | extra | position median / max, m | speed median / max, m/s | course max, deg | course invented / missing |\n|---|---|---|---|---|---|---|---|---|";

/// One row of the table, Markdown.
pub fn row(c: &Comparison) -> String {
    format!(
        "| {} | {} | {} | {} | {} | {:.3} / {:.3} | {:.3} / {:.3} | {:.2} | {} / {} |",
        c.name,
        c.gpsd,
        c.ours,
        c.matched,
        c.extra,
        c.position_m.0,
        c.position_m.1,
        c.speed_ms.0,
        c.speed_ms.1,
        c.course_max_deg,
        c.course_invented,
        c.course_missing
    )
}
