//! The procedure list in the selector's current order: weight, mean, the last times as a
//! sparkline, attempts / successes / failures (compact: the last four times, successes out of
//! attempts); the running one marked. Names are the short ones of [`super::names`].

use ratatui::buffer::Buffer;
use ratatui::layout::{Constraint, Rect};
use ratatui::text::{Line, Span};
use ratatui::widgets::{Cell, Paragraph, Row, Table, Widget};

use crate::state::App;
use crate::theme;

/// The procedure list pane.
#[derive(Debug, Clone, Copy)]
pub struct ProcedureList<'a> {
    /// The state.
    pub app: &'a App,
    /// Narrow columns.
    pub compact: bool,
}

/// The last times as a row of block characters, lowest to highest bar.
pub fn sparkline(times: &[f32]) -> String {
    const BARS: [char; 8] = ['▁', '▂', '▃', '▄', '▅', '▆', '▇', '█'];
    let finite: Vec<f32> = times.iter().copied().filter(|t| t.is_finite()).collect();
    let max = finite.iter().copied().fold(0.0f32, f32::max);
    if max <= 0.0 {
        return "·".repeat(times.len().min(10));
    }
    times
        .iter()
        .map(|&t| {
            if !t.is_finite() {
                return '·';
            }
            let i = ((t / max) * 7.0).round().clamp(0.0, 7.0) as usize;
            BARS[i]
        })
        .collect()
}

fn num(v: f32) -> String {
    if v.is_finite() {
        format!("{v:.1}")
    } else {
        "-".into()
    }
}

impl Widget for ProcedureList<'_> {
    fn render(self, area: Rect, buf: &mut Buffer) {
        let block = super::pane("Procedures (selector order)");
        let inner = block.inner(area);
        block.render(area, buf);
        if self.app.procedures.is_empty() {
            Paragraph::new(Line::from(Span::styled(
                "waiting for WINDWARD_PROCEDURE",
                theme::LABEL,
            )))
            .render(inner, buf);
            return;
        }
        let header = if self.compact {
            Row::new(["", "procedure", "weight", "mean", "last", "ok/n"])
        } else {
            Row::new([
                "",
                "procedure",
                "weight",
                "mean",
                "last times",
                "att",
                "ok",
                "fail",
            ])
        }
        .style(theme::HEADER);
        let last_n = if self.compact { 4 } else { 10 };
        let rows = self
            .app
            .procedures
            .iter()
            .enumerate()
            .map(|(i, p)| match p {
                None => Row::new(vec![Cell::from(format!("{}", i + 1)), Cell::from("?")]),
                Some(p) => {
                    let name = super::names::short(&p.name);
                    let last = &p.last_times[p.last_times.len().saturating_sub(last_n)..];
                    let mark = if p.running { "▶" } else { " " };
                    let mut cells = vec![
                        Cell::from(format!("{mark}{}", i + 1)),
                        Cell::from(name),
                        Cell::from(num(p.weight)),
                        Cell::from(num(p.mean)),
                        Cell::from(Span::styled(
                            sparkline(last),
                            if p.running {
                                theme::RUNNING
                            } else {
                                theme::SPARK
                            },
                        )),
                    ];
                    if self.compact {
                        cells.push(Cell::from(format!("{}/{}", p.successes, p.attempts)));
                    } else {
                        cells.push(Cell::from(p.attempts.to_string()));
                        cells.push(Cell::from(p.successes.to_string()));
                        cells.push(Cell::from(p.failures.to_string()));
                    }
                    let row = Row::new(cells);
                    if p.running {
                        row.style(theme::RUNNING)
                    } else {
                        row.style(theme::TEXT)
                    }
                }
            });
        let name_w = super::names::SHORT_WIDTH as u16;
        let widths: &[Constraint] = if self.compact {
            &[
                Constraint::Length(2),
                Constraint::Length(name_w),
                Constraint::Length(6),
                Constraint::Length(5),
                Constraint::Length(4),
                Constraint::Length(5),
            ]
        } else {
            &[
                Constraint::Length(2),
                Constraint::Length(name_w),
                Constraint::Length(6),
                Constraint::Length(5),
                Constraint::Length(10),
                Constraint::Length(3),
                Constraint::Length(3),
                Constraint::Length(4),
            ]
        };
        Widget::render(
            Table::new(rows, widths.iter().copied())
                .header(header)
                .column_spacing(1),
            inner,
            buf,
        );
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sparkline_scales_to_the_longest() {
        assert_eq!(sparkline(&[10.0, 20.0, 40.0]), "▃▅█");
        assert_eq!(sparkline(&[]), "");
        assert_eq!(sparkline(&[0.0, 0.0]), "··");
    }
}
