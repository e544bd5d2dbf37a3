//! The bottom line: the rudder (degrees) and sheet (percent out) the console steers with and
//! the steering keys, the `g` prompt, the focused pane's keys (Tab), or the main keys; in a
//! replay, where it is in the log and the replay keys.

use ratatui::buffer::Buffer;
use ratatui::layout::Rect;
use ratatui::text::{Line, Span};
use ratatui::widgets::{Paragraph, Widget};

use crate::replay::REPLAY_KEYS;
use crate::state::{App, Overlay};
use crate::theme;
use crate::ui::history::clock;
use crate::view_state::Focus;
use link::rc::mapping::pulse_fraction;

/// The footer line.
#[derive(Debug, Clone, Copy)]
pub struct Footer<'a>(pub &'a App);

/// A gauge of a pulse between 1000 and 2000 us, `n` characters wide.
pub fn gauge(us: u16, n: usize) -> String {
    let n = n.max(3);
    let f = pulse_fraction(us);
    let at = (f * (n - 1) as f64).round() as usize;
    (0..n)
        .map(|i| {
            if i == at {
                '|'
            } else if i == n / 2 {
                '+'
            } else {
                '-'
            }
        })
        .collect()
}

impl Widget for Footer<'_> {
    fn render(self, area: Rect, buf: &mut Buffer) {
        let app = self.0;
        let line = if let Some(r) = &app.replay {
            let mut spans = vec![
                Span::styled(" REPLAY ", theme::KEY),
                Span::raw(format!(
                    "{} / {}  ",
                    clock(r.elapsed.as_secs_f64()),
                    clock(r.total.as_secs_f64())
                )),
            ];
            for (k, what) in REPLAY_KEYS {
                spans.push(Span::styled(*k, theme::KEY));
                spans.push(Span::styled(format!(" {what}  "), theme::LABEL));
            }
            Line::from(spans)
        } else if app.overlay == Overlay::Goto {
            Line::from(vec![
                Span::styled(" jump to task: ", theme::KEY),
                Span::raw("type a digit (Esc cancels)"),
            ])
        } else if app.console_steers() {
            // In a sailor's units, the steering keys beside them.
            let (rudder_us, sheet_us) = app.pulses();
            let deg = app.steering.rudder_deg;
            let side = if deg > 0.0 {
                "stbd"
            } else if deg < 0.0 {
                "port"
            } else {
                ""
            };
            // The gauges only where the keys still fit beside them.
            let gauges = area.width >= 100;
            let g = |us, n| {
                if gauges {
                    format!("[{}] ", gauge(us, n))
                } else {
                    String::new()
                }
            };
            let mut spans = vec![
                Span::styled(" RUDDER ", theme::KEY),
                Span::raw(format!(
                    "{}{:>2.0}\u{b0}{side:<4}",
                    g(rudder_us, 11),
                    deg.abs()
                )),
                Span::styled(" SHEET ", theme::KEY),
                Span::raw(format!(
                    "{}{:>3.0}% out ",
                    g(sheet_us, 9),
                    app.steering.sheet_pct()
                )),
            ];
            for (k, what) in [
                ("h l", "\u{b1}5\u{b0}"),
                ("k j", "\u{b1}10%"),
                ("c", "ctr"),
                ("m", "back"),
                ("q", "quit"),
            ] {
                spans.push(Span::styled(format!(" {k}"), theme::KEY));
                spans.push(Span::styled(format!(" {what}"), theme::LABEL));
            }
            Line::from(spans)
        } else {
            let keys: &[(&str, &str)] = match app.view.focus {
                Focus::Map => &[
                    ("MAP", ""),
                    ("\u{2190}\u{2193}\u{2191}\u{2192} hjkl", "pan"),
                    ("+ -", "zoom"),
                    ("f", "follow"),
                    ("0", "fit"),
                    ("Tab", "messages"),
                    ("Esc", "back"),
                ],
                Focus::Log => &[
                    ("MESSAGES", ""),
                    ("\u{2191}\u{2193}", "scroll"),
                    ("PgUp PgDn", "page"),
                    ("Home End", "ends"),
                    ("s", "filter"),
                    ("Esc", "back"),
                ],
                Focus::None => &[
                    ("m", "take over"),
                    ("t", "tack"),
                    ("g", "task"),
                    ("p", "params"),
                    ("R", "reset"),
                    ("Tab", "map/msgs"),
                    ("?", "keys"),
                    ("q", "quit"),
                ],
            };
            let mut spans = vec![Span::raw(" ")];
            for (k, what) in keys {
                spans.push(Span::styled(*k, theme::KEY));
                spans.push(Span::styled(format!(" {what}  "), theme::LABEL));
            }
            Line::from(spans)
        };
        Paragraph::new(line).render(area, buf);
    }
}
