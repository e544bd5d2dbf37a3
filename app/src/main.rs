//! `windward`: the operator console.

use std::process::ExitCode;
use std::time::Duration;

use clap::Parser;

use app::cli::{Cli, CliCommand, asset};
use app::mission::MissionMap;
use app::outgoing::Encoder;
use app::session::Session;
use app::state::{App, Level};

fn signing(key: Option<&std::path::Path>) -> Result<Option<link::signing::Signing>, String> {
    let Some(path) = key else { return Ok(None) };
    let key = link::SigningKey::load(path).map_err(|e| e.to_string())?;
    let unix = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .unwrap_or(Duration::ZERO);
    let store = Box::new(link::signing::MemoryTimestampStore::new());
    link::signing::Signing::new(link::SigningConfig::new(key), store, unix)
        .map(Some)
        .map_err(|e| format!("signing: {e}"))
}

async fn connect(
    address: link::LinkAddress,
    mission: Option<std::path::PathBuf>,
    key: Option<std::path::PathBuf>,
) -> Result<(), String> {
    let map = mission.map(|m| MissionMap::load(&m)).transpose()?;
    let encoder = Encoder::new(signing(key.as_deref())?);
    let io = app::connection::open(&address).await?;
    app::run::run(Session::new(App::new(map), encoder), io).await
}

#[cfg(feature = "sim")]
async fn sim(
    scenario: std::path::PathBuf,
    mission: std::path::PathBuf,
    seed: u64,
    config: std::path::PathBuf,
) -> Result<(), String> {
    let (scenario, mission, config) = (asset(&scenario), asset(&mission), asset(&config));
    let map = MissionMap::load(&mission)?;
    let host = app::sim::start(scenario, mission, config, seed).await?;
    let result = async {
        let address = app::sim::console_address(&host)?;
        let io = app::connection::open(&address).await?;
        let mut app = App::new(Some(map));
        app.log(Level::Info, format!("simulated boat, seed {seed}"));
        app::run::run(Session::new(app, Encoder::new(None)), io).await
    }
    .await;
    host.shutdown().await;
    result
}

#[cfg(not(feature = "sim"))]
async fn sim(
    scenario: std::path::PathBuf,
    mission: std::path::PathBuf,
    seed: u64,
    config: std::path::PathBuf,
) -> Result<(), String> {
    let _ = (
        asset(&scenario),
        asset(&mission),
        seed,
        asset(&config),
        Level::Info,
    );
    Err(
        "this windward was built without the `sim` feature (cargo build -p app --features sim)"
            .into(),
    )
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let rt = match tokio::runtime::Builder::new_current_thread()
        .enable_all()
        .build()
    {
        Ok(rt) => rt,
        Err(e) => {
            eprintln!("windward: tokio runtime: {e}");
            return ExitCode::FAILURE;
        }
    };
    let result = rt.block_on(async {
        match cli.command {
            CliCommand::Connect {
                address,
                mission,
                key,
            } => connect(address, mission, key).await,
            CliCommand::Sim {
                scenario,
                mission,
                seed,
                config,
            } => sim(scenario, mission, seed, config).await,
        }
    });
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("windward: {e}");
            ExitCode::FAILURE
        }
    }
}
