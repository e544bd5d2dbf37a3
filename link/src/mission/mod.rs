//! Missions over MAVLink: what a Windward mission ([`contract::mission::Mission`]) is in the
//! mission protocol's items, and the ground stations' mission files.
//!
//! - [`items`]: the mapping between a mission and its MISSION, FENCE and RALLY item lists,
//!   both ways, each refused item named with its MAV_MISSION_RESULT;
//! - [`plan`] and [`wpl`]: QGroundControl's `.plan` and the `QGC WPL 110` waypoint file
//!   (MAVProxy, Mission Planner), read into items and written from them;
//! - [`format`]: the formats, reading and writing a mission in any of them, `convert`.

pub mod format;
pub mod items;
pub mod plan;
pub mod wpl;

pub use format::{FileError, Format};
pub use items::{Item, ItemError, MissionItems, from_items, to_items};
