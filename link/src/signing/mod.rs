//! MAVLink 2 message signing (facts §3): signing what we send, checking what we receive, and the
//! policy of what an unsigned frame may still do.
//!
//! - signature = first 6 bytes of SHA-256(key || header || payload || crc || link id ||
//!   timestamp), over the frame from its start byte; not an HMAC.
//! - Incoming, per (sysid, compid, link id) stream the timestamp must rise: a repeat or an older
//!   one is a replay. A stream not seen before is accepted only if its timestamp is not more
//!   than one minute behind our clock (a timestamp ahead of it is accepted and moves our clock
//!   forward, as the spec says, for a boat without a real-time clock).
//! - Outgoing, the timestamp is `max(last + 1, now)`; it is persisted about once a minute and at
//!   shutdown, and after a restart resumes one persistence interval past the stored value, so it
//!   never goes back even after a crash.
//! - With a key, a frame that is unsigned is refused unless its message is read-only (see
//!   [`UNSIGNED_READ_ONLY`]) and [`SigningConfig::allow_unsigned_read_only`] is set.

mod key;
mod timestamp;

use std::collections::HashMap;
use std::io;
use std::time::Duration;

use sha2::{Digest, Sha256};

use crate::frame::Frame;
pub use key::{KeyError, SigningKey};
pub use timestamp::{
    EPOCH_2015_UNIX_S, FileTimestampStore, MAX_TIMESTAMP, MemoryTimestampStore, TimestampStore,
    UNITS_PER_SECOND, timestamp_from_unix,
};

/// How far behind our clock a new stream's first timestamp may be: one minute.
pub const NEW_STREAM_WINDOW: u64 = 60 * UNITS_PER_SECOND;
/// How often the timestamp is persisted.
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
}

impl SigningConfig {
    /// Settings with `key`, link id 0, unsigned read-only messages allowed.
    pub fn new(key: SigningKey) -> Self {
        Self {
            key,
            link_id: 0,
            allow_unsigned_read_only: true,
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
    /// Unsigned, and its message must be signed.
    #[error("unsigned")]
    Unsigned,
}

/// Counters of refused frames, by reason.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct RefusalCounts {
    /// Bad signatures.
    pub bad_signature: u64,
    /// Replays.
    pub replay: u64,
    /// Stale new streams.
    pub stale_stream: u64,
    /// Unsigned frames whose message must be signed.
    pub unsigned: u64,
}

impl RefusalCounts {
    /// All refusals.
    pub fn total(&self) -> u64 {
        self.bad_signature + self.replay + self.stale_stream + self.unsigned
    }

    fn count(&mut self, r: Refusal) {
        let c = match r {
            Refusal::BadSignature => &mut self.bad_signature,
            Refusal::Replay => &mut self.replay,
            Refusal::StaleStream => &mut self.stale_stream,
            Refusal::Unsigned => &mut self.unsigned,
        };
        *c += 1;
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

/// Signing state of one link: our clock, the streams seen, the refusal counters.
pub struct Signing {
    config: SigningConfig,
    timestamp: u64,
    streams: HashMap<(u8, u8, u8), u64>,
    store: Box<dyn TimestampStore>,
    persisted: Option<u64>,
    last_persist: Option<Duration>,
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
    /// Starts signing: loads the stored timestamp and resumes past it (never going back).
    /// `unix_now` is the wall clock as the duration since the Unix epoch.
    pub fn new(
        config: SigningConfig,
        mut store: Box<dyn TimestampStore>,
        unix_now: Duration,
    ) -> io::Result<Self> {
        let stored = store.load()?;
        let resume = stored.map_or(0, |t| {
            t.saturating_add(PERSIST_INTERVAL.as_secs() * UNITS_PER_SECOND)
        });
        let timestamp = timestamp_from_unix(unix_now).max(resume).min(MAX_TIMESTAMP);
        Ok(Self {
            config,
            timestamp,
            streams: HashMap::new(),
            store,
            persisted: stored,
            last_persist: None,
            refusals: RefusalCounts::default(),
        })
    }

    /// Our clock: the last timestamp used or accepted.
    pub fn timestamp(&self) -> u64 {
        self.timestamp
    }

    /// The link id we sign with.
    pub fn link_id(&self) -> u8 {
        self.config.link_id
    }

    /// Refusal counters.
    pub fn refusals(&self) -> RefusalCounts {
        self.refusals
    }

    fn tick(&mut self, unix_now: Duration) {
        self.timestamp = self.timestamp.max(timestamp_from_unix(unix_now));
    }

    /// Signs a frame: `unsigned_part` is the frame from its start byte to its checksum (with the
    /// signed flag already set). Returns the link id, timestamp and signature to append.
    pub fn sign(&mut self, unix_now: Duration, unsigned_part: &[u8]) -> (u8, u64, [u8; 6]) {
        let now = timestamp_from_unix(unix_now);
        self.timestamp = (self.timestamp + 1).max(now).min(MAX_TIMESTAMP);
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
        self.tick(unix_now);
        let verdict = self.verdict(frame);
        if let Err(r) = verdict {
            self.refusals.count(r);
        }
        verdict
    }

    fn verdict(&mut self, frame: &Frame) -> Result<Verdict, Refusal> {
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
        Ok(Verdict::Signed)
    }

    /// Persists the timestamp when [`PERSIST_INTERVAL`] has passed since the last time
    /// (`now` on any monotonic clock). Returns whether it wrote.
    pub fn maybe_persist(&mut self, now: Duration) -> io::Result<bool> {
        if self
            .last_persist
            .is_some_and(|t| now.saturating_sub(t) < PERSIST_INTERVAL)
        {
            return Ok(false);
        }
        self.last_persist = Some(now);
        self.persist()?;
        Ok(true)
    }

    /// Persists the timestamp now (at shutdown). Never stores a value lower than one stored.
    pub fn persist(&mut self) -> io::Result<()> {
        let ts = self.timestamp.max(self.persisted.unwrap_or(0));
        self.store.store(ts)?;
        self.persisted = Some(ts);
        Ok(())
    }
}
