//! Memory stays bounded: 100,000 messages keep every buffer at its cap; and the redraw is
//! coalesced to the 34 ms tick (at most 30 a second) with telemetry at 50 messages a second.

mod common;

use std::time::Duration;

use app::session::{FRAME_PERIOD, Session};
use app::state::{App, CHART_CAP, HISTORY_CAP, LOG_CAP, TRACK_CAP};
use link::{RcChannels, RoverMode, TelemetryEncoder, TelemetryRates};

#[test]
fn hundred_thousand_messages_keep_buffers_at_their_caps() {
    let mut app = App::new(Some(common::mission()));
    let events = common::tack_events();
    let mut n = 0u64;
    let mut i = 0u64;
    while n < 100_000 {
        let now = Duration::from_millis(i * 1000);
        let t = common::telemetry(
            RoverMode::Auto,
            (i * 20) as u32,
            (i as f64 * 0.37).sin() * 500.0 + i as f64 * 0.01,
        );
        // A fresh encoder emits every stream at once: the most messages per step.
        let mut enc = TelemetryEncoder::new(TelemetryRates::default(), RcChannels::default());
        // The events stamped by the same clock as the telemetry (a clock going back is a
        // restart).
        let stamped = events.iter().map(|m| match m {
            link::Message::TackEvent(e) => link::Message::TackEvent(link::dialect::TackEvent {
                time_boot_ms: (i * 20) as u32,
                ..e.clone()
            }),
            m => m.clone(),
        });
        for m in enc.poll(now, &t).into_iter().chain(stamped) {
            app.apply(now, &m);
            n += 1;
        }
        app.log(app::state::Level::Info, "x");
        i += 1;
    }
    assert_eq!(app.history.len(), HISTORY_CAP);
    assert_eq!(app.log.len(), LOG_CAP);
    assert_eq!(app.charts.len(), CHART_CAP);
    assert_eq!(app.track.len(), TRACK_CAP);
    assert_eq!(app.procedures.len(), 4);
}

#[test]
fn redraws_are_coalesced_to_the_tick() {
    let mut s = Session::new(App::new(None), None);
    let mut enc = TelemetryEncoder::new(TelemetryRates::default(), RcChannels::default());
    let mut seq = 0u8;
    let (mut redraws, mut messages) = (0u32, 0u32);
    let secs = 10u64;
    let mut next_tick = Duration::ZERO;
    // 50 messages a second: one every 20 ms.
    for k in 0..(secs * 50) {
        let now = Duration::from_millis(k * 20);
        while next_tick <= now {
            let (_, redraw) = s.on_tick(next_tick, Duration::ZERO);
            redraws += u32::from(redraw);
            next_tick += FRAME_PERIOD;
        }
        let t = common::telemetry(RoverMode::Auto, (k * 20) as u32, 0.0);
        let mut msgs = enc.poll(now, &t);
        if msgs.is_empty() {
            msgs.push(link::Message::SailingState(t.sailing.unwrap_or_default()));
        }
        let m = &msgs[0];
        s.on_bytes(now, &common::frame(seq, m), true);
        seq = seq.wrapping_add(1);
        messages += 1;
    }
    assert_eq!(messages, 500);
    let per_s = f64::from(redraws) / secs as f64;
    assert!(per_s <= 30.0, "{per_s} redraws/s");
    assert!(
        per_s > 20.0,
        "{per_s} redraws/s: telemetry should keep the screen fresh"
    );
}
