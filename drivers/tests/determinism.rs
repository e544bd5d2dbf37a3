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
        now.push((name, fingerprint(&bits(&run(name, 42)))));
    }
    println!("{now:#x?}");
    assert_eq!(now, recorded);
}
