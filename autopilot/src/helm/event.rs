//! What the helm reports: attempts started, succeeded, failed or abandoned.

use sailing::Tack;
use serde::{Deserialize, Serialize};

/// Why an attempt ended without being recorded.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum AbandonReason {
    /// The navigation gave a different order.
    NewOrder,
    /// A human took control.
    Manual,
    /// The helm's parameters changed during the attempt: the boat finishes the change of tack
    /// under the new values, and nothing of that order is recorded.
    Reconfigured,
}

/// A success credited to the attempt cut just before it (see `Helm`'s credit after a cut).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Credit {
    /// The cut procedure's name.
    pub procedure: &'static str,
    /// Its initial position.
    pub index: usize,
    /// The time recorded for it: the cut attempt's seconds plus this one's.
    pub duration: f64,
}

/// One event of the helm, stamped with the step's time.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "event", rename_all = "snake_case")]
pub enum HelmEvent {
    /// An attempt of a procedure started.
    AttemptStarted {
        /// Time of the step, s.
        time: f64,
        /// Procedure name.
        procedure: &'static str,
        /// Its initial position in the configured list.
        index: usize,
        /// The tack sought.
        to: Tack,
        /// 1 for the first attempt of this order, 2 for the first fallback, ...
        attempt: u32,
    },
    /// The attempt brought the boat onto the new tack before the timeout.
    AttemptSucceeded {
        /// Time of the step, s.
        time: f64,
        /// Procedure name.
        procedure: &'static str,
        /// Its initial position.
        index: usize,
        /// Seconds from the attempt's start (the time recorded, unless `credit` says
        /// otherwise).
        duration: f64,
        /// Credit after a cut: `Some` when this success came so soon after taking over from
        /// a cut attempt that had crossed head to wind that the strategy recorded the pair as
        /// one success of the cut procedure, and nothing for this one.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        credit: Option<Credit>,
    },
    /// The attempt timed out (or the strategy gave it up, the boat in irons); the next
    /// procedure starts. The paper's selector records 1.5 x timeout.
    AttemptFailed {
        /// Time of the step, s.
        time: f64,
        /// Procedure name.
        procedure: &'static str,
        /// Its initial position.
        index: usize,
        /// Seconds the attempt ran.
        duration: f64,
        /// The time the strategy recorded for it (paper: 1.5 x timeout; adaptive: the time
        /// it ran, as a censored observation).
        recorded: f64,
        /// The strategy gave it up before the timeout: stalled in irons or fallen back onto
        /// the old tack.
        in_irons: bool,
    },
    /// The attempt was cut off; nothing was recorded.
    AttemptAbandoned {
        /// Time of the step, s.
        time: f64,
        /// Procedure name.
        procedure: &'static str,
        /// Its initial position.
        index: usize,
        /// Seconds the attempt ran.
        elapsed: f64,
        /// Why.
        reason: AbandonReason,
    },
    /// The change of tack ordered is done.
    TackCompleted {
        /// Time of the step, s.
        time: f64,
        /// The tack reached.
        to: Tack,
        /// Seconds from the order to completion, fallbacks included.
        duration: f64,
        /// Attempts made, the successful one included.
        attempts: u32,
    },
}

/// How many events a step holds without allocating; a step reports at most five (an
/// attempt abandoned by a reconfiguration, one cut by a new order, the new attempt started,
/// and a success with the completion), so the heap is never used in practice.
pub const INLINE_EVENTS: usize = 8;

/// Filler of the unused inline places (never seen: only `len` places are read).
const UNUSED: HelmEvent = HelmEvent::TackCompleted {
    time: 0.0,
    to: Tack::Port,
    duration: 0.0,
    attempts: 0,
};

/// The events of one step: a list held inline up to [`INLINE_EVENTS`], so that the control
/// step allocates nothing; more (never in practice) move to the heap, none is lost. Reads as a
/// slice of [`HelmEvent`].
#[derive(Clone)]
pub struct HelmEvents(Store);

#[derive(Clone)]
#[allow(
    clippy::large_enum_variant,
    reason = "inline on purpose: the step allocates nothing"
)]
enum Store {
    Inline {
        items: [HelmEvent; INLINE_EVENTS],
        len: usize,
    },
    Heap(Vec<HelmEvent>),
}

impl Default for HelmEvents {
    fn default() -> Self {
        Self(Store::Inline {
            items: [UNUSED; INLINE_EVENTS],
            len: 0,
        })
    }
}

impl HelmEvents {
    /// No event.
    pub fn new() -> Self {
        Self::default()
    }

    /// Adds an event at the end.
    pub fn push(&mut self, e: HelmEvent) {
        match &mut self.0 {
            Store::Inline { items, len } if *len < INLINE_EVENTS => {
                items[*len] = e;
                *len += 1;
            }
            Store::Inline { items, .. } => {
                let mut v = items.to_vec();
                v.push(e);
                self.0 = Store::Heap(v);
            }
            Store::Heap(v) => v.push(e),
        }
    }

    /// The events, in order.
    pub fn as_slice(&self) -> &[HelmEvent] {
        match &self.0 {
            Store::Inline { items, len } => &items[..*len],
            Store::Heap(v) => v,
        }
    }
}

impl std::ops::Deref for HelmEvents {
    type Target = [HelmEvent];
    fn deref(&self) -> &[HelmEvent] {
        self.as_slice()
    }
}

impl std::fmt::Debug for HelmEvents {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_list().entries(self.as_slice()).finish()
    }
}

impl PartialEq for HelmEvents {
    fn eq(&self, other: &Self) -> bool {
        self.as_slice() == other.as_slice()
    }
}

impl PartialEq<Vec<HelmEvent>> for HelmEvents {
    fn eq(&self, other: &Vec<HelmEvent>) -> bool {
        self.as_slice() == other.as_slice()
    }
}

impl<'a> IntoIterator for &'a HelmEvents {
    type Item = &'a HelmEvent;
    type IntoIter = std::slice::Iter<'a, HelmEvent>;
    fn into_iter(self) -> Self::IntoIter {
        self.as_slice().iter()
    }
}

impl IntoIterator for HelmEvents {
    type Item = HelmEvent;
    type IntoIter = std::iter::Take<std::vec::IntoIter<HelmEvent>>;
    /// By value (tests and logs; the control step reads the slice): moves the events out.
    fn into_iter(self) -> Self::IntoIter {
        match self.0 {
            Store::Inline { items, len } => Vec::from(items).into_iter().take(len),
            Store::Heap(v) => {
                let n = v.len();
                v.into_iter().take(n)
            }
        }
    }
}

impl FromIterator<HelmEvent> for HelmEvents {
    fn from_iter<I: IntoIterator<Item = HelmEvent>>(iter: I) -> Self {
        let mut events = Self::new();
        for e in iter {
            events.push(e);
        }
        events
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn started(attempt: u32) -> HelmEvent {
        HelmEvent::AttemptStarted {
            time: 1.0,
            procedure: "BasicTack",
            index: 0,
            to: Tack::Starboard,
            attempt,
        }
    }

    #[test]
    fn events_stay_in_order_inline_and_beyond() {
        let mut e = HelmEvents::new();
        assert!(e.is_empty());
        for k in 1..=INLINE_EVENTS as u32 + 3 {
            e.push(started(k));
            assert_eq!(e.len(), k as usize);
        }
        let want: Vec<HelmEvent> = (1..=INLINE_EVENTS as u32 + 3).map(started).collect();
        assert_eq!(e, want);
        assert_eq!(e.clone().into_iter().collect::<Vec<_>>(), want);
        let few: HelmEvents = want[..2].iter().cloned().collect();
        assert_eq!(few.into_iter().count(), 2);
        assert_eq!(format!("{:?}", HelmEvents::new()), "[]");
    }
}
