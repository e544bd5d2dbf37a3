//! The tack history, newest first: time, the attempt's number within its manoeuvre (attempts
//! grouped by the order they were tried), procedure, result, duration, the tack it goes to,
//! who ordered it (operator or navigation as the boat says; `?` or the guess `op?` from a boat
//! that does not), the wind at that moment; the boat's earlier boots
//! below a line.

use ratatui::buffer::Buffer;
use ratatui::layout::Rect;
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

/// The widest procedure name of the helm's (`TackIncreaseAngleToWind`).
const FULL_WIDTH: usize = 23;
/// The other columns of the wide table with their spacing: time, #, result, dur, to, by, wind.
const WIDE_OTHERS: usize = 5 + 1 + 9 + 4 + 4 + 8 + 7 + 7;

impl TackHistory<'_> {
    /// The procedure column's width in `inner_w` columns: the full names' when they fit, the
    /// short names' ([`super::names`]) else; never a name cut.
    fn name_width(&self, inner_w: u16) -> usize {
        if !self.compact && usize::from(inner_w) >= WIDE_OTHERS + FULL_WIDTH {
            FULL_WIDTH
        } else {
            super::names::SHORT_WIDTH
        }
    }
}

/// The tack a manoeuvre goes to, short: `port`, `stbd`.
fn to_tack(t: Option<sailing::Tack>) -> &'static str {
    match t {
        Some(sailing::Tack::Port) => "port",
        Some(sailing::Tack::Starboard) => "stbd",
        None => "-",
    }
}

impl Widget for TackHistory<'_> {
    fn render(self, area: Rect, buf: &mut Buffer) {
        let block = super::pane(if self.compact {
            "Tacks, newest first"
        } else {
            "Tack history (newest first, attempts by order)"
        });
        let inner = block.inner(area);
        block.render(area, buf);
        if self.app.history.is_empty() {
            Paragraph::new(Line::from(Span::styled("no tack yet", theme::LABEL)))
                .render(inner, buf);
            return;
        }
        let header = Row::new([
            "time",
            "#",
            "procedure",
            "result",
            "dur",
            "to",
            "by",
            "wind",
        ])
        .style(theme::HEADER);
        let header = if self.compact {
            Row::new(["time", "#", "proc", "result", "dur", "to", "by"]).style(theme::HEADER)
        } else {
            header
        };
        let n = usize::from(inner.height.saturating_sub(1));
        let name_w = self.name_width(inner.width);
        let stale = self.app.stale_age().is_some();
        let mut rows = Vec::with_capacity(n);
        let mut newer_boot: Option<u32> = None;
        for r in self.app.history.iter().rev() {
            if rows.len() >= n {
                break;
            }
            // Earlier boots of the boat are kept, below a line: their times restart.
            if newer_boot.is_some_and(|b| b != r.boot) {
                rows.push(Row::new(["", "", "-- boat restarted --"]).style(theme::BAD));
                if rows.len() >= n {
                    break;
                }
            }
            newer_boot = Some(r.boot);
            let style = if stale {
                theme::STALE
            } else {
                match r.kind {
                    TackEventKind::Succeeded | TackEventKind::Completed => theme::GOOD,
                    TackEventKind::Failed | TackEventKind::InIrons => theme::BAD,
                    TackEventKind::Abandoned => theme::WARN,
                    TackEventKind::Started => theme::TEXT,
                }
            };
            let wind = r
                .wind
                .filter(|(d, _)| d.is_finite())
                .map_or("--".into(), |(d, s)| crate::ui::wind_label(d, s));
            let whole = r.kind == TackEventKind::Completed || r.procedure.is_empty();
            let name = if whole {
                // The whole manoeuvre: how many attempts it took.
                format!("whole, {} att", r.attempt)
            } else if r.procedure.len() > name_w {
                super::names::short(&r.procedure)
            } else {
                r.procedure.clone()
            };
            let attempt = if whole {
                String::new()
            } else {
                r.attempt.to_string()
            };
            let dur = if r.kind == TackEventKind::Started {
                String::new()
            } else {
                crate::target::number(f64::from(r.duration), 1)
            };
            let by = match (self.compact, r.origin) {
                (true, crate::state::TackOrigin::Operator) => "op",
                _ => r.origin.label(),
            };
            let mut cells = vec![
                clock(r.time_s),
                attempt,
                name,
                kind_name(r.kind).to_owned(),
                dur,
                to_tack(r.tack).to_owned(),
                by.to_owned(),
            ];
            // Narrow: the wind is the column left out.
            if !self.compact {
                cells.push(wind);
            }
            rows.push(Row::new(cells).style(style));
        }
        let name_w = name_w as u16;
        let by_w = if self.compact { 3 } else { 8 };
        let mut widths = vec![5, 1, name_w, 9, 4, 4, by_w];
        if !self.compact {
            widths.push(7);
        }
        Widget::render(
            Table::new(rows, super::lengths(&widths))
                .header(header)
                .column_spacing(1),
            inner,
            buf,
        );
    }
}
