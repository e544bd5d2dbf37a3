//! Geographic positions and the flat local frame every Windward crate shares: the simulator
//! turns its truth into GPS fixes with it, the navigation turns fixes into metres, the console
//! draws its map in it. One Earth radius, one projection.
//!
//! The frame is metres around an origin, `x` east, `y` north, by an equirectangular projection:
//! accurate to well under a metre over the few kilometres a 1 m yacht sails (the error grows
//! with the square of the distance from the origin: about 0.1 % of the distance at 10 km in mid
//! latitudes).

use serde::{Deserialize, Serialize};

use crate::angle::{wrap_180, wrap_360};

/// Mean Earth radius, metres: the one radius of every conversion between degrees and metres.
pub const EARTH_RADIUS_M: f64 = 6_371_000.0;

/// Near the poles the frame's east-west scale is floored at that of this latitude, degrees,
/// so that the conversion stays finite (the projection is meaningless there anyway).
const POLAR_FLOOR_DEG: f64 = 89.9;

/// A geographic position in degrees (WGS-84 as the GPS gives it).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LatLon {
    /// Latitude, degrees, positive north, `[-90, 90]`.
    pub lat: f64,
    /// Longitude, degrees, positive east, `[-180, 180]`.
    pub lon: f64,
}

impl LatLon {
    /// A position from latitude and longitude in degrees.
    pub const fn new(lat: f64, lon: f64) -> Self {
        Self { lat, lon }
    }

    /// Whether both coordinates are finite and within their ranges.
    pub fn is_valid(&self) -> bool {
        self.lat.is_finite()
            && self.lon.is_finite()
            && (-90.0..=90.0).contains(&self.lat)
            && (-180.0..=180.0).contains(&self.lon)
    }
}

/// A point in a local frame, metres: `x` east, `y` north.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct Point {
    /// Metres east of the origin.
    pub x: f64,
    /// Metres north of the origin.
    pub y: f64,
}

impl Point {
    /// A point from its east and north coordinates, metres.
    pub const fn new(x: f64, y: f64) -> Self {
        Self { x, y }
    }

    /// Straight-line distance to `other`, metres.
    pub fn distance_to(&self, other: Point) -> f64 {
        (other.x - self.x).hypot(other.y - self.y)
    }

    /// Compass bearing from this point to `other`, degrees `[0, 360)` (0 when they coincide).
    pub fn bearing_to(&self, other: Point) -> f64 {
        bearing(other.x - self.x, other.y - self.y)
    }

    /// The point `distance_m` away along the compass bearing `bearing_deg`.
    pub fn offset(&self, bearing_deg: f64, distance_m: f64) -> Point {
        let r = bearing_deg.to_radians();
        Point {
            x: self.x + distance_m * r.sin(),
            y: self.y + distance_m * r.cos(),
        }
    }

    /// Whether both coordinates are finite.
    pub fn is_finite(&self) -> bool {
        self.x.is_finite() && self.y.is_finite()
    }
}

/// The compass bearing of the vector (east, north), `[0, 360)`; 0 for the null vector.
pub fn bearing(east: f64, north: f64) -> f64 {
    if east == 0.0 && north == 0.0 {
        return 0.0;
    }
    wrap_360(east.atan2(north).to_degrees())
}

/// A longitude brought back into `(-180, 180]` only when it is outside: one already inside
/// keeps its exact bits (a wrap through `rem_euclid` would round it).
fn normal_lon(lon: f64) -> f64 {
    if lon > 180.0 || lon <= -180.0 {
        wrap_180(lon)
    } else {
        lon
    }
}

/// The local frame: converts between [`LatLon`] and [`Point`] around an origin.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LocalFrame {
    origin: LatLon,
    /// Metres per degree of latitude.
    m_per_deg_lat: f64,
    /// Metres per degree of longitude at the origin's latitude.
    m_per_deg_lon: f64,
    /// The radius of the origin's parallel, metres (metres per radian of longitude).
    parallel_radius_m: f64,
}

impl LocalFrame {
    /// A frame centred on `origin`.
    ///
    /// Near the poles the east-west scale is floored at that of latitude 89.9 degrees so
    /// that the conversion stays finite.
    pub fn new(origin: LatLon) -> Self {
        let m_per_deg_lat = EARTH_RADIUS_M * std::f64::consts::PI / 180.0;
        let cos_lat = origin
            .lat
            .to_radians()
            .cos()
            .max(POLAR_FLOOR_DEG.to_radians().cos());
        Self {
            origin,
            m_per_deg_lat,
            m_per_deg_lon: m_per_deg_lat * cos_lat,
            parallel_radius_m: EARTH_RADIUS_M * cos_lat,
        }
    }

    /// The origin of the frame.
    pub fn origin(&self) -> LatLon {
        self.origin
    }

    /// The local point of a geographic position (the longitude difference taken the short
    /// way round the antimeridian).
    pub fn to_local(&self, p: LatLon) -> Point {
        let dlon = wrap_180(p.lon - self.origin.lon);
        Point {
            x: dlon * self.m_per_deg_lon,
            y: (p.lat - self.origin.lat) * self.m_per_deg_lat,
        }
    }

    /// The geographic position of a local point.
    pub fn to_latlon(&self, p: Point) -> LatLon {
        LatLon {
            lat: self.origin.lat + (p.y / EARTH_RADIUS_M).to_degrees(),
            lon: normal_lon(self.origin.lon + (p.x / self.parallel_radius_m).to_degrees()),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bearings_follow_the_compass() {
        let o = Point::new(0.0, 0.0);
        assert!((o.bearing_to(Point::new(0.0, 10.0)) - 0.0).abs() < 1e-12);
        assert!((o.bearing_to(Point::new(10.0, 0.0)) - 90.0).abs() < 1e-12);
        assert!((o.bearing_to(Point::new(0.0, -10.0)) - 180.0).abs() < 1e-12);
        assert!((o.bearing_to(Point::new(-10.0, 0.0)) - 270.0).abs() < 1e-12);
        assert!((o.bearing_to(Point::new(1.0, 1.0)) - 45.0).abs() < 1e-12);
        assert!((o.distance_to(Point::new(3.0, 4.0)) - 5.0).abs() < 1e-12);
        assert_eq!(o.bearing_to(o), 0.0);
    }

    #[test]
    fn offset_goes_where_the_bearing_points() {
        let p = Point::new(5.0, -2.0).offset(135.0, 10.0);
        assert!((Point::new(5.0, -2.0).distance_to(p) - 10.0).abs() < 1e-9);
        assert!((Point::new(5.0, -2.0).bearing_to(p) - 135.0).abs() < 1e-9);
    }

    #[test]
    fn one_degree_of_latitude_is_111_km() {
        let f = LocalFrame::new(LatLon::new(50.0, -1.0));
        let p = f.to_local(LatLon::new(51.0, -1.0));
        assert!((p.y - 111_195.0).abs() < 1.0, "{p:?}");
        assert!(p.x.abs() < 1e-9);
        // A degree of longitude at 50 N is cos(50) of that.
        let q = f.to_local(LatLon::new(50.0, 0.0));
        assert!(
            (q.x - 111_195.0 * 50f64.to_radians().cos()).abs() < 1.0,
            "{q:?}"
        );
        // One minute of latitude is about 1853 m.
        let m = f.to_latlon(Point::new(0.0, 1853.25));
        assert!((m.lat - 50.0 - 1.0 / 60.0).abs() < 1e-5, "{m:?}");
    }

    #[test]
    fn the_one_radius_is_the_mean_earth_radius() {
        // Both directions use it: a metre is the same metre to the simulator and the navigation.
        let f = LocalFrame::new(LatLon::new(0.0, 0.0));
        let north = f.to_latlon(Point::new(
            0.0,
            EARTH_RADIUS_M * std::f64::consts::PI / 180.0,
        ));
        assert!((north.lat - 1.0).abs() < 1e-12, "{north:?}");
        assert!((f.to_local(LatLon::new(1.0, 0.0)).y - 111_194.93).abs() < 0.01);
    }

    #[test]
    fn round_trip_and_antimeridian() {
        let f = LocalFrame::new(LatLon::new(-36.8, 179.999));
        let east = LatLon::new(-36.801, -179.999);
        let p = f.to_local(east);
        assert!(
            p.x > 0.0 && p.x < 300.0,
            "short way across the antimeridian: {p:?}"
        );
        let back = f.to_latlon(p);
        assert!((back.lat - east.lat).abs() < 1e-9 && (back.lon - east.lon).abs() < 1e-9);
        let q = f.to_latlon(Point::new(-1234.5, 678.9));
        let p2 = f.to_local(q);
        assert!((p2.x + 1234.5).abs() < 1e-6 && (p2.y - 678.9).abs() < 1e-6);
        let g = LocalFrame::new(LatLon::new(50.9, -1.4));
        let r = g.to_local(g.to_latlon(Point::new(100.0, -250.0)));
        assert!(
            (r.x - 100.0).abs() < 1e-6 && (r.y + 250.0).abs() < 1e-6,
            "{r:?}"
        );
    }

    #[test]
    fn a_longitude_inside_its_range_keeps_its_bits() {
        let f = LocalFrame::new(LatLon::new(50.9, -1.4));
        let lon = f.to_latlon(Point::new(0.0, 10.0)).lon;
        assert_eq!(lon.to_bits(), (-1.4f64).to_bits());
        assert_eq!(normal_lon(181.0), -179.0);
        assert_eq!(normal_lon(-180.0), 180.0);
    }

    #[test]
    fn the_poles_stay_finite() {
        let f = LocalFrame::new(LatLon::new(90.0, 0.0));
        let p = f.to_local(LatLon::new(89.999, 90.0));
        assert!(p.is_finite(), "{p:?}");
        assert!(f.to_latlon(Point::new(50.0, -50.0)).lon.is_finite());
    }

    #[test]
    fn validity() {
        assert!(LatLon::new(50.0, -1.0).is_valid());
        assert!(!LatLon::new(91.0, 0.0).is_valid());
        assert!(!LatLon::new(0.0, 180.5).is_valid());
        assert!(!LatLon::new(f64::NAN, 0.0).is_valid());
    }
}
