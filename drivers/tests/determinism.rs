//! Same scenario, start, obstacles and seed: a bit-identical run. Another seed: another run.
mod common;
use common::*;
use drivers::{Boat, Readings, SimObstacle, Simulator, TruthState};

fn run(name: &str, seed: u64) -> Vec<(TruthState, Readings)> {
    let sc = scenario(name);
    let obstacles = vec![SimObstacle {
        x: -20.0,
        y: 25.0,
        radius: 2.0,
    }];
    let mut sim = Simulator::new(&sc, start(310.0, 0.6), obstacles, seed);
    let mut out = Vec::new();
    for i in 0..3000 {
        let t = sim.truth();
        let heading = if (i / 300) % 2 == 0 { 310.0 } else { 50.0 };
        sim.command(hold_heading(&t, heading));
        // An odd advance now and then: remainders are carried deterministically too.
        sim.advance(if i % 7 == 0 { 0.13 } else { 0.1 });
        if i % 10 == 0 {
            out.push((sim.truth(), sim.readings()));
        }
    }
    out
}

fn bits(v: &[(TruthState, Readings)]) -> String {
    // Debug prints f64 exactly (shortest round-trip form), so equal strings mean equal bits.
    format!("{v:?}")
}

/// The printed form of the truth and of the readings as they were before the IMU reported
/// the sea's motion (pitch and heave acceleration): what the recorded fingerprints hold. The
/// new fields are a sensor's view drawn from a stream of their own; the physics and every
/// other reading stay bit for bit, and [`motion_bits`] pins the new fields apart.
fn bits_before_motion(v: &[(TruthState, Readings)]) -> String {
    mod before {
        #![allow(dead_code)]
        /// `drivers::ImuReading` before pitch and heave (same name: same printed form).
        #[derive(Debug)]
        pub struct ImuReading {
            pub time: f64,
            pub heading: f64,
            pub rate_of_turn: f64,
            pub roll: f64,
        }
        /// `drivers::Readings` with that IMU reading.
        #[derive(Debug)]
        pub struct Readings {
            pub time: f64,
            pub gps: Option<drivers::GpsFix>,
            pub imu: Option<ImuReading>,
            pub vane: Option<drivers::VaneReading>,
            pub battery: Option<drivers::BatteryReading>,
            pub control: drivers::Controller,
            pub rc_selector_us: Option<u16>,
            pub obstacles: Vec<drivers::ObstacleSighting>,
        }
    }
    let old: Vec<(TruthState, before::Readings)> = v
        .iter()
        .map(|(t, r)| {
            (
                *t,
                before::Readings {
                    time: r.time,
                    gps: r.gps,
                    imu: r.imu.map(|m| before::ImuReading {
                        time: m.time,
                        heading: m.heading,
                        rate_of_turn: m.rate_of_turn,
                        roll: m.roll,
                    }),
                    vane: r.vane,
                    battery: r.battery,
                    control: r.control,
                    rc_selector_us: r.rc_selector_us,
                    obstacles: r.obstacles.clone(),
                },
            )
        })
        .collect();
    format!("{old:?}")
}

/// The IMU's pitch and heave acceleration of a run, printed exactly.
fn motion_bits(v: &[(TruthState, Readings)]) -> String {
    let m: Vec<_> = v
        .iter()
        .filter_map(|(_, r)| r.imu.map(|m| (m.pitch, m.heave_acceleration)))
        .collect();
    format!("{m:?}")
}

#[test]
fn same_seed_same_run_bit_for_bit() {
    for name in ["light-chop", "shifty", "dying-breeze"] {
        let a = run(name, 42);
        let b = run(name, 42);
        assert_eq!(bits(&a), bits(&b), "{name}");
    }
}

#[test]
fn another_seed_another_run() {
    let a = run("light-chop", 1);
    let b = run("light-chop", 2);
    assert_ne!(a.last().map(|x| x.0.x), b.last().map(|x| x.0.x));
}

/// A fingerprint of a run's exact text ([`sailing::fingerprint::fnv1a64`]).
fn fingerprint(text: &str) -> u64 {
    sailing::fingerprint::fnv1a64(text.as_bytes())
}

/// What the simulator produces is pinned, not only repeatable: a refactor of the physics or the
/// sensors that changes one bit of a run fails here. A deliberate change of the model updates
/// these fingerprints (print them with `--nocapture`) and the figures measured with it; so does
/// a new field of the readings (their printed form is fingerprinted: `rc_selector_us` did).
/// The IMU's pitch and heave acceleration (issue 15) are printed apart
/// ([`bits_before_motion`], [`motion_bits`]): these fingerprints did not move when they came.
/// x86-64 only: another target's libm may round a last bit differently.
#[cfg(target_arch = "x86_64")]
#[test]
fn runs_match_their_recorded_fingerprints() {
    let recorded = [
        ("light-chop", 0xb98b_af81_9528_fcd2),
        ("shifty", 0xde19_10c7_d500_68fb),
        ("dying-breeze", 0xbc3d_464d_eaba_153a),
    ];
    let mut now = Vec::new();
    for (name, _) in recorded {
        now.push((name, fingerprint(&bits_before_motion(&run(name, 42)))));
    }
    println!("{now:#x?}");
    assert_eq!(now, recorded);
}

/// The IMU's view of the sea is pinned too (recorded when it came, issue 15), apart from the
/// physics' fingerprints above. x86-64 only.
#[cfg(target_arch = "x86_64")]
#[test]
fn the_imu_motion_matches_its_recorded_fingerprints() {
    let recorded = [
        ("light-chop", 0xf090_6253_2d55_120d),
        ("shifty", 0x0401_ae00_fd0e_f5c9),
    ];
    let mut now = Vec::new();
    for (name, _) in recorded {
        now.push((name, fingerprint(&motion_bits(&run(name, 42)))));
    }
    println!("{now:#x?}");
    assert_eq!(now, recorded);
}
