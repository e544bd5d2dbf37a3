//! Missions over MAVLink: what a Windward mission ([`contract::mission::Mission`]) is in the
//! mission protocol's items ([`items`]).
//!
//! - [`items`]: the mapping between a mission and its MISSION, FENCE and RALLY item lists,
//!   both ways, each refused item named with its MAV_MISSION_RESULT.

pub mod items;

pub use items::{Item, ItemError, MissionItems, from_items, to_items};
