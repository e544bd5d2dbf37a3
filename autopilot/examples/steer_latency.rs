//! How fast a ground station steering by RC override sees its command take effect, and what
//! the downlink costs a 57,600-baud radio, signed.
//!
//! ```text
//! cargo run --release -p autopilot --example steer_latency -- [--seconds 60] [--auto-seconds 20]
//! ```
//! Sails the simulated boat (medium-flat, the paper's mission) in real time through the
//! runtime's own control loop and link, as `autopilot sim --realtime --signing-key FILE`
//! does, on `udpin:127.0.0.1:0`; a ground station on a UDP socket signs with the same key,
//! sends its heartbeat at 1 Hz, listens `--auto-seconds` in Auto (downlink bytes), then asks for
//! Manual and steers for `--seconds`: an RC override every 200 ms (MAVProxy's 5 Hz), the
//! rudder moved to another pulse every 0.3-0.7 s, sent at once when it moves. Prints the time
//! from each move to the first SERVO_OUTPUT_RAW showing it (p50, p99, max) and the downlink's
//! bytes per second in Auto and while steering, against the radio's capacity (5,760 B/s raw)
//! and the telemetry budget (`link::streams::DOWNLINK_BUDGET_BYTES_PER_S`).

use autopilot::runtime::{LinkOptions, SimHostOptions, start_sim_with};
use link::dialect::command::{CommandLong, MAV_CMD_DO_SET_MODE};
use link::dialect::generated::MavMessage;
use link::rc::mapping::override_message;
use link::signing::{MemoryTimestampStore, Signing, SigningConfig, SigningKey};
use link::streams::DOWNLINK_BUDGET_BYTES_PER_S;
use link::{Connection, Message, unix_now};
use std::path::Path;
use std::time::{Duration, Instant};
use tokio::net::UdpSocket;

const PASSPHRASE: &str = "windward steer latency";
/// A 57,600-baud serial port: 10 bits a byte.
const RADIO_RAW_BYTES_PER_S: f64 = 5760.0;

struct Args {
    seconds: f64,
    auto_seconds: f64,
}

fn args() -> Result<Args, String> {
    let mut a = Args {
        seconds: 60.0,
        auto_seconds: 20.0,
    };
    let mut it = std::env::args().skip(1);
    while let Some(flag) = it.next() {
        let mut value = |name: &str| -> Result<f64, String> {
            let v = it
                .next()
                .ok_or(format!("{name}: a number of seconds expected"))?;
            match v.parse::<f64>() {
                Ok(x) if x.is_finite() && (1.0..=3600.0).contains(&x) => Ok(x),
                _ => Err(format!("{name}: within [1, 3600] s expected, got {v}")),
            }
        };
        match flag.as_str() {
            "--seconds" => a.seconds = value("--seconds")?,
            "--auto-seconds" => a.auto_seconds = value("--auto-seconds")?,
            other => return Err(format!("unknown flag {other} (--seconds, --auto-seconds)")),
        }
    }
    Ok(a)
}

fn percentile(sorted: &[f64], p: f64) -> f64 {
    if sorted.is_empty() {
        return f64::NAN;
    }
    let i = ((sorted.len() - 1) as f64 * p).round() as usize;
    sorted[i.min(sorted.len() - 1)]
}

/// The ground station's end: its socket, its signed connection.
struct Ground {
    socket: UdpSocket,
    conn: Connection,
    bytes_in: u64,
}

impl Ground {
    async fn send(&mut self, m: &Message) -> Result<(), String> {
        let f = self.conn.send(m, unix_now()).map_err(|e| e.to_string())?;
        self.socket.send(&f).await.map_err(|e| e.to_string())?;
        Ok(())
    }

    /// The rudder output pulses of the SERVO_OUTPUT_RAWs in what arrives within `wait`.
    async fn receive(&mut self, wait: Duration) -> Vec<u16> {
        let mut buf = [0u8; 2048];
        let mut out = Vec::new();
        let Ok(Ok(n)) = tokio::time::timeout(wait, self.socket.recv(&mut buf)).await else {
            return out;
        };
        self.bytes_in += n as u64;
        for f in self.conn.receive(&buf[..n], true).into_iter().flatten() {
            if let Ok(Message::Common(m)) = f.message()
                && let MavMessage::SERVO_OUTPUT_RAW(s) = *m
            {
                out.push(s.servo1_raw);
            }
        }
        out
    }
}

/// A small deterministic generator for the moves' timing.
fn next(state: &mut u64) -> f64 {
    *state = state
        .wrapping_mul(6_364_136_223_846_793_005)
        .wrapping_add(1_442_695_040_888_963_407);
    (*state >> 11) as f64 / (1u64 << 53) as f64
}

async fn run(a: Args) -> Result<(), String> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let dir = std::env::temp_dir().join(format!("windward-steer-{}", std::process::id()));
    std::fs::create_dir_all(&dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    let key_path = dir.join("key");
    std::fs::write(&key_path, PASSPHRASE).map_err(|e| e.to_string())?;
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        std::fs::set_permissions(&key_path, std::fs::Permissions::from_mode(0o600))
            .map_err(|e| e.to_string())?;
    }
    let host = start_sim_with(
        SimHostOptions {
            scenario: root.join("assets/scenarios/medium-flat.toml"),
            mission: root.join("assets/missions/paper-trial.toml"),
            config: root.join("assets/boat.toml"),
            seed: 1,
            links: Vec::new(),
        },
        LinkOptions {
            addresses: vec!["udpin:127.0.0.1:0".into()],
            signing_key: Some(key_path),
            ..LinkOptions::default()
        },
    )
    .await?;
    let addr = host.udp_addr().ok_or("no udp address")?;

    let socket = UdpSocket::bind("127.0.0.1:0")
        .await
        .map_err(|e| e.to_string())?;
    socket.connect(addr).await.map_err(|e| e.to_string())?;
    let signing = Signing::new(
        SigningConfig::new(SigningKey::from_passphrase(PASSPHRASE)),
        Box::new(MemoryTimestampStore::new()),
        unix_now(),
    )
    .map_err(|e| e.to_string())?;
    let mut g = Ground {
        socket,
        conn: Connection::new(255, 190, Some(signing)),
        bytes_in: 0,
    };
    let start = Instant::now();
    let mut next_beat = Duration::ZERO;
    let heartbeat = link::connection::gcs_heartbeat();

    // Auto: listen (after 3 s to settle), counting bytes.
    let mut auto_bytes = 0;
    let auto_from = Duration::from_secs(3);
    let auto_to = auto_from + Duration::from_secs_f64(a.auto_seconds);
    while start.elapsed() < auto_to {
        if start.elapsed() >= next_beat {
            g.send(&heartbeat).await?;
            next_beat += Duration::from_secs(1);
        }
        if start.elapsed() < auto_from {
            auto_bytes = g.bytes_in;
        }
        g.receive(Duration::from_millis(20)).await;
    }
    let auto_rate = (g.bytes_in - auto_bytes) as f64 / a.auto_seconds;

    // Manual, steered.
    let manual = Message::CommandLong(CommandLong {
        target_system: 1,
        target_component: 1,
        command: MAV_CMD_DO_SET_MODE,
        confirmation: 0,
        params: [1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
    });
    g.send(&manual).await?;
    let pulses = [1200u16, 1400, 1600, 1800];
    let mut rng = 0x5eed_u64;
    let mut pulse = 1500u16;
    let mut moved_at: Option<Instant> = None;
    let mut next_move = start.elapsed() + Duration::from_secs(1);
    let mut next_override = Duration::ZERO;
    let mut latencies = Vec::new();
    let steer_from = start.elapsed() + Duration::from_secs(1);
    let steer_to = steer_from + Duration::from_secs_f64(a.seconds);
    let mut steer_bytes = None;
    while start.elapsed() < steer_to {
        let now = start.elapsed();
        if now >= steer_from && steer_bytes.is_none() {
            steer_bytes = Some(g.bytes_in);
        }
        if now >= next_beat {
            g.send(&heartbeat).await?;
            next_beat += Duration::from_secs(1);
        }
        let moved = now >= next_move;
        if moved {
            let mut p = pulse;
            while p == pulse {
                p = pulses[(next(&mut rng) * pulses.len() as f64) as usize % pulses.len()];
            }
            pulse = p;
            moved_at = Some(Instant::now());
            next_move = now + Duration::from_secs_f64(0.3 + 0.4 * next(&mut rng));
        }
        if moved || now >= next_override {
            let mut raw = [u16::MAX; 18];
            raw[0] = pulse;
            let m = Message::from(MavMessage::RC_CHANNELS_OVERRIDE(override_message(
                (1, 1),
                raw,
            )));
            g.send(&m).await?;
            next_override = now + Duration::from_millis(200);
        }
        for rudder in g.receive(Duration::from_millis(5)).await {
            if let Some(t) = moved_at
                && rudder.abs_diff(pulse) <= 2
            {
                latencies.push(t.elapsed().as_secs_f64() * 1000.0);
                moved_at = None;
            }
        }
    }
    let steer_rate = (g.bytes_in - steer_bytes.unwrap_or(0)) as f64 / a.seconds;
    host.shutdown().await;
    let _ = std::fs::remove_dir_all(&dir);

    latencies.sort_by(f64::total_cmp);
    println!(
        "RC override -> SERVO_OUTPUT_RAW showing it: {} moves, p50 {:.0} ms, p99 {:.0} ms, max {:.0} ms",
        latencies.len(),
        percentile(&latencies, 0.5),
        percentile(&latencies, 0.99),
        latencies.last().copied().unwrap_or(f64::NAN)
    );
    for (what, rate) in [("Auto", auto_rate), ("steering", steer_rate)] {
        println!(
            "downlink, signed, {what}: {rate:.0} B/s = {:.0} % of a 57,600-baud radio's {RADIO_RAW_BYTES_PER_S:.0} B/s, {:.0} % of the telemetry budget ({DOWNLINK_BUDGET_BYTES_PER_S:.0} B/s)",
            100.0 * rate / RADIO_RAW_BYTES_PER_S,
            100.0 * rate / DOWNLINK_BUDGET_BYTES_PER_S
        );
    }
    Ok(())
}

fn main() -> Result<(), String> {
    let a = args()?;
    let rt = tokio::runtime::Builder::new_current_thread()
        .enable_all()
        .build()
        .map_err(|e| e.to_string())?;
    rt.block_on(run(a))
}
