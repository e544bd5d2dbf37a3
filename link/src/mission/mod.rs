//! Missions over MAVLink: what a Windward mission ([`contract::mission::Mission`]) is in the
//! mission protocol's items ([`items`]), and the protocol that moves them ([`protocol`]).
//!
//! - [`items`]: the mapping between a mission and its MISSION, FENCE and RALLY item lists,
//!   both ways, each refused item named with its MAV_MISSION_RESULT.
//! - [`protocol`]: MAVLink's mission microservice, both ends, sans-IO; it moves [`Item`]s and
//!   knows nothing of what they mean.

pub mod items;
pub mod protocol;

pub use items::{Item, ItemError, MissionItems, from_items, to_items};
