//! The running link: tokio tasks around a [`LinkCore`], and the channel API its owner uses.
//!
//! ```text
//! transports ──Inbound──▶ link task (LinkCore) ──Uplink (bounded, try_send)──▶ owner
//!            ◀──frames───            ▲
//!                                    └──Downlink (bounded; owner try_sends, drops counted)── owner
//! ```
//! The owner never awaits: it sends with [`DownlinkSender::send`] (non-blocking) and drains
//! [`LinkHandle::uplink`] with `try_recv`. Each frame goes where the core says
//! ([`crate::peers::Dest`]): telemetry to every fixed far end (serial, `udpout:`) and every
//! peer the core has accepted on a listening socket, an answer to the one route that asked. A flood of inbound packets fills the uplink channel,
//! whose lossy items (RC overrides, heartbeats) are then dropped and counted, while commands and
//! parameter changes wait in a queue inside the link task.

use crate::tlog::TlogWriter;
use std::collections::VecDeque;
use std::future::Future;
use std::sync::Arc;
use std::sync::atomic::{AtomicU64, Ordering};
use std::time::{Duration, SystemTime, UNIX_EPOCH};

use tokio::sync::{mpsc, watch};
use tokio::task::JoinHandle;
use tokio::time::{Instant, MissedTickBehavior};

use crate::address::LinkAddress;
use crate::core::{Downlink, LinkConfig, LinkCore, Now};
use crate::parser::FrameParser;
use crate::peers::{Dest, Route};
use crate::signing::Signing;
use crate::stats::LinkStats;
use crate::telemetry::Telemetry;
use crate::transport::{self, Inbound, OpenError, Transport, Writer};
use crate::uplink::Uplink;

/// Capacity of the uplink and downlink channels.
pub const CHANNEL_CAPACITY: usize = 256;
/// Most commands and parameter changes held while the owner's channel is full.
const PENDING_CAPACITY: usize = 1024;
/// Period of the link task's poll (telemetry schedule, parameter streams, silent peers).
const POLL_PERIOD: Duration = Duration::from_millis(10);

/// Why a link could not start.
#[derive(Debug, thiserror::Error)]
pub enum StartError {
    /// A transport could not be opened.
    #[error(transparent)]
    Open(#[from] OpenError),
}

/// The owner's sending side: never blocks; drops (and counts) when the link lags.
#[derive(Debug, Clone)]
pub struct DownlinkSender {
    tx: mpsc::Sender<Downlink>,
    dropped: Arc<AtomicU64>,
}

impl DownlinkSender {
    /// Queues an item; false (and counted) when the channel is full or the link stopped.
    pub fn send(&self, d: Downlink) -> bool {
        let ok = self.tx.try_send(d).is_ok();
        if !ok {
            self.dropped.fetch_add(1, Ordering::Relaxed);
        }
        ok
    }

    /// Queues the latest telemetry.
    pub fn telemetry(&self, t: Telemetry) -> bool {
        self.send(Downlink::Telemetry(Box::new(t)))
    }

    /// Items dropped so far.
    pub fn dropped(&self) -> u64 {
        self.dropped.load(Ordering::Relaxed)
    }
}

/// What the owner holds of a running link.
#[derive(Debug)]
pub struct LinkHandle {
    /// Commands and events from the ground (drain with `try_recv`).
    pub uplink: mpsc::Receiver<Uplink>,
    /// Telemetry and events to the ground.
    pub downlink: DownlinkSender,
    /// Statistics, refreshed every poll (10 ms).
    pub stats: watch::Receiver<LinkStats>,
}

/// Starts links.
#[derive(Debug, Clone, Copy)]
pub struct LinkServer;

/// The wall clock as time since the Unix epoch (zero if the clock is before it): what the
/// signing timestamps and the flight logs count in.
pub fn unix_now() -> Duration {
    SystemTime::now()
        .duration_since(UNIX_EPOCH)
        .unwrap_or_default()
}

impl LinkServer {
    /// Opens every address, then starts the link on them (see [`start`](Self::start)).
    pub async fn open(
        config: LinkConfig,
        signing: Option<Signing>,
        addresses: &[LinkAddress],
        shutdown: impl Future<Output = ()> + Send + 'static,
    ) -> Result<(LinkHandle, JoinHandle<()>), StartError> {
        let mut transports = Vec::with_capacity(addresses.len());
        for a in addresses {
            transports.push(Transport::open(a).await?);
        }
        Ok(Self::start(config, signing, transports, shutdown))
    }

    /// Starts the link on already opened transports (tests bind port 0). Must be called within
    /// a tokio runtime. The task ends when `shutdown` completes, or when the owner drops both
    /// channel ends; it persists the signing timestamp on the way out.
    pub fn start(
        config: LinkConfig,
        signing: Option<Signing>,
        transports: Vec<Transport>,
        shutdown: impl Future<Output = ()> + Send + 'static,
    ) -> (LinkHandle, JoinHandle<()>) {
        let (in_tx, in_rx) = mpsc::channel(CHANNEL_CAPACITY);
        let writers: Vec<Writer> = transports
            .into_iter()
            .enumerate()
            .map(|(i, t)| transport::spawn(i, t, in_tx.clone()))
            .collect();
        drop(in_tx);
        let (up_tx, up_rx) = mpsc::channel(CHANNEL_CAPACITY);
        let (down_tx, down_rx) = mpsc::channel(CHANNEL_CAPACITY);
        let (stats_tx, stats_rx) = watch::channel(LinkStats::default());
        let dropped = Arc::new(AtomicU64::new(0));
        let tlog = config.tlog.clone().and_then(|c| match TlogWriter::open(c) {
            Ok(w) => Some(w),
            Err(e) => {
                eprintln!("link: cannot open the flight log: {e}");
                None
            }
        });
        let task = LinkTask {
            tlog,
            last_sync: Duration::ZERO,
            core: LinkCore::new(config, signing),
            parsers: (0..writers.len()).map(|_| FrameParser::new()).collect(),
            writers,
            up_tx,
            pending: VecDeque::new(),
            stats_tx,
            dropped: dropped.clone(),
            start: Instant::now(),
        };
        let handle = tokio::spawn(task.run(in_rx, down_rx, shutdown));
        let link = LinkHandle {
            uplink: up_rx,
            downlink: DownlinkSender {
                tx: down_tx,
                dropped,
            },
            stats: stats_rx,
        };
        (link, handle)
    }
}

struct LinkTask {
    tlog: Option<TlogWriter>,
    last_sync: Duration,
    core: LinkCore,
    writers: Vec<Writer>,
    parsers: Vec<FrameParser>,
    up_tx: mpsc::Sender<Uplink>,
    pending: VecDeque<Uplink>,
    stats_tx: watch::Sender<LinkStats>,
    dropped: Arc<AtomicU64>,
    start: Instant,
}

impl LinkTask {
    fn now(&self) -> Now {
        Now {
            mono: self.start.elapsed(),
            unix: unix_now(),
        }
    }

    async fn run(
        mut self,
        mut inbound: mpsc::Receiver<Inbound>,
        mut downlink: mpsc::Receiver<Downlink>,
        shutdown: impl Future<Output = ()> + Send + 'static,
    ) {
        let mut tick = tokio::time::interval(POLL_PERIOD);
        tick.set_missed_tick_behavior(MissedTickBehavior::Delay);
        let mut shutdown = std::pin::pin!(shutdown);
        let mut downlink_open = true;
        loop {
            tokio::select! {
                () = &mut shutdown => break,
                Some(inb) = inbound.recv() => self.inbound(inb),
                d = downlink.recv(), if downlink_open => match d {
                    Some(d) => { let now = self.now(); self.core.downlink(now, d); }
                    None => downlink_open = false,
                },
                _ = tick.tick() => {
                    let now = self.now();
                    self.core.poll(now);
                    self.core.stats_mut().downlink_dropped = self.dropped.load(Ordering::Relaxed);
                    self.stats_tx.send_replace(self.core.stats().clone());
                    if let Some(w) = &mut self.tlog
                        && self.start.elapsed() >= self.last_sync + Duration::from_secs(1)
                    {
                        let _ = w.sync();
                        self.last_sync = self.start.elapsed();
                    }
                    if !downlink_open && self.up_tx.is_closed() {
                        break;
                    }
                }
            }
            self.flush();
        }
        let _ = self.core.shutdown();
        self.flush();
        if let Some(w) = &mut self.tlog {
            let _ = w.sync();
        }
    }

    fn inbound(&mut self, inb: Inbound) {
        let now = self.now();
        let Some(parser) = self.parsers.get_mut(inb.transport) else {
            return;
        };
        let listening = self
            .writers
            .get(inb.transport)
            .is_some_and(Writer::is_listening);
        // A sender on a listening socket is a peer once the core has seen a valid frame from
        // it; the other transports have one fixed far end.
        let route = match inb.peer {
            Some(addr) if listening => Route::Udp {
                transport: inb.transport,
                addr,
            },
            _ => Route::Fixed(inb.transport),
        };
        // A datagram is complete; a serial read is part of a stream.
        let at_end = inb.peer.is_some();
        self.core
            .receive_from(now, route, parser, &inb.bytes, at_end);
        let received = self.core.take_received();
        self.log(received.iter().map(Vec::as_slice));
    }

    fn log<'a>(&mut self, frames: impl Iterator<Item = &'a [u8]>) {
        let mut frames = frames.peekable();
        if frames.peek().is_none() {
            return;
        }
        let us = unix_now().as_micros() as u64;
        if let Some(w) = &mut self.tlog {
            for f in frames {
                if let Err(e) = w.write(us, f) {
                    eprintln!("link: flight log write failed, logging stops: {e}");
                    self.tlog = None;
                    break;
                }
            }
        }
    }

    fn flush(&mut self) {
        let outgoing = self.core.take_routed();
        self.log(outgoing.iter().map(|(_, b)| b.as_slice()));
        let mut dropped = 0;
        for (dest, bytes) in &outgoing {
            dropped += match *dest {
                Dest::All => self.broadcast(bytes),
                Dest::To(Route::Fixed(i)) => self.writers.get(i).map_or(0, |w| w.send(bytes)),
                Dest::To(Route::Udp { transport, addr }) => self
                    .writers
                    .get(transport)
                    .map_or(0, |w| w.send_to(bytes, addr)),
            };
        }
        self.core.stats_mut().tx_dropped += dropped;
        let mut lost = 0u64;
        while let Some(u) = self.pending.pop_front() {
            if let Err(e) = self.up_tx.try_send(u) {
                self.pending.push_front(e.into_inner());
                break;
            }
        }
        for u in self.core.take_uplink() {
            if !self.pending.is_empty() {
                if u.is_lossy() || self.pending.len() >= PENDING_CAPACITY {
                    lost += 1;
                } else {
                    self.pending.push_back(u);
                }
                continue;
            }
            match self.up_tx.try_send(u) {
                Ok(()) => {}
                Err(mpsc::error::TrySendError::Full(u)) if !u.is_lossy() => {
                    self.pending.push_back(u)
                }
                Err(_) => lost += 1,
            }
        }
        self.core.stats_mut().uplink_dropped += lost;
    }

    /// Sends a frame to every fixed far end and every peer; returns the copies dropped.
    fn broadcast(&self, bytes: &[u8]) -> u64 {
        let mut dropped = 0;
        for w in self.writers.iter().filter(|w| !w.is_listening()) {
            dropped += w.send(bytes);
        }
        for p in self.core.peers().peers() {
            if let Route::Udp { transport, addr } = p
                && let Some(w) = self.writers.get(transport)
            {
                dropped += w.send_to(bytes, addr);
            }
        }
        dropped
    }
}
