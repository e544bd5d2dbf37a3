//! Missions over MAVLink: what a Windward mission ([`contract::mission::Mission`]) is in the
//! mission protocol's items ([`items`]), the protocol that moves them ([`protocol`]), and the
//! ground stations' mission files.
//!
//! - [`items`]: the mapping between a mission and its MISSION, FENCE and RALLY item lists,
//!   both ways, each refused item named with its MAV_MISSION_RESULT;
//! - [`protocol`]: MAVLink's mission microservice, both ends, sans-IO; it moves [`Item`]s and
//!   knows nothing of what they mean;
//! - [`plan`] and [`wpl`]: QGroundControl's `.plan` and the `QGC WPL 110` waypoint file
//!   (MAVProxy, Mission Planner), read into items and written from them;
//! - [`format`]: the formats, reading and writing a mission in any of them, `convert`.

pub mod format;
pub mod items;
pub mod plan;
pub mod protocol;
pub mod wpl;

pub use format::{FileError, Format};
pub use items::{Item, ItemError, MissionItems, from_items, to_items};
