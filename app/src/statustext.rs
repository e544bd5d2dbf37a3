//! Joins the STATUSTEXT chunks of one long message back into one line.
//!
//! MAVLink 2 splits a text longer than the 50-byte field into chunks that share a non-zero `id`
//! and count up in `chunk_seq` from 0; the last chunk is the first that does not fill the field.
//! The boat does exactly this (`link::telemetry::status_text`: 50-byte chunks cut on character
//! boundaries, anywhere in a word, so they are joined without a space). A message of `id` 0 is
//! whole. A message whose chunks all fill the field (its length a multiple of 50) has no short
//! chunk to end it: it is shown when the next message comes or after [`JOIN_TIMEOUT`]. A chunk
//! lost in between is shown as `…` where it was missing.

use std::time::Duration;

use crate::state::Level;

/// How long a started message waits for its next chunk before it is shown as it is.
pub const JOIN_TIMEOUT: Duration = Duration::from_secs(2);

/// The mark put where chunks are missing.
pub const MISSING: &str = "…";

/// One STATUSTEXT as received.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Chunk<'a> {
    /// The message id (0: not chunked).
    pub id: u16,
    /// The chunk's number within its message, from 0.
    pub seq: u8,
    /// Its severity.
    pub level: Level,
    /// Its text (without the field's trailing NULs).
    pub text: &'a str,
    /// The text fills the field: more chunks may follow.
    pub full: bool,
}

#[derive(Debug, Clone, PartialEq, Eq)]
struct Pending {
    id: u16,
    next_seq: u8,
    level: Level,
    text: String,
    since: Duration,
}

/// The message being joined.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct Joiner {
    pending: Option<Pending>,
}

impl Joiner {
    /// Takes a chunk received at `now`; returns the messages now whole, oldest first.
    pub fn push(&mut self, now: Duration, c: Chunk<'_>) -> Vec<(Level, String)> {
        let mut out = Vec::new();
        if let Some(mut p) = self.pending.take() {
            if c.id != 0 && p.id == c.id && c.seq >= p.next_seq {
                // The same message: the next chunk, or a later one after a loss.
                if c.seq > p.next_seq {
                    p.text.push_str(MISSING);
                }
                self.pending = Some(p);
            } else {
                // Another message: the unfinished one is shown as it came.
                out.push((p.level, p.text));
            }
        }
        if c.id == 0 {
            out.push((c.level, c.text.to_owned()));
            return out;
        }
        let p = self.pending.get_or_insert_with(|| Pending {
            id: c.id,
            next_seq: 0,
            level: c.level,
            text: if c.seq == 0 {
                String::new()
            } else {
                MISSING.to_owned()
            },
            since: now,
        });
        p.text.push_str(c.text);
        p.next_seq = c.seq.saturating_add(1);
        p.since = now;
        if !c.full {
            out.extend(self.pending.take().map(|p| (p.level, p.text)));
        }
        out
    }

    /// The message waiting since before `now - JOIN_TIMEOUT`, taken out to be shown.
    pub fn flush_stale(&mut self, now: Duration) -> Option<(Level, String)> {
        let stale = self
            .pending
            .as_ref()
            .is_some_and(|p| now.saturating_sub(p.since) >= JOIN_TIMEOUT);
        if stale {
            self.pending.take().map(|p| (p.level, p.text))
        } else {
            None
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use link::dialect::generated::MavMessage;
    use link::telemetry::{Severity, status_text};

    /// What the console logs of the boat's own STATUSTEXTs for `text`.
    fn joined(texts: &[&str]) -> Vec<String> {
        let mut j = Joiner::default();
        let mut out = Vec::new();
        for (n, text) in texts.iter().enumerate() {
            for m in status_text(Severity::Warning, text, n as u16 + 7) {
                let link::Message::Common(c) = m else {
                    panic!("STATUSTEXT is a common message")
                };
                let MavMessage::STATUSTEXT(t) = *c else {
                    panic!("STATUSTEXT")
                };
                let s = t.text.to_str().expect("utf-8");
                let chunk = Chunk {
                    id: t.id,
                    seq: t.chunk_seq,
                    level: Level::Warning,
                    text: s,
                    full: s.len() >= t.text.len(),
                };
                out.extend(j.push(Duration::ZERO, chunk).into_iter().map(|(_, t)| t));
            }
        }
        out.extend(j.flush_stale(JOIN_TIMEOUT).map(|(_, t)| t));
        out
    }

    #[test]
    fn the_boats_chunks_are_joined_mid_word() {
        let long = "statistics: /var/lib/windward/selector.json could not be saved \
                    (No space left on device); the last good state is kept";
        assert!(long.len() > 100);
        assert_eq!(joined(&[long, "short one"]), vec![long, "short one"]);
    }

    #[test]
    fn a_multiple_of_fifty_waits_for_the_next_message_or_the_timeout() {
        let exact = "x".repeat(100);
        assert_eq!(joined(&[&exact]), vec![exact.clone()]);
        assert_eq!(joined(&[&exact, "next"]), vec![exact, "next".into()]);
        let mut j = Joiner::default();
        let c = Chunk {
            id: 3,
            seq: 0,
            level: Level::Info,
            text: &"y".repeat(50),
            full: true,
        };
        assert!(j.push(Duration::ZERO, c).is_empty());
        assert_eq!(j.flush_stale(Duration::from_millis(1999)), None);
        assert!(j.flush_stale(JOIN_TIMEOUT).is_some());
    }

    #[test]
    fn a_lost_chunk_is_marked() {
        let mut j = Joiner::default();
        let full = "a".repeat(50);
        let chunk = |seq, text: &'static str, full| Chunk {
            id: 9,
            seq,
            level: Level::Error,
            text,
            full,
        };
        let first: &'static str = Box::leak(full.into_boxed_str());
        assert!(j.push(Duration::ZERO, chunk(0, first, true)).is_empty());
        let out = j.push(Duration::ZERO, chunk(2, "end", false));
        assert_eq!(out, vec![(Level::Error, format!("{first}{MISSING}end"))]);
        let out = j.push(Duration::ZERO, chunk(1, "tail", false));
        assert_eq!(out, vec![(Level::Error, format!("{MISSING}tail"))]);
    }
}
