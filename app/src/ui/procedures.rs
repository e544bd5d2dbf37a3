//! The procedure list in the selector's current order: weight, mean, the last times as a
//! sparkline, attempts / successes / failures; the running one marked.

use ratatui::buffer::Buffer;
use ratatui::layout::Rect;
use ratatui::text::{Line, Span};
use ratatui::widgets::{Cell, Paragraph, Row, Widget};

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

fn short(name: &str) -> String {
    match name {
        "BasicTack" => "Basic".into(),
        "TackSheetOut" => "SheetOut".into(),
        "TackIncreaseAngleToWind" => "IncAngle".into(),
        "BasicJibe" => "Jibe".into(),
        n => n.chars().take(10).collect(),
    }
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
        let inner = super::draw_pane("Procedures (selector order)", area, buf);
        if self.app.procedures.is_empty() {
            Paragraph::new(Line::from(Span::styled(
                "waiting for WINDWARD_PROCEDURE",
                theme::LABEL,
            )))
            .render(inner, buf);
            return;
        }
        let header = Row::new([
            "",
            "procedure",
            "weight",
            "mean",
            "last times",
            "att",
            "ok",
            "fail",
        ])
        .style(theme::HEADER);
        let rows = self
            .app
            .procedures
            .iter()
            .enumerate()
            .map(|(i, p)| match p {
                None => Row::new(vec![Cell::from(format!("{}", i + 1)), Cell::from("?")]),
                Some(p) => {
                    let name = if self.compact {
                        short(&p.name)
                    } else {
                        p.name.clone()
                    };
                    let mark = if p.running { "▶" } else { " " };
                    let row = Row::new(vec![
                        Cell::from(format!("{mark}{}", i + 1)),
                        Cell::from(name),
                        Cell::from(num(p.weight)),
                        Cell::from(num(p.mean)),
                        Cell::from(Span::styled(
                            sparkline(&p.last_times),
                            if p.running {
                                theme::RUNNING
                            } else {
                                theme::SPARK
                            },
                        )),
                        Cell::from(p.attempts.to_string()),
                        Cell::from(p.successes.to_string()),
                        Cell::from(p.failures.to_string()),
                    ]);
                    if p.running {
                        row.style(theme::RUNNING)
                    } else {
                        row.style(theme::TEXT)
                    }
                }
            });
        let name_w = if self.compact { 8 } else { 23 };
        Widget::render(
            super::table(rows, &[2, name_w, 6, 5, 10, 3, 3, 4], header),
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
