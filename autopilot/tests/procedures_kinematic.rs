//! Each tack procedure sailed by the real helm on a kinematic boat.

mod common;

use autopilot::config::BoatConfig;
use autopilot::helm::selector::Scripted;
use autopilot::helm::{Helm, HelmEvent, HelmState, Mode, Order};
use common::KinematicBoat;
use sailing::{Tack, signed_difference};

fn helm_with(procedures: &[&str]) -> Helm {
    let mut config = BoatConfig::default();
    config.tack.procedures = procedures.iter().map(|s| s.to_string()).collect();
    config.tack.exploration = 0.0;
    Helm::new(&config.helm_params()).expect("helm")
}

/// Sails a change to starboard tack from close hauled on port tack (wind from the north,
/// heading 050) and returns the headings seen and the events.
fn sail(procedure: &str) -> (Vec<f64>, Vec<HelmEvent>, HelmState) {
    let (headings, _, events, state) = sail_with_rudder(procedure);
    (headings, events, state)
}

/// [`sail`], with the rudder angles commanded too.
fn sail_with_rudder(procedure: &str) -> (Vec<f64>, Vec<f64>, Vec<HelmEvent>, HelmState) {
    let mut helm = helm_with(&[procedure]);
    let mut boat = KinematicBoat::new(50.0);
    let mut rng = Scripted::new(vec![0.5]);
    let order = Order::ChangeTack {
        to: Tack::Starboard,
    };
    let (mut headings, mut rudders, mut events) = (Vec::new(), Vec::new(), Vec::new());
    let mut state = HelmState::Off;
    for _ in 0..400 {
        let out = boat.step(&mut helm, Mode::Auto, order, &mut rng);
        headings.push(boat.heading);
        rudders.extend(out.command.map(|c| c.rudder_deg));
        events.extend(out.events);
        state = out.state;
        if matches!(state, HelmState::OnTack { .. }) {
            break;
        }
    }
    (headings, rudders, events, state)
}

/// The change ended on starboard tack after bearing away: through east and south
/// (downwind), never through north.
fn assert_jibed(headings: &[f64], state: HelmState) {
    assert_eq!(
        state,
        HelmState::OnTack {
            tack: Tack::Starboard
        }
    );
    assert!(headings.iter().any(|&h| (h - 180.0).abs() < 10.0));
    assert!(headings.iter().all(|&h| (40.0..=350.0).contains(&h)));
}

fn succeeded(events: &[HelmEvent], name: &str) -> f64 {
    events
        .iter()
        .find_map(|e| match e {
            HelmEvent::AttemptSucceeded {
                procedure,
                duration,
                ..
            } if *procedure == name => Some(*duration),
            _ => None,
        })
        .unwrap_or_else(|| panic!("{name} did not succeed: {events:?}"))
}

#[test]
fn basic_tack_crosses_head_to_wind() {
    let (headings, events, state) = sail("BasicTack");
    assert_eq!(
        state,
        HelmState::OnTack {
            tack: Tack::Starboard
        }
    );
    // The heading goes down through north (the wind) to the other tack: it never passes south.
    assert!(
        headings
            .iter()
            .all(|&h| signed_difference(h, 0.0).abs() < 90.0)
    );
    assert!(headings.iter().any(|&h| signed_difference(h, 0.0) < -30.0));
    let d = succeeded(&events, "BasicTack");
    assert!(d > 1.0 && d < 15.0, "{d}");
}

#[test]
fn basic_jibe_crosses_downwind() {
    let (headings, events, state) = sail("BasicJibe");
    assert_jibed(&headings, state);
    succeeded(&events, "BasicJibe");
}

#[test]
fn tack_increase_angle_to_wind_bears_away_first() {
    let (headings, events, state) = sail("TackIncreaseAngleToWind");
    assert_eq!(
        state,
        HelmState::OnTack {
            tack: Tack::Starboard
        }
    );
    // During its 4 s (40 steps) it bears away from 050 towards 80 deg off the wind.
    let early_max = headings[..40].iter().cloned().fold(0.0, f64::max);
    assert!(early_max > 65.0, "bore away only to {early_max}");
    assert!(headings[..40].iter().all(|&h| h > 45.0 && h < 100.0));
    // Then it tacks through the wind.
    assert!(
        headings[40..]
            .iter()
            .any(|&h| signed_difference(h, 0.0) < -30.0)
    );
    let d = succeeded(&events, "TackIncreaseAngleToWind");
    assert!(d > 4.0, "{d}");
}

#[test]
fn tack_sheet_out_eases_the_sheet() {
    let mut eased = helm_with(&["TackSheetOut"]);
    let mut plain = helm_with(&["BasicTack"]);
    let boat = KinematicBoat::new(50.0);
    let order = Order::ChangeTack {
        to: Tack::Starboard,
    };
    let mut rng = Scripted::new(vec![0.5]);
    let a = eased.step(&boat.input(Mode::Auto, order), &mut rng);
    let b = plain.step(&boat.input(Mode::Auto, order), &mut rng);
    let (a, b) = (a.command.expect("cmd"), b.command.expect("cmd"));
    assert_eq!(a.rudder_deg, b.rudder_deg);
    assert_eq!(a.rudder_deg, -40.0);
    assert!(
        (a.sheet - b.sheet - 0.2).abs() < 1e-9,
        "{} {}",
        a.sheet,
        b.sheet
    );
}

#[test]
fn sea_jibe_crosses_downwind_without_full_lock_at_first() {
    let (headings, rudders, events, state) = sail_with_rudder("SeaJibe");
    assert_jibed(&headings, state);
    // Away from the wind (from port tack to starboard: to starboard), half lock to start,
    // within the limit throughout.
    assert_eq!(rudders.first().copied(), Some(20.0));
    assert!(rudders.iter().all(|&r| r > 0.0 && r <= 40.0), "{rudders:?}");
    succeeded(&events, "SeaJibe");
}
