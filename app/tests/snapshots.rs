//! Each pane, and the whole console, at 80x24, 120x32, 120x40 and 200x55 (and the bench's
//! 160x45), rendered with TestBackend from a scripted telemetry sequence: a minute of the boat's
//! encoder, tack events, and long STATUSTEXTs split into chunks as the boat splits them. Each
//! pane is drawn alone in the rectangle the layout gives it at that size. Also the layout's
//! faults: names cut short, charts without a plot row, panes that leave wide screens empty,
//! and a panic at a small size.

mod common;

use ratatui::Terminal;
use ratatui::backend::TestBackend;
use ratatui::layout::Rect;
use ratatui::widgets::Widget;

use app::action::Action;
use app::state::App;
use app::ui::{self, Console};
use app::view_state::ViewAction;
use link::RoverMode;
use link::telemetry::{Severity, status_text};

/// The sizes the issue tried, in tmux.
const SIZES: [(u16, u16); 4] = [(80, 24), (120, 32), (120, 40), (200, 55)];

fn render<W: Widget>(w: W, width: u16, height: u16) -> TestBackend {
    let mut t = Terminal::new(TestBackend::new(width, height)).expect("terminal");
    t.draw(|f| f.render_widget(w, Rect::new(0, 0, width, height)))
        .expect("draw");
    t.backend().clone()
}

/// The boat's long messages, each longer than one 50-byte STATUSTEXT.
const LONG: [(Severity, &str); 3] = [
    (
        Severity::Warning,
        "statistics: /var/lib/windward/selector.json could not be saved (No space left on \
         device); the last good state is kept",
    ),
    (
        Severity::Info,
        "mission: paper-trial loaded, 2 tasks, safety zone of 4 corners",
    ),
    (
        Severity::Error,
        "gps: no fix for 5 s; steering by the compass until a fix of 4 satellites returns",
    ),
];

/// [`common::fed_app`] and then the boat's long messages, chunked by the boat's own encoder
/// and received as frames.
fn app() -> App {
    let mut a = common::fed_app(RoverMode::Auto);
    let mut parser = link::FrameParser::new();
    // The boat's sequence goes on from the last frame the console heard.
    let mut seq = a.link.stream.last_seq().map_or(0, |s| s.wrapping_add(1));
    for (i, (sev, text)) in LONG.iter().enumerate() {
        for m in status_text(*sev, text, 40 + i as u16) {
            let bytes = common::frame(seq, &m);
            seq = seq.wrapping_add(1);
            for f in parser.parse_all(&bytes) {
                a.receive(a.now, &f.expect("valid frame"));
            }
        }
    }
    a
}

/// [`app`] after the operator's `actions`, in order.
fn app_after(actions: &[Action]) -> App {
    let mut a = app();
    act(&mut a, actions);
    a
}

/// Each of `actions` in order, at the app's current time.
fn act(a: &mut App, actions: &[Action]) {
    for &action in actions {
        a.update(a.now, action);
    }
}

/// The second parameter edited in the editor: `backspaces` times Backspace, `text` typed,
/// submitted.
fn edit_second_param(a: &mut App, backspaces: usize, text: &str) {
    act(
        a,
        &[Action::OpenParams, Action::ParamDown, Action::ParamEdit],
    );
    act(a, &vec![Action::Backspace; backspaces]);
    let typed: Vec<Action> = text.chars().map(Action::Input).collect();
    act(a, &typed);
    act(a, &[Action::Submit]);
}

/// The whole console at 80x24 after [`app_after`]`(actions)`.
fn console_after(actions: &[Action]) -> TestBackend {
    render(Console(&app_after(actions)), 80, 24)
}

/// The rows of a rendered buffer as strings.
fn rows(t: &TestBackend) -> Vec<String> {
    let b = t.buffer();
    (0..b.area.height)
        .map(|y| {
            (0..b.area.width)
                .map(|x| b[(x, y)].symbol().to_owned())
                .collect()
        })
        .collect()
}

/// One pane of the plan drawn alone in its rectangle's size.
fn pane(a: &App, name: &str, plan: &ui::layout::Plan, w: u16, h: u16) -> TestBackend {
    let compact = plan.compact;
    match name {
        "status" => render(ui::status::StatusBar(a), w, h),
        "procedures" => render(ui::procedures::ProcedureList { app: a, compact }, w, h),
        "history" => render(ui::history::TackHistory { app: a, compact }, w, h),
        "stats" => render(ui::stats::TackStats(a), w, h),
        "map" => render(ui::map::MapPane(a), w, h),
        "charts" => render(ui::charts::Charts(a), w, h),
        "log" => render(ui::log::LogPane(a), w, h),
        "footer" => render(ui::footer::Footer(a), w, h),
        other => panic!("unknown pane {other}"),
    }
}

#[test]
fn every_pane_and_the_console_at_four_sizes() {
    let a = app();
    for (w, h) in SIZES {
        let whole = render(Console(&a), w, h);
        insta::assert_snapshot!(format!("console_{w}x{h}"), whole);
        let plan = Console(&a).plan(Rect::new(0, 0, w, h));
        for (name, r) in plan.panes() {
            let t = pane(&a, name, &plan, r.width, r.height);
            insta::assert_snapshot!(format!("{name}_{w}x{h}"), t);
        }
    }
}

#[test]
fn the_bench_size() {
    insta::assert_snapshot!(render(Console(&app()), 160, 45));
}

#[test]
fn procedure_names_are_never_cut() {
    // The fault: names cut to `Basic`, `SheetO`.
    let a = app();
    for (w, h) in SIZES {
        let text = rows(&render(Console(&a), w, h)).join("\n");
        for p in a.procedures.iter().flatten() {
            let short = ui::names::short(&p.name);
            assert!(
                text.contains(&format!(" {short} ")),
                "{w}x{h}: {short} not shown whole:\n{text}"
            );
        }
        // No procedure's name cut: a prefix of one followed by a space begins a whole name.
        let whole: Vec<String> = a
            .procedures
            .iter()
            .flatten()
            .flat_map(|p| {
                [
                    format!(" {} ", p.name),
                    format!(" {} ", ui::names::short(&p.name)),
                ]
            })
            .collect();
        for p in a.procedures.iter().flatten() {
            for k in 5..p.name.len() {
                let cut = format!(" {} ", &p.name[..k]);
                for (i, _) in text.match_indices(&cut) {
                    assert!(
                        whole.iter().any(|n| text[i..].starts_with(n.as_str())),
                        "{w}x{h}: {} cut to {cut:?}\n{text}",
                        p.name
                    );
                }
            }
        }
    }
}

#[test]
fn charts_keep_a_plot_row_between_their_labels() {
    // The fault: at 120x32 the charts had no plot row and their axis labels overprinted.
    let a = app();
    for (w, h) in SIZES {
        let r = rows(&render(Console(&a), w, h));
        let top = r.iter().position(|l| l.contains("360│"));
        let bottom = r.iter().position(|l| l.contains("0  │"));
        let (Some(top), Some(bottom)) = (top, bottom) else {
            // The compact layout shows the map (v shows the charts).
            assert!(
                w < ui::WIDE.0 || h < ui::WIDE.1,
                "{w}x{h}: no heading chart"
            );
            continue;
        };
        assert!(
            bottom >= top + 2,
            "{w}x{h}: labels on rows {top} and {bottom}"
        );
        for title in ["Heading", "Speed", "Apparent wind (deg)"] {
            assert!(r.iter().any(|l| l.contains(title)), "{w}x{h}: no {title}");
        }
    }
}

#[test]
fn wide_screens_are_shared() {
    // The fault: at 200x55 the left panes took 55 % of the width and stayed mostly empty.
    let r = rows(&render(Console(&app()), 200, 55));
    let left_edge = r[3]
        .chars()
        .position(|c| c == '┐')
        .expect("a pane on row 3");
    assert!(left_edge < 60, "the left panes end at column {left_edge}");
    let text = r.join("\n");
    assert!(text.contains("Tack times"), "the statistics pane:\n{text}");
}

#[test]
fn nothing_breaks_at_any_size() {
    let mut a = app();
    for focus in 0..3 {
        for w in (1..=130).step_by(7) {
            for h in (1..=60).step_by(6) {
                render(Console(&a), w, h);
            }
        }
        a.update(a.now, Action::View(ViewAction::CycleFocus));
        a.update(a.now, Action::View(ViewAction::ZoomIn));
        let _ = focus;
    }
}

#[test]
fn long_messages_are_joined_and_wrapped_at_words() {
    // The fault: the boat's 50-byte chunks were logged as lines of their own, cut mid-word.
    let a = app();
    let texts: Vec<&str> = a.log.iter().map(|l| l.text.as_str()).collect();
    for (_, t) in LONG {
        assert!(texts.contains(&t), "{t:?} not joined: {texts:?}");
    }
    let r = rows(&render(ui::log::LogPane(&a), 60, 12));
    let shown = r.join("\n");
    assert!(shown.contains("(No space left on"), "{shown}");
    for l in &r {
        let body = l.trim_matches('│').trim_end();
        assert!(!body.ends_with("selector.js"), "cut mid-word: {l}");
    }
}

#[test]
fn the_message_pane_scrolls_back_and_filters() {
    let mut a = app();
    let newest = rows(&render(ui::log::LogPane(&a), 60, 6)).join("\n");
    assert!(newest.contains("gps: no fix"), "{newest}");
    a.update(a.now, Action::View(ViewAction::Page(1)));
    let back = rows(&render(ui::log::LogPane(&a), 60, 6)).join("\n");
    assert!(
        !back.contains("gps: no fix") && back.contains("newer"),
        "{back}"
    );
    a.update(a.now, Action::View(ViewAction::Newest));
    a.update(a.now, Action::View(ViewAction::CycleFilter));
    a.update(a.now, Action::View(ViewAction::CycleFilter));
    let errors = rows(&render(ui::log::LogPane(&a), 60, 6)).join("\n");
    assert!(
        errors.contains("gps: no fix") && !errors.contains("statistics:"),
        "{errors}"
    );
    insta::assert_snapshot!(render(ui::log::LogPane(&a), 60, 6));
}

#[test]
fn the_map_zooms_pans_and_follows() {
    let mut a = app();
    let fitted = render(ui::map::MapPane(&a), 50, 20);
    a.update(a.now, Action::View(ViewAction::ZoomIn));
    a.update(a.now, Action::View(ViewAction::ZoomIn));
    let zoomed = render(ui::map::MapPane(&a), 50, 20);
    assert_ne!(rows(&fitted), rows(&zoomed));
    assert!(rows(&zoomed)[0].contains("x4"), "{:?}", rows(&zoomed)[0]);
    a.update(a.now, Action::View(ViewAction::ToggleFollow));
    insta::assert_snapshot!(render(ui::map::MapPane(&a), 50, 20));
}

#[test]
fn status_bar() {
    insta::assert_snapshot!(render(ui::status::StatusBar(&app()), 100, 3));
}

#[test]
fn status_bar_manual_requested() {
    let a = app_after(&[Action::ToggleTakeover]);
    insta::assert_snapshot!(render(ui::status::StatusBar(&a), 100, 3));
}

#[test]
fn status_bar_no_link() {
    insta::assert_snapshot!(render(ui::status::StatusBar(&App::default()), 80, 3));
}

#[test]
fn footer_when_steering() {
    let mut a = common::fed_app(RoverMode::Manual);
    act(&mut a, &[Action::ToggleTakeover, Action::Rudder(1)]);
    insta::assert_snapshot!(render(ui::footer::Footer(&a), 80, 1));
}

#[test]
fn help_dialog() {
    insta::assert_snapshot!(console_after(&[Action::ToggleHelp]));
}

#[test]
fn confirm_reset_dialog() {
    insta::assert_snapshot!(console_after(&[Action::AskResetSelector]));
}

#[test]
fn param_editor_with_refusal() {
    let mut a = app();
    feed_params(&mut a);
    edit_second_param(&mut a, 4, "2.5");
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
    edit_second_param(a, 3, "0.5");
    a.apply(
        now,
        &pv("TACK_EXPLORE", 0.3, 1, MavParamType::MAV_PARAM_TYPE_REAL32),
    );
    a.update(now, Action::Close);
}

#[test]
fn console_compact_charts_80x24() {
    insta::assert_snapshot!(console_after(&[Action::ToggleView]));
}

#[test]
fn console_log_focused_80x24() {
    insta::assert_snapshot!(console_after(&[Action::View(ViewAction::CycleFocus); 2]));
}

#[test]
fn footer_with_the_map_focused() {
    let a = app_after(&[Action::View(ViewAction::CycleFocus)]);
    insta::assert_snapshot!(render(ui::footer::Footer(&a), 80, 1));
}
