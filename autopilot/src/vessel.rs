//! The whole boat as the ground station sees it: the autopilot core, the modes, the parameters
//! and the commands from a ground station, in one sans-IO state machine.
//!
//! The runtimes feed [`Vessel::command`] with what the link decoded and call [`Vessel::step`] at
//! the control rate; nothing here waits, reads a clock or touches a socket.

use crate::config::BoatConfig;
use crate::helm::Helm;
use crate::helm::Strategy;
use crate::modes::VehicleMode;
use crate::modes::{
    ChannelDemand, InControl, ModeConfig, ModeDecision, ModeInputs, ModeLogic, SensorsReady,
};
use crate::navigation::mission::Mission;
use crate::params::{Affects, Change, ParamError, Params, RcMapping};
use crate::persist::{LoadedStatistics, Notice, NoticeLevel, SelectorStatistics, StatisticsFile};
use crate::pilot::{Autopilot, PilotOutput};
use drivers::boat::{Commands, Controller, Readings};

/// The sheet in Hold: fully eased, the boat luffs.
pub const HOLD_SHEET: f64 = 1.0;

/// A ground station's command, already decoded by the link.
#[derive(Debug, Clone, PartialEq)]
pub enum GroundCommand {
    /// Change mode.
    SetMode(VehicleMode),
    /// Change tack now.
    TackNow,
    /// Start the mission again at its first task.
    RestartMission,
    /// Move to this task of the mission (0-based).
    JumpToTask(usize),
    /// Forget the selector's statistics.
    ResetSelector,
    /// An RC override, already sorted by the link into what it asks of the rudder's and the
    /// sheet's channels (pulses in microseconds); each channel is renewed, released or left on
    /// its own, and expires on its own ([`crate::modes`]).
    RcOverride {
        /// Rudder pulse: 1000 full port, 1500 centre, 2000 full starboard.
        rudder: ChannelDemand<u16>,
        /// Sheet pulse: 1000 fully in, 2000 fully out.
        sheet: ChannelDemand<u16>,
    },
    /// A MANUAL_CONTROL, as the pulses an RC override would carry (`link::rc::mapping`):
    /// obeyed in Manual like an RC override, with its expiry; ignored and counted otherwise.
    ManualControl {
        /// Rudder pulse.
        rudder: ChannelDemand<u16>,
        /// Sheet pulse.
        sheet: ChannelDemand<u16>,
    },
    /// Arm (true) or disarm; `force` skips the arming checks.
    Arm {
        /// Arm or disarm.
        arm: bool,
        /// Skip the checks.
        force: bool,
    },
    /// Set home here (None: refused without a GPS position) or at (latitude, longitude).
    SetHome(Option<(f64, f64)>),
    /// A ground station's heartbeat (the mode logic times the ground station's loss).
    GcsHeartbeat,
    /// Set a parameter.
    SetParam {
        /// Its name.
        name: String,
        /// Its value.
        value: f64,
    },
}

/// The result of a command.
#[derive(Debug, Clone, PartialEq)]
pub enum CommandOutcome {
    /// Done.
    Accepted,
    /// Refused, with the reason.
    Refused(String),
}

/// One step of the vessel.
#[derive(Debug, Clone)]
pub struct VesselStep {
    /// The servo commands; `None` while a human holds the transmitter.
    pub commands: Option<Commands>,
    /// The autopilot core's output (run in every mode, so that the navigation and the sensor
    /// health go on; its helm is off except in Auto).
    pub pilot: PilotOutput,
    /// The mode decision.
    pub modes: ModeDecision,
    /// The selector recorded an attempt (or was reset) at this step: its statistics changed
    /// and should be persisted.
    pub statistics_changed: bool,
}

/// The vessel.
#[derive(Debug)]
pub struct Vessel {
    pilot: Autopilot,
    modes: ModeLogic,
    params: Params,
    mission: Mission,
    strategy: Strategy,
    now: f64,
    requested: Option<VehicleMode>,
    last_sheet: f64,
    reset_pending: bool,
    /// The statistics file as loaded: other strategies' statistics and refused entries,
    /// written back with what this strategy learns.
    statistics_file: StatisticsFile,
    statistics_writable: bool,
    notices: Vec<Notice>,
    /// What the sensors gave at the last step, for the arming checks.
    ready: SensorsReady,
    /// The last usable GPS position (latitude, longitude).
    last_fix: Option<(f64, f64)>,
    /// Home: the first usable fix, or where a ground station set it.
    home: Option<(f64, f64)>,
    /// The RC multiplexer's selector has been heard (a pulse read) since start.
    rc_heard: bool,
}

impl Vessel {
    /// A vessel sailing `mission` with the boat `config` (mission overrides applied).
    pub fn new(
        config: BoatConfig,
        modes: ModeConfig,
        mission: Mission,
        strategy: Strategy,
        seed: u64,
    ) -> Result<Self, String> {
        let pilot = Autopilot::new(
            &config.pilot_params().with_strategy(strategy),
            &mission,
            seed,
        )?;
        Ok(Self {
            pilot,
            modes: ModeLogic::new(modes),
            params: Params {
                boat: config,
                modes,
            },
            mission,
            strategy,
            now: 0.0,
            requested: None,
            last_sheet: 0.5,
            reset_pending: false,
            statistics_file: StatisticsFile::default(),
            statistics_writable: true,
            notices: Vec::new(),
            ready: SensorsReady::default(),
            last_fix: None,
            home: None,
            rc_heard: false,
        })
    }

    /// The name of the selection strategy (as statistics files record it).
    pub fn strategy_name(&self) -> String {
        self.strategy.name()
    }

    /// The selection strategy.
    pub fn strategy(&self) -> Strategy {
        self.strategy
    }

    /// The statistics file to persist: what was loaded (every other strategy, the entries
    /// refused at load, procedures no longer in the list) with what this strategy has learned.
    pub fn statistics(&self) -> StatisticsFile {
        let mut f = self.statistics_file.clone();
        f.merge(&self.learned());
        f
    }

    /// What this strategy has learned, alone.
    pub fn learned(&self) -> SelectorStatistics {
        SelectorStatistics::of(self.pilot.helm(), &self.strategy_name())
    }

    /// Takes a loaded statistics file: restores this strategy's statistics by procedure name
    /// and keeps the rest to write back. Entries the strategy refuses are kept aside in the
    /// file; the load's notes and one per refused entry become standing notices. Returns the
    /// notes of the refused entries.
    pub fn restore_statistics(&mut self, loaded: LoadedStatistics) -> Vec<String> {
        let LoadedStatistics {
            mut document,
            writable,
            notes,
        } = loaded;
        let name = self.strategy_name();
        let refused = document.restore(self.pilot.helm_mut(), &name);
        self.notices.extend(notes);
        self.notices.extend(refused.iter().map(|text| Notice {
            level: NoticeLevel::Warning,
            text: text.clone(),
        }));
        self.statistics_file = document;
        self.statistics_writable = writable;
        refused
    }

    /// Whether the statistics file may be written (false when it exists but could be neither
    /// read nor set aside).
    pub fn statistics_writable(&self) -> bool {
        self.statistics_writable
    }

    /// Adds a standing notice for the ground station (a file the boat keeps went wrong).
    pub fn add_notice(&mut self, notice: Notice) {
        self.notices.push(notice);
    }

    /// The standing notices: told to every ground station that connects.
    pub fn notices(&self) -> &[Notice] {
        &self.notices
    }

    /// The parameters.
    pub fn params(&self) -> &Params {
        &self.params
    }

    /// The helm, for telemetry of the selector.
    pub fn helm(&self) -> &Helm {
        self.pilot.helm()
    }

    /// The autopilot core.
    pub fn pilot(&self) -> &Autopilot {
        &self.pilot
    }

    /// The mission.
    pub fn mission(&self) -> &Mission {
        &self.mission
    }

    /// The effective mode.
    pub fn mode(&self) -> VehicleMode {
        self.modes.mode()
    }

    /// Whether the boat is armed.
    pub fn armed(&self) -> bool {
        self.modes.armed()
    }

    /// Home (latitude, longitude), once known: the first usable GPS fix, or where a ground
    /// station set it (MAV_CMD_DO_SET_HOME).
    pub fn home(&self) -> Option<(f64, f64)> {
        self.home
    }

    /// Whether the RC multiplexer's selector has been heard since start (the boat reads one).
    pub fn rc_selector_heard(&self) -> bool {
        self.rc_heard
    }

    /// MANUAL_CONTROL messages ignored (not in Manual).
    pub fn manual_control_ignored(&self) -> u64 {
        self.modes.manual_control_ignored()
    }

    /// Boat seconds per ground-station second (the simulation's speed factor; 1 on the boat):
    /// the ground station's timeouts are stretched by it ([`ModeLogic::set_ground_time_scale`]).
    pub fn set_ground_time_scale(&mut self, scale: f64) {
        self.modes.set_ground_time_scale(scale);
    }

    /// Applies a ground station's command, at the time of the last step (commands come
    /// between steps; an RC override or a heartbeat is timed from then on the boat's clock).
    pub fn command(&mut self, cmd: GroundCommand) -> CommandOutcome {
        let now = self.now;
        match cmd {
            GroundCommand::SetMode(m) => {
                self.requested = Some(m);
                CommandOutcome::Accepted
            }
            GroundCommand::TackNow => {
                if self.modes.mode() != VehicleMode::Auto {
                    return CommandOutcome::Refused("tack now needs Auto".into());
                }
                match self.pilot.navigator_mut().tack_now(now) {
                    Some(_) => CommandOutcome::Accepted,
                    None => CommandOutcome::Refused(
                        "a change of tack is under way, or the tack is not known yet".into(),
                    ),
                }
            }
            GroundCommand::RestartMission => {
                self.pilot.navigator_mut().restart();
                CommandOutcome::Accepted
            }
            GroundCommand::JumpToTask(i) => match self.pilot.navigator_mut().jump_to(i) {
                Ok(()) => CommandOutcome::Accepted,
                Err(e) => CommandOutcome::Refused(e.to_string()),
            },
            GroundCommand::ResetSelector => {
                self.pilot.helm_mut().selector_mut().reset_statistics();
                // Forgotten in the file too, procedures no longer in the list included; other
                // strategies and the entries kept as unreadable stay.
                let name = self.strategy_name();
                self.statistics_file.strategies.remove(&name);
                self.reset_pending = true;
                CommandOutcome::Accepted
            }
            GroundCommand::RcOverride { rudder, sheet } => {
                let (rudder, sheet) = self.demands(rudder, sheet);
                self.modes.rc_override(now, rudder, sheet);
                CommandOutcome::Accepted
            }
            GroundCommand::ManualControl { rudder, sheet } => {
                let (rudder, sheet) = self.demands(rudder, sheet);
                self.modes.manual_control(now, rudder, sheet);
                CommandOutcome::Accepted
            }
            GroundCommand::Arm { arm, force } => {
                match self.modes.arm(now, arm, force, self.ready) {
                    Ok(()) => CommandOutcome::Accepted,
                    Err(why) => CommandOutcome::Refused(format!("arming refused: {why}")),
                }
            }
            GroundCommand::SetHome(at) => match at.or(self.last_fix) {
                Some(home) => {
                    self.home = Some(home);
                    CommandOutcome::Accepted
                }
                None => CommandOutcome::Refused("home here: no GPS position".into()),
            },
            GroundCommand::GcsHeartbeat => {
                self.modes.gcs_heartbeat(now);
                CommandOutcome::Accepted
            }
            GroundCommand::SetParam { name, value } => match self.set_param(&name, value) {
                Ok(_) => CommandOutcome::Accepted,
                Err(e) => CommandOutcome::Refused(e.to_string()),
            },
        }
    }

    /// The rudder's and the sheet's pulse demands in the boat's units (degrees, 0..1).
    fn demands(
        &self,
        rudder: ChannelDemand<u16>,
        sheet: ChannelDemand<u16>,
    ) -> (ChannelDemand<f64>, ChannelDemand<f64>) {
        let limit = self.params.boat.helm.rudder_limit_deg;
        (
            rudder.map(|us| RcMapping::rudder_from_us(us, limit)),
            sheet.map(RcMapping::sheet_from_us),
        )
    }

    /// Sets a parameter and applies it: checked by its declaration and every rule that ties
    /// it to the others before anything is applied; on refusal nothing changes. Returns the
    /// values in force of the parameter and of every other one it changed.
    ///
    /// A helm parameter changed during a change of tack abandons the attempt under way
    /// (`attempt_abandoned`, reason `reconfigured`): the boat finishes the tack under the new
    /// values, and nothing of that order is recorded by the selector.
    pub fn set_param(&mut self, name: &str, value: f64) -> Result<Change, ParamError> {
        let before = self.params.clone();
        let change = self.params.set(name, value)?;
        match change.affects {
            Affects::Modes => self.modes.set_config(self.params.modes),
            Affects::Helm => {
                if let Err(why) = self.rebuild_pilot() {
                    self.params = before;
                    return Err(ParamError::Refused {
                        name: name.to_string(),
                        why,
                    });
                }
            }
        }
        Ok(change)
    }

    /// Gives the autopilot core the changed parameters: a new helm whose selector takes the
    /// new settings and keeps what it learned of the procedures that remain in the list; the
    /// navigation goes on with the task under way.
    fn rebuild_pilot(&mut self) -> Result<(), String> {
        let learned = self.learned();
        let params = self.params.boat.pilot_params().with_strategy(self.strategy);
        self.pilot.reconfigure(&params, &self.mission)?;
        // The same strategy's own states: none is refused.
        let _ = learned.restore(self.pilot.helm_mut());
        Ok(())
    }

    /// Sails `mission` from the next step on (a mission uploaded by a ground station, or the
    /// one persisted from such an upload): its `[tack]` overrides are applied over the
    /// parameters in force, the selector keeps what it learned of the procedures that remain,
    /// the navigation starts at the mission's first task. Refused without a change when the
    /// mission and the parameters do not build together.
    pub fn set_mission(&mut self, mission: Mission) -> Result<(), String> {
        let boat = self.params.boat.with_mission_overrides(&mission)?;
        let learned = self.learned();
        let params = boat.pilot_params().with_strategy(self.strategy);
        self.pilot.replace_mission(&params, &mission)?;
        // The same strategy's own states: none is refused.
        let _ = learned.restore(self.pilot.helm_mut());
        self.params.boat = boat;
        self.mission = mission;
        Ok(())
    }

    /// One control step with the boat's readings.
    pub fn step(&mut self, readings: &Readings) -> VesselStep {
        self.now = readings.time;
        self.rc_heard |= readings.rc_selector_us.is_some();
        let decision = self.modes.step(&ModeInputs {
            time: readings.time,
            rc_human: readings.control == Controller::Human,
            requested: self.requested.take(),
        });
        let autopilot_steers = decision.armed
            && crate::helm::Mode::of(decision.mode, decision.in_control == InControl::Autopilot)
                == crate::helm::Mode::Auto;
        // Not the helm's turn (Manual, Hold, the transmitter, disarmed): it commands and
        // records nothing; disarmed, the navigation does not advance either.
        let pilot = self
            .pilot
            .step_with(readings, autopilot_steers, decision.armed);
        self.ready = SensorsReady {
            heading: matches!(
                pilot.heading,
                Some((_, h)) if h != crate::pilot::health::HeadingSource::Stale
            ),
            position: pilot.position.is_some(),
            wind_angle: pilot.apparent_wind_angle.is_some(),
        };
        if pilot.position.is_some()
            && let Some(f) = &readings.gps
        {
            self.last_fix = Some((f.lat, f.lon));
            self.home = self.home.or(self.last_fix);
        }
        let commands = match (decision.in_control, decision.mode) {
            (InControl::RcTransmitter, _) => None,
            // Disarmed: the rudder centred and the sheet eased, whatever the mode.
            _ if !decision.armed => Some(Commands {
                rudder_deg: 0.0,
                sheet: HOLD_SHEET,
            }),
            (InControl::GroundStation, _) => {
                // Each channel on its own: a rudder not overridden is centred, a sheet not
                // overridden stays where it was last commanded.
                let d = self.modes.manual_demand(readings.time);
                Some(Commands {
                    rudder_deg: d.rudder_deg.unwrap_or(0.0),
                    sheet: d.sheet.unwrap_or(self.last_sheet),
                })
            }
            (InControl::Autopilot, VehicleMode::Hold) => Some(Commands {
                rudder_deg: 0.0,
                sheet: HOLD_SHEET,
            }),
            (InControl::Autopilot, _) => pilot.commands,
        };
        if let Some(c) = commands {
            self.last_sheet = c.sheet;
        }
        let recorded = pilot.helm_events.iter().any(|e| {
            matches!(
                e,
                crate::helm::HelmEvent::AttemptSucceeded { .. }
                    | crate::helm::HelmEvent::AttemptFailed { .. }
            )
        });
        let statistics_changed = recorded || std::mem::take(&mut self.reset_pending);
        VesselStep {
            commands,
            pilot,
            modes: decision,
            statistics_changed,
        }
    }
}
