//! The vehicle's modes and who is in control, with the ground-station failsafe and the RC
//! override's expiry: the one owner of the control timeouts.
//!
//! Sans-IO: [`ModeLogic::step`] takes the time and what the boat says, and decides the
//! effective mode and the source of the servo commands. The link only reports what arrived
//! (a ground station's heartbeat, an RC override's fields); the runtime hands each to
//! [`ModeLogic::gcs_heartbeat`] / [`ModeLogic::rc_override`] stamped with the boat's clock, and
//! this module alone decides, on that clock, when an override has expired and when the ground
//! station is lost (ArduPilot's split: its GCS layer records when it last heard the ground
//! station, the vehicle owns FS_GCS_TIMEOUT and RC_TIMEOUT).
//!
//! - A human on the transmitter (the RC multiplexer gives them the servos) always wins: the
//!   autopilot commands nothing and records nothing.
//! - `Manual` (asked by a ground station): the autopilot relays the ground station's RC
//!   override to the servos, each channel on its own: a channel released (pulse 0, or 65534
//!   above channel 8) or expired gives the rudder back to the centre and leaves the sheet where
//!   it was last commanded, while the other channel stays overridden as long as it is renewed.
//! - `Hold`: rudder centred, sheet fully eased: the boat luffs and drifts.
//! - `Auto`: navigation and helm.
//! - Ground station lost (no heartbeat for `gcs_timeout_s`) while it steers in `Manual`: the
//!   configured failsafe action is taken (`Auto` or `Hold`); optionally in every mode.
//! - MANUAL_CONTROL (a joystick) is an RC override by other means: in `Manual` it sets the same
//!   channels with the same expiry ([`ModeLogic::manual_control`]); in any other mode it is
//!   ignored and counted.
//!
//! # Armed and disarmed
//! Armed, the boat sails as its mode says. Disarmed (MAV_CMD_COMPONENT_ARM_DISARM 0, or at
//! start with `armed_at_start = false`), whatever the mode: rudder centred and sheet fully
//! eased (the boat luffs and drifts, as in Hold), the helm commands and learns nothing, the
//! navigation does not advance (no mark reached, no timer counting); the mode can still be
//! changed, and a human on the transmitter still steers (the multiplexer hands them the
//! servos). Arming is refused with the reason when a sensor the mode needs is dead
//! ([`arming_check`]: Auto needs a heading, a GPS position and the wind's angle; Manual and Hold
//! need none), unless forced (param2 21196, as ArduPilot). Disarming is always obeyed.
//!
//! # The boundary rule ([`timed_out`])
//! Something last heard at `t` has timed out at `now` once `now - t >= timeout`: an override
//! set at 0 with a 1 s timeout is in force at 0.999 s and gone at exactly 1 s; a ground station
//! last heard at 0 with a 5 s timeout is lost at exactly 5 s (ArduPilot's rule for both).
//!
//! # Timeouts in a sped-up simulation
//! The timeouts are the ground station's: it sends heartbeats (1 Hz) and overrides (5 Hz for
//! MAVProxy) by its own clock. When the boat's clock runs `scale` times faster than the
//! ground's (`--speed`), [`ModeLogic::set_ground_time_scale`] stretches both timeouts to
//! `scale` boat seconds per ground second, so that 1 Hz heartbeats 10 boat seconds apart at
//! `--speed 10` are no loss. On the boat the scale is 1.

use contract::params;
use serde::{Deserialize, Serialize};

pub use contract::modes::VehicleMode;

/// The one boundary rule of the control timeouts: something last heard at `since` has timed out
/// at `now` once `now - since >= timeout` (in force while strictly younger than the timeout).
pub fn timed_out(since: f64, now: f64, timeout: f64) -> bool {
    now - since >= timeout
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
    /// The mode the action switches to, if any.
    pub fn target(self) -> Option<VehicleMode> {
        match self {
            FailsafeAction::None => None,
            FailsafeAction::Hold => Some(VehicleMode::Hold),
            FailsafeAction::Auto => Some(VehicleMode::Auto),
        }
    }

    /// The parameter encoding: 0 none, else the target's mode number (4 hold, 10 auto).
    pub fn code(self) -> u32 {
        self.target().map_or(0, VehicleMode::custom_mode)
    }

    /// The action for a parameter value.
    pub fn from_code(n: u32) -> Option<Self> {
        [
            FailsafeAction::None,
            FailsafeAction::Hold,
            FailsafeAction::Auto,
        ]
        .into_iter()
        .find(|a| a.code() == n)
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
    /// Armed at start (true: the boat sails its mode at once, as before arming existed; false:
    /// it waits, luffing, for a ground station to arm it).
    pub armed_at_start: bool,
}

/// Auto at start; the rest the declared defaults of `FS_GCS_TIMEOUT`, `FS_GCS_ACTION`,
/// `FS_GCS_ALL` and `RC_TIMEOUT` (`contract::params`).
impl Default for ModeConfig {
    fn default() -> Self {
        Self {
            initial: VehicleMode::Auto,
            gcs_timeout_s: params::FS_GCS_TIMEOUT.default,
            // The declared default is one of the named values (a contract test checks it), so
            // the fallback is never taken.
            gcs_action: FailsafeAction::from_code(params::FS_GCS_ACTION.default as u32)
                .unwrap_or(FailsafeAction::None),
            gcs_failsafe_in_all_modes: params::FS_GCS_ALL.default != 0.0,
            rc_override_timeout_s: params::RC_TIMEOUT.default,
            armed_at_start: true,
        }
    }
}

/// What the sensors can give now, for the arming checks.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct SensorsReady {
    /// A heading (the IMU or the GPS course, not a stale one).
    pub heading: bool,
    /// A GPS position.
    pub position: bool,
    /// The wind's angle (the vane, or the planning wind).
    pub wind_angle: bool,
}

/// Whether the boat may be armed in `mode` with the sensors `ready`: Auto needs a heading, a
/// position and the wind's angle; Manual and Hold need nothing (the ground station or the
/// drift steers). Err names what is missing.
pub fn arming_check(mode: VehicleMode, ready: SensorsReady) -> Result<(), String> {
    if mode != VehicleMode::Auto {
        return Ok(());
    }
    let missing: Vec<&str> = [
        (ready.heading, "heading (IMU and GPS course)"),
        (ready.position, "GPS position"),
        (ready.wind_angle, "wind angle (vane and planning wind)"),
    ]
    .into_iter()
    .filter(|(ok, _)| !ok)
    .map(|(_, what)| what)
    .collect();
    if missing.is_empty() {
        Ok(())
    } else {
        Err(format!("Auto needs: no {}", missing.join(", no ")))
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
    /// The boat was armed or disarmed.
    ArmedChanged {
        /// Time, s.
        time: f64,
        /// Armed now.
        armed: bool,
    },
    /// An RC override channel stopped coming for the timeout while in Manual.
    OverrideExpired {
        /// Time, s.
        time: f64,
        /// The channel's servo.
        servo: Servo,
    },
}

/// A servo a ground station's RC override may drive.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Servo {
    /// The rudder: centred when its override ends.
    Rudder,
    /// The sheet: left where it was last commanded when its override ends.
    Sheet,
}

/// What one RC override asks of one servo's channel.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ChannelDemand<T> {
    /// Leave the channel as it is (the field was "ignore", or refused as implausible).
    Keep,
    /// Give the channel back: its override ends now.
    Release,
    /// Override it with this value (renewed: its timeout starts again).
    Set(T),
}

impl<T> ChannelDemand<T> {
    /// The same demand with the value converted.
    pub fn map<U>(self, f: impl FnOnce(T) -> U) -> ChannelDemand<U> {
        match self {
            ChannelDemand::Keep => ChannelDemand::Keep,
            ChannelDemand::Release => ChannelDemand::Release,
            ChannelDemand::Set(v) => ChannelDemand::Set(f(v)),
        }
    }
}

/// The servo positions of a ground station's RC override in force, in the boat's units.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ManualDemand {
    /// Rudder, degrees (positive turns to starboard), while its channel is overridden.
    pub rudder_deg: Option<f64>,
    /// Sheet, 0..1, while its channel is overridden.
    pub sheet: Option<f64>,
}

/// The inputs of one step of the mode logic.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ModeInputs {
    /// Time, s (the boat's clock).
    pub time: f64,
    /// A human holds the transmitter (the multiplexer gave them the servos).
    pub rc_human: bool,
    /// A mode asked by a ground station at this step.
    pub requested: Option<VehicleMode>,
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
    /// Whether the boat is armed.
    pub armed: bool,
    /// A ground station steers now: it is in control (Manual), the boat is armed, and an
    /// override (RC or MANUAL_CONTROL) of at least one channel is in force.
    pub steering: bool,
    /// Events of this step.
    pub events: Vec<ModeEvent>,
}

/// One overridden channel: its value and when it was last set (boat seconds).
#[derive(Debug, Clone, Copy, PartialEq)]
struct Held {
    value: f64,
    at: f64,
}

/// The mode logic's state.
#[derive(Debug, Clone)]
pub struct ModeLogic {
    config: ModeConfig,
    ground_time_scale: f64,
    mode: VehicleMode,
    in_control: Option<InControl>,
    gcs_lost: bool,
    last_gcs: Option<f64>,
    rudder: Option<Held>,
    sheet: Option<Held>,
    armed: bool,
    manual_ignored: u64,
    pending: Vec<ModeEvent>,
}

impl ModeLogic {
    /// Starts in the configured initial mode.
    pub fn new(config: ModeConfig) -> Self {
        Self {
            config,
            ground_time_scale: 1.0,
            mode: config.initial,
            in_control: None,
            gcs_lost: false,
            last_gcs: None,
            rudder: None,
            sheet: None,
            armed: config.armed_at_start,
            manual_ignored: 0,
            pending: Vec::new(),
        }
    }

    /// Whether the boat is armed.
    pub fn armed(&self) -> bool {
        self.armed
    }

    /// Arms or disarms at `time`: disarming is always obeyed; arming is checked against
    /// `ready` for the mode in force ([`arming_check`]) unless `force`. Err says why not.
    pub fn arm(
        &mut self,
        time: f64,
        arm: bool,
        force: bool,
        ready: SensorsReady,
    ) -> Result<(), String> {
        if arm && !force {
            arming_check(self.mode, ready)?;
        }
        if arm != self.armed {
            self.armed = arm;
            self.pending
                .push(ModeEvent::ArmedChanged { time, armed: arm });
        }
        Ok(())
    }

    /// A MANUAL_CONTROL received at `time`, its axes already as channel demands: in Manual an
    /// RC override like any other (the same channels, the same expiry); otherwise ignored and
    /// counted. Returns whether it was taken.
    pub fn manual_control(
        &mut self,
        time: f64,
        rudder_deg: ChannelDemand<f64>,
        sheet: ChannelDemand<f64>,
    ) -> bool {
        if self.mode != VehicleMode::Manual {
            self.manual_ignored += 1;
            return false;
        }
        self.rc_override(time, rudder_deg, sheet);
        true
    }

    /// MANUAL_CONTROL messages ignored so far (not in Manual).
    pub fn manual_control_ignored(&self) -> u64 {
        self.manual_ignored
    }

    /// The settings.
    pub fn config(&self) -> ModeConfig {
        self.config
    }

    /// Changes the settings (a parameter was set); the mode is kept, and the new timeouts apply
    /// at once to what was last heard.
    pub fn set_config(&mut self, config: ModeConfig) {
        self.config = config;
    }

    /// Boat seconds per ground-station second: 1 on the boat, the speed factor of a sped-up
    /// simulation. Both timeouts are stretched by it; a factor that is not a positive finite
    /// number is taken as 1.
    pub fn set_ground_time_scale(&mut self, scale: f64) {
        self.ground_time_scale = if scale.is_finite() && scale > 0.0 {
            scale
        } else {
            1.0
        };
    }

    /// How long an override lasts without a renewal, boat seconds.
    pub fn rc_override_timeout(&self) -> f64 {
        self.config.rc_override_timeout_s * self.ground_time_scale
    }

    /// How long without a heartbeat before the ground station is lost, boat seconds.
    pub fn gcs_timeout(&self) -> f64 {
        self.config.gcs_timeout_s * self.ground_time_scale
    }

    /// The effective mode.
    pub fn mode(&self) -> VehicleMode {
        self.mode
    }

    /// A ground station's heartbeat heard at `time` (boat seconds).
    pub fn gcs_heartbeat(&mut self, time: f64) {
        self.last_gcs = Some(time);
    }

    /// An RC override received at `time` (boat seconds), each channel's demand already in the
    /// boat's units: `Set` renews that channel alone, `Release` ends it, `Keep` leaves it.
    pub fn rc_override(
        &mut self,
        time: f64,
        rudder_deg: ChannelDemand<f64>,
        sheet: ChannelDemand<f64>,
    ) {
        let apply = |slot: &mut Option<Held>, d: ChannelDemand<f64>| match d {
            ChannelDemand::Keep => {}
            ChannelDemand::Release => *slot = None,
            ChannelDemand::Set(value) => *slot = Some(Held { value, at: time }),
        };
        apply(&mut self.rudder, rudder_deg);
        apply(&mut self.sheet, sheet);
    }

    fn live(&self, slot: Option<Held>, time: f64) -> Option<f64> {
        slot.filter(|h| !timed_out(h.at, time, self.rc_override_timeout()))
            .map(|h| h.value)
    }

    /// The override in force at `time`, channel by channel.
    pub fn manual_demand(&self, time: f64) -> ManualDemand {
        ManualDemand {
            rudder_deg: self.live(self.rudder, time),
            sheet: self.live(self.sheet, time),
        }
    }

    /// Forgets the channels expired at `time`; those that were (in Manual) become events.
    fn expire_overrides(&mut self, time: f64, events: &mut Vec<ModeEvent>) {
        let timeout = self.rc_override_timeout();
        let manual = self.mode == VehicleMode::Manual;
        for (slot, servo) in [
            (&mut self.rudder, Servo::Rudder),
            (&mut self.sheet, Servo::Sheet),
        ] {
            if slot.is_some_and(|h| timed_out(h.at, time, timeout)) {
                *slot = None;
                if manual {
                    events.push(ModeEvent::OverrideExpired { time, servo });
                }
            }
        }
    }

    /// One step.
    pub fn step(&mut self, i: &ModeInputs) -> ModeDecision {
        let mut events = std::mem::take(&mut self.pending);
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
        let lost = self
            .last_gcs
            .is_some_and(|t| timed_out(t, i.time, self.gcs_timeout()));
        if lost && !self.gcs_lost {
            events.push(ModeEvent::GcsLost { time: i.time });
            let applies = self.mode == VehicleMode::Manual || self.config.gcs_failsafe_in_all_modes;
            if let (true, Some(m)) = (applies, self.config.gcs_action.target())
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
        self.expire_overrides(i.time, &mut events);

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
        let d = self.manual_demand(i.time);
        let steering = in_control == InControl::GroundStation
            && self.armed
            && (d.rudder_deg.is_some() || d.sheet.is_some());
        ModeDecision {
            mode: self.mode,
            in_control,
            gcs_lost: lost,
            armed: self.armed,
            steering,
            events,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use ChannelDemand::{Keep, Release, Set};

    /// Just under a whole second, exactly representable.
    const EPS: f64 = 1.0 / 1024.0;

    fn inputs(time: f64) -> ModeInputs {
        ModeInputs {
            time,
            rc_human: false,
            requested: None,
        }
    }

    fn manual() -> ModeLogic {
        ModeLogic::new(ModeConfig {
            initial: VehicleMode::Manual,
            ..ModeConfig::default()
        })
    }

    fn lost_at(m: &mut ModeLogic, time: f64) -> bool {
        m.step(&inputs(time)).gcs_lost
    }

    #[test]
    fn mode_numbers_are_ardupilots() {
        assert_eq!(VehicleMode::Manual.custom_mode(), 0);
        assert_eq!(VehicleMode::Hold.custom_mode(), 4);
        assert_eq!(VehicleMode::Auto.custom_mode(), 10);
        assert_eq!(VehicleMode::from_custom_mode(4), Some(VehicleMode::Hold));
        assert_eq!(VehicleMode::from_custom_mode(11), None);
        for a in [
            FailsafeAction::None,
            FailsafeAction::Hold,
            FailsafeAction::Auto,
        ] {
            assert_eq!(FailsafeAction::from_code(a.code()), Some(a));
        }
        assert_eq!(FailsafeAction::Hold.code(), 4);
        assert_eq!(FailsafeAction::from_code(7), None);
    }

    #[test]
    fn the_boundary_rule() {
        assert!(!timed_out(0.0, 1.0 - EPS, 1.0));
        assert!(timed_out(0.0, 1.0, 1.0));
        assert!(timed_out(0.0, 1.0 + EPS, 1.0));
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
        m.gcs_heartbeat(0.0);
        m.step(&inputs(0.0));
        m.gcs_heartbeat(1.0);
        let d = m.step(&ModeInputs {
            requested: Some(VehicleMode::Manual),
            ..inputs(1.0)
        });
        assert_eq!(d.in_control, InControl::GroundStation);
        // Heartbeats stop at t = 1; at exactly 6 s the ground station is lost.
        assert!(!lost_at(&mut m, 6.0 - EPS));
        assert_eq!(m.mode(), VehicleMode::Manual);
        let d = m.step(&inputs(6.0));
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
        assert!(m.step(&inputs(7.0)).events.is_empty());
        // A heartbeat brings it back.
        m.gcs_heartbeat(8.0);
        let d = m.step(&inputs(8.0));
        assert!(!d.gcs_lost);
        assert!(matches!(d.events[..], [ModeEvent::GcsRegained { .. }]));
    }

    #[test]
    fn no_heartbeat_ever_is_no_loss() {
        let mut m = manual();
        assert!(!lost_at(&mut m, 1000.0));
    }

    #[test]
    fn failsafe_hold_and_only_in_manual_by_default() {
        let cfg = ModeConfig {
            gcs_action: FailsafeAction::Hold,
            ..ModeConfig::default()
        };
        let mut m = ModeLogic::new(cfg);
        m.gcs_heartbeat(1.0);
        assert_eq!(m.step(&inputs(10.0)).mode, VehicleMode::Auto);
        let mut m = ModeLogic::new(ModeConfig {
            initial: VehicleMode::Manual,
            ..cfg
        });
        m.gcs_heartbeat(1.0);
        assert_eq!(m.step(&inputs(10.0)).mode, VehicleMode::Hold);
    }

    #[test]
    fn a_changed_gcs_timeout_applies_to_the_last_heartbeat() {
        let mut m = manual();
        m.gcs_heartbeat(0.0);
        m.set_config(ModeConfig {
            gcs_timeout_s: 2.0,
            initial: VehicleMode::Manual,
            ..ModeConfig::default()
        });
        assert!(!lost_at(&mut m, 2.0 - EPS));
        assert!(lost_at(&mut m, 2.0));
    }

    #[test]
    fn each_channel_expires_on_its_own_at_the_exact_timeout() {
        let mut m = manual();
        m.rc_override(0.0, Set(10.0), Set(0.3));
        m.rc_override(0.5, Keep, Set(0.4));
        let d = m.manual_demand(1.0 - EPS);
        assert_eq!((d.rudder_deg, d.sheet), (Some(10.0), Some(0.4)));
        assert!(m.step(&inputs(1.0 - EPS)).events.is_empty());
        // The rudder (set at 0) is gone at exactly 1 s; the sheet (renewed at 0.5) is not.
        let d = m.manual_demand(1.0);
        assert_eq!((d.rudder_deg, d.sheet), (None, Some(0.4)));
        let d = m.step(&inputs(1.0));
        assert_eq!(
            d.events,
            vec![ModeEvent::OverrideExpired {
                time: 1.0,
                servo: Servo::Rudder
            }]
        );
        assert_eq!(m.manual_demand(1.5 - EPS).sheet, Some(0.4));
        let d = m.step(&inputs(1.5));
        assert_eq!(
            d.events,
            vec![ModeEvent::OverrideExpired {
                time: 1.5,
                servo: Servo::Sheet
            }]
        );
        assert_eq!(m.manual_demand(1.5), ManualDemand::default());
        assert!(m.step(&inputs(5.0)).events.is_empty(), "reported once");
    }

    #[test]
    fn a_released_rudder_ends_at_once_while_the_sheet_goes_on() {
        let mut m = manual();
        m.rc_override(0.0, Set(30.0), Set(0.2));
        let mut t = 0.0;
        for _ in 0..20 {
            t += 0.25;
            m.rc_override(t, Release, Set(0.2));
            m.step(&inputs(t));
            let d = m.manual_demand(t);
            assert_eq!((d.rudder_deg, d.sheet), (None, Some(0.2)), "at {t}");
        }
    }

    #[test]
    fn an_expired_channel_does_not_come_back_with_a_longer_timeout() {
        let mut m = manual();
        m.rc_override(0.0, Set(10.0), Keep);
        m.step(&inputs(1.0));
        m.set_config(ModeConfig {
            rc_override_timeout_s: 5.0,
            initial: VehicleMode::Manual,
            ..ModeConfig::default()
        });
        assert_eq!(m.manual_demand(2.0).rudder_deg, None);
        // But one still in force is held the longer time.
        m.rc_override(2.0, Set(10.0), Keep);
        assert_eq!(m.manual_demand(7.0 - EPS).rudder_deg, Some(10.0));
        assert_eq!(m.manual_demand(7.0).rudder_deg, None);
    }

    #[test]
    fn a_sped_up_clock_stretches_both_timeouts() {
        let mut m = manual();
        m.set_ground_time_scale(10.0);
        // 1 Hz heartbeats are 10 boat seconds apart: no loss.
        for k in 0..10 {
            let t = f64::from(k) * 10.0;
            m.gcs_heartbeat(t);
            assert!(!lost_at(&mut m, t + 9.9), "at {t}");
        }
        // Silent for 5 ground seconds, 50 boat seconds: lost, exactly then.
        assert!(!lost_at(&mut m, 90.0 + 50.0 - EPS));
        assert!(lost_at(&mut m, 140.0));
        // 5 Hz overrides, 2 boat seconds apart, hold.
        m.rc_override(0.0, Set(5.0), Keep);
        assert_eq!(m.manual_demand(10.0 - EPS).rudder_deg, Some(5.0));
        assert_eq!(m.manual_demand(10.0).rudder_deg, None);
        // Nonsense scales are 1.
        for bad in [0.0, -2.0, f64::NAN, f64::INFINITY] {
            m.set_ground_time_scale(bad);
            assert_eq!(m.gcs_timeout(), 5.0, "{bad}");
        }
    }

    #[test]
    fn arming_in_auto_needs_its_sensors_disarming_is_always_obeyed() {
        let mut m = ModeLogic::new(ModeConfig {
            armed_at_start: false,
            ..ModeConfig::default()
        });
        assert!(
            !m.step(&inputs(0.0)).armed,
            "disarmed at start as configured"
        );
        let blind = SensorsReady {
            heading: true,
            position: false,
            wind_angle: true,
        };
        let e = m.arm(1.0, true, false, blind).expect_err("no GPS");
        assert_eq!(e, "Auto needs: no GPS position");
        assert!(!m.armed());
        m.arm(1.0, true, true, blind).expect("forced");
        let d = m.step(&inputs(1.0));
        assert!(d.armed);
        assert!(d.events.contains(&ModeEvent::ArmedChanged {
            time: 1.0,
            armed: true
        }));
        m.arm(2.0, false, false, SensorsReady::default())
            .expect("disarm");
        assert!(!m.step(&inputs(2.0)).armed);
        // In Manual nothing is needed.
        let mut m = manual();
        m.arm(0.0, false, false, SensorsReady::default())
            .expect("disarm");
        assert!(m.arm(0.0, true, false, SensorsReady::default()).is_ok());
    }

    #[test]
    fn manual_control_steers_in_manual_with_the_overrides_expiry_and_is_ignored_in_auto() {
        let mut auto = ModeLogic::new(ModeConfig::default());
        assert!(!auto.manual_control(0.0, Set(10.0), Keep));
        assert_eq!(auto.manual_control_ignored(), 1);
        assert_eq!(auto.manual_demand(0.0), ManualDemand::default());
        let mut m = manual();
        assert!(m.manual_control(0.0, Set(10.0), Set(0.3)));
        assert_eq!(m.manual_demand(1.0 - EPS).rudder_deg, Some(10.0));
        assert!(m.step(&inputs(0.5)).steering);
        assert_eq!(m.manual_demand(1.0), ManualDemand::default(), "RC_TIMEOUT");
        assert!(!m.step(&inputs(1.0)).steering);
        assert_eq!(m.manual_control_ignored(), 0);
    }
}
