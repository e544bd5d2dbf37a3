//! End to end over real UDP sockets: a boat made of the link crate's own `LinkCore` (the code the
//! autopilot serves its link with) and the console's connection and session.

mod common;

use std::time::Duration;

use ratatui::crossterm::event::{KeyCode, KeyEvent, KeyModifiers};
use tokio::net::UdpSocket;

use app::session::Session;
use app::state::{App, ModeDisplay};
use link::{
    Command, Downlink, FrameParser, LinkAddress, LinkConfig, LinkCore, Now, RoverMode, Uplink,
};

#[tokio::test]
async fn console_decodes_the_boat_and_takes_over() {
    let boat_sock = UdpSocket::bind("127.0.0.1:0").await.expect("bind");
    let boat_addr = boat_sock.local_addr().expect("addr");
    let mut core = LinkCore::new(LinkConfig::default(), None);
    let mut boat_parser = FrameParser::new();
    let mut io = app::connection::open(&LinkAddress::UdpOut(boat_addr.to_string()))
        .await
        .expect("open");
    let mut session = Session::new(App::new(Some(common::mission())), None);
    let start = tokio::time::Instant::now();
    let mut peer = None;
    let mut uplink: Vec<Uplink> = Vec::new();
    let mut pressed = false;
    let mut buf = vec![0u8; 4096];
    while start.elapsed() < Duration::from_secs(8) {
        let now = start.elapsed();
        let bnow = Now {
            mono: now,
            unix: Duration::from_secs(1_700_000_000) + now,
        };
        // Console side.
        let (frames, _) = session.on_tick(now, bnow.unix);
        for f in frames {
            // The first frames may find the socket not yet writable (dropped, as on the boat).
            io.send(&f);
        }
        while let Some(inbound) = io.try_recv() {
            let n = session.on_bytes(start.elapsed(), &inbound.bytes, inbound.peer.is_some());
            io.heard(&inbound, n);
        }
        if !pressed && session.app.link_up() && session.app.procedures.len() == 4 {
            assert_eq!(session.app.mode_display(), ModeDisplay::Auto);
            for f in session.on_key(
                now,
                KeyEvent::new(KeyCode::Char('m'), KeyModifiers::NONE),
                bnow.unix,
            ) {
                io.send(&f);
            }
            assert_eq!(session.app.mode_display(), ModeDisplay::ManualRequested);
            pressed = true;
        }
        // Boat side.
        while let Ok(Ok((n, from))) =
            tokio::time::timeout(Duration::from_millis(1), boat_sock.recv_from(&mut buf)).await
        {
            peer = Some(from);
            core.receive_bytes(bnow, &mut boat_parser, &buf[..n], true);
        }
        let t = common::telemetry(RoverMode::Auto, now.as_millis() as u32, 0.0);
        core.downlink(bnow, Downlink::Telemetry(Box::new(t)));
        core.poll(bnow);
        if let Some(p) = peer {
            for f in core.take_outgoing() {
                boat_sock.send_to(&f, p).await.expect("boat send");
            }
        }
        uplink.extend(core.take_uplink());
        let manual = uplink.iter().any(
            |u| matches!(u, Uplink::Command(c) if c.command == Command::SetMode(RoverMode::Manual)),
        );
        let rc = uplink
            .iter()
            .any(|u| matches!(u, Uplink::RcOverride(o) if o.rudder == link::RcField::Pulse(1500)));
        if pressed && manual && rc {
            assert!(session.app.link.frames > 10);
            let stats = session.link().stats();
            assert!(stats.rx_frames >= session.app.link.frames, "{stats:?}");
            assert_eq!(stats.lost_frames(), 0, "loopback loses nothing");
            assert_eq!(session.app.boat.gps.map(|g| g.1), Some(Some(11)));
            assert!(
                uplink
                    .iter()
                    .any(|u| matches!(u, Uplink::GcsConnected { sysid: 255 }))
            );
            return;
        }
        tokio::time::sleep(Duration::from_millis(20)).await;
    }
    panic!("no takeover seen by the boat: pressed {pressed}, uplink {uplink:?}");
}

/// A frame the console would send, and the boat's HEARTBEAT as the boat frames it.
fn frames() -> (Vec<u8>, Vec<u8>) {
    let mut session = Session::new(App::new(None), None);
    let (console, _) = session.on_tick(Duration::from_secs(10), Duration::from_secs(1_700_000_000));
    let mut core = LinkCore::new(LinkConfig::default(), None);
    let t = common::telemetry(RoverMode::Auto, 0, 0.0);
    let now = Now::default();
    core.downlink(now, Downlink::Telemetry(Box::new(t)));
    core.poll(now);
    let boat = core.take_outgoing().into_iter().next().expect("a frame");
    (console.into_iter().next().expect("a heartbeat"), boat)
}

async fn recv_within(sock: &UdpSocket, ms: u64) -> Option<Vec<u8>> {
    let mut buf = vec![0u8; 4096];
    match tokio::time::timeout(Duration::from_millis(ms), sock.recv_from(&mut buf)).await {
        Ok(Ok((n, _))) => Some(buf[..n].to_vec()),
        _ => None,
    }
}

/// Today's fault: a console listening (`udpin:`) replied to whoever sent the last datagram,
/// garbage included, so one stray datagram took its commands and RC overrides away from the
/// boat. Now the far end is the sender of the last whole frame, as the boat's peers are earned.
#[tokio::test]
async fn a_listening_console_keeps_replying_to_the_boat_after_a_stray_datagram() {
    let (console_frame, boat_frame) = frames();
    let probe = std::net::UdpSocket::bind("127.0.0.1:0").expect("bind");
    let addr = probe.local_addr().expect("addr");
    drop(probe);
    let mut io = app::connection::open(&LinkAddress::UdpIn(addr.to_string()))
        .await
        .expect("open");
    let mut session = Session::new(App::new(None), None);
    let boat = UdpSocket::bind("127.0.0.1:0").await.expect("bind");
    let stranger = UdpSocket::bind("127.0.0.1:0").await.expect("bind");
    boat.send_to(&boat_frame, addr).await.expect("send");
    stranger
        .send_to(b"\xfd\x09garbage", addr)
        .await
        .expect("send");
    let mut got = 0;
    while got < 2 {
        let inbound = tokio::time::timeout(Duration::from_secs(2), io.recv())
            .await
            .expect("in time")
            .expect("open");
        let n = session.on_bytes(Duration::ZERO, &inbound.bytes, inbound.peer.is_some());
        io.heard(&inbound, n);
        got += 1;
    }
    assert!(io.send(&console_frame));
    assert_eq!(recv_within(&boat, 1000).await, Some(console_frame));
    assert_eq!(
        recv_within(&stranger, 200).await,
        None,
        "nothing to the stranger"
    );
}

/// Today's fault: a console sending to the boat (`udpout:`) took in datagrams from any
/// address, so anyone could show it a boat. Now it hears its far end only, as the boat's
/// `udpout:` links do.
#[tokio::test]
async fn a_console_sending_to_the_boat_hears_only_the_boat() {
    let (console_frame, boat_frame) = frames();
    let boat = UdpSocket::bind("127.0.0.1:0").await.expect("bind");
    let boat_addr = boat.local_addr().expect("addr");
    let mut io = app::connection::open(&LinkAddress::UdpOut(boat_addr.to_string()))
        .await
        .expect("open");
    // Let the runtime see the new socket writable.
    tokio::time::sleep(Duration::from_millis(20)).await;
    assert!(io.send(&console_frame));
    let mut buf = vec![0u8; 4096];
    let (_, console_addr) = tokio::time::timeout(Duration::from_secs(2), boat.recv_from(&mut buf))
        .await
        .expect("in time")
        .expect("recv");
    let stranger = UdpSocket::bind("127.0.0.1:0").await.expect("bind");
    stranger
        .send_to(&boat_frame, console_addr)
        .await
        .expect("send");
    tokio::time::sleep(Duration::from_millis(100)).await;
    boat.send_to(&boat_frame, console_addr).await.expect("send");
    let first = tokio::time::timeout(Duration::from_secs(2), io.recv())
        .await
        .expect("in time")
        .expect("open");
    assert_eq!(
        first.peer,
        Some(boat_addr),
        "the stranger's datagram was dropped"
    );
}
