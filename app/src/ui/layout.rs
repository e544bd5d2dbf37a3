//! Where each pane goes, as a pure function of the terminal's size and the view, so it is
//! tested at every size without drawing.
//!
//! - **Compact** (under [`WIDE`]): the status bar, the procedures over the tack history on the
//!   left, the map or the charts (`v`) on the right, the messages and the key line; the message
//!   pane takes half the screen while it has the keys (Tab).
//! - **Wide** (from 120x32): three columns, the procedures and history, the map, the charts;
//!   the map takes the width left over, the charts and the left column a fixed share of it.
//! - **Wide and tall** (from [`ROOMY`], e.g. 200x55): the left column also shows the tack
//!   statistics (times against wind per procedure, success rates).
//!
//! Below 80x24 the same compact plan shrinks: panes get smaller or empty, nothing overlaps and
//! nothing panics, down to 1x1.

use ratatui::layout::{Constraint, Layout, Rect};

/// Width and height from which the wide layout is used.
pub const WIDE: (u16, u16) = (120, 32);
/// Width and height from which the tack statistics pane is shown.
pub const ROOMY: (u16, u16) = (180, 45);
/// Width of the left column (procedures, history) in the compact layout.
pub const COMPACT_LEFT: u16 = 46;
/// Width of the left column in the wide layout.
pub const WIDE_LEFT: u16 = 60;
/// The charts column's share of what the left column leaves, percent.
pub const CHARTS_SHARE: u16 = 45;
/// Height of the message pane without the focus: compact, wide, tall (from [`ROOMY`]).
pub const LOG_HEIGHTS: [u16; 3] = [6, 8, 10];

/// The view's wishes that change the plan.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Wishes {
    /// Compact layout: the charts instead of the map.
    pub show_charts: bool,
    /// The message pane has the keys (it grows).
    pub log_focused: bool,
    /// Procedures to list.
    pub procedures: u16,
}

/// Where each pane goes; an empty rectangle is a pane not shown.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Plan {
    /// The compact layout (short columns).
    pub compact: bool,
    /// The status bar.
    pub status: Rect,
    /// The procedure list.
    pub procedures: Rect,
    /// The tack history.
    pub history: Rect,
    /// The tack statistics (times against wind, success rates).
    pub stats: Rect,
    /// The map.
    pub map: Rect,
    /// The charts.
    pub charts: Rect,
    /// The messages.
    pub log: Rect,
    /// The key line.
    pub footer: Rect,
}

impl Plan {
    /// Every pane shown, by name, for tests and snapshots.
    pub fn panes(&self) -> Vec<(&'static str, Rect)> {
        [
            ("status", self.status),
            ("procedures", self.procedures),
            ("history", self.history),
            ("stats", self.stats),
            ("map", self.map),
            ("charts", self.charts),
            ("log", self.log),
            ("footer", self.footer),
        ]
        .into_iter()
        .filter(|(_, r)| !r.is_empty())
        .collect()
    }
}

/// The plan for `area`.
pub fn plan(area: Rect, w: Wishes) -> Plan {
    let wide = area.width >= WIDE.0 && area.height >= WIDE.1;
    let roomy = area.width >= ROOMY.0 && area.height >= ROOMY.1;
    let log_h = match (wide, roomy) {
        (_, true) => LOG_HEIGHTS[2],
        (true, false) => LOG_HEIGHTS[1],
        _ => LOG_HEIGHTS[0],
    };
    let log_h = if w.log_focused {
        log_h.max(area.height.saturating_sub(4) / 2)
    } else {
        log_h
    };
    let [status, body, log, footer] = Layout::vertical([
        Constraint::Length(3),
        Constraint::Min(3),
        Constraint::Length(log_h),
        Constraint::Length(1),
    ])
    .areas(area);
    let mut p = Plan {
        compact: !wide,
        status,
        log,
        footer,
        ..Plan::default()
    };
    let left_w = if wide {
        WIDE_LEFT
    } else {
        COMPACT_LEFT.min(body.width * 3 / 5)
    };
    let [left, right] =
        Layout::horizontal([Constraint::Length(left_w), Constraint::Min(0)]).areas(body);
    let procs_h = (w.procedures.max(4) + 3).min(left.height / 2).max(3);
    let stats_h = if roomy { left.height * 2 / 5 } else { 0 };
    [p.procedures, p.history, p.stats] = Layout::vertical([
        Constraint::Length(procs_h),
        Constraint::Min(0),
        Constraint::Length(stats_h),
    ])
    .areas(left);
    if wide {
        let charts_w = right.width * CHARTS_SHARE / 100;
        [p.map, p.charts] =
            Layout::horizontal([Constraint::Min(0), Constraint::Length(charts_w)]).areas(right);
    } else if w.show_charts {
        p.charts = right;
    } else {
        p.map = right;
    }
    p
}

#[cfg(test)]
mod tests {
    use super::*;

    fn wishes() -> Wishes {
        Wishes {
            procedures: 4,
            ..Wishes::default()
        }
    }

    #[test]
    fn panes_never_overlap_nor_leave_the_screen() {
        for width in (1..=260).step_by(7) {
            for height in (1..=80).step_by(3) {
                let area = Rect::new(0, 0, width, height);
                for log_focused in [false, true] {
                    let p = plan(
                        area,
                        Wishes {
                            log_focused,
                            ..wishes()
                        },
                    );
                    let panes = p.panes();
                    for (i, (a, ra)) in panes.iter().enumerate() {
                        assert_eq!(ra.intersection(area), *ra, "{a} at {width}x{height}");
                        for (b, rb) in &panes[i + 1..] {
                            assert!(!ra.intersects(*rb), "{a} and {b} at {width}x{height}");
                        }
                    }
                }
            }
        }
    }

    #[test]
    fn wide_terminals_share_the_width() {
        // The fault: at 200x55 the left panes took 55 % of the width and stayed mostly empty.
        let p = plan(Rect::new(0, 0, 200, 55), wishes());
        assert!(p.procedures.width <= 60, "{:?}", p.procedures);
        assert!(p.map.width >= 70 && p.charts.width >= 55, "{p:?}");
        assert!(p.map.width >= 70 && p.charts.width >= 55, "{p:?}");
        assert!(!p.stats.is_empty(), "the statistics fill the left column");
        let p = plan(Rect::new(0, 0, 120, 32), wishes());
        assert!(!p.map.is_empty() && !p.charts.is_empty());
        assert!(p.charts.height >= 18, "three charts fit: {:?}", p.charts);
    }

    #[test]
    fn the_focused_log_grows() {
        let a = Rect::new(0, 0, 80, 24);
        let normal = plan(a, wishes());
        let focused = plan(
            a,
            Wishes {
                log_focused: true,
                ..wishes()
            },
        );
        assert_eq!(normal.log.height, LOG_HEIGHTS[0]);
        assert!(focused.log.height >= 10, "{:?}", focused.log);
    }
}
