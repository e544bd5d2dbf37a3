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
use crate::helm::procedure::ProcedureId;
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
        Self::with_scenario(scenario, mission, boat)
    }

    /// A scenario already made (a generated day), the mission and boat loaded; every error
    /// names its file.
    pub fn with_scenario(
        scenario: Scenario,
        mission: &Path,
        boat: BoatConfig,
    ) -> Result<Self, String> {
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

/// The simulated world and the autopilot sailing it: the boat, the weather and sea, the
/// sensors, every random stream, and the whole autopilot. `Clone`: the clairvoyant yardstick
/// forks it at each tack order and sails every procedure from the same state.
#[derive(Debug, Clone)]
pub struct World {
    sim: Simulator,
    pilot: Autopilot,
    dt: f64,
}

impl World {
    /// One control step: read the boat, run the autopilot, command, advance the physics.
    /// Returns the readings' time and the autopilot's output.
    pub fn step(&mut self) -> (f64, PilotOutput) {
        let readings = self.sim.readings();
        let out = self.pilot.step(&readings);
        if let Some(c) = out.commands {
            self.sim.command(c);
        }
        self.sim.advance(self.dt);
        (readings.time, out)
    }

    /// This world with the autopilot's selection strategy replaced by `strategy` (built over
    /// the helm's procedures, then `extra` ones it did not carry), everything else as it is.
    pub fn with_strategy(
        &self,
        setup: &Setup,
        strategy: Strategy,
        extra: &[ProcedureId],
    ) -> Result<Self, String> {
        let mut params = setup.boat.pilot_params().with_strategy(strategy);
        for p in extra {
            if !params.helm.procedures.contains(p) {
                params.helm.procedures.push(*p);
            }
        }
        let mut fork = self.clone();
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
}

/// One sail under way, stepped by the caller: the batch loop of [`run`], exposed so that tests
/// can watch every step.
pub struct Sail {
    world: World,
    report: SimReport,
    ledger: TackLedger,
    course: CourseLog,
    names: Vec<&'static str>,
    steps: u64,
    order_steps: Vec<u64>,
    /// The boat's state now (after the last advance).
    last: LedgerSample,
    /// The state the last step's readings came from (where a sail's open order ends).
    stepped: LedgerSample,
}

impl Sail {
    /// A sail of `setup` with these options (the duration is the caller's to respect).
    pub fn new(setup: &Setup, opts: &SimOptions) -> Result<Self, String> {
        let world = World::new(setup, opts)?;
        let names = world.pilot.helm().procedure_names();
        let owned: Vec<String> = names.iter().map(|n| n.to_string()).collect();
        let report = SimReport::new(setup, opts, &owned);
        let last = sample(&world.sim);
        Ok(Self {
            world,
            report,
            ledger: TackLedger::new(),
            course: CourseLog::default(),
            names,
            steps: 0,
            order_steps: Vec::new(),
            last,
            stepped: last,
        })
    }

    /// One control step: read the boat, run the autopilot, command, advance the physics.
    pub fn step(&mut self) -> PilotOutput {
        let (time, out) = self.world.step();
        // `last` is the state the readings came from: commands move nothing before `advance`.
        self.ledger.step(self.last, &out.helm_events);
        if self.ledger.wants_selector() {
            self.ledger
                .observe(self.world.pilot.helm().selector(), &self.names);
        }
        if began_order(&out) {
            self.order_steps.push(self.steps);
        }
        self.stepped = self.last;
        for e in &out.helm_events {
            self.report.record_helm_event(e);
        }
        for e in &out.nav.events {
            match e {
                NavEvent::MarkReached { name } => self.report.record_mark(time, name),
                NavEvent::MissionRestarted => self.course.lap(time),
                _ => {}
            }
        }
        self.report.faults.extend(out.faults.iter().cloned());
        self.steps += 1;
        let next = sample(&self.world.sim);
        self.report.distance_sailed_m += (next.x - self.last.x).hypot(next.y - self.last.y);
        self.course
            .advance(&self.last, &next, out.nav.laylines.is_some());
        self.last = next;
        out
    }

    /// The steps (counted from 0) at which a tack order began: the step whose output carries
    /// its first `attempt_started`. Replaying the sail to one of them and forking the world
    /// before it is the clairvoyant yardstick's branch point.
    pub fn order_steps(&self) -> &[u64] {
        &self.order_steps
    }

    /// The simulated boat's ground truth.
    pub fn truth(&self) -> TruthState {
        self.world.truth()
    }

    /// The autopilot.
    pub fn pilot(&self) -> &Autopilot {
        self.world.pilot()
    }

    /// Ends the sail and returns its report.
    pub fn finish(self) -> SimReport {
        let mut report = self.report;
        let duration = self.last.time;
        report.finish(
            self.ledger.finish(self.stepped),
            &self.world.truth(),
            self.world.pilot.helm(),
        );
        report.course = self.course.figures(duration);
        report
    }
}

impl World {
    /// The world of `setup` at time 0, the autopilot helming with `opts`' strategy and seed.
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
        let sim = setup.simulator(opts.seed);
        let params = setup.boat.pilot_params().with_strategy(opts.strategy);
        let pilot = Autopilot::new(&params, &setup.mission, opts.seed)?;
        Ok(Self {
            sim,
            pilot,
            dt: 1.0 / opts.control_hz,
        })
    }
}

/// Whether a step's output began a tack order (its first attempt started).
pub fn began_order(out: &PilotOutput) -> bool {
    out.helm_events
        .iter()
        .any(|e| matches!(e, HelmEvent::AttemptStarted { attempt: 1, .. }))
}

/// Sails the setup once and reports.
pub fn run(setup: &Setup, opts: &SimOptions) -> Result<SimReport, String> {
    run_traced(setup, opts).map(|(report, _)| report)
}

/// Sails the setup once; reports, and says at which steps the tack orders began
/// ([`Sail::order_steps`]).
pub fn run_traced(setup: &Setup, opts: &SimOptions) -> Result<(SimReport, Vec<u64>), String> {
    let mut sail = Sail::new(setup, opts)?;
    let steps = (opts.duration * opts.control_hz).round() as u64;
    let mut progress = Progress::new(opts.progress && steps > 0, steps);
    for k in 0..steps {
        sail.step();
        progress.tick(k + 1);
    }
    progress.finish();
    let steps = sail.order_steps.clone();
    Ok((sail.finish(), steps))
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
