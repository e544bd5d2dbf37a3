//! The map in local metres (x east, y north), north up: the track, the marks with their
//! acceptance circles and 1-based task numbers (the current target highlighted), the boat as a
//! bold arrow along its heading, the laylines of the current mark, the safety zone and the
//! obstacles; in its corners the wind (arrow and label together), the north arrow, a scale bar
//! of a round distance and a legend of what is drawn. Zoom (`+` `-`), pan (arrows or hjkl with
//! the map focused, Tab) and follow (`f`) come from [`crate::view_state::ViewState`].

use ratatui::buffer::Buffer;
use ratatui::layout::Rect;
use ratatui::style::{Color, Style};
use ratatui::symbols::Marker;
use ratatui::text::{Line, Span};
use ratatui::widgets::Widget;
use ratatui::widgets::canvas::{Canvas, Circle, Line as CLine, Points};

use crate::state::App;
use crate::theme;
use crate::view_state::{Focus, ViewState};

/// x and y bounds of the canvas, m.
pub type Bounds = ([f64; 2], [f64; 2]);

/// The beating angle drawn for laylines when the boat's parameter is not known, deg.
pub const DEFAULT_BEATING_ANGLE: f64 = 50.0;

/// The map pane.
#[derive(Debug, Clone, Copy)]
pub struct MapPane<'a>(pub &'a App);

/// A unit vector along a compass bearing, (east, north).
fn along(bearing_deg: f64) -> (f64, f64) {
    let r = bearing_deg.to_radians();
    (r.sin(), r.cos())
}

/// The line from `from`, `len` metres along a compass bearing.
fn ray(from: (f64, f64), bearing_deg: f64, len: f64, colour: Color) -> CLine {
    let (ux, uy) = along(bearing_deg);
    CLine::new(from.0, from.1, from.0 + ux * len, from.1 + uy * len, colour)
}

/// Bounds (x, y) that show `points` with a margin, with square metres on a terminal whose cells
/// are about twice as tall as wide.
pub fn fit(points: &[(f64, f64)], cols: u16, rows: u16) -> ([f64; 2], [f64; 2]) {
    let (mut x0, mut x1, mut y0, mut y1) = (f64::MAX, f64::MIN, f64::MAX, f64::MIN);
    for &(x, y) in points {
        x0 = x0.min(x);
        x1 = x1.max(x);
        y0 = y0.min(y);
        y1 = y1.max(y);
    }
    if x0 > x1 {
        (x0, x1, y0, y1) = (-10.0, 10.0, -10.0, 10.0);
    }
    let (cx, cy) = ((x0 + x1) / 2.0, (y0 + y1) / 2.0);
    let w = f64::from(cols.max(1));
    let h = f64::from(rows.max(1)) * 2.0;
    let span_x = ((x1 - x0) * 1.15).max(10.0);
    let span_y = ((y1 - y0) * 1.15).max(10.0);
    let scale = (span_x / w).max(span_y / h);
    let (hx, hy) = (w * scale / 2.0, h * scale / 2.0);
    ([cx - hx, cx + hx], [cy - hy, cy + hy])
}

/// The bounds shown: the fitted `base`, zoomed by the view, centred on the boat when it
/// follows it, else on the fitted centre moved by the view's pan.
pub fn view_bounds(base: Bounds, view: &ViewState, boat: Option<(f64, f64)>) -> Bounds {
    let (xb, yb) = base;
    let (w, h) = (xb[1] - xb[0], yb[1] - yb[0]);
    let centre = match boat {
        Some(b) if view.follow => b,
        _ => (
            (xb[0] + xb[1]) / 2.0 + view.pan.0 * w,
            (yb[0] + yb[1]) / 2.0 + view.pan.1 * h,
        ),
    };
    let m = view.magnification();
    let (hw, hh) = (w / m / 2.0, h / m / 2.0);
    (
        [centre.0 - hw, centre.0 + hw],
        [centre.1 - hh, centre.1 + hh],
    )
}

/// The boat's marker when its heading is unknown.
pub const NO_HEADING: char = '●';

/// The arrow character nearest a compass bearing (8 directions).
pub fn arrow_glyph(bearing_deg: f64) -> char {
    const ARROWS: [char; 8] = ['↑', '↗', '→', '↘', '↓', '↙', '←', '↖'];
    let i = (sailing::wrap_360(bearing_deg) / 45.0).round() as usize % 8;
    ARROWS[i]
}

/// A distance as the scale bar labels it: `500 m`, `2 km`, `0.5 m`.
pub fn distance_label(m: f64) -> String {
    if m >= 1000.0 {
        format!("{} km", m / 1000.0)
    } else {
        format!("{m} m")
    }
}

/// The scale bar for `m_per_cell` metres a column, about a quarter of `cols` long:
/// `├────┤ 20 m`.
pub fn scale_bar(m_per_cell: f64, cols: u16) -> Option<String> {
    let d = crate::nice::round_down(m_per_cell * f64::from(cols) / 4.0);
    let cells = (d / m_per_cell).round() as usize;
    (cells >= 3).then(|| format!("├{}┤ {}", "─".repeat(cells - 2), distance_label(d)))
}

/// The points of a track at least `step` apart (each from the last kept): a braille dot is
/// half a column wide, so closer points would light the same dot.
pub fn thin(points: impl Iterator<Item = (f64, f64)>, step: f64) -> Vec<(f64, f64)> {
    let step2 = step * step;
    let mut out: Vec<(f64, f64)> = Vec::new();
    for p in points {
        let far = out
            .last()
            .is_none_or(|q| (p.0 - q.0).powi(2) + (p.1 - q.1).powi(2) >= step2);
        if far {
            out.push(p);
        }
    }
    out
}

/// Where a task's mark is: the 1-based numbers of the tasks that sail to each mark.
fn task_numbers(app: &App, mark: &str) -> Vec<usize> {
    app.mission.as_ref().map_or_else(Vec::new, |m| {
        m.tasks
            .iter()
            .enumerate()
            .filter(|(_, t)| t.mark.as_deref() == Some(mark))
            .map(|(i, _)| i + 1)
            .collect()
    })
}

/// Writes `text` at (x, y) of `buf` when it fits within `area`.
fn put(buf: &mut Buffer, area: Rect, x: u16, y: u16, line: &Line) {
    let w = u16::try_from(line.width()).unwrap_or(u16::MAX);
    if y >= area.y && y < area.bottom() && x >= area.x && x.saturating_add(w) <= area.right() {
        buf.set_line(x, y, line, w);
    }
}

impl Widget for MapPane<'_> {
    fn render(self, area: Rect, buf: &mut Buffer) {
        let app = self.0;
        let view = &app.view;
        let mut title = match &app.mission {
            Some(m) => format!("Map: {}", m.name),
            None => "Map".into(),
        };
        if view.zoom != 0 {
            title.push_str(&format!(" x{}", view.magnification()));
        }
        if view.follow {
            title.push_str(" follow");
        }
        let block = super::pane_with(&title, view.focus == Focus::Map);
        let inner = block.inner(area);
        let mut pts: Vec<(f64, f64)> = Vec::new();
        if let Some(m) = &app.mission {
            for k in &m.marks {
                pts.push((k.x - k.radius, k.y - k.radius));
                pts.push((k.x + k.radius, k.y + k.radius));
            }
            if let Some(z) = &m.zone {
                pts.extend(z.points.iter().copied());
            }
            pts.extend(m.obstacles.iter().map(|o| (o.x, o.y)));
        }
        pts.extend(app.boat.position);
        let recent = app.track.len().saturating_sub(300);
        pts.extend(app.track.iter().skip(recent).copied());
        let (xb, yb) = view_bounds(
            fit(&pts, inner.width, inner.height),
            view,
            app.boat.position,
        );
        let scale = (xb[1] - xb[0]) / f64::from(inner.width.max(1));
        let track = thin(app.track.iter().copied(), scale / 2.0);
        let beat = app
            .params
            .entries
            .iter()
            .find(|e| e.name == "HELM_BEAT_ANG")
            .map_or(DEFAULT_BEATING_ANGLE, |e| f64::from(e.value));
        let target_name = app.boat.mission.and_then(|(i, _)| {
            let m = app.mission.as_ref()?;
            m.tasks.get(usize::from(i))?.mark.clone()
        });
        let target = app.mission.as_ref().and_then(|m| {
            let name = target_name.as_ref()?;
            m.marks.iter().find(|k| &k.name == name).map(|k| (k.x, k.y))
        });
        let labels: Vec<(f64, f64, String, bool)> =
            app.mission.as_ref().map_or_else(Vec::new, |m| {
                m.marks
                    .iter()
                    .map(|k| {
                        let n = task_numbers(app, &k.name);
                        let nums: Vec<String> = n.iter().map(usize::to_string).collect();
                        let label = if nums.is_empty() {
                            k.name.clone()
                        } else {
                            format!("{} {}", nums.join(","), k.name)
                        };
                        (k.x, k.y, label, target_name.as_deref() == Some(&k.name))
                    })
                    .collect()
            });
        let canvas = Canvas::default()
            .block(block)
            .marker(Marker::Braille)
            .x_bounds(xb)
            .y_bounds(yb)
            .paint(|ctx| {
                if let Some(m) = &app.mission {
                    if let Some(z) = &m.zone {
                        for (i, a) in z.points.iter().enumerate() {
                            let b = z.points[(i + 1) % z.points.len()];
                            ctx.draw(&CLine::new(a.0, a.1, b.0, b.1, theme::MAP_ZONE));
                        }
                    }
                    for o in &m.obstacles {
                        ctx.draw(&Circle::new(o.x, o.y, o.radius, theme::MAP_OBSTACLE));
                    }
                }
                if let (Some(t), Some((twd, _))) = (target, app.boat.wind) {
                    let len = (xb[1] - xb[0]).max(yb[1] - yb[0]);
                    for side in [beat, -beat] {
                        let bearing = f64::from(twd) + 180.0 + side;
                        ctx.draw(&ray(t, bearing, len, theme::MAP_LAYLINE));
                    }
                }
                ctx.draw(&Points::new(&track, theme::MAP_TRACK));
                if let Some(m) = &app.mission {
                    for k in &m.marks {
                        let colour = if target_name.as_deref() == Some(&k.name) {
                            theme::MAP_TARGET
                        } else {
                            theme::MAP_MARK
                        };
                        ctx.draw(&Circle::new(k.x, k.y, k.radius.max(scale * 0.5), colour));
                    }
                }
                if let (Some(p), Some(h)) = (app.boat.position, app.boat.heading) {
                    ctx.draw(&ray(p, h, scale * 3.0, theme::MAP_BOAT));
                }
                for (x, y, label, is_target) in &labels {
                    let style = if *is_target {
                        theme::MAP_TARGET_LABEL
                    } else {
                        theme::MAP_MARK_LABEL
                    };
                    ctx.print(*x + scale * 1.5, *y, Span::styled(label.clone(), style));
                }
                if let Some(p) = app.boat.position {
                    let glyph = app.boat.heading.map_or(NO_HEADING, arrow_glyph);
                    ctx.print(
                        p.0,
                        p.1,
                        Span::styled(glyph.to_string(), theme::MAP_BOAT_MARK),
                    );
                }
            });
        canvas.render(area, buf);
        self.corners(inner, scale, buf);
    }
}

impl MapPane<'_> {
    /// The wind, the north arrow, the scale bar and the legend, in the map's corners.
    fn corners(&self, inner: Rect, scale: f64, buf: &mut Buffer) {
        if inner.width < 8 || inner.height < 3 {
            return;
        }
        let app = self.0;
        let (left, right) = (inner.x, inner.right());
        let (top, bottom) = (inner.y, inner.bottom() - 1);
        let north = Line::styled("N↑", theme::MAP_NORTH);
        put(buf, inner, right - 2, top, &north);
        if let Some((twd, tws)) = app.boat.wind {
            let speed = if tws.is_finite() {
                format!(" {tws:.1} m/s")
            } else {
                String::new()
            };
            let goes = f64::from(twd) + 180.0;
            let wind = Line::styled(
                format!(
                    "{} wind{speed} from {:03.0}",
                    arrow_glyph(goes),
                    sailing::wrap_360(f64::from(twd))
                ),
                theme::MAP_WIND_LABEL,
            );
            put(buf, inner, left, top, &wind);
        }
        let bar = scale_bar(scale, inner.width).unwrap_or_default();
        let bar_w = u16::try_from(bar.chars().count()).unwrap_or(u16::MAX);
        put(
            buf,
            inner,
            left,
            bottom,
            &Line::styled(bar, theme::MAP_SCALE),
        );
        let mut items: Vec<(String, Style)> = vec![
            (
                format!("{}boat", app.boat.heading.map_or(NO_HEADING, arrow_glyph)),
                theme::MAP_BOAT_MARK,
            ),
            ("·track".into(), Style::new().fg(theme::MAP_TRACK)),
        ];
        if let Some(m) = &app.mission {
            items.push(("○mark".into(), Style::new().fg(theme::MAP_MARK)));
            if app.boat.wind.is_some() && app.boat.mission.is_some() {
                items.push(("╱layline".into(), Style::new().fg(theme::MAP_LAYLINE)));
            }
            if m.zone.is_some() {
                items.push(("▭zone".into(), Style::new().fg(theme::MAP_ZONE)));
            }
            if !m.obstacles.is_empty() {
                items.push(("○obstacle".into(), Style::new().fg(theme::MAP_OBSTACLE)));
            }
        }
        // As many items as fit to the right of the scale bar.
        let room = usize::from(inner.width.saturating_sub(bar_w + 1));
        let mut spans: Vec<Span> = Vec::new();
        let mut used = 0;
        for (text, style) in items {
            let w = text.chars().count() + 1;
            if used + w > room {
                break;
            }
            used += w;
            spans.push(Span::raw(" "));
            spans.push(Span::styled(text, style));
        }
        let legend = Line::from(spans);
        let w = u16::try_from(legend.width()).unwrap_or(u16::MAX);
        put(buf, inner, right.saturating_sub(w), bottom, &legend);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_scale_bar_is_a_round_distance() {
        assert_eq!(distance_label(2000.0), "2 km");
        // 2 m a column, 40 columns: a quarter is 20 m, ten cells.
        assert_eq!(scale_bar(2.0, 40).as_deref(), Some("├────────┤ 20 m"));
        assert_eq!(scale_bar(2.0, 4), None);
    }

    #[test]
    fn the_track_is_thinned_to_the_dots_it_lights() {
        let line = (0..100).map(|i| (f64::from(i) * 0.1, 0.0));
        let t = thin(line, 0.5);
        assert_eq!(t.len(), 20);
        assert_eq!(t[0], (0.0, 0.0));
        assert!(t.windows(2).all(|w| w[1].0 - w[0].0 >= 0.5 - 1e-9));
        assert_eq!(thin(std::iter::empty(), 1.0), vec![]);
    }

    #[test]
    fn arrows_point_along_their_bearing() {
        assert_eq!(arrow_glyph(0.0), '↑');
        assert_eq!(arrow_glyph(359.0), '↑');
        assert_eq!(arrow_glyph(135.0), '↘');
        assert_eq!(arrow_glyph(-90.0), '←');
    }

    #[test]
    fn zoom_pan_and_follow_move_the_view() {
        let base = ([-50.0, 50.0], [-20.0, 20.0]);
        let mut v = ViewState {
            zoom: 1,
            ..ViewState::default()
        };
        assert_eq!(view_bounds(base, &v, None), ([-25.0, 25.0], [-10.0, 10.0]));
        v.pan = (0.25, 0.0);
        assert_eq!(view_bounds(base, &v, None), ([0.0, 50.0], [-10.0, 10.0]));
        v.follow = true;
        let b = view_bounds(base, &v, Some((100.0, 100.0)));
        assert_eq!(b, ([75.0, 125.0], [90.0, 110.0]));
    }

    #[test]
    fn fit_keeps_metres_square() {
        let (x, y) = fit(&[(0.0, 0.0), (0.0, 20.0)], 40, 10);
        let sx = (x[1] - x[0]) / 40.0;
        let sy = (y[1] - y[0]) / 20.0;
        assert!((sx - sy).abs() < 1e-9);
        assert!(y[0] < 0.0 && y[1] > 20.0);
    }
}
