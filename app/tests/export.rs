//! `windward export`: the tack CSV (header and rows exact) and the GPX track (parsed back) of a
//! synthetic log built with the link's encoders, in the library and through the binary.

mod common;

use std::path::Path;
use std::process::Command;

use link::Message;
use link::dialect::generated::{GLOBAL_POSITION_INT_DATA, MavMessage};
use link::dialect::{TackEvent, TackEventKind};
use link::tlog::TlogReader;
use quick_xml::events::Event;
use sailing::Tack;

use app::export::{CSV_HEADER, Flight, GPX_NS, write_gpx, write_tacks_csv};

fn position(lat: i32, lon: i32) -> Message {
    MavMessage::GLOBAL_POSITION_INT(GLOBAL_POSITION_INT_DATA {
        time_boot_ms: 0,
        lat,
        lon,
        alt: 0,
        relative_alt: 0,
        vx: 0,
        vy: 0,
        vz: 0,
        hdg: u16::MAX,
    })
    .into()
}

fn sailing(dir: f32, speed: f32) -> Message {
    let mut s = common::telemetry(link::RoverMode::Auto, 0, 0.0)
        .sailing
        .expect("sailing state");
    s.true_wind_direction = dir;
    s.true_wind_speed = speed;
    Message::SailingState(s)
}

fn tack(t_ms: u32, name: &str, kind: TackEventKind, duration: f32, attempt: u8) -> Message {
    Message::TackEvent(TackEvent {
        time_boot_ms: t_ms,
        duration,
        kind,
        procedure_index: 1,
        procedure_name: name.into(),
        tack: if attempt == 9 { None } else { Some(Tack::Port) },
        attempt,
        origin: link::dialect::TackOrigin::Navigation,
    })
}

/// A log: wind, a tack before any fix, positions (0,0 and out of range among them), a wind
/// shift, a failed attempt of a procedure whose name needs quoting, a success, an attempt
/// given up in irons.
fn records() -> Vec<(u64, Message)> {
    vec![
        (0, sailing(2.0, 3.1)),
        (100_000, position(0, 0)),
        (
            1_000_000,
            tack(61_000, "BasicTack", TackEventKind::Started, 0.0, 1),
        ),
        (2_000_000, position(509_350_000, -13_960_000)),
        (2_500_000, position(910_000_000, 0)),
        (2_600_000, position(500_000_000, 1_810_000_000)),
        (3_000_000, sailing(350.5, 4.25)),
        (
            31_000_000,
            tack(91_000, "Tack, \"wide\"", TackEventKind::Failed, 30.0, 1),
        ),
        (32_000_000, position(509_351_234, -13_961_000)),
        (
            43_500_000,
            tack(103_500, "BasicTack", TackEventKind::Succeeded, 12.5, 2),
        ),
        (
            43_500_000,
            tack(103_500, "BasicTack", TackEventKind::Completed, 42.5, 9),
        ),
        (
            44_000_000,
            tack(104_000, "BasicTack", TackEventKind::InIrons, 5.2, 1),
        ),
    ]
}

const CSV: &str = "time_utc,boat_time_s,kind,procedure,duration_s,tack,attempt,\
true_wind_direction_deg,true_wind_speed_mps,lat_deg,lon_deg\r\n\
2025-12-06T05:46:41.000Z,61.000,started,BasicTack,0.000,port,1,2.0,3.10,,\r\n\
2025-12-06T05:47:11.000Z,91.000,failed,\"Tack, \"\"wide\"\"\",30.000,port,1,350.5,4.25,50.9350000,-1.3960000\r\n\
2025-12-06T05:47:23.500Z,103.500,succeeded,BasicTack,12.500,port,2,350.5,4.25,50.9351234,-1.3961000\r\n\
2025-12-06T05:47:23.500Z,103.500,completed,BasicTack,42.500,,9,350.5,4.25,50.9351234,-1.3961000\r\n\
2025-12-06T05:47:24.000Z,104.000,in_irons,BasicTack,5.200,port,1,350.5,4.25,50.9351234,-1.3961000\r\n";

fn flight(bytes: Vec<u8>) -> Flight {
    Flight::from_records(TlogReader::from_bytes(bytes))
}

#[test]
fn the_csv_has_one_exact_row_per_tack_event() {
    let f = flight(common::tlog_bytes(&records()));
    let mut out = Vec::new();
    write_tacks_csv(&mut out, &f.tacks).expect("write");
    let csv = String::from_utf8(out).expect("utf-8");
    assert!(csv.starts_with(&format!("{CSV_HEADER}\r\n")));
    assert_eq!(csv, CSV);
}

/// A trkpt as read back: lat, lon, time.
type Point = (f64, f64, String);

/// Parses a GPX document: well-formed XML, a GPX 1.1 root, one trk with one trkseg; returns
/// its points.
fn parse_gpx(xml: &str) -> Vec<Point> {
    let mut reader = quick_xml::Reader::from_str(xml);
    let mut stack: Vec<String> = Vec::new();
    let mut points: Vec<Point> = Vec::new();
    let (mut trk, mut trkseg) = (0, 0);
    let mut saw_root = false;
    loop {
        match reader.read_event().expect("well-formed XML") {
            Event::Start(e) => {
                let name = String::from_utf8(e.name().as_ref().to_vec()).expect("name");
                let attr = |k: &str| {
                    e.attributes()
                        .map(|a| a.expect("attribute"))
                        .find(|a| a.key.as_ref() == k.as_bytes())
                        .map(|a| String::from_utf8(a.value.to_vec()).expect("value"))
                };
                match name.as_str() {
                    "gpx" => {
                        assert!(stack.is_empty());
                        assert_eq!(attr("version").as_deref(), Some("1.1"));
                        assert_eq!(attr("xmlns").as_deref(), Some(GPX_NS));
                        saw_root = true;
                    }
                    "trk" => trk += 1,
                    "trkseg" => trkseg += 1,
                    "trkpt" => {
                        assert_eq!(stack.last().map(String::as_str), Some("trkseg"));
                        let lat: f64 = attr("lat").expect("lat").parse().expect("lat number");
                        let lon: f64 = attr("lon").expect("lon").parse().expect("lon number");
                        points.push((lat, lon, String::new()));
                    }
                    _ => {}
                }
                stack.push(name);
            }
            Event::End(_) => {
                stack.pop();
            }
            Event::Text(t)
                if stack.last().map(String::as_str) == Some("time")
                    && stack.iter().rev().nth(1).map(String::as_str) == Some("trkpt") =>
            {
                let p = points.last_mut().expect("a trkpt");
                p.2 = t.decode().expect("text").into_owned();
            }
            Event::Eof => break,
            _ => {}
        }
    }
    assert!(saw_root && stack.is_empty());
    assert_eq!((trk, trkseg), (1, 1));
    points
}

/// Seconds since the Unix epoch of `YYYY-MM-DDTHH:MM:SS(.fff)Z`, or None.
fn parse_time(s: &str) -> Option<f64> {
    let s = s.strip_suffix('Z')?;
    let (date, time) = s.split_once('T')?;
    let d: Vec<i64> = date
        .split('-')
        .map(|x| x.parse().ok())
        .collect::<Option<_>>()?;
    let t: Vec<f64> = time
        .split(':')
        .map(|x| x.parse().ok())
        .collect::<Option<_>>()?;
    let [y, m, day] = <[i64; 3]>::try_from(d).ok()?;
    let [hh, mm, ss] = <[f64; 3]>::try_from(t).ok()?;
    if !(1..=12).contains(&m) || !(1..=31).contains(&day) || hh >= 24.0 || mm >= 60.0 || ss >= 61.0
    {
        return None;
    }
    let days = sailing::calendar::days_from_civil(y, m, day);
    Some(days as f64 * 86_400.0 + hh * 3600.0 + mm * 60.0 + ss)
}

fn check_points(points: &[Point]) {
    for (lat, lon, time) in points {
        assert!((-90.0..=90.0).contains(lat), "lat {lat}");
        assert!((-180.0..=180.0).contains(lon), "lon {lon}");
        assert!(parse_time(time).is_some(), "time {time:?}");
    }
}

#[test]
fn the_gpx_holds_the_valid_positions_with_times() {
    let f = flight(common::tlog_bytes(&records()));
    let mut out = Vec::new();
    write_gpx(&mut out, "sail <1> & co", &f.track).expect("write");
    let xml = String::from_utf8(out).expect("utf-8");
    let points = parse_gpx(&xml);
    check_points(&points);
    assert_eq!(
        points,
        [
            (50.935, -1.396, "2025-12-06T05:46:42.000Z".to_owned()),
            (50.9351234, -1.3961, "2025-12-06T05:47:12.000Z".to_owned()),
        ]
    );
    let t0 = common::T0 as f64 / 1e6;
    assert_eq!(parse_time(&points[0].2), Some(t0 + 2.0));

    // The encoder's two minutes of sailing: every fix but the first second's 0,0.
    let f = flight(common::sail_log());
    let mut out = Vec::new();
    write_gpx(&mut out, "sail", &f.track).expect("write");
    let points = parse_gpx(&String::from_utf8(out).expect("utf-8"));
    check_points(&points);
    assert!(points.len() > 200, "{}", points.len());
    assert!(points.iter().all(|p| p.0 > 50.0));
    let times: Vec<f64> = points.iter().filter_map(|p| parse_time(&p.2)).collect();
    assert!(times.windows(2).all(|w| w[0] < w[1]));
    assert!(times[0] >= t0 + 1.0);

    // No position at all: still a valid document.
    let empty = parse_gpx(&{
        let mut out = Vec::new();
        write_gpx(&mut out, "none", &[]).expect("write");
        String::from_utf8(out).expect("utf-8")
    });
    assert!(empty.is_empty());
}

fn windward() -> Command {
    Command::new(env!("CARGO_BIN_EXE_windward"))
}

fn read(p: &Path) -> String {
    std::fs::read_to_string(p).expect("exported file")
}

#[test]
fn windward_export_writes_both_files() {
    let d = common::tmp_dir("export-cli");
    let log = d.join("sail.tlog");
    let mut bytes = common::tlog_bytes(&records());
    std::fs::write(&log, &bytes).expect("log");
    let (csv, gpx) = (d.join("tacks.csv"), d.join("track.gpx"));
    let out = windward()
        .arg("export")
        .arg(&log)
        .arg("--tacks")
        .arg(&csv)
        .arg("--track")
        .arg(&gpx)
        .output()
        .expect("run windward");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(stdout.contains("5 tack events"), "{stdout}");
    assert!(stdout.contains("2 track points"), "{stdout}");
    assert_eq!(read(&csv), CSV);
    let points = parse_gpx(&read(&gpx));
    check_points(&points);
    assert_eq!(points.len(), 2);

    // Only the track, from a log torn in its last frame: the skipped bytes are reported.
    bytes.truncate(bytes.len() - 5);
    std::fs::write(&log, &bytes).expect("log");
    let gpx2 = d.join("only.gpx");
    let out = windward()
        .arg("export")
        .arg(&log)
        .arg("--track")
        .arg(&gpx2)
        .output()
        .expect("run windward");
    assert!(out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("bytes skipped"));
    assert_eq!(parse_gpx(&read(&gpx2)).len(), 2);

    // Nothing asked for, or no log: an error.
    let out = windward().arg("export").arg(&log).output().expect("run");
    assert!(!out.status.success());
    let out = windward()
        .arg("export")
        .arg(d.join("missing.tlog"))
        .arg("--tacks")
        .arg(d.join("x.csv"))
        .output()
        .expect("run");
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("missing.tlog"));
    let _ = std::fs::remove_dir_all(&d);
}

/// Runs `windward export ARGS`, killed after 20 s: (exited in time, success, stdout, stderr).
fn export_with(args: &[&std::ffi::OsStr]) -> (bool, bool, String, String) {
    use std::io::Read;
    let mut child = windward()
        .arg("export")
        .args(args)
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .expect("run windward");
    let end = std::time::Instant::now() + std::time::Duration::from_secs(20);
    let status = loop {
        if let Some(s) = child.try_wait().expect("wait") {
            break Some(s);
        }
        if std::time::Instant::now() > end {
            let _ = child.kill();
            let _ = child.wait();
            break None;
        }
        std::thread::sleep(std::time::Duration::from_millis(20));
    };
    let (mut out, mut err) = (String::new(), String::new());
    if let Some(mut o) = child.stdout.take() {
        let _ = o.read_to_string(&mut out);
    }
    if let Some(mut e) = child.stderr.take() {
        let _ = e.read_to_string(&mut err);
    }
    (
        status.is_some(),
        status.is_some_and(|s| s.success()),
        out,
        err,
    )
}

fn os<P: AsRef<std::ffi::OsStr> + ?Sized>(p: &P) -> &std::ffi::OsStr {
    p.as_ref()
}

#[test]
fn export_never_overwrites_its_log_nor_writes_one_file_twice() {
    let d = common::tmp_dir("export-clobber");
    let log = d.join("sail.tlog");
    let bytes = common::tlog_bytes(&records());
    std::fs::write(&log, &bytes).expect("log");
    let spelled_otherwise = d.join(".").join("sail.tlog");
    let linked = d.join("link.csv");
    std::os::unix::fs::symlink(&log, &linked).expect("symlink");
    let hard = d.join("hard.gpx");
    std::fs::hard_link(&log, &hard).expect("hard link");
    for (flag, out) in [
        ("--tacks", &log),
        ("--track", &log),
        ("--tacks", &spelled_otherwise),
        ("--tacks", &linked),
        ("--track", &hard),
    ] {
        let (done, ok, _, err) = export_with(&[os(&log), os(flag), os(out)]);
        assert!(done && !ok, "{flag} {}: refused", out.display());
        assert!(err.contains(flag) && err.contains("refusing"), "{err}");
        assert_eq!(
            std::fs::read(&log).expect("log"),
            bytes,
            "the log is intact"
        );
    }
    // The same output twice, spelled the same or not.
    let x = d.join("x.out");
    for other in [x.clone(), d.join(".").join("x.out")] {
        let (done, ok, _, err) =
            export_with(&[os(&log), os("--tacks"), os(&x), os("--track"), os(&other)]);
        assert!(done && !ok);
        assert!(err.contains("the same file"), "{err}");
        assert!(!x.exists(), "nothing written");
    }
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn export_refuses_what_is_not_a_regular_file_at_once() {
    let d = common::tmp_dir("export-nonregular");
    let csv = d.join("t.csv");
    for input in [Path::new("/dev/zero"), Path::new("/dev/urandom"), &d] {
        let (done, ok, _, err) = export_with(&[os(input), os("--tacks"), os(&csv)]);
        assert!(
            done,
            "{}: export must not read it for ever",
            input.display()
        );
        assert!(!ok && err.contains("not a regular file"), "{err}");
        assert!(!csv.exists());
    }
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn a_log_with_no_frame_is_an_error_not_an_empty_export() {
    let d = common::tmp_dir("export-empty");
    let csv = d.join("t.csv");
    for (name, content) in [
        ("empty.tlog", Vec::new()),
        ("zeros.tlog", vec![0u8; 100_000]),
        ("text.tlog", b"not a flight log\n".repeat(100)),
    ] {
        let log = d.join(name);
        std::fs::write(&log, &content).expect("log");
        let (done, ok, _, err) = export_with(&[os(&log), os("--tacks"), os(&csv)]);
        assert!(done && !ok, "{name}");
        assert!(
            err.contains("no MAVLink frame") && err.contains(name),
            "{err}"
        );
        assert!(!csv.exists());
    }
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn a_log_from_a_clock_never_set_still_exports_and_says_so() {
    let d = common::tmp_dir("export-1970");
    // The same log, stamped from 12 s after the epoch (a Pi without a clock), or from just
    // before 2000.
    for t0 in [12_000_000u64, 946_684_000_000_000] {
        let mut bytes = Vec::new();
        for (i, (dt, m)) in records().iter().enumerate() {
            bytes.extend_from_slice(&(t0 + dt).to_be_bytes());
            bytes.extend_from_slice(&common::frame(i as u8, m));
        }
        let log = d.join("pi.tlog");
        std::fs::write(&log, &bytes).expect("log");
        let (csv, gpx) = (d.join("t.csv"), d.join("t.gpx"));
        let (done, ok, out, err) =
            export_with(&[os(&log), os("--tacks"), os(&csv), os("--track"), os(&gpx)]);
        assert!(done && ok, "{err}");
        assert!(
            out.contains("5 tack events") && out.contains("2 track points"),
            "{out}"
        );
        assert!(err.contains("clock was not set"), "{err}");
        let rows = read(&csv);
        assert_eq!(rows.lines().count(), 6, "{rows}");
        // The boat's own times are whole.
        assert!(
            rows.contains(",103.500,succeeded,BasicTack,12.500,"),
            "{rows}"
        );
        assert_eq!(parse_gpx(&read(&gpx)).len(), 2);
    }
    let _ = std::fs::remove_dir_all(&d);
}
