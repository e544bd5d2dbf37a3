//! `windward replay`: keys as pure transitions, the replay clock (pause, speeds, seek back and
//! forward) on a synthetic log built with the link's encoders, torn and corrupt logs, and the
//! console's own flight log read back.

mod common;

use std::time::Duration;

use ratatui::buffer::Buffer;
use ratatui::crossterm::event::{KeyCode, KeyEvent, KeyEventKind, KeyModifiers};
use ratatui::layout::Rect;
use ratatui::widgets::Widget;

use app::replay::{Replay, ReplayAction as A, Speed, replay_key};
use app::session::Session;
use app::state::App;
use app::ui::Console;
use link::tlog::{TlogConfig, TlogReader, TlogWriter};

use common::T0;

fn k(c: KeyCode) -> KeyEvent {
    KeyEvent::new(c, KeyModifiers::NONE)
}

fn replay(bytes: Vec<u8>) -> Replay {
    Replay::new("sail.tlog", TlogReader::from_bytes(bytes), None)
}

/// Frames of the synthetic log stamped at or before `s` seconds.
fn frames_until(s: f64) -> usize {
    let us = (s * 1e6) as u64;
    common::sail_records()
        .iter()
        .filter(|(t, _)| *t <= us)
        .count()
}

fn secs(s: u64) -> Duration {
    Duration::from_secs(s)
}

fn screen(app: &App) -> String {
    let area = Rect::new(0, 0, 120, 32);
    let mut buf = Buffer::empty(area);
    Console(app).render(area, &mut buf);
    let mut s = String::new();
    for y in 0..area.height {
        for x in 0..area.width {
            s.push_str(buf[(x, y)].symbol());
        }
        s.push('\n');
    }
    s
}

#[test]
fn keys_map_to_replay_actions_and_no_commands() {
    assert_eq!(replay_key(k(KeyCode::Char(' '))), Some(A::TogglePause));
    assert_eq!(
        replay_key(k(KeyCode::Char('1'))),
        Some(A::SetSpeed(Speed::X1))
    );
    assert_eq!(
        replay_key(k(KeyCode::Char('2'))),
        Some(A::SetSpeed(Speed::X10))
    );
    assert_eq!(
        replay_key(k(KeyCode::Char('3'))),
        Some(A::SetSpeed(Speed::X60))
    );
    assert_eq!(replay_key(k(KeyCode::Char('+'))), Some(A::Faster));
    assert_eq!(replay_key(k(KeyCode::Char('-'))), Some(A::Slower));
    assert_eq!(replay_key(k(KeyCode::Left)), Some(A::Seek(-10)));
    assert_eq!(replay_key(k(KeyCode::Right)), Some(A::Seek(10)));
    let shift = |c| KeyEvent::new(c, KeyModifiers::SHIFT);
    assert_eq!(replay_key(shift(KeyCode::Left)), Some(A::Seek(-60)));
    assert_eq!(replay_key(shift(KeyCode::Right)), Some(A::Seek(60)));
    assert_eq!(replay_key(k(KeyCode::Char('['))), Some(A::Seek(-60)));
    assert_eq!(replay_key(k(KeyCode::Char(']'))), Some(A::Seek(60)));
    assert_eq!(replay_key(k(KeyCode::Home)), Some(A::Start));
    assert_eq!(replay_key(k(KeyCode::Char('q'))), Some(A::Quit));
    let ctrl_c = KeyEvent::new(KeyCode::Char('c'), KeyModifiers::CONTROL);
    assert_eq!(replay_key(ctrl_c), Some(A::Quit));
    // The console's commands mean nothing in a replay: take over, tack, modes, params.
    for c in ['m', 't', 'a', 'o', 'p', 'R', 'g', 'r'] {
        assert_eq!(replay_key(k(KeyCode::Char(c))), None, "{c}");
    }
    let mut release = k(KeyCode::Char(' '));
    release.kind = KeyEventKind::Release;
    assert_eq!(replay_key(release), None);
}

#[test]
fn clock_pause_speeds_and_seek() {
    let mut r = replay(common::sail_log());
    assert_eq!(r.frames(), common::sail_records().len());
    assert_eq!(r.skipped(), 0);
    let last = common::sail_records().last().map_or(0, |r| r.0);
    assert_eq!(r.duration(), Duration::from_micros(last));
    assert_eq!((r.elapsed(), r.clock_us()), (Duration::ZERO, T0));
    assert_eq!(r.applied(), frames_until(0.0));
    assert!(!r.paused);
    assert_eq!(r.speed, Speed::X1);

    // x1: frames are applied as the clock passes their timestamps.
    r.advance(Duration::from_millis(1500));
    assert_eq!(r.elapsed(), Duration::from_millis(1500));
    assert_eq!(r.applied(), frames_until(1.5));
    assert!(r.app.link_up());

    // Paused: the clock stands still.
    r.update(A::TogglePause);
    assert!(r.paused);
    r.advance(secs(30));
    assert_eq!(r.elapsed(), Duration::from_millis(1500));
    r.update(A::TogglePause);

    // x10 and x60, by digit and by + / -.
    r.update(A::SetSpeed(Speed::X10));
    r.advance(secs(1));
    assert_eq!(r.elapsed(), Duration::from_millis(11_500));
    r.update(A::Faster);
    assert_eq!(r.speed, Speed::X60);
    r.update(A::Faster);
    assert_eq!(r.speed, Speed::X60);
    r.advance(secs(1));
    assert_eq!(r.elapsed(), Duration::from_millis(71_500));
    assert_eq!(r.applied(), frames_until(71.5));
    assert_eq!(r.app.history.len(), 5, "the tack events at 60 s are in");
    r.update(A::Slower);
    assert_eq!(r.speed, Speed::X10);
    r.update(A::Slower);
    r.update(A::Slower);
    assert_eq!(r.speed, Speed::X1);

    // Seek back: the state is rebuilt from the start; the tack events are not in yet.
    r.update(A::Seek(-60));
    assert_eq!(r.elapsed(), Duration::from_millis(11_500));
    assert_eq!(r.applied(), frames_until(11.5));
    assert_eq!(r.app.history.len(), 0);
    let mut fresh = replay(common::sail_log());
    fresh.seek_to(T0 + 11_500_000);
    assert_eq!(r.app.boat, fresh.app.boat);
    assert_eq!(r.app.link.frames, fresh.app.link.frames);
    assert_eq!(r.app.procedures.len(), fresh.app.procedures.len());

    // Seek forward by 10 s and 60 s.
    r.update(A::Seek(10));
    assert_eq!(r.elapsed(), Duration::from_millis(21_500));
    r.update(A::Seek(60));
    assert_eq!(r.elapsed(), Duration::from_millis(81_500));
    assert_eq!(r.applied(), frames_until(81.5));
    assert_eq!(r.app.history.len(), 5);

    // Past either end: clamped.
    r.update(A::Seek(60));
    assert!(r.at_end());
    assert_eq!(r.elapsed(), r.duration());
    assert_eq!(r.applied(), r.frames());
    r.update(A::Seek(-600));
    assert_eq!(r.elapsed(), Duration::ZERO);
    assert_eq!(r.app.history.len(), 0);

    // Home goes back to the start; End to the end; play at the end starts again.
    r.update(A::Seek(30));
    r.update(A::Start);
    assert_eq!(
        (r.elapsed(), r.applied()),
        (Duration::ZERO, frames_until(0.0))
    );
    r.update(A::End);
    r.advance(secs(5));
    assert!(r.at_end());
    r.update(A::TogglePause);
    assert!(r.paused);
    r.update(A::TogglePause);
    assert!(!r.paused);
    assert_eq!(r.elapsed(), Duration::ZERO);

    r.update(A::Quit);
    assert!(r.app.quit);
}

#[test]
fn the_screen_says_replay_and_the_logs_time() {
    let mut r = replay(common::sail_log());
    r.update(A::SetSpeed(Speed::X10));
    r.advance(secs(2));
    let s = screen(&r.app);
    assert!(s.contains("REPLAY x10"), "{s}");
    assert!(s.contains("2025-12-06 05:47:00"), "{s}");
    assert!(s.contains("AUTO"), "{s}");
    assert!(s.contains("00:20 / 01:59"), "{s}");
    r.update(A::TogglePause);
    assert!(screen(&r.app).contains("REPLAY x10 PAUSED"));
    assert!(r.app.take_dirty());
    // Paused, nothing changes: no redraw.
    r.advance(secs(1));
    assert!(!r.app.take_dirty());
}

fn log_text(r: &Replay) -> String {
    r.app
        .log
        .iter()
        .map(|l| l.text.clone())
        .collect::<Vec<_>>()
        .join("\n")
}

#[test]
fn a_truncated_log_plays_to_its_last_whole_frame() {
    let mut bytes = common::sail_log();
    bytes.truncate(bytes.len() - 7);
    let mut r = replay(bytes);
    assert_eq!(r.frames(), common::sail_records().len() - 1);
    assert!(r.skipped() > 0);
    let skipped = format!("{} bytes skipped", r.skipped());
    assert!(log_text(&r).contains(&skipped), "{}", log_text(&r));
    r.update(A::End);
    assert_eq!(r.applied(), r.frames());
    // A rebuild says it again.
    r.update(A::Start);
    assert!(log_text(&r).contains(&skipped));
    assert!(screen(&r.app).contains(&skipped));
}

#[test]
fn a_corrupt_log_plays_without_panic() {
    let mut bytes = common::sail_log();
    let n = bytes.len();
    // Garbage in front, flipped bytes in the middle, a burst of noise, a torn end.
    for i in (n / 4..n / 4 + 40).step_by(3) {
        bytes[i] ^= 0x5A;
    }
    for b in &mut bytes[n / 2..n / 2 + 200] {
        *b = 0xFD;
    }
    let mut data = vec![0xFE, 0x00, 0x13, 0xFD, 0xFD, 0x07];
    data.extend_from_slice(&bytes[..n - 3]);
    let mut r = replay(data);
    assert!(r.skipped() >= 200);
    assert!(r.frames() > common::sail_records().len() * 9 / 10);
    assert!(log_text(&r).contains("bytes skipped"));
    r.update(A::SetSpeed(Speed::X60));
    for _ in 0..10 {
        r.advance(secs(1));
        r.update(A::Seek(-10));
    }
    r.update(A::End);
    assert_eq!(r.applied(), r.frames());
    let _ = screen(&r.app);
}

#[test]
fn a_log_with_no_whole_frame_is_refused() {
    let d = common::tmp_dir("replay-empty");
    let p = d.join("junk.tlog");
    std::fs::write(&p, [0xFDu8; 100]).expect("write");
    let e = Replay::open(&p, None).expect_err("no frame");
    assert!(e.contains("100 bytes skipped"), "{e}");
    assert!(Replay::open(&d.join("missing.tlog"), None).is_err());
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn the_console_logs_what_it_receives_and_replays_it() {
    let d = common::tmp_dir("session-tlog");
    let path = d.join("logs/console.tlog");
    let writer = app::flightlog::open(&path).expect("open");
    let mut session = Session::new(App::new(None), None).with_tlog(writer);
    assert!(session.recording());
    let records = common::sail_records();
    let unix = |us: u64| Duration::from_micros(T0 + us);
    // One datagram per instant, some with noise the parser drops (not logged).
    let mut i = 0;
    while i < records.len() {
        let t = records[i].0;
        let mut dgram = Vec::new();
        while i < records.len() && records[i].0 == t {
            dgram.extend_from_slice(&common::frame(i as u8, &records[i].1));
            i += 1;
        }
        if i % 7 == 0 {
            dgram.extend_from_slice(&[0x00, 0x11, 0x22]);
        }
        session.on_bytes_at(Duration::from_micros(t), unix(t), &dgram, true);
    }
    session.sync_tlog();
    let read: Vec<_> = TlogReader::open(&path).expect("read").collect();
    assert_eq!(read.len(), records.len());
    for (i, (r, (t, m))) in read.iter().zip(&records).enumerate() {
        assert_eq!(r.unix_us, T0 + t);
        assert_eq!(r.frame.bytes(), common::frame(i as u8, m));
    }
    let mut r = Replay::open(&path, None).expect("replay");
    assert_eq!(r.skipped(), 0);
    r.update(A::End);
    assert_eq!(r.app.history.len(), session.app.history.len());
    assert_eq!(r.app.boat, session.app.boat);

    // A log that can no longer be written (a full disk): recording stops and the log pane
    // says so; the session goes on.
    if let Ok(full) = TlogWriter::open(TlogConfig {
        path: "/dev/full".into(),
        max_bytes: 0,
        keep: 0,
    }) {
        let mut s = Session::new(App::new(None), None).with_tlog(full);
        let f = common::frame(0, &records[0].1);
        s.on_bytes_at(Duration::ZERO, unix(0), &f, true);
        assert!(!s.recording());
        assert_eq!(s.app.link.frames, 1);
        assert!(
            s.app
                .log
                .iter()
                .any(|l| l.text.contains("no longer recording"))
        );
    }
}

/// Today's fault: the replay's reader refused records stamped before 2000, so the log of a
/// Raspberry Pi without a real-time clock (stamped from 1970 until GPS or NTP set it), which
/// `windward export` reads, could not be replayed ("no whole frame in the log"). One reader
/// now serves both.
#[test]
fn a_log_stamped_from_1970_replays_as_export_reads_it() {
    let mut bytes = Vec::new();
    let records = common::sail_records();
    for (i, (dt, m)) in records.iter().enumerate() {
        // 12 s after the epoch: the Pi's clock at boot.
        bytes.extend_from_slice(&(12_000_000 + dt).to_be_bytes());
        bytes.extend_from_slice(&common::frame(i as u8, m));
    }
    let d = common::tmp_dir("replay-1970");
    let p = d.join("pi.tlog");
    std::fs::write(&p, &bytes).expect("write");
    let mut r = Replay::open(&p, None).expect("a log from a clock never set replays");
    assert_eq!(r.frames(), records.len());
    assert_eq!(r.skipped(), 0);
    r.update(A::End);
    assert_eq!(r.applied(), r.frames());
    let _ = std::fs::remove_dir_all(&d);
}
