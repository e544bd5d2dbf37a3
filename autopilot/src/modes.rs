//! The vehicle's modes and who is in control, with the ground-station failsafe.
//!
//! Sans-IO: [`ModeLogic::step`] takes the time and what the boat and the link say, and decides
//! the effective mode and the source of the servo commands.
//!
//! - A human on the transmitter (the RC multiplexer gives them the servos) always wins: the
//!   autopilot commands nothing and records nothing.
//! - `Manual` (asked by a ground station): the autopilot relays the ground station's RC
//!   override to the servos; when the override expires the rudder is centred.
//! - `Hold`: rudder centred, sheet fully eased: the boat luffs and drifts.
//! - `Auto`: navigation and helm.
//! - Ground station lost (no heartbeat for `gcs_timeout_s`) while it steers in `Manual`: the
//!   configured failsafe action is taken (`Auto` or `Hold`); optionally in every mode.

use serde::{Deserialize, Serialize};

/// The modes, numbered as ArduPilot Rover numbers them in HEARTBEAT.custom_mode.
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
    /// ArduPilot Rover's number for the mode: 0 Manual, 4 Hold, 10 Auto.
    pub fn custom_mode(self) -> u32 {
        match self {
            VehicleMode::Manual => 0,
            VehicleMode::Hold => 4,
            VehicleMode::Auto => 10,
        }
    }

    /// The mode for ArduPilot Rover's number, if Windward has it.
    pub fn from_custom_mode(n: u32) -> Option<Self> {
        match n {
            0 => Some(VehicleMode::Manual),
            4 => Some(VehicleMode::Hold),
            10 => Some(VehicleMode::Auto),
            _ => None,
        }
    }

    /// Upper-case name as shown to the operator.
    pub fn name(self) -> &'static str {
        match self {
            VehicleMode::Manual => "MANUAL",
            VehicleMode::Hold => "HOLD",
            VehicleMode::Auto => "AUTO",
        }
    }
}

/// Who commands the servos now.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum InControl {
    /// The autopilot (Auto or Hold).
    Autopilot,
    /// A human on the RC transmitter, through the multiplexer.
    RcTransmitter,
    /// A ground station, through RC override in Manual.
    GroundStation,
}

/// What to do when the ground station is lost.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum FailsafeAction {
    /// Nothing.
    None,
    /// Switch to Hold.
    Hold,
    /// Switch to Auto (resume the mission).
    Auto,
}

impl FailsafeAction {
    /// The parameter encoding: 0 none, 4 hold, 10 auto (the mode numbers).
    pub fn code(self) -> u32 {
        match self {
            FailsafeAction::None => 0,
            FailsafeAction::Hold => 4,
            FailsafeAction::Auto => 10,
        }
    }

    /// The action for a parameter value.
    pub fn from_code(n: u32) -> Option<Self> {
        match n {
            0 => Some(FailsafeAction::None),
            4 => Some(FailsafeAction::Hold),
            10 => Some(FailsafeAction::Auto),
            _ => None,
        }
    }
}

/// Settings of the mode logic.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ModeConfig {
    /// The mode at start.
    pub initial: VehicleMode,
    /// A ground station is lost after this long without its heartbeat, s (5).
    pub gcs_timeout_s: f64,
    /// The failsafe action when it is lost while steering in Manual.
    pub gcs_action: FailsafeAction,
    /// Take the action in every mode, not only in Manual.
    pub gcs_failsafe_in_all_modes: bool,
    /// An RC override expires after this long without a new one, s (1).
    pub rc_override_timeout_s: f64,
}

impl Default for ModeConfig {
    fn default() -> Self {
        Self {
            initial: VehicleMode::Auto,
            gcs_timeout_s: 5.0,
            gcs_action: FailsafeAction::Auto,
            gcs_failsafe_in_all_modes: false,
            rc_override_timeout_s: 1.0,
        }
    }
}

/// What happened to the modes at a step, for telemetry and the log.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "event", rename_all = "snake_case")]
pub enum ModeEvent {
    /// The effective mode changed.
    ModeChanged {
        /// Time, s.
        time: f64,
        /// The new mode.
        mode: VehicleMode,
        /// Why.
        why: String,
    },
    /// Control passed to someone else.
    ControlChanged {
        /// Time, s.
        time: f64,
        /// Who has it now.
        to: InControl,
    },
    /// The ground station stopped sending heartbeats.
    GcsLost {
        /// Time, s.
        time: f64,
    },
    /// A ground station's heartbeat came back.
    GcsRegained {
        /// Time, s.
        time: f64,
    },
    /// The RC override stopped coming while in Manual.
    OverrideExpired {
        /// Time, s.
        time: f64,
    },
}

/// The servo positions asked by a ground station's RC override, already in the boat's units.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ManualDemand {
    /// Rudder, degrees (positive turns to starboard), if the override set it.
    pub rudder_deg: Option<f64>,
    /// Sheet, 0..1, if the override set it.
    pub sheet: Option<f64>,
}

/// The inputs of one step of the mode logic.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ModeInputs {
    /// Time, s.
    pub time: f64,
    /// A human holds the transmitter (the multiplexer gave them the servos).
    pub rc_human: bool,
    /// A mode asked by a ground station at this step.
    pub requested: Option<VehicleMode>,
    /// Time of the last ground-station heartbeat, if any was ever seen.
    pub last_gcs_heartbeat: Option<f64>,
}

/// The decision of one step.
#[derive(Debug, Clone, PartialEq)]
pub struct ModeDecision {
    /// The effective mode.
    pub mode: VehicleMode,
    /// Who commands the servos.
    pub in_control: InControl,
    /// Whether the ground station is considered lost.
    pub gcs_lost: bool,
    /// Events of this step.
    pub events: Vec<ModeEvent>,
}

/// The mode logic's state.
#[derive(Debug, Clone)]
pub struct ModeLogic {
    config: ModeConfig,
    mode: VehicleMode,
    in_control: Option<InControl>,
    gcs_lost: bool,
    override_at: Option<f64>,
    demand: ManualDemand,
    override_expired: bool,
}

impl ModeLogic {
    /// Starts in the configured initial mode.
    pub fn new(config: ModeConfig) -> Self {
        Self {
            config,
            mode: config.initial,
            in_control: None,
            gcs_lost: false,
            override_at: None,
            demand: ManualDemand {
                rudder_deg: None,
                sheet: None,
            },
            override_expired: true,
        }
    }

    /// The settings.
    pub fn config(&self) -> ModeConfig {
        self.config
    }

    /// Changes the settings (a parameter was set); the mode is kept.
    pub fn set_config(&mut self, config: ModeConfig) {
        self.config = config;
    }

    /// The effective mode.
    pub fn mode(&self) -> VehicleMode {
        self.mode
    }

    /// Records an RC override received at `time` (values already converted; `None` leaves a
    /// channel as it was).
    pub fn rc_override(&mut self, time: f64, demand: ManualDemand) {
        self.override_at = Some(time);
        self.override_expired = false;
        if demand.rudder_deg.is_some() {
            self.demand.rudder_deg = demand.rudder_deg;
        }
        if demand.sheet.is_some() {
            self.demand.sheet = demand.sheet;
        }
    }

    /// The override's demand while it is fresh.
    pub fn manual_demand(&self, time: f64) -> Option<ManualDemand> {
        match self.override_at {
            Some(t) if time - t <= self.config.rc_override_timeout_s => Some(self.demand),
            _ => None,
        }
    }

    /// One step.
    pub fn step(&mut self, i: &ModeInputs) -> ModeDecision {
        let mut events = Vec::new();
        if let Some(m) = i.requested
            && m != self.mode
        {
            self.mode = m;
            events.push(ModeEvent::ModeChanged {
                time: i.time,
                mode: m,
                why: "asked by the ground station".into(),
            });
        }
        let lost = match i.last_gcs_heartbeat {
            Some(t) => i.time - t > self.config.gcs_timeout_s,
            None => false,
        };
        if lost && !self.gcs_lost {
            events.push(ModeEvent::GcsLost { time: i.time });
            let applies = self.mode == VehicleMode::Manual || self.config.gcs_failsafe_in_all_modes;
            let target = match self.config.gcs_action {
                FailsafeAction::None => None,
                FailsafeAction::Hold => Some(VehicleMode::Hold),
                FailsafeAction::Auto => Some(VehicleMode::Auto),
            };
            if let (true, Some(m)) = (applies, target)
                && m != self.mode
            {
                self.mode = m;
                events.push(ModeEvent::ModeChanged {
                    time: i.time,
                    mode: m,
                    why: "failsafe: ground station lost".into(),
                });
            }
        } else if !lost && self.gcs_lost {
            events.push(ModeEvent::GcsRegained { time: i.time });
        }
        self.gcs_lost = lost;

        if self.mode == VehicleMode::Manual
            && !self.override_expired
            && self.manual_demand(i.time).is_none()
        {
            self.override_expired = true;
            events.push(ModeEvent::OverrideExpired { time: i.time });
        }

        let in_control = if i.rc_human {
            InControl::RcTransmitter
        } else if self.mode == VehicleMode::Manual {
            InControl::GroundStation
        } else {
            InControl::Autopilot
        };
        if self.in_control != Some(in_control) {
            if self.in_control.is_some() {
                events.push(ModeEvent::ControlChanged {
                    time: i.time,
                    to: in_control,
                });
            }
            self.in_control = Some(in_control);
        }
        ModeDecision {
            mode: self.mode,
            in_control,
            gcs_lost: lost,
            events,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn inputs(time: f64) -> ModeInputs {
        ModeInputs {
            time,
            rc_human: false,
            requested: None,
            last_gcs_heartbeat: Some(time),
        }
    }

    #[test]
    fn mode_numbers_are_ardupilots() {
        assert_eq!(VehicleMode::Manual.custom_mode(), 0);
        assert_eq!(VehicleMode::Hold.custom_mode(), 4);
        assert_eq!(VehicleMode::Auto.custom_mode(), 10);
        assert_eq!(VehicleMode::from_custom_mode(4), Some(VehicleMode::Hold));
        assert_eq!(VehicleMode::from_custom_mode(11), None);
    }

    #[test]
    fn the_transmitter_always_wins() {
        let mut m = ModeLogic::new(ModeConfig::default());
        let d = m.step(&ModeInputs {
            rc_human: true,
            ..inputs(0.0)
        });
        assert_eq!(d.in_control, InControl::RcTransmitter);
        assert_eq!(d.mode, VehicleMode::Auto);
    }

    #[test]
    fn ground_station_takeover_and_failsafe_back_to_auto() {
        let mut m = ModeLogic::new(ModeConfig::default());
        m.step(&inputs(0.0));
        let d = m.step(&ModeInputs {
            requested: Some(VehicleMode::Manual),
            ..inputs(1.0)
        });
        assert_eq!(d.in_control, InControl::GroundStation);
        // Heartbeats stop at t = 1; at 6.1 s the ground station is lost.
        let mut hb = inputs(6.0);
        hb.last_gcs_heartbeat = Some(1.0);
        assert_eq!(m.step(&hb).mode, VehicleMode::Manual);
        hb.time = 6.1;
        let d = m.step(&hb);
        assert!(d.gcs_lost);
        assert_eq!(d.mode, VehicleMode::Auto);
        assert!(d.events.iter().any(|e| matches!(
            e,
            ModeEvent::ModeChanged {
                mode: VehicleMode::Auto,
                ..
            }
        )));
        // Once only.
        hb.time = 7.0;
        assert!(m.step(&hb).events.is_empty());
    }

    #[test]
    fn failsafe_hold_and_only_in_manual_by_default() {
        let cfg = ModeConfig {
            gcs_action: FailsafeAction::Hold,
            ..ModeConfig::default()
        };
        let mut m = ModeLogic::new(cfg);
        let mut hb = inputs(10.0);
        hb.last_gcs_heartbeat = Some(1.0);
        assert_eq!(m.step(&hb).mode, VehicleMode::Auto);
        let mut m = ModeLogic::new(ModeConfig {
            initial: VehicleMode::Manual,
            ..cfg
        });
        assert_eq!(m.step(&hb).mode, VehicleMode::Hold);
    }

    #[test]
    fn rc_override_expires() {
        let mut m = ModeLogic::new(ModeConfig {
            initial: VehicleMode::Manual,
            ..ModeConfig::default()
        });
        m.rc_override(
            0.0,
            ManualDemand {
                rudder_deg: Some(10.0),
                sheet: None,
            },
        );
        m.rc_override(
            0.5,
            ManualDemand {
                rudder_deg: None,
                sheet: Some(0.3),
            },
        );
        let d = m.manual_demand(1.0).expect("fresh");
        assert_eq!((d.rudder_deg, d.sheet), (Some(10.0), Some(0.3)));
        assert!(m.step(&inputs(1.4)).events.is_empty());
        assert_eq!(m.manual_demand(1.6), None);
        let d = m.step(&inputs(1.6));
        assert!(matches!(d.events[..], [ModeEvent::OverrideExpired { .. }]));
    }
}
