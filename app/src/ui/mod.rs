//! The screen: one module per pane, each a [`Widget`], and [`Console`], which lays them out
//! by [`layout::plan`] (compact under 120x32, three columns from there, the tack statistics
//! from 180x45). The pane that has the keys (Tab) has a highlighted border.

pub mod charts;
pub mod dialogs;
pub mod footer;
pub mod history;
pub mod layout;
pub mod log;
pub mod map;
pub mod names;
pub mod procedures;
pub mod stats;
pub mod status;

use ratatui::buffer::Buffer;
use ratatui::layout::{Constraint, Rect};
use ratatui::widgets::{Block, Borders, Widget};

use crate::state::{App, Overlay};
use crate::theme;
use crate::view_state::Focus;

/// A table's column widths, each a fixed length in cells.
pub(crate) fn lengths(widths: &[u16]) -> Vec<Constraint> {
    widths.iter().copied().map(Constraint::Length).collect()
}

pub use layout::WIDE;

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
    pane_with(title, false)
}

/// A bordered pane block with a title, its border highlighted when it has the keys.
pub fn pane_with(title: &str, focused: bool) -> Block<'_> {
    Block::default()
        .borders(Borders::ALL)
        .border_style(if focused { theme::FOCUS } else { theme::BORDER })
        .title(ratatui::text::Span::styled(
            format!(" {title} "),
            theme::TITLE,
        ))
}

/// The whole console.
#[derive(Debug, Clone, Copy)]
pub struct Console<'a>(pub &'a App);

impl Console<'_> {
    /// Where the panes go at `area`.
    pub fn plan(&self, area: Rect) -> layout::Plan {
        let app = self.0;
        layout::plan(
            area,
            layout::Wishes {
                show_charts: app.show_charts,
                log_focused: app.view.focus == Focus::Log,
                procedures: u16::try_from(app.procedures.len()).unwrap_or(u16::MAX),
            },
        )
    }
}

impl Widget for Console<'_> {
    fn render(self, area: Rect, buf: &mut Buffer) {
        let app = self.0;
        let p = self.plan(area);
        let compact = p.compact;
        status::StatusBar(app).render(p.status, buf);
        procedures::ProcedureList { app, compact }.render(p.procedures, buf);
        history::TackHistory { app, compact }.render(p.history, buf);
        if !p.stats.is_empty() {
            stats::TackStats(app).render(p.stats, buf);
        }
        if !p.map.is_empty() {
            map::MapPane(app).render(p.map, buf);
        }
        if !p.charts.is_empty() {
            charts::Charts(app).render(p.charts, buf);
        }
        log::LogPane(app).render(p.log, buf);
        footer::Footer(app).render(p.footer, buf);
        match app.overlay {
            Overlay::Help => dialogs::Help.render(area, buf),
            Overlay::ConfirmReset => dialogs::ConfirmReset.render(area, buf),
            Overlay::ConfirmRestart => dialogs::ConfirmRestart.render(area, buf),
            Overlay::ConfirmUpload => dialogs::ConfirmUpload(app).render(area, buf),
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
