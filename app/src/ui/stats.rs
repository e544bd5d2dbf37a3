//! The tack statistics: each procedure's attempt times against the wind speed (a dot per
//! attempt, `×` for a failure), and below, per procedure, successes out of attempts, the rate
//! and the median successful time. From the tack history ([`crate::tackstats`]).

use ratatui::buffer::Buffer;
use ratatui::layout::{Constraint, Layout, Rect};
use ratatui::style::Style;
use ratatui::symbols::Marker;
use ratatui::text::{Line, Span};
use ratatui::widgets::{Axis, Chart, Dataset, GraphType, Paragraph, Widget};

use crate::nice::round_up;
use crate::state::App;
use crate::tackstats::{Outcome, ProcedureStats, by_procedure};
use crate::theme;

/// One procedure's points of one outcome: (procedure's position, outcome, (wind, time)).
type Series = (usize, Outcome, Vec<(f64, f64)>);

/// The statistics pane.
#[derive(Debug, Clone, Copy)]
pub struct TackStats<'a>(pub &'a App);

/// The statistics of the tack history.
pub fn of_history(app: &App) -> Vec<ProcedureStats> {
    by_procedure(app.history.iter().map(|r| {
        (
            r.procedure.as_str(),
            r.kind,
            f64::from(r.duration),
            r.wind.map(|(_, s)| f64::from(s)).filter(|s| s.is_finite()),
        )
    }))
}

impl Widget for TackStats<'_> {
    fn render(self, area: Rect, buf: &mut Buffer) {
        let stats = of_history(self.0);
        let block = super::pane("Tack times (s) against wind (m/s)");
        let inner = block.inner(area);
        block.render(area, buf);
        if stats.is_empty() {
            Paragraph::new(Span::styled("no attempt ended yet", theme::LABEL)).render(inner, buf);
            return;
        }
        let rows = u16::try_from(stats.len()).unwrap_or(u16::MAX);
        let [chart_a, table_a] =
            Layout::vertical([Constraint::Min(0), Constraint::Length(rows)]).areas(inner);
        let series: Vec<Series> = stats
            .iter()
            .enumerate()
            .flat_map(|(i, s)| {
                [Outcome::Success, Outcome::Failure].map(|o| {
                    let pts = s
                        .points
                        .iter()
                        .filter(|p| p.outcome == o && p.wind_speed.is_finite())
                        .map(|p| (p.wind_speed, p.time))
                        .collect();
                    (i, o, pts)
                })
            })
            .collect();
        let all = || stats.iter().flat_map(|s| s.points.iter());
        let xmax = round_up(all().map(|p| p.wind_speed).fold(0.0, f64::max));
        let ymax = round_up(all().map(|p| p.time).fold(0.0, f64::max));
        let sets: Vec<Dataset> = series
            .iter()
            .map(|(i, o, pts)| {
                let d = Dataset::default()
                    .graph_type(GraphType::Scatter)
                    .style(Style::new().fg(theme::series(*i).0))
                    .data(pts);
                match o {
                    Outcome::Success => d.marker(Marker::Dot),
                    Outcome::Failure => d.marker(Marker::Block),
                }
            })
            .collect();
        let labels = |max: f64| vec![Span::raw("0"), Span::raw(format!("{max:.0}"))];
        Chart::new(sets)
            .x_axis(
                Axis::default()
                    .bounds([0.0, xmax])
                    .style(theme::LABEL)
                    .labels(labels(xmax)),
            )
            .y_axis(
                Axis::default()
                    .bounds([0.0, ymax])
                    .style(theme::LABEL)
                    .labels(labels(ymax)),
            )
            .render(chart_a, buf);
        let lines: Vec<Line> = stats
            .iter()
            .enumerate()
            .map(|(i, s)| {
                let rate = s
                    .success_rate()
                    .map_or("-".into(), |r| format!("{:.0}%", r * 100.0));
                let med = s
                    .median_success_time()
                    .map_or("-".into(), |t| format!("median {t:.1} s"));
                Line::from(vec![
                    Span::styled(" ■ ", Style::new().fg(theme::series(i).0)),
                    Span::styled(
                        format!("{:<12} ", super::names::short(&s.name)),
                        theme::TEXT,
                    ),
                    Span::styled(
                        format!("{}/{} ok {rate:>4}  {med}", s.successes(), s.attempts()),
                        theme::VALUE,
                    ),
                ])
            })
            .collect();
        Paragraph::new(lines).render(table_a, buf);
    }
}
