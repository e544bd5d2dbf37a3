//! The map in local metres (x east, y north): the track, the marks with their acceptance
//! circles, the boat and wind arrows, the laylines of the current mark, the safety zone and the
//! obstacles.

use ratatui::buffer::Buffer;
use ratatui::layout::Rect;
use ratatui::symbols::Marker;
use ratatui::text::Span;
use ratatui::widgets::Widget;
use ratatui::widgets::canvas::{Canvas, Circle, Context, Line as CLine, Points};

use crate::state::App;
use crate::theme;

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

fn arrow(
    ctx: &mut Context,
    from: (f64, f64),
    bearing: f64,
    len: f64,
    color: ratatui::style::Color,
) {
    let (ux, uy) = along(bearing);
    let tip = (from.0 + ux * len, from.1 + uy * len);
    ctx.draw(&CLine::new(from.0, from.1, tip.0, tip.1, color));
    for side in [150.0, -150.0] {
        let (ax, ay) = along(bearing + side);
        ctx.draw(&CLine::new(
            tip.0,
            tip.1,
            tip.0 + ax * len * 0.35,
            tip.1 + ay * len * 0.35,
            color,
        ));
    }
}

impl Widget for MapPane<'_> {
    fn render(self, area: Rect, buf: &mut Buffer) {
        let app = self.0;
        let title = match &app.mission {
            Some(m) => format!("Map: {} (m)", m.name),
            None => "Map (m)".into(),
        };
        let block = super::pane(&title);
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
        let (xb, yb) = fit(&pts, inner.width, inner.height);
        let scale = (xb[1] - xb[0]) / f64::from(inner.width.max(1));
        let track: Vec<(f64, f64)> = app.track.iter().copied().collect();
        let beat = app
            .params
            .entries
            .iter()
            .find(|e| e.name == "HELM_BEAT_ANG")
            .map_or(DEFAULT_BEATING_ANGLE, |e| f64::from(e.value));
        let target = app.boat.mission.and_then(|(i, _)| {
            let m = app.mission.as_ref()?;
            let name = m.tasks.get(usize::from(i))?.mark.as_ref()?;
            m.marks.iter().find(|k| &k.name == name).map(|k| (k.x, k.y))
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
                        let (ux, uy) = along(f64::from(twd) + 180.0 + side);
                        ctx.draw(&CLine::new(
                            t.0,
                            t.1,
                            t.0 + ux * len,
                            t.1 + uy * len,
                            theme::MAP_LAYLINE,
                        ));
                    }
                }
                ctx.draw(&Points::new(&track, theme::MAP_TRACK));
                ctx.layer();
                if let Some(m) = &app.mission {
                    for k in &m.marks {
                        ctx.draw(&Circle::new(
                            k.x,
                            k.y,
                            k.radius.max(scale * 0.5),
                            theme::MAP_MARK,
                        ));
                        ctx.print(k.x + scale, k.y, Span::styled(k.name.clone(), theme::WARN));
                    }
                }
                if let Some(p) = app.boat.position {
                    let h = app.boat.heading.unwrap_or(0.0);
                    arrow(ctx, p, h, scale * 3.0, theme::MAP_BOAT);
                }
                if let Some((twd, tws)) = app.boat.wind {
                    // In the top-left corner, pointing where the wind goes.
                    let len = scale * 4.0;
                    let (ux, uy) = along(f64::from(twd) + 180.0);
                    let c = (xb[0] + scale * 6.0, yb[1] - scale * 8.0);
                    arrow(
                        ctx,
                        (c.0 - ux * len / 2.0, c.1 - uy * len / 2.0),
                        f64::from(twd) + 180.0,
                        len,
                        theme::MAP_WIND,
                    );
                    ctx.print(
                        xb[0] + scale,
                        yb[0] + scale * 2.0,
                        Span::styled(
                            if tws.is_finite() {
                                format!("wind {tws:.1} m/s")
                            } else {
                                "wind".to_string()
                            },
                            theme::TITLE,
                        ),
                    );
                }
            });
        canvas.render(area, buf);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fit_keeps_metres_square() {
        let (x, y) = fit(&[(0.0, 0.0), (0.0, 20.0)], 40, 10);
        let sx = (x[1] - x[0]) / 40.0;
        let sy = (y[1] - y[0]) / 20.0;
        assert!((sx - sy).abs() < 1e-9);
        assert!(y[0] < 0.0 && y[1] > 20.0);
    }
}
