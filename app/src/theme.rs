//! Every style the console uses, in one place.

use ratatui::style::{Color, Modifier, Style};

use crate::state::{Level, ModeDisplay};

/// Text in colour `c`.
const fn fg(c: Color) -> Style {
    Style::new().fg(c)
}

/// Bold text in colour `c`.
const fn bold(c: Color) -> Style {
    fg(c).add_modifier(Modifier::BOLD)
}

/// Pane borders.
pub const BORDER: Style = fg(Color::DarkGray);
/// The border of the pane that has the keys (Tab).
pub const FOCUS: Style = bold(Color::LightYellow);
/// Pane titles.
pub const TITLE: Style = bold(Color::Cyan);
/// Table headers.
pub const HEADER: Style = bold(Color::Yellow);
/// Plain text.
pub const TEXT: Style = fg(Color::Gray);
/// Labels before values.
pub const LABEL: Style = fg(Color::DarkGray);
/// Values.
pub const VALUE: Style = fg(Color::White);
/// Good news.
pub const GOOD: Style = fg(Color::Green);
/// Warnings.
pub const WARN: Style = fg(Color::Yellow);
/// Errors and faults.
pub const BAD: Style = bold(Color::Red);
/// The running procedure's row.
pub const RUNNING: Style = Style::new()
    .fg(Color::Black)
    .bg(Color::Green)
    .add_modifier(Modifier::BOLD);
/// The selected row.
pub const SELECTED: Style = Style::new().add_modifier(Modifier::REVERSED);
/// Sparklines.
pub const SPARK: Style = fg(Color::Cyan);
/// Key names in help and hints.
pub const KEY: Style = bold(Color::Yellow);
/// Values no longer current (the link is lost): greyed.
pub const STALE: Style = Style::new().fg(Color::DarkGray).add_modifier(Modifier::DIM);
/// Dialog frames.
pub const DIALOG: Style = Style::new().fg(Color::White).bg(Color::Black);

/// Map: track.
pub const MAP_TRACK: Color = Color::DarkGray;
/// Map: marks and acceptance circles.
pub const MAP_MARK: Color = Color::Yellow;
/// Map: the boat's heading line.
pub const MAP_BOAT: Color = Color::LightRed;
/// Map: the boat's marker, an arrow along its heading.
pub const MAP_BOAT_MARK: Style = bold(Color::LightRed);
/// Map: the mark the boat sails to.
pub const MAP_TARGET: Color = Color::LightYellow;
/// Map: a mark's label (its task numbers and name).
pub const MAP_MARK_LABEL: Style = fg(Color::Yellow);
/// Map: the target mark's label.
pub const MAP_TARGET_LABEL: Style = bold(Color::LightYellow);
/// Map: the wind's arrow and label.
pub const MAP_WIND_LABEL: Style = bold(Color::Cyan);
/// Map: the north arrow.
pub const MAP_NORTH: Style = bold(Color::White);
/// Map: the scale bar.
pub const MAP_SCALE: Style = fg(Color::Gray);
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

/// One colour per procedure in the statistics pane and the report's pictures: the terminal's
/// colour and the same as SVG hex, in the order the procedures first appear. No green nor red:
/// those mean success and failure.
pub const SERIES: [(Color, &str); 6] = [
    (Color::Cyan, "#1f9bd1"),
    (Color::LightMagenta, "#c2399a"),
    (Color::LightYellow, "#d4a017"),
    (Color::Blue, "#3b4cc0"),
    (Color::Gray, "#7f7f7f"),
    (Color::Magenta, "#8c2d8c"),
];

/// The colour of the `i`th series.
pub fn series(i: usize) -> (Color, &'static str) {
    SERIES[i % SERIES.len()]
}

/// Report pictures: a successful tack.
pub const SVG_SUCCESS: &str = "#2e9e44";
/// Report pictures: a failed tack.
pub const SVG_FAILURE: &str = "#d9534f";
/// Report pictures: the track between tacks.
pub const SVG_TRACK: &str = "#9a9a9a";
/// Report pictures: axes and text.
pub const SVG_INK: &str = "#333333";
/// Report pictures: grid lines.
pub const SVG_GRID: &str = "#e4e4e4";
