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

/// Whether `p` is inside the polygon (even-odd rule).
pub fn contains(poly: &[Point], p: Point) -> bool {
    let mut inside = false;
    let n = poly.len();
    for i in 0..n {
        let a = poly[i];
        let b = poly[(i + 1) % n];
        if (a.y > p.y) != (b.y > p.y) {
            let x = a.x + (p.y - a.y) * (b.x - a.x) / (b.y - a.y);
            if p.x < x {
                inside = !inside;
            }
        }
    }
    inside
}

fn segment_distance(p: Point, a: Point, b: Point) -> f64 {
    let (dx, dy) = (b.x - a.x, b.y - a.y);
    let len2 = dx * dx + dy * dy;
    let t = if len2 > 0.0 {
        (((p.x - a.x) * dx + (p.y - a.y) * dy) / len2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    p.distance_to(Point::new(a.x + t * dx, a.y + t * dy))
}

/// Distance from `p` to the polygon's boundary, positive inside, negative outside.
pub fn signed_distance(poly: &[Point], p: Point) -> f64 {
    let n = poly.len();
    let d = (0..n)
        .map(|i| segment_distance(p, poly[i], poly[(i + 1) % n]))
        .fold(f64::INFINITY, f64::min);
    if contains(poly, p) { d } else { -d }
}

/// The area centroid of a polygon, `None` with fewer than 3 corners or a null area.
pub fn centroid(poly: &[Point]) -> Option<Point> {
    if poly.len() < 3 {
        return None;
    }
    let n = poly.len();
    let (mut a2, mut cx, mut cy) = (0.0, 0.0, 0.0);
    for i in 0..n {
        let p = poly[i];
        let q = poly[(i + 1) % n];
        let cross = p.x * q.y - q.x * p.y;
        a2 += cross;
        cx += (p.x + q.x) * cross;
        cy += (p.y + q.y) * cross;
    }
    if !a2.is_finite() || a2.abs() < 1e-9 {
        return None;
    }
    Some(Point::new(cx / (3.0 * a2), cy / (3.0 * a2)))
}

fn orientation(a: Point, b: Point, c: Point) -> f64 {
    (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x)
}

fn segments_intersect(a: Point, b: Point, c: Point, d: Point) -> bool {
    let o1 = orientation(a, b, c);
    let o2 = orientation(a, b, d);
    let o3 = orientation(c, d, a);
    let o4 = orientation(c, d, b);
    if o1 * o2 < 0.0 && o3 * o4 < 0.0 {
        return true;
    }
    let on = |p: Point, q: Point, r: Point, o: f64| {
        o == 0.0
            && r.x >= p.x.min(q.x)
            && r.x <= p.x.max(q.x)
            && r.y >= p.y.min(q.y)
            && r.y <= p.y.max(q.y)
    };
    on(a, b, c, o1) || on(a, b, d, o2) || on(c, d, a, o3) || on(c, d, b, o4)
}

/// The first pair of non-adjacent edges that cross, as edge indices (edge `i` runs from
/// corner `i` to corner `i + 1`), or `None` for a simple polygon.
pub fn self_intersection(poly: &[Point]) -> Option<(usize, usize)> {
    let n = poly.len();
    for i in 0..n {
        for j in (i + 1)..n {
            let adjacent = j == i + 1 || (i == 0 && j == n - 1);
            if adjacent {
                continue;
            }
            if segments_intersect(poly[i], poly[(i + 1) % n], poly[j], poly[(j + 1) % n]) {
                return Some((i, j));
            }
        }
    }
    None
}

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
    fn geometry() {
        let sq = square();
        let c = centroid(&sq).expect("centroid");
        assert!((c.x - 50.0).abs() < 1e-9 && (c.y - 50.0).abs() < 1e-9);
        // Clockwise gives the same centroid.
        let mut rev = sq.clone();
        rev.reverse();
        let c2 = centroid(&rev).expect("centroid");
        assert!((c2.x - 50.0).abs() < 1e-9 && (c2.y - 50.0).abs() < 1e-9);
        assert!((signed_distance(&sq, Point::new(50.0, 3.0)) - 3.0).abs() < 1e-9);
        assert!((signed_distance(&sq, Point::new(50.0, -4.0)) + 4.0).abs() < 1e-9);
        assert!((signed_distance(&sq, Point::new(103.0, 104.0)) + 5.0).abs() < 1e-9);
        assert_eq!(self_intersection(&sq), None);
        let bow_tie = vec![
            Point::new(0.0, 0.0),
            Point::new(10.0, 10.0),
            Point::new(10.0, 0.0),
            Point::new(0.0, 10.0),
        ];
        assert!(self_intersection(&bow_tie).is_some());
        assert_eq!(centroid(&sq[..2]), None);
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
