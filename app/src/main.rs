//! `windward`: the operator console.

use std::process::ExitCode;

use clap::Parser;

use app::cli::{Cli, CliCommand, IdArgs, TlogArgs, asset};
use app::mission::MissionMap;
use app::session::Session;
use app::state::{App, Level};

fn signing(key: Option<&std::path::Path>) -> Result<Option<link::signing::Signing>, String> {
    let Some(path) = key else { return Ok(None) };
    let key = link::SigningKey::load(path).map_err(|e| e.to_string())?;
    let unix = link::unix_now();
    let store = Box::new(link::signing::MemoryTimestampStore::new());
    link::signing::Signing::new(link::SigningConfig::new(key), store, unix)
        .map(Some)
        .map_err(|e| format!("signing: {e}"))
}

/// The session with its flight log, if any; the path for the message at exit.
fn with_tlog(
    mut session: Session,
    args: TlogArgs,
) -> Result<(Session, Option<std::path::PathBuf>), String> {
    let unix = link::unix_now();
    let Some(path) = app::flightlog::choose(args.tlog, args.no_tlog, unix)? else {
        return Ok((session, None));
    };
    let writer = app::flightlog::open(&path)?;
    session
        .app
        .log(Level::Info, format!("flight log {}", path.display()));
    session = session.with_tlog(writer);
    Ok((session, Some(path)))
}

fn logged(result: Result<(), String>, path: Option<std::path::PathBuf>) -> Result<(), String> {
    if let Some(p) = path {
        eprintln!("windward: flight log {}", p.display());
    }
    result
}

async fn connect(
    address: link::LinkAddress,
    mission: Option<std::path::PathBuf>,
    upload: Option<std::path::PathBuf>,
    key: Option<std::path::PathBuf>,
    tlog: TlogArgs,
    ids: IdArgs,
) -> Result<(), String> {
    let map = mission.map(|m| MissionMap::load(&m)).transpose()?;
    // A file that does not read is refused here, before the link is even opened.
    let upload = upload
        .map(|u| app::upload::read(&u).map_err(|e| format!("--upload: {e}")))
        .transpose()?;
    let signing = signing(key.as_deref())?;
    let io = app::connection::open(&address).await?;
    let mut app = App::new(map);
    app.me = ids.ids();
    if let Some(u) = upload {
        app.log(
            Level::Info,
            format!("to upload after confirmation: {}", u.summary()),
        );
        app.upload = Some(u);
    }
    let (session, path) = with_tlog(Session::new(app, signing), tlog)?;
    logged(app::run::run(session, io).await, path)
}

async fn replay(
    file: std::path::PathBuf,
    mission: Option<std::path::PathBuf>,
) -> Result<(), String> {
    let map = mission.map(|m| MissionMap::load(&m)).transpose()?;
    let replay = app::replay::Replay::open(&file, map)?;
    app::run::run_replay(replay).await
}

fn export(file: &std::path::Path, outputs: app::export::Outputs<'_>) -> Result<(), String> {
    let s = app::export::export(file, &outputs)?;
    let app::export::Outputs { tacks, track, plot } = outputs;
    for w in s.warnings(file) {
        eprintln!("windward: {w}");
    }
    if let (Some(n), Some(p)) = (s.tacks, tacks) {
        println!("{n} tack events -> {}", p.display());
    }
    if let (Some(n), Some(p)) = (s.points, track) {
        println!("{n} track points -> {}", p.display());
    }
    if let (Some(n), Some(p)) = (s.plot, plot) {
        println!(
            "{} procedures, {} tack attempts, {} track points -> {}",
            n.procedures,
            n.attempts,
            n.points,
            p.display()
        );
    }
    Ok(())
}

/// `windward sim`: the console on the autopilot sailing the simulated boat in this process (a
/// clear error in a build without the `sim` feature).
async fn sim(
    scenario: std::path::PathBuf,
    mission: std::path::PathBuf,
    seed: u64,
    config: std::path::PathBuf,
    tlog: TlogArgs,
    ids: IdArgs,
) -> Result<(), String> {
    let (scenario, mission, config) = (asset(&scenario), asset(&mission), asset(&config));
    #[cfg(feature = "sim")]
    {
        let map = MissionMap::load(&mission)?;
        let mut app = App::new(Some(map));
        app.me = ids.ids();
        app.log(Level::Info, format!("simulated boat, seed {seed}"));
        let (session, path) = with_tlog(Session::new(app, None), tlog)?;
        let host = app::sim::start(scenario, mission, config, seed).await?;
        let result = async {
            let address = app::sim::console_address(&host)?;
            let io = app::connection::open(&address).await?;
            app::run::run(session, io).await
        }
        .await;
        host.shutdown().await;
        logged(result, path)
    }
    #[cfg(not(feature = "sim"))]
    {
        let _ = (
            scenario, mission, seed, config, tlog, ids, with_tlog, logged,
        );
        Err(
            "this windward was built without the `sim` feature (cargo build -p app --features sim)"
                .into(),
        )
    }
}

/// Prints an error of the console on standard error, escaped ([`sailing::escape_control`]):
/// a message may quote a file's bytes or a path, and neither may drive the terminal.
fn print_error(message: &str) {
    eprintln!("windward: {}", sailing::escape_control(message));
}

fn main() -> ExitCode {
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) if !e.use_stderr() => e.exit(),
        Err(e) => {
            eprint!("{}", sailing::escape_control(&e.render().to_string()));
            return ExitCode::from(u8::try_from(e.exit_code()).unwrap_or(2));
        }
    };
    let rt = match tokio::runtime::Builder::new_current_thread()
        .enable_all()
        .build()
    {
        Ok(rt) => rt,
        Err(e) => {
            print_error(&format!("tokio runtime: {e}"));
            return ExitCode::FAILURE;
        }
    };
    let result = rt.block_on(async {
        match cli.command {
            CliCommand::Connect {
                address,
                mission,
                upload,
                key,
                tlog,
                ids,
            } => connect(address, mission, upload, key, tlog, ids).await,
            CliCommand::Sim {
                scenario,
                mission,
                seed,
                config,
                tlog,
                ids,
            } => sim(scenario, mission, seed, config, tlog, ids).await,
            CliCommand::Replay { file, mission } => replay(file, mission).await,
            CliCommand::Export {
                file,
                tacks,
                track,
                plot,
            } => {
                let outputs = app::export::Outputs {
                    tacks: tacks.as_deref(),
                    track: track.as_deref(),
                    plot: plot.as_deref(),
                };
                export(&file, outputs)
            }
        }
    });
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            print_error(&e);
            ExitCode::FAILURE
        }
    }
}
