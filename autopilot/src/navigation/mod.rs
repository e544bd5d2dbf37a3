//! The high level: the mission and its tasks, turned into orders for the helm.
//!
//! Sans-IO like the rest of the core: the [`Navigator`] is stepped with a [`NavInput`] (time,
//! position in the mission's local frame, heading, velocity, planning wind, obstacle sightings,
//! the helm's state) and answers a [`NavOutput`] (the [`Order`](crate::helm::order::Order) for
//! the helm, the task, the target, the laylines, events). Only [`Mission::load`] touches a file
//! (the mission file's schema and rules are `contract::mission`'s, shared with the console).
//!
//! - [`geo`]: latitude/longitude to local metres and back, bearings and distances (`sailing::geo`,
//!   the frame every crate shares);
//! - [`wind_estimate`]: the planning wind from the vane, the heading and the GPS velocity;
//! - [`steering`]: the settings, and the geometry of sailing relative to the wind;
//! - one module per task: [`to_waypoint`], [`keep_station`], [`obstacle_waypoints`],
//!   [`return_to_safety_zone`] (the runner's override), [`start_timer`];
//! - [`mission`]: the mission file (`contract::mission`) as the navigation takes it;
//! - [`runner`]: the task runner and its rules for orders.

pub mod events;
pub mod geo;
pub mod keep_station;
pub mod mission;
pub mod obstacle_waypoints;
pub mod return_to_safety_zone;
pub mod runner;
pub mod start_timer;
pub mod steering;
pub mod to_waypoint;
pub mod wind_estimate;

pub use events::{Laylines, NavEvent, Obstacle, Target, TaskKind};
pub use geo::{LatLon, LocalFrame, Point};
pub use mission::{Mission, MissionError, Problem, TackOverride, TaskSpec};
pub use runner::{NavError, NavInput, NavOutput, Navigator, TackOrigin};
pub use steering::NavConfig;
pub use wind_estimate::{WindEstimate, WindEstimator, WindEstimatorConfig, WindSample};
