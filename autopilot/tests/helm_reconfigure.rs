//! A helm rebuilt with new parameters (`Helm::take_over`) during a change of tack: the attempt
//! under way is abandoned, the boat finishes the tack under the new values, and nothing of
//! that order is recorded.

mod common;

use autopilot::config::BoatConfig;
use autopilot::helm::selector::Scripted;
use autopilot::helm::{
    AbandonReason, Helm, HelmEvent, HelmParams, HelmState, Mode, Order, Strategy,
};
use common::KinematicBoat;
use sailing::Tack;

const TO_STARBOARD: Order = Order::ChangeTack {
    to: Tack::Starboard,
};

fn config(timeout: f64) -> HelmParams {
    let mut c = BoatConfig::default();
    c.tack.strategy = Strategy::Paper;
    c.tack.timeout_s = timeout;
    c.tack.exploration = 0.0;
    c.helm_params()
}

fn recorded_attempts(h: &Helm) -> u32 {
    h.selector().ranking().iter().map(|r| r.attempts).sum()
}

/// Runs `steps` steps, returning every event.
fn sail(h: &mut Helm, boat: &mut KinematicBoat, steps: usize) -> Vec<HelmEvent> {
    let mut rng = Scripted::new(vec![0.5]);
    (0..steps)
        .flat_map(|_| boat.step(h, Mode::Auto, TO_STARBOARD, &mut rng).events)
        .collect()
}

#[test]
fn a_tack_under_way_is_finished_unrecorded_under_the_new_values() {
    let mut h = Helm::new(&config(30.0)).expect("helm");
    let mut boat = KinematicBoat::new(50.0);
    sail(&mut h, &mut boat, 5);
    assert!(matches!(h.state(), HelmState::Manoeuvring { .. }));
    let mut changed = config(30.0);
    changed.pid.kp = 0.7;
    let mut next = Helm::new(&changed).expect("helm");
    next.take_over(&h);
    assert_eq!(next.current_procedure(), Some("BasicTack"), "not restarted");
    let events = sail(&mut next, &mut boat, 600);
    assert!(
        matches!(events.first(), Some(HelmEvent::AttemptAbandoned {
            reason: AbandonReason::Reconfigured,
            procedure: "BasicTack",
            elapsed,
            ..
        }) if (*elapsed - 0.4).abs() < 1e-9),
        "{events:?}"
    );
    assert!(
        matches!(events.last(), Some(HelmEvent::TackCompleted { duration, .. }) if *duration > 0.5),
        "the tack is finished, its time from the order: {events:?}"
    );
    assert!(
        !events.iter().any(|e| matches!(
            e,
            HelmEvent::AttemptStarted { .. } | HelmEvent::AttemptSucceeded { .. }
        )),
        "{events:?}"
    );
    assert_eq!(recorded_attempts(&next), 0);
    assert_eq!(
        next.state(),
        HelmState::OnTack {
            tack: Tack::Starboard
        }
    );
}

#[test]
fn a_timeout_after_the_change_falls_back_unrecorded() {
    // A boat that cannot turn: the attempt taken over times out and the next in the list is
    // tried, and neither is recorded.
    let mut h = Helm::new(&config(2.0)).expect("helm");
    let boat = KinematicBoat::new(50.0);
    let mut rng = Scripted::new(vec![0.5]);
    let step = |h: &mut Helm, i: usize, rng: &mut Scripted| {
        let mut input = boat.input(Mode::Auto, TO_STARBOARD);
        input.time = i as f64 * 0.1;
        h.step(&input, rng).events
    };
    for i in 0..5 {
        step(&mut h, i, &mut rng);
    }
    let mut next = Helm::new(&config(2.0)).expect("helm");
    next.take_over(&h);
    let events: Vec<HelmEvent> = (5..=30)
        .flat_map(|i| step(&mut next, i, &mut rng))
        .collect();
    let started: Vec<&str> = events
        .iter()
        .filter_map(|e| match e {
            HelmEvent::AttemptStarted { procedure, .. } => Some(*procedure),
            _ => None,
        })
        .collect();
    assert_eq!(started, ["TackSheetOut"]);
    assert!(
        !events
            .iter()
            .any(|e| matches!(e, HelmEvent::AttemptFailed { .. })),
        "{events:?}"
    );
    assert_eq!(
        events
            .iter()
            .filter(|e| matches!(
                e,
                HelmEvent::AttemptAbandoned {
                    reason: AbandonReason::Reconfigured,
                    ..
                }
            ))
            .count(),
        2
    );
    assert_eq!(recorded_attempts(&next), 0);
}

#[test]
fn a_helm_holding_a_heading_takes_over_without_an_event() {
    let mut h = Helm::new(&config(30.0)).expect("helm");
    let mut boat = KinematicBoat::new(50.0);
    let mut rng = Scripted::new(vec![0.5]);
    boat.step(&mut h, Mode::Auto, Order::Hold { heading: 50.0 }, &mut rng);
    let mut next = Helm::new(&config(30.0)).expect("helm");
    next.take_over(&h);
    assert_eq!(next.state(), HelmState::Holding);
    let out = boat.step(
        &mut next,
        Mode::Auto,
        Order::Hold { heading: 50.0 },
        &mut rng,
    );
    assert!(out.events.is_empty(), "{:?}", out.events);
}
