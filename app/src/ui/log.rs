//! The message log: events and faults, newest at the bottom.

use ratatui::buffer::Buffer;
use ratatui::layout::Rect;
use ratatui::text::{Line, Span};
use ratatui::widgets::{Paragraph, Widget};

use crate::state::App;
use crate::theme;

/// The log pane.
#[derive(Debug, Clone, Copy)]
pub struct LogPane<'a>(pub &'a App);

impl Widget for LogPane<'_> {
    fn render(self, area: Rect, buf: &mut Buffer) {
        let inner = super::draw_pane("Log", area, buf);
        let n = usize::from(inner.height);
        let log = &self.0.log;
        let lines: Vec<Line> = log
            .iter()
            .skip(log.len().saturating_sub(n))
            .map(|l| {
                Line::from(vec![
                    Span::styled(
                        format!("{} ", super::history::clock(l.at.as_secs_f64())),
                        theme::LABEL,
                    ),
                    Span::styled(l.text.clone(), theme::level(l.level)),
                ])
            })
            .collect();
        Paragraph::new(lines).render(inner, buf);
    }
}
