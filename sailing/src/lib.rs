//! Sailing types and angle maths shared by every Windward crate.
//!
//! Conventions, used everywhere in Windward:
//! - angles are in degrees, as `f64`;
//! - a *heading* or a *direction* is a compass bearing: 0 = north, 90 = east, clockwise,
//!   normalised to `[0, 360)`;
//! - a wind *direction* is where the wind comes **from** (the meteorological convention);
//! - an *apparent wind angle* is measured from the bow, signed in `(-180, 180]`:
//!   positive when the wind comes over the starboard side, negative over the port side;
//! - a *rudder angle* is signed the way the boat turns: positive turns the bow to starboard.

pub mod angle;
pub mod bounds;
pub mod calendar;
pub mod fingerprint;
pub mod geo;
pub mod polygon;
pub mod tack;
#[cfg(any(test, feature = "testkit"))]
pub mod testkit;
pub mod text;
pub mod wind;

pub use angle::{AngleLowPass, CircularMean, signed_difference, wrap_180, wrap_360};
pub use bounds::Bounds;
pub use geo::{LatLon, LocalFrame, Point};
pub use tack::Tack;
pub use text::escape_control;
pub use wind::{ApparentWind, TrueWind, Velocity};
