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
//! [`crate::tackstats`] counts them; the times are drawn against the wind speed, an attempt
//! whose wind is unknown left out (and counted in a note), or, when the log has no wind speed
//! at all (a vane without an anemometer), against the attempts' order.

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

/// The track points of an attempt: those logged before its end (the first `r.track_len` of
/// `track`) whose boat time lies within it (from its end minus its duration to its end),
/// found backwards from its end, so a boat restart (its time going back) ends the search;
/// with the positions just before and just after it, so an attempt shorter than the
/// positions' spacing still draws between them. Boat time, not the log's, so a sped-up
/// simulation's log is drawn right too.
fn attempt_points(track: &[(u32, f64, f64)], r: &TackRow) -> Vec<(u32, f64, f64)> {
    let end = r.event.time_boot_ms;
    let dur_ms = (f64::from(r.event.duration).max(0.0) * 1000.0) as u32;
    let start = end.saturating_sub(dur_ms);
    let before = &track[..r.track_len.min(track.len())];
    // The last point logged at or before the end's boat time (a position logged a little
    // after the event, a later boat time, is not part of it).
    let Some(last) = before.iter().rposition(|p| p.0 <= end) else {
        return Vec::new();
    };
    let head = &before[..=last];
    // Back to the first point outside the attempt: kept when it is the position just before
    // it, not when it is of another boot (a later boat time).
    let from = head
        .iter()
        .rposition(|p| !(start..=end).contains(&p.0))
        .map_or(0, |i| if head[i].0 < start { i } else { i + 1 });
    let mut out = head[from..].to_vec();
    if let Some(next) = track.get(last + 1).filter(|p| p.0 > end) {
        out.push(*next);
    }
    out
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
    let pts = || stats.iter().flat_map(|s| s.points.iter());
    // Against the wind when the log has it (a vane without an anemometer gives none), else
    // against the attempt's number.
    let by_wind = pts().any(|q| q.wind_speed.is_finite());
    let x_of = |q: &crate::tackstats::Point| {
        if by_wind {
            q.wind_speed
        } else {
            q.order as f64
        }
    };
    let unplaced = pts().filter(|q| !x_of(q).is_finite()).count();
    let (title, x_label) = if by_wind {
        ("Tack time against true wind speed", "true wind speed (m/s)")
    } else {
        (
            "Tack time per attempt (no wind speed in the log)",
            "attempt, in order",
        )
    };
    p.title(svg, title);
    if unplaced > 0 {
        let _ = writeln!(
            svg,
            r#"<text x="{:.1}" y="{:.1}" font-size="11" text-anchor="end">{unplaced} without a wind speed not shown</text>"#,
            p.x + p.w,
            p.y - 12.0
        );
    }
    let xmax = round_up(
        pts()
            .map(x_of)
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
        r#"<text x="{:.1}" y="{:.1}" font-size="12" text-anchor="middle">{x_label}</text>"#,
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
        for q in s.points.iter().filter(|q| x_of(q).is_finite()) {
            let (x, y) = (sx(x_of(q)), sy(q.time));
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
        // Under the bar: the procedure, then its count.
        let _ = writeln!(
            svg,
            r#"<text x="{cx:.1}" y="{:.1}" font-size="11" text-anchor="middle">{}</text><text x="{cx:.1}" y="{:.1}" font-size="11" text-anchor="middle">{}/{} ({:.0}%)</text>"#,
            p.y + p.h + 15.0,
            xml_escape(&crate::ui::names::short(&s.name)),
            p.y + p.h + 29.0,
            s.successes(),
            s.attempts(),
            rate * 100.0,
            cx = x + w / 2.0,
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
    let local: Vec<(u32, f64, f64)> = flight
        .track
        .iter()
        .map(|t| {
            let q = frame.to_local(LatLon::new(t.lat, t.lon));
            (t.boot_ms, q.x, q.y)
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
    let polyline = |pts: &mut dyn Iterator<Item = &(u32, f64, f64)>| {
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
        let part = attempt_points(&local, r);
        let mut part = part.iter();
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

#[cfg(test)]
mod tests {
    use super::*;
    use link::dialect::{TackEvent, TackEventKind};

    fn row(end_ms: u32, duration: f32, track_len: usize) -> TackRow {
        TackRow {
            unix_us: 0,
            event: TackEvent {
                time_boot_ms: end_ms,
                duration,
                kind: TackEventKind::Succeeded,
                procedure_index: 0,
                procedure_name: "BasicTack".into(),
                tack: None,
                attempt: 1,
                origin: link::dialect::TackOrigin::Navigation,
            },
            wind: None,
            position: None,
            track_len,
        }
    }

    #[test]
    fn an_attempt_takes_the_points_of_its_own_boat_time() {
        // A boot at 0 s to 9 s, a restart, then 1 s to 6 s: one point a second.
        let boots = [0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 1, 2, 3, 4, 5, 6];
        let pts: Vec<(u32, f64, f64)> = boots
            .iter()
            .enumerate()
            .map(|(i, s)| (s * 1000, i as f64, 0.0))
            .collect();
        let xs = |r: TackRow| {
            attempt_points(&pts, &r)
                .iter()
                .map(|q| q.1)
                .collect::<Vec<_>>()
        };
        // 3 s ending at 8 s, logged after the point of 8 s: 5 to 8, 4 before and 9 after.
        assert_eq!(xs(row(8000, 3.0, 9)), [4.0, 5.0, 6.0, 7.0, 8.0, 9.0]);
        // Shorter than the positions' spacing: the positions either side.
        assert_eq!(xs(row(7500, 0.2, 9)), [7.0, 8.0]);
        // A position logged after the event with a later boat time is not inside it.
        assert_eq!(xs(row(8000, 3.0, 10)), [4.0, 5.0, 6.0, 7.0, 8.0, 9.0]);
        // After the restart, 10 s ending at 5 s: only this boot's 1 to 5 s, then 6 s.
        assert_eq!(
            xs(row(5000, 10.0, 15)),
            [10.0, 11.0, 12.0, 13.0, 14.0, 15.0]
        );
        // The end of a boot: the position before, and nothing after it of the same boot.
        assert_eq!(xs(row(9000, 1.0, 10)), [7.0, 8.0, 9.0]);
        // Nothing logged yet.
        assert!(xs(row(5000, 10.0, 0)).is_empty());
    }
}
