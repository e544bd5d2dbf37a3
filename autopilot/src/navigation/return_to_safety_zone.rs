//! The safety zone and the return to it.
//!
//! The zone is a simple polygon with a margin. The task runner checks it at every step:
//! - the boat is *out* when it is less than `margin` inside the polygon's edge, or outside the
//!   polygon: that is, outside the polygon shrunk by the margin. The margin is the room left
//!   for turning back before the real edge is crossed;
//! - when out, the current task is suspended and the boat sails to the polygon's centroid
//!   (beating if it is upwind) until it is `2 x margin` inside the edge; then the suspended
//!   task resumes. The band between the two distances is the hysteresis that keeps the boat
//!   from flickering in and out.
//!
//! The mission validation makes sure that the centroid is well inside the shrunk zone (a
//! concave zone whose centroid is near or beyond an edge is refused), so that the return
//! always ends.

use super::events::{NavEvent, Target, TaskCtx, TaskStep};
use super::geo::Point;
use super::to_waypoint::WaypointSteering;

/// The name of the target while returning, as reported in [`Target::name`].
pub const CENTROID_NAME: &str = "safety zone centroid";

/// A safety zone in local coordinates.
#[derive(Debug, Clone, PartialEq)]
pub struct SafetyZone {
    points: Vec<Point>,
    margin: f64,
    centroid: Point,
}

impl SafetyZone {
    /// A zone from its corners (in order, either way round, not repeating the first) and its
    /// margin in metres. `None` when it has fewer than 3 corners or no area.
    pub fn new(points: Vec<Point>, margin: f64) -> Option<Self> {
        let centroid = centroid(&points)?;
        Some(Self {
            points,
            margin,
            centroid,
        })
    }

    /// The corners.
    pub fn points(&self) -> &[Point] {
        &self.points
    }

    /// The margin, metres.
    pub fn margin(&self) -> f64 {
        self.margin
    }

    /// The area centroid, where the return heads.
    pub fn centroid(&self) -> Point {
        self.centroid
    }

    /// Distance from `p` to the polygon's edge, metres: positive inside, negative outside.
    pub fn signed_distance(&self, p: Point) -> f64 {
        signed_distance(&self.points, p)
    }

    /// Whether `p` is out in the sense of this module: less than the margin inside.
    pub fn is_out(&self, p: Point) -> bool {
        self.signed_distance(p) < self.margin
    }

    /// Whether `p` is far enough inside to end a return: at least twice the margin.
    pub fn is_well_inside(&self, p: Point) -> bool {
        self.signed_distance(p) >= 2.0 * self.margin
    }
}

use sailing::polygon::{centroid, signed_distance};

/// The runner's return towards the zone's centroid.
#[derive(Debug, Clone, Default)]
pub struct ReturnToSafetyZone {
    active: bool,
    steering: WaypointSteering,
}

impl ReturnToSafetyZone {
    /// Not returning.
    pub fn new() -> Self {
        Self::default()
    }

    /// Whether a return is under way (the current task is suspended).
    pub fn active(&self) -> bool {
        self.active
    }

    /// Checks the position against the zone, starting or ending the return; pushes
    /// [`NavEvent::LeftSafetyZone`] / [`NavEvent::ReenteredSafetyZone`] on the changes.
    /// Without a position nothing changes.
    pub fn check(
        &mut self,
        zone: &SafetyZone,
        position: Option<Point>,
        events: &mut Vec<NavEvent>,
    ) {
        let Some(p) = position else { return };
        if !self.active && zone.is_out(p) {
            self.active = true;
            self.steering = WaypointSteering::new();
            events.push(NavEvent::LeftSafetyZone);
        } else if self.active && zone.is_well_inside(p) {
            self.active = false;
            events.push(NavEvent::ReenteredSafetyZone);
        }
    }

    /// The steering back towards the centroid.
    pub fn step(&mut self, zone: &SafetyZone, ctx: &TaskCtx<'_>) -> TaskStep {
        let target = Some(Target {
            name: CENTROID_NAME.to_string(),
            point: zone.centroid(),
        });
        let (Some(pos), Some(sail)) = (ctx.position, ctx.sail) else {
            return TaskStep {
                target,
                ..TaskStep::default()
            };
        };
        let s = self.steering.steer(pos, zone.centroid(), sail, ctx.config);
        TaskStep {
            steer: Some(s.steer),
            target,
            laylines: s.laylines,
            done: false,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn square() -> Vec<Point> {
        vec![
            Point::new(0.0, 0.0),
            Point::new(100.0, 0.0),
            Point::new(100.0, 100.0),
            Point::new(0.0, 100.0),
        ]
    }

    #[test]
    fn out_then_back_with_hysteresis() {
        let zone = SafetyZone::new(square(), 5.0).expect("zone");
        let mut r = ReturnToSafetyZone::new();
        let mut ev = Vec::new();
        r.check(&zone, Some(Point::new(50.0, 50.0)), &mut ev);
        assert!(!r.active());
        r.check(&zone, Some(Point::new(50.0, 95.5)), &mut ev);
        assert!(r.active(), "within the margin of the edge counts as out");
        assert_eq!(ev, vec![NavEvent::LeftSafetyZone]);
        r.check(&zone, Some(Point::new(50.0, 93.0)), &mut ev);
        assert!(r.active(), "7 m inside is not yet 2 x margin");
        r.check(&zone, None, &mut ev);
        assert!(r.active());
        r.check(&zone, Some(Point::new(50.0, 89.0)), &mut ev);
        assert!(!r.active());
        assert_eq!(ev.last(), Some(&NavEvent::ReenteredSafetyZone));
    }
}
