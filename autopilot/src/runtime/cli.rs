//! The runtime's commands: `autopilot sim --realtime`, `autopilot run`, `autopilot calibrate`.

use super::{LinkOptions, OpenLink, control_loop, open_link, sim_vessel};
use std::path::{Path, PathBuf};

/// The arguments of `autopilot sim --realtime`.
#[derive(Debug, Clone)]
pub struct RealtimeArgs {
    /// Scenario file.
    pub scenario: PathBuf,
    /// Mission file.
    pub mission: PathBuf,
    /// Boat configuration.
    pub config: PathBuf,
    /// Seed.
    pub seed: u64,
    /// Seconds to run; none: until interrupted.
    pub duration: Option<f64>,
    /// Control rate.
    pub control_hz: f64,
    /// Link addresses.
    pub links: Vec<String>,
    /// Signing key.
    pub signing_key: Option<PathBuf>,
    /// Flight log.
    pub tlog: Option<PathBuf>,
    /// Selector statistics file.
    pub statistics: Option<PathBuf>,
    /// Boat seconds per wall second.
    pub speed: f64,
    /// Selection strategy.
    pub strategy: String,
}

fn runtime() -> Result<tokio::runtime::Runtime, String> {
    tokio::runtime::Builder::new_current_thread()
        .enable_all()
        .build()
        .map_err(|e| format!("cannot start the runtime: {e}"))
}

/// Resolves on Ctrl-C or SIGTERM.
async fn interrupted() {
    #[cfg(unix)]
    {
        use tokio::signal::unix::{SignalKind, signal};
        match signal(SignalKind::terminate()) {
            Ok(mut term) => {
                tokio::select! {
                    _ = tokio::signal::ctrl_c() => {}
                    _ = term.recv() => {}
                }
            }
            Err(_) => {
                let _ = tokio::signal::ctrl_c().await;
            }
        }
    }
    #[cfg(not(unix))]
    {
        let _ = tokio::signal::ctrl_c().await;
    }
}

/// `autopilot sim --realtime`.
pub fn sim_realtime(a: RealtimeArgs) -> Result<(), String> {
    if !(a.control_hz.is_finite() && a.control_hz > 0.0 && a.control_hz <= 100.0) {
        return Err(format!(
            "--control-hz: must be within (0, 100], got {}",
            a.control_hz
        ));
    }
    super::init_logging();
    let (mut vessel, mut boat) =
        sim_vessel(&a.scenario, &a.mission, &a.config, a.seed, &a.strategy)?;
    if let Some(p) = &a.statistics {
        super::load_statistics(&mut vessel, p)?;
    }
    if !(a.speed.is_finite() && a.speed > 0.0 && a.speed <= 1000.0) {
        return Err(format!(
            "--speed: must be within (0, 1000], got {}",
            a.speed
        ));
    }
    let rt = runtime()?;
    rt.block_on(async move {
        let (stop_tx, stop_rx) = tokio::sync::oneshot::channel::<()>();
        let opts = LinkOptions {
            addresses: if a.links.is_empty() {
                LinkOptions::default().addresses
            } else {
                a.links.clone()
            },
            signing_key: a.signing_key.clone(),
            tlog: a.tlog.clone(),
            ..LinkOptions::default()
        };
        let OpenLink {
            mut handle,
            task,
            udp_addr,
        } = open_link(&mut vessel, &opts, async {
            let _ = stop_rx.await;
        })
        .await?;
        eprintln!(
            "autopilot: simulated boat in real time, link on {}{}",
            opts.addresses.join(", "),
            udp_addr
                .map(|a| format!(" (bound {a})"))
                .unwrap_or_default()
        );
        let stop = async {
            match a.duration {
                Some(d) if d.is_finite() && d >= 0.0 => {
                    tokio::select! {
                        _ = tokio::time::sleep(std::time::Duration::from_secs_f64(d / a.speed)) => {}
                        _ = interrupted() => {}
                    }
                }
                _ => interrupted().await,
            }
        };
        let loop_opts = super::LoopOptions {
            control_hz: a.control_hz,
            speed: a.speed,
            statistics: a.statistics.clone(),
            report_saves: a.statistics.is_some(),
        };
        control_loop(&mut vessel, &mut boat, &mut handle, &loop_opts, stop).await;
        let _ = stop_tx.send(());
        let _ = task.await;
        let stats = handle.stats.borrow().clone();
        eprintln!("autopilot: stopped; link: {stats:?}");
        Ok(())
    })
}

/// `autopilot run --config FILE`: the boat on its hardware.
pub fn run_boat(config: &Path) -> Result<(), String> {
    super::init_logging();
    let c = super::run_config::RunConfig::load(config)?;
    tracing::info!(config = %config.display(), "autopilot run");
    hardware::run(c)
}

/// `autopilot calibrate wind-vane --config FILE`.
pub fn calibrate(what: &str, config: &Path, seconds: f64) -> Result<(), String> {
    if what != "wind-vane" {
        return Err(format!(
            "calibrate: unknown sensor {what:?} (known: wind-vane)"
        ));
    }
    let c = super::run_config::RunConfig::load(config)?;
    hardware::calibrate_vane(c, config, seconds)
}

#[cfg(feature = "rpi")]
mod hardware {
    use super::super::run_config::RunConfig;
    use super::super::{Backend, LinkOptions, OpenLink, control_loop, open_link};
    use crate::config::BoatConfig;
    use crate::navigation::mission::Mission;
    use crate::pilot::apply_mission_overrides;
    use crate::sim::StrategyChoice;
    use crate::vessel::Vessel;
    use drivers::boat::{Boat, Commands, Readings};
    use drivers::hw::rpi::{PiBoat, VaneSensor};
    use drivers::hw::vane::VaneCalibrator;
    use std::path::Path;

    struct Hw(PiBoat);

    impl Backend for Hw {
        fn readings(&mut self) -> Readings {
            self.0.readings()
        }
        fn command(&mut self, c: Commands) {
            self.0.command(c);
        }
    }

    pub fn run(c: RunConfig) -> Result<(), String> {
        let boat = BoatConfig::load(&c.boat).map_err(|e| e.to_string())?;
        let mission = Mission::load(&c.mission).map_err(|e| e.to_string())?;
        let boat = apply_mission_overrides(&boat, &mission)?;
        let strategy = StrategyChoice::parse("config", &boat)?;
        let mut vessel = Vessel::new(boat, c.modes, mission, strategy, 1)?;
        if let Some(p) = &c.statistics {
            super::super::load_statistics(&mut vessel, p)?;
        }
        let mut hw = Hw(PiBoat::open(c.hardware.clone()).map_err(|e| e.to_string())?);
        let rt = super::runtime()?;
        rt.block_on(async move {
            let (stop_tx, stop_rx) = tokio::sync::oneshot::channel::<()>();
            let opts = LinkOptions {
                addresses: c.link.addresses.clone(),
                system_id: c.link.system_id,
                rc_channels: (c.link.rudder_channel, c.link.sheet_channel),
                signing_key: c.link.signing_key.clone(),
                signing_timestamp: None,
                allow_unsigned_read_only: c.link.allow_unsigned_read_only,
                tlog: c.link.tlog.clone(),
            };
            let OpenLink {
                mut handle, task, ..
            } = open_link(&mut vessel, &opts, async {
                let _ = stop_rx.await;
            })
            .await?;
            let loop_opts = super::super::LoopOptions {
                control_hz: c.control_hz,
                speed: 1.0,
                statistics: c.statistics.clone(),
                report_saves: false,
            };
            control_loop(
                &mut vessel,
                &mut hw,
                &mut handle,
                &loop_opts,
                super::interrupted(),
            )
            .await;
            let _ = stop_tx.send(());
            let _ = task.await;
            Ok(())
        })
    }

    pub fn calibrate_vane(c: RunConfig, path: &Path, seconds: f64) -> Result<(), String> {
        let mut sensor = VaneSensor::open(&c.hardware).map_err(|e| e.to_string())?;
        let existing = &c.hardware.vane.calibration;
        let mut cal = VaneCalibrator::new(existing.axes, existing.reversed);
        eprintln!("turn the vane through full circles for {seconds} s...");
        let end = std::time::Instant::now() + std::time::Duration::from_secs_f64(seconds);
        while std::time::Instant::now() < end {
            let s = sensor.sample().map_err(|e| e.to_string())?;
            cal.push(s);
            std::thread::sleep(std::time::Duration::from_millis(20));
        }
        eprintln!("now hold the vane pointing at the bow; sampling in 5 s");
        std::thread::sleep(std::time::Duration::from_secs(5));
        let bow = sensor.sample().map_err(|e| e.to_string())?;
        let calibration = cal.finish(bow).map_err(|e| e.to_string())?;
        super::write_calibration(path, &calibration)
    }
}

#[cfg(not(feature = "rpi"))]
mod hardware {
    use super::super::run_config::RunConfig;
    use std::path::Path;

    const NO_RPI: &str = "this autopilot was built without the `rpi` feature: \
        build it for the boat with `cargo build --release -p autopilot --features rpi`";

    pub fn run(_c: RunConfig) -> Result<(), String> {
        Err(NO_RPI.to_string())
    }

    pub fn calibrate_vane(_c: RunConfig, _path: &Path, _seconds: f64) -> Result<(), String> {
        Err(NO_RPI.to_string())
    }
}

/// Writes a wind-vane calibration into the run configuration's `[hardware.vane.calibration]`,
/// keeping the rest of the file, atomically.
#[cfg(feature = "rpi")]
fn write_calibration(
    path: &Path,
    calibration: &drivers::hw::vane::VaneCalibration,
) -> Result<(), String> {
    let text = std::fs::read_to_string(path).map_err(|e| format!("{}: {e}", path.display()))?;
    let mut doc: toml::Table =
        toml::from_str(&text).map_err(|e| format!("{}: {e}", path.display()))?;
    let cal = toml::Value::try_from(calibration).map_err(|e| e.to_string())?;
    let hw = doc
        .entry("hardware")
        .or_insert_with(|| toml::Value::Table(toml::Table::new()));
    let vane = hw
        .as_table_mut()
        .ok_or("hardware is not a table")?
        .entry("vane")
        .or_insert_with(|| toml::Value::Table(toml::Table::new()));
    vane.as_table_mut()
        .ok_or("hardware.vane is not a table")?
        .insert("calibration".into(), cal);
    let out = toml::to_string_pretty(&doc).map_err(|e| e.to_string())?;
    crate::persist::write_atomically(path, out.as_bytes())
        .map_err(|e| format!("{}: {e}", path.display()))?;
    eprintln!("wrote [hardware.vane.calibration] to {}", path.display());
    Ok(())
}
