//! Fixed telemetry for the tests: what the boat's encoder sends, through the real encoder.
#![allow(dead_code, missing_docs)]

use std::path::Path;
use std::time::Duration;

use link::dialect::{
    Control, HelmState, Procedure, SailingState, TackEvent, TackEventKind, TaskKind, Wind,
};
use link::telemetry::{
    Attitude, GpsFix, GpsRaw, Health, MissionProgress, Nav, Position, Power, Servos, Status,
    SystemStatus,
};
use link::{Message, RcChannels, RoverMode, Telemetry, TelemetryEncoder, TelemetryRates};
use sailing::Tack;

use app::mission::MissionMap;
use app::state::App;

pub fn mission() -> MissionMap {
    let p = Path::new(env!("CARGO_MANIFEST_DIR")).join("../assets/missions/paper-trial.toml");
    MissionMap::load(&p).expect("mission")
}

/// The boat's HEARTBEAT in `mode`, armed, as its link encodes it.
pub fn boat_heartbeat(mode: RoverMode) -> Message {
    link::telemetry::heartbeat(&Status {
        mode,
        armed: true,
        system_status: SystemStatus::Active,
    })
}

/// The MISSION item that starts task `index` of [`mission`] (the boat's MISSION_CURRENT).
pub fn task_item(index: u16) -> u16 {
    static SEQS: std::sync::OnceLock<Vec<u16>> = std::sync::OnceLock::new();
    SEQS.get_or_init(|| mission().task_seqs)[usize::from(index)]
}

pub fn procedures(running: usize) -> Vec<Procedure> {
    let names = [
        "TackSheetOut",
        "BasicTack",
        "TackIncreaseAngleToWind",
        "BasicJibe",
    ];
    let times: [&[f32]; 4] = [&[12.0, 14.5, 11.0, 13.2], &[18.0, 45.0, 16.5], &[22.0], &[]];
    names
        .iter()
        .enumerate()
        .map(|(i, n)| Procedure {
            index: i as u8,
            count: 4,
            name: (*n).into(),
            weight: if times[i].is_empty() {
                30.03
            } else {
                times[i].iter().sum::<f32>() / times[i].len() as f32
            },
            mean: if times[i].is_empty() {
                f32::NAN
            } else {
                times[i].iter().sum::<f32>() / times[i].len() as f32
            },
            last_times: times[i].to_vec(),
            attempts: times[i].len() as u16 + u16::from(i == 1),
            successes: times[i].len() as u16,
            failures: u16::from(i == 1),
            initial_position: [1, 0, 2, 3][i],
            running: i == running,
            explored: false,
        })
        .collect()
}

pub fn telemetry(mode: RoverMode, t_ms: u32, north_m: f64) -> Telemetry {
    let lat = 50.935 + north_m / 111_195.0;
    Telemetry {
        time_boot_ms: t_ms,
        status: Status {
            mode,
            armed: true,
            system_status: SystemStatus::Active,
        },
        position: Some(Position {
            lat_deg: lat,
            lon_deg: -1.396 + 0.00003,
            heading_deg: Some(315.0),
            v_north: 0.4,
            v_east: -0.4,
        }),
        gps: Some(GpsRaw {
            fix: GpsFix::Fix3d,
            lat_deg: lat,
            lon_deg: -1.396,
            speed: 0.57,
            course_deg: Some(312.0),
            hdop: Some(0.9),
            satellites: Some(11),
        }),
        attitude: Some(Attitude {
            roll_deg: 8.0,
            pitch_deg: 0.0,
            heading_deg: 315.0,
            yaw_rate_dps: 0.0,
        }),
        wind: Some(Wind {
            direction: 2.0,
            speed: 3.1,
            speed_z: 0.0,
        }),
        power: Some(Power {
            voltage: 7.6,
            current: Some(0.4),
            remaining_pct: Some(82),
            load_pct: 12.0,
        }),
        health: Health {
            gps: Some(true),
            compass: Some(true),
            ..Health::default()
        },
        servos: Some(Servos {
            rudder_us: 1480,
            sheet_us: 1150,
        }),
        nav: Some(Nav {
            nav_bearing_deg: 312.0,
            target_bearing_deg: 0.0,
            wp_distance_m: 14.0,
            xtrack_error_m: 0.5,
        }),
        mission: Some(MissionProgress {
            // The boat counts mission items: the item that starts task 2.
            current: task_item(1),
            total: 2,
            active: true,
        }),
        sailing: Some(SailingState {
            time_boot_ms: t_ms,
            apparent_wind_angle: 47.0,
            apparent_wind_speed: 3.4,
            true_wind_direction: 2.0,
            true_wind_speed: 3.1,
            rudder: -2.0,
            sheet: 0.15,
            selector_timeout: 30.0,
            selector_exploration: 0.3,
            task_index: 1,
            helm_state: HelmState::OnTack,
            task_kind: TaskKind::ToWaypoint,
            control: if mode == RoverMode::Manual {
                Control::Gcs
            } else {
                Control::Autopilot
            },
            tack: Some(Tack::Starboard),
            strategy: link::dialect::Strategy::Adaptive,
        }),
        procedures: procedures(0),
        ..Telemetry::default()
    }
}

pub fn tack_events() -> Vec<Message> {
    let ev = |t: u32, name: &str, kind, dur: f32, attempt| {
        Message::TackEvent(TackEvent {
            time_boot_ms: t,
            duration: dur,
            kind,
            procedure_index: 0,
            procedure_name: name.into(),
            tack: Some(Tack::Port),
            attempt,
            origin: link::dialect::TackOrigin::Navigation,
        })
    };
    vec![
        ev(61_000, "BasicTack", TackEventKind::Started, 0.0, 1),
        ev(91_000, "BasicTack", TackEventKind::Failed, 30.0, 1),
        ev(91_000, "TackSheetOut", TackEventKind::Started, 0.0, 2),
        ev(103_500, "TackSheetOut", TackEventKind::Succeeded, 12.5, 2),
        // The boat names no procedure for the whole manoeuvre.
        ev(103_500, "", TackEventKind::Completed, 42.5, 2),
    ]
}

/// The boat's clock of a message (`time_boot_ms`), for the tack events.
fn boot_ms(m: &Message) -> u32 {
    match m {
        Message::TackEvent(e) => e.time_boot_ms,
        _ => 0,
    }
}

/// The tack events of [`tack_events`] due by the boat's clock `t_ms` and not sent yet (the
/// boat sends each as it happens, so its clock never goes back: the console takes a clock
/// that goes back for a restart).
pub fn tack_events_due(sent: &mut usize, t_ms: u32, last: bool) -> Vec<Message> {
    let all = tack_events();
    let due: Vec<Message> = all[*sent..]
        .iter()
        .take_while(|m| last || boot_ms(m) <= t_ms)
        .cloned()
        .collect();
    *sent += due.len();
    due
}

/// An App fed 60 s of telemetry at the encoder's rates plus tack events.
pub fn fed_app(mode: RoverMode) -> App {
    let mut app = App::new(Some(mission()));
    let mut enc = TelemetryEncoder::new(TelemetryRates::default(), RcChannels::default());
    let mut seq = 0u8;
    let mut parser = link::FrameParser::new();
    let mut feed = |app: &mut App, now: Duration, m: &Message| {
        let bytes = frame(seq, m);
        seq = seq.wrapping_add(1);
        for f in parser.parse_all(&bytes) {
            app.receive(now, &f.expect("valid frame"));
        }
    };
    let mut sent = 0;
    for i in 0..600u32 {
        let now = Duration::from_millis(u64::from(i) * 100);
        let t_ms = 40_000 + i * 100;
        let t = telemetry(mode, t_ms, -10.0 + f64::from(i) * 0.02);
        for m in enc.poll(now, &t) {
            feed(&mut app, now, &m);
        }
        for m in tack_events_due(&mut sent, t_ms, i == 599) {
            feed(&mut app, now, &m);
        }
    }
    app.tick(Duration::from_secs(60));
    app
}

/// The boat's frame of a message (system 1, component 1).
pub fn frame(seq: u8, m: &Message) -> Vec<u8> {
    let boat = link::Header {
        seq,
        sysid: 1,
        compid: 1,
    };
    link::testkit::frame(boat, m)
}

/// The first timestamp of the synthetic logs: 2025-12-06T05:46:40Z.
pub const T0: u64 = 1_765_000_000_000_000;

/// The bytes of a .tlog of `(µs after T0, message)` records (frames from system 1).
pub fn tlog_bytes(records: &[(u64, Message)]) -> Vec<u8> {
    let mut out = Vec::new();
    for (i, (dt, m)) in records.iter().enumerate() {
        out.extend_from_slice(&(T0 + dt).to_be_bytes());
        out.extend_from_slice(&frame(i as u8, m));
    }
    out
}

/// Two minutes of a sail at 10 Hz through the boat's telemetry encoder, no fix for the first
/// second (position 0,0), the tack events of [`tack_events`] as the boat's clock reaches them.
pub fn sail_records() -> Vec<(u64, Message)> {
    let mut enc = TelemetryEncoder::new(TelemetryRates::default(), RcChannels::default());
    let mut out = Vec::new();
    let mut sent = 0;
    for i in 0..1200u32 {
        let now = Duration::from_millis(u64::from(i) * 100);
        let mut t = telemetry(RoverMode::Auto, 40_000 + i * 100, f64::from(i) * 0.05);
        if i < 10
            && let Some(p) = &mut t.position
        {
            p.lat_deg = 0.0;
            p.lon_deg = 0.0;
        }
        let us = now.as_micros() as u64;
        for m in enc.poll(now, &t) {
            out.push((us, m));
        }
        for m in tack_events_due(&mut sent, 40_000 + i * 100, false) {
            out.push((us, m));
        }
    }
    out
}

/// [`sail_records`] as .tlog bytes.
pub fn sail_log() -> Vec<u8> {
    tlog_bytes(&sail_records())
}

/// A fresh temporary directory for one test.
pub fn tmp_dir(name: &str) -> std::path::PathBuf {
    let d = std::env::temp_dir().join(format!("windward-app-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).expect("tmp dir");
    d
}

/// Writes `contents` to the file `name` in `dir`: its path, as text.
pub fn file(dir: &Path, name: &str, contents: &str) -> String {
    let path = dir.join(name);
    std::fs::write(&path, contents).expect("write a test file");
    path.display().to_string()
}
