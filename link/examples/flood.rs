//! Measures the link under hostile traffic, on loopback only, and prints the figures:
//!
//! 1. telemetry frames a second received by the real ground station, before and under a flood
//!    of 10,000 datagrams a second from 64 ports (half garbage, half valid-looking frames that
//!    spoof the station: heartbeats, parameter requests, commands, RC overrides), without and
//!    with signing;
//! 2. boat frames sent per request under 1,000 PARAM_REQUEST_LIST a second from one peer, and
//!    how many of them reached the real station;
//! 3. the process's CPU (the link task is all that runs) before and after heartbeats from
//!    65,536 (system, component) identities.
//!
//! ```text
//! cargo run --release -p link --example flood [-- --seconds S]
//! ```
//! Each window lasts S seconds (default 5); the whole run about 9 S seconds. It uses only the
//! link's public API and its `testkit` (the same ground-station frames and parameter tables as
//! the link's tests).

use std::net::{SocketAddr, UdpSocket as StdUdpSocket};
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

use link::core::LinkConfig;
use link::dialect::command::CommandLong;
use link::dialect::{CommandResult, Message};
use link::frame::{Header, encode_message};
use link::signing::{Signing, SigningKey};
use link::testkit::{
    GCS, Server, full_telemetry, param_request_list, param_table, rc_override, sender, serve,
};
use link::{FrameParser, ParamTable, Transport, Uplink, unix_now};
use tokio::net::UdpSocket;

const STATION: Header = GCS;
const FLOOD_PORTS: usize = 64;
const FLOOD_RATE: u32 = 10_000;
const PARAMS: usize = 30;

fn main() {
    let seconds = match parse_seconds() {
        Ok(s) => s,
        Err(e) => {
            eprintln!("flood: {e}");
            std::process::exit(2);
        }
    };
    let rt = match tokio::runtime::Builder::new_current_thread()
        .enable_all()
        .build()
    {
        Ok(rt) => rt,
        Err(e) => {
            eprintln!("flood: cannot start tokio: {e}");
            std::process::exit(1);
        }
    };
    let window = Duration::from_secs_f64(seconds);
    rt.block_on(async {
        println!("windows of {seconds} s, loopback only");
        flood(window, false).await;
        flood(window, true).await;
        request_flood(window).await;
        identities(window).await;
    });
}

fn parse_seconds() -> Result<f64, String> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    match args.as_slice() {
        [] => Ok(5.0),
        [flag, v] if flag == "--seconds" => match v.parse::<f64>() {
            Ok(s) if (0.5..=600.0).contains(&s) => Ok(s),
            _ => Err(format!(
                "--seconds: expected a number of seconds in [0.5, 600], got {v:?}"
            )),
        },
        _ => Err(format!("usage: flood [--seconds S], got {args:?}")),
    }
}

fn params() -> ParamTable {
    param_table(
        (0..PARAMS).map(|i| (format!("PARAM_{i:02}"), 1.0)),
        0.0,
        10.0,
    )
}

fn heartbeat() -> Message {
    link::connection::gcs_heartbeat()
}

fn encode(h: Header, m: &Message, signer: Option<&mut Signing>) -> Vec<u8> {
    encode_message(h, m, signer, unix_now()).unwrap_or_default()
}

fn signing(key: &SigningKey, link_id: u8) -> Signing {
    link::testkit::signing(key, link_id, unix_now())
}

/// A running boat: the link on a listening socket, and an owner that acknowledges every
/// command as the autopilot does.
struct Boat {
    addr: SocketAddr,
    stats: tokio::sync::watch::Receiver<link::LinkStats>,
    owner: tokio::task::JoinHandle<()>,
    server: Server,
}

async fn boat(signing: Option<Signing>) -> Option<Boat> {
    let sock = UdpSocket::bind("127.0.0.1:0").await.ok()?;
    let addr = sock.local_addr().ok()?;
    let config = LinkConfig {
        params: params(),
        ..LinkConfig::default()
    };
    let (mut link, server) = serve(config, signing, vec![Transport::UdpIn(sock)]);
    let stats = link.stats.clone();
    let owner = tokio::spawn(async move {
        let mut tick = tokio::time::interval(Duration::from_millis(100));
        loop {
            tick.tick().await;
            link.downlink.telemetry(full_telemetry());
            while let Ok(u) = link.uplink.try_recv() {
                if let Uplink::Command(req) = u
                    && let Some(ack) = req.ack(CommandResult::Accepted)
                {
                    link.downlink.send(ack);
                }
            }
        }
    });
    Some(Boat {
        addr,
        stats,
        owner,
        server,
    })
}

impl Boat {
    async fn stop(self) {
        self.owner.abort();
        self.server.stop().await;
    }
}

/// Frames received by a station over a window, by kind.
#[derive(Debug, Default, Clone, Copy)]
struct Received {
    /// Every frame.
    frames: u64,
    /// PARAM_VALUE, COMMAND_ACK and STATUSTEXT: answers (to the station or to others).
    answers: u64,
}

impl Received {
    /// The telemetry frames: all but the answers.
    fn telemetry(&self) -> u64 {
        self.frames - self.answers
    }
}

/// The real station: a GCS heartbeat every second (signed with `signer`), and what it
/// receives over `window`.
async fn station_window(
    sock: &UdpSocket,
    signer: &mut Option<Signing>,
    window: Duration,
) -> Received {
    let mut got = Received::default();
    let mut buf = [0u8; 2048];
    let end = tokio::time::Instant::now() + window;
    let mut next_beat = tokio::time::Instant::now();
    loop {
        let now = tokio::time::Instant::now();
        if now >= end {
            return got;
        }
        if now >= next_beat {
            let _ = sock
                .send(&encode(STATION, &heartbeat(), signer.as_mut()))
                .await;
            next_beat += Duration::from_secs(1);
        }
        let until = end.min(next_beat);
        if let Ok(Ok(n)) = tokio::time::timeout_at(until, sock.recv(&mut buf)).await {
            count(&mut got, &buf[..n]);
        }
    }
}

/// Counts the frames of a datagram.
fn count(got: &mut Received, datagram: &[u8]) {
    for f in FrameParser::new().parse_all(datagram).into_iter().flatten() {
        got.frames += 1;
        if let Ok(m) = f.message()
            && matches!(m.name(), "PARAM_VALUE" | "COMMAND_ACK" | "STATUSTEXT")
        {
            got.answers += 1;
        }
    }
}

/// Sends `datagrams` round-robin from `sockets` at `rate` a second until `stop`.
fn spawn_sender(
    target: SocketAddr,
    sockets: Vec<StdUdpSocket>,
    datagrams: Vec<Vec<u8>>,
    rate: u32,
    stop: Arc<AtomicBool>,
) -> std::thread::JoinHandle<u64> {
    std::thread::spawn(move || {
        let per_ms = (rate / 1000).max(1) as usize;
        let start = Instant::now();
        let mut sent = 0u64;
        let mut i = 0usize;
        let mut ms = 0u64;
        while !stop.load(Ordering::Relaxed) && !sockets.is_empty() && !datagrams.is_empty() {
            for _ in 0..per_ms {
                let s = &sockets[i % sockets.len()];
                let d = &datagrams[i % datagrams.len()];
                if s.send_to(d, target).is_ok() {
                    sent += 1;
                }
                i += 1;
            }
            ms += 1;
            let due = start + Duration::from_millis(ms);
            if let Some(wait) = due.checked_duration_since(Instant::now()) {
                std::thread::sleep(wait);
            }
        }
        sent
    })
}

fn sockets(n: usize) -> Vec<StdUdpSocket> {
    (0..n)
        .filter_map(|_| StdUdpSocket::bind("127.0.0.1:0").ok())
        .collect()
}

/// Half garbage, half valid frames that look like the station's (unsigned, or signed with a
/// wrong key when `forge`).
fn hostile_datagrams(forge: bool) -> Vec<Vec<u8>> {
    let mut wrong = forge.then(|| signing(&SigningKey::from_passphrase("not the key"), 7));
    let rc = rc_override(1900, u16::MAX);
    let command = Message::CommandLong(CommandLong {
        target_system: 1,
        target_component: 1,
        command: 44100,
        ..CommandLong::default()
    });
    let valid = [heartbeat(), param_request_list(), command, rc];
    let mut out = Vec::new();
    for (i, m) in valid.iter().enumerate() {
        let h = Header {
            seq: i as u8,
            ..STATION
        };
        out.push(encode(h, m, wrong.as_mut()));
        out.push(vec![0x55; 1 + i]);
        out.push(vec![0xfd, 9, 0, 0, i as u8, 255, 190, 0, 0, 0]);
        out.push(encode(h, m, wrong.as_mut()));
    }
    out
}

async fn flood(window: Duration, signed: bool) {
    let key = SigningKey::from_passphrase("flood measurement");
    let boat_signing = signed.then(|| signing(&key, 0));
    let Some(boat) = boat(boat_signing).await else {
        eprintln!("flood: cannot start the boat");
        return;
    };
    let Ok(sock) = UdpSocket::bind("127.0.0.1:0").await else {
        return;
    };
    if sock.connect(boat.addr).await.is_err() {
        return;
    }
    let mut station_signing = signed.then(|| signing(&key, 1));
    let _ = station_window(&sock, &mut station_signing, Duration::from_secs(1)).await;
    let before = station_window(&sock, &mut station_signing, window).await;
    let stop = Arc::new(AtomicBool::new(false));
    let sender = spawn_sender(
        boat.addr,
        sockets(FLOOD_PORTS),
        hostile_datagrams(signed),
        FLOOD_RATE,
        stop.clone(),
    );
    let during = station_window(&sock, &mut station_signing, window).await;
    stop.store(true, Ordering::Relaxed);
    let sent = sender.join().unwrap_or(0);
    let s = window.as_secs_f64();
    let stats = boat.stats.borrow().clone();
    println!(
        "flood {}: station telemetry {:.1} frames/s before, {:.1} frames/s under {:.0} datagrams/s \
         from {FLOOD_PORTS} ports ({:.0} %); answers to the station under the flood: {} \
         (boat: {} frames received, {} refused)",
        if signed { "signed  " } else { "unsigned" },
        before.telemetry() as f64 / s,
        during.telemetry() as f64 / s,
        sent as f64 / s,
        100.0 * during.telemetry() as f64 / (before.telemetry().max(1)) as f64,
        during.answers,
        stats.rx_frames,
        stats.refused.total(),
    );
    boat.stop().await;
}

async fn request_flood(window: Duration) {
    let Some(boat) = boat(None).await else {
        return;
    };
    let (Ok(station), Ok(attacker)) = (
        UdpSocket::bind("127.0.0.1:0").await,
        UdpSocket::bind("127.0.0.1:0").await,
    ) else {
        return;
    };
    if station.connect(boat.addr).await.is_err() || attacker.connect(boat.addr).await.is_err() {
        return;
    }
    let mut none = None;
    let _ = station_window(&station, &mut none, Duration::from_secs(1)).await;
    let tx = |b: &Boat| b.stats.borrow().tx_frames;
    let t0 = tx(&boat);
    let quiet = station_window(&station, &mut none, window).await;
    let telemetry_frames = tx(&boat) - t0;
    // The attacker asks for the list 1,000 times a second and drains what comes back.
    let h = Header {
        sysid: 254,
        ..STATION
    };
    let request = encode(h, &param_request_list(), None);
    let attacker = Arc::new(attacker);
    let flooder = attacker.clone();
    let stop = Arc::new(AtomicBool::new(false));
    let stop_flood = stop.clone();
    let flood = tokio::spawn(async move {
        let mut requests = 0u64;
        let mut tick = tokio::time::interval(Duration::from_millis(10));
        while !stop_flood.load(Ordering::Relaxed) {
            tick.tick().await;
            for _ in 0..10 {
                if flooder.send(&request).await.is_ok() {
                    requests += 1;
                }
            }
        }
        requests
    });
    let drain = attacker.clone();
    let stop_drain = stop.clone();
    let drain = tokio::spawn(async move {
        let mut buf = [0u8; 2048];
        let mut got = Received::default();
        while !stop_drain.load(Ordering::Relaxed) {
            if let Ok(Ok(n)) =
                tokio::time::timeout(Duration::from_millis(100), drain.recv(&mut buf)).await
            {
                count(&mut got, &buf[..n]);
            }
        }
        got
    });
    let t1 = tx(&boat);
    let during = station_window(&station, &mut none, window).await;
    stop.store(true, Ordering::Relaxed);
    let requests = flood.await.unwrap_or(0);
    let flood_frames = tx(&boat) - t1;
    let to_attacker = drain.await.unwrap_or_default();
    let extra = flood_frames.saturating_sub(telemetry_frames);
    println!(
        "request flood: {requests} PARAM_REQUEST_LIST in {:.0} s ({PARAMS} parameters): the boat \
         sent {extra} frames more than its telemetry, {:.3} per request; the real station \
         received {} frames ({} before), {} of them answers; the asker received {} answers",
        window.as_secs_f64(),
        extra as f64 / requests.max(1) as f64,
        during.frames,
        quiet.frames,
        during.answers,
        to_attacker.answers,
    );
    boat.stop().await;
}

/// CPU time of this process (user + system) from /proc/self/stat.
fn cpu_time() -> Option<Duration> {
    let stat = std::fs::read_to_string("/proc/self/stat").ok()?;
    let after = stat.rsplit_once(')')?.1;
    let fields: Vec<&str> = after.split_whitespace().collect();
    let utime: u64 = fields.get(11)?.parse().ok()?;
    let stime: u64 = fields.get(12)?.parse().ok()?;
    let tck = std::process::Command::new("getconf")
        .arg("CLK_TCK")
        .output()
        .ok()
        .and_then(|o| String::from_utf8(o.stdout).ok()?.trim().parse::<u64>().ok())
        .unwrap_or(100);
    Some(Duration::from_secs_f64((utime + stime) as f64 / tck as f64))
}

async fn cpu_over(window: Duration) -> Option<f64> {
    let c0 = cpu_time()?;
    let t0 = Instant::now();
    tokio::time::sleep(window).await;
    let c1 = cpu_time()?;
    Some(100.0 * (c1 - c0).as_secs_f64() / t0.elapsed().as_secs_f64())
}

async fn identities(window: Duration) {
    let Some(boat) = boat(None).await else {
        return;
    };
    let before = cpu_over(window).await;
    let Ok(socket) = StdUdpSocket::bind("127.0.0.1:0") else {
        return;
    };
    let target = boat.addr;
    let burst = std::thread::spawn(move || {
        for id in 0..=u16::MAX {
            let _ = socket.send_to(&encode(sender(id), &heartbeat(), None), target);
            if id % 64 == 0 {
                std::thread::sleep(Duration::from_millis(1));
            }
        }
    });
    while !burst.is_finished() {
        tokio::time::sleep(Duration::from_millis(50)).await;
    }
    tokio::time::sleep(Duration::from_secs(1)).await;
    let received = boat.stats.borrow().rx_frames;
    let after = cpu_over(window).await;
    let tracked = boat.stats.borrow().streams.len();
    let pct = |x: Option<f64>| x.map_or("unknown".to_owned(), |x| format!("{x:.1} %"));
    println!(
        "identities: CPU {} of a core before, {} after heartbeats from 65,536 (system, \
         component) pairs ({received} received, {tracked} tracked)",
        pct(before),
        pct(after),
    );
    boat.stop().await;
}
