//! A stranger cannot blind the ground station nor make the boat flood it: the running link on
//! 127.0.0.1 (port 0) against garbage, unsigned senders and request floods, and the sans-IO
//! core against a flood of identities.

use std::net::SocketAddr;
use std::time::Duration;

use link::core::{LinkConfig, LinkCore};
use link::dialect::Message;
use link::frame::{Header, encode_message};
use link::signing::{Signing, SigningKey};
use link::testkit::{
    GCS, Server, at, messages, numbered_params, param_request_list, param_values, sender, serve,
};
use link::{FrameParser, LinkHandle, LinkStats, Telemetry};
use link::{TelemetryRates, Transport, unix_now};
use tokio::net::UdpSocket;
use tokio::task::JoinHandle;
use tokio::time::{Instant, sleep};

const STATION: Header = GCS;

/// A ground station's heartbeat, as the console sends it.
fn heartbeat() -> Message {
    link::connection::gcs_heartbeat()
}

/// The frame of `m` from `h`, signed by `signer` at the wall clock's time when given.
fn frame(h: Header, m: &Message, signer: Option<&mut Signing>) -> Vec<u8> {
    encode_message(h, m, signer, unix_now()).expect("known")
}

fn signing(key: &SigningKey, link_id: u8) -> Signing {
    link::testkit::signing(key, link_id, unix_now())
}

struct Boat {
    addr: SocketAddr,
    link: LinkHandle,
    server: Server,
}

async fn boat(signing: Option<Signing>) -> Boat {
    let sock = UdpSocket::bind("127.0.0.1:0").await.expect("bind");
    let addr = sock.local_addr().expect("addr");
    // Heartbeats at 20 Hz: enough telemetry to count in a second or two.
    let config = LinkConfig {
        params: numbered_params(10),
        rates: TelemetryRates {
            heartbeat: 20.0,
            ..TelemetryRates::default()
        },
        ..LinkConfig::default()
    };
    let (link, server) = serve(config, signing, vec![Transport::UdpIn(sock)]);
    link.downlink.telemetry(Telemetry::default());
    Boat { addr, link, server }
}

impl Boat {
    async fn stop(self) {
        self.server.stop().await;
    }
}

/// The messages `sock` receives within `d`, by name.
async fn receive_for(sock: &UdpSocket, d: Duration) -> Vec<&'static str> {
    let mut buf = [0u8; 2048];
    let mut got = Vec::new();
    let end = Instant::now() + d;
    while let Ok(Ok(n)) = tokio::time::timeout_at(end, sock.recv(&mut buf)).await {
        for f in FrameParser::new()
            .parse_all(&buf[..n])
            .into_iter()
            .flatten()
        {
            if let Ok(m) = f.message() {
                got.push(m.name());
            }
        }
    }
    got
}

async fn station(boat: SocketAddr) -> UdpSocket {
    let s = UdpSocket::bind("127.0.0.1:0").await.expect("bind");
    s.connect(boat).await.expect("connect");
    s
}

/// Sends `bytes` from `station` every `period` until dropped.
fn keep_sending(
    station: std::sync::Arc<UdpSocket>,
    bytes: Vec<u8>,
    period: Duration,
) -> JoinHandle<()> {
    tokio::spawn(async move {
        loop {
            let _ = station.send(&bytes).await;
            sleep(period).await;
        }
    })
}

/// The telemetry frames the station in control receives in 2 s before and in 2 s during a
/// flood of `floods` (each from its own port, every 20 ms), and the link's statistics after.
async fn telemetry_under_flood(boat: &Boat, floods: Vec<Vec<u8>>) -> (usize, usize, LinkStats) {
    let gcs = std::sync::Arc::new(station(boat.addr).await);
    let hb = frame(STATION, &heartbeat(), None);
    let beat = keep_sending(gcs.clone(), hb, Duration::from_secs(1));
    let before = receive_for(&gcs, Duration::from_secs(2)).await.len();
    let mut strangers = Vec::new();
    for bytes in floods {
        let s = std::sync::Arc::new(station(boat.addr).await);
        strangers.push(keep_sending(s, bytes, Duration::from_millis(20)));
    }
    sleep(Duration::from_millis(200)).await;
    let during = receive_for(&gcs, Duration::from_secs(2)).await.len();
    for s in strangers {
        s.abort();
    }
    beat.abort();
    let stats = boat.link.stats.borrow().clone();
    (before, during, stats)
}

#[tokio::test]
async fn garbage_senders_do_not_blind_the_station() {
    let boat = boat(None).await;
    // 20 strangers (more than the peer table holds) each send one byte every 20 ms.
    let (before, during, stats) = telemetry_under_flood(&boat, vec![vec![0x55]; 20]).await;
    assert!(
        before >= 30,
        "telemetry before the flood: {before} frames in 2 s"
    );
    assert!(
        during * 10 >= before * 7,
        "telemetry during the flood: {during} frames in 2 s, {before} before"
    );
    assert_eq!(stats.peers, 1, "only the station is a peer: {stats:?}");
    boat.stop().await;
}

#[tokio::test]
async fn valid_strangers_do_not_evict_the_station_in_control() {
    let boat = boat(None).await;
    // 24 strangers with valid frames (spoofing the station's identity) take every other place.
    let floods = (0..24u8)
        .map(|i| frame(Header { seq: i, ..STATION }, &heartbeat(), None))
        .collect();
    let (before, during, stats) = telemetry_under_flood(&boat, floods).await;
    assert!(
        during * 10 >= before * 7,
        "telemetry during the flood: {during} frames in 2 s, {before} before"
    );
    assert!(stats.peers <= link::peers::MAX_PEERS, "{stats:?}");
    assert!(stats.peers_evicted > 0, "{stats:?}");
    boat.stop().await;
}

#[tokio::test]
async fn an_unsigned_sender_is_no_peer_when_signing_is_on() {
    let key = SigningKey::from_passphrase("flood");
    let boat = boat(Some(signing(&key, 0))).await;
    // The signed station gets telemetry.
    let gcs = station(boat.addr).await;
    let mut gcs_signing = signing(&key, 1);
    let hb = heartbeat();
    gcs.send(&frame(STATION, &hb, Some(&mut gcs_signing)))
        .await
        .expect("send");
    // A stranger sends unsigned heartbeats and parameter requests (read-only, accepted as
    // such) every 50 ms: it earns nothing.
    let stranger = std::sync::Arc::new(station(boat.addr).await);
    let h = Header {
        sysid: 200,
        ..STATION
    };
    let mut bytes = frame(h, &hb, None);
    bytes.extend(frame(h, &param_request_list(), None));
    let flood = keep_sending(stranger.clone(), bytes, Duration::from_millis(50));
    let (to_station, to_stranger) = tokio::join!(
        receive_for(&gcs, Duration::from_millis(1500)),
        receive_for(&stranger, Duration::from_millis(1500))
    );
    flood.abort();
    assert!(to_station.contains(&"HEARTBEAT"), "{to_station:?}");
    assert!(to_stranger.is_empty(), "{to_stranger:?}");
    boat.stop().await;
}

#[tokio::test]
async fn a_parameter_list_goes_only_to_who_asked_and_a_flood_of_them_is_bounded() {
    let boat = boat(None).await;
    let gcs = std::sync::Arc::new(station(boat.addr).await);
    let beat = keep_sending(
        gcs.clone(),
        frame(STATION, &heartbeat(), None),
        Duration::from_secs(1),
    );
    assert!(
        !receive_for(&gcs, Duration::from_millis(1200))
            .await
            .is_empty()
    );
    // Another peer asks for the list 1000 times in about a second.
    let other = std::sync::Arc::new(station(boat.addr).await);
    let h = Header {
        sysid: 254,
        ..STATION
    };
    let request = frame(h, &param_request_list(), None);
    let flooder = other.clone();
    let flood = tokio::spawn(async move {
        for _ in 0..100 {
            for _ in 0..10 {
                let _ = flooder.send(&request).await;
            }
            sleep(Duration::from_millis(10)).await;
        }
    });
    let t0 = Instant::now();
    let (to_station, to_other) = tokio::join!(
        receive_for(&gcs, Duration::from_secs(2)),
        receive_for(&other, Duration::from_secs(2))
    );
    let elapsed = t0.elapsed().as_secs_f64();
    flood.abort();
    beat.abort();
    let values = |v: &[&str]| v.iter().filter(|n| **n == "PARAM_VALUE").count();
    assert_eq!(values(&to_station), 0, "the station was not asking");
    assert!(to_station.contains(&"HEARTBEAT"), "{to_station:?}");
    let answered = values(&to_other);
    assert!(answered >= 10, "the asker got its list: {answered}");
    // 100 frames at once, 50 a second (LinkConfig's default budget), and the time taken.
    let bound = 100.0 + 50.0 * elapsed;
    assert!(
        (answered as f64) <= bound,
        "{answered} PARAM_VALUE for 1000 requests (bound {bound:.0})"
    );
    let stats = boat.link.stats.borrow().clone();
    assert!(stats.requests_limited > 500, "{stats:?}");
    boat.stop().await;
}

#[test]
fn a_request_flood_on_one_link_costs_bounded_frames() {
    let mut c = LinkCore::new(
        LinkConfig {
            params: numbered_params(10),
            ..LinkConfig::default()
        },
        None,
    );
    let request = frame(STATION, &param_request_list(), None);
    let mut parser = FrameParser::new();
    let mut frames = 0usize;
    // 1,000 requests a second for 20 s, polled every 10 ms.
    for tick in 0..2000u64 {
        for _ in 0..10 {
            c.receive_bytes(at(tick * 10), &mut parser, &request, true);
        }
        c.poll(at(tick * 10));
        frames += param_values(&messages(&c.take_outgoing())).len();
    }
    // The budget: 100 at once, then 50 a second.
    assert!(frames >= 1000, "the link still answers: {frames}");
    assert!(
        frames <= 100 + 50 * 20,
        "{frames} PARAM_VALUE for 20,000 requests"
    );
}

#[test]
fn heartbeat_identities_leave_bounded_tables() {
    let mut c = LinkCore::new(LinkConfig::default(), None);
    let mut parser = FrameParser::new();
    for id in 0..=u16::MAX {
        let bytes = frame(sender(id), &heartbeat(), None);
        c.receive_bytes(at(u64::from(id) / 100), &mut parser, &bytes, true);
    }
    c.poll(at(700));
    let s = c.stats();
    assert!(s.rx_frames >= 65_000, "{}", s.rx_frames);
    assert!(
        s.streams.len() <= link::stats::MAX_STREAMS,
        "{} senders tracked",
        s.streams.len()
    );
    assert!(s.gcs.len() <= 256, "one per system id at most");
}

#[tokio::test]
async fn a_udpout_link_hears_only_its_far_end() {
    let gcs = UdpSocket::bind("127.0.0.1:0").await.expect("bind");
    let sock = UdpSocket::bind("127.0.0.1:0").await.expect("bind");
    let boat_addr = sock.local_addr().expect("addr");
    let (mut link, server) = serve(
        LinkConfig::default(),
        None,
        vec![Transport::UdpOut(sock, gcs.local_addr().expect("addr"))],
    );
    let command = |command| {
        Message::CommandLong(link::dialect::command::CommandLong {
            target_system: 1,
            target_component: 1,
            command,
            ..Default::default()
        })
    };
    let stranger = UdpSocket::bind("127.0.0.1:0").await.expect("bind");
    // A stranger's command (reset the selector) is not heard; the far end's (tack) is.
    let reset = frame(STATION, &command(44101), None);
    stranger.send_to(&reset, boat_addr).await.expect("send");
    sleep(Duration::from_millis(200)).await;
    let tack = frame(STATION, &command(44100), None);
    gcs.send_to(&tack, boat_addr).await.expect("send");
    let up = tokio::time::timeout(Duration::from_secs(5), link.uplink.recv())
        .await
        .expect("in time")
        .expect("open");
    assert!(
        matches!(&up, link::Uplink::Command(r) if r.command == link::Command::TackNow),
        "{up:?}"
    );
    server.stop().await;
}
