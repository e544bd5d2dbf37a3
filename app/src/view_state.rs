//! How the screen is looked at, not what it shows: the map's zoom, pan and follow, which pane
//! has the keys, the message pane's scroll position and severity filter. Purely visual: nothing
//! here is sent to the boat, and the telemetry never changes it.

use crate::action::InputMode;
use crate::ring::Ring;
use crate::state::{Level, LogLine};

/// Zoom steps in (each halves the span shown).
pub const ZOOM_IN_MAX: i8 = 6;
/// Zoom steps out (each doubles the span shown).
pub const ZOOM_OUT_MAX: i8 = 3;
/// One pan step, as a fraction of the span shown.
pub const PAN_STEP: f64 = 0.25;
/// Messages moved by one page of the message pane.
pub const LOG_PAGE: usize = 5;

/// The pane that has the keys (arrows and hjkl pan the map or scroll the messages).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Focus {
    /// No pane: the keys steer and command the boat.
    #[default]
    None,
    /// The map: arrows and hjkl pan, + and - zoom, f follows, 0 fits.
    Map,
    /// The messages: arrows and jk scroll, PageUp / PageDown page, s filters.
    Log,
}

/// Which messages the message pane shows.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum LogFilter {
    /// Every message.
    #[default]
    All,
    /// Warnings and errors.
    Warnings,
    /// Errors only.
    Errors,
}

impl LogFilter {
    /// Whether a message of this level is shown.
    pub fn admits(self, level: Level) -> bool {
        match self {
            Self::All => true,
            Self::Warnings => level <= Level::Warning,
            Self::Errors => level == Level::Error,
        }
    }

    /// The next filter (`s`): all, warnings and errors, errors, all.
    pub fn next(self) -> Self {
        match self {
            Self::All => Self::Warnings,
            Self::Warnings => Self::Errors,
            Self::Errors => Self::All,
        }
    }

    /// What the pane's title says, None when every message is shown.
    pub fn label(self) -> Option<&'static str> {
        match self {
            Self::All => None,
            Self::Warnings => Some("warnings+"),
            Self::Errors => Some("errors"),
        }
    }
}

/// A change of the view.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ViewAction {
    /// Give the keys to the next pane (none, map, messages, none).
    CycleFocus,
    /// Give the keys back to the console.
    Unfocus,
    /// Zoom the map in one step.
    ZoomIn,
    /// Zoom the map out one step.
    ZoomOut,
    /// Move the map's view one step east (+1) / west (-1) and north (+1) / south (-1).
    Pan {
        /// East steps.
        east: i8,
        /// North steps.
        north: i8,
    },
    /// Keep the boat in the middle of the map, or stop.
    ToggleFollow,
    /// Back to the whole mission, unzoomed, not following.
    FitMap,
    /// Scroll the messages by this many towards older (+) or newer (-).
    Scroll(i16),
    /// Scroll the messages one page older (+1) or newer (-1).
    Page(i8),
    /// The oldest message.
    Oldest,
    /// The newest message (and follow new ones).
    Newest,
    /// The next severity filter.
    CycleFilter,
}

/// The view's state.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ViewState {
    /// The pane with the keys.
    pub focus: Focus,
    /// Zoom steps: positive in (2^zoom times closer), negative out.
    pub zoom: i8,
    /// Pan of the map's centre from the fitted view's, (east, north), in fitted spans.
    pub pan: (f64, f64),
    /// The map centres on the boat.
    pub follow: bool,
    /// Messages hidden below the pane (0: the newest is shown at the bottom).
    pub log_scroll: usize,
    /// Which messages are shown.
    pub log_filter: LogFilter,
}

impl ViewState {
    /// The map's magnification against the fitted view.
    pub fn magnification(&self) -> f64 {
        2f64.powi(i32::from(self.zoom))
    }

    /// The key map to use when no dialog is open: the focused pane's, except while the console
    /// steers (then the arrows steer, whatever has the focus).
    pub fn input_mode(&self, steering: bool) -> InputMode {
        match self.focus {
            _ if steering => InputMode::Normal,
            Focus::None => InputMode::Normal,
            Focus::Map => InputMode::Map,
            Focus::Log => InputMode::Log,
        }
    }

    /// Applies a view action; `log` is the message log, for the scroll's limit.
    pub fn apply(&mut self, action: ViewAction, log: &Ring<LogLine>) {
        let shown = log
            .iter()
            .filter(|l| self.log_filter.admits(l.level))
            .count();
        let max_scroll = shown.saturating_sub(1);
        match action {
            ViewAction::CycleFocus => {
                self.focus = match self.focus {
                    Focus::None => Focus::Map,
                    Focus::Map => Focus::Log,
                    Focus::Log => Focus::None,
                }
            }
            ViewAction::Unfocus => self.focus = Focus::None,
            ViewAction::ZoomIn => self.zoom = (self.zoom + 1).min(ZOOM_IN_MAX),
            ViewAction::ZoomOut => self.zoom = (self.zoom - 1).max(-ZOOM_OUT_MAX),
            ViewAction::Pan { east, north } => {
                let step = PAN_STEP / self.magnification();
                self.pan.0 += f64::from(east) * step;
                self.pan.1 += f64::from(north) * step;
                self.follow = false;
            }
            ViewAction::ToggleFollow => {
                self.follow = !self.follow;
                self.pan = (0.0, 0.0);
            }
            ViewAction::FitMap => {
                self.zoom = 0;
                self.pan = (0.0, 0.0);
                self.follow = false;
            }
            ViewAction::Scroll(n) => {
                let s = self.log_scroll as i64 + i64::from(n);
                self.log_scroll = s.clamp(0, max_scroll as i64) as usize;
            }
            ViewAction::Page(n) => {
                let s = self.log_scroll as i64 + i64::from(n) * LOG_PAGE as i64;
                self.log_scroll = s.clamp(0, max_scroll as i64) as usize;
            }
            ViewAction::Oldest => self.log_scroll = max_scroll,
            ViewAction::Newest => self.log_scroll = 0,
            ViewAction::CycleFilter => {
                self.log_filter = self.log_filter.next();
                self.log_scroll = 0;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use std::time::Duration;

    use super::*;

    fn log(levels: &[Level]) -> Ring<LogLine> {
        let mut r = Ring::new(50);
        for (i, &level) in levels.iter().enumerate() {
            r.push(LogLine {
                at: Duration::from_secs(i as u64),
                level,
                text: format!("m{i}"),
            });
        }
        r
    }

    #[test]
    fn scrolling_stops_at_the_oldest_and_the_newest() {
        let l = log(&[Level::Info; 12]);
        let mut v = ViewState::default();
        v.apply(ViewAction::Page(1), &l);
        assert_eq!(v.log_scroll, LOG_PAGE);
        v.apply(ViewAction::Page(5), &l);
        assert_eq!(v.log_scroll, 11);
        v.apply(ViewAction::Scroll(-3), &l);
        assert_eq!(v.log_scroll, 8);
        v.apply(ViewAction::Scroll(-30), &l);
        assert_eq!(v.log_scroll, 0);
        v.apply(ViewAction::Oldest, &l);
        assert_eq!(v.log_scroll, 11);
        v.apply(ViewAction::Newest, &l);
        assert_eq!(v.log_scroll, 0);
    }

    #[test]
    fn the_filter_limits_the_scroll_to_what_it_shows() {
        let l = log(&[Level::Info, Level::Warning, Level::Error, Level::Info]);
        let mut v = ViewState::default();
        v.apply(ViewAction::CycleFilter, &l);
        assert_eq!(v.log_filter, LogFilter::Warnings);
        v.apply(ViewAction::Oldest, &l);
        assert_eq!(v.log_scroll, 1);
        v.apply(ViewAction::CycleFilter, &l);
        assert_eq!((v.log_filter, v.log_scroll), (LogFilter::Errors, 0));
        assert!(!v.log_filter.admits(Level::Warning));
        v.apply(ViewAction::CycleFilter, &l);
        assert_eq!(v.log_filter, LogFilter::All);
    }

    #[test]
    fn zoom_is_bounded_and_panning_stops_following() {
        let l = log(&[]);
        let mut v = ViewState {
            follow: true,
            ..ViewState::default()
        };
        for _ in 0..20 {
            v.apply(ViewAction::ZoomIn, &l);
        }
        assert_eq!(v.zoom, ZOOM_IN_MAX);
        for _ in 0..20 {
            v.apply(ViewAction::ZoomOut, &l);
        }
        assert_eq!(v.zoom, -ZOOM_OUT_MAX);
        v.apply(ViewAction::Pan { east: 1, north: -1 }, &l);
        assert!(!v.follow);
        assert!(v.pan.0 > 0.0 && v.pan.1 < 0.0);
        v.apply(ViewAction::FitMap, &l);
        assert_eq!((v.zoom, v.pan, v.follow), (0, (0.0, 0.0), false));
    }

    #[test]
    fn focus_cycles_and_steering_keeps_the_arrows() {
        let l = log(&[]);
        let mut v = ViewState::default();
        v.apply(ViewAction::CycleFocus, &l);
        assert_eq!(v.input_mode(false), InputMode::Map);
        assert_eq!(v.input_mode(true), InputMode::Normal);
        v.apply(ViewAction::CycleFocus, &l);
        assert_eq!(v.input_mode(false), InputMode::Log);
        v.apply(ViewAction::CycleFocus, &l);
        assert_eq!(v.input_mode(false), InputMode::Normal);
    }
}
