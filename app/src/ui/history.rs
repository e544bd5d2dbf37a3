//! The tack history, newest first: time, procedure, result, duration, the wind at that moment.

use ratatui::buffer::Buffer;
use ratatui::layout::Rect;
use ratatui::text::{Line, Span};
use ratatui::widgets::{Paragraph, Row, Widget};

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

impl Widget for TackHistory<'_> {
    fn render(self, area: Rect, buf: &mut Buffer) {
        let inner = super::draw_pane("Tack history", area, buf);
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
            let name = if self.compact {
                r.procedure.chars().take(12).collect()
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
        let name_w = if self.compact { 12 } else { 23 };
        Widget::render(
            super::table(rows, &[5, name_w, 9, 5, 7], header),
            inner,
            buf,
        );
    }
}
