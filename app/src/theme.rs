//! Every style the console uses, in one place.

use ratatui::style::{Color, Modifier, Style};

use crate::state::{Level, ModeDisplay};

/// Pane borders.
pub const BORDER: Style = Style::new().fg(Color::DarkGray);
/// Pane titles.
pub const TITLE: Style = Style::new().fg(Color::Cyan).add_modifier(Modifier::BOLD);
/// Table headers.
pub const HEADER: Style = Style::new().fg(Color::Yellow).add_modifier(Modifier::BOLD);
/// Plain text.
pub const TEXT: Style = Style::new().fg(Color::Gray);
/// Labels before values.
pub const LABEL: Style = Style::new().fg(Color::DarkGray);
/// Values.
pub const VALUE: Style = Style::new().fg(Color::White);
/// Good news.
pub const GOOD: Style = Style::new().fg(Color::Green);
/// Warnings.
pub const WARN: Style = Style::new().fg(Color::Yellow);
/// Errors and faults.
pub const BAD: Style = Style::new().fg(Color::Red).add_modifier(Modifier::BOLD);
/// The running procedure's row.
pub const RUNNING: Style = Style::new()
    .fg(Color::Black)
    .bg(Color::Green)
    .add_modifier(Modifier::BOLD);
/// The selected row.
pub const SELECTED: Style = Style::new().add_modifier(Modifier::REVERSED);
/// Sparklines.
pub const SPARK: Style = Style::new().fg(Color::Cyan);
/// Key names in help and hints.
pub const KEY: Style = Style::new().fg(Color::Yellow).add_modifier(Modifier::BOLD);
/// Values no longer current (the link is lost): greyed.
pub const STALE: Style = Style::new().fg(Color::DarkGray).add_modifier(Modifier::DIM);
/// Dialog frames.
pub const DIALOG: Style = Style::new().fg(Color::White).bg(Color::Black);

/// Map: track.
pub const MAP_TRACK: Color = Color::DarkGray;
/// Map: marks and acceptance circles.
pub const MAP_MARK: Color = Color::Yellow;
/// Map: the boat.
pub const MAP_BOAT: Color = Color::White;
/// Map: the wind arrow.
pub const MAP_WIND: Color = Color::Cyan;
/// Map: laylines.
pub const MAP_LAYLINE: Color = Color::Magenta;
/// Map: the safety zone.
pub const MAP_ZONE: Color = Color::Green;
/// Map: obstacles.
pub const MAP_OBSTACLE: Color = Color::Red;

/// Chart: heading.
pub const CHART_HEADING: Color = Color::White;
/// Chart: goal heading.
pub const CHART_GOAL: Color = Color::Yellow;
/// Chart: speed.
pub const CHART_SPEED: Color = Color::Green;
/// Chart: apparent wind.
pub const CHART_WIND: Color = Color::Cyan;

/// The big mode badge.
pub fn mode(m: &ModeDisplay) -> Style {
    let bg = match m {
        ModeDisplay::Auto => Color::Green,
        ModeDisplay::ManualRc => Color::Magenta,
        ModeDisplay::ManualConsole => Color::LightRed,
        ModeDisplay::ManualRequested | ModeDisplay::AutoRequested | ModeDisplay::Requested(_) => {
            Color::Yellow
        }
        ModeDisplay::Manual | ModeDisplay::ManualOtherGcs => Color::LightMagenta,
        ModeDisplay::Hold => Color::Blue,
        ModeDisplay::NoLink => Color::Red,
        ModeDisplay::Other(_) => Color::Gray,
    };
    Style::new()
        .fg(Color::Black)
        .bg(bg)
        .add_modifier(Modifier::BOLD)
}

/// A log line.
pub fn level(l: Level) -> Style {
    match l {
        Level::Error => BAD,
        Level::Warning => WARN,
        Level::Info => TEXT,
    }
}
