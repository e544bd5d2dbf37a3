//! Charts over the last five minutes ([`CHART_WINDOW`], now at the right): heading against goal heading, speed, apparent wind angle.
//! As many as fit with a plot between their axis labels ([`MIN_CHART_HEIGHT`]), in that order;
//! a single chart shorter than that drops its labels rather than print them over each other.

use ratatui::buffer::Buffer;
use ratatui::layout::{Constraint, Layout, Rect};
use ratatui::style::Style;
use ratatui::symbols::Marker;
use ratatui::text::Span;
use ratatui::widgets::{Axis, Chart, Dataset, GraphType, Widget};

use crate::state::{App, CHART_WINDOW};
use crate::theme;

/// The least height of a chart: its borders, its two axis labels and two plot rows between.
pub const MIN_CHART_HEIGHT: u16 = 6;

/// The rectangles of the first `n` charts that fit in `area`, each at least
/// [`MIN_CHART_HEIGHT`] high (one chart, however small, when none fits).
pub fn stack(area: Rect, n: usize) -> Vec<Rect> {
    let k = usize::from(area.height / MIN_CHART_HEIGHT).clamp(1, n.max(1));
    Layout::vertical(vec![Constraint::Ratio(1, k as u32); k])
        .split(area)
        .to_vec()
}

/// The charts pane.
#[derive(Debug, Clone, Copy)]
pub struct Charts<'a>(pub &'a App);

fn chart<'a>(
    title: &'a str,
    sets: Vec<Dataset<'a>>,
    y: [f64; 2],
    ylabels: [String; 2],
    height: u16,
) -> Chart<'a> {
    let w = CHART_WINDOW.as_secs_f64();
    let labels: Vec<Span> = if height >= MIN_CHART_HEIGHT - 1 {
        ylabels.into_iter().map(Span::raw).collect()
    } else {
        Vec::new()
    };
    Chart::new(sets)
        .block(super::pane(title))
        .x_axis(Axis::default().bounds([-w, 0.0]).style(theme::LABEL))
        .y_axis(Axis::default().bounds(y).style(theme::LABEL).labels(labels))
}

fn ds<'a>(
    name: &'static str,
    data: &'a [(f64, f64)],
    color: ratatui::style::Color,
    g: GraphType,
) -> Dataset<'a> {
    Dataset::default()
        .name(name)
        .marker(Marker::Braille)
        .graph_type(g)
        .style(Style::new().fg(color))
        .data(data)
}

impl Widget for Charts<'_> {
    fn render(self, area: Rect, buf: &mut Buffer) {
        let app = self.0;
        let now = app.now.as_secs_f64();
        let w = CHART_WINDOW.as_secs_f64();
        let recent: Vec<_> = app
            .charts
            .iter()
            .filter(|s| now - s.at.as_secs_f64() <= w)
            .collect();
        let t = |s: &crate::state::ChartSample| s.at.as_secs_f64() - now;
        let heading: Vec<(f64, f64)> = recent.iter().map(|s| (t(s), s.heading)).collect();
        let goal: Vec<(f64, f64)> = recent
            .iter()
            .filter_map(|s| Some((t(s), s.goal?)))
            .collect();
        let speed: Vec<(f64, f64)> = recent.iter().map(|s| (t(s), s.speed)).collect();
        let awa: Vec<(f64, f64)> = recent.iter().filter_map(|s| Some((t(s), s.awa?))).collect();
        let vmax = speed.iter().map(|p| p.1).fold(1.0f64, f64::max).ceil();
        let rects = stack(area, 3);
        let h = |i: usize| rects.get(i).map_or(0, |r| r.height);
        let charts = [
            chart(
                "Heading & goal (deg)",
                vec![
                    ds("goal", &goal, theme::CHART_GOAL, GraphType::Scatter),
                    ds("hdg", &heading, theme::CHART_HEADING, GraphType::Scatter),
                ],
                [0.0, 360.0],
                ["0".into(), "360".into()],
                h(0),
            ),
            chart(
                "Speed (m/s)",
                vec![ds("sog", &speed, theme::CHART_SPEED, GraphType::Line)],
                [0.0, vmax],
                ["0".into(), format!("{vmax:.0}")],
                h(1),
            ),
            chart(
                "Apparent wind (deg)",
                vec![ds("awa", &awa, theme::CHART_WIND, GraphType::Scatter)],
                [-180.0, 180.0],
                ["-180".into(), "180".into()],
                h(2),
            ),
        ];
        for (c, r) in charts.into_iter().zip(rects) {
            c.render(r, buf);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_chart_shown_keeps_a_plot_between_its_labels() {
        for h in 0..60 {
            let shown = stack(Rect::new(0, 0, 30, h), 3);
            assert!(!shown.is_empty() && shown.len() <= 3);
            if h >= MIN_CHART_HEIGHT {
                assert!(
                    shown.iter().all(|r| r.height >= MIN_CHART_HEIGHT),
                    "{h}: {shown:?}"
                );
            }
        }
        assert_eq!(stack(Rect::new(0, 0, 30, 20), 3).len(), 3);
        assert_eq!(stack(Rect::new(0, 0, 30, 13), 3).len(), 2);
    }
}
