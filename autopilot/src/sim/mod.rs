//! The batch simulator: the autopilot core sailing a mission on the simulated boat, faster than
//! real time (`--realtime` is the runtime's, not this), and the report of the sail.

pub mod ledger;
pub mod report;

use crate::helm::selector::AgingSelector;
pub use ledger::{LedgerSample, OrderOutcome, TackLedger, TackOrderRecord};
pub use report::{ProcedureSummary, SimReport};

use crate::config::BoatConfig;
use crate::helm::selector::{
    AdaptiveSelector, FixedSelector, PAPER, PaperSelector, SelectionStrategy, aging_from_config,
};
use crate::navigation::events::NavEvent;
use crate::navigation::geo::LatLon;
use crate::navigation::mission::Mission;
use crate::pilot::{Autopilot, PilotOutput, apply_mission_overrides};
use drivers::boat::Boat;
use drivers::sim::{Scenario, SimObstacle, SimStart, Simulator, TruthState};
use std::io::{IsTerminal, Write};
use std::path::Path;

/// Which selection strategy the helm uses.
#[derive(Debug, Clone, PartialEq)]
pub enum StrategyChoice {
    /// The paper's Algorithm 1.
    Paper,
    /// Windward's adaptive selector (discounted Thompson sampling on censored times).
    Adaptive,
    /// The paper's selector with aging, an adaptive timeout and distance made good.
    Aging,
    /// Always the procedure at this position of the helm's procedures
    /// ([`BoatConfig::helm_procedures`]).
    Fixed(usize),
}

impl StrategyChoice {
    /// Parses `paper`, `adaptive`, `config` (the one `tack.strategy` names) or `fixed:NAME`,
    /// NAME one of the helm's procedures.
    pub fn parse(text: &str, config: &BoatConfig) -> Result<Self, String> {
        match text {
            PAPER => return Ok(Self::Paper),
            AdaptiveSelector::NAME => return Ok(Self::Adaptive),
            AgingSelector::NAME => return Ok(Self::Aging),
            "config" => return Ok(Self::from_config(config)),
            _ => {}
        }
        let procedures = config.helm_procedures();
        if let Some(name) = text.strip_prefix("fixed:") {
            return procedures
                .iter()
                .position(|p| p == name)
                .map(Self::Fixed)
                .ok_or_else(|| {
                    format!(
                        "--strategy: {name:?} is not one of the helm's procedures ({})",
                        procedures.join(", ")
                    )
                });
        }
        Err(format!(
            "--strategy: expected `paper`, `aging`, `adaptive`, `config` or `fixed:NAME` (NAME one of \
             {}), got {text:?}",
            procedures.join(", ")
        ))
    }

    /// The strategy the boat configuration names (`tack.strategy`).
    pub fn from_config(config: &BoatConfig) -> Self {
        match config.tack.strategy.as_str() {
            PAPER => Self::Paper,
            AgingSelector::NAME => Self::Aging,
            _ => Self::Adaptive,
        }
    }

    /// The name in reports: `paper`, `adaptive` or `fixed:NAME`.
    pub fn name(&self, config: &BoatConfig) -> String {
        match self {
            Self::Paper => PAPER.to_string(),
            Self::Adaptive => AdaptiveSelector::NAME.to_string(),
            Self::Aging => AgingSelector::NAME.to_string(),
            Self::Fixed(i) => format!(
                "fixed:{}",
                config
                    .helm_procedures()
                    .get(*i)
                    .map(String::as_str)
                    .unwrap_or("?")
            ),
        }
    }

    /// A fresh selector of this strategy.
    pub fn build(&self, config: &BoatConfig) -> Box<dyn SelectionStrategy> {
        let t = &config.tack;
        match self {
            Self::Paper => Box::new(PaperSelector::new(
                t.procedures.len(),
                t.timeout_s,
                t.exploration,
            )),
            Self::Aging => Box::new(aging_from_config(config)),
            Self::Adaptive => Box::new(AdaptiveSelector::new(
                config.helm_procedures().len(),
                config.recovery_index(),
                t.timeout_s,
                t.adaptive,
                t.in_irons,
            )),
            Self::Fixed(i) => Box::new(FixedSelector::new(
                *i,
                config.helm_procedures().len(),
                t.timeout_s,
            )),
        }
    }
}

/// How to run a sail.
#[derive(Debug, Clone, PartialEq)]
pub struct SimOptions {
    /// Seed of the boat's and the autopilot's random processes.
    pub seed: u64,
    /// Simulated seconds.
    pub duration: f64,
    /// Control steps per second.
    pub control_hz: f64,
    /// The selection strategy.
    pub strategy: StrategyChoice,
    /// Show a progress bar on standard error when it is a terminal.
    pub progress: bool,
}

impl Default for SimOptions {
    fn default() -> Self {
        Self {
            seed: 1,
            duration: 600.0,
            control_hz: 10.0,
            strategy: StrategyChoice::Paper,
            progress: false,
        }
    }
}

/// A scenario, a mission and a boat, loaded and checked.
#[derive(Debug, Clone)]
pub struct Setup {
    /// The weather and sea.
    pub scenario: Scenario,
    /// The mission.
    pub mission: Mission,
    /// The boat configuration, with the mission's overrides applied.
    pub boat: BoatConfig,
}

impl Setup {
    /// Loads the files; every error names its file.
    pub fn load(scenario: &Path, mission: &Path, boat: BoatConfig) -> Result<Self, String> {
        let scenario = Scenario::load(scenario).map_err(|e| e.to_string())?;
        let mission = Mission::load(mission).map_err(|e| e.to_string())?;
        let boat = apply_mission_overrides(&boat, &mission)?;
        Ok(Self {
            scenario,
            mission,
            boat,
        })
    }

    /// Where the boat starts, in the simulator's terms.
    pub fn start(&self) -> SimStart {
        let frame = self.mission.frame();
        let origin = frame.origin();
        let (x, y, heading) = match self.mission.start() {
            Some(s) => {
                let p = frame.to_local(LatLon::new(s.lat, s.lon));
                (p.x, p.y, s.heading)
            }
            None => (0.0, 0.0, 45.0),
        };
        SimStart {
            origin_lat: origin.lat,
            origin_lon: origin.lon,
            x,
            y,
            heading,
            ..SimStart::default()
        }
    }

    /// The simulated boat of this setup, for `seed`: the scenario's weather, the mission's
    /// start and obstacles.
    pub fn simulator(&self, seed: u64) -> Simulator {
        Simulator::new(&self.scenario, self.start(), self.obstacles(), seed)
    }

    /// The mission's obstacles, placed on the simulated water.
    pub fn obstacles(&self) -> Vec<SimObstacle> {
        let frame = self.mission.frame();
        self.mission
            .obstacles()
            .iter()
            .map(|o| {
                let p = frame.to_local(LatLon::new(o.lat, o.lon));
                SimObstacle {
                    x: p.x,
                    y: p.y,
                    radius: o.radius,
                }
            })
            .collect()
    }
}

/// One sail under way, stepped by the caller: the batch loop of [`run`], exposed so that tests
/// can watch every step.
pub struct Sail {
    sim: Simulator,
    pilot: Autopilot,
    report: SimReport,
    ledger: TackLedger,
    /// The boat's state now (after the last advance).
    last: LedgerSample,
    /// The state the last step's readings came from (where a sail's open order ends).
    stepped: LedgerSample,
    dt: f64,
}

impl Sail {
    /// A sail of `setup` with these options (the duration is the caller's to respect).
    pub fn new(setup: &Setup, opts: &SimOptions) -> Result<Self, String> {
        if !(opts.control_hz.is_finite() && opts.control_hz > 0.0 && opts.control_hz <= 100.0) {
            return Err(format!(
                "--control-hz: must be within (0, 100], got {}",
                opts.control_hz
            ));
        }
        if !(opts.duration.is_finite() && opts.duration >= 0.0) {
            return Err(format!(
                "--duration: must be a number of seconds >= 0, got {}",
                opts.duration
            ));
        }
        let boat = &setup.boat;
        let sim = setup.simulator(opts.seed);
        let pilot = Autopilot::new(boat, &setup.mission, opts.strategy.build(boat), opts.seed)?;
        // The helm's procedures: InIronsRecovery too when it carries it.
        let report = SimReport::new(setup, opts, &boat.helm_procedures());
        let last = sample(&sim);
        Ok(Self {
            sim,
            pilot,
            report,
            ledger: TackLedger::new(),
            last,
            stepped: last,
            dt: 1.0 / opts.control_hz,
        })
    }

    /// One control step: read the boat, run the autopilot, command, advance the physics.
    pub fn step(&mut self) -> PilotOutput {
        let readings = self.sim.readings();
        let out = self.pilot.step(&readings);
        if let Some(c) = out.commands {
            self.sim.command(c);
        }
        // `last` is the state these readings came from: commands move nothing before `advance`.
        self.ledger.step(self.last, &out.helm_events);
        self.stepped = self.last;
        for e in &out.helm_events {
            self.report.record_helm_event(e);
        }
        for e in &out.nav.events {
            if let NavEvent::MarkReached { name } = e {
                self.report.record_mark(readings.time, name);
            }
        }
        self.report.faults.extend(out.faults.iter().cloned());
        self.sim.advance(self.dt);
        let next = sample(&self.sim);
        self.report.distance_sailed_m += (next.x - self.last.x).hypot(next.y - self.last.y);
        self.last = next;
        out
    }

    /// The simulated boat's ground truth.
    pub fn truth(&self) -> TruthState {
        self.sim.truth()
    }

    /// The autopilot.
    pub fn pilot(&self) -> &Autopilot {
        &self.pilot
    }

    /// Ends the sail and returns its report.
    pub fn finish(self) -> SimReport {
        let mut report = self.report;
        report.finish(
            self.ledger.finish(self.stepped),
            &self.sim.truth(),
            self.pilot.helm(),
        );
        report
    }
}

/// Sails the setup once and reports.
pub fn run(setup: &Setup, opts: &SimOptions) -> Result<SimReport, String> {
    let mut sail = Sail::new(setup, opts)?;
    let steps = (opts.duration * opts.control_hz).round() as u64;
    let mut progress = Progress::new(opts.progress && steps > 0, steps);
    for k in 0..steps {
        sail.step();
        progress.tick(k + 1);
    }
    progress.finish();
    Ok(sail.finish())
}

fn sample(sim: &Simulator) -> LedgerSample {
    let t = sim.truth();
    LedgerSample {
        time: t.time,
        x: t.x,
        y: t.y,
        wind_direction: t.true_wind.direction,
        wind_speed: t.true_wind.speed,
    }
}

/// A progress bar on standard error, only when it is a terminal.
struct Progress {
    on: bool,
    total: u64,
    shown: u64,
}

impl Progress {
    fn new(wanted: bool, total: u64) -> Self {
        Self {
            on: wanted && total >= 20_000 && std::io::stderr().is_terminal(),
            total,
            shown: 0,
        }
    }

    fn tick(&mut self, done: u64) {
        if !self.on {
            return;
        }
        let pct = done * 100 / self.total;
        if pct > self.shown {
            self.shown = pct;
            let bar = "#".repeat((pct / 2) as usize);
            let mut e = std::io::stderr();
            let _ = write!(e, "\r[{bar:<50}] {pct:3}%");
            let _ = e.flush();
        }
    }

    fn finish(&self) {
        if self.on {
            eprintln!();
        }
    }
}
