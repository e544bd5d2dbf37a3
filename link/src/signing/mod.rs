//! MAVLink 2 message signing (facts §3): signing what we send, checking what we receive, and the
//! policy of what an unsigned frame may still do.
//!
//! - signature = first 6 bytes of SHA-256(key || header || payload || crc || link id ||
//!   timestamp), over the frame from its start byte; not an HMAC. Timestamps count 10 us units
//!   since 2015-01-01 00:00 UTC.
//! - **The boat's clock** ([`BoatClock`]): the system clock, corrected by the owner's time
//!   reference (GPS time on the boat) once it has one. It is *trusted* with a reference, or
//!   without one when the system clock is not before 2025 ([`PLAUSIBLE_CLOCK_FLOOR_UNIX_S`]).
//! - **Our timestamp** (the spec's "local timestamp") is never below the boat's clock, and rises
//!   with every frame we sign: `max(last + 1, clock)`. A correctly signed incoming frame whose
//!   timestamp is higher moves it forward, as the spec says, so a boat without a trusted clock
//!   takes the ground station's time.
//! - Incoming, per (sysid, compid, link id) stream the timestamp must rise: a repeat or an older
//!   one is a replay ([`Refusal::Replay`]). A stream not seen before is accepted only if its
//!   timestamp is not more than one minute behind our timestamp ([`Refusal::StaleStream`]).
//! - **From the future**: with a trusted clock, a correctly signed frame whose timestamp is more
//!   than one minute ([`FUTURE_SLACK`]) ahead of the boat's clock is refused
//!   ([`Refusal::Future`]) and changes nothing: neither our timestamp nor its stream. So one
//!   station with a clock a day (or 2^48 - 2 units) ahead cannot lock the others out.
//! - **Without a trusted clock** (a Pi that says 1970 and has no GPS fix yet) there is nothing
//!   to measure "ahead" against: such frames are accepted as the spec says (refusing them would
//!   lock out every station, the boat's only time source, until a fix). What that lets in is
//!   undone as soon as the clock is trusted, by the pull-back below.
//! - **The way back** ([`PullBack`]): whenever the clock is trusted (at start, and at each frame
//!   signed or checked) and our timestamp is more than [`FUTURE_SLACK`] ahead of it, e.g. a
//!   future timestamp stored by an earlier version or accepted while the clock was untrusted, it
//!   is pulled back to clock + [`FUTURE_SLACK`], counted in [`RefusalCounts::pulled_back`],
//!   reported by [`Signing::start_pull_back`] when it happened at start, and persisted at the next
//!   [`Signing::maybe_persist`]. Deleting the `.timestamp` file by hand is never needed. A ground
//!   station that saw our frames with the too-high timestamps ignores ours until it restarts.
//! - **Persistence**: the value stored is our timestamp, a value really used or seen, never
//!   more: at start our timestamp is `max(stored, clock)` (pulled back as above), with nothing
//!   added, so restarts alone never push it ahead of the clock; twenty restarts in a row and a
//!   station with a correct clock is accepted at once. It is written about once a minute when it
//!   changed ([`PERSIST_INTERVAL`]), at the next poll after a frame moved it more than that
//!   interval past the stored value (a station's time taken by a boat without a clock), after a
//!   pull-back, and at shutdown. What this leaves: after a crash, the timestamps of our own
//!   frames of the last minute may be used again if our timestamp ran ahead of the clock; a
//!   station that kept our stream across the crash ignores our frames for at most that long.
//! - With a key, a frame that is unsigned is refused unless its message is read-only (see
//!   [`UNSIGNED_READ_ONLY`]) and [`SigningConfig::allow_unsigned_read_only`] is set.

mod clock;
mod key;
mod timestamp;

use std::collections::HashMap;
use std::io;
use std::time::Duration;

use sha2::{Digest, Sha256};

use crate::frame::Frame;
pub use clock::{BoatClock, ClockReading, PLAUSIBLE_CLOCK_FLOOR_UNIX_S};
pub use key::{KeyError, SigningKey};
pub use timestamp::{
    EPOCH_2015_UNIX_S, FileTimestampStore, MAX_TIMESTAMP, MemoryTimestampStore, TimestampStore,
    UNITS_PER_SECOND, timestamp_from_unix,
};

/// How far behind our clock a new stream's first timestamp may be: one minute.
pub const NEW_STREAM_WINDOW: u64 = 60 * UNITS_PER_SECOND;
/// How far ahead of the boat's trusted clock a timestamp may be: one minute.
pub const FUTURE_SLACK: u64 = 60 * UNITS_PER_SECOND;
/// How often the timestamp is persisted (when it changed).
pub const PERSIST_INTERVAL: Duration = Duration::from_secs(60);

/// Messages an unsigned frame may carry when a key is configured (and unsigned read-only
/// traffic is allowed): HEARTBEAT, PING, PARAM_REQUEST_READ, PARAM_REQUEST_LIST,
/// REQUEST_DATA_STREAM, TIMESYNC. Everything else, and in particular COMMAND_LONG/INT,
/// SET_MODE, PARAM_SET, RC_CHANNELS_OVERRIDE and every MISSION_* message, must be signed.
pub const UNSIGNED_READ_ONLY: &[u32] = &[0, 4, 20, 21, 66, 111];

/// Signing settings.
#[derive(Debug, Clone)]
pub struct SigningConfig {
    /// The shared secret.
    pub key: SigningKey,
    /// Link id put in the frames we sign.
    pub link_id: u8,
    /// Whether unsigned read-only messages (heartbeats and telemetry requests of passive
    /// listeners) are accepted. Default true.
    pub allow_unsigned_read_only: bool,
    /// The boat's clock (default: the system clock, trusted from 2025 on, no reference). Keep a
    /// clone to hand it a time reference later.
    pub clock: BoatClock,
}

impl SigningConfig {
    /// Settings with `key`, link id 0, unsigned read-only messages allowed, the system clock.
    pub fn new(key: SigningKey) -> Self {
        Self {
            key,
            link_id: 0,
            allow_unsigned_read_only: true,
            clock: BoatClock::new(),
        }
    }
}

/// Why an incoming frame was refused.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, thiserror::Error)]
pub enum Refusal {
    /// The signature does not match the key.
    #[error("bad signature")]
    BadSignature,
    /// The timestamp did not rise on its stream.
    #[error("replayed (timestamp not rising)")]
    Replay,
    /// A new stream more than one minute behind our clock.
    #[error("new stream with a stale timestamp")]
    StaleStream,
    /// Correctly signed, but more than one minute ahead of the boat's trusted clock.
    #[error("timestamp more than a minute ahead of the boat's clock")]
    Future,
    /// Unsigned, and its message must be signed.
    #[error("unsigned")]
    Unsigned,
}

/// Counters of refused frames, by reason, and of pull-backs of our clock.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct RefusalCounts {
    /// Bad signatures.
    pub bad_signature: u64,
    /// Replays.
    pub replay: u64,
    /// Stale new streams.
    pub stale_stream: u64,
    /// Timestamps from the future.
    pub future: u64,
    /// Unsigned frames whose message must be signed.
    pub unsigned: u64,
    /// Times our timestamp was pulled back to the trusted clock plus [`FUTURE_SLACK`] (not a
    /// refusal: not in [`total`](Self::total)).
    pub pulled_back: u64,
}

impl RefusalCounts {
    /// All refusals.
    pub fn total(&self) -> u64 {
        self.bad_signature + self.replay + self.stale_stream + self.future + self.unsigned
    }

    fn count(&mut self, r: Refusal) {
        let c = match r {
            Refusal::BadSignature => &mut self.bad_signature,
            Refusal::Replay => &mut self.replay,
            Refusal::StaleStream => &mut self.stale_stream,
            Refusal::Future => &mut self.future,
            Refusal::Unsigned => &mut self.unsigned,
        };
        *c += 1;
    }
}

/// Our timestamp was too far ahead of the boat's trusted clock and was pulled back.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct PullBack {
    /// The timestamp before.
    pub from: u64,
    /// The timestamp after: the clock plus [`FUTURE_SLACK`].
    pub to: u64,
}

impl std::fmt::Display for PullBack {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let ahead_s = (self.from - self.to + FUTURE_SLACK) / UNITS_PER_SECOND;
        write!(
            f,
            "signing timestamp {} was {ahead_s} s ahead of the boat's clock: pulled back to {}",
            self.from, self.to
        )
    }
}

/// What [`Signing::check`] found in an accepted frame.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Verdict {
    /// Correctly signed and fresh.
    Signed,
    /// Unsigned, a read-only message allowed by the policy.
    UnsignedReadOnly,
}

/// The signature of the bytes `signed_part` (frame start to timestamp included).
pub fn signature(key: &SigningKey, signed_part: &[u8]) -> [u8; 6] {
    let mut h = Sha256::new();
    h.update(key.bytes());
    h.update(signed_part);
    let digest = h.finalize();
    let mut out = [0u8; 6];
    out.copy_from_slice(&digest[..6]);
    out
}

/// The boat's clock as a signing timestamp, and whether it is trusted.
#[derive(Debug, Clone, Copy)]
struct Clock {
    ts: u64,
    trusted: bool,
}

/// Signing state of one link: our clock, the streams seen, the refusal counters.
pub struct Signing {
    config: SigningConfig,
    timestamp: u64,
    streams: HashMap<(u8, u8, u8), u64>,
    store: Box<dyn TimestampStore>,
    persisted: Option<u64>,
    last_persist: Option<Duration>,
    persist_soon: bool,
    persist_failing: bool,
    start_pull_back: Option<PullBack>,
    refusals: RefusalCounts,
}

impl std::fmt::Debug for Signing {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Signing")
            .field("link_id", &self.config.link_id)
            .field("timestamp", &self.timestamp)
            .field("streams", &self.streams.len())
            .field("refusals", &self.refusals)
            .finish_non_exhaustive()
    }
}

impl Signing {
    /// Starts signing: loads the stored timestamp and resumes at `max(stored, clock)`, pulled
    /// back to clock + [`FUTURE_SLACK`] when the clock is trusted and the stored value is further
    /// ahead (see [`start_pull_back`](Self::start_pull_back)). `unix_now` is the system clock as
    /// the duration since the Unix epoch.
    pub fn new(
        config: SigningConfig,
        mut store: Box<dyn TimestampStore>,
        unix_now: Duration,
    ) -> io::Result<Self> {
        let stored = store.load()?;
        let mut s = Self {
            config,
            timestamp: stored.unwrap_or(0).min(MAX_TIMESTAMP),
            streams: HashMap::new(),
            store,
            persisted: stored,
            last_persist: None,
            persist_soon: false,
            persist_failing: false,
            start_pull_back: None,
            refusals: RefusalCounts::default(),
        };
        let clock = s.clock(unix_now);
        s.start_pull_back = s.tick(clock);
        Ok(s)
    }

    /// Our clock: the last timestamp used or accepted.
    pub fn timestamp(&self) -> u64 {
        self.timestamp
    }

    /// The link id we sign with.
    pub fn link_id(&self) -> u8 {
        self.config.link_id
    }

    /// The boat's clock this link signs by.
    pub fn boat_clock(&self) -> &BoatClock {
        &self.config.clock
    }

    /// Refusal counters.
    pub fn refusals(&self) -> RefusalCounts {
        self.refusals
    }

    /// The pull-back made at start, when the stored timestamp was too far ahead of the trusted
    /// clock (for the owner to log and tell the ground).
    pub fn start_pull_back(&self) -> Option<PullBack> {
        self.start_pull_back
    }

    fn clock(&self, unix_now: Duration) -> Clock {
        let r = self.config.clock.read(unix_now);
        Clock {
            ts: timestamp_from_unix(r.unix),
            trusted: r.trusted,
        }
    }

    /// Brings our timestamp to the clock: pulled back when too far ahead of a trusted one, then
    /// never below it.
    fn tick(&mut self, clock: Clock) -> Option<PullBack> {
        let limit = clock.ts.saturating_add(FUTURE_SLACK).min(MAX_TIMESTAMP);
        let pulled = (clock.trusted && self.timestamp > limit).then(|| {
            let p = PullBack {
                from: self.timestamp,
                to: limit,
            };
            self.timestamp = limit;
            self.refusals.pulled_back += 1;
            self.persist_soon = true;
            p
        });
        self.timestamp = self.timestamp.max(clock.ts);
        pulled
    }

    /// Signs a frame: `unsigned_part` is the frame from its start byte to its checksum (with the
    /// signed flag already set). Returns the link id, timestamp and signature to append.
    pub fn sign(&mut self, unix_now: Duration, unsigned_part: &[u8]) -> (u8, u64, [u8; 6]) {
        let clock = self.clock(unix_now);
        self.tick(clock);
        self.timestamp = (self.timestamp + 1).max(clock.ts).min(MAX_TIMESTAMP);
        let ts = self.timestamp;
        let link_id = self.config.link_id;
        let mut h = Sha256::new();
        h.update(self.config.key.bytes());
        h.update(unsigned_part);
        h.update([link_id]);
        h.update(&ts.to_le_bytes()[..6]);
        let digest = h.finalize();
        let mut sig = [0u8; 6];
        sig.copy_from_slice(&digest[..6]);
        (link_id, ts, sig)
    }

    /// Checks an incoming frame against the key and the policy; a refusal is counted.
    pub fn check(&mut self, frame: &Frame, unix_now: Duration) -> Result<Verdict, Refusal> {
        let clock = self.clock(unix_now);
        self.tick(clock);
        let verdict = self.verdict(frame, clock);
        if let Err(r) = verdict {
            self.refusals.count(r);
        }
        verdict
    }

    fn verdict(&mut self, frame: &Frame, clock: Clock) -> Result<Verdict, Refusal> {
        let (Some(sig), Some(part)) = (frame.signature, frame.signed_part()) else {
            return if self.config.allow_unsigned_read_only
                && UNSIGNED_READ_ONLY.contains(&frame.msgid)
            {
                Ok(Verdict::UnsignedReadOnly)
            } else {
                Err(Refusal::Unsigned)
            };
        };
        let expected = signature(&self.config.key, part);
        let diff = expected
            .iter()
            .zip(sig.value.iter())
            .fold(0u8, |acc, (a, b)| acc | (a ^ b));
        if diff != 0 {
            return Err(Refusal::BadSignature);
        }
        if clock.trusted && sig.timestamp > clock.ts.saturating_add(FUTURE_SLACK) {
            return Err(Refusal::Future);
        }
        let stream = (frame.header.sysid, frame.header.compid, sig.link_id);
        match self.streams.get(&stream) {
            Some(&last) if sig.timestamp <= last => return Err(Refusal::Replay),
            Some(_) => {}
            None if sig.timestamp.saturating_add(NEW_STREAM_WINDOW) < self.timestamp => {
                return Err(Refusal::StaleStream);
            }
            None => {}
        }
        self.streams.insert(stream, sig.timestamp);
        self.timestamp = self.timestamp.max(sig.timestamp);
        let interval = PERSIST_INTERVAL.as_secs() * UNITS_PER_SECOND;
        if self.timestamp > self.persisted.unwrap_or(0).saturating_add(interval) {
            self.persist_soon = true;
        }
        Ok(Verdict::Signed)
    }

    /// Persists the timestamp when it changed and [`PERSIST_INTERVAL`] has passed since the
    /// last time (`now` on any monotonic clock), or at once after a big step forward or a
    /// pull-back (unless the last write failed: then once per interval). Returns whether it
    /// wrote.
    pub fn maybe_persist(&mut self, now: Duration) -> io::Result<bool> {
        let due = (self.persist_soon && !self.persist_failing)
            || self
                .last_persist
                .is_none_or(|t| now.saturating_sub(t) >= PERSIST_INTERVAL);
        if !due || self.persisted == Some(self.timestamp) {
            return Ok(false);
        }
        // A failed write is tried again at the next interval, not at every poll.
        self.last_persist = Some(now);
        self.persist_soon = false;
        let written = self.persist();
        self.persist_failing = written.is_err();
        written.map(|()| true)
    }

    /// Persists the timestamp now (at shutdown): the value used or seen last, which never goes
    /// back but by a pull-back.
    pub fn persist(&mut self) -> io::Result<()> {
        let ts = self.timestamp;
        self.store.store(ts)?;
        self.persisted = Some(ts);
        self.persist_soon = false;
        Ok(())
    }
}
