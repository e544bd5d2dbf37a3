//! The tack history, newest first: time, procedure, result, duration, the wind at that moment.

use ratatui::buffer::Buffer;
use ratatui::layout::{Constraint, Rect};
use ratatui::text::{Line, Span};
use ratatui::widgets::{Paragraph, Row, Table, Widget};

use link::dialect::TackEventKind;

use crate::state::{App, kind_name};
use crate::theme;

/// The tack history pane.
#[derive(Debug, Clone, Copy)]
pub struct TackHistory<'a> {
    /// The state.
    pub app: &'a App,
    /// Narrow columns.
    pub compact: bool,
}

/// Boat time as h:mm:ss or mm:ss.
pub fn clock(s: f64) -> String {
    let s = s.max(0.0) as u64;
    if s >= 3600 {
        format!("{}:{:02}:{:02}", s / 3600, s / 60 % 60, s % 60)
    } else {
        format!("{:02}:{:02}", s / 60, s % 60)
    }
}

impl TackHistory<'_> {
    /// The procedure column's width: the short names' when compact, the longest name's else.
    fn name_width(&self) -> usize {
        if self.compact {
            super::names::SHORT_WIDTH
        } else {
            23
        }
    }
}

impl Widget for TackHistory<'_> {
    fn render(self, area: Rect, buf: &mut Buffer) {
        let block = super::pane("Tack history");
        let inner = block.inner(area);
        block.render(area, buf);
        if self.app.history.is_empty() {
            Paragraph::new(Line::from(Span::styled("no tack yet", theme::LABEL)))
                .render(inner, buf);
            return;
        }
        let header = Row::new(["time", "procedure", "result", "dur", "wind"]).style(theme::HEADER);
        let n = usize::from(inner.height.saturating_sub(1));
        let rows = self.app.history.iter().rev().take(n).map(|r| {
            let style = match r.kind {
                TackEventKind::Succeeded | TackEventKind::Completed => theme::GOOD,
                TackEventKind::Failed | TackEventKind::InIrons => theme::BAD,
                TackEventKind::Abandoned => theme::WARN,
                TackEventKind::Started => theme::TEXT,
            };
            let wind = r
                .wind
                .map_or("--".into(), |(d, s)| crate::ui::wind_label(d, s));
            let name = if self.compact || r.procedure.len() > self.name_width() {
                super::names::short(&r.procedure)
            } else {
                r.procedure.clone()
            };
            Row::new(vec![
                clock(r.time_s),
                name,
                kind_name(r.kind).to_owned(),
                format!("{:.1}", r.duration),
                wind,
            ])
            .style(style)
        });
        let name_w = self.name_width() as u16;
        let widths = [
            Constraint::Length(5),
            Constraint::Length(name_w),
            Constraint::Length(9),
            Constraint::Length(5),
            Constraint::Length(7),
        ];
        Widget::render(
            Table::new(rows, widths).header(header).column_spacing(1),
            inner,
            buf,
        );
    }
}
