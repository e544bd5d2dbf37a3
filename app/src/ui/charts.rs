//! Charts over the last minutes: heading against goal heading, speed, apparent wind angle.

use ratatui::buffer::Buffer;
use ratatui::layout::{Constraint, Layout, Rect};
use ratatui::style::Style;
use ratatui::symbols::Marker;
use ratatui::text::Span;
use ratatui::widgets::{Axis, Chart, Dataset, GraphType, Widget};

use crate::state::{App, CHART_WINDOW};
use crate::theme;

/// The charts pane.
#[derive(Debug, Clone, Copy)]
pub struct Charts<'a>(pub &'a App);

fn chart<'a>(
    title: &'a str,
    sets: Vec<Dataset<'a>>,
    y: [f64; 2],
    ylabels: [String; 2],
) -> Chart<'a> {
    let w = CHART_WINDOW.as_secs_f64();
    Chart::new(sets)
        .block(super::pane(title))
        .x_axis(Axis::default().bounds([-w, 0.0]).style(theme::LABEL))
        .y_axis(
            Axis::default()
                .bounds(y)
                .style(theme::LABEL)
                .labels(ylabels.into_iter().map(Span::raw).collect::<Vec<_>>()),
        )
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
        let [a, b, c] = Layout::vertical([Constraint::Ratio(1, 3); 3]).areas(area);
        chart(
            "Heading / goal (deg, 5 min)",
            vec![
                ds("goal", &goal, theme::CHART_GOAL, GraphType::Scatter),
                ds("hdg", &heading, theme::CHART_HEADING, GraphType::Scatter),
            ],
            [0.0, 360.0],
            ["0".into(), "360".into()],
        )
        .render(a, buf);
        chart(
            "Speed (m/s)",
            vec![ds("sog", &speed, theme::CHART_SPEED, GraphType::Line)],
            [0.0, vmax],
            ["0".into(), format!("{vmax:.0}")],
        )
        .render(b, buf);
        chart(
            "Apparent wind angle (deg)",
            vec![ds("awa", &awa, theme::CHART_WIND, GraphType::Scatter)],
            [-180.0, 180.0],
            ["-180".into(), "180".into()],
        )
        .render(c, buf);
    }
}
