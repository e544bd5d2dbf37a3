//! Manual and automatic modes, orders cut off, and the fallback on timeout, through the helm.

mod common;

use autopilot::config::BoatConfig;
use autopilot::helm::selector::Scripted;
use autopilot::helm::{AbandonReason, Helm, HelmEvent, HelmState, Mode, Order};
use common::KinematicBoat;
use sailing::Tack;

const TO_STARBOARD: Order = Order::ChangeTack {
    to: Tack::Starboard,
};

fn helm(timeout: f64) -> Helm {
    let mut c = BoatConfig::default();
    c.tack.strategy = autopilot::helm::Strategy::Paper;
    c.tack.timeout_s = timeout;
    c.tack.exploration = 0.0;
    Helm::new(&c.helm_params()).expect("helm")
}

fn no_rng() -> Scripted {
    Scripted::new(vec![0.5])
}

fn recorded_attempts(h: &Helm) -> u32 {
    h.selector().ranking().iter().map(|r| r.attempts).sum()
}

#[test]
fn manual_mode_commands_nothing_and_records_nothing() {
    let mut h = helm(30.0);
    let mut boat = KinematicBoat::new(50.0);
    let mut rng = no_rng();
    for _ in 0..600 {
        let out = boat.step(&mut h, Mode::Manual, TO_STARBOARD, &mut rng);
        assert_eq!(out.command, None);
        assert_eq!(out.state, HelmState::Off);
        assert!(out.events.is_empty(), "{:?}", out.events);
    }
    assert_eq!(recorded_attempts(&h), 0);
    assert_eq!(h.current_procedure(), None);
}

#[test]
fn takeover_abandons_the_running_attempt_without_a_record() {
    let mut h = helm(30.0);
    let mut boat = KinematicBoat::new(50.0);
    let mut rng = no_rng();
    let first = boat.step(&mut h, Mode::Auto, TO_STARBOARD, &mut rng);
    assert!(matches!(
        first.events[0],
        HelmEvent::AttemptStarted {
            procedure: "BasicTack",
            ..
        }
    ));
    boat.step(&mut h, Mode::Auto, TO_STARBOARD, &mut rng);
    let taken = boat.step(&mut h, Mode::Manual, TO_STARBOARD, &mut rng);
    assert_eq!(taken.command, None);
    assert!(matches!(
        taken.events.as_slice(),
        [HelmEvent::AttemptAbandoned {
            reason: AbandonReason::Manual,
            procedure: "BasicTack",
            ..
        }]
    ));
    // The human sails the boat onto the new tack meanwhile: nothing is recorded.
    boat.heading = 310.0;
    for _ in 0..50 {
        let out = boat.step(&mut h, Mode::Manual, TO_STARBOARD, &mut rng);
        assert!(out.events.is_empty());
    }
    assert_eq!(recorded_attempts(&h), 0);
}

#[test]
fn back_in_auto_it_starts_clean() {
    let mut h = helm(30.0);
    let mut boat = KinematicBoat::new(50.0);
    let mut rng = no_rng();
    for _ in 0..5 {
        boat.step(&mut h, Mode::Auto, TO_STARBOARD, &mut rng);
    }
    boat.step(&mut h, Mode::Manual, TO_STARBOARD, &mut rng);
    let back = boat.step(&mut h, Mode::Auto, TO_STARBOARD, &mut rng);
    // A fresh order: a new first attempt, timed from now.
    assert!(matches!(
        back.events.as_slice(),
        [HelmEvent::AttemptStarted { attempt: 1, .. }]
    ));
    let mut done = None;
    for _ in 0..300 {
        let out = boat.step(&mut h, Mode::Auto, TO_STARBOARD, &mut rng);
        for e in out.events {
            if let HelmEvent::TackCompleted { duration, .. } = e {
                done = Some(duration);
            }
        }
        if done.is_some() {
            break;
        }
    }
    let d = done.expect("tack completed");
    assert!(d < 15.0, "timed from the return to auto: {d}");
    assert_eq!(recorded_attempts(&h), 1);
}

#[test]
fn a_new_order_cuts_the_attempt_off_unrecorded() {
    let mut h = helm(30.0);
    let mut boat = KinematicBoat::new(50.0);
    let mut rng = no_rng();
    boat.step(&mut h, Mode::Auto, TO_STARBOARD, &mut rng);
    let out = boat.step(&mut h, Mode::Auto, Order::Hold { heading: 50.0 }, &mut rng);
    assert!(matches!(
        out.events.as_slice(),
        [HelmEvent::AttemptAbandoned {
            reason: AbandonReason::NewOrder,
            ..
        }]
    ));
    assert_eq!(out.state, HelmState::Holding);
    assert_eq!(recorded_attempts(&h), 0);
}

#[test]
fn timeout_falls_back_to_the_next_procedure() {
    // A boat that cannot turn: every attempt times out, and the list is cycled.
    let mut h = helm(2.0);
    let boat = KinematicBoat::new(50.0);
    let mut rng = no_rng();
    let mut failed = Vec::new();
    let mut started = Vec::new();
    for i in 0..=70 {
        let mut input = boat.input(Mode::Auto, TO_STARBOARD);
        input.time = i as f64 * 0.1;
        for e in h.step(&input, &mut rng).events {
            match e {
                HelmEvent::AttemptFailed {
                    procedure,
                    recorded,
                    ..
                } => {
                    assert_eq!(recorded, 3.0);
                    failed.push(procedure)
                }
                HelmEvent::AttemptStarted { procedure, .. } => started.push(procedure),
                _ => {}
            }
        }
    }
    assert_eq!(
        started,
        [
            "BasicTack",
            "TackSheetOut",
            "TackIncreaseAngleToWind",
            "SeaJibe"
        ]
    );
    assert_eq!(failed.len(), 3);
    assert_eq!(recorded_attempts(&h), 3);
}

#[test]
fn an_order_already_satisfied_starts_nothing() {
    let mut h = helm(30.0);
    let mut boat = KinematicBoat::new(290.0); // starboard tack already, 58 deg apparent
    let mut rng = no_rng();
    let out = boat.step(&mut h, Mode::Auto, TO_STARBOARD, &mut rng);
    assert!(out.events.is_empty());
    assert_eq!(
        out.state,
        HelmState::OnTack {
            tack: Tack::Starboard
        }
    );
    assert_eq!(recorded_attempts(&h), 0);
}

#[test]
fn holding_a_heading_steers_towards_it() {
    let mut h = helm(30.0);
    let mut boat = KinematicBoat::new(90.0);
    let mut rng = no_rng();
    for _ in 0..300 {
        boat.step(&mut h, Mode::Auto, Order::Hold { heading: 120.0 }, &mut rng);
    }
    assert!((boat.heading - 120.0).abs() < 1.0, "{}", boat.heading);
}
