//! Which tack a boat is on.

use serde::{Deserialize, Serialize};

/// The side the wind comes over: starboard tack when it comes over the starboard side.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Tack {
    /// Wind over the port side (apparent wind angle negative).
    Port,
    /// Wind over the starboard side (apparent wind angle positive).
    Starboard,
}

impl Tack {
    /// The tack for a signed wind angle from the bow (apparent or true).
    ///
    /// Exactly head to wind (0) and dead downwind (180) count as starboard.
    pub fn from_wind_angle(angle_deg: f64) -> Self {
        let a = crate::wrap_180(angle_deg);
        if a < 0.0 && a > -180.0 {
            Tack::Port
        } else {
            Tack::Starboard
        }
    }

    /// The tack a boat is on when steering `heading` in a wind coming from `wind_from`.
    pub fn from_heading(heading_deg: f64, wind_from_deg: f64) -> Self {
        Self::from_wind_angle(crate::signed_difference(wind_from_deg, heading_deg))
    }

    /// The other tack.
    pub fn opposite(self) -> Self {
        match self {
            Tack::Port => Tack::Starboard,
            Tack::Starboard => Tack::Port,
        }
    }

    /// +1 for starboard, -1 for port: the sign of wind angles on this tack.
    pub fn sign(self) -> f64 {
        match self {
            Tack::Port => -1.0,
            Tack::Starboard => 1.0,
        }
    }

    /// The lowercase name, as used in files and telemetry.
    pub fn name(self) -> &'static str {
        match self {
            Tack::Port => "port",
            Tack::Starboard => "starboard",
        }
    }
}

impl std::fmt::Display for Tack {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tack_from_wind_angle() {
        assert_eq!(Tack::from_wind_angle(45.0), Tack::Starboard);
        assert_eq!(Tack::from_wind_angle(-45.0), Tack::Port);
        assert_eq!(Tack::from_wind_angle(315.0), Tack::Port);
        assert_eq!(Tack::from_wind_angle(0.0), Tack::Starboard);
    }

    #[test]
    fn tack_from_heading() {
        // Wind from the north, heading north-east: the wind is on the port bow.
        assert_eq!(Tack::from_heading(45.0, 0.0), Tack::Port);
        assert_eq!(Tack::from_heading(315.0, 0.0), Tack::Starboard);
        assert_eq!(Tack::Port.opposite(), Tack::Starboard);
        assert_eq!(Tack::Port.sign(), -1.0);
    }
}
