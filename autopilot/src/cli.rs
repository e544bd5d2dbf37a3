//! The command line: `autopilot sim`, `autopilot eval` and `autopilot params`.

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
        #[arg(long)]
        scenario: PathBuf,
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
    /// Monte Carlo comparison of selection strategies over scenarios and seeds.
    Eval {
        /// Folder of scenario files.
        #[arg(long, default_value = "assets/scenarios")]
        scenarios: PathBuf,
        /// Seeds per scenario and strategy, within [1, 10000].
        #[arg(long, default_value = "100", value_parser = limits::seeds)]
        seeds: u64,
        /// Mission sailed in every run.
        #[arg(long, default_value = "assets/missions/paper-trial.toml")]
        mission: PathBuf,
        /// Boat configuration (TOML).
        #[arg(long, default_value = "assets/boat.toml")]
        config: PathBuf,
        /// Simulated seconds per run, within [1, 604800] (default: each scenario's `duration`).
        #[arg(long, value_parser = limits::duration_s)]
        duration: Option<f64>,
        /// Worker threads, within [1, 256] (default: every core).
        #[arg(long, value_parser = limits::threads)]
        threads: Option<usize>,
        /// Print the results as one JSON document (schema in README.md).
        #[arg(long)]
        json: bool,
    },
}

/// Runs a parsed command line.
pub fn run(cli: Cli) -> Result<(), String> {
    match cli.command {
        Command::Sim {
            scenario,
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
            let setup = sim::Setup::load(&scenario, &mission, boat)?;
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
        Command::Eval {
            scenarios,
            seeds,
            mission,
            config,
            duration,
            threads,
            json,
        } => {
            let boat = BoatConfig::load(&config).map_err(|e| e.to_string())?;
            let opts = EvalOptions {
                seeds,
                duration,
                threads: threads.unwrap_or_else(|| {
                    std::thread::available_parallelism()
                        .map_or(1, |n| n.get())
                        .min(limits::THREADS.1 as usize)
                }),
                progress: !json,
            };
            let results = eval::run(&scenarios, &mission, &boat, &opts)?;
            if json {
                let text = serde_json::to_string_pretty(&results).map_err(|e| e.to_string())?;
                println!("{text}");
            } else {
                print!("{}", results.table());
            }
            Ok(())
        }
    }
}
