//! Missions on the wire: MAVLink's mission microservice ([`protocol`]), both ends, for the
//! three mission types (the mission, the fence, the rally points).
//!
//! The protocol moves `MISSION_ITEM_INT`s and knows nothing of what they mean; the mapping
//! between Windward's missions and the items is beside it.

pub mod protocol;
