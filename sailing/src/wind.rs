//! True and apparent wind, and the conversions between them.
//!
//! The apparent wind is the air's velocity relative to the boat: the true wind's velocity
//! minus the boat's velocity over ground. Both are handled as east/north vectors.

use crate::{signed_difference, wrap_180, wrap_360};
use serde::{Deserialize, Serialize};

/// A horizontal velocity in metres per second, east and north components.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct Velocity {
    /// Eastward component, m/s.
    pub east: f64,
    /// Northward component, m/s.
    pub north: f64,
}

impl Velocity {
    /// A velocity from a compass course (towards) and a speed.
    pub fn from_course(course_deg: f64, speed: f64) -> Self {
        let r = course_deg.to_radians();
        Self {
            east: speed * r.sin(),
            north: speed * r.cos(),
        }
    }

    /// The speed, m/s.
    pub fn speed(&self) -> f64 {
        self.east.hypot(self.north)
    }

    /// The compass course the velocity points towards, `[0, 360)` (0 when still).
    pub fn course(&self) -> f64 {
        wrap_360(self.east.atan2(self.north).to_degrees())
    }
}

/// The true wind: where it comes from, and how fast.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct TrueWind {
    /// Compass direction the wind comes from, `[0, 360)`.
    pub direction: f64,
    /// Speed, m/s.
    pub speed: f64,
}

/// The apparent wind as the boat's vane feels it.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ApparentWind {
    /// Angle from the bow, `(-180, 180]`, positive over starboard.
    pub angle: f64,
    /// Speed, m/s.
    pub speed: f64,
}

/// The air velocity of a wind coming from `from_deg` at `speed` (it blows the other way).
fn air_velocity(from_deg: f64, speed: f64) -> Velocity {
    Velocity::from_course(from_deg + 180.0, speed)
}

/// The direction a wind comes from, given the air's velocity.
fn from_direction(air: Velocity) -> f64 {
    wrap_360(air.course() + 180.0)
}

impl TrueWind {
    /// The air's velocity over ground.
    pub fn air_velocity(&self) -> Velocity {
        air_velocity(self.direction, self.speed)
    }

    /// The signed angle of this wind from a heading, `(-180, 180]`, positive over starboard.
    pub fn angle_from(&self, heading_deg: f64) -> f64 {
        signed_difference(self.direction, heading_deg)
    }

    /// The apparent wind on a boat steering `heading_deg` and moving at `boat` over ground.
    pub fn to_apparent(&self, heading_deg: f64, boat: Velocity) -> ApparentWind {
        let air = self.air_velocity();
        let rel = Velocity {
            east: air.east - boat.east,
            north: air.north - boat.north,
        };
        let speed = rel.speed();
        let angle = if speed > 0.0 {
            signed_difference(from_direction(rel), heading_deg)
        } else {
            0.0
        };
        ApparentWind { angle, speed }
    }
}

impl ApparentWind {
    /// The true wind from this apparent wind, the boat's heading and its velocity over ground.
    pub fn to_true(&self, heading_deg: f64, boat: Velocity) -> TrueWind {
        let rel = air_velocity(heading_deg + self.angle, self.speed);
        let air = Velocity {
            east: rel.east + boat.east,
            north: rel.north + boat.north,
        };
        let speed = air.speed();
        let direction = if speed > 0.0 {
            from_direction(air)
        } else {
            wrap_360(heading_deg + self.angle)
        };
        TrueWind { direction, speed }
    }

    /// The apparent wind angle folded to `[0, 180]`, as the sail table reads it.
    pub fn folded_angle(&self) -> f64 {
        wrap_180(self.angle).abs()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    #[test]
    fn still_boat_feels_the_true_wind() {
        let tw = TrueWind {
            direction: 0.0,
            speed: 3.0,
        };
        let aw = tw.to_apparent(90.0, Velocity::default());
        assert!((aw.angle + 90.0).abs() < 1e-9, "{aw:?}");
        assert!((aw.speed - 3.0).abs() < 1e-9);
    }

    #[test]
    fn sailing_upwind_brings_the_apparent_wind_forward() {
        // Wind from north at 2 m/s, boat heading 045 at 1 m/s: apparent wind stronger, further forward.
        let tw = TrueWind {
            direction: 0.0,
            speed: 2.0,
        };
        let aw = tw.to_apparent(45.0, Velocity::from_course(45.0, 1.0));
        assert!(aw.angle < 0.0 && aw.angle > -45.0, "{aw:?}");
        assert!(aw.speed > 2.0);
    }

    #[test]
    fn running_downwind_at_wind_speed_is_calm() {
        let tw = TrueWind {
            direction: 0.0,
            speed: 2.0,
        };
        let aw = tw.to_apparent(180.0, Velocity::from_course(180.0, 2.0));
        assert!(aw.speed < 1e-9);
    }

    proptest! {
        #[test]
        fn true_apparent_round_trip(
            dir in 0f64..360.0, ws in 0.1f64..15.0,
            heading in 0f64..360.0, course_off in -20f64..20.0, bs in 0f64..3.0,
        ) {
            let tw = TrueWind { direction: dir, speed: ws };
            let boat = Velocity::from_course(heading + course_off, bs);
            let aw = tw.to_apparent(heading, boat);
            prop_assume!(aw.speed > 1e-6);
            let back = aw.to_true(heading, boat);
            prop_assert!((back.speed - ws).abs() < 1e-9);
            prop_assert!(signed_difference(back.direction, dir).abs() < 1e-6);
        }
    }
}
