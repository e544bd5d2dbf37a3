//! The running link on 127.0.0.1, port 0: telemetry out, commands in, a flood that never blocks
//! the owner.

use std::time::Duration;

use link::core::{Downlink, LinkConfig};
use link::dialect::command::CommandLong;
use link::dialect::{CommandAck, CommandResult, Message};
use link::testkit::{GCS, frame, rc_override, serve};
use link::{Command, FrameParser, LinkServer, Telemetry, Transport, Uplink};
use tokio::net::UdpSocket;
use tokio::sync::oneshot;

async fn recv_messages(sock: &UdpSocket, want: &str) -> Vec<Message> {
    let mut buf = [0u8; 2048];
    let mut got = Vec::new();
    let deadline = tokio::time::Instant::now() + Duration::from_secs(5);
    while tokio::time::Instant::now() < deadline {
        let Ok(Ok(n)) = tokio::time::timeout(Duration::from_millis(500), sock.recv(&mut buf)).await
        else {
            continue;
        };
        for f in FrameParser::new()
            .parse_all(&buf[..n])
            .into_iter()
            .flatten()
        {
            if let Ok(m) = f.message() {
                let done = m.name() == want;
                got.push(m);
                if done {
                    return got;
                }
            }
        }
    }
    panic!(
        "no {want} in {:?}",
        got.iter().map(Message::name).collect::<Vec<_>>()
    );
}

#[tokio::test]
async fn udp_round_trip() {
    let boat = UdpSocket::bind("127.0.0.1:0").await.expect("bind");
    let boat_addr = boat.local_addr().expect("addr");
    let (mut link, server) = serve(LinkConfig::default(), None, vec![Transport::UdpIn(boat)]);
    link.downlink.telemetry(Telemetry::default());

    let gcs = UdpSocket::bind("127.0.0.1:0").await.expect("bind");
    gcs.connect(boat_addr).await.expect("connect");
    let cmd = Message::CommandLong(CommandLong {
        target_system: 1,
        target_component: 1,
        command: 44100,
        ..CommandLong::default()
    });
    gcs.send(&frame(GCS, &cmd)).await.expect("send");

    // The command comes up...
    let up = tokio::time::timeout(Duration::from_secs(5), link.uplink.recv())
        .await
        .expect("in time")
        .expect("open");
    let Uplink::Command(req) = up else {
        panic!("{up:?}")
    };
    assert_eq!(req.command, Command::TackNow);
    // ...the owner acks, and the peer (now known) gets the ack and the heartbeat.
    assert!(
        link.downlink
            .send(req.ack(CommandResult::Accepted).expect("ack"))
    );
    let got = recv_messages(&gcs, "COMMAND_ACK").await;
    assert!(got.contains(&Message::CommandAck(CommandAck::new(
        44100,
        CommandResult::Accepted,
        255,
        190
    ))));
    recv_messages(&gcs, "HEARTBEAT").await;

    // A flood of datagrams: the owner's calls stay immediate, extra RC overrides are dropped.
    let bytes = frame(GCS, &rc_override(1500, u16::MAX));
    for _ in 0..2000 {
        let _ = gcs.send(&bytes).await;
    }
    let t0 = std::time::Instant::now();
    for _ in 0..1000 {
        link.downlink.telemetry(Telemetry::default());
        let _ = link.uplink.try_recv();
    }
    assert!(
        t0.elapsed() < Duration::from_millis(200),
        "{:?}",
        t0.elapsed()
    );
    tokio::time::sleep(Duration::from_millis(300)).await;
    let stats = link.stats.borrow().clone();
    assert!(stats.rx_frames > 1000, "{stats:?}");
    assert!(stats.tx_frames > 0);

    server.stop().await;
    let _ = Downlink::Message; // the variant exists for raw messages
}

#[tokio::test]
async fn udpout_sends_to_its_peer() {
    let gcs = UdpSocket::bind("127.0.0.1:0").await.expect("bind");
    let addr: link::LinkAddress = format!("udpout:{}", gcs.local_addr().expect("addr"))
        .parse()
        .expect("address");
    let (stop_tx, stop_rx) = oneshot::channel::<()>();
    let (link, task) = LinkServer::open(LinkConfig::default(), None, &[addr], async {
        let _ = stop_rx.await;
    })
    .await
    .expect("opens");
    link.downlink.telemetry(Telemetry::default());
    recv_messages(&gcs, "HEARTBEAT").await;
    let _ = stop_tx.send(());
    task.await.expect("no panic");
}

#[tokio::test]
async fn bad_addresses_fail_clearly() {
    let addr: link::LinkAddress = "serial:/dev/windward-no-such-port".parse().expect("parses");
    let e = LinkServer::open(LinkConfig::default(), None, &[addr], async {})
        .await
        .expect_err("fails");
    assert!(e.to_string().contains("/dev/windward-no-such-port"), "{e}");
}
