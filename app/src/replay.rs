//! `windward replay FILE.tlog`: a flight log played back through the same [`App`] state and
//! panes as a live session, with no link (nothing is ever sent: the key map has no commands).
//!
//! Time-driven: a replay clock (Unix time, µs) advances with the wall clock times the speed
//! (x1, x10, x60), and every frame whose timestamp the clock has passed is applied. Seeking
//! forward applies the frames in between; seeking backward rebuilds the state from the start
//! of the log up to the target. Keys map to [`ReplayAction`]s by a pure function
//! ([`replay_key`]) and [`Replay::update`] is a pure state transition, so both are tested
//! without a terminal.

use std::path::Path;
use std::time::Duration;

use link::tlog::{TlogReader, TlogRecord};
use ratatui::crossterm::event::{KeyCode, KeyEvent, KeyEventKind, KeyModifiers};

use crate::mission::MissionMap;
use crate::state::{App, Level, ReplayInfo};

/// A short seek (Left / Right).
pub const SEEK_SHORT_S: i64 = 10;
/// A long seek (Shift+Left / Shift+Right, `[` / `]`).
pub const SEEK_LONG_S: i64 = 60;

/// Replay speed.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Speed {
    /// Real time.
    X1,
    /// Ten times real time.
    X10,
    /// Sixty times real time (a minute a second).
    X60,
}

impl Speed {
    /// The factor.
    pub fn factor(self) -> u32 {
        match self {
            Self::X1 => 1,
            Self::X10 => 10,
            Self::X60 => 60,
        }
    }

    fn faster(self) -> Self {
        match self {
            Self::X1 => Self::X10,
            _ => Self::X60,
        }
    }

    fn slower(self) -> Self {
        match self {
            Self::X60 => Self::X10,
            _ => Self::X1,
        }
    }
}

/// What the operator asked of the replay.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ReplayAction {
    /// Pause or play (play at the end starts again from the beginning).
    TogglePause,
    /// Play at this speed.
    SetSpeed(Speed),
    /// The next speed up.
    Faster,
    /// The next speed down.
    Slower,
    /// Move the clock by this many seconds (negative: back).
    Seek(i64),
    /// Back to the start of the log.
    Start,
    /// To the end of the log.
    End,
    /// Switch the side pane between the map and the charts (compact layout).
    ToggleView,
    /// Leave.
    Quit,
}

/// The replay action of a key press, None for keys that mean nothing in a replay.
pub fn replay_key(key: KeyEvent) -> Option<ReplayAction> {
    use KeyCode as K;
    use ReplayAction as A;
    if key.kind == KeyEventKind::Release {
        return None;
    }
    let shift = key.modifiers.contains(KeyModifiers::SHIFT);
    if key.modifiers.contains(KeyModifiers::CONTROL) && key.code == K::Char('c') {
        return Some(A::Quit);
    }
    Some(match key.code {
        K::Char(' ') => A::TogglePause,
        K::Char('1') => A::SetSpeed(Speed::X1),
        K::Char('2') => A::SetSpeed(Speed::X10),
        K::Char('3') => A::SetSpeed(Speed::X60),
        K::Char('+') | K::Char('=') => A::Faster,
        K::Char('-') => A::Slower,
        K::Left if shift => A::Seek(-SEEK_LONG_S),
        K::Right if shift => A::Seek(SEEK_LONG_S),
        K::Left => A::Seek(-SEEK_SHORT_S),
        K::Right => A::Seek(SEEK_SHORT_S),
        K::Char('[') => A::Seek(-SEEK_LONG_S),
        K::Char(']') => A::Seek(SEEK_LONG_S),
        K::Home => A::Start,
        K::End => A::End,
        K::Char('v') => A::ToggleView,
        K::Char('q') | K::Esc => A::Quit,
        _ => return None,
    })
}

/// The replay keys, for the footer: (keys, what they do).
pub const REPLAY_KEYS: &[(&str, &str)] = &[
    ("space", "pause"),
    ("1 2 3 + -", "speed"),
    ("\u{2190} \u{2192}", "10s"),
    ("[ ]", "60s"),
    ("Home", "start"),
    ("q", "quit"),
];

/// A replay: the log's records, the clock and the state built from them.
#[derive(Debug)]
pub struct Replay {
    records: Vec<TlogRecord>,
    skipped: usize,
    name: String,
    mission: Option<MissionMap>,
    start_us: u64,
    end_us: u64,
    clock_us: u64,
    next: usize,
    /// Whether the clock is stopped.
    pub paused: bool,
    /// The speed.
    pub speed: Speed,
    /// The console state, as a live session would have it at the replay clock.
    pub app: App,
}

impl Replay {
    /// Reads a log file. A log without a single whole frame is an error.
    pub fn open(path: &Path, mission: Option<MissionMap>) -> Result<Self, String> {
        // The replay holds every record (to seek back): the file is read whole.
        let bytes = std::fs::read(path).map_err(|e| format!("{}: {e}", path.display()))?;
        let reader = TlogReader::from_bytes(bytes);
        let name = path.file_name().map_or_else(
            || path.display().to_string(),
            |n| n.to_string_lossy().into(),
        );
        let r = Self::new(&name, reader, mission);
        if r.records.is_empty() {
            return Err(format!(
                "{}: no whole frame in the log ({} bytes skipped)",
                path.display(),
                r.skipped
            ));
        }
        Ok(r)
    }

    /// A replay of the records `reader` yields, named `name` in the log pane, playing at x1
    /// from the start.
    pub fn new<R: std::io::Read>(
        name: &str,
        mut reader: TlogReader<R>,
        mission: Option<MissionMap>,
    ) -> Self {
        let mut records: Vec<TlogRecord> = reader.by_ref().collect();
        // Time-driven: in timestamp order (stable: frames of one instant keep their order).
        records.sort_by_key(|r| r.unix_us);
        let start_us = records.first().map_or(0, |r| r.unix_us);
        let end_us = records.last().map_or(0, |r| r.unix_us);
        let mut r = Self {
            records,
            skipped: usize::try_from(reader.skipped).unwrap_or(usize::MAX),
            name: name.to_owned(),
            mission: mission.clone(),
            start_us,
            end_us,
            clock_us: start_us,
            next: 0,
            paused: false,
            speed: Speed::X1,
            app: App::new(mission),
        };
        r.rebuild();
        r
    }

    /// Bytes of the log skipped because no whole frame could be read there.
    pub fn skipped(&self) -> usize {
        self.skipped
    }

    /// Whole frames in the log.
    pub fn frames(&self) -> usize {
        self.records.len()
    }

    /// Frames applied so far.
    pub fn applied(&self) -> usize {
        self.next
    }

    /// The replay clock, µs since the Unix epoch.
    pub fn clock_us(&self) -> u64 {
        self.clock_us
    }

    /// Time since the start of the log.
    pub fn elapsed(&self) -> Duration {
        Duration::from_micros(self.clock_us - self.start_us)
    }

    /// The log's length (first to last timestamp).
    pub fn duration(&self) -> Duration {
        Duration::from_micros(self.end_us - self.start_us)
    }

    /// Whether the clock is at the end of the log.
    pub fn at_end(&self) -> bool {
        self.clock_us >= self.end_us
    }

    /// Lets `wall` of real time pass: the clock moves by `wall` times the speed (unless paused)
    /// and the frames it passes are applied.
    pub fn advance(&mut self, wall: Duration) {
        if self.paused || self.at_end() {
            self.sync_info();
            return;
        }
        let step = wall
            .as_micros()
            .saturating_mul(u128::from(self.speed.factor()));
        let target = u128::from(self.clock_us)
            .saturating_add(step)
            .min(u128::from(self.end_us)) as u64;
        self.play_to(target);
    }

    /// Applies a replay action.
    pub fn update(&mut self, action: ReplayAction) {
        match action {
            ReplayAction::TogglePause => {
                if self.paused {
                    self.paused = false;
                    if self.at_end() {
                        self.seek_to(self.start_us);
                    }
                } else {
                    self.paused = true;
                }
            }
            ReplayAction::SetSpeed(s) => self.speed = s,
            ReplayAction::Faster => self.speed = self.speed.faster(),
            ReplayAction::Slower => self.speed = self.speed.slower(),
            ReplayAction::Seek(s) => {
                let target = i128::from(self.clock_us) + i128::from(s) * 1_000_000;
                let target =
                    target.clamp(i128::from(self.start_us), i128::from(self.end_us)) as u64;
                self.seek_to(target);
            }
            ReplayAction::Start => self.seek_to(self.start_us),
            ReplayAction::End => self.seek_to(self.end_us),
            ReplayAction::ToggleView => self.app.show_charts = !self.app.show_charts,
            ReplayAction::Quit => self.app.quit = true,
        }
        self.app.dirty = true;
        self.sync_info();
    }

    /// Moves the clock to `unix_us` (clamped to the log): forward applies the frames in
    /// between, backward rebuilds the state from the start.
    pub fn seek_to(&mut self, unix_us: u64) {
        let target = unix_us.clamp(self.start_us, self.end_us);
        if target < self.clock_us {
            self.rebuild();
        }
        self.play_to(target);
    }

    fn rel(&self, unix_us: u64) -> Duration {
        Duration::from_micros(unix_us.saturating_sub(self.start_us))
    }

    /// A fresh state at the start of the log (frames stamped with the first instant applied).
    fn rebuild(&mut self) {
        let show_charts = self.app.show_charts;
        self.app = App::new(self.mission.clone());
        self.app.show_charts = show_charts;
        self.next = 0;
        self.clock_us = self.start_us;
        // A replay from its first frame: the state knows it has no link.
        self.sync_info();
        self.app.log(
            Level::Info,
            format!(
                "replay {}: {} frames, {}",
                self.name,
                self.records.len(),
                crate::ui::history::clock(self.duration().as_secs_f64())
            ),
        );
        if self.skipped > 0 {
            self.app.log(
                Level::Warning,
                format!(
                    "replay {}: {} bytes skipped (truncated or corrupt)",
                    self.name, self.skipped
                ),
            );
        }
        self.next = 0;
        self.clock_us = self.start_us;
        self.play_to(self.start_us);
    }

    fn play_to(&mut self, target: u64) {
        while let Some(r) = self.records.get(self.next)
            && r.unix_us <= target
        {
            let now = self.rel(r.unix_us);
            self.app.receive(now, &r.frame);
            self.next += 1;
        }
        self.clock_us = target;
        // Heartbeat age, link lost: the state ages with the replay clock. Nothing is sent.
        let _ = self.app.tick(self.rel(target));
        self.sync_info();
    }

    fn sync_info(&mut self) {
        let info = ReplayInfo {
            unix_us: self.clock_us,
            elapsed: self.elapsed(),
            total: self.duration(),
            paused: self.paused,
            speed: self.speed.factor(),
            at_end: self.at_end(),
        };
        if self.app.replay != Some(info) {
            self.app.replay = Some(info);
            self.app.dirty = true;
        }
    }
}
