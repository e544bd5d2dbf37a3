//! The control tick's period while the statistics are saved to a slow card.
//!
//! ```text
//! cargo run -p autopilot --example tick_jitter -- [--saver thread|tick] [--fsync-ms 500]
//!     [--seconds 60] [--save-every-s 2]
//! ```
//! Sails the simulated boat (medium-flat, the paper's mission) in real time at 10 Hz through
//! the runtime's own control loop, with a statistics sink that waits `--fsync-ms` at each of
//! its two fsyncs before the real atomic write, and a reset of the selector every
//! `--save-every-s` (each a save, beside the saves of recorded tacks). `--saver thread` is the
//! runtime's writer thread; `--saver tick` writes inside the tick, as the runtime did before.
//! Prints the tick period's p50, p99 and maximum, and the ticks later than 150 ms.

use autopilot::runtime::statistics::{
    SaveReport, SaveStatistics, Snapshot, StatisticsSink, StatisticsWriter,
};
use autopilot::runtime::{Backend, LoopOptions, SimBackend, control_loop_with, sim_vessel};
use drivers::boat::{Commands, Readings};
use link::{Command, CommandRequest, LinkConfig, LinkHandle, LinkServer, Uplink};
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::sync::atomic::{AtomicU64, Ordering};
use std::time::{Duration, Instant};

/// A card whose every fsync takes `delay`: two of them per save, then the real write.
struct SlowCard {
    delay: Duration,
    written: Arc<AtomicU64>,
}

impl StatisticsSink for SlowCard {
    fn write(&mut self, path: &Path, bytes: &[u8]) -> std::io::Result<()> {
        std::thread::sleep(self.delay);
        std::thread::sleep(self.delay);
        autopilot::persist::write_atomically(path, bytes)?;
        self.written.fetch_add(1, Ordering::Relaxed);
        Ok(())
    }
}

/// The save inside the tick, as the runtime did before the writer thread.
struct OnTheTick {
    path: PathBuf,
    sink: SlowCard,
}

impl SaveStatistics for OnTheTick {
    fn submit(&mut self, snapshot: Snapshot) {
        if let Ok(bytes) = snapshot.document.to_bytes()
            && let Err(e) = self.sink.write(&self.path, &bytes)
        {
            eprintln!("{}: {e}", self.path.display());
        }
    }
    fn try_report(&mut self) -> Option<SaveReport> {
        None
    }
}

/// The simulated boat, with the time of each tick.
struct Timed {
    inner: SimBackend,
    ticks: Vec<Instant>,
}

impl Backend for Timed {
    fn readings(&mut self) -> Readings {
        self.ticks.push(Instant::now());
        self.inner.readings()
    }
    fn command(&mut self, c: Commands) {
        self.inner.command(c);
    }
    fn tick(&mut self, dt: f64) {
        self.inner.tick(dt);
    }
}

struct Args {
    saver: String,
    fsync: Duration,
    seconds: f64,
    save_every: f64,
}

fn args() -> Result<Args, String> {
    let mut a = Args {
        saver: "thread".into(),
        fsync: Duration::from_millis(500),
        seconds: 60.0,
        save_every: 2.0,
    };
    let mut it = std::env::args().skip(1);
    while let Some(flag) = it.next() {
        let value = it.next().ok_or(format!("{flag}: needs a value"))?;
        let number = |v: &str| -> Result<f64, String> {
            v.parse::<f64>()
                .ok()
                .filter(|x| x.is_finite() && *x > 0.0 && *x < 1e6)
                .ok_or(format!("{flag}: a positive number, got {v:?}"))
        };
        match flag.as_str() {
            "--saver" if value == "thread" || value == "tick" => a.saver = value,
            "--saver" => return Err(format!("--saver: thread or tick, got {value:?}")),
            "--fsync-ms" => a.fsync = Duration::from_secs_f64(number(&value)? / 1000.0),
            "--seconds" => a.seconds = number(&value)?,
            "--save-every-s" => a.save_every = number(&value)?,
            _ => return Err(format!("unknown flag {flag}")),
        }
    }
    Ok(a)
}

fn percentile(sorted: &[f64], p: f64) -> f64 {
    let i = ((sorted.len() as f64 - 1.0) * p).round() as usize;
    sorted.get(i).copied().unwrap_or(f64::NAN)
}

fn main() -> Result<(), String> {
    let a = args()?;
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let (vessel, boat) = sim_vessel(
        &root.join("assets/scenarios/medium-flat.toml"),
        &root.join("assets/missions/paper-trial.toml"),
        &root.join("assets/boat.toml"),
        1,
        "config",
    )?;
    let dir = std::env::temp_dir().join(format!("windward-jitter-{}", std::process::id()));
    std::fs::create_dir_all(&dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    let path = dir.join("selector.json");
    let rt = tokio::runtime::Builder::new_current_thread()
        .enable_all()
        .build()
        .map_err(|e| e.to_string())?;
    let (ticks, saves) = rt.block_on(async {
        let mut vessel = vessel;
        let mut boat = Timed {
            inner: boat,
            ticks: Vec::new(),
        };
        // The link without transports; the ground's commands come from us.
        let (stop_tx, stop_rx) = tokio::sync::oneshot::channel::<()>();
        let (served, task) = LinkServer::start(LinkConfig::default(), None, Vec::new(), async {
            let _ = stop_rx.await;
        });
        let (up_tx, up_rx) = tokio::sync::mpsc::channel(64);
        let mut handle = LinkHandle {
            uplink: up_rx,
            downlink: served.downlink,
            stats: served.stats,
        };
        let every = Duration::from_secs_f64(a.save_every);
        tokio::spawn(async move {
            loop {
                tokio::time::sleep(every).await;
                let reset = Uplink::Command(CommandRequest {
                    command: Command::ResetSelector,
                    ack: None,
                });
                if up_tx.send(reset).await.is_err() {
                    break;
                }
            }
        });
        let opts = LoopOptions::default();
        let stop = tokio::time::sleep(Duration::from_secs_f64(a.seconds));
        let written = Arc::new(AtomicU64::new(0));
        let card = SlowCard {
            delay: a.fsync,
            written: written.clone(),
        };
        let saves = if a.saver == "thread" {
            let sink = Box::new(card);
            let mut w = StatisticsWriter::spawn(path.clone(), sink, false)
                .map_err(|e| format!("writer: {e}"))?;
            control_loop_with(
                &mut vessel,
                &mut boat,
                &mut handle,
                &opts,
                Some(&mut w),
                stop,
            )
            .await;
            let coalesced = w.coalesced();
            w.finish();
            format!(
                "{} saves written, {coalesced} snapshots coalesced",
                written.load(Ordering::Relaxed)
            )
        } else {
            let mut s = OnTheTick {
                path: path.clone(),
                sink: card,
            };
            control_loop_with(
                &mut vessel,
                &mut boat,
                &mut handle,
                &opts,
                Some(&mut s),
                stop,
            )
            .await;
            format!(
                "{} saves written on the tick",
                written.load(Ordering::Relaxed)
            )
        };
        let _ = stop_tx.send(());
        let _ = task.await;
        Ok::<_, String>((boat.ticks, saves))
    })?;
    let _ = std::fs::remove_dir_all(&dir);
    let mut periods: Vec<f64> = ticks
        .windows(2)
        .map(|w| (w[1] - w[0]).as_secs_f64() * 1000.0)
        .collect();
    periods.sort_by(f64::total_cmp);
    let late = periods.iter().filter(|p| **p > 150.0).count();
    println!(
        "saver {}: fsync {} ms, {} s, a save every {} s: {} ticks; period p50 {:.1} ms, p99 {:.1} ms, max {:.1} ms; {} ticks over 150 ms; {}",
        a.saver,
        a.fsync.as_millis(),
        a.seconds,
        a.save_every,
        ticks.len(),
        percentile(&periods, 0.5),
        percentile(&periods, 0.99),
        periods.last().copied().unwrap_or(f64::NAN),
        late,
        saves
    );
    Ok(())
}
