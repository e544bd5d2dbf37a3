//! One console session without a terminal or a socket: bytes, keys and ticks in; frames to send
//! and "redraw now" out. The terminal loop ([`crate::run`]) and the redraw bench both drive it.
//! With a flight log ([`Session::with_tlog`]) every whole frame received is appended to it.

use std::time::Duration;

use link::FrameParser;
use link::tlog::TlogWriter;
use ratatui::crossterm::event::KeyEvent;

use crate::action::key_to_action;
use crate::outgoing::{Encoder, Outgoing};
use crate::state::{App, Level};

/// The redraw tick: the screen is redrawn on it when something changed, so at most 30 times a
/// second whatever the telemetry rate.
pub const FRAME_PERIOD: Duration = Duration::from_millis(34);

/// A console session.
#[derive(Debug)]
pub struct Session {
    /// The state.
    pub app: App,
    parser: FrameParser,
    encoder: Encoder,
    tlog: Option<TlogWriter>,
}

impl Session {
    /// A session on `app`, framing with `encoder`.
    pub fn new(mut app: App, encoder: Encoder) -> Self {
        app.signing = encoder.signs();
        Self {
            app,
            parser: FrameParser::new(),
            encoder,
            tlog: None,
        }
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
    /// logged with the system clock's time; [`Session::on_bytes_at`] takes it.
    pub fn on_bytes(&mut self, now: Duration, bytes: &[u8], datagram: bool) {
        self.on_bytes_at(now, link::unix_now(), bytes, datagram);
    }

    /// Bytes from the link received at `now` (console time) and `unix` (since the Unix epoch,
    /// the flight log's timestamp); `datagram` when they are one whole datagram (UDP).
    pub fn on_bytes_at(&mut self, now: Duration, unix: Duration, bytes: &[u8], datagram: bool) {
        self.parser.push(bytes);
        loop {
            let item = if datagram {
                self.parser.next_at_end()
            } else {
                self.parser.next()
            };
            match item {
                None => break,
                Some(Ok(frame)) => {
                    self.record(unix, frame.bytes());
                    self.app.receive(now, &frame);
                }
                Some(Err(link::FrameError::Garbage(_))) => {}
                Some(Err(_)) => self.app.receive_error(),
            }
        }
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
                self.frames(&out, unix)
            }
            None => Vec::new(),
        }
    }

    /// The frames of `out`, addressed to the boat.
    pub fn frames(&mut self, out: &[Outgoing], unix: Duration) -> Vec<Vec<u8>> {
        let target = self.app.link.boat.unwrap_or((1, 1));
        out.iter()
            .filter_map(|o| {
                self.encoder
                    .encode(&o.to_message(target, self.app.rc_channels), unix)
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
