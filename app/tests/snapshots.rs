//! Each pane, and the whole console at 80x24 and 160x45, rendered with TestBackend from fixed
//! telemetry.

mod common;

use ratatui::Terminal;
use ratatui::backend::TestBackend;
use ratatui::layout::Rect;
use ratatui::widgets::Widget;

use app::action::Action;
use app::state::App;
use app::ui::{self, Console};
use link::RoverMode;

fn render<W: Widget>(w: W, width: u16, height: u16) -> TestBackend {
    let mut t = Terminal::new(TestBackend::new(width, height)).expect("terminal");
    t.draw(|f| f.render_widget(w, Rect::new(0, 0, width, height)))
        .expect("draw");
    t.backend().clone()
}

fn app() -> App {
    common::fed_app(RoverMode::Auto)
}

#[test]
fn status_bar() {
    insta::assert_snapshot!(render(ui::status::StatusBar(&app()), 100, 3));
}

#[test]
fn status_bar_manual_requested() {
    let mut a = app();
    a.update(a.now, Action::ToggleTakeover);
    insta::assert_snapshot!(render(ui::status::StatusBar(&a), 100, 3));
}

#[test]
fn status_bar_no_link() {
    insta::assert_snapshot!(render(ui::status::StatusBar(&App::default()), 80, 3));
}

/// The whole console on [`app`] after `actions`, drawn `width` by `height`.
fn console_after(actions: &[Action], width: u16, height: u16) -> TestBackend {
    let mut a = app();
    for action in actions {
        a.update(a.now, *action);
    }
    render(Console(&a), width, height)
}

/// The procedure list (`history` false) or the tack history of [`app`], `compact` or not,
/// drawn `width` by `height`.
fn list(history: bool, compact: bool, width: u16, height: u16) -> TestBackend {
    let app = app();
    if history {
        render(
            ui::history::TackHistory { app: &app, compact },
            width,
            height,
        )
    } else {
        render(
            ui::procedures::ProcedureList { app: &app, compact },
            width,
            height,
        )
    }
}

#[test]
fn procedure_list() {
    insta::assert_snapshot!(list(false, false, 72, 8));
}

#[test]
fn procedure_list_compact() {
    insta::assert_snapshot!(list(false, true, 44, 7));
}

#[test]
fn tack_history() {
    insta::assert_snapshot!(list(true, false, 64, 8));
}

#[test]
fn map() {
    insta::assert_snapshot!(render(ui::map::MapPane(&app()), 40, 16));
}

#[test]
fn charts() {
    insta::assert_snapshot!(render(ui::charts::Charts(&app()), 60, 18));
}

#[test]
fn log() {
    insta::assert_snapshot!(render(ui::log::LogPane(&app()), 70, 8));
}

#[test]
fn footer_when_steering() {
    let mut a = common::fed_app(RoverMode::Manual);
    a.update(a.now, Action::ToggleTakeover);
    a.update(a.now, Action::Rudder(1));
    insta::assert_snapshot!(render(ui::footer::Footer(&a), 80, 1));
}

/// The whole console, by layout and dialog (each snapshot named as its own test was).
#[test]
fn consoles() {
    let cases: [(&str, &[Action], u16, u16); 5] = [
        ("console_compact_80x24", &[], 80, 24),
        (
            "console_compact_charts_80x24",
            &[Action::ToggleView],
            80,
            24,
        ),
        ("console_wide_160x45", &[], 160, 45),
        ("help_dialog", &[Action::ToggleHelp], 80, 24),
        ("confirm_reset_dialog", &[Action::AskResetSelector], 80, 24),
    ];
    for (name, actions, width, height) in cases {
        insta::assert_snapshot!(name, console_after(actions, width, height));
    }
}

#[test]
fn param_editor_with_refusal() {
    let mut a = app();
    feed_params(&mut a);
    a.update(a.now, Action::OpenParams);
    a.update(a.now, Action::ParamDown);
    a.update(a.now, Action::ParamEdit);
    for _ in 0..4 {
        a.update(a.now, Action::Backspace);
    }
    for c in "2.5".chars() {
        a.update(a.now, Action::Input(c));
    }
    a.update(a.now, Action::Submit);
    insta::assert_snapshot!(render(Console(&a), 80, 24));
}

/// Three parameters; TACK_EXPLORE's set to 0.5 answered with the old value (refused).
pub fn feed_params(a: &mut App) {
    use link::dialect::generated::{MavMessage, MavParamType, PARAM_VALUE_DATA};
    let pv = |name: &str, v: f32, i: u16, ty| {
        link::Message::from(MavMessage::PARAM_VALUE(PARAM_VALUE_DATA {
            param_value: v,
            param_count: 3,
            param_index: i,
            param_id: name.into(),
            param_type: ty,
        }))
    };
    let now = a.now;
    a.apply(
        now,
        &pv("TACK_TIMEOUT", 30.0, 0, MavParamType::MAV_PARAM_TYPE_REAL32),
    );
    a.apply(
        now,
        &pv("TACK_EXPLORE", 0.3, 1, MavParamType::MAV_PARAM_TYPE_REAL32),
    );
    a.apply(
        now,
        &pv("TACK_PROC1", 1.0, 2, MavParamType::MAV_PARAM_TYPE_INT32),
    );
    a.update(now, Action::OpenParams);
    a.update(now, Action::ParamDown);
    a.update(now, Action::ParamEdit);
    for _ in 0..3 {
        a.update(now, Action::Backspace);
    }
    for c in "0.5".chars() {
        a.update(now, Action::Input(c));
    }
    a.update(now, Action::Submit);
    a.apply(
        now,
        &pv("TACK_EXPLORE", 0.3, 1, MavParamType::MAV_PARAM_TYPE_REAL32),
    );
    a.update(now, Action::Close);
}
