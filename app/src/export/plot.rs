//! `windward export FILE.tlog --plot FILE.svg`: the pictures for a report, as one SVG 1.1 file
//! written by hand (no plotting library): per procedure, its tack times against the true wind
//! speed and its success rate, and the track with each attempt coloured by its outcome.
//!
//! The file's structure is an interface (documented in `app/README.md`, "Tack report"): three
//! groups, `<g id="times">` (one `circle` per successful attempt and one `path` cross per
//! failed one, each with `class="success"` or `class="failure"` and `data-procedure`),
//! `<g id="rates">` (one `rect class="rate"` per procedure with `data-procedure`,
//! `data-attempts`, `data-successes`) and `<g id="track">` (the track as one
//! `polyline class="track"`, each attempt as a `polyline` of `class="tack success"` or
//! `class="tack failure"` with `data-procedure`). Attempts are counted as
//! [`crate::tackstats`] counts them; an attempt whose wind is unknown is left out of the
//! times but counted in the rates.

use std::fmt::Write as _;
use std::io::{self, Write};

use sailing::geo::{LatLon, LocalFrame};

use super::{Flight, TackRow, xml_escape};
use crate::nice::round_up;
use crate::tackstats::{Outcome, ProcedureStats, by_procedure};
use crate::theme;

/// The picture's width, px.
pub const WIDTH: f64 = 960.0;
/// The picture's height, px.
pub const HEIGHT: f64 = 900.0;
/// Margin around and between panels, px.
const M: f64 = 56.0;

/// What the picture shows.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct PlotSummary {
    /// Procedures.
    pub procedures: usize,
    /// Attempts (ended: succeeded, failed, in irons).
    pub attempts: usize,
    /// Track points.
    pub points: usize,
}

/// A panel's rectangle, px.
#[derive(Debug, Clone, Copy)]
struct Panel {
    x: f64,
    y: f64,
    w: f64,
    h: f64,
}

impl Panel {
    fn title(&self, svg: &mut String, text: &str) {
        let _ = writeln!(
            svg,
            r#"<text x="{:.1}" y="{:.1}" font-size="15" font-weight="bold">{}</text>"#,
            self.x,
            self.y - 12.0,
            xml_escape(text)
        );
    }

    fn frame(&self, svg: &mut String) {
        let _ = writeln!(
            svg,
            r#"<rect x="{:.1}" y="{:.1}" width="{:.1}" height="{:.1}" fill="none" stroke="{}"/>"#,
            self.x,
            self.y,
            self.w,
            self.h,
            theme::SVG_INK
        );
    }
}

/// An attempt's end and the procedure it belongs to.
fn attempts(flight: &Flight) -> impl Iterator<Item = (&TackRow, Outcome)> {
    flight
        .tacks
        .iter()
        .filter_map(|r| Outcome::of(r.event.kind).map(|o| (r, o)))
}

/// The tack statistics of a flight.
pub fn statistics(flight: &Flight) -> Vec<ProcedureStats> {
    by_procedure(flight.tacks.iter().map(|r| {
        (
            r.event.procedure_name.as_str(),
            r.event.kind,
            f64::from(r.event.duration),
            r.wind.map(|(_, s)| f64::from(s)).filter(|s| s.is_finite()),
        )
    }))
}

fn outcome_class(o: Outcome) -> &'static str {
    match o {
        Outcome::Success => "success",
        Outcome::Failure => "failure",
    }
}

/// Ticks from 0 to `max` (a round number): 5 steps.
fn ticks(max: f64) -> impl Iterator<Item = f64> {
    (0..=5).map(move |i| max * f64::from(i) / 5.0)
}

fn tick_label(v: f64) -> String {
    if v.fract().abs() < 1e-9 {
        format!("{v:.0}")
    } else {
        format!("{v:.1}")
    }
}

/// The times panel: a scatter per procedure, success dots and failure crosses.
fn times(svg: &mut String, p: Panel, stats: &[ProcedureStats]) {
    p.title(svg, "Tack time against true wind speed");
    let pts = || stats.iter().flat_map(|s| s.points.iter());
    let xmax = round_up(
        pts()
            .map(|q| q.wind_speed)
            .filter(|v| v.is_finite())
            .fold(0.0, f64::max),
    );
    let ymax = round_up(pts().map(|q| q.time).fold(0.0, f64::max));
    let sx = |v: f64| p.x + v / xmax * p.w;
    let sy = |v: f64| p.y + p.h - v / ymax * p.h;
    for t in ticks(xmax) {
        let _ = writeln!(
            svg,
            r#"<line x1="{x:.1}" y1="{:.1}" x2="{x:.1}" y2="{:.1}" stroke="{}"/><text x="{x:.1}" y="{:.1}" font-size="11" text-anchor="middle">{}</text>"#,
            p.y,
            p.y + p.h,
            theme::SVG_GRID,
            p.y + p.h + 15.0,
            tick_label(t),
            x = sx(t)
        );
    }
    for t in ticks(ymax) {
        let _ = writeln!(
            svg,
            r#"<line x1="{:.1}" y1="{y:.1}" x2="{:.1}" y2="{y:.1}" stroke="{}"/><text x="{:.1}" y="{:.1}" font-size="11" text-anchor="end">{}</text>"#,
            p.x,
            p.x + p.w,
            theme::SVG_GRID,
            p.x - 6.0,
            sy(t) + 4.0,
            tick_label(t),
            y = sy(t)
        );
    }
    p.frame(svg);
    let _ = writeln!(
        svg,
        r#"<text x="{:.1}" y="{:.1}" font-size="12" text-anchor="middle">true wind speed (m/s)</text>"#,
        p.x + p.w / 2.0,
        p.y + p.h + 34.0
    );
    let _ = writeln!(
        svg,
        r#"<text transform="translate({:.1} {:.1}) rotate(-90)" font-size="12" text-anchor="middle">tack time (s)</text>"#,
        p.x - 36.0,
        p.y + p.h / 2.0
    );
    svg.push_str("<g id=\"times\">\n");
    for (i, s) in stats.iter().enumerate() {
        let colour = theme::series(i).1;
        let name = xml_escape(&s.name);
        for q in s.points.iter().filter(|q| q.wind_speed.is_finite()) {
            let (x, y) = (sx(q.wind_speed), sy(q.time));
            match q.outcome {
                Outcome::Success => {
                    let _ = writeln!(
                        svg,
                        r#"<circle class="success" data-procedure="{name}" cx="{x:.1}" cy="{y:.1}" r="4.5" fill="{colour}"/>"#
                    );
                }
                Outcome::Failure => {
                    let _ = writeln!(
                        svg,
                        r#"<path class="failure" data-procedure="{name}" d="M{:.1} {:.1}L{:.1} {:.1}M{:.1} {:.1}L{:.1} {:.1}" stroke="{colour}" stroke-width="2"/>"#,
                        x - 4.5,
                        y - 4.5,
                        x + 4.5,
                        y + 4.5,
                        x - 4.5,
                        y + 4.5,
                        x + 4.5,
                        y - 4.5
                    );
                }
            }
        }
    }
    svg.push_str("</g>\n");
}

/// The rates panel: a bar per procedure, its successes out of its attempts, and the legend.
fn rates(svg: &mut String, p: Panel, stats: &[ProcedureStats]) {
    p.title(svg, "Success rate per procedure");
    p.frame(svg);
    for pct in [0.0, 0.5, 1.0] {
        let y = p.y + p.h - pct * p.h;
        let _ = writeln!(
            svg,
            r#"<text x="{:.1}" y="{:.1}" font-size="11" text-anchor="end">{:.0}%</text>"#,
            p.x - 6.0,
            y + 4.0,
            pct * 100.0
        );
    }
    let n = stats.len().max(1) as f64;
    let slot = p.w / n;
    svg.push_str("<g id=\"rates\">\n");
    for (i, s) in stats.iter().enumerate() {
        let rate = s.success_rate().unwrap_or(0.0);
        let (w, x) = (slot * 0.6, p.x + slot * (i as f64 + 0.2));
        let h = rate * p.h;
        let median = s
            .median_success_time()
            .map_or(String::new(), |t| format!(", median {t:.1} s"));
        let _ = writeln!(
            svg,
            r#"<rect class="rate" data-procedure="{}" data-attempts="{}" data-successes="{}" x="{x:.1}" y="{:.1}" width="{w:.1}" height="{h:.1}" fill="{}"><title>{}: {}/{}{median}</title></rect>"#,
            xml_escape(&s.name),
            s.attempts(),
            s.successes(),
            p.y + p.h - h,
            theme::series(i).1,
            xml_escape(&s.name),
            s.successes(),
            s.attempts(),
        );
        // The count above the bar, or inside it in white when the bar reaches the top.
        let (label_y, label_fill) = if h > p.h - 20.0 {
            (p.y + p.h - h + 15.0, "white")
        } else {
            (p.y + p.h - h - 5.0, theme::SVG_INK)
        };
        let _ = writeln!(
            svg,
            r#"<text x="{:.1}" y="{label_y:.1}" fill="{label_fill}" font-size="11" text-anchor="middle">{}/{} ({:.0}%)</text><text x="{:.1}" y="{:.1}" font-size="11" text-anchor="middle">{}</text>"#,
            x + w / 2.0,
            s.successes(),
            s.attempts(),
            rate * 100.0,
            x + w / 2.0,
            p.y + p.h + 15.0,
            xml_escape(&crate::ui::names::short(&s.name)),
        );
    }
    svg.push_str("</g>\n");
}

/// The track panel: the track in local metres, north up, square metres, each attempt's part
/// of it coloured by its outcome.
fn track(svg: &mut String, p: Panel, flight: &Flight) {
    p.title(svg, "Track, each tack attempt coloured by outcome");
    p.frame(svg);
    let Some(first) = flight.track.first() else {
        let _ = writeln!(
            svg,
            r#"<text x="{:.1}" y="{:.1}" font-size="12" text-anchor="middle">no position in the log</text><g id="track"/>"#,
            p.x + p.w / 2.0,
            p.y + p.h / 2.0
        );
        return;
    };
    let frame = LocalFrame::new(LatLon::new(first.lat, first.lon));
    let local: Vec<(u64, f64, f64)> = flight
        .track
        .iter()
        .map(|t| {
            let q = frame.to_local(LatLon::new(t.lat, t.lon));
            (t.unix_us, q.x, q.y)
        })
        .collect();
    let (mut x0, mut x1, mut y0, mut y1) = (f64::MAX, f64::MIN, f64::MAX, f64::MIN);
    for &(_, x, y) in &local {
        (x0, x1, y0, y1) = (x0.min(x), x1.max(x), y0.min(y), y1.max(y));
    }
    let span = (x1 - x0).max(y1 - y0).max(10.0) * 1.1;
    let k = (p.w / span).min(p.h / span);
    let (cx, cy) = ((x0 + x1) / 2.0, (y0 + y1) / 2.0);
    let px = |x: f64| p.x + p.w / 2.0 + (x - cx) * k;
    let py = |y: f64| p.y + p.h / 2.0 - (y - cy) * k;
    let polyline = |pts: &mut dyn Iterator<Item = &(u64, f64, f64)>| {
        pts.map(|&(_, x, y)| format!("{:.1},{:.1}", px(x), py(y)))
            .collect::<Vec<_>>()
            .join(" ")
    };
    svg.push_str("<g id=\"track\">\n");
    let _ = writeln!(
        svg,
        r#"<polyline class="track" points="{}" fill="none" stroke="{}" stroke-width="1.5"/>"#,
        polyline(&mut local.iter()),
        theme::SVG_TRACK
    );
    for (r, o) in attempts(flight) {
        let dur_us = (f64::from(r.event.duration).max(0.0) * 1e6) as u64;
        let start = r.unix_us.saturating_sub(dur_us);
        let mut part = local
            .iter()
            .filter(|(t, _, _)| (start..=r.unix_us).contains(t));
        let colour = match o {
            Outcome::Success => theme::SVG_SUCCESS,
            Outcome::Failure => theme::SVG_FAILURE,
        };
        let _ = writeln!(
            svg,
            r#"<polyline class="tack {}" data-procedure="{}" points="{}" fill="none" stroke="{colour}" stroke-width="3.5"/>"#,
            outcome_class(o),
            xml_escape(&r.event.procedure_name),
            polyline(&mut part)
        );
    }
    svg.push_str("</g>\n");
    // Scale: a round distance about a fifth of the panel.
    let d = crate::nice::round_down(p.w / k / 5.0);
    let (bx, by) = (p.x + 12.0, p.y + p.h - 14.0);
    let _ = writeln!(
        svg,
        r#"<path d="M{bx:.1} {by:.1}h{:.1}" stroke="{ink}" stroke-width="2"/><text x="{bx:.1}" y="{:.1}" font-size="11">{}</text><text x="{:.1}" y="{:.1}" font-size="13" text-anchor="middle">N ↑</text>"#,
        d * k,
        by - 5.0,
        crate::ui::map::distance_label(d),
        p.x + p.w - 18.0,
        p.y + 18.0,
        ink = theme::SVG_INK
    );
    for (i, (label, colour)) in [
        ("success", theme::SVG_SUCCESS),
        ("failure", theme::SVG_FAILURE),
        ("track", theme::SVG_TRACK),
    ]
    .iter()
    .enumerate()
    {
        let y = p.y + 16.0 + 16.0 * i as f64;
        let _ = writeln!(
            svg,
            r#"<path d="M{:.1} {y:.1}h18" stroke="{colour}" stroke-width="3.5"/><text x="{:.1}" y="{:.1}" font-size="11">{label}</text>"#,
            p.x + 12.0,
            p.x + 36.0,
            y + 4.0
        );
    }
}

/// The legend of the procedures' colours, under the title.
fn legend(svg: &mut String, stats: &[ProcedureStats], y: f64) {
    let mut x = M;
    for (i, s) in stats.iter().enumerate() {
        let name = xml_escape(&s.name);
        let _ = writeln!(
            svg,
            r#"<circle cx="{:.1}" cy="{:.1}" r="5" fill="{}"/><text x="{:.1}" y="{:.1}" font-size="12">{name}</text>"#,
            x + 5.0,
            y - 4.0,
            theme::series(i).1,
            x + 14.0,
            y
        );
        x += 28.0 + 7.5 * name.chars().count() as f64;
    }
    let _ = writeln!(
        svg,
        r#"<text x="{:.1}" y="{y:.1}" font-size="12">● success  × failure</text>"#,
        x + 10.0
    );
}

/// Writes the report's pictures of `flight` as SVG; `name` titles it (the log's name).
pub fn write_svg<W: Write>(mut w: W, name: &str, flight: &Flight) -> io::Result<PlotSummary> {
    let stats = statistics(flight);
    let mut svg = String::new();
    let _ = writeln!(
        svg,
        r#"<?xml version="1.0" encoding="UTF-8"?>
<svg xmlns="http://www.w3.org/2000/svg" version="1.1" width="{WIDTH}" height="{HEIGHT}" viewBox="0 0 {WIDTH} {HEIGHT}" font-family="sans-serif" fill="{ink}">
<rect width="100%" height="100%" fill="white"/>
<text x="{M}" y="32" font-size="19" font-weight="bold">Tack report: {}</text>"#,
        xml_escape(name),
        ink = theme::SVG_INK
    );
    legend(&mut svg, &stats, 56.0);
    let top = 100.0;
    let half = (WIDTH - 3.0 * M) / 2.0;
    let upper_h = 300.0;
    times(
        &mut svg,
        Panel {
            x: M,
            y: top,
            w: half,
            h: upper_h,
        },
        &stats,
    );
    rates(
        &mut svg,
        Panel {
            x: 2.0 * M + half,
            y: top,
            w: half,
            h: upper_h,
        },
        &stats,
    );
    let lower_y = top + upper_h + 2.0 * M;
    track(
        &mut svg,
        Panel {
            x: M,
            y: lower_y,
            w: WIDTH - 2.0 * M,
            h: HEIGHT - lower_y - M / 2.0,
        },
        flight,
    );
    svg.push_str("</svg>\n");
    w.write_all(svg.as_bytes())?;
    w.flush()?;
    Ok(PlotSummary {
        procedures: stats.len(),
        attempts: stats.iter().map(ProcedureStats::attempts).sum(),
        points: flight.track.len(),
    })
}
