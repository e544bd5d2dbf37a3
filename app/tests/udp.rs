//! End to end over real UDP sockets: a boat made of the link crate's own `LinkCore` (the code the
//! autopilot serves its link with) and the console's connection and session.

mod common;

use std::time::Duration;

use ratatui::crossterm::event::{KeyCode, KeyEvent, KeyModifiers};
use tokio::net::UdpSocket;

use app::outgoing::Encoder;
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
    let mut session = Session::new(App::new(Some(common::mission())), Encoder::new(None));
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
            io.tx.send(f).await.expect("send");
        }
        while let Ok((bytes, dgram)) = io.rx.try_recv() {
            session.on_bytes(start.elapsed(), &bytes, dgram);
        }
        if !pressed && session.app.link_up() && session.app.procedures.len() == 4 {
            assert_eq!(session.app.mode_display(), ModeDisplay::Auto);
            for f in session.on_key(
                now,
                KeyEvent::new(KeyCode::Char('m'), KeyModifiers::NONE),
                bnow.unix,
            ) {
                io.tx.send(f).await.expect("send");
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
