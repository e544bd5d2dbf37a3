//! The runtime's commands: `autopilot sim --realtime`, `autopilot run` (on the hardware, or
//! with `--simulate` on the simulated boat through the serial drivers), `autopilot calibrate`.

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
    /// Where an uploaded mission persists (sailed instead of `mission` when it holds one).
    pub mission_store: Option<PathBuf>,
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

/// The numeric flags of `autopilot sim --realtime` against their ranges ([`crate::limits`]).
fn check_flags(a: &RealtimeArgs) -> Result<(), String> {
    use crate::limits::{CONTROL_HZ, DURATION_S, SPEED};
    let mut checks = vec![
        ("--control-hz", a.control_hz, CONTROL_HZ),
        ("--speed", a.speed, SPEED),
    ];
    if let Some(d) = a.duration {
        checks.push(("--duration", d, DURATION_S));
    }
    for (flag, value, bounds) in checks {
        bounds
            .check(value)
            .map_err(|rule| format!("{flag}: {rule}"))?;
    }
    Ok(())
}

/// `autopilot sim --realtime`.
pub fn sim_realtime(a: RealtimeArgs) -> Result<(), String> {
    check_flags(&a)?;
    super::init_logging();
    let (mut vessel, mut boat) =
        sim_vessel(&a.scenario, &a.mission, &a.config, a.seed, &a.strategy)?;
    if let Some(p) = &a.statistics {
        super::load_statistics(&mut vessel, p)?;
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
            clock,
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
            clock: Some(clock),
            mission_store: a.mission_store.clone(),
        };
        control_loop(&mut vessel, &mut boat, &mut handle, &loop_opts, stop).await;
        let _ = stop_tx.send(());
        let _ = task.await;
        let stats = handle.stats.borrow().clone();
        eprintln!("autopilot: stopped; link: {stats:?}");
        Ok(())
    })
}

/// `autopilot run --simulate`: the simulated boat instead of the hardware.
#[derive(Debug, Clone, PartialEq)]
pub struct SimulateArgs {
    /// Scenario file (weather, sea, sensors, faults).
    pub scenario: PathBuf,
    /// Seed.
    pub seed: u64,
    /// Boat seconds per wall second.
    pub speed: f64,
    /// Seconds of boat time to run; none: until interrupted.
    pub duration: Option<f64>,
}

/// `autopilot run --config FILE [--simulate SCENARIO ...]`: the boat on its hardware, or on
/// the simulated boat with its GPS and IMU read through the serial drivers.
pub fn run_boat(config: &Path, simulate: Option<SimulateArgs>) -> Result<(), String> {
    super::init_logging();
    let c = super::run_config::RunConfig::load(config)?;
    tracing::info!(config = %config.display(), "autopilot run");
    match simulate {
        None => hardware::run(c),
        Some(a) => run_simulated(config, c, a),
    }
}

/// The vessel of a run configuration (statistics loaded).
fn run_vessel(
    c: &super::run_config::RunConfig,
    boat: crate::config::BoatConfig,
    mission: crate::navigation::mission::Mission,
    seed: u64,
) -> Result<crate::vessel::Vessel, String> {
    let strategy = boat.tack.strategy;
    let mut vessel = crate::vessel::Vessel::new(boat, c.modes, mission, strategy, seed)?;
    if let Some(p) = &c.statistics {
        super::load_statistics(&mut vessel, p)?;
    }
    Ok(vessel)
}

/// Serves the run configuration's link and runs the control loop until `stop`.
async fn serve<B: super::Backend>(
    vessel: &mut crate::vessel::Vessel,
    backend: &mut B,
    c: &super::run_config::RunConfig,
    speed: f64,
    stop: impl std::future::Future<Output = ()>,
) -> Result<(), String> {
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
        mut handle,
        task,
        udp_addr,
        clock,
    } = open_link(vessel, &opts, async {
        let _ = stop_rx.await;
    })
    .await?;
    eprintln!(
        "autopilot: link on {}{}",
        opts.addresses.join(", "),
        udp_addr
            .map(|a| format!(" (bound {a})"))
            .unwrap_or_default()
    );
    let loop_opts = super::LoopOptions {
        control_hz: c.control_hz,
        speed,
        statistics: c.statistics.clone(),
        report_saves: false,
        clock: Some(clock),
        mission_store: c.mission_store.clone(),
    };
    control_loop(vessel, backend, &mut handle, &loop_opts, stop).await;
    let _ = stop_tx.send(());
    let _ = task.await;
    Ok(())
}

/// `autopilot run --simulate`: the run configuration on the simulated boat, the GPS and IMU
/// emulated at `hardware.gps.serial_port` and `hardware.imu.port`.
fn run_simulated(
    path: &Path,
    c: super::run_config::RunConfig,
    a: SimulateArgs,
) -> Result<(), String> {
    // clap checked them already (crate::limits); a caller that builds the arguments by hand
    // is held to the same ranges.
    use crate::limits::{DURATION_S, SPEED};
    SPEED
        .check(a.speed)
        .map_err(|rule| format!("--speed: {rule}"))?;
    if let Some(d) = a.duration {
        DURATION_S
            .check(d)
            .map_err(|rule| format!("--duration: {rule}"))?;
    }
    let boat = crate::config::BoatConfig::load(&c.boat).map_err(|e| e.to_string())?;
    let setup = crate::sim::Setup::load(&a.scenario, &c.mission, boat)?;
    let mut vessel = run_vessel(&c, setup.boat.clone(), setup.mission.clone(), a.seed)?;
    let utc_start = link::unix_now().as_secs_f64();
    let boat = drivers::sim::devices::hil::HilBoat::open(
        setup.simulator(a.seed),
        c.hardware.clone(),
        utc_start,
    )
    .map_err(|e| format!("{}: {e}", path.display()))?;
    let (gps, imu) = boat.ports();
    eprintln!(
        "autopilot: simulated boat ({}), GPS on {} and IMU on {} (pseudo-terminals)",
        a.scenario.display(),
        gps.display(),
        imu.display()
    );
    let mut backend = super::hil::HilBackend::new(boat);
    let rt = runtime()?;
    rt.block_on(async {
        let stop = async {
            match a.duration {
                Some(d) => {
                    tokio::select! {
                        _ = tokio::time::sleep(std::time::Duration::from_secs_f64(d / a.speed)) => {}
                        _ = interrupted() => {}
                    }
                }
                None => interrupted().await,
            }
        };
        serve(&mut vessel, &mut backend, &c, a.speed, stop).await
    })?;
    eprintln!(
        "autopilot: stopped; hardware in the loop: {}",
        backend.boat().status()
    );
    Ok(())
}

/// `autopilot calibrate wind-vane --config FILE`.
pub fn calibrate(what: &str, config: &Path, seconds: f64) -> Result<(), String> {
    if what != "wind-vane" {
        return Err(format!(
            "calibrate: unknown sensor {what:?} (known: wind-vane)"
        ));
    }
    crate::limits::CALIBRATION_S
        .check(seconds)
        .map_err(|rule| format!("--seconds: {rule}"))?;
    let c = super::run_config::RunConfig::load(config)?;
    hardware::calibrate_vane(c, config, seconds)
}

#[cfg(feature = "rpi")]
mod hardware {
    use super::super::Backend;
    use super::super::run_config::RunConfig;
    use crate::config::BoatConfig;
    use crate::navigation::mission::Mission;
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
        fn gps_time(&mut self) -> Option<std::time::Duration> {
            super::super::boat_time::gps_time(self.0.gps_receiver(), self.0.now())
        }
    }

    pub fn run(c: RunConfig) -> Result<(), String> {
        let boat = BoatConfig::load(&c.boat).map_err(|e| e.to_string())?;
        let mission = Mission::load(&c.mission).map_err(|e| e.to_string())?;
        let boat = boat.with_mission_overrides(&mission)?;
        let mut vessel = super::run_vessel(&c, boat, mission, 1)?;
        let mut hw = Hw(PiBoat::open(c.hardware.clone()).map_err(|e| e.to_string())?);
        let rt = super::runtime()?;
        rt.block_on(super::serve(
            &mut vessel,
            &mut hw,
            &c,
            1.0,
            super::interrupted(),
        ))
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

#[cfg(test)]
mod tests {
    use super::*;

    fn args() -> RealtimeArgs {
        RealtimeArgs {
            scenario: "s.toml".into(),
            mission: "m.toml".into(),
            config: "b.toml".into(),
            seed: 1,
            duration: None,
            control_hz: 10.0,
            links: Vec::new(),
            signing_key: None,
            tlog: None,
            statistics: None,
            mission_store: None,
            speed: 1.0,
            strategy: "config".into(),
        }
    }

    #[test]
    fn realtime_flags_are_checked_before_anything_starts() {
        assert_eq!(check_flags(&args()), Ok(()));
        let bad = [f64::NAN, f64::INFINITY, -1.0, 0.0, 1e-300, 1e300, 1e12];
        for v in bad {
            let e = check_flags(&RealtimeArgs {
                control_hz: v,
                ..args()
            });
            assert!(e.is_err_and(|e| e.starts_with("--control-hz: must be within [1, 100]")));
            let e = check_flags(&RealtimeArgs { speed: v, ..args() });
            assert!(e.is_err_and(|e| e.starts_with("--speed: must be within [0.01, 1000]")));
            let e = check_flags(&RealtimeArgs {
                duration: Some(v),
                ..args()
            });
            assert!(
                e.as_ref()
                    .is_err_and(|e| e.starts_with("--duration: must be within [1, 604800]")),
                "{v}: {e:?}"
            );
        }
    }

    #[test]
    fn calibration_time_is_bounded() {
        for s in [0.0, 1e300, f64::NAN, -5.0] {
            let e = calibrate("wind-vane", Path::new("/nonexistent.toml"), s).expect_err("refused");
            assert!(e.starts_with("--seconds: must be within [5, 600]"), "{e}");
        }
    }
}
