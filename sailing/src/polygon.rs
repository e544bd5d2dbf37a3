//! Plane polygons in a local frame: inside or out, distance to the edge, the area centroid and
//! whether the edges cross. The navigation's safety zone and the mission file's validation
//! both use these, so that a zone the validation accepts is the zone the boat sails.

use crate::geo::Point;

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

#[cfg(test)]
mod tests {
    use super::*;

    /// A 100 m square, anticlockwise from the origin.
    fn square() -> Vec<Point> {
        [(0.0, 0.0), (100.0, 0.0), (100.0, 100.0), (0.0, 100.0)]
            .map(|(x, y)| Point::new(x, y))
            .to_vec()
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
        assert!(contains(&sq, Point::new(1.0, 99.0)));
        assert!(!contains(&sq, Point::new(-1.0, 50.0)));
    }
}
