//! Windward's operator console (`windward`): a terminal ground station for tack tuning and
//! manual takeover, over MAVLink 2 (the `link` crate's dialect and framing).
//!
//! The design follows ratatui's demo2: an [`App`](state::App) state fed by decoded telemetry
//! ([`App::apply`](state::App::apply)), keys turned into [`Action`](action::Action)s by a pure
//! function, [`App::update`](state::App::update) returning the [`Outgoing`](outgoing::Outgoing)
//! messages to send, one [`Widget`](ratatui::widgets::Widget) per pane ([`ui`]), every style in
//! [`theme`]. [`session`] glues them to bytes and time; [`run`] to a terminal and a link;
//! redraws are coalesced on a 34 ms tick (at most 30 a second).
//!
//! Flight data: sessions log what they receive ([`flightlog`], the .tlog convention);
//! [`replay`] plays a log back through the same state and panes; [`export`] turns one into a
//! CSV of tack attempts and a GPX track.

pub mod action;
pub mod boat_mission;
pub mod boot;
pub mod cli;
pub mod commands;
pub mod connection;
pub mod export;
pub mod flightlog;
pub mod mission;
pub mod nice;
pub mod outgoing;
pub mod param_editor;
pub mod paramfile;
pub mod params;
pub mod replay;
pub mod ring;
pub mod run;
pub mod session;
#[cfg(feature = "sim")]
pub mod sim;
pub mod state;
pub mod statustext;
pub mod steer;
pub mod tackstats;
pub mod target;
pub mod theme;
pub mod timefmt;
pub mod ui;
pub mod upload;
pub mod view_state;

pub use action::{Action, InputMode, key_to_action};
pub use outgoing::Outgoing;
pub use state::App;
