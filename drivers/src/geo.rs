//! Local metric coordinates around an origin and their latitude and longitude
//! (equirectangular projection: exact enough over a few kilometres).

use serde::{Deserialize, Serialize};

/// Mean Earth radius, m.
pub const EARTH_RADIUS: f64 = 6_371_000.0;

/// A local frame: x metres east and y metres north of an origin.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct LocalFrame {
    /// Latitude of the origin, degrees north.
    pub origin_lat: f64,
    /// Longitude of the origin, degrees east.
    pub origin_lon: f64,
}

impl LocalFrame {
    /// A frame around the given origin.
    pub fn new(origin_lat: f64, origin_lon: f64) -> Self {
        Self {
            origin_lat,
            origin_lon,
        }
    }

    /// Latitude and longitude, degrees, of a local point.
    pub fn to_lat_lon(&self, x: f64, y: f64) -> (f64, f64) {
        let lat = self.origin_lat + (y / EARTH_RADIUS).to_degrees();
        let lon = self.origin_lon
            + (x / (EARTH_RADIUS * self.origin_lat.to_radians().cos())).to_degrees();
        (lat, lon)
    }

    /// The local point, m east and north, of a latitude and longitude.
    pub fn to_local(&self, lat: f64, lon: f64) -> (f64, f64) {
        let y = (lat - self.origin_lat).to_radians() * EARTH_RADIUS;
        let x = (lon - self.origin_lon).to_radians()
            * EARTH_RADIUS
            * self.origin_lat.to_radians().cos();
        (x, y)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn round_trip_and_scale() {
        let f = LocalFrame::new(50.9, -1.4);
        let (lat, lon) = f.to_lat_lon(100.0, -250.0);
        let (x, y) = f.to_local(lat, lon);
        assert!((x - 100.0).abs() < 1e-6 && (y + 250.0).abs() < 1e-6);
        // One minute of latitude is about 1853 m.
        let (lat, _) = f.to_lat_lon(0.0, 1853.25);
        assert!((lat - 50.9 - 1.0 / 60.0).abs() < 1e-5, "{lat}");
        let (_, lon) = f.to_lat_lon(1000.0, 0.0);
        assert!(lon > -1.4);
    }
}
