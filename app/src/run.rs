//! The terminal loops, of a live session ([`run`]) and of a replay ([`run_replay`]): the
//! terminal is set up by `ratatui::try_init` (which also installs a
//! panic hook that restores it) and restored on quit, on error (a guard's `Drop`) and on panic.

use link::unix_now;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

use ratatui::crossterm::event::{self, Event, KeyEventKind};
use tokio::sync::mpsc;
use tokio::time::MissedTickBehavior;

use crate::connection::LinkIo;
use crate::replay::{Replay, replay_key};
use crate::session::{FRAME_PERIOD, Session};
use crate::state::Level;
use crate::ui::Console;

/// Restores the terminal when dropped (on every way out of [`run`]).
#[derive(Debug)]
struct Restore;

impl Drop for Restore {
    fn drop(&mut self) {
        ratatui::restore();
    }
}

/// Runs the console on an open link until the operator quits.
pub async fn run(mut session: Session, mut io: LinkIo) -> Result<(), String> {
    let mut terminal = ratatui::try_init().map_err(|e| format!("terminal: {e}"))?;
    let _restore = Restore;
    let start = Instant::now();
    session
        .app
        .log(Level::Info, format!("link {}", io.describe));

    let mut keys = Keys::spawn();

    let mut tick = tokio::time::interval(FRAME_PERIOD);
    tick.set_missed_tick_behavior(MissedTickBehavior::Skip);
    let result = loop {
        tokio::select! {
            Some(inbound) = io.recv() => {
                let datagram = inbound.peer.is_some();
                let frames =
                    session.on_bytes_at(start.elapsed(), unix_now(), &inbound.bytes, datagram);
                io.heard(&inbound, frames);
            }
            ev = keys.rx.recv() => match ev {
                Some(Event::Key(k)) if k.kind != KeyEventKind::Release => {
                    for f in session.on_key(start.elapsed(), k, unix_now()) {
                        io.send(&f);
                    }
                }
                Some(Event::Resize(_, _)) => session.app.dirty = true,
                Some(_) => {}
                None => break Err("keyboard input ended".to_owned()),
            },
            _ = tick.tick() => {
                let (frames, redraw) = session.on_tick(start.elapsed(), unix_now());
                for f in frames {
                    io.send(&f);
                }
                if redraw {
                    let app = &session.app;
                    if let Err(e) = terminal.draw(|f| f.render_widget(Console(app), f.area())) {
                        break Err(format!("terminal: {e}"));
                    }
                }
            }
        }
        if session.app.quit {
            break Ok(());
        }
    };
    if session.app.console_steers() {
        // Give the rudder and sheet back rather than leave an override to expire.
        for f in session.frames(&[crate::outgoing::Outgoing::RcRelease], unix_now()) {
            io.send(&f);
        }
        tokio::time::sleep(Duration::from_millis(50)).await;
    }
    session.sync_tlog();
    keys.stop();
    result
}

/// Replays a flight log until the operator quits: nothing is sent anywhere.
pub async fn run_replay(mut replay: Replay) -> Result<(), String> {
    let mut terminal = ratatui::try_init().map_err(|e| format!("terminal: {e}"))?;
    let _restore = Restore;
    let mut keys = Keys::spawn();
    let mut tick = tokio::time::interval(FRAME_PERIOD);
    tick.set_missed_tick_behavior(MissedTickBehavior::Skip);
    let mut last = Instant::now();
    let result = loop {
        tokio::select! {
            ev = keys.rx.recv() => match ev {
                Some(Event::Key(k)) if k.kind != KeyEventKind::Release => {
                    if let Some(a) = replay_key(k) {
                        replay.update(a);
                    }
                }
                Some(Event::Resize(_, _)) => replay.app.dirty = true,
                Some(_) => {}
                None => break Err("keyboard input ended".to_owned()),
            },
            _ = tick.tick() => {
                let now = Instant::now();
                replay.advance(now - last);
                last = now;
                if replay.app.take_dirty() {
                    let app = &replay.app;
                    if let Err(e) = terminal.draw(|f| f.render_widget(Console(app), f.area())) {
                        break Err(format!("terminal: {e}"));
                    }
                }
            }
        }
        if replay.app.quit {
            break Ok(());
        }
    };
    keys.stop();
    result
}

/// Terminal events from a thread blocked in crossterm's reader.
struct Keys {
    rx: mpsc::UnboundedReceiver<Event>,
    stop: Arc<AtomicBool>,
    reader: std::thread::JoinHandle<()>,
}

impl Keys {
    fn spawn() -> Self {
        let (key_tx, rx) = mpsc::unbounded_channel::<Event>();
        let stop = Arc::new(AtomicBool::new(false));
        let stop_reader = Arc::clone(&stop);
        let reader = std::thread::spawn(move || {
            while !stop_reader.load(Ordering::Relaxed) {
                match event::poll(Duration::from_millis(50)) {
                    Ok(true) => match event::read() {
                        Ok(ev) => {
                            if key_tx.send(ev).is_err() {
                                break;
                            }
                        }
                        Err(_) => break,
                    },
                    Ok(false) => {}
                    Err(_) => break,
                }
            }
        });
        Self { rx, stop, reader }
    }

    fn stop(self) {
        self.stop.store(true, Ordering::Relaxed);
        let _ = self.reader.join();
    }
}
