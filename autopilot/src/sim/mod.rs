//! The batch simulator: the autopilot core sailing a mission on the simulated boat, faster than
//! real time (`--realtime` is the runtime's, not this), and the report of the sail.

pub mod course;
pub mod ledger;
pub mod records;
pub mod report;

pub use course::{CourseFigures, CourseLog};
pub use ledger::{LedgerSample, OrderOutcome, TackLedger, TackOrderRecord};
pub use records::{AttemptEnd, AttemptRecord, OrderDecision, RankedLine};
pub use report::{ProcedureSummary, SimReport};

use crate::config::BoatConfig;
use crate::helm::{HelmEvent, Strategy};
use crate::navigation::events::NavEvent;
use crate::navigation::geo::LatLon;
use crate::navigation::mission::Mission;
use crate::pilot::{Autopilot, PilotOutput};
use drivers::boat::Boat;
use drivers::sim::{Scenario, SimObstacle, SimStart, Simulator, TruthState};
use std::io::{IsTerminal, Write};
use std::path::Path;

/// How to run a sail.
#[derive(Debug, Clone, PartialEq)]
pub struct SimOptions {
    /// Seed of the boat's and the autopilot's random processes.
    pub seed: u64,
    /// Simulated seconds.
    pub duration: f64,
    /// Control steps per second.
    pub control_hz: f64,
    /// The selection strategy (`--strategy`, read at the edge).
    pub strategy: Strategy,
    /// Show a progress bar on standard error when it is a terminal.
    pub progress: bool,
}

impl Default for SimOptions {
    fn default() -> Self {
        Self {
            seed: 1,
            duration: 600.0,
            control_hz: 10.0,
            strategy: Strategy::Paper,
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
        let boat = boat.with_mission_overrides(&mission)?;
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
/// can watch every step. `Clone`: the clairvoyant yardstick forks a sail, the whole simulated
/// world and the autopilot with it, at each tack order.
#[derive(Debug, Clone)]
pub struct Sail {
    sim: Simulator,
    pilot: Autopilot,
    report: SimReport,
    ledger: TackLedger,
    course: CourseLog,
    names: Vec<&'static str>,
    steps: u64,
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
        let params = boat.pilot_params().with_strategy(opts.strategy);
        let pilot = Autopilot::new(&params, &setup.mission, opts.seed)?;
        // The helm's procedures: InIronsRecovery too when it carries it.
        let names: Vec<String> = params
            .helm
            .helm_procedures()
            .iter()
            .map(|p| p.name().to_string())
            .collect();
        let report = SimReport::new(setup, opts, &names);
        let last = sample(&sim);
        let names = pilot.helm().procedure_names();
        Ok(Self {
            sim,
            pilot,
            report,
            ledger: TackLedger::new(),
            course: CourseLog::default(),
            names,
            steps: 0,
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
        if self.ledger.wants_selector() {
            self.ledger
                .observe(self.pilot.helm().selector(), &self.names);
        }
        self.stepped = self.last;
        for e in &out.helm_events {
            self.report.record_helm_event(e);
        }
        for e in &out.nav.events {
            match e {
                NavEvent::MarkReached { name } => self.report.record_mark(readings.time, name),
                NavEvent::MissionRestarted => self.course.lap(readings.time),
                _ => {}
            }
        }
        self.report.faults.extend(out.faults.iter().cloned());
        self.sim.advance(self.dt);
        self.steps += 1;
        let next = sample(&self.sim);
        self.report.distance_sailed_m += (next.x - self.last.x).hypot(next.y - self.last.y);
        self.course
            .advance(&self.last, &next, out.nav.laylines.is_some());
        self.last = next;
        out
    }

    /// Control steps taken so far.
    pub fn steps(&self) -> u64 {
        self.steps
    }

    /// Whether the last step began a tack order (its first attempt started).
    pub fn began_order(out: &PilotOutput) -> bool {
        out.helm_events
            .iter()
            .any(|e| matches!(e, HelmEvent::AttemptStarted { attempt: 1, .. }))
    }

    /// This sail from here on with another selection strategy, everything else (the boat, the
    /// weather and sea, every random stream, the navigation, the helm's state) as it is: the
    /// clairvoyant yardstick's branch, taken just before the step that begins an order.
    pub fn fork_with(&self, setup: &Setup, strategy: Strategy) -> Result<Self, String> {
        let mut fork = self.clone();
        let params = setup.boat.pilot_params().with_strategy(strategy);
        *fork.pilot.helm_mut() = self
            .pilot
            .helm()
            .with_strategy_of(&params.helm)
            .map_err(|e| e.to_string())?;
        Ok(fork)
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
        let duration = self.last.time;
        report.finish(
            self.ledger.finish(self.stepped),
            &self.sim.truth(),
            self.pilot.helm(),
        );
        report.course = self.course.figures(duration);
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
