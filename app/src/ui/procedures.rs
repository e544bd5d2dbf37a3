//! The procedure list in the selector's current order (the lowest weight is tried first, the
//! title says so, with the attempt timeout in force): weight (`untried`, `explore` for an
//! untried procedure drawn to be explored), mean, the last times as a sparkline, attempts /
//! successes / failures (compact: successes out of attempts); the running one marked with its
//! time counting up before its last times. Names are the short ones of [`super::names`].
//! Greyed while the link is lost.

use ratatui::buffer::Buffer;
use ratatui::layout::Rect;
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

/// Below this weight an untried procedure was drawn to be explored: no real tack is this
/// quick, and the paper's selector draws an explored procedure's weight from [0, 0.1) s.
pub const EXPLORE_WEIGHT_S: f32 = 1.0;

/// A procedure's weight as the list shows it: `explore` (the selector drew it to be explored:
/// the boat says so, or, from a boat that does not, an untried one weighing under
/// [`EXPLORE_WEIGHT_S`]), `untried` (never attempted, not drawn), `--` (attempted, not ranked
/// yet: every weight is 0 before the first order), else the weight.
pub fn weight_label(p: &link::dialect::Procedure, says_explored: bool) -> String {
    let untried = p.attempts == 0 && p.last_times.is_empty();
    let drawn = if says_explored {
        p.explored
    } else {
        untried && p.weight > 0.0 && p.weight < EXPLORE_WEIGHT_S
    };
    if drawn {
        "explore".into()
    } else if untried {
        "untried".into()
    } else if p.weight == 0.0 {
        "--".into()
    } else {
        num(p.weight)
    }
}

impl Widget for ProcedureList<'_> {
    fn render(self, area: Rect, buf: &mut Buffer) {
        let timeout = self
            .app
            .boat
            .sailing
            .map(|s| s.selector_timeout)
            .filter(|t| t.is_finite());
        let configured = self
            .app
            .params
            .entries
            .iter()
            .find(|e| e.name == contract::params::TACK_TIMEOUT.name)
            .map(|e| e.value);
        let strategy = self
            .app
            .boat
            .sailing
            .and_then(|s| crate::state::strategy_name(s.strategy));
        let mut title = match (self.compact, strategy) {
            (true, Some(s)) => format!("Procedures, {s}, lowest first"),
            (true, None) => "Procedures, lowest first".to_owned(),
            (false, Some(s)) => format!("Procedures ({s}): lowest weight tried first"),
            (false, None) => "Procedures: lowest weight tried first".to_owned(),
        };
        if let Some(t) = timeout {
            title.push_str(&format!(" \u{b7} timeout {t:.0}s"));
            if let Some(c) = configured.filter(|c| (c - t).abs() >= 0.5) {
                title.push_str(&format!(" (TACK_TIMEOUT {c:.0})"));
            }
        }
        let block = super::pane(&title);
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
        let spark_w: u16 = if self.compact { 8 } else { 11 };
        let rows = self
            .app
            .procedures
            .iter()
            .enumerate()
            .map(|(i, p)| match p {
                None => Row::new(vec![Cell::from(format!("{}", i + 1)), Cell::from("?")]),
                Some(p) => {
                    let name = super::names::short(&p.name);
                    let last = &p.last_times[..];
                    let mark = if p.running { "▶" } else { " " };
                    let timer = if p.running {
                        self.app
                            .attempt_elapsed()
                            .map(|a| format!("{:.0}s ", a.as_secs_f64().floor()))
                    } else {
                        None
                    }
                    .unwrap_or_default();
                    // As many of the last times as fit beside the timer.
                    let n = usize::from(spark_w).saturating_sub(timer.chars().count());
                    let last = &last[last.len().saturating_sub(n)..];
                    let mut cells = vec![
                        Cell::from(format!("{mark}{}", i + 1)),
                        Cell::from(name),
                        Cell::from(weight_label(p, strategy.is_some())),
                        Cell::from(num(p.mean)),
                        Cell::from(Span::styled(
                            format!("{timer}{}", sparkline(last)),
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
                    if self.app.stale_age().is_some() {
                        row.style(theme::STALE)
                    } else if p.running {
                        row.style(theme::RUNNING)
                    } else {
                        row.style(theme::TEXT)
                    }
                }
            });
        let name_w = super::names::SHORT_WIDTH as u16;
        let widths: &[u16] = if self.compact {
            &[2, name_w, 7, 5, spark_w, 5]
        } else {
            &[2, name_w, 7, 5, spark_w, 3, 3, 4]
        };
        Widget::render(
            Table::new(rows, super::lengths(widths))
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

    #[test]
    fn untried_and_explored_are_named_not_zero() {
        let p = |weight, attempts: u16, times: Vec<f32>| link::dialect::Procedure {
            weight,
            attempts,
            last_times: times,
            ..link::dialect::Procedure::default()
        };
        assert_eq!(weight_label(&p(0.0, 0, vec![]), false), "untried");
        assert_eq!(weight_label(&p(30.02, 0, vec![]), false), "untried");
        assert_eq!(weight_label(&p(0.04, 0, vec![]), false), "explore");
        assert_eq!(weight_label(&p(0.0, 3, vec![12.0]), false), "--");
        assert_eq!(weight_label(&p(12.5, 3, vec![12.0]), false), "12.5");
        // A boat that says which are explored is taken at its word.
        assert_eq!(weight_label(&p(0.04, 0, vec![]), true), "untried");
        let explored = link::dialect::Procedure {
            explored: true,
            ..p(14.0, 2, vec![12.0])
        };
        assert_eq!(weight_label(&explored, true), "explore");
    }
}
