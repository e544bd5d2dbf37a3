//! Sailing to a mark, or to an alternative mark when an obstacle blocks the way.
//!
//! While the boat sails towards its normal mark (its heading within
//! [`HEADING_TOLERANCE`] of the mark's bearing), an obstacle sighted ahead (within 90 degrees
//! of the bow) and within the task's detection range makes it take the alternative mark for
//! the rest of the task. The task is done when the chosen mark is reached. Sightings while the
//! boat is heading elsewhere (beating away from the mark, say) do not count: the obstacle is
//! then not between the boat and the mark.

use sailing::signed_difference;

use super::events::{NavEvent, Obstacle, TaskCtx, TaskStep};
use super::geo::Point;
use super::to_waypoint::ToWaypoint;

/// The heading must be within this many degrees of the normal mark's bearing for a sighting
/// to count, degrees (the reference's 30).
pub const HEADING_TOLERANCE: f64 = 30.0;
/// Only sightings within this angle of the bow count, degrees.
pub const AHEAD_HALF_ANGLE: f64 = 90.0;
/// Default detection range, metres.
pub const DEFAULT_DETECT_RANGE: f64 = contract::mission::DEFAULT_DETECT_RANGE_M;

/// A named mark, local coordinates.
#[derive(Debug, Clone, PartialEq)]
pub struct Mark {
    /// The waypoint's name.
    pub name: String,
    /// Where it is.
    pub point: Point,
}

/// The obstacle_waypoints task.
#[derive(Debug, Clone)]
pub struct ObstacleWaypoints {
    normal: Mark,
    alternative: Mark,
    accept_radius: f64,
    detect_range: f64,
    switched: bool,
    /// The leg to the mark chosen now.
    leg: ToWaypoint,
}

impl ObstacleWaypoints {
    /// A task to reach `normal`, or `alternative` once an obstacle is seen within
    /// `detect_range` metres on the way to `normal`.
    pub fn new(normal: Mark, alternative: Mark, accept_radius: f64, detect_range: f64) -> Self {
        let leg = ToWaypoint::new(normal.name.clone(), normal.point, accept_radius);
        Self {
            normal,
            alternative,
            accept_radius,
            detect_range,
            switched: false,
            leg,
        }
    }

    /// Whether the task has switched to the alternative mark.
    pub fn switched(&self) -> bool {
        self.switched
    }

    fn blocking(&self, obstacles: &[Obstacle]) -> bool {
        obstacles.iter().any(|o| {
            o.range_m.is_finite()
                && o.bearing_deg.is_finite()
                && o.range_m >= 0.0
                && o.range_m <= self.detect_range
                && sailing::wrap_180(o.bearing_deg).abs() <= AHEAD_HALF_ANGLE
        })
    }

    /// One step.
    pub fn step(&mut self, ctx: &TaskCtx<'_>, events: &mut Vec<NavEvent>) -> TaskStep {
        if !self.switched
            && let Some(pos) = ctx.position
            && signed_difference(ctx.heading, pos.bearing_to(self.normal.point)).abs()
                <= HEADING_TOLERANCE
            && self.blocking(ctx.obstacles)
        {
            self.switched = true;
            self.leg = ToWaypoint::new(
                self.alternative.name.clone(),
                self.alternative.point,
                self.accept_radius,
            );
            events.push(NavEvent::ObstacleAvoided {
                alternative: self.alternative.name.clone(),
            });
        }
        // The leg to the chosen mark is sailed exactly as a to_waypoint task.
        self.leg.step(ctx, events)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::navigation::steering::{NavConfig, SailCtx, Steer};
    use sailing::Tack;

    fn task() -> ObstacleWaypoints {
        ObstacleWaypoints::new(
            Mark {
                name: "N".into(),
                point: Point::new(0.0, -100.0),
            },
            Mark {
                name: "ALT".into(),
                point: Point::new(-50.0, -100.0),
            },
            2.0,
            20.0,
        )
    }

    fn ctx<'a>(heading: f64, obstacles: &'a [Obstacle], cfg: &'a NavConfig) -> TaskCtx<'a> {
        TaskCtx {
            time_s: 0.0,
            position: Some(Point::new(0.0, 0.0)),
            heading,
            velocity: None,
            sail: Some(SailCtx {
                wind: 0.0,
                tack: Tack::Port,
                tacking: false,
            }),
            obstacles,
            config: cfg,
        }
    }

    #[test]
    fn sighting_ahead_on_the_way_switches() {
        let cfg = NavConfig::default();
        let mut t = task();
        let mut ev = Vec::new();
        // Heading at the mark (180), nothing seen: steer at N.
        let s = t.step(&ctx(180.0, &[], &cfg), &mut ev);
        assert_eq!(s.target.as_ref().map(|t| t.name.as_str()), Some("N"));
        assert_eq!(s.steer, Some(Steer::Heading(180.0)));
        // An obstacle too far away or behind does not count.
        let far = [Obstacle {
            bearing_deg: 5.0,
            range_m: 25.0,
        }];
        let behind = [Obstacle {
            bearing_deg: 170.0,
            range_m: 5.0,
        }];
        t.step(&ctx(180.0, &far, &cfg), &mut ev);
        t.step(&ctx(180.0, &behind, &cfg), &mut ev);
        assert!(!t.switched());
        // Seen while heading 60 degrees away from the mark: no switch.
        let near = [Obstacle {
            bearing_deg: -10.0,
            range_m: 8.0,
        }];
        t.step(&ctx(240.0, &near, &cfg), &mut ev);
        assert!(!t.switched());
        // Seen ahead while heading within 30 degrees of the mark: switch for good.
        let s = t.step(&ctx(200.0, &near, &cfg), &mut ev);
        assert!(t.switched());
        assert_eq!(s.target.as_ref().map(|t| t.name.as_str()), Some("ALT"));
        assert!(ev.contains(&NavEvent::ObstacleAvoided {
            alternative: "ALT".into()
        }));
        let s = t.step(&ctx(200.0, &[], &cfg), &mut ev);
        assert_eq!(s.target.as_ref().map(|t| t.name.as_str()), Some("ALT"));
    }
}
