//! The control timeouts through the whole boat side: MAVLink frames into the link, its uplink
//! into the vessel, the vessel's servo commands and modes out. The vessel's mode logic alone
//! decides RC override expiry (channel by channel) and ground-station loss, on the boat's clock,
//! with one boundary rule: timed out once `now - last >= timeout` (RC_TIMEOUT 1 s,
//! FS_GCS_TIMEOUT 5 s by default).

use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use autopilot::modes::VehicleMode;
use autopilot::runtime::{
    Backend, LinkOptions, LoopOptions, OpenLink, SimBackend, control_loop, handle_uplink,
    open_link, sim_vessel,
};
use autopilot::vessel::{GroundCommand, Vessel};
use drivers::boat::{Commands, Readings};
use link::core::{LinkConfig, LinkCore, Now};
use link::dialect::generated::{MavMessage, RC_CHANNELS_OVERRIDE_DATA};
use link::parser::FrameParser;

/// A time just short of a whole one, exactly representable.
const EPS: f64 = 1.0 / 1024.0;
/// Rudder full to starboard, us: 40 degrees with the default limit.
const FULL_STARBOARD_US: u16 = 2000;
/// Sheet pulse of 0.2 (fairly close-hauled), us.
const SHEET_US: u16 = 1200;

fn assets() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../assets")
}

fn vessel() -> (Vessel, SimBackend) {
    let a = assets();
    sim_vessel(
        &a.join("scenarios/medium-flat.toml"),
        &a.join("missions/paper-trial.toml"),
        &a.join("boat.toml"),
        1,
        "config",
    )
    .expect("vessel")
}

fn frame(seq: u8, msg: &MavMessage) -> Vec<u8> {
    let header = link::frame::Header {
        seq,
        sysid: 255,
        compid: 190,
    };
    let msg = link::Message::Common(Box::new(msg.clone()));
    link::frame::encode_message(header, &msg, None, std::time::Duration::ZERO).expect("encoded")
}

/// A ground station's heartbeat, as the console sends it.
fn gcs_heartbeat() -> MavMessage {
    match link::connection::gcs_heartbeat() {
        link::Message::Common(m) => *m,
        other => panic!("a common message: {other:?}"),
    }
}

/// An override of channel 1 (rudder) and 3 (sheet); 65535 is "ignore", 0 "release".
fn rc(ch1: u16, ch3: u16) -> MavMessage {
    MavMessage::RC_CHANNELS_OVERRIDE(RC_CHANNELS_OVERRIDE_DATA {
        chan1_raw: ch1,
        chan2_raw: u16::MAX,
        chan3_raw: ch3,
        chan4_raw: u16::MAX,
        chan5_raw: u16::MAX,
        chan6_raw: u16::MAX,
        chan7_raw: u16::MAX,
        chan8_raw: u16::MAX,
        target_system: 1,
        target_component: 1,
        ..Default::default()
    })
}

/// The boat side with explicit times: a sans-IO link whose clock is the boat's, a vessel in
/// Manual on the simulated boat's readings, stepped at the times the test names.
struct Boat {
    link: LinkCore,
    vessel: Vessel,
    readings: Readings,
    seq: u8,
}

impl Boat {
    fn manual() -> Self {
        let (mut vessel, mut sim) = vessel();
        let readings = sim.readings();
        vessel.command(GroundCommand::SetMode(VehicleMode::Manual));
        let mut boat = Self {
            link: LinkCore::new(LinkConfig::default(), None),
            vessel,
            readings,
            seq: 0,
        };
        boat.step(0.0);
        assert_eq!(boat.vessel.mode(), VehicleMode::Manual);
        boat
    }

    /// A frame arriving from the ground station at boat time `t` (after the step at `t`).
    fn receive(&mut self, t: f64, msg: &MavMessage) {
        let now = Now {
            mono: Duration::from_secs_f64(t),
            unix: Duration::from_secs(1_800_000_000) + Duration::from_secs_f64(t),
        };
        self.seq = self.seq.wrapping_add(1);
        let bytes = frame(self.seq, msg);
        self.link
            .receive_bytes(now, &mut FrameParser::new(), &bytes, true);
        self.link.poll(now);
        let mut missions = autopilot::runtime::mission_store::MissionStore::in_memory(&self.vessel);
        for u in self.link.take_uplink() {
            handle_uplink(&mut self.vessel, &mut missions, u);
        }
    }

    /// One control step at boat time `t`: the servo commands.
    fn step(&mut self, t: f64) -> Commands {
        self.readings.time = t;
        let s = self.vessel.step(&self.readings);
        s.commands.expect("the ground station steers in Manual")
    }
}

#[test]
fn an_rc_override_expires_at_exactly_its_timeout() {
    let mut b = Boat::manual();
    b.receive(0.0, &rc(FULL_STARBOARD_US, u16::MAX));
    assert_eq!(b.step(0.5).rudder_deg, 40.0);
    assert_eq!(
        b.step(1.0 - EPS).rudder_deg,
        40.0,
        "just before the timeout"
    );
    assert_eq!(
        b.step(1.0).rudder_deg,
        0.0,
        "at exactly the timeout: centred"
    );
    assert_eq!(b.step(1.0 + EPS).rudder_deg, 0.0, "after it");
}

#[test]
fn the_ground_station_is_lost_at_exactly_its_timeout() {
    let mut b = Boat::manual();
    b.receive(0.0, &gcs_heartbeat());
    b.step(5.0 - EPS);
    assert_eq!(
        b.vessel.mode(),
        VehicleMode::Manual,
        "just before the timeout"
    );
    b.readings.time = 5.0;
    let s = b.vessel.step(&b.readings);
    assert!(s.modes.gcs_lost, "at exactly the timeout");
    assert_eq!(b.vessel.mode(), VehicleMode::Auto, "the failsafe action");
}

#[test]
fn a_released_rudder_is_centred_while_sheet_overrides_keep_coming() {
    let mut b = Boat::manual();
    b.receive(0.0, &rc(FULL_STARBOARD_US, SHEET_US));
    let c = b.step(0.25);
    assert_eq!(c.rudder_deg, 40.0);
    assert!((c.sheet - 0.2).abs() < 1e-9);
    // The rudder released (0), the sheet renewed at 4 Hz: rudder centred at once, sheet held.
    for k in 1..=20 {
        let t = 0.25 * f64::from(k);
        b.receive(t, &rc(0, SHEET_US));
        let c = b.step(t + 0.125);
        assert_eq!(c.rudder_deg, 0.0, "released rudder at {t} s");
        assert!((c.sheet - 0.2).abs() < 1e-9, "sheet at {t} s: {}", c.sheet);
    }
}

#[test]
fn an_expired_rudder_is_centred_while_sheet_overrides_keep_coming() {
    let mut b = Boat::manual();
    b.receive(0.0, &rc(FULL_STARBOARD_US, SHEET_US));
    // Only the sheet is renewed (the rudder's field is "ignore"): the rudder's override ends a
    // timeout after it was last set, whatever the sheet does.
    for k in 1..=20 {
        let t = 0.25 * f64::from(k);
        b.receive(t, &rc(u16::MAX, SHEET_US));
        let c = b.step(t);
        let expected = if t < 1.0 { 40.0 } else { 0.0 };
        assert_eq!(c.rudder_deg, expected, "rudder at {t} s");
        assert!((c.sheet - 0.2).abs() < 1e-9, "sheet at {t} s: {}", c.sheet);
    }
}

/// `autopilot sim --realtime --speed 10` in small: the control loop sped up ten times, a
/// ground station sending its heartbeat at 1 Hz of wall time, that is 10 boat seconds apart,
/// twice FS_GCS_TIMEOUT. The ground station is heard all along: no loss, the boat stays in
/// Manual.
#[tokio::test]
async fn at_speed_10_one_hz_heartbeats_are_no_loss() {
    const SPEED: f64 = 10.0;
    const BEATS: u8 = 4;
    let (mut vessel, mut boat) = vessel();
    vessel.command(GroundCommand::SetMode(VehicleMode::Manual));
    let (stop_link, link_stopped) = tokio::sync::oneshot::channel::<()>();
    let opts = LinkOptions {
        addresses: vec!["udpin:127.0.0.1:0".into()],
        ..LinkOptions::default()
    };
    let OpenLink {
        handle: mut link,
        udp_addr,
        ..
    } = open_link(&mut vessel, &opts, async {
        let _ = link_stopped.await;
    })
    .await
    .expect("link");
    let boat_addr = udp_addr.expect("bound");
    let station = tokio::net::UdpSocket::bind("127.0.0.1:0")
        .await
        .expect("socket");
    let (stop_loop, loop_stopped) = tokio::sync::oneshot::channel::<()>();
    let station_task = async {
        let start = Instant::now();
        for k in 0..BEATS {
            station
                .send_to(&frame(k, &gcs_heartbeat()), boat_addr)
                .await
                .expect("send");
            tokio::time::sleep(Duration::from_secs(1)).await;
        }
        let _ = stop_loop.send(());
        start.elapsed()
    };
    let loop_opts = LoopOptions {
        speed: SPEED,
        ..LoopOptions::default()
    };
    let control = control_loop(&mut vessel, &mut boat, &mut link, &loop_opts, async {
        let _ = loop_stopped.await;
    });
    let (wall, ()) = tokio::join!(station_task, control);
    let _ = stop_link.send(());
    // The test means something only if the heartbeats were more than FS_GCS_TIMEOUT boat
    // seconds apart.
    let boat_seconds = boat.readings().time;
    let apart = boat_seconds / wall.as_secs_f64();
    let timeout = vessel.params().modes.gcs_timeout_s;
    assert!(
        apart > timeout,
        "heartbeats only {apart:.1} boat s apart ({boat_seconds:.1} boat s in {wall:?})"
    );
    assert_eq!(
        vessel.mode(),
        VehicleMode::Manual,
        "a false ground-station loss"
    );
}
