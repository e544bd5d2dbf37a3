//! The command line: `autopilot sim`, `autopilot eval`, `autopilot params` and
//! `autopilot mission convert`.

use crate::config::BoatConfig;
use crate::eval::{self, EvalOptions};
use crate::limits;
use crate::sim::{self, SimOptions};
use clap::{Parser, Subcommand};
use std::path::PathBuf;

/// Windward's autopilot.
#[derive(Debug, Parser)]
#[command(name = "autopilot", version, about)]
pub struct Cli {
    /// What to do.
    #[command(subcommand)]
    pub command: Command,
}

/// The subcommands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Sail a mission on the simulated boat and print a summary.
    Sim {
        /// Weather and sea scenario (TOML), e.g. assets/scenarios/light-chop.toml.
        #[arg(long, required_unless_present = "day", conflicts_with = "day")]
        scenario: Option<PathBuf>,
        /// Instead of --scenario: a generated day by its name `FAMILY-DAYSEED-K`, as eval's
        /// `--family` days are named, e.g. `light-air-101-0` (not with --realtime).
        #[arg(long, value_name = "NAME")]
        day: Option<String>,
        /// Mission (TOML), e.g. assets/missions/paper-trial.toml.
        #[arg(long)]
        mission: PathBuf,
        /// Boat configuration (TOML).
        #[arg(long, default_value = "assets/boat.toml")]
        config: PathBuf,
        /// Seed of every random process (weather, sensors, exploration).
        #[arg(long, default_value_t = 1)]
        seed: u64,
        /// Simulated seconds to sail, within [1, 604800] (default: the scenario's `duration`).
        #[arg(long, value_parser = limits::duration_s)]
        duration: Option<f64>,
        /// Control steps per second, within [1, 100].
        #[arg(long, default_value = "10", value_parser = limits::control_hz)]
        control_hz: f64,
        /// Run at wall-clock speed and serve the link, instead of as fast as possible.
        #[arg(long)]
        realtime: bool,
        /// With --realtime: a link address to serve, repeatable (`udpin:HOST:PORT`,
        /// `udpout:HOST:PORT`, `serial:DEVICE:BAUD`); default `udpin:127.0.0.1:14550`.
        #[arg(long = "link", value_name = "ADDRESS")]
        links: Vec<String>,
        /// With --realtime: the signing key file; commands must then be signed.
        #[arg(long, value_name = "FILE")]
        signing_key: Option<PathBuf>,
        /// With --realtime: log every frame sent and received to this .tlog.
        #[arg(long, value_name = "FILE")]
        tlog: Option<PathBuf>,
        /// With --realtime: the selector's statistics file (loaded at start, saved atomically
        /// after every recorded attempt).
        #[arg(long, value_name = "FILE")]
        statistics: Option<PathBuf>,
        /// With --realtime: where a mission uploaded by a ground station persists (written
        /// atomically); one found there at start is sailed instead of --mission.
        #[arg(long, value_name = "FILE")]
        mission_store: Option<PathBuf>,
        /// With --realtime: simulated seconds per wall second, within [0.01, 1000].
        #[arg(long, default_value = "1", value_parser = limits::speed)]
        speed: f64,
        /// Print the summary as one JSON document (schema in README.md).
        #[arg(long)]
        json: bool,
        /// Selection strategy: `config` (the one the boat configuration names), `paper`,
        /// `adaptive`, or `fixed:NAME` to always try one procedure.
        #[arg(long, default_value = "config")]
        strategy: String,
    },
    /// Sail the real boat: the headless runtime on the Raspberry Pi's hardware, or with
    /// --simulate on the simulated boat, its GPS and IMU emulated on pseudo-terminals at the
    /// configuration's serial ports and read through the real serial drivers.
    Run {
        /// The run configuration (TOML), e.g. assets/black-python.toml (assets/hil.toml with
        /// --simulate).
        #[arg(long)]
        config: PathBuf,
        /// Sail the simulated boat in this scenario (TOML) instead of the hardware.
        #[arg(long, value_name = "SCENARIO")]
        simulate: Option<PathBuf>,
        /// With --simulate: the seed of the simulator and the selector.
        #[arg(long, default_value_t = 1, requires = "simulate")]
        seed: u64,
        /// With --simulate: simulated seconds per wall second, within [0.01, 1000].
        #[arg(long, default_value = "1", requires = "simulate", value_parser = limits::speed)]
        speed: f64,
        /// With --simulate: simulated seconds to run, within [1, 604800] (default: until
        /// interrupted).
        #[arg(long, requires = "simulate", value_parser = limits::duration_s)]
        duration: Option<f64>,
    },
    /// Calibrate a sensor and write the result to the run configuration.
    Calibrate {
        /// What to calibrate: `wind-vane`.
        what: String,
        /// The run configuration (TOML) to update.
        #[arg(long)]
        config: PathBuf,
        /// Seconds to sample while the vane is turned through full circles, within [5, 600].
        #[arg(long, default_value = "30", value_parser = limits::calibration_s)]
        seconds: f64,
    },
    /// The parameters a ground station may set: write their metadata file (JSON, schema
    /// `windward.params/1`, as committed in assets/mavlink/parameters.json), or print the table.
    Params {
        /// Write the metadata (JSON) to this file instead of printing the table.
        #[arg(long)]
        metadata: Option<PathBuf>,
    },
    /// Mission files: `convert IN OUT` between Windward's TOML, QGroundControl's `.plan` and
    /// the `QGC WPL 110` waypoint file of MAVProxy and Mission Planner.
    Mission {
        /// What to do with missions.
        #[command(subcommand)]
        action: MissionCommand,
    },
    /// Monte Carlo comparison of selection strategies over scenarios and seeds.
    #[command(args_conflicts_with_subcommands = true)]
    Eval {
        /// `merge FILES...`: the results of shard files; `summary FILES...`: issue 15's targets.
        #[command(subcommand)]
        action: Option<EvalAction>,
        /// What to evaluate and how.
        #[command(flatten)]
        args: EvalArgs,
    },
    /// Search the default strategy's (aging) parameters on training days and seeds, and
    /// report the best against the configured values on test days and seeds it never saw.
    Tune(TuneArgs),
}

/// The flags of `autopilot tune`.
#[derive(Debug, clap::Args)]
pub struct TuneArgs {
    /// Families of generated days, repeatable (default: light-air, light-chop, strong-gusty,
    /// mixed).
    #[arg(long = "family", value_name = "NAME")]
    pub families: Vec<String>,
    /// Days per family on each side of the split, within [1, 10000].
    #[arg(long, default_value = "2", value_parser = limits::seeds)]
    pub days: u64,
    /// The training days' day seed.
    #[arg(long, default_value_t = 1)]
    pub train_day_seed: u64,
    /// The test days' day seed (must differ from the training one).
    #[arg(long, default_value_t = 2)]
    pub test_day_seed: u64,
    /// Seeds per day on each side, within [1, 10000].
    #[arg(long, default_value = "3", value_parser = limits::seeds)]
    pub seeds: u64,
    /// The first training seed.
    #[arg(long, default_value_t = 1)]
    pub train_first_seed: u64,
    /// The first test seed (the ranges must not overlap).
    #[arg(long, default_value_t = 100_001)]
    pub test_first_seed: u64,
    /// Random candidates besides the configured values, within [1, 10000].
    #[arg(long, default_value = "8", value_parser = limits::seeds)]
    pub candidates: u64,
    /// Seed of the candidates' draws.
    #[arg(long, default_value_t = 1)]
    pub search_seed: u64,
    /// Simulated seconds per run, within [1, 604800] (default: each day's 1800 s).
    #[arg(long, value_parser = limits::duration_s)]
    pub duration: Option<f64>,
    /// Mission sailed in every run.
    #[arg(long, default_value = "assets/missions/paper-trial.toml")]
    pub mission: PathBuf,
    /// Boat configuration (TOML).
    #[arg(long, default_value = "assets/boat.toml")]
    pub config: PathBuf,
    /// Worker threads, within [1, 256] (default: every core).
    #[arg(long, value_parser = limits::threads)]
    pub threads: Option<usize>,
}

fn default_threads() -> usize {
    std::thread::available_parallelism()
        .map_or(1, |n| n.get())
        .min(limits::THREADS.1 as usize)
}

/// `autopilot tune`.
fn tune_command(a: TuneArgs) -> Result<(), String> {
    use eval::tune::{Split, TuneOptions, tune};
    if a.train_day_seed == a.test_day_seed {
        return Err(format!(
            "--test-day-seed: must differ from --train-day-seed ({}): the test days must be \
             unseen",
            a.train_day_seed
        ));
    }
    let (lo, hi) = (
        a.train_first_seed,
        a.train_first_seed.saturating_add(a.seeds),
    );
    if (lo..hi).contains(&a.test_first_seed)
        || (a.test_first_seed..a.test_first_seed.saturating_add(a.seeds)).contains(&lo)
    {
        return Err(format!(
            "--test-first-seed: the test seeds {}.. overlap the training seeds {lo}..{hi}",
            a.test_first_seed
        ));
    }
    let boat = BoatConfig::load(&a.config).map_err(|e| e.to_string())?;
    let families: Vec<String> = if a.families.is_empty() {
        ["light-air", "light-chop", "strong-gusty", "mixed"]
            .map(String::from)
            .to_vec()
    } else {
        a.families.clone()
    };
    let split = |day_seed: u64, first: u64| -> Result<Split, String> {
        let mut setups = Vec::new();
        for name in &families {
            for mut d in drivers::sim::family::family(name)?.days(day_seed, a.days) {
                if let Some(t) = a.duration {
                    d.duration = t;
                }
                setups.push(sim::Setup::with_scenario(d, &a.mission, boat.clone())?);
            }
        }
        Ok(Split {
            setups,
            seeds: (first..first + a.seeds).collect(),
            label: format!(
                "{} x {} days (day seed {day_seed}), seeds {first}..={}",
                families.join(", "),
                a.days,
                first + a.seeds - 1
            ),
        })
    };
    let train = split(a.train_day_seed, a.train_first_seed)?;
    let test = split(a.test_day_seed, a.test_first_seed)?;
    let opts = TuneOptions {
        candidates: a.candidates as usize,
        search_seed: a.search_seed,
        threads: a.threads.unwrap_or_else(default_threads),
    };
    print!("{}", tune(&train, &test, &opts)?.table());
    Ok(())
}

/// `autopilot eval`'s subcommands.
#[derive(Debug, Subcommand)]
pub enum EvalAction {
    /// Merge the files of `eval --shard K/N` (every K of one N) into the results, the same bit
    /// for bit as one run over the whole plan.
    Merge {
        /// The shard files.
        #[arg(required = true)]
        files: Vec<PathBuf>,
        /// Print the results as one JSON document (schema in README.md).
        #[arg(long)]
        json: bool,
    },
    /// Issue 15's targets from eval JSON files (`eval --json` or `eval merge --json`, one or
    /// more documents each): the per-day table and each target MET or MISSED, by how much,
    /// on which days, and whether a miss is significant at 95 %.
    Summary {
        /// The eval JSON files.
        #[arg(required = true)]
        files: Vec<PathBuf>,
    },
}

/// The `autopilot mission` subcommands.
#[derive(Debug, Subcommand)]
pub enum MissionCommand {
    /// Convert a mission file: read IN, check it as the boat checks an upload, write OUT.
    /// Formats by extension (.toml, .plan, .waypoints/.wpl/.txt) or by --from/--to.
    Convert {
        /// The mission to read.
        input: PathBuf,
        /// The file to write.
        output: PathBuf,
        /// IN's format: toml, plan or waypoints (default: by its extension).
        #[arg(long, value_parser = mission_format)]
        from: Option<link::mission::Format>,
        /// OUT's format: toml, plan or waypoints (default: by its extension).
        #[arg(long, value_parser = mission_format)]
        to: Option<link::mission::Format>,
    },
}

fn mission_format(name: &str) -> Result<link::mission::Format, String> {
    link::mission::Format::from_name(name).ok_or_else(|| {
        format!(
            "`{name}` is not a mission format ({})",
            link::mission::Format::NAMES
        )
    })
}

/// Runs `autopilot mission convert` and says what was converted.
fn mission_convert(
    input: &std::path::Path,
    from: Option<link::mission::Format>,
    output: &std::path::Path,
    to: Option<link::mission::Format>,
) -> Result<(), String> {
    let m = link::mission::format::convert(input, from, output, to).map_err(|e| e.to_string())?;
    let zone = m.safety_zone().map_or(String::new(), |z| {
        format!(", a safety zone of {} corners", z.points.len())
    });
    println!(
        "{} -> {}: {} tasks, {} marks{zone}",
        input.display(),
        output.display(),
        m.tasks().len(),
        m.waypoints().len()
    );
    Ok(())
}

/// The flags of `autopilot eval`.
#[derive(Debug, clap::Args)]
pub struct EvalArgs {
    /// Folder of scenario files.
    #[arg(long, default_value = "assets/scenarios")]
    pub scenarios: PathBuf,
    /// Generated days of this family instead of the folder (repeatable): light-air,
    /// light-chop, strong-gusty, swell, shifty, mixed.
    #[arg(long = "family", value_name = "NAME")]
    pub families: Vec<String>,
    /// With --family: days per family, within [1, 10000].
    #[arg(long, default_value = "10", value_parser = limits::seeds)]
    pub days: u64,
    /// With --family: the seed the days are drawn from.
    #[arg(long, default_value_t = 1)]
    pub day_seed: u64,
    /// Seeds per scenario and strategy, within [1, 10000].
    #[arg(long, default_value = "100", value_parser = limits::seeds)]
    pub seeds: u64,
    /// The first seed (seeds FIRST ..= FIRST + SEEDS - 1).
    #[arg(long, default_value_t = 1)]
    pub first_seed: u64,
    /// Mission sailed in every run.
    #[arg(long, default_value = "assets/missions/paper-trial.toml")]
    pub mission: PathBuf,
    /// Boat configuration (TOML).
    #[arg(long, default_value = "assets/boat.toml")]
    pub config: PathBuf,
    /// Simulated seconds per run, within [1, 604800] (default: each scenario's `duration`).
    #[arg(long, value_parser = limits::duration_s)]
    pub duration: Option<f64>,
    /// Worker threads, within [1, 256] (default: every core).
    #[arg(long, value_parser = limits::threads)]
    pub threads: Option<usize>,
    /// Measure the learning strategies against the clairvoyant yardstick (every order's
    /// procedures sailed from its exact state) and print what it cost.
    #[arg(long)]
    pub clairvoyant: bool,
    /// Run only shard K of N (`K/N`) and print its runs as a shard file for `eval merge`.
    #[arg(long, value_parser = crate::eval::Shard::parse)]
    pub shard: Option<crate::eval::Shard>,
    /// Print the results as one JSON document (schema in README.md).
    #[arg(long)]
    pub json: bool,
    /// Instead of the evaluation: time the whole loop on one thread (200 sails of 60 s, as a
    /// real-time factor) and the clairvoyant yardstick beside plain sails (DAYS
    /// whole days of aging per scenario), for the light-chop and medium-flat scenarios of the
    /// folder, or the plan's first two scenarios.
    #[arg(long, value_name = "DAYS", num_args = 0..=1, default_missing_value = "3")]
    pub bench: Option<u64>,
    /// Instead of the evaluation: the share of time inside the station's radius after arrival,
    /// per day, for the configured strategy and the paper's, sailing MISSION (its first
    /// keep_station task; `eval::station`).
    #[arg(long, value_name = "MISSION", num_args = 0..=1,
          default_missing_value = "assets/missions/station-keeping.toml")]
    pub station: Option<PathBuf>,
}

impl EvalArgs {
    /// The scenarios: the families' days, or the folder's files.
    pub fn scenarios(&self) -> Result<Vec<drivers::sim::Scenario>, String> {
        if self.families.is_empty() {
            return eval::plan::load_folder(&self.scenarios);
        }
        let mut days = Vec::new();
        for name in &self.families {
            days.extend(drivers::sim::family::family(name)?.days(self.day_seed, self.days));
        }
        Ok(days)
    }

    /// The options.
    pub fn options(&self) -> EvalOptions {
        EvalOptions {
            seeds: self.seeds,
            first_seed: self.first_seed,
            duration: self.duration,
            threads: self.threads.unwrap_or_else(default_threads),
            progress: !self.json && self.shard.is_none(),
            clairvoyant: self.clairvoyant,
            shard: self.shard,
        }
    }
}

fn print_results(results: &eval::EvalResults, json: bool) -> Result<(), String> {
    if json {
        let text = serde_json::to_string_pretty(results).map_err(|e| e.to_string())?;
        println!("{text}");
    } else {
        print!("{}", results.table());
    }
    Ok(())
}

/// `autopilot eval`.
fn eval_command(action: Option<EvalAction>, args: EvalArgs) -> Result<(), String> {
    match action {
        Some(EvalAction::Merge { files, json }) => {
            return print_results(&eval::shard::merge_files(&files)?, json);
        }
        Some(EvalAction::Summary { files }) => {
            let docs = eval::summary::read_files(&files)?;
            print!("{}", eval::summary::summarize(&docs)?.render());
            return Ok(());
        }
        None => {}
    }
    let boat = BoatConfig::load(&args.config).map_err(|e| e.to_string())?;
    let opts = args.options();
    if let Some(mission) = &args.station {
        if args.bench.is_some() {
            return Err("--station: cannot be combined with --bench".to_string());
        }
        let r = eval::station::command(args.scenarios()?, mission, &boat, &opts)?;
        print!("{}", r.render(args.json)?);
        return Ok(());
    }
    let plan = eval::plan_of(args.scenarios()?, &args.mission, &boat, &opts)?;
    if let Some(days) = args.bench {
        let wanted = ["light-chop", "medium-flat"];
        let mut chosen: Vec<&sim::Setup> = plan
            .setups
            .iter()
            .filter(|s| wanted.contains(&s.scenario.name.as_str()))
            .collect();
        if chosen.is_empty() {
            chosen = plan.setups.iter().take(2).collect();
        }
        let figures = chosen
            .into_iter()
            .map(|s| eval::bench::bench(s, 60.0, 200, days))
            .collect::<Result<Vec<_>, _>>()?;
        print!("{}", eval::bench::table(&figures));
        return Ok(());
    }
    let (runs, cost) = eval::execute(&plan, &opts)?;
    if let Some(shard) = opts.shard {
        let file = eval::ShardFile::new(shard, plan.header.clone(), runs);
        let text = serde_json::to_string(&file).map_err(|e| e.to_string())?;
        println!("{text}");
        return Ok(());
    }
    let runs: Vec<_> = runs.into_iter().map(|(_, r)| r).collect();
    print_results(&eval::results::aggregate(&plan.header, &runs)?, args.json)?;
    if !args.json {
        println!("\n{}", cost.summary());
    }
    Ok(())
}

/// Runs a parsed command line.
pub fn run(cli: Cli) -> Result<(), String> {
    match cli.command {
        Command::Sim {
            scenario,
            day,
            mission,
            config,
            seed,
            duration,
            control_hz,
            realtime,
            links,
            signing_key,
            tlog,
            statistics,
            mission_store,
            speed,
            json,
            strategy,
        } => {
            if realtime {
                let Some(scenario) = scenario else {
                    return Err(
                        "--day: not with --realtime; give the day as --scenario FILE".into(),
                    );
                };
                return crate::runtime::cli::sim_realtime(crate::runtime::cli::RealtimeArgs {
                    scenario,
                    mission,
                    config,
                    seed,
                    duration,
                    control_hz,
                    links,
                    signing_key,
                    tlog,
                    statistics,
                    mission_store,
                    speed,
                    strategy,
                });
            }
            if mission_store.is_some() {
                return Err(
                    "--mission-store: needs --realtime (a batch run hears no ground station)"
                        .into(),
                );
            }
            let boat = BoatConfig::load(&config).map_err(|e| e.to_string())?;
            let strategy = boat.strategy_flag(&strategy)?;
            let setup = match (&scenario, &day) {
                (Some(path), _) => sim::Setup::load(path, &mission, boat)?,
                (None, Some(name)) => sim::Setup::with_scenario(
                    drivers::sim::family::day_named(name)?,
                    &mission,
                    boat,
                )?,
                (None, None) => return Err("sim: give --scenario FILE or --day NAME".into()),
            };
            let opts = SimOptions {
                seed,
                duration: duration.unwrap_or(setup.scenario.duration),
                control_hz,
                strategy,
                progress: !json,
            };
            let report = sim::run(&setup, &opts)?;
            if json {
                let text = serde_json::to_string_pretty(&report).map_err(|e| e.to_string())?;
                println!("{text}");
            } else {
                print!("{}", report.summary());
            }
            Ok(())
        }
        Command::Run {
            config,
            simulate,
            seed,
            speed,
            duration,
        } => crate::runtime::cli::run_boat(
            &config,
            simulate.map(|scenario| crate::runtime::cli::SimulateArgs {
                scenario,
                seed,
                speed,
                duration,
            }),
        ),
        Command::Calibrate {
            what,
            config,
            seconds,
        } => crate::runtime::cli::calibrate(&what, &config, seconds),
        Command::Params { metadata } => match metadata {
            Some(path) => std::fs::write(&path, contract::params::metadata_json())
                .map_err(|e| format!("{}: cannot write: {e}", path.display())),
            None => {
                print!("{}", contract::params::readme_table());
                Ok(())
            }
        },
        Command::Mission {
            action:
                MissionCommand::Convert {
                    input,
                    output,
                    from,
                    to,
                },
        } => mission_convert(&input, from, &output, to),
        Command::Eval { action, args } => eval_command(action, args),
        Command::Tune(args) => tune_command(args),
    }
}
