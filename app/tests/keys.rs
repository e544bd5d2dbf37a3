//! Key handling as pure state transitions: key -> action -> (state, messages to send).

mod common;

use std::time::Duration;

use ratatui::crossterm::event::{KeyCode, KeyEvent, KeyModifiers};

use app::action::{InputMode, key_to_action};
use app::outgoing::Outgoing;
use app::state::{App, ModeDisplay, Overlay, Takeover};
use link::RoverMode;
use link::dialect::generated::MavMessage;
use link::dialect::{Control, SailingState};

fn key(app: &mut App, c: KeyCode) -> Vec<Outgoing> {
    let a = key_to_action(app.input_mode(), KeyEvent::new(c, KeyModifiers::NONE));
    a.map(|a| app.update(app.now, a)).unwrap_or_default()
}

fn heartbeat(mode: RoverMode) -> link::Message {
    common::boat_heartbeat(mode)
}

fn auto_app() -> App {
    let mut a = App::default();
    a.apply(Duration::from_secs(1), &heartbeat(RoverMode::Auto));
    a
}

#[test]
fn takeover_is_visible_at_once_then_confirmed_by_the_heartbeat() {
    let mut a = auto_app();
    assert_eq!(a.mode_display(), ModeDisplay::Auto);
    let out = key(&mut a, KeyCode::Char('m'));
    assert_eq!(out[0], Outgoing::SetMode(RoverMode::Manual));
    assert!(matches!(
        out[1],
        Outgoing::RcOverride {
            rudder_us: 1500,
            ..
        }
    ));
    assert_eq!(a.mode_display(), ModeDisplay::ManualRequested);
    assert_eq!(a.mode_display().label(), "MANUAL (CONSOLE) requested");
    a.apply(Duration::from_secs(2), &heartbeat(RoverMode::Manual));
    assert_eq!(a.takeover, Takeover::Active);
    assert_eq!(a.mode_display(), ModeDisplay::ManualConsole);
    // Hand back.
    let out = key(&mut a, KeyCode::Char('m'));
    assert_eq!(
        out,
        vec![Outgoing::SetMode(RoverMode::Auto), Outgoing::RcRelease]
    );
    assert_eq!(a.mode_display(), ModeDisplay::AutoRequested);
    a.apply(Duration::from_secs(3), &heartbeat(RoverMode::Auto));
    assert_eq!(a.takeover, Takeover::None);
    assert_eq!(a.mode_display(), ModeDisplay::Auto);
}

#[test]
fn unconfirmed_takeover_times_out() {
    let mut a = auto_app();
    key(&mut a, KeyCode::Char('m'));
    let out = a.tick(Duration::from_secs(7));
    assert!(out.contains(&Outgoing::RcRelease));
    assert_eq!(a.takeover, Takeover::None);
}

#[test]
fn rc_override_resent_at_10_hz_while_steering_and_heartbeat_at_1_hz() {
    let mut a = auto_app();
    key(&mut a, KeyCode::Char('m'));
    a.apply(Duration::from_secs(1), &heartbeat(RoverMode::Manual));
    let (mut rc, mut hb) = (0, 0);
    for ms in (1000..3000).step_by(10) {
        for o in a.tick(Duration::from_millis(ms)) {
            match o {
                Outgoing::RcOverride { .. } => rc += 1,
                Outgoing::Heartbeat => hb += 1,
                _ => {}
            }
        }
        if ms % 1000 == 0 {
            a.apply(Duration::from_millis(ms), &heartbeat(RoverMode::Manual));
        }
    }
    assert!((19..=21).contains(&rc), "{rc} overrides in 2 s");
    assert!((2..=3).contains(&hb), "{hb} heartbeats in 2 s");
}

/// Today's fault: each key moved 50 us and nothing said how many degrees. A key is now 5
/// degrees of rudder (full deflection at the rudder limit) and a tenth of the sheet.
#[test]
fn rudder_and_sheet_steps_are_degrees_and_percent_and_clamp() {
    let mut a = auto_app();
    key(&mut a, KeyCode::Char('m'));
    for _ in 0..20 {
        key(&mut a, KeyCode::Right);
    }
    assert_eq!(a.steering.rudder_deg, 40.0);
    assert_eq!(a.pulses().0, 2000);
    let out = key(&mut a, KeyCode::Char('h'));
    assert_eq!(a.steering.rudder_deg, 35.0);
    assert!(matches!(
        out[..],
        [Outgoing::RcOverride {
            rudder_us: 1938,
            ..
        }]
    ));
    key(&mut a, KeyCode::Char('c'));
    assert_eq!((a.steering.rudder_deg, a.pulses().0), (0.0, 1500));
    let s = a.steering.sheet;
    key(&mut a, KeyCode::Char('j'));
    assert!((a.steering.sheet - (s + 0.1)).abs() < 1e-9);
    key(&mut a, KeyCode::Up);
    key(&mut a, KeyCode::Up);
    assert!((a.steering.sheet - (s - 0.1)).abs() < 1e-9);
}

#[test]
fn steering_keys_do_nothing_unless_the_console_steers() {
    let mut a = auto_app();
    assert!(key(&mut a, KeyCode::Left).is_empty());
    assert_eq!(a.steering.rudder_deg, 0.0);
}

#[test]
fn rc_transmitter_shows_manual_rc() {
    let mut a = auto_app();
    let s = SailingState {
        control: Control::Rc,
        ..SailingState::default()
    };
    a.apply(Duration::from_secs(1), &link::Message::SailingState(s));
    assert_eq!(a.mode_display().label(), "MANUAL (RC)");
}

#[test]
fn tack_and_task_keys() {
    let mut a = App::new(Some(common::mission()));
    a.apply(Duration::ZERO, &heartbeat(RoverMode::Auto));
    assert_eq!(key(&mut a, KeyCode::Char('t')), vec![Outgoing::TackNow]);
    assert!(key(&mut a, KeyCode::Char('g')).is_empty());
    assert_eq!(a.input_mode(), InputMode::Goto);
    // Tasks count from 1 on the screen: g 2 is the second task, index 1, sent as the
    // MISSION item that starts it (the boat counts items).
    let second = common::task_item(1);
    assert_eq!(
        key(&mut a, KeyCode::Char('2')),
        vec![Outgoing::JumpToTask(second)]
    );
    assert_eq!(a.input_mode(), InputMode::Normal);
    // Two tasks in the mission: from task 0, ] goes to 1 and [ wraps to 1.
    assert_eq!(
        key(&mut a, KeyCode::Char(']')),
        vec![Outgoing::JumpToTask(second)]
    );
    assert_eq!(
        key(&mut a, KeyCode::Char('[')),
        vec![Outgoing::JumpToTask(second)]
    );
    assert!(key(&mut a, KeyCode::Char('r')).is_empty(), "asks first");
    assert_eq!(
        key(&mut a, KeyCode::Char('y')),
        vec![Outgoing::RestartMission]
    );
}

#[test]
fn reset_selector_needs_confirmation() {
    let mut a = auto_app();
    assert!(key(&mut a, KeyCode::Char('R')).is_empty());
    assert_eq!(a.overlay, Overlay::ConfirmReset);
    assert!(key(&mut a, KeyCode::Char('n')).is_empty());
    assert_eq!(a.overlay, Overlay::None);
    key(&mut a, KeyCode::Char('R'));
    assert_eq!(
        key(&mut a, KeyCode::Char('y')),
        vec![Outgoing::ResetSelector]
    );
    assert_eq!(a.overlay, Overlay::None);
}

#[test]
fn help_lists_and_closes() {
    let mut a = auto_app();
    key(&mut a, KeyCode::Char('?'));
    assert_eq!(a.overlay, Overlay::Help);
    key(&mut a, KeyCode::Char('x'));
    assert_eq!(a.overlay, Overlay::None);
    key(&mut a, KeyCode::Char('q'));
    assert!(a.quit);
}

#[test]
fn param_editor_sends_checked_values_and_shows_refusals() {
    use app::params::ParamStatus;
    use link::dialect::generated::{MavParamType, PARAM_VALUE_DATA};
    let pv = |v: f32| {
        link::Message::from(MavMessage::PARAM_VALUE(PARAM_VALUE_DATA {
            param_value: v,
            param_count: 1,
            param_index: 0,
            param_id: "TACK_TIMEOUT".into(),
            param_type: MavParamType::MAV_PARAM_TYPE_REAL32,
        }))
    };
    let mut a = auto_app();
    assert_eq!(
        key(&mut a, KeyCode::Char('p')),
        vec![Outgoing::ParamRequestList]
    );
    a.apply(a.now, &pv(30.0));
    key(&mut a, KeyCode::Enter);
    assert_eq!(a.input_mode(), InputMode::ParamEdit);
    key(&mut a, KeyCode::Backspace);
    key(&mut a, KeyCode::Backspace);
    // Out of range locally: nothing sent, the reason shown.
    for c in "9999".chars() {
        key(&mut a, KeyCode::Char(c));
    }
    assert!(key(&mut a, KeyCode::Enter).is_empty());
    assert!(
        a.params
            .error
            .as_deref()
            .is_some_and(|e| e.contains("[1, 600]"))
    );
    for _ in 0..4 {
        key(&mut a, KeyCode::Backspace);
    }
    key(&mut a, KeyCode::Char('2'));
    key(&mut a, KeyCode::Char('5'));
    assert_eq!(
        key(&mut a, KeyCode::Enter),
        vec![Outgoing::ParamSet {
            name: "TACK_TIMEOUT".into(),
            value: 25.0,
            ty: 9
        }]
    );
    // The boat echoes the old value: refused.
    a.apply(a.now, &pv(30.0));
    assert_eq!(
        a.params.entries[0].status,
        ParamStatus::Refused { requested: 25.0 }
    );
    // Then accepts another.
    key(&mut a, KeyCode::Enter);
    for _ in 0..4 {
        key(&mut a, KeyCode::Backspace);
    }
    key(&mut a, KeyCode::Char('2'));
    key(&mut a, KeyCode::Char('0'));
    key(&mut a, KeyCode::Enter);
    a.apply(a.now, &pv(20.0));
    assert_eq!(a.params.entries[0].status, ParamStatus::Accepted);
    assert_eq!(a.params.entries[0].value, 20.0);
}
