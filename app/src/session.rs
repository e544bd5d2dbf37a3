//! One console session without a terminal or a socket: bytes, keys and ticks in; frames to send
//! and "redraw now" out. The terminal loop ([`crate::run`]) and the redraw bench both drive it.

use std::time::Duration;

use link::FrameParser;
use ratatui::crossterm::event::KeyEvent;

use crate::action::key_to_action;
use crate::outgoing::{Encoder, Outgoing};
use crate::state::App;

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
}

impl Session {
    /// A session on `app`, framing with `encoder`.
    pub fn new(mut app: App, encoder: Encoder) -> Self {
        app.signing = encoder.signs();
        Self {
            app,
            parser: FrameParser::new(),
            encoder,
        }
    }

    /// Bytes from the link; `datagram` when they are one whole datagram (UDP).
    pub fn on_bytes(&mut self, now: Duration, bytes: &[u8], datagram: bool) {
        self.parser.push(bytes);
        loop {
            let item = if datagram {
                self.parser.next_at_end()
            } else {
                self.parser.next()
            };
            match item {
                None => break,
                Some(Ok(frame)) => self.app.receive(now, &frame),
                Some(Err(link::FrameError::Garbage(_))) => {}
                Some(Err(_)) => self.app.receive_error(),
            }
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
