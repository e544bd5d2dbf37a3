//! One console session without a terminal or a socket: bytes, keys and ticks in; frames to send
//! and "redraw now" out. The terminal loop ([`crate::run`]) and the redraw bench both drive it.
//! With a flight log ([`Session::with_tlog`]) every whole frame received is appended to it.
//! Bytes are parsed and frames made by the link's [`Connection`], as the boat's link does.

use std::time::Duration;

use link::Connection;
use link::signing::Signing;
use link::tlog::TlogWriter;
use ratatui::crossterm::event::KeyEvent;

use crate::action::key_to_action;
use crate::outgoing::{Outgoing, connection};
use crate::param_editor::FileJob;
use crate::state::{App, Level};

/// The redraw tick: the screen is redrawn on it when something changed, so at most 30 times a
/// second whatever the telemetry rate.
pub const FRAME_PERIOD: Duration = Duration::from_millis(34);

/// A console session.
#[derive(Debug)]
pub struct Session {
    /// The state.
    pub app: App,
    link: Connection,
    tlog: Option<TlogWriter>,
}

impl Session {
    /// A session on `app`, signing what it sends when `signing` is given.
    pub fn new(mut app: App, signing: Option<Signing>) -> Self {
        let link = connection(app.me, signing);
        app.signing = link.signs();
        Self {
            app,
            link,
            tlog: None,
        }
    }

    /// The console's end of the link (its statistics).
    pub fn link(&self) -> &Connection {
        &self.link
    }

    /// The session, logging every whole frame it receives to `tlog`.
    pub fn with_tlog(mut self, tlog: TlogWriter) -> Self {
        self.tlog = Some(tlog);
        self
    }

    /// Whether the session still writes a flight log (a write error stops it).
    pub fn recording(&self) -> bool {
        self.tlog.is_some()
    }

    /// Flushes the flight log to the disk.
    pub fn sync_tlog(&mut self) {
        if let Some(w) = &mut self.tlog
            && let Err(e) = w.sync()
        {
            self.app.log(Level::Error, format!("flight log: {e}"));
        }
    }

    /// Bytes from the link; `datagram` when they are one whole datagram (UDP). Frames are
    /// logged with the system clock's time; [`Session::on_bytes_at`] takes it. Returns the
    /// number of whole frames they held.
    pub fn on_bytes(&mut self, now: Duration, bytes: &[u8], datagram: bool) -> usize {
        self.on_bytes_at(now, link::unix_now(), bytes, datagram)
    }

    /// Bytes from the link received at `now` (console time) and `unix` (since the Unix epoch,
    /// the flight log's timestamp); `datagram` when they are one whole datagram (UDP). Returns
    /// the number of whole frames they held (a sender earns the console's replies by them).
    pub fn on_bytes_at(
        &mut self,
        now: Duration,
        unix: Duration,
        bytes: &[u8],
        datagram: bool,
    ) -> usize {
        let mut frames = 0;
        for item in self.link.receive(bytes, datagram) {
            match item {
                Ok(frame) => {
                    frames += 1;
                    self.record(unix, frame.bytes());
                    self.app.receive(now, &frame);
                }
                Err(link::FrameError::Garbage(_)) => {}
                Err(_) => self.app.receive_error(),
            }
        }
        self.link.poll(now);
        frames
    }

    fn record(&mut self, unix: Duration, frame: &[u8]) {
        if let Some(w) = &mut self.tlog
            && let Err(e) = w.write(unix.as_micros() as u64, frame)
        {
            self.tlog = None;
            self.app.log(
                Level::Error,
                format!("flight log: {e}; no longer recording"),
            );
        }
    }

    /// A key press: the frames to send.
    pub fn on_key(&mut self, now: Duration, key: KeyEvent, unix: Duration) -> Vec<Vec<u8>> {
        match key_to_action(self.app.input_mode(), key) {
            Some(a) => {
                let out = self.app.update(now, a);
                self.file_job();
                self.frames(&out, unix)
            }
            None => Vec::new(),
        }
    }

    /// Carries out the parameter editor's file operation, if one waits (the one place the
    /// editor's files are read and written).
    fn file_job(&mut self) {
        match self.app.params.file_job.take() {
            Some(FileJob::Save { path, text }) => {
                let r = std::fs::write(&path, text).map_err(|e| e.to_string());
                self.app.params_saved(&path, r);
            }
            Some(FileJob::Load { path }) => {
                let r = std::fs::read_to_string(&path).map_err(|e| format!("{path}: {e}"));
                self.app.params_loaded(&path, r);
            }
            None => {}
        }
    }

    /// The frames of `out`, addressed to the boat.
    pub fn frames(&mut self, out: &[Outgoing], unix: Duration) -> Vec<Vec<u8>> {
        let target = self.app.link.boat.unwrap_or((1, 1));
        out.iter()
            .filter_map(|o| {
                self.link
                    .send(&o.to_message(target, self.app.rc_channels), unix)
                    .ok()
            })
            .collect()
    }

    /// The periodic tick: the frames due, and whether to redraw.
    pub fn on_tick(&mut self, now: Duration, unix: Duration) -> (Vec<Vec<u8>>, bool) {
        let out = self.app.tick(now);
        let frames = self.frames(&out, unix);
        (frames, self.app.take_dirty())
    }
}
