//! Redraw rate and CPU use of the console with telemetry at 50 messages a second.
//!
//! `cargo bench -p app --bench redraw [-- SECONDS] [WIDTHxHEIGHT]`: for SECONDS (default 10) of
//! real time, feeds 50 MAVLink frames a second of synthetic telemetry (the boat's encoder, plus
//! extra WINDWARD_SAILING_STATE to make up the rate, and every 2 s a STATUSTEXT long enough to
//! be chunked) into a [`Session`], ticks it every 34 ms and renders the whole console (160x45
//! by default) through the crossterm backend into a sink when it is dirty, as the terminal loop
//! does. Reports redraws per second and the process's CPU time per
//! second of wall time (user + system, from /proc/self/stat).

use std::time::{Duration, Instant};

use ratatui::backend::CrosstermBackend;
use ratatui::layout::Rect;
use ratatui::{Terminal, TerminalOptions, Viewport};

use app::session::{FRAME_PERIOD, Session};
use app::state::App;
use app::ui::Console;
use link::dialect::SailingState;
use link::telemetry::{Attitude, GpsFix, GpsRaw, Position, Status};
use link::{Message, RcChannels, RoverMode, Telemetry, TelemetryEncoder, TelemetryRates};

/// CPU time of this process (user + system), from /proc/self/stat in clock ticks of 10 ms.
fn cpu_time() -> Option<Duration> {
    let s = std::fs::read_to_string("/proc/self/stat").ok()?;
    let rest = &s[s.rfind(')')? + 2..];
    let f: Vec<&str> = rest.split_whitespace().collect();
    let ticks: u64 = f.get(11)?.parse::<u64>().ok()? + f.get(12)?.parse::<u64>().ok()?;
    Some(Duration::from_millis(ticks * 10))
}

fn telemetry(t: f64) -> Telemetry {
    let heading = (315.0 + 20.0 * (t / 7.0).sin()) as f32;
    Telemetry {
        time_boot_ms: (t * 1000.0) as u32,
        status: Status {
            mode: RoverMode::Auto,
            armed: true,
            ..Status::default()
        },
        position: Some(Position {
            lat_deg: 50.935 + t * 2e-6,
            lon_deg: -1.396 + (t / 20.0).sin() * 5e-5,
            heading_deg: Some(heading),
            v_north: 0.4,
            v_east: -0.3,
        }),
        gps: Some(GpsRaw {
            fix: GpsFix::Fix3d,
            satellites: Some(10),
            hdop: Some(0.9),
            ..GpsRaw::default()
        }),
        attitude: Some(Attitude {
            heading_deg: heading,
            ..Attitude::default()
        }),
        sailing: Some(SailingState {
            apparent_wind_angle: 45.0 + (t as f32).sin() * 5.0,
            ..SailingState::default()
        }),
        ..Telemetry::default()
    }
}

fn main() {
    let secs: u64 = std::env::args()
        .skip(1)
        .find_map(|a| a.parse().ok())
        .unwrap_or(10);
    let (width, height) = std::env::args()
        .skip(1)
        .find_map(|a| {
            let (w, h) = a.split_once('x')?;
            Some((w.parse::<u16>().ok()?, h.parse::<u16>().ok()?))
        })
        .unwrap_or((160, 45));
    let backend = CrosstermBackend::new(std::io::sink());
    let viewport = Viewport::Fixed(Rect::new(0, 0, width, height));
    let Ok(mut terminal) = Terminal::with_options(backend, TerminalOptions { viewport }) else {
        eprintln!("no terminal");
        return;
    };
    let map = app::mission::MissionMap::load(&app::cli::asset(std::path::Path::new(
        "assets/missions/paper-trial.toml",
    )))
    .ok();
    let mut session = Session::new(App::new(map), None);
    let mut enc = TelemetryEncoder::new(TelemetryRates::default(), RcChannels::default());
    let mut seq = 0u8;
    let start = Instant::now();
    let cpu0 = cpu_time();
    let (mut next_msg, mut next_tick) = (Duration::ZERO, Duration::ZERO);
    let (mut next_text, mut texts) = (Duration::ZERO, 0u16);
    let (mut messages, mut redraws) = (0u64, 0u64);
    let mut render_time = Duration::ZERO;
    let mut queue: Vec<Message> = Vec::new();
    let end = Duration::from_secs(secs);
    loop {
        let now = start.elapsed();
        if now >= end {
            break;
        }
        if now >= next_msg {
            next_msg += Duration::from_millis(20);
            if queue.is_empty() {
                let t = telemetry(now.as_secs_f64());
                queue = enc.poll(now, &t);
                if now >= next_text {
                    next_text += Duration::from_secs(2);
                    texts += 1;
                    queue.extend(link::telemetry::status_text(
                        link::telemetry::Severity::Warning,
                        "statistics: /var/lib/windward/selector.json could not be saved \
                         (No space left on device); the last good state is kept",
                        texts,
                    ));
                }
                queue.reverse();
            }
            let m = queue.pop().unwrap_or(Message::SailingState(
                telemetry(now.as_secs_f64()).sailing.unwrap_or_default(),
            ));
            let header = link::Header {
                seq,
                sysid: 1,
                compid: 1,
            };
            seq = seq.wrapping_add(1);
            if let Ok(bytes) = link::frame::encode_v2(header, m.id(), &m.encode(), None) {
                session.on_bytes(now, &bytes, true);
                messages += 1;
            }
        }
        if now >= next_tick {
            next_tick += FRAME_PERIOD;
            let (_, redraw) = session.on_tick(now, Duration::ZERO);
            if redraw {
                let t0 = Instant::now();
                let app = &session.app;
                let _ = terminal.draw(|f| f.render_widget(Console(app), f.area()));
                render_time += t0.elapsed();
                redraws += 1;
            }
        }
        let wake = next_msg.min(next_tick);
        std::thread::sleep(wake.saturating_sub(start.elapsed()));
    }
    let wall = start.elapsed().as_secs_f64();
    println!(
        "telemetry: {:.1} msg/s over {wall:.1} s, console {width}x{height}",
        messages as f64 / wall
    );
    println!("redraws:   {:.1} /s", redraws as f64 / wall);
    println!(
        "render:    {:.3} ms per frame, {:.2} % of one core",
        render_time.as_secs_f64() * 1e3 / redraws.max(1) as f64,
        render_time.as_secs_f64() / wall * 100.0
    );
    if let (Some(a), Some(b)) = (cpu0, cpu_time()) {
        println!(
            "cpu:       {:.2} % of one core (user + system)",
            (b - a).as_secs_f64() / wall * 100.0
        );
    }
}
