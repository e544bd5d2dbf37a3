//! Tacks and jibes emerge from the physics: the reference procedures (full rudder, sheet from
//! the sail table; complete when the apparent wind is on the new side within [50, 120] deg;
//! timeout 30 s), emulated here, over 30 seeds per scenario.
//!
//! Measured with the committed constants (success rate, mean time of the successes):
//!
//! | scenario | BasicTack | TackIncreaseAngleToWind | BasicJibe |
//! |---|---|---|---|
//! | medium-flat | 100 %, 3.0 s | 100 %, 9.6 s | 100 %, 3.4 s |
//! | light-chop | 40 %, 10.2 s | 3 %, 17.1 s | 100 %, 6.9 s |
//! | light-flat | 100 %, 7.1 s | 100 %, 17.5 s | 100 %, 8.9 s |
//! | strong-gusty | 83 %, 4.7 s | 63 %, 10.5 s | 100 %, 3.1 s |
//! | shifty | 97 %, 3.8 s | 100 %, 10.6 s | 100 %, 4.2 s |
mod common;
use common::*;

#[test]
fn tacks_work_in_a_medium_breeze_and_often_fail_in_light_chop() {
    let (medium, medium_time) = success_rate(&scenario("medium-flat"), Manoeuvre::BasicTack, 0..30);
    let (chop, _) = success_rate(&scenario("light-chop"), Manoeuvre::BasicTack, 0..30);
    assert!(medium >= 0.95, "medium-flat: {medium}");
    assert!(
        (2.5..=8.0).contains(&medium_time),
        "medium-flat tack time {medium_time}"
    );
    assert!(chop <= 0.70, "light-chop: {chop}");
    assert!(
        chop >= 0.1,
        "light-chop should not make tacking impossible: {chop}"
    );
}

#[test]
fn jibes_nearly_always_work_but_take_longer() {
    for name in ["medium-flat", "light-chop"] {
        let sc = scenario(name);
        let (jibe, jibe_time) = success_rate(&sc, Manoeuvre::BasicJibe, 0..30);
        let (_, tack_time) = success_rate(&sc, Manoeuvre::BasicTack, 0..30);
        assert!(jibe >= 0.9, "{name}: jibe {jibe}");
        if name == "medium-flat" {
            assert!(
                jibe_time > tack_time,
                "{name}: jibe {jibe_time} s, tack {tack_time} s"
            );
        }
    }
}

#[test]
fn a_boat_in_irons_falls_back_onto_its_old_tack() {
    // A failed tack in light chop: the boat stops head to wind and falls back, ending the
    // 30 s on the old tack (apparent wind over starboard again) rather than on the new one.
    use drivers::{Boat, Simulator};
    let sc = scenario("light-chop");
    let mut failures = 0;
    let mut back_on_old_tack = 0;
    for seed in 0..30 {
        let mut sim = Simulator::new(&sc, start(310.0, 0.6), Vec::new(), seed);
        for _ in 0..200 {
            let t = sim.truth();
            sim.command(hold_heading(&t, 310.0));
            sim.advance(0.1);
        }
        if manoeuvre(&mut sim, Manoeuvre::BasicTack, 30.0).is_none() {
            failures += 1;
            if sim.truth().apparent_wind.angle > 0.0 {
                back_on_old_tack += 1;
            }
        }
    }
    assert!(failures > 0);
    assert!(
        back_on_old_tack * 2 >= failures,
        "{back_on_old_tack} of {failures}"
    );
}
