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
