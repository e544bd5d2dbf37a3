//! The boat interface: what the autopilot reads from a boat and what it commands.
//!
//! Every backend (the simulator first, the Raspberry Pi later) speaks these types.
//!
//! # Freshness of sensor values
//! Each sensor field of [`Readings`] holds the **latest sample that sensor produced, with the
//! time it was measured**; it is `None` until the sensor's first sample. A sensor that dies
//! keeps its last sample, so its timestamp grows old: a consumer tells a stale or dead sensor
//! by comparing the sample's `time` with [`Readings::time`]. A sensor that keeps talking but
//! has nothing useful to say reports it in-band (a GPS without a fix reports
//! [`FixQuality::NoFix`] with fresh timestamps).

use serde::{Deserialize, Serialize};

/// Quality of a GPS fix, as the receiver reports it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum FixQuality {
    /// No position: latitude and longitude must not be used.
    NoFix,
    /// A two-dimensional fix (few satellites).
    Fix2d,
    /// A three-dimensional fix.
    Fix3d,
    /// A differentially corrected fix.
    Differential,
}

impl FixQuality {
    /// Whether the position of a fix of this quality may be used.
    pub fn has_position(self) -> bool {
        !matches!(self, FixQuality::NoFix)
    }
}

/// One GPS fix.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct GpsFix {
    /// When the fix was measured, s since start.
    pub time: f64,
    /// Latitude, degrees north.
    pub lat: f64,
    /// Longitude, degrees east.
    pub lon: f64,
    /// Speed over ground, m/s.
    pub speed_over_ground: f64,
    /// Course over ground, compass degrees `[0, 360)`; `None` when the receiver does not know
    /// it (standing still, an empty course field): never to be taken as north.
    pub course_over_ground: Option<f64>,
    /// Fix quality.
    pub quality: FixQuality,
    /// Satellites used.
    pub satellites: u8,
}

/// One sample of the inertial measurement unit.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ImuReading {
    /// When the sample was measured, s since start.
    pub time: f64,
    /// Compass heading of the bow, `[0, 360)`.
    pub heading: f64,
    /// Rate of turn, deg/s, positive turning to starboard (clockwise).
    pub rate_of_turn: f64,
    /// Heel, deg, positive with the starboard side down.
    pub roll: f64,
    /// Pitch, deg, positive bow up (the Xsens' Euler pitch is positive bow down: converted).
    #[serde(default)]
    pub pitch: f64,
    /// Vertical acceleration with gravity removed (the Xsens' "free acceleration", z), m/s2,
    /// positive up: the hull's heave on the waves. `None` when the IMU does not report it
    /// (the helm's sea state is then unknown, never calm).
    #[serde(default)]
    pub heave_acceleration: Option<f64>,
}

/// One sample of the wind vane.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct VaneReading {
    /// When the sample was measured, s since start.
    pub time: f64,
    /// Apparent wind angle from the bow, `(-180, 180]`, positive over starboard.
    pub apparent_wind_angle: f64,
    /// Apparent wind speed, m/s, when the boat has an anemometer (the real boat does not).
    pub apparent_wind_speed: Option<f64>,
}

/// One sample of the battery monitor.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct BatteryReading {
    /// When the sample was measured, s since start.
    pub time: f64,
    /// Battery voltage, V.
    pub voltage: f64,
    /// Current drawn, A.
    pub current: f64,
}

/// Who drives the servos: the RC multiplexer's state.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Controller {
    /// The autopilot's commands reach the servos.
    Autopilot,
    /// A human on the transmitter steers; the autopilot's commands are ignored.
    Human,
}

/// An obstacle seen by the camera.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ObstacleSighting {
    /// When the camera frame was taken, s since start.
    pub time: f64,
    /// Bearing relative to the bow, `(-180, 180]`, positive to starboard.
    pub bearing: f64,
    /// Range to the obstacle's nearest edge, m.
    pub range: f64,
}

/// Everything the autopilot can know about the boat at one moment.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Readings {
    /// Now, s since start (monotonic).
    pub time: f64,
    /// Latest GPS fix; `None` until the first one.
    pub gps: Option<GpsFix>,
    /// Latest IMU sample; `None` until the first one.
    pub imu: Option<ImuReading>,
    /// Latest wind vane sample; `None` until the first one.
    pub vane: Option<VaneReading>,
    /// Latest battery sample; `None` until the first one.
    pub battery: Option<BatteryReading>,
    /// Who is in control right now.
    pub control: Controller,
    /// The RC multiplexer's selector channel as last read, us (the transmitter's one channel
    /// that reaches the boat); `None` without a valid pulse for the selector's timeout, or on
    /// a boat that reads none (the simulator models the selector's state, not its pulses).
    #[serde(default)]
    pub rc_selector_us: Option<u16>,
    /// Obstacles in the latest camera frame (empty before the first frame).
    pub obstacles: Vec<ObstacleSighting>,
}

/// What the autopilot asks of the servos.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Commands {
    /// Rudder angle, deg, positive turns the bow to starboard. Backends clamp it to +-40.
    pub rudder_deg: f64,
    /// Sheet, 0 = fully in, 1 = fully out. Backends clamp it to `[0, 1]`.
    pub sheet: f64,
}

impl Default for Commands {
    /// Rudder centred, sheet half out.
    fn default() -> Self {
        Self {
            rudder_deg: 0.0,
            sheet: 0.5,
        }
    }
}

/// The largest rudder angle, deg, either way.
pub const RUDDER_LIMIT_DEG: f64 = contract::params::RUDDER_MECHANICAL_LIMIT_DEG;

impl Commands {
    /// The command made safe for the servos: finite, rudder within +-40 deg, sheet in `[0, 1]`.
    ///
    /// A non-finite value becomes the neutral one (rudder 0, sheet 0.5).
    pub fn clamped(self) -> Self {
        let rudder = if self.rudder_deg.is_finite() {
            self.rudder_deg.clamp(-RUDDER_LIMIT_DEG, RUDDER_LIMIT_DEG)
        } else {
            0.0
        };
        let sheet = if self.sheet.is_finite() {
            self.sheet.clamp(0.0, 1.0)
        } else {
            0.5
        };
        Self {
            rudder_deg: rudder,
            sheet,
        }
    }
}

/// A boat the autopilot can drive: a simulator or the real hardware.
pub trait Boat {
    /// The latest readings of every sensor.
    fn readings(&mut self) -> Readings;
    /// Sends a command to the servos (clamped by the backend).
    fn command(&mut self, commands: Commands);
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn commands_are_clamped() {
        let c = Commands {
            rudder_deg: 75.0,
            sheet: -0.3,
        }
        .clamped();
        assert_eq!(c.rudder_deg, 40.0);
        assert_eq!(c.sheet, 0.0);
        let c = Commands {
            rudder_deg: f64::NAN,
            sheet: f64::INFINITY,
        }
        .clamped();
        assert_eq!(c, Commands::default());
        let c = Commands {
            rudder_deg: -12.5,
            sheet: 0.25,
        };
        assert_eq!(c.clamped(), c);
    }

    #[test]
    fn no_fix_has_no_position() {
        assert!(!FixQuality::NoFix.has_position());
        assert!(FixQuality::Fix3d.has_position());
    }
}
