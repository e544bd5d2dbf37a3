//! The navigation's geometry is the one every crate shares ([`sailing::geo`]): latitude and
//! longitude, local metres (`x` east, `y` north) in a flat frame around the mission's centre,
//! one Earth radius.

pub use sailing::geo::{EARTH_RADIUS_M, LatLon, LocalFrame, Point, bearing};
