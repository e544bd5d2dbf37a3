//! The console tells the truth (issue 14), as pure state transitions: key -> action -> state
//! and messages, telemetry -> state. Each test names the fault it catches on the console
//! before the fix.

mod common;

use std::time::Duration;

use ratatui::buffer::Buffer;
use ratatui::crossterm::event::{KeyCode, KeyEvent, KeyModifiers};
use ratatui::layout::Rect;
use ratatui::widgets::Widget;

use app::action::key_to_action;
use app::outgoing::Outgoing;
use app::params::ParamStatus;
use app::state::{App, Level, ModeDisplay, Overlay, TackOrigin, Takeover};
use link::RoverMode;
use link::dialect::command::{MAV_CMD_DO_SET_MODE, MAV_CMD_WINDWARD_TACK_NOW};
use link::dialect::generated::{
    ATTITUDE_DATA, MISSION_CURRENT_DATA, MavMessage, MavParamType, MavSeverity, PARAM_VALUE_DATA,
    STATUSTEXT_DATA,
};
use link::dialect::{CommandAck, CommandResult, Control, SailingState, TackEvent, TackEventKind};

const S: fn(u64) -> Duration = Duration::from_secs;

fn key(app: &mut App, c: KeyCode) -> Vec<Outgoing> {
    let a = key_to_action(app.input_mode(), KeyEvent::new(c, KeyModifiers::NONE));
    a.map(|a| app.update(app.now, a)).unwrap_or_default()
}

fn keys(app: &mut App, text: &str) -> Vec<Outgoing> {
    text.chars()
        .flat_map(|c| key(app, KeyCode::Char(c)))
        .collect()
}

fn heartbeat(mode: RoverMode) -> link::Message {
    common::boat_heartbeat(mode)
}

fn ack(command: u16, result: CommandResult, to: (u8, u8)) -> link::Message {
    link::Message::CommandAck(CommandAck::new(command, result, to.0, to.1))
}

fn param(name: &str, value: f32, ty: MavParamType, index: u16) -> link::Message {
    MavMessage::PARAM_VALUE(PARAM_VALUE_DATA {
        param_value: value,
        param_count: 3,
        param_index: index,
        param_id: name.into(),
        param_type: ty,
    })
    .into()
}

/// The editor open on one parameter, its value being typed afresh.
fn editing(a: &mut App, name: &str, value: f32, ty: MavParamType) {
    key(a, KeyCode::Char('p'));
    a.apply(a.now, &param(name, value, ty, 0));
    key(a, KeyCode::Enter);
    while a.params.editing.as_deref().is_some_and(|t| !t.is_empty()) {
        key(a, KeyCode::Backspace);
    }
}

fn sailing(time_boot_ms: u32, control: Control) -> link::Message {
    link::Message::SailingState(SailingState {
        time_boot_ms,
        control,
        selector_timeout: 15.0,
        strategy: link::dialect::Strategy::Adaptive,
        ..SailingState::default()
    })
}

fn tack_event(t_ms: u32, kind: TackEventKind, attempt: u8) -> link::Message {
    tack_event_by(t_ms, kind, attempt, link::dialect::TackOrigin::Unknown)
}

/// A tack event of a boat that says who ordered the tack.
fn tack_event_by(
    t_ms: u32,
    kind: TackEventKind,
    attempt: u8,
    origin: link::dialect::TackOrigin,
) -> link::Message {
    link::Message::TackEvent(TackEvent {
        time_boot_ms: t_ms,
        duration: 0.0,
        kind,
        procedure_index: 0,
        procedure_name: "BasicTack".into(),
        tack: Some(sailing::Tack::Port),
        attempt,
        origin,
    })
}

fn attitude(time_boot_ms: u32) -> link::Message {
    MavMessage::ATTITUDE(ATTITUDE_DATA {
        time_boot_ms,
        ..ATTITUDE_DATA::DEFAULT
    })
    .into()
}

fn statustext(text: &str) -> link::Message {
    MavMessage::STATUSTEXT(STATUSTEXT_DATA {
        severity: MavSeverity::MAV_SEVERITY_INFO,
        text: text.into(),
        ..STATUSTEXT_DATA::DEFAULT
    })
    .into()
}

fn mission_current(seq: u16, total: u16) -> link::Message {
    MavMessage::MISSION_CURRENT(MISSION_CURRENT_DATA {
        seq,
        total,
        ..MISSION_CURRENT_DATA::DEFAULT
    })
    .into()
}

fn app_in(mode: RoverMode) -> App {
    let mut a = App::new(Some(common::mission()));
    a.apply(S(1), &heartbeat(mode));
    a
}

fn steering_app() -> App {
    let mut a = app_in(RoverMode::Auto);
    key(&mut a, KeyCode::Char('m'));
    a.apply(S(2), &heartbeat(RoverMode::Manual));
    assert_eq!(a.takeover, Takeover::Active);
    a
}

fn logged(a: &App, what: &str) -> usize {
    a.log.iter().filter(|l| l.text.contains(what)).count()
}

fn screen_line(w: impl Widget, width: u16, height: u16) -> String {
    let area = Rect::new(0, 0, width, height);
    let mut buf = Buffer::empty(area);
    w.render(area, &mut buf);
    (0..height)
        .map(|y| {
            (0..width)
                .map(|x| buf[(x, y)].symbol().to_owned())
                .collect::<String>()
        })
        .collect::<Vec<_>>()
        .join("\n")
}

// --- Feedback ---

/// Fault: TACK_PROC1 = 0, answered 2 (the boat took it and closed the list up), was shown
/// "REFUSED 0".
#[test]
fn a_value_taken_and_changed_is_shown_changed_not_refused() {
    let mut a = app_in(RoverMode::Auto);
    editing(
        &mut a,
        "TACK_PROC1",
        1.0,
        MavParamType::MAV_PARAM_TYPE_INT32,
    );
    let out = keys(&mut a, "0");
    assert!(out.is_empty());
    let sent = key(&mut a, KeyCode::Enter);
    assert!(matches!(&sent[..], [Outgoing::ParamSet { value, .. }] if *value == 0.0));
    a.apply(
        a.now,
        &param("TACK_PROC1", 2.0, MavParamType::MAV_PARAM_TYPE_INT32, 0),
    );
    let st = a.params.entries[0].status;
    assert_eq!(
        st,
        ParamStatus::Changed {
            requested: 0.0,
            got: 2.0
        }
    );
    assert!(st.label().contains("changed to 2") && !st.label().contains("REFUSED"));
    assert_eq!(logged(&a, "refused"), 0);
    // Refused is kept for the old value coming back.
    key(&mut a, KeyCode::Enter);
    key(&mut a, KeyCode::Backspace);
    keys(&mut a, "3");
    key(&mut a, KeyCode::Enter);
    a.apply(
        a.now,
        &param("TACK_PROC1", 2.0, MavParamType::MAV_PARAM_TYPE_INT32, 0),
    );
    assert_eq!(
        a.params.entries[0].status,
        ParamStatus::Refused { requested: 3.0 }
    );
}

/// Fault: after `R` the old weights stayed shown as if current.
#[test]
fn reset_forgets_the_weights_until_the_boat_sends_them() {
    let mut a = common::fed_app(RoverMode::Auto);
    assert_eq!(a.procedures.len(), 4);
    key(&mut a, KeyCode::Char('R'));
    assert_eq!(
        key(&mut a, KeyCode::Char('y')),
        vec![Outgoing::ResetSelector]
    );
    assert!(a.procedures.is_empty(), "old weights still shown");
    a.apply(
        a.now,
        &link::Message::Procedure(common::procedures(9)[0].clone()),
    );
    assert_eq!(a.procedures.len(), 4);
}

/// Fault: `a` / `o` showed nothing asked for (only `m` did).
#[test]
fn hold_and_auto_show_requested_until_the_heartbeat_confirms() {
    let mut a = app_in(RoverMode::Auto);
    assert_eq!(
        key(&mut a, KeyCode::Char('o')),
        vec![Outgoing::SetMode(RoverMode::Hold)]
    );
    assert_eq!(a.mode_display(), ModeDisplay::Requested(RoverMode::Hold));
    assert_eq!(a.mode_display().label(), "HOLD requested");
    a.apply(S(2), &heartbeat(RoverMode::Auto));
    assert_eq!(a.mode_display().label(), "HOLD requested", "not yet");
    a.apply(S(3), &heartbeat(RoverMode::Hold));
    assert_eq!(a.mode_display(), ModeDisplay::Hold);
    key(&mut a, KeyCode::Char('a'));
    assert_eq!(a.mode_display().label(), "AUTO requested");
    // Refused: back to what the boat says.
    a.apply(
        a.now,
        &ack(MAV_CMD_DO_SET_MODE, CommandResult::Denied, a.me),
    );
    assert_eq!(a.mode_display(), ModeDisplay::Hold);
    // Unanswered: said so after the mode timeout.
    key(&mut a, KeyCode::Char('a'));
    a.tick(a.now + S(6));
    assert_eq!(a.mode_display(), ModeDisplay::NoLink);
    assert_eq!(logged(&a, "mode AUTO not confirmed"), 1);
}

/// Fault: `r` restarted the mission at once.
#[test]
fn restart_asks_first() {
    let mut a = app_in(RoverMode::Auto);
    assert!(key(&mut a, KeyCode::Char('r')).is_empty());
    assert_eq!(a.overlay, Overlay::ConfirmRestart);
    assert!(key(&mut a, KeyCode::Char('n')).is_empty());
    assert_eq!(a.overlay, Overlay::None);
    key(&mut a, KeyCode::Char('r'));
    assert_eq!(key(&mut a, KeyCode::Enter), vec![Outgoing::RestartMission]);
}

/// Fault: two consoles shared their ids; the second's `m` showed MANUAL (CONSOLE) and "set
/// mode: accepted" on the first.
#[test]
fn another_consoles_takeover_and_ack_are_not_ours() {
    let mut first = app_in(RoverMode::Auto);
    first.me = (255, 42);
    // The second console (255, 77) takes over: the boat acknowledges it, and says a ground
    // station is in control.
    first.apply(
        S(2),
        &ack(MAV_CMD_DO_SET_MODE, CommandResult::Accepted, (255, 77)),
    );
    first.apply(S(2), &heartbeat(RoverMode::Manual));
    first.apply(S(2), &sailing(2000, Control::Gcs));
    assert_eq!(logged(&first, "set mode"), 0);
    assert_eq!(first.mode_display(), ModeDisplay::ManualOtherGcs);
    assert_eq!(first.mode_display().label(), "MANUAL (other GCS)");
    // Its own command's ack is its own.
    key(&mut first, KeyCode::Char('t'));
    first.apply(
        S(3),
        &ack(
            MAV_CMD_WINDWARD_TACK_NOW,
            CommandResult::Accepted,
            (255, 42),
        ),
    );
    assert_eq!(logged(&first, "tack now: accepted"), 1);
}

/// The console sends with its own ids (a component drawn per session in `windward`).
#[test]
fn the_session_sends_with_the_consoles_own_component() {
    let mut app = App::new(None);
    app.me = (255, 42);
    let mut s = app::session::Session::new(app, None);
    let frames = s.frames(&[Outgoing::Heartbeat], Duration::ZERO);
    let f = link::FrameParser::new()
        .parse_all(&frames[0])
        .into_iter()
        .next()
        .and_then(Result::ok)
        .expect("frame");
    assert_eq!((f.header.sysid, f.header.compid), (255, 42));
}

// --- Danger ---

/// Fault: `q` while the console steered quit at once.
#[test]
fn quit_while_steering_asks_and_each_answer_does_what_it_says() {
    // Cancel: still steering.
    let mut a = steering_app();
    assert!(key(&mut a, KeyCode::Char('q')).is_empty());
    assert!(!a.quit);
    assert_eq!(a.overlay, Overlay::ConfirmQuit);
    key(&mut a, KeyCode::Esc);
    assert!(!a.quit && a.console_steers());
    // Ctrl-C asks too.
    let ctrl_c = KeyEvent::new(KeyCode::Char('c'), KeyModifiers::CONTROL);
    let act = key_to_action(a.input_mode(), ctrl_c).expect("action");
    a.update(a.now, act);
    assert!(!a.quit);
    key(&mut a, KeyCode::Esc);
    // Hand back, then quit.
    key(&mut a, KeyCode::Char('q'));
    let out = key(&mut a, KeyCode::Char('a'));
    assert_eq!(
        out,
        vec![Outgoing::SetMode(RoverMode::Auto), Outgoing::RcRelease]
    );
    assert!(a.quit && !a.console_steers());
    // Stay in manual with the rudder centred, then quit (no release: the boat keeps it).
    let mut b = steering_app();
    key(&mut b, KeyCode::Right);
    key(&mut b, KeyCode::Char('q'));
    let out = key(&mut b, KeyCode::Char('m'));
    assert!(
        matches!(
            &out[..],
            [Outgoing::RcOverride {
                rudder_us: 1500,
                ..
            }]
        ),
        "{out:?}"
    );
    assert!(b.quit && !b.console_steers());
    // Not steering: q quits at once.
    let mut c = app_in(RoverMode::Auto);
    key(&mut c, KeyCode::Char('q'));
    assert!(c.quit);
}

// --- Stale data ---

/// Fault: on link loss every value froze unmarked and the quality read 100 %.
#[test]
fn a_lost_link_marks_values_stale_with_their_age_and_no_quality() {
    let mut a = common::fed_app(RoverMode::Auto);
    assert!(a.stale_age().is_none());
    assert_eq!(a.link_quality(), Some(1.0));
    let last = a.link.last_frame.expect("frames");
    a.tick(last + S(12));
    assert_eq!(a.stale_age(), Some(S(12)));
    assert_eq!(a.link_quality(), None);
    assert_eq!(a.link.rate, 0, "no frame: no rate");
    let status = screen_line(app::ui::status::StatusBar(&a), 120, 3);
    assert!(
        status.contains("LOST") && status.contains("no link"),
        "{status}"
    );
    assert!(status.contains("12s old"), "{status}");
    assert!(!status.contains("100%"), "{status}");
}

/// Fault: a restarted boat was not noticed; the old statistics stayed and the history's
/// times went backwards.
#[test]
fn a_boat_restart_is_detected_marked_and_kept_apart() {
    let mut a = common::fed_app(RoverMode::Auto);
    let before = a.history.len();
    assert!(before > 0);
    let old = a.procedures.clone();
    // The boat boots again: its clock starts from zero.
    a.apply(a.now + S(1), &attitude(2_500));
    assert_eq!(a.boot.restarts, 1);
    assert_eq!(logged(&a, "boat restarted"), 1);
    assert!(a.procedures.is_empty(), "old statistics shown as current");
    let names = |p: &[Option<link::dialect::Procedure>]| -> Vec<String> {
        p.iter().flatten().map(|p| p.name.clone()).collect()
    };
    assert_eq!(names(&a.procedures_before_restart), names(&old));
    a.apply(a.now, &tack_event(3_000, TackEventKind::Started, 1));
    assert_eq!(a.history.len(), before + 1);
    let boots: Vec<u32> = a.history.iter().map(|r| r.boot).collect();
    assert_eq!(boots[0], 0);
    assert_eq!(boots[before], 1);
    let pane = screen_line(
        app::ui::history::TackHistory {
            app: &a,
            compact: false,
        },
        90,
        12,
    );
    assert!(pane.contains("boat restarted"), "{pane}");
    // A frame a little out of order is no restart.
    a.apply(a.now, &attitude(2_900));
    assert_eq!(a.boot.restarts, 1);
}

// --- What is the boat doing ---

/// Fault: "to waypoint" named no mark and gave no distance or bearing; the task was 0-based.
#[test]
fn the_target_mark_is_named_with_distance_and_bearing_and_tasks_count_from_one() {
    let a = common::fed_app(RoverMode::Auto);
    let t = a.target().expect("target");
    assert_eq!(t.task, "2/2");
    assert_eq!(t.mark.as_deref(), Some("B"));
    assert_eq!(t.distance_m, Some(14.0));
    assert_eq!(t.bearing_deg, Some(0.0));
    let status = screen_line(app::ui::status::StatusBar(&a), 120, 3);
    assert!(status.contains("TASK 2/2 \u{2192}B 14 m @000"), "{status}");
}

/// Fault: each task change was logged twice (the boat's line and the console's), 0-based.
#[test]
fn a_task_change_is_logged_once_from_one() {
    for boat_first in [true, false] {
        let mut a = app_in(RoverMode::Auto);
        let items = common::mission().task_seqs.len() as u16 + 2;
        a.apply(S(1), &mission_current(common::task_item(0), items));
        let tell = [
            statustext("task 1 (to_waypoint)"),
            mission_current(common::task_item(1), items),
        ];
        let order: Vec<&link::Message> = if boat_first {
            tell.iter().collect()
        } else {
            tell.iter().rev().collect()
        };
        for m in order {
            a.apply(S(2), m);
        }
        let lines: Vec<&str> = a
            .log
            .iter()
            .map(|l| l.text.as_str())
            .filter(|t| t.starts_with("task "))
            .collect();
        assert_eq!(
            lines,
            vec!["task 2/2: to waypoint B (leg_b)"],
            "boat first: {boat_first}"
        );
    }
}

/// Fault: a running attempt showed 0.0 instead of counting up.
#[test]
fn the_attempt_under_way_counts_up() {
    let mut a = app_in(RoverMode::Auto);
    a.apply(S(10), &tack_event(10_000, TackEventKind::Started, 1));
    a.tick(S(17));
    assert_eq!(a.attempt_elapsed(), Some(S(7)));
    a.apply(S(18), &tack_event(18_000, TackEventKind::Succeeded, 1));
    assert_eq!(a.attempt_elapsed(), None);
}

/// Fault: the history did not say who ordered a tack. From a boat that does not say, a
/// manoeuvre soon after this console's accepted `t` is a guess shown as one (`op?`), any
/// other `?`: never `nav` for what may be another console's order.
#[test]
fn the_history_says_who_ordered_the_tack() {
    let mut a = app_in(RoverMode::Auto);
    a.apply(S(5), &tack_event(5_000, TackEventKind::Started, 1));
    a.apply(S(9), &tack_event(9_000, TackEventKind::Completed, 1));
    key(&mut a, KeyCode::Char('t'));
    a.apply(
        S(20),
        &ack(MAV_CMD_WINDWARD_TACK_NOW, CommandResult::Accepted, a.me),
    );
    a.apply(S(20), &tack_event(20_000, TackEventKind::Started, 1));
    let origins: Vec<TackOrigin> = a.history.iter().map(|r| r.origin).collect();
    assert_eq!(
        origins,
        vec![
            TackOrigin::Unknown,
            TackOrigin::Unknown,
            TackOrigin::OperatorGuessed
        ]
    );
    let labels: Vec<&str> = a.history.iter().map(|r| r.origin.label()).collect();
    assert_eq!(labels, ["?", "?", "op?"]);
}

/// Fault: another console's "tack now" read `nav`. The boat says who ordered each tack: a
/// ground station's order is an operator's whichever console sent it, and the navigation's
/// is the navigation's even just after this console's own `t` was accepted.
#[test]
fn the_history_shows_the_boats_word_on_who_ordered_the_tack() {
    use link::dialect::TackOrigin as Said;
    let mut a = app_in(RoverMode::Auto);
    // Another console's order: this one sent nothing.
    a.apply(
        S(5),
        &tack_event_by(5_000, TackEventKind::Started, 1, Said::GroundStation),
    );
    a.apply(
        S(9),
        &tack_event_by(9_000, TackEventKind::Completed, 1, Said::GroundStation),
    );
    // This console's `t` accepted, then a tack the navigation ordered.
    key(&mut a, KeyCode::Char('t'));
    a.apply(
        S(20),
        &ack(MAV_CMD_WINDWARD_TACK_NOW, CommandResult::Accepted, a.me),
    );
    a.apply(
        S(21),
        &tack_event_by(21_000, TackEventKind::Started, 1, Said::Navigation),
    );
    let origins: Vec<TackOrigin> = a.history.iter().map(|r| r.origin).collect();
    assert_eq!(
        origins,
        vec![
            TackOrigin::Operator,
            TackOrigin::Operator,
            TackOrigin::Navigation
        ]
    );
    assert_eq!(origins[0].label(), "operator");
}

/// Fault: the timeout in force (adaptive, e.g. 15 s while TACK_TIMEOUT is 30) was never
/// shown, nor that the lowest weight goes first; NaN appeared.
#[test]
fn the_procedure_pane_explains_the_order_and_the_timeout() {
    let mut a = common::fed_app(RoverMode::Auto);
    a.apply(a.now, &sailing(104_000, Control::Autopilot));
    a.apply(
        a.now,
        &param("TACK_TIMEOUT", 30.0, MavParamType::MAV_PARAM_TYPE_REAL32, 1),
    );
    let pane = screen_line(
        app::ui::procedures::ProcedureList {
            app: &a,
            compact: false,
        },
        100,
        8,
    );
    assert!(
        pane.contains("Procedures (adaptive): lowest weight tried first"),
        "{pane}"
    );
    assert!(pane.contains("timeout 15s (TACK_TIMEOUT 30)"), "{pane}");
    assert!(pane.contains("untried") && !pane.contains("NaN"), "{pane}");
    let status = screen_line(app::ui::status::StatusBar(&a), 120, 3);
    assert!(
        !status.contains("NaN") && !status.contains("360"),
        "{status}"
    );
}

// --- Steering ---

/// Fault: the key hints vanished while steering, and the footer spoke microseconds.
#[test]
fn steering_shows_degrees_percent_and_the_keys() {
    let mut a = steering_app();
    key(&mut a, KeyCode::Right);
    key(&mut a, KeyCode::Right);
    let footer = screen_line(app::ui::footer::Footer(&a), 80, 1);
    assert!(footer.contains("10\u{b0}stbd"), "{footer}");
    assert!(footer.contains("% out"), "{footer}");
    assert!(
        footer.contains("q quit") && footer.contains("m back"),
        "{footer}"
    );
    assert!(!footer.contains("us"), "{footer}");
}

// --- Parameter editor ---

/// Fault: `0,25` became `025`; letters vanished silently.
#[test]
fn a_decimal_comma_is_a_point_and_letters_are_refused_aloud() {
    let mut a = app_in(RoverMode::Auto);
    editing(
        &mut a,
        "TACK_EXPLORE",
        0.3,
        MavParamType::MAV_PARAM_TYPE_REAL32,
    );
    keys(&mut a, "0,25");
    assert_eq!(a.params.editing.as_deref(), Some("0.25"));
    assert!(
        a.params
            .notice
            .as_deref()
            .is_some_and(|n| n.contains("','"))
    );
    keys(&mut a, "x");
    assert_eq!(a.params.editing.as_deref(), Some("0.25"));
    assert!(a.params.error.as_deref().is_some_and(|e| e.contains("'x'")));
    let out = key(&mut a, KeyCode::Enter);
    assert!(matches!(&out[..], [Outgoing::ParamSet { value, .. }] if *value == 0.25));
}

/// Fault: no search, no named values offered (FS_GCS_ACTION's choices).
#[test]
fn the_editor_filters_and_offers_named_values() {
    let mut a = app_in(RoverMode::Auto);
    key(&mut a, KeyCode::Char('p'));
    a.apply(
        a.now,
        &param("TACK_TIMEOUT", 30.0, MavParamType::MAV_PARAM_TYPE_REAL32, 0),
    );
    a.apply(
        a.now,
        &param("FS_GCS_ACTION", 4.0, MavParamType::MAV_PARAM_TYPE_INT32, 1),
    );
    a.apply(
        a.now,
        &param("HELM_KP", 0.5, MavParamType::MAV_PARAM_TYPE_REAL32, 2),
    );
    key(&mut a, KeyCode::Char('/'));
    keys(&mut a, "LOST");
    key(&mut a, KeyCode::Enter);
    assert_eq!(
        a.params.visible().len(),
        1,
        "by description, any case: the failsafe"
    );
    assert_eq!(
        a.params.selected_entry().map(|e| e.name.as_str()),
        Some("FS_GCS_ACTION")
    );
    key(&mut a, KeyCode::Enter);
    key(&mut a, KeyCode::Tab);
    assert_eq!(a.params.editing.as_deref(), Some("10"));
    let out = key(&mut a, KeyCode::Enter);
    assert!(matches!(&out[..], [Outgoing::ParamSet { name, value, .. }]
        if name == "FS_GCS_ACTION" && *value == 10.0));
    // Esc clears the filter.
    key(&mut a, KeyCode::Char('/'));
    key(&mut a, KeyCode::Esc);
    assert_eq!(a.params.visible().len(), 3);
}

/// Fault: no save, load or diff of a parameter set.
#[test]
fn a_parameter_set_is_saved_loaded_compared_and_sent() {
    let dir = common::tmp_dir("paramset");
    let path = dir.join("boat.parm");
    let path_s = path.to_string_lossy().into_owned();
    let mut s = app::session::Session::new(app_in(RoverMode::Auto), None);
    let press = |s: &mut app::session::Session, c: KeyCode| {
        s.on_key(
            s.app.now,
            KeyEvent::new(c, KeyModifiers::NONE),
            Duration::ZERO,
        )
    };
    press(&mut s, KeyCode::Char('p'));
    let now = s.app.now;
    s.app.apply(
        now,
        &param("TACK_TIMEOUT", 30.0, MavParamType::MAV_PARAM_TYPE_REAL32, 0),
    );
    s.app.apply(
        now,
        &param("TACK_PROC1", 1.0, MavParamType::MAV_PARAM_TYPE_INT32, 1),
    );
    let retype = |s: &mut app::session::Session, op: char| {
        press(s, KeyCode::Char(op));
        for _ in 0..app::param_editor::DEFAULT_PARAM_FILE.len() {
            press(s, KeyCode::Backspace);
        }
        for c in path_s.chars() {
            press(s, KeyCode::Char(c));
        }
        press(s, KeyCode::Enter)
    };
    retype(&mut s, 'w');
    let text = std::fs::read_to_string(&path).expect("saved");
    assert!(text.contains("TACK_TIMEOUT     30\n") && text.contains("TACK_PROC1       1\n"));
    // Edited elsewhere (MAVProxy's own format), loaded and compared.
    std::fs::write(
        &path,
        "TACK_TIMEOUT 20.000000\nTACK_PROC1 1\nHELM_KP 9999\n",
    )
    .expect("write");
    assert!(
        retype(&mut s, 'l').is_empty(),
        "compared first, nothing sent"
    );
    let diff = s.app.params.diff.clone().expect("diff shown");
    assert_eq!(diff.rows.len(), 2, "{diff:?}");
    let frames = press(&mut s, KeyCode::Enter);
    assert_eq!(
        frames.len(),
        1,
        "only TACK_TIMEOUT: HELM_KP is not on this boat"
    );
    assert!(matches!(
        s.app.params.entries[0].status,
        ParamStatus::Pending { requested, .. } if requested == 20.0
    ));
    // A bad file is refused with its line.
    std::fs::write(&path, "TACK_TIMEOUT abc\n").expect("write");
    retype(&mut s, 'l');
    assert!(
        s.app
            .params
            .notice
            .as_deref()
            .is_some_and(|n| n.contains(":1: TACK_TIMEOUT")),
        "{:?}",
        s.app.params.notice
    );
    assert!(s.app.log.iter().any(|l| l.level == Level::Error));
    // Compared with the declared defaults.
    press(&mut s, KeyCode::Char('d'));
    let d = s.app.params.diff.clone().expect("defaults diff");
    assert!(
        d.rows.iter().all(|r| r.name != "TACK_TIMEOUT"),
        "30 is the default"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

// --- Replay ---

/// Fault: a replay showed "LINK up".
#[test]
fn a_replay_shows_no_link() {
    let r = app::replay::Replay::new(
        "sail.tlog",
        link::tlog::TlogReader::from_bytes(common::sail_log()),
        None,
    );
    let status = screen_line(app::ui::status::StatusBar(&r.app), 120, 3);
    assert!(!status.contains("LINK"), "{status}");
    assert!(status.contains("LOG"), "{status}");
    assert!(r.app.log.iter().all(|l| !l.text.starts_with("link")));
}

// --- The mission from the boat ---

/// The boat's end of the mission protocol (the link's own server) holding `mission`; every
/// mission message the console sends is answered, the answers fed back and returned (what a
/// log would hold).
fn serve(app: &mut App, mission: &contract::mission::Mission, steps: u32) -> Vec<link::Message> {
    use link::dialect::generated::MavMissionType as T;
    use link::mission::protocol::server::{MissionServer, Output, Partner};
    let items = link::mission::to_items(mission);
    let mut server: MissionServer<()> = MissionServer::new();
    server.set_in_force(T::MAV_MISSION_TYPE_MISSION, items.mission.clone());
    server.set_in_force(T::MAV_MISSION_TYPE_FENCE, items.fence.clone());
    let me = Partner {
        route: (),
        sysid: app.me.0,
        compid: app.me.1,
    };
    let mut answers = Vec::new();
    for i in 0..steps {
        let now = app.now + Duration::from_millis(50);
        for o in app.tick(now) {
            if let Outgoing::Mission(m) = o {
                server.handle(now, me, &m);
            }
        }
        server.poll(now);
        for out in server.take_output() {
            if let Output::Send { msg, .. } = out {
                let m = link::Message::from(*msg);
                app.apply(now, &m);
                answers.push(m);
            }
        }
        if i % 20 == 0 {
            app.apply(now, &heartbeat(RoverMode::Auto));
        }
    }
    answers
}

/// The same marks, radii, frame and tasks (names do not travel in mission items: the boat's
/// marks are `wp1`, `wp2`, ...).
fn same_course(got: &app::mission::MissionMap, want: &app::mission::MissionMap) {
    let geo = |m: &app::mission::MissionMap| -> Vec<(f64, f64, f64)> {
        m.marks.iter().map(|k| (k.x, k.y, k.radius)).collect()
    };
    assert_eq!(geo(got), geo(want));
    assert_eq!((got.frame, &got.task_seqs), (want.frame, &want.task_seqs));
    assert_eq!(got.tasks.len(), want.tasks.len());
}

/// The paper's trial, as the boat reads it.
fn paper_trial() -> contract::mission::Mission {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../assets/missions/paper-trial.toml");
    contract::mission::Mission::load(&path).expect("mission")
}

fn boat_frame(app: &mut App, m: &link::Message) {
    for f in link::FrameParser::new().parse_all(&common::frame(0, m)) {
        app.receive(app.now, &f.expect("frame"));
    }
}

/// Fault: `windward connect` without `--mission` drew no marks; the console now asks the boat.
#[test]
fn the_mission_is_downloaded_from_the_boat_and_drawn() {
    let mission = paper_trial();
    let mut a = App::new(None);
    boat_frame(&mut a, &heartbeat(RoverMode::Auto));
    assert_eq!(a.boat_mission.state, app::boat_mission::Download::Running);
    serve(&mut a, &mission, 200);
    assert_eq!(a.boat_mission.state, app::boat_mission::Download::Done);
    let map = a.mission.clone().expect("mission drawn");
    same_course(&map, &app::mission::MissionMap::of(&mission));
    assert_eq!(logged(&a, "mission from the boat"), 1);
    // With the same course given as a file, the file's names are kept.
    let mut named = App::new(Some(common::mission()));
    boat_frame(&mut named, &heartbeat(RoverMode::Auto));
    serve(&mut named, &mission, 200);
    assert_eq!(
        named.mission.as_ref().map(|m| m.marks[1].name.as_str()),
        Some("B")
    );
    assert_eq!(logged(&named, "the course of paper-trial"), 1);
    // Tasks are jumped to by the item that starts them, as the boat counts.
    key(&mut a, KeyCode::Char('g'));
    assert_eq!(
        key(&mut a, KeyCode::Char('2')),
        vec![Outgoing::JumpToTask(map.task_seqs[1])]
    );
}

/// A replay draws the mission from the boat's answers in the log, and sends nothing.
#[test]
fn a_replay_draws_the_mission_the_log_holds() {
    let mission = paper_trial();
    let mut live = App::new(None);
    boat_frame(&mut live, &heartbeat(RoverMode::Auto));
    let answers = serve(&mut live, &mission, 200);
    let mut records: Vec<(u64, link::Message)> = vec![(0, heartbeat(RoverMode::Auto))];
    records.extend(answers.into_iter().map(|m| (1000, m)));
    let r = app::replay::Replay::new(
        "m.tlog",
        link::tlog::TlogReader::from_bytes(common::tlog_bytes(&records)),
        None,
    );
    let mut r = r;
    r.seek_to(common::T0 + 1_000_000);
    assert_eq!(r.app.boat_mission.state, app::boat_mission::Download::Done);
    same_course(
        r.app.mission.as_ref().expect("drawn"),
        &app::mission::MissionMap::of(&mission),
    );
}
