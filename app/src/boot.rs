//! Noticing that the boat restarted, from its own clock.
//!
//! The rule: the boat stamps its messages with its time since boot (`time_boot_ms` of
//! ATTITUDE, GLOBAL_POSITION_INT, WINDWARD_SAILING_STATE, WINDWARD_TACK_EVENT); when a stamp is
//! more than [`RESTART_STEP`] earlier than the latest one seen, the boat booted again. Frames
//! reordered on the way (a few milliseconds) are not a restart, and neither is a long silence
//! (the clock goes on). A sequence number that jumps is not used: a gap in the sequence is
//! also what loss looks like. Statistics that shrink are not used either: the operator's
//! reset empties them too.

use std::time::Duration;

/// How far back the boat's clock must go to be a restart.
pub const RESTART_STEP: Duration = Duration::from_secs(3);

/// A restart seen: the boat's clock before and after, ms since boot.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Restart {
    /// The latest time since boot before the restart, ms.
    pub before_ms: u32,
    /// The first time since boot after it, ms.
    pub after_ms: u32,
}

/// The boat's clock as the console follows it.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct BootWatch {
    latest_ms: Option<u32>,
    /// Restarts seen since the console started.
    pub restarts: u32,
    /// When (console time) the latest restart was seen.
    pub last_restart: Option<Duration>,
}

impl BootWatch {
    /// A boat time stamp received at `now`: the restart it reveals, if it does.
    pub fn observe(&mut self, now: Duration, time_boot_ms: u32) -> Option<Restart> {
        let step = RESTART_STEP.as_millis() as u32;
        let restart = match self.latest_ms {
            Some(latest) if time_boot_ms.saturating_add(step) < latest => Some(Restart {
                before_ms: latest,
                after_ms: time_boot_ms,
            }),
            _ => None,
        };
        if restart.is_some() {
            self.restarts += 1;
            self.last_restart = Some(now);
            self.latest_ms = Some(time_boot_ms);
        } else {
            self.latest_ms = Some(self.latest_ms.map_or(time_boot_ms, |l| l.max(time_boot_ms)));
        }
        restart
    }

    /// The boat's latest time since boot, ms.
    pub fn latest_ms(&self) -> Option<u32> {
        self.latest_ms
    }

    /// Which boot the boat is in, counted from 0 when the console started.
    pub fn boot(&self) -> u32 {
        self.restarts
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_clock_that_goes_back_is_a_restart_a_small_reorder_is_not() {
        let mut w = BootWatch::default();
        let now = Duration::ZERO;
        assert_eq!(w.observe(now, 100_000), None);
        assert_eq!(w.observe(now, 99_990), None, "reordered frame");
        assert_eq!(w.observe(now, 100_500), None);
        assert_eq!(w.observe(now, 400_000), None, "a silence is not a restart");
        let r = w.observe(Duration::from_secs(9), 1_200);
        assert_eq!(
            r,
            Some(Restart {
                before_ms: 400_000,
                after_ms: 1_200
            })
        );
        assert_eq!((w.restarts, w.boot()), (1, 1));
        assert_eq!(w.last_restart, Some(Duration::from_secs(9)));
        assert_eq!(w.observe(now, 1_300), None, "the new boot goes on");
        assert_eq!(w.latest_ms(), Some(1_300));
    }
}
