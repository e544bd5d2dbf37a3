//! Geographic positions to local metres (x east, y north), the flat frame the navigation uses.

/// Mean Earth radius, m (the navigation's value).
pub const EARTH_RADIUS_M: f64 = 6_371_008.8;

/// A flat local frame centred on an origin.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LocalFrame {
    lat0: f64,
    lon0: f64,
    m_per_deg_lat: f64,
    m_per_deg_lon: f64,
}

impl LocalFrame {
    /// A frame centred on (`lat`, `lon`), degrees.
    pub fn new(lat: f64, lon: f64) -> Self {
        let m_per_deg_lat = EARTH_RADIUS_M * std::f64::consts::PI / 180.0;
        let cos_lat = lat.to_radians().cos().max(89.9f64.to_radians().cos());
        Self {
            lat0: lat,
            lon0: lon,
            m_per_deg_lat,
            m_per_deg_lon: m_per_deg_lat * cos_lat,
        }
    }

    /// Local metres (east, north) of a position.
    pub fn to_local(&self, lat: f64, lon: f64) -> (f64, f64) {
        let dlon = sailing::angle::wrap_180(lon - self.lon0);
        (
            dlon * self.m_per_deg_lon,
            (lat - self.lat0) * self.m_per_deg_lat,
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn twenty_metres_north() {
        let f = LocalFrame::new(50.935, -1.396);
        let (x, y) = f.to_local(50.935_179_9, -1.396);
        assert!(x.abs() < 1e-6);
        assert!((y - 20.0).abs() < 0.05, "{y}");
    }
}
