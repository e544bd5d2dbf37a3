//! Who steers: the autopilot or a human.
//!
//! Not a mode number of its own: the helm's mode follows the vehicle's
//! ([`contract::modes::VehicleMode`], the one declaration of the modes and their numbers) by
//! [`Mode::of`].

use contract::modes::VehicleMode;
use serde::{Deserialize, Serialize};

/// The helming mode.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Mode {
    /// The autopilot steers and trims.
    Auto,
    /// A human steers: the helm commands nothing and records nothing.
    Manual,
}

impl Mode {
    /// The helm's mode for the vehicle's: it steers only in Auto with the autopilot in control
    /// (Manual, Hold and a human on the transmitter leave it off).
    pub fn of(vehicle: VehicleMode, autopilot_in_control: bool) -> Self {
        match (vehicle, autopilot_in_control) {
            (VehicleMode::Auto, true) => Mode::Auto,
            _ => Mode::Manual,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_helm_steers_in_auto_with_the_autopilot_in_control_only() {
        for v in VehicleMode::ALL {
            for ap in [false, true] {
                let expected = if v == VehicleMode::Auto && ap {
                    Mode::Auto
                } else {
                    Mode::Manual
                };
                assert_eq!(Mode::of(v, ap), expected, "{v:?} {ap}");
            }
        }
    }
}
