//! The screen: one module per pane, each a [`Widget`], and [`Console`], which lays them out.
//!
//! At 80x24 (and anything under 120x32) the compact layout shows the status bar, the procedure
//! list, the tack history, the map or the charts (`v`), the log and a key line; with more room the
//! map and the charts are both shown and the panes grow.

pub mod charts;
pub mod dialogs;
pub mod footer;
pub mod history;
pub mod log;
pub mod map;
pub mod procedures;
pub mod status;

use ratatui::buffer::Buffer;
use ratatui::layout::{Constraint, Layout, Rect};
use ratatui::widgets::{Block, Borders, Widget};

use crate::state::{App, Overlay};
use crate::theme;

/// Width and height from which the wide layout is used.
pub const WIDE: (u16, u16) = (120, 32);

/// A true wind as `DDD@S.S` (direction from, speed m/s), `DDD@-` when the boat cannot measure
/// its speed (a vane and no anemometer).
pub fn wind_label(direction: f32, speed: f32) -> String {
    let d = sailing::wrap_360(f64::from(direction));
    if speed.is_finite() {
        format!("{d:03.0}@{speed:.1}")
    } else {
        format!("{d:03.0}@-")
    }
}

/// A bordered pane block with a title.
pub fn pane(title: &str) -> Block<'_> {
    Block::default()
        .borders(Borders::ALL)
        .border_style(theme::BORDER)
        .title(ratatui::text::Span::styled(
            format!(" {title} "),
            theme::TITLE,
        ))
}

/// The whole console.
#[derive(Debug, Clone, Copy)]
pub struct Console<'a>(pub &'a App);

impl Widget for Console<'_> {
    fn render(self, area: Rect, buf: &mut Buffer) {
        let app = self.0;
        let wide = area.width >= WIDE.0 && area.height >= WIDE.1;
        let log_h = if wide { 9 } else { 5 };
        let [status_a, body, log_a, footer_a] = Layout::vertical([
            Constraint::Length(3),
            Constraint::Min(6),
            Constraint::Length(log_h),
            Constraint::Length(1),
        ])
        .areas(area);
        status::StatusBar(app).render(status_a, buf);
        let left_w = if wide {
            body.width * 11 / 20
        } else {
            body.width.min(44).max(body.width / 2)
        };
        let [left, right] =
            Layout::horizontal([Constraint::Length(left_w), Constraint::Min(10)]).areas(body);
        let procs_h =
            (app.procedures.len().max(4) as u16 + 3).min(left.height.saturating_sub(4).max(3));
        let [procs_a, hist_a] =
            Layout::vertical([Constraint::Length(procs_h), Constraint::Min(3)]).areas(left);
        procedures::ProcedureList {
            app,
            compact: !wide,
        }
        .render(procs_a, buf);
        history::TackHistory {
            app,
            compact: !wide,
        }
        .render(hist_a, buf);
        if wide {
            let [map_a, charts_a] =
                Layout::vertical([Constraint::Percentage(60), Constraint::Percentage(40)])
                    .areas(right);
            map::MapPane(app).render(map_a, buf);
            charts::Charts(app).render(charts_a, buf);
        } else if app.show_charts {
            charts::Charts(app).render(right, buf);
        } else {
            map::MapPane(app).render(right, buf);
        }
        log::LogPane(app).render(log_a, buf);
        footer::Footer(app).render(footer_a, buf);
        match app.overlay {
            Overlay::Help => dialogs::Help.render(area, buf),
            Overlay::ConfirmReset => dialogs::ConfirmReset.render(area, buf),
            Overlay::ConfirmRestart => dialogs::ConfirmRestart.render(area, buf),
            Overlay::ConfirmQuit => dialogs::ConfirmQuit(app).render(area, buf),
            Overlay::Params => dialogs::ParamsDialog(app).render(area, buf),
            Overlay::None | Overlay::Goto => {}
        }
    }
}

/// A rectangle of at most `w` x `h` centred in `area`.
pub fn centred(area: Rect, w: u16, h: u16) -> Rect {
    let w = w.min(area.width);
    let h = h.min(area.height);
    Rect {
        x: area.x + (area.width - w) / 2,
        y: area.y + (area.height - h) / 2,
        width: w,
        height: h,
    }
}

#[cfg(test)]
mod wind_label_tests {
    use super::wind_label;

    #[test]
    fn unknown_speed_is_not_shown_as_calm() {
        assert_eq!(wind_label(11.4, 2.04), "011@2.0");
        assert_eq!(wind_label(-10.0, f32::NAN), "350@-");
    }
}
