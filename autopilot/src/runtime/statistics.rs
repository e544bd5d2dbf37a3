//! The selector's statistics saved off the control tick.
//!
//! A save is two fsyncs (the file, then its folder); on a slow SD card that is hundreds of
//! milliseconds, which the 10 Hz control loop must never wait for. The loop hands a snapshot
//! to a [`StatisticsWriter`] and goes on; the writer's thread writes it atomically. Snapshots
//! coalesce: while one is being written, a newer one replaces any still waiting, so a slow
//! card delays the saves but never queues unbounded work, and the file always ends up with the
//! latest state. A save is reported (`statistics saved: N attempts` on standard output, when
//! asked) only once it is on the disk; a SIGKILL loses at most what was not yet written.

use crate::persist::{StatisticsFile, write_atomically};
use std::io;
use std::path::{Path, PathBuf};
use std::sync::mpsc;
use std::sync::{Arc, Condvar, Mutex, MutexGuard, PoisonError};
use std::thread;

/// Where a snapshot's bytes go. [`AtomicFile`] on the boat; a test or a measurement injects a
/// slow or failing one.
pub trait StatisticsSink: Send + 'static {
    /// Writes `bytes` to `path`, durably.
    fn write(&mut self, path: &Path, bytes: &[u8]) -> io::Result<()>;
}

/// The real sink: [`write_atomically`] (temporary file, fsync, rename, fsync of the folder).
#[derive(Debug, Clone, Copy, Default)]
pub struct AtomicFile;

impl StatisticsSink for AtomicFile {
    fn write(&mut self, path: &Path, bytes: &[u8]) -> io::Result<()> {
        write_atomically(path, bytes)
    }
}

/// One state to save.
#[derive(Debug, Clone, PartialEq)]
pub struct Snapshot {
    /// The whole statistics file.
    pub document: StatisticsFile,
    /// Attempts the helm's strategy has recorded (what a save reports).
    pub attempts: u64,
}

/// What the writer tells the control loop.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum SaveReport {
    /// A save failed (the first of a run of failures); the error names the file.
    Failed(String),
    /// A save succeeded after failures.
    Recovered,
}

/// What the control loop persists through.
pub trait SaveStatistics {
    /// Hands over a snapshot; must not wait for the disk.
    fn submit(&mut self, snapshot: Snapshot);
    /// A report of the saves, if one is waiting.
    fn try_report(&mut self) -> Option<SaveReport>;
}

#[derive(Debug, Default)]
struct Slot {
    pending: Option<Snapshot>,
    closing: bool,
    /// Snapshots replaced before they were written.
    coalesced: u64,
}

#[derive(Debug, Default)]
struct Shared {
    slot: Mutex<Slot>,
    wake: Condvar,
}

impl Shared {
    fn lock(&self) -> MutexGuard<'_, Slot> {
        self.slot.lock().unwrap_or_else(PoisonError::into_inner)
    }
}

/// Reports waiting for the control loop, at most this many (failures are reported once per run
/// of failures, so this is never reached in practice).
const REPORTS: usize = 16;

/// Saves statistics on its own thread, the latest snapshot first.
#[derive(Debug)]
pub struct StatisticsWriter {
    shared: Arc<Shared>,
    reports: mpsc::Receiver<SaveReport>,
    thread: Option<thread::JoinHandle<()>>,
}

impl StatisticsWriter {
    /// Starts the writer of `path`. With `report_saves`, each save prints
    /// `statistics saved: N attempts` once it is on the disk.
    pub fn spawn(
        path: PathBuf,
        sink: Box<dyn StatisticsSink>,
        report_saves: bool,
    ) -> io::Result<Self> {
        let shared = Arc::new(Shared::default());
        let (tx, reports) = mpsc::sync_channel(REPORTS);
        let worker = Worker {
            shared: shared.clone(),
            path,
            sink,
            report_saves,
            reports: tx,
            failing: false,
        };
        let thread = thread::Builder::new()
            .name("statistics".into())
            .spawn(move || worker.run())?;
        Ok(Self {
            shared,
            reports,
            thread: Some(thread),
        })
    }

    /// Snapshots replaced by a newer one before they were written.
    pub fn coalesced(&self) -> u64 {
        self.shared.lock().coalesced
    }

    /// Writes what is waiting, stops the thread and returns the reports not yet taken.
    pub fn finish(mut self) -> Vec<SaveReport> {
        self.close();
        self.reports.try_iter().collect()
    }

    fn close(&mut self) {
        self.shared.lock().closing = true;
        self.shared.wake.notify_all();
        if let Some(t) = self.thread.take()
            && t.join().is_err()
        {
            tracing::error!("the statistics writer panicked");
        }
    }
}

impl SaveStatistics for StatisticsWriter {
    fn submit(&mut self, snapshot: Snapshot) {
        let mut slot = self.shared.lock();
        if slot.pending.replace(snapshot).is_some() {
            slot.coalesced += 1;
        }
        drop(slot);
        self.shared.wake.notify_one();
    }

    fn try_report(&mut self) -> Option<SaveReport> {
        self.reports.try_recv().ok()
    }
}

impl Drop for StatisticsWriter {
    /// The last snapshot is written before the writer goes.
    fn drop(&mut self) {
        self.close();
    }
}

struct Worker {
    shared: Arc<Shared>,
    path: PathBuf,
    sink: Box<dyn StatisticsSink>,
    report_saves: bool,
    reports: mpsc::SyncSender<SaveReport>,
    failing: bool,
}

impl Worker {
    fn run(mut self) {
        loop {
            let next = {
                let mut slot = self.shared.lock();
                loop {
                    if let Some(s) = slot.pending.take() {
                        break Some(s);
                    }
                    if slot.closing {
                        break None;
                    }
                    slot = self
                        .shared
                        .wake
                        .wait(slot)
                        .unwrap_or_else(PoisonError::into_inner);
                }
            };
            match next {
                Some(s) => self.save(&s),
                None => return,
            }
        }
    }

    fn save(&mut self, s: &Snapshot) {
        let result = s
            .document
            .to_bytes()
            .map_err(|e| format!("{}: {e}", self.path.display()))
            .and_then(|bytes| {
                self.sink
                    .write(&self.path, &bytes)
                    .map_err(|e| format!("{}: {e}", self.path.display()))
            });
        match result {
            Ok(()) => {
                if self.report_saves {
                    println!("statistics saved: {} attempts", s.attempts);
                }
                if std::mem::take(&mut self.failing) {
                    tracing::info!("{}: statistics saved again", self.path.display());
                    let _ = self.reports.try_send(SaveReport::Recovered);
                }
            }
            Err(e) => {
                tracing::error!("cannot save the selector's statistics: {e}");
                if !std::mem::replace(&mut self.failing, true) {
                    let _ = self.reports.try_send(SaveReport::Failed(e));
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::persist::ProcedureStatistics;
    use std::sync::atomic::{AtomicBool, Ordering};
    use std::time::{Duration, Instant};

    /// Records what it was given; holds each write until `gate` lets it through (or 10 s
    /// pass), and fails while `fail` is set.
    struct Probe {
        written: Arc<Mutex<Vec<u64>>>,
        gate: Option<mpsc::Receiver<()>>,
        fail: Arc<AtomicBool>,
    }

    impl StatisticsSink for Probe {
        fn write(&mut self, _path: &Path, bytes: &[u8]) -> io::Result<()> {
            if let Some(g) = &self.gate {
                let _ = g.recv_timeout(Duration::from_secs(10));
            }
            if self.fail.load(Ordering::SeqCst) {
                return Err(io::Error::other("card removed"));
            }
            let doc = StatisticsFile::from_bytes(bytes).map_err(io::Error::other)?;
            let n = doc.strategies["aging"][0].state["attempts"]
                .as_u64()
                .expect("attempts");
            self.written.lock().expect("lock").push(n);
            Ok(())
        }
    }

    fn snapshot(attempts: u64) -> Snapshot {
        let mut document = StatisticsFile::default();
        document.strategies.insert(
            "aging".into(),
            vec![ProcedureStatistics {
                name: "BasicTack".into(),
                state: serde_json::json!({ "attempts": attempts }),
            }],
        );
        Snapshot { document, attempts }
    }

    fn probe(gate: Option<mpsc::Receiver<()>>) -> (Probe, Arc<Mutex<Vec<u64>>>, Arc<AtomicBool>) {
        let written = Arc::new(Mutex::new(Vec::new()));
        let fail = Arc::new(AtomicBool::new(false));
        let p = Probe {
            written: written.clone(),
            gate,
            fail: fail.clone(),
        };
        (p, written, fail)
    }

    #[test]
    fn a_stuck_sink_never_blocks_and_the_latest_state_is_written() {
        let (open, gate) = mpsc::channel();
        let (p, written, _) = probe(Some(gate));
        let mut w =
            StatisticsWriter::spawn(PathBuf::from("unused.json"), Box::new(p), false).expect("w");
        // Fifty submissions while the card holds the first write: none waits for it (else the
        // card's 10 s give-up would let them through one by one).
        for n in 1..=50 {
            w.submit(snapshot(n));
        }
        let coalesced_while_stuck = w.coalesced();
        for _ in 0..50 {
            let _ = open.send(());
        }
        assert!(w.finish().is_empty());
        let written = written.lock().expect("lock").clone();
        // Bounded work: the one write under way, then only the latest.
        assert!(written.len() <= 2, "{written:?}");
        assert!(coalesced_while_stuck >= 48, "{coalesced_while_stuck}");
        assert_eq!(written.last(), Some(&50));
    }

    #[test]
    fn failures_are_reported_once_and_recovery_too() {
        let (p, written, fail) = probe(None);
        fail.store(true, Ordering::SeqCst);
        let mut w =
            StatisticsWriter::spawn(PathBuf::from("stats.json"), Box::new(p), false).expect("w");
        let wait = |w: &mut StatisticsWriter| {
            let end = Instant::now() + Duration::from_secs(10);
            loop {
                if let Some(r) = w.try_report() {
                    return r;
                }
                assert!(Instant::now() < end, "no report");
                thread::sleep(Duration::from_millis(2));
            }
        };
        w.submit(snapshot(1));
        match wait(&mut w) {
            SaveReport::Failed(e) => assert!(
                e.contains("stats.json") && e.contains("card removed"),
                "{e}"
            ),
            r => panic!("{r:?}"),
        }
        w.submit(snapshot(2));
        w.submit(snapshot(3));
        fail.store(false, Ordering::SeqCst);
        w.submit(snapshot(4));
        assert_eq!(wait(&mut w), SaveReport::Recovered);
        assert!(w.finish().is_empty(), "one report per change");
        assert_eq!(written.lock().expect("lock").last(), Some(&4));
    }

    #[test]
    fn dropping_the_writer_writes_what_waits() {
        let (p, written, _) = probe(None);
        let mut w =
            StatisticsWriter::spawn(PathBuf::from("unused.json"), Box::new(p), false).expect("w");
        w.submit(snapshot(1));
        w.submit(snapshot(2));
        drop(w);
        assert_eq!(written.lock().expect("lock").last(), Some(&2));
    }
}
