//! `windward export --plot`: the tack report's SVG, parsed back, holds one mark per attempt of
//! each procedure (success dots, failure crosses), a bar per procedure with its counts, and
//! the track with each attempt's part coloured by outcome; counted against the scripted log.

mod common;

use std::collections::BTreeMap;
use std::path::Path;
use std::process::Command;

use quick_xml::events::{BytesStart, Event};

use link::Message;
use link::dialect::{SailingState, TackEvent, TackEventKind};
use sailing::Tack;

/// An element as read back: its name, its group (`times`, `rates`, `track`) and attributes.
#[derive(Debug, Clone)]
struct Element {
    name: String,
    group: Option<String>,
    attrs: BTreeMap<String, String>,
}

fn element(e: &BytesStart, group: Option<String>) -> Element {
    let name = String::from_utf8(e.name().as_ref().to_vec()).expect("name");
    let attrs = e
        .attributes()
        .map(|a| a.expect("attribute"))
        .map(|a| {
            (
                String::from_utf8(a.key.as_ref().to_vec()).expect("key"),
                String::from_utf8(a.value.to_vec()).expect("value"),
            )
        })
        .collect();
    Element { name, group, attrs }
}

/// Parses the SVG: well-formed, an `svg` root; every element with the `g` it is in.
fn parse_svg(xml: &str) -> Vec<Element> {
    let mut reader = quick_xml::Reader::from_str(xml);
    let mut stack: Vec<Element> = Vec::new();
    let mut out = Vec::new();
    loop {
        let group = stack
            .iter()
            .rev()
            .find(|e| e.name == "g")
            .and_then(|g| g.attrs.get("id").cloned());
        match reader.read_event().expect("well-formed XML") {
            Event::Start(e) => {
                let el = element(&e, group);
                if stack.is_empty() {
                    assert_eq!(el.name, "svg");
                    assert_eq!(el.attrs["xmlns"], "http://www.w3.org/2000/svg");
                }
                out.push(el.clone());
                stack.push(el);
            }
            Event::Empty(e) => out.push(element(&e, group)),
            Event::End(_) => {
                stack.pop();
            }
            Event::Eof => break,
            _ => {}
        }
    }
    assert!(stack.is_empty());
    out
}

/// (procedure, kind, duration, true wind speed) of the scripted attempts.
const ATTEMPTS: [(&str, TackEventKind, f32, f32); 9] = [
    ("BasicTack", TackEventKind::Succeeded, 14.0, 2.0),
    ("BasicTack", TackEventKind::Failed, 30.0, 1.6),
    ("TackSheetOut", TackEventKind::Succeeded, 11.0, 2.4),
    ("TackSheetOut", TackEventKind::Succeeded, 12.5, 3.1),
    ("BasicTack", TackEventKind::InIrons, 9.0, 1.2),
    ("BasicJibe", TackEventKind::Succeeded, 21.0, 4.0),
    ("TackSheetOut", TackEventKind::Abandoned, 4.0, 3.0),
    ("TackSheetOut", TackEventKind::Failed, 30.0, 1.1),
    ("BasicTack", TackEventKind::Succeeded, 15.5, 2.8),
];

/// Two minutes of the scripted sail with the attempts above, every 8 s from 40 s, each
/// after a WINDWARD_SAILING_STATE carrying its wind and before it its `started`.
fn log() -> Vec<u8> {
    let mut records = common::sail_records();
    for (i, (name, kind, duration, tws)) in ATTEMPTS.iter().enumerate() {
        let at = 40_000_000 + i as u64 * 8_000_000;
        let ev = |kind, duration| {
            Message::TackEvent(TackEvent {
                time_boot_ms: 40_000 + (at / 1000) as u32,
                duration,
                kind,
                procedure_index: 0,
                procedure_name: (*name).into(),
                tack: Some(Tack::Port),
                attempt: 1,
                origin: link::dialect::TackOrigin::Navigation,
            })
        };
        let start = at - (*duration as u64) * 1_000_000;
        records.push((start, ev(TackEventKind::Started, 0.0)));
        let state = SailingState {
            true_wind_speed: *tws,
            true_wind_direction: 10.0,
            ..SailingState::default()
        };
        records.push((at, Message::SailingState(state)));
        records.push((at, ev(*kind, *duration)));
    }
    records.sort_by_key(|r| r.0);
    common::tlog_bytes(&records)
}

/// Runs `windward export LOG ARGS...`: (success, stdout, stderr).
fn export(log: &Path, args: &[&Path]) -> (bool, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_windward"))
        .arg("export")
        .arg(log)
        .args(args)
        .output()
        .expect("run windward");
    let text = |b: &[u8]| String::from_utf8_lossy(b).into_owned();
    (out.status.success(), text(&out.stdout), text(&out.stderr))
}

#[test]
fn the_report_shows_every_attempt_of_every_procedure() {
    let dir = common::tmp_dir("plot");
    let tlog = dir.join("day.tlog");
    std::fs::write(&tlog, log()).expect("write log");
    let svg = dir.join("report.svg");
    let gpx = dir.join("track.gpx");
    let (ok, stdout, stderr) = export(&tlog, &["--plot".as_ref(), &svg, "--track".as_ref(), &gpx]);
    assert!(ok, "{stderr}");
    assert!(
        stdout.contains("3 procedures, 10 tack attempts"),
        "{stdout}"
    );
    let els = parse_svg(&std::fs::read_to_string(&svg).expect("svg"));
    let in_group = |g: &'static str| els.iter().filter(move |e| e.group.as_deref() == Some(g));

    // Expected, from the script (the sail's own events and the attempts above): attempts
    // that ended, by procedure.
    let sail: Vec<(String, TackEventKind)> = common::tack_events()
        .into_iter()
        .filter_map(|m| match m {
            Message::TackEvent(e) => Some((e.procedure_name, e.kind)),
            _ => None,
        })
        .collect();
    let scripted = ATTEMPTS.iter().map(|(n, k, ..)| (*n, *k));
    let mut expect: BTreeMap<&str, (usize, usize)> = BTreeMap::new();
    for (name, kind) in sail.iter().map(|(n, k)| (n.as_str(), *k)).chain(scripted) {
        if name.is_empty() {
            continue; // `completed` names no procedure and ends no attempt.
        }
        let e = expect.entry(name).or_default();
        match kind {
            TackEventKind::Succeeded => {
                e.0 += 1;
                e.1 += 1;
            }
            TackEventKind::Failed | TackEventKind::InIrons => e.1 += 1,
            _ => {}
        }
    }

    // Times: a dot per success, a cross per failure, per procedure.
    for (name, (ok, n)) in &expect {
        let of = |class: &str| {
            in_group("times")
                .filter(|e| e.attrs.get("class").map(String::as_str) == Some(class))
                .filter(|e| e.attrs.get("data-procedure").map(String::as_str) == Some(name))
                .count()
        };
        assert_eq!(of("success"), *ok, "{name} successes");
        assert_eq!(of("failure"), n - ok, "{name} failures");
    }
    assert!(
        in_group("times")
            .filter(|e| e.name == "circle")
            .all(|e| e.attrs["class"] == "success")
    );

    // Rates: one bar per procedure with its counts, taller for a better rate.
    let bars: Vec<&Element> = in_group("rates").filter(|e| e.name == "rect").collect();
    assert_eq!(bars.len(), expect.len());
    for b in &bars {
        let name = b.attrs["data-procedure"].as_str();
        let (ok, n) = expect[name];
        assert_eq!(b.attrs["data-successes"], ok.to_string(), "{name}");
        assert_eq!(b.attrs["data-attempts"], n.to_string(), "{name}");
        let h: f64 = b.attrs["height"].parse().expect("height");
        assert!((h > 0.0) == (ok > 0), "{name}: height {h}");
    }

    // Track: the whole track (as many points as the GPX), then each attempt coloured.
    let track: Vec<&Element> = in_group("track").filter(|e| e.name == "polyline").collect();
    let whole: Vec<&&Element> = track
        .iter()
        .filter(|e| e.attrs["class"] == "track")
        .collect();
    assert_eq!(whole.len(), 1);
    let gpx_points = std::fs::read_to_string(&gpx)
        .expect("gpx")
        .matches("<trkpt")
        .count();
    assert_eq!(whole[0].attrs["points"].split(' ').count(), gpx_points);
    let tacks = |class: &str| track.iter().filter(|e| e.attrs["class"] == class).count();
    let total: usize = expect.values().map(|v| v.1).sum();
    let ok: usize = expect.values().map(|v| v.0).sum();
    assert_eq!(tacks("tack success"), ok);
    assert_eq!(tacks("tack failure"), total - ok);
    for t in track
        .iter()
        .filter(|e| e.attrs["class"].starts_with("tack"))
    {
        assert!(
            t.attrs["points"].split(' ').count() > 1,
            "an attempt's part of the track"
        );
    }
}

#[test]
fn a_report_without_positions_or_tacks_is_still_a_picture() {
    let dir = common::tmp_dir("plot-empty");
    let tlog = dir.join("empty.tlog");
    let hb = link::Message::SailingState(SailingState::default());
    std::fs::write(&tlog, common::tlog_bytes(&[(0, hb)])).expect("write");
    let svg = dir.join("r.svg");
    let (ok, _, stderr) = export(&tlog, &["--plot".as_ref(), &svg]);
    assert!(ok, "{stderr}");
    let els = parse_svg(&std::fs::read_to_string(&svg).expect("svg"));
    assert!(
        els.iter()
            .any(|e| e.attrs.get("id").map(String::as_str) == Some("track"))
    );
    assert_eq!(
        els.iter()
            .filter(|e| e.group.as_deref() == Some("times"))
            .count(),
        0
    );
}

#[test]
fn the_plot_may_not_overwrite_the_log_or_another_output() {
    let dir = common::tmp_dir("plot-clash");
    let tlog = dir.join("a.tlog");
    std::fs::write(&tlog, log()).expect("write");
    let (ok, _, stderr) = export(&tlog, &["--plot".as_ref(), &tlog]);
    assert!(!ok && stderr.contains("--plot"), "{stderr}");
    let same = dir.join("same");
    let (ok, _, stderr) = export(
        &tlog,
        &["--track".as_ref(), &same, "--plot".as_ref(), &same],
    );
    assert!(!ok, "one file for two outputs");
    assert!(
        stderr.contains("--track") && stderr.contains("--plot"),
        "{stderr}"
    );
}
