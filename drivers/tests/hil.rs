//! Hardware in the loop: the simulated boat's GPS and IMU emulated on pseudo-terminals and
//! read back through the real serial drivers, their supervision included.
#![cfg(feature = "serial")]

use std::path::PathBuf;
use std::time::Duration;

use drivers::hw::HwConfig;
use drivers::hw::config::GpsTransport;
use drivers::hw::handshake::HandshakeState;
use drivers::sim::SimStart;
use drivers::sim::devices::hil::{HilBoat, HilDevice};
use drivers::sim::scenario::{Fault, FaultKind};
use drivers::{Boat, Commands, FixQuality, Readings, Scenario, Simulator};
use sailing::geo::{LatLon, LocalFrame, Point};

/// 2024-06-01 12:00:00 UTC.
const UTC_START: f64 = 1_717_243_200.0;

fn scenario(faults: Vec<Fault>) -> Scenario {
    let text = "name = \"hil\"\n[weather.wind]\nspeed = 3.0\ndirection = 0.0\n\
         [sensors.gps]\ndropout_probability = 0.0\njump_probability = 0.0\n";
    let mut s = Scenario::from_toml_str(text, "hil").unwrap_or_else(|e| panic!("{e}"));
    s.faults = faults;
    s
}

struct Rig {
    boat: HilBoat,
    dir: PathBuf,
}

impl Drop for Rig {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.dir);
    }
}

fn rig(name: &str, faults: Vec<Fault>) -> Rig {
    let dir = std::env::temp_dir().join(format!("windward-hil-{name}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    let mut hw = HwConfig::default();
    hw.gps.transport = GpsTransport::Serial;
    hw.gps.serial_port = dir.join("gps").to_string_lossy().into_owned();
    hw.imu.port = dir.join("imu").to_string_lossy().into_owned();
    let start = SimStart {
        heading: 90.0,
        speed: 0.5,
        ..SimStart::default()
    };
    let sim = Simulator::new(&scenario(faults), start, Vec::new(), 7);
    let boat = HilBoat::open(sim, hw, UTC_START).unwrap_or_else(|e| panic!("{e}"));
    Rig { boat, dir }
}

/// Sails on a beam reach until `t_end` at a 10 Hz control rate, giving the kernel a moment
/// per tick to carry the bytes; returns the last readings.
fn sail(boat: &mut HilBoat, t_end: f64) -> Readings {
    let mut r = boat.readings();
    while r.time < t_end - 1e-9 {
        boat.command(Commands {
            rudder_deg: 0.0,
            sheet: 0.4,
        });
        boat.advance(0.1);
        std::thread::sleep(Duration::from_micros(500));
        r = boat.readings();
    }
    r
}

#[test]
fn the_drivers_read_the_simulated_sensors_through_the_ptys() {
    let mut rig = rig("read", Vec::new());
    let r = sail(&mut rig.boat, 20.0);
    let s = rig.boat.status();
    assert_eq!(s.gps_configuration, Some(HandshakeState::Done), "{s}");
    assert_eq!((s.gps.opens, s.gps.failures), (1, 0), "{s}");
    assert_eq!((s.imu.opens, s.imu.failures), (1, 0), "{s}");
    assert_eq!(
        s.gps_stats.checksum_errors + s.gps_stats.malformed,
        0,
        "{s}"
    );
    // 5 Hz once configured: most of the 20 s' 100 solutions arrive.
    assert!(s.gps_stats.sentences > 250, "{s}");
    assert!(s.imu_samples > 300, "20 Hz for most of 20 s: {s}");
    let truth = rig.boat.simulator().truth();
    let fix = r.gps.expect("a fix");
    assert_eq!(fix.quality, FixQuality::Fix3d);
    assert!(
        r.time - fix.time <= 0.25,
        "fresh: {} at {}",
        fix.time,
        r.time
    );
    let start = SimStart::default();
    let Point { x, y } = LocalFrame::new(LatLon::new(start.origin_lat, start.origin_lon))
        .to_local(LatLon::new(fix.lat, fix.lon));
    // Within the GPS's noise and the 0.1 s the bytes take, of where the boat is.
    let off = (x - truth.x).hypot(y - truth.y);
    assert!(off < 8.0, "fix {off:.1} m from the boat");
    assert!(
        (fix.speed_over_ground - truth.speed_through_water).abs() < 0.5,
        "{fix:?}"
    );
    let imu = r.imu.expect("an IMU sample");
    assert!(r.time - imu.time <= 0.15);
    assert!(
        sailing::wrap_180(imu.heading - truth.heading).abs() < 5.0,
        "{imu:?} {truth:?}"
    );
}

#[test]
fn an_unplugged_gps_is_reported_then_reopened_and_reconfigured() {
    let mut rig = rig("gps", Vec::new());
    sail(&mut rig.boat, 5.0);
    rig.boat.unplug(HilDevice::Gps);
    let r = sail(&mut rig.boat, 12.0);
    let s = rig.boat.status();
    assert!(!s.gps.open && s.gps.failures >= 1, "{s}");
    let err = s.gps.last_error.clone().unwrap_or_default();
    assert!(
        err.contains("silent") || err.contains("No such file"),
        "{err}"
    );
    let stale = r.gps.expect("the last fix stays");
    assert!(
        r.time - stale.time > 5.0,
        "stale: {} at {}",
        stale.time,
        r.time
    );
    // The IMU never noticed.
    assert_eq!(s.imu.failures, 0, "{s}");
    rig.boat.plug_in(HilDevice::Gps).expect("plug in");
    let r = sail(&mut rig.boat, 20.0);
    let s = rig.boat.status();
    assert!(s.gps.open && s.gps.opens >= 2, "{s}");
    assert_eq!(
        s.gps_configuration,
        Some(HandshakeState::Done),
        "reconfigured: {s}"
    );
    let fix = r.gps.expect("a fix");
    assert!(
        r.time - fix.time <= 0.25,
        "fresh again: {} at {}",
        fix.time,
        r.time
    );
}

#[test]
fn a_silent_imu_is_reported_and_reopened_and_a_replugged_one_reconfigured() {
    let lost = Fault {
        kind: FaultKind::ImuLost,
        start: 5.0,
        end: Some(10.0),
        magnitude: None,
    };
    let mut rig = rig("imu", vec![lost]);
    sail(&mut rig.boat, 9.0);
    let s = rig.boat.status();
    assert!(s.imu.failures >= 1, "{s}");
    assert!(
        s.imu
            .last_error
            .as_deref()
            .unwrap_or("")
            .contains("IMU silent"),
        "{s}"
    );
    let r = sail(&mut rig.boat, 16.0);
    let s = rig.boat.status();
    assert!(s.imu.open && s.imu.opens >= 2, "{s}");
    let imu = r.imu.expect("a sample");
    assert!(
        r.time - imu.time <= 0.15,
        "fresh again: {} at {}",
        imu.time,
        r.time
    );
    // Unplugged and back: the MTi wakes up and is configured again.
    rig.boat.unplug(HilDevice::Imu);
    sail(&mut rig.boat, 20.0);
    assert!(!rig.boat.status().imu.open);
    rig.boat.plug_in(HilDevice::Imu).expect("plug in");
    let r = sail(&mut rig.boat, 28.0);
    let s = rig.boat.status();
    assert!(s.imu.open, "{s}");
    let imu = r.imu.expect("a sample");
    assert!(r.time - imu.time <= 0.15, "fresh after the replug: {s}");
    assert_eq!(s.gps.failures, 0, "the GPS never noticed: {s}");
}

#[test]
fn a_gps_on_i2c_or_a_shared_port_is_refused_naming_the_key() {
    let sim = Simulator::new(&scenario(Vec::new()), SimStart::default(), Vec::new(), 1);
    let e = HilBoat::open(sim.clone(), HwConfig::default(), UTC_START).expect_err("i2c");
    assert!(
        e.to_string()
            .starts_with("hardware.gps.transport: must be \"serial\""),
        "{e}"
    );
    let mut hw = HwConfig::default();
    hw.gps.transport = GpsTransport::Serial;
    hw.gps.serial_port = hw.imu.port.clone();
    let e = HilBoat::open(sim, hw, UTC_START).expect_err("shared");
    assert!(
        e.to_string().starts_with("hardware.imu.port: must differ"),
        "{e}"
    );
}
