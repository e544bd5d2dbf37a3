//! The boat's own clock, as signing sees it: the system clock, corrected by an external time
//! reference (GPS time on the boat) once the owner has one, and whether it can be trusted.
//!
//! - With a reference (the owner called [`BoatClock::set_reference`]), the boat's time is the
//!   system clock plus the offset last measured against the reference: trusted.
//! - Without one, the system clock is trusted when it is not before
//!   [`PLAUSIBLE_CLOCK_FLOOR_UNIX_S`] (2025-01-01): a Raspberry Pi without a real-time clock,
//!   network or GPS starts in 1970 and is not trusted.
//! - An untrusted clock is still a lower bound of our signing timestamp; only a trusted one is
//!   used to refuse timestamps from the future and to pull a stored timestamp back.

use std::sync::{Arc, Mutex};
use std::time::Duration;

/// The earliest system clock taken for real time: 2025-01-01 00:00 UTC, as seconds since the
/// Unix epoch. Earlier, the clock is a board that never learnt the date.
pub const PLAUSIBLE_CLOCK_FLOOR_UNIX_S: u64 = 1_735_689_600;

/// The boat's time at one moment, and whether it is trusted.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ClockReading {
    /// Time since the Unix epoch.
    pub unix: Duration,
    /// Whether the time comes from the reference or from a plausible system clock.
    pub trusted: bool,
}

#[derive(Debug, Default)]
struct ClockState {
    /// Reference minus system clock, microseconds.
    offset_us: Option<i128>,
}

/// A handle on the boat's clock, shared between the link's signing and its owner (who hands
/// it the reference time, e.g. GPS time at each fix). Clones share the same clock.
#[derive(Debug, Clone)]
pub struct BoatClock {
    state: Arc<Mutex<ClockState>>,
    floor: Duration,
}

impl Default for BoatClock {
    fn default() -> Self {
        Self::new()
    }
}

impl PartialEq for BoatClock {
    /// Two handles are equal when they are the same clock.
    fn eq(&self, other: &Self) -> bool {
        Arc::ptr_eq(&self.state, &other.state) && self.floor == other.floor
    }
}

impl BoatClock {
    /// A clock with no reference yet, trusting a system clock from 2025 on.
    pub fn new() -> Self {
        Self::with_floor(Duration::from_secs(PLAUSIBLE_CLOCK_FLOOR_UNIX_S))
    }

    /// A clock trusting a system clock from `floor` (since the Unix epoch) on.
    pub fn with_floor(floor: Duration) -> Self {
        Self {
            state: Arc::default(),
            floor,
        }
    }

    /// Records that the reference said `reference_unix` when the system clock said
    /// `system_unix` (both since the Unix epoch): from now on the boat's time follows it.
    pub fn set_reference(&self, reference_unix: Duration, system_unix: Duration) {
        let offset = reference_unix.as_micros() as i128 - system_unix.as_micros() as i128;
        self.lock().offset_us = Some(offset);
    }

    /// Whether a reference time was given.
    pub fn has_reference(&self) -> bool {
        self.lock().offset_us.is_some()
    }

    /// The boat's time when the system clock says `system_unix`.
    pub fn read(&self, system_unix: Duration) -> ClockReading {
        match self.lock().offset_us {
            Some(offset) => {
                let us = (system_unix.as_micros() as i128 + offset).max(0);
                let us = u64::try_from(us).unwrap_or(u64::MAX);
                ClockReading {
                    unix: Duration::from_micros(us),
                    trusted: true,
                }
            }
            None => ClockReading {
                unix: system_unix,
                trusted: system_unix >= self.floor,
            },
        }
    }

    fn lock(&self) -> std::sync::MutexGuard<'_, ClockState> {
        self.state.lock().unwrap_or_else(|p| p.into_inner())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const S: Duration = Duration::from_secs(1);

    #[test]
    fn system_clock_is_trusted_from_the_floor() {
        let c = BoatClock::new();
        let r = c.read(Duration::from_secs(PLAUSIBLE_CLOCK_FLOOR_UNIX_S));
        assert!(r.trusted);
        let r = c.read(Duration::from_secs(PLAUSIBLE_CLOCK_FLOOR_UNIX_S) - S);
        assert!(!r.trusted);
        assert_eq!(
            r.unix,
            Duration::from_secs(PLAUSIBLE_CLOCK_FLOOR_UNIX_S) - S
        );
        assert!(!c.read(Duration::from_secs(30)).trusted, "a Pi in 1970");
    }

    #[test]
    fn a_reference_corrects_and_is_trusted_either_way() {
        let c = BoatClock::new();
        let shared = c.clone();
        assert_eq!(c, shared);
        assert_ne!(c, BoatClock::new());
        // The Pi says 1970 + 10 s; GPS says 2030: the offset follows the system clock.
        let gps = Duration::from_secs(1_900_000_000);
        shared.set_reference(gps, 10 * S);
        assert!(c.has_reference());
        assert_eq!(
            c.read(70 * S),
            ClockReading {
                unix: gps + 60 * S,
                trusted: true
            }
        );
        // A system clock ahead of the reference is corrected back.
        shared.set_reference(gps, gps + 3600 * S);
        assert_eq!(c.read(gps + 3601 * S).unix, gps + S);
    }
}
