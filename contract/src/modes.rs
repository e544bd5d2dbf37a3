//! The vehicle modes and their numbers, declared once.
//!
//! Windward numbers its modes as ArduPilot Rover does in HEARTBEAT.custom_mode and in
//! MAV_CMD_DO_SET_MODE's param2 (and SET_MODE.custom_mode), so that MAVProxy, QGroundControl and
//! Mission Planner show and set them: 0 Manual, 4 Hold, 5 Loiter, 10 Auto, 11 RTL, 15 Guided.
//! [`RoverMode`] is any number a ground station may send or a boat may report; [`VehicleMode`]
//! is the three Windward sails. Every other crate (the boat's mode logic, the link's heartbeat
//! and command decoding, the console's display and commands) takes the numbers and names from
//! here.

use serde::{Deserialize, Serialize};

/// ArduPilot Rover's numbers, with the operator's names: the one table every mapping reads.
const ROVER_MODES: [(RoverMode, u32, &str); 6] = [
    (RoverMode::Manual, 0, "MANUAL"),
    (RoverMode::Hold, 4, "HOLD"),
    (RoverMode::Loiter, 5, "LOITER"),
    (RoverMode::Auto, 10, "AUTO"),
    (RoverMode::Rtl, 11, "RTL"),
    (RoverMode::Guided, 15, "GUIDED"),
];

/// The MAV_MODE_FLAG bits of HEARTBEAT.base_mode that a Rover mode sets (common.xml's values;
/// the link's tests check them against the generated dialect).
pub mod flag {
    /// MAV_MODE_FLAG_CUSTOM_MODE_ENABLED: custom_mode carries the mode.
    pub const CUSTOM_MODE_ENABLED: u8 = 1;
    /// MAV_MODE_FLAG_AUTO_ENABLED.
    pub const AUTO_ENABLED: u8 = 4;
    /// MAV_MODE_FLAG_GUIDED_ENABLED.
    pub const GUIDED_ENABLED: u8 = 8;
    /// MAV_MODE_FLAG_STABILIZE_ENABLED.
    pub const STABILIZE_ENABLED: u8 = 16;
    /// MAV_MODE_FLAG_MANUAL_INPUT_ENABLED.
    pub const MANUAL_INPUT_ENABLED: u8 = 64;
    /// MAV_MODE_FLAG_SAFETY_ARMED.
    pub const SAFETY_ARMED: u8 = 128;
}

/// A mode as ArduPilot Rover numbers it in HEARTBEAT.custom_mode: Windward's three, Rover's
/// other named modes, or any other number.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum RoverMode {
    /// 0: a human (RC or a ground station's override) steers.
    #[default]
    Manual,
    /// 4: stop and hold (for a sailboat: luff and drift).
    Hold,
    /// 5: loiter around a point.
    Loiter,
    /// 10: the mission.
    Auto,
    /// 11: return to launch.
    Rtl,
    /// 15: guided by a ground station.
    Guided,
    /// Another custom mode number.
    Other(u32),
}

impl RoverMode {
    /// The custom_mode number.
    pub fn custom_mode(self) -> u32 {
        match self {
            Self::Other(n) => n,
            named => ROVER_MODES
                .iter()
                .find(|(m, _, _)| *m == named)
                .map_or(u32::MAX, |&(_, n, _)| n),
        }
    }

    /// The mode of a custom_mode number (`Other` for a number Rover does not name).
    pub fn from_custom_mode(n: u32) -> Self {
        ROVER_MODES
            .iter()
            .find(|&&(_, number, _)| number == n)
            .map_or(Self::Other(n), |&(m, _, _)| m)
    }

    /// Upper-case name as shown to the operator (`MODE 7` for an unnamed number).
    pub fn name(self) -> String {
        ROVER_MODES.iter().find(|(m, _, _)| *m == self).map_or_else(
            || format!("MODE {}", self.custom_mode()),
            |(_, _, s)| (*s).to_string(),
        )
    }

    /// HEARTBEAT.base_mode flags for this mode, as ArduPilot Rover sets them ([`flag`]).
    pub fn base_mode(self, armed: bool) -> u8 {
        let mode = match self {
            Self::Manual => flag::MANUAL_INPUT_ENABLED,
            Self::Hold => flag::STABILIZE_ENABLED,
            Self::Loiter | Self::Auto | Self::Rtl | Self::Guided => {
                flag::AUTO_ENABLED | flag::GUIDED_ENABLED | flag::STABILIZE_ENABLED
            }
            Self::Other(_) => 0,
        };
        let armed = if armed { flag::SAFETY_ARMED } else { 0 };
        flag::CUSTOM_MODE_ENABLED | mode | armed
    }

    /// The Windward mode it is, if Windward has it.
    pub fn vehicle(self) -> Option<VehicleMode> {
        VehicleMode::ALL.into_iter().find(|v| v.rover() == self)
    }
}

/// The modes Windward sails.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum VehicleMode {
    /// Steered by a ground station's RC override (or nothing).
    Manual,
    /// Rudder centred, sheet eased.
    Hold,
    /// The mission.
    Auto,
}

impl VehicleMode {
    /// Every Windward mode.
    pub const ALL: [VehicleMode; 3] = [VehicleMode::Manual, VehicleMode::Hold, VehicleMode::Auto];

    /// The Rover mode it is.
    pub fn rover(self) -> RoverMode {
        match self {
            VehicleMode::Manual => RoverMode::Manual,
            VehicleMode::Hold => RoverMode::Hold,
            VehicleMode::Auto => RoverMode::Auto,
        }
    }

    /// ArduPilot Rover's number for the mode: 0 Manual, 4 Hold, 10 Auto.
    pub fn custom_mode(self) -> u32 {
        self.rover().custom_mode()
    }

    /// The mode for ArduPilot Rover's number, if Windward has it.
    pub fn from_custom_mode(n: u32) -> Option<Self> {
        RoverMode::from_custom_mode(n).vehicle()
    }

    /// Upper-case name as shown to the operator.
    pub fn name(self) -> &'static str {
        match self {
            VehicleMode::Manual => "MANUAL",
            VehicleMode::Hold => "HOLD",
            VehicleMode::Auto => "AUTO",
        }
    }

    /// What a refusal of another number lists: `0 Manual, 4 Hold, 10 Auto`.
    pub fn numbers_text() -> String {
        Self::ALL
            .iter()
            .map(|m| {
                let name = m.name();
                let (first, rest) = name.split_at(1);
                format!("{} {first}{}", m.custom_mode(), rest.to_lowercase())
            })
            .collect::<Vec<_>>()
            .join(", ")
    }
}

impl From<VehicleMode> for RoverMode {
    fn from(m: VehicleMode) -> Self {
        m.rover()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_numbers_are_ardupilot_rovers() {
        let n = |m: RoverMode| m.custom_mode();
        assert_eq!(
            [
                n(RoverMode::Manual),
                n(RoverMode::Hold),
                n(RoverMode::Loiter),
                n(RoverMode::Auto),
                n(RoverMode::Rtl),
                n(RoverMode::Guided)
            ],
            [0, 4, 5, 10, 11, 15]
        );
        assert_eq!(VehicleMode::numbers_text(), "0 Manual, 4 Hold, 10 Auto");
    }

    #[test]
    fn every_number_round_trips() {
        for n in (0..=64).chain([u32::MAX - 1, u32::MAX]) {
            let m = RoverMode::from_custom_mode(n);
            assert_eq!(m.custom_mode(), n, "{m:?}");
            if let Some(v) = m.vehicle() {
                assert_eq!(v.custom_mode(), n);
                assert_eq!(VehicleMode::from_custom_mode(n), Some(v));
                assert_eq!(RoverMode::from(v), m);
                assert_eq!(v.name(), m.name());
            } else {
                assert_eq!(VehicleMode::from_custom_mode(n), None, "{n}");
            }
        }
        for v in VehicleMode::ALL {
            assert_eq!(VehicleMode::from_custom_mode(v.custom_mode()), Some(v));
        }
        // A named number is never an Other.
        for (m, n, _) in ROVER_MODES {
            assert_eq!(RoverMode::from_custom_mode(n), m);
            assert_ne!(RoverMode::Other(n), m);
        }
        assert_eq!(RoverMode::Other(7).name(), "MODE 7");
        assert_eq!(RoverMode::Rtl.name(), "RTL");
    }
}
