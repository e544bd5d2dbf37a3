//! `windward connect --upload FILE`: the mission file offered at the boat's first HEARTBEAT,
//! uploaded only once confirmed, its outcome shown, as pure state transitions against the
//! link's own mission server.

mod common;

use std::path::{Path, PathBuf};
use std::time::Duration;

use app::action::key_to_action;
use app::boat_mission::Download;
use app::outgoing::Outgoing;
use app::state::{App, Overlay};
use link::RoverMode;
use link::dialect::generated::{
    MavMessage, MavMissionResult, MavMissionType as T, MavSeverity, STATUSTEXT_DATA,
};
use link::mission::protocol::server::{MissionServer, Output, Partner, ServerEvent};
use ratatui::crossterm::event::{KeyCode, KeyEvent, KeyModifiers};

fn key(app: &mut App, c: KeyCode) -> Vec<Outgoing> {
    let a = key_to_action(app.input_mode(), KeyEvent::new(c, KeyModifiers::NONE));
    a.map(|a| app.update(app.now, a)).unwrap_or_default()
}

fn asset(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../assets/missions")
        .join(name)
}

fn boat_frame(app: &mut App, m: &link::Message) {
    for f in link::FrameParser::new().parse_all(&common::frame(0, m)) {
        app.receive(app.now, &f.expect("frame"));
    }
}

fn logged(a: &App, what: &str) -> usize {
    a.log.iter().filter(|l| l.text.contains(what)).count()
}

/// The boat: the link's mission server sailing `sailing`, deciding uploads with `verdict`.
struct Boat {
    server: MissionServer<()>,
    verdict: MavMissionResult,
    /// Mission messages the console sent, by kind.
    counts_sent: Vec<(T, u16)>,
    items_sent: usize,
    uploads: Vec<T>,
}

impl Boat {
    fn new(sailing: &contract::mission::Mission, verdict: MavMissionResult) -> Self {
        let items = link::mission::to_items(sailing);
        let mut server = MissionServer::new();
        server.set_in_force(T::MAV_MISSION_TYPE_MISSION, items.mission);
        server.set_in_force(T::MAV_MISSION_TYPE_FENCE, items.fence);
        Self {
            server,
            verdict,
            counts_sent: Vec::new(),
            items_sent: 0,
            uploads: Vec::new(),
        }
    }

    /// `steps` ticks of 50 ms: what the console sends is answered and the answers fed back.
    fn serve(&mut self, app: &mut App, steps: u32) {
        let me = Partner {
            route: (),
            sysid: app.me.0,
            compid: app.me.1,
        };
        for i in 0..steps {
            let now = app.now + Duration::from_millis(50);
            for o in app.tick(now) {
                if let Outgoing::Mission(m) = o {
                    match &*m {
                        MavMessage::MISSION_COUNT(c) => {
                            self.counts_sent.push((c.mission_type, c.count))
                        }
                        MavMessage::MISSION_ITEM_INT(_) => self.items_sent += 1,
                        _ => {}
                    }
                    self.server.handle(now, me, &m);
                }
            }
            self.server.poll(now);
            let mut out = self.server.take_output();
            while !out.is_empty() {
                let mut more = Vec::new();
                for o in out {
                    match o {
                        Output::Send { msg, .. } => app.apply(now, &link::Message::from(*msg)),
                        Output::Event(ServerEvent::Uploaded {
                            decision,
                            mission_type,
                            ..
                        }) => {
                            self.uploads.push(mission_type);
                            if self.verdict != MavMissionResult::MAV_MISSION_ACCEPTED {
                                // The boat names the item it refuses, as its STATUSTEXT.
                                app.apply(now, &statustext("mission refused: item 3: bad radius"));
                            }
                            self.server.answer(decision, self.verdict);
                            more.extend(self.server.take_output());
                        }
                        Output::Event(_) => {}
                    }
                }
                out = more;
            }
            if i % 20 == 0 {
                app.apply(now, &common::boat_heartbeat(RoverMode::Auto));
            }
        }
    }
}

fn statustext(text: &str) -> link::Message {
    MavMessage::STATUSTEXT(STATUSTEXT_DATA {
        severity: MavSeverity::MAV_SEVERITY_ERROR,
        text: text.into(),
        id: 0,
        chunk_seq: 0,
    })
    .into()
}

/// The status bar as text, 200 columns.
fn status_line(a: &App) -> String {
    let area = ratatui::layout::Rect::new(0, 0, 200, 3);
    let mut buf = ratatui::buffer::Buffer::empty(area);
    ratatui::widgets::Widget::render(app::ui::status::StatusBar(a), area, &mut buf);
    buf.content().iter().map(|c| c.symbol()).collect()
}

fn paper_trial() -> contract::mission::Mission {
    contract::mission::Mission::load(asset("paper-trial.toml")).expect("mission")
}

/// A console offering `file` for upload, connected to a boat sailing the paper trial, its
/// download done.
fn connected(file: &str, verdict: MavMissionResult) -> (App, Boat) {
    connected_on(&paper_trial(), file, verdict)
}

/// The same, the boat sailing `sailing`.
fn connected_on(
    sailing: &contract::mission::Mission,
    file: &str,
    verdict: MavMissionResult,
) -> (App, Boat) {
    let mut a = App::new(None);
    a.upload = Some(app::upload::read(&asset(file)).expect("reads"));
    let boat = Boat::new(sailing, verdict);
    boat_frame(&mut a, &common::boat_heartbeat(RoverMode::Auto));
    assert_eq!(
        a.overlay,
        Overlay::ConfirmUpload,
        "offered at the first heartbeat"
    );
    (a, boat)
}

#[test]
fn confirmed_upload_sends_the_lists_and_shows_acceptance() {
    let (mut a, mut boat) = connected("safety-zone.toml", MavMissionResult::MAV_MISSION_ACCEPTED);
    let up = a.upload.clone().expect("offered");
    assert_eq!(up.lists.len(), 2, "the safety zone goes in the FENCE list");
    // The dialog names the mission, its tasks and marks.
    let area = ratatui::layout::Rect::new(0, 0, 80, 24);
    let mut buf = ratatui::buffer::Buffer::empty(area);
    ratatui::widgets::Widget::render(app::ui::dialogs::ConfirmUpload(&a), area, &mut buf);
    let screen: String = buf.content().iter().map(|c| c.symbol()).collect();
    assert!(screen.contains(&up.map.name), "{screen}");
    assert!(screen.contains(&format!("{} tasks", up.map.tasks.len())));
    assert!(screen.contains(&up.map.marks[0].name));
    key(&mut a, KeyCode::Char('y'));
    assert_eq!(a.overlay, Overlay::None);
    boat.serve(&mut a, 400);
    assert_eq!(
        boat.counts_sent,
        vec![
            (T::MAV_MISSION_TYPE_MISSION, up.lists[0].1.len() as u16),
            (T::MAV_MISSION_TYPE_FENCE, up.lists[1].1.len() as u16),
        ]
    );
    assert_eq!(boat.items_sent, up.lists[0].1.len() + up.lists[1].1.len());
    assert_eq!(
        boat.uploads,
        vec![T::MAV_MISSION_TYPE_MISSION, T::MAV_MISSION_TYPE_FENCE]
    );
    assert_eq!(logged(&a, "mission upload accepted"), 1);
    assert_eq!(a.upload_result.as_ref().map(|r| r.0), Some(true));
    assert!(status_line(&a).contains("UPLOAD ACCEPTED"));
    // Downloaded back and drawn, the file's names kept for the same course.
    assert_eq!(a.boat_mission.state, Download::Done);
    assert_eq!(logged(&a, &format!("the course of {}", up.map.name)), 1);
    assert_eq!(a.mission.as_ref().map(|m| &m.name), Some(&up.map.name));
}

/// A mission without a zone empties the boat's FENCE: the old zone does not stay in force.
#[test]
fn a_mission_without_a_zone_empties_the_fence() {
    let zoned = contract::mission::Mission::load(asset("triangle.toml")).expect("mission");
    let (mut a, mut boat) = connected_on(
        &zoned,
        "paper-trial.toml",
        MavMissionResult::MAV_MISSION_ACCEPTED,
    );
    let n = a.upload.as_ref().map_or(0, |u| u.lists[0].1.len()) as u16;
    key(&mut a, KeyCode::Char('y'));
    boat.serve(&mut a, 400);
    let fence = link::mission::to_items(&zoned).fence.len();
    assert!(fence > 0, "the boat sailed a zone");
    assert_eq!(
        boat.counts_sent,
        vec![
            (T::MAV_MISSION_TYPE_MISSION, n),
            (T::MAV_MISSION_TYPE_FENCE, 0)
        ]
    );
    assert!(boat.server.in_force(T::MAV_MISSION_TYPE_FENCE).is_empty());
    assert_eq!(logged(&a, "mission upload accepted"), 1);
}

#[test]
fn cancelled_upload_sends_nothing() {
    let (mut a, mut boat) = connected("triangle.toml", MavMissionResult::MAV_MISSION_ACCEPTED);
    assert!(key(&mut a, KeyCode::Char('n')).is_empty());
    assert_eq!(a.overlay, Overlay::None);
    assert_eq!(logged(&a, "upload cancelled"), 1);
    boat.serve(&mut a, 200);
    assert!(boat.counts_sent.is_empty(), "{:?}", boat.counts_sent);
    assert!(boat.uploads.is_empty());
    assert!(!a.boat_mission.uploading());
    // U asks again; the download of the boat's own mission was undisturbed.
    key(&mut a, KeyCode::Char('U'));
    assert_eq!(a.overlay, Overlay::ConfirmUpload);
    key(&mut a, KeyCode::Esc);
    assert_eq!(a.boat_mission.state, Download::Done);
    assert_eq!(logged(&a, "mission from the boat: "), 1);
}

#[test]
fn a_refusal_is_shown_with_the_item() {
    let (mut a, mut boat) = connected(
        "triangle.toml",
        MavMissionResult::MAV_MISSION_INVALID_PARAM3,
    );
    key(&mut a, KeyCode::Enter);
    boat.serve(&mut a, 200);
    assert_eq!(
        boat.uploads,
        vec![T::MAV_MISSION_TYPE_MISSION],
        "stops at the refusal"
    );
    assert_eq!(logged(&a, "mission upload refused"), 1);
    assert_eq!(logged(&a, "MAV_MISSION_INVALID_PARAM3"), 1);
    assert_eq!(logged(&a, "item 3: bad radius"), 1);
    assert_eq!(a.upload_result.as_ref().map(|r| r.0), Some(false));
    assert!(status_line(&a).contains("UPLOAD REFUSED"));
    assert!(!a.boat_mission.uploading());
    assert_eq!(logged(&a, "mission upload accepted"), 0);
}

#[test]
fn a_bad_file_is_an_error_naming_it() {
    let dir = common::tmp_dir("upload-bad");
    let bad = common::file(&dir, "broken.toml", "name = \"x\"\n[[tasks]]\nkind = 12\n");
    let e = app::upload::read(Path::new(&bad)).expect_err("refused");
    assert!(e.contains("broken.toml"), "{e}");
    let e = app::upload::read(&dir.join("missing.plan")).expect_err("refused");
    assert!(e.contains("missing.plan"), "{e}");
    let other = common::file(&dir, "mission.json", "{}");
    let e = app::upload::read(Path::new(&other)).expect_err("refused");
    assert!(e.contains("mission.json") && e.contains("extension"), "{e}");
    // .plan and WPL files read by extension, as `autopilot mission convert` writes them.
    let m = paper_trial();
    for (name, format) in [
        ("t.plan", link::mission::format::Format::Plan),
        ("t.waypoints", link::mission::format::Format::Waypoints),
    ] {
        let text = link::mission::format::write_mission(&m, name, format).expect("writes");
        let path = common::file(&dir, name, &text);
        let up = app::upload::read(Path::new(&path)).expect("reads");
        assert_eq!(
            up.map.tasks.len(),
            app::mission::MissionMap::of(&m).tasks.len()
        );
    }
    // Without a file, U says how to give one; nothing is sent.
    let mut a = App::new(None);
    boat_frame(&mut a, &common::boat_heartbeat(RoverMode::Auto));
    assert!(key(&mut a, KeyCode::Char('U')).is_empty());
    assert_eq!(a.overlay, Overlay::None);
    assert_eq!(logged(&a, "--upload FILE"), 1);
}
