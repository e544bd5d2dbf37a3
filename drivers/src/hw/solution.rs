//! One navigation solution of the receiver: the fix the boat uses, with the epoch's UTC time
//! and how good the position is, whichever source (UBX NAV-PVT or NMEA) it came from.

use super::nmea::{Date, UtcTime};
use crate::boat::GpsFix;

/// The user equivalent range error assumed to turn an NMEA HDOP into a horizontal accuracy,
/// m (a u-blox M8's typical figure: HDOP 1 is about 5 m).
pub const UERE_M: f64 = 5.0;

/// Where a solution came from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SolutionSource {
    /// UBX NAV-PVT, the receiver's own solution in one message.
    NavPvt,
    /// NMEA sentences of one epoch, joined by their UTC time.
    Nmea,
}

/// A fix and what is known about it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Solution {
    /// The fix (its `time` is the host time the epoch arrived).
    pub fix: GpsFix,
    /// The epoch's UTC time of day, when the receiver gave it.
    pub utc: Option<UtcTime>,
    /// The epoch's UTC date, when known.
    pub date: Option<Date>,
    /// Estimated horizontal accuracy, m (NAV-PVT's hAcc, or HDOP times [`UERE_M`]).
    pub accuracy_m: Option<f64>,
    /// Where it came from.
    pub source: SolutionSource,
}

impl Solution {
    /// The poorest accuracy a position may have and still be trusted as the reference of the
    /// jump filter, m (HDOP 4).
    pub const POOR_ACCURACY_M: f64 = 20.0;

    /// Whether this fix is too poor to be trusted as a reference: fewer than 4 satellites
    /// reported, or an accuracy worse than [`Solution::POOR_ACCURACY_M`].
    pub fn is_poor(&self) -> bool {
        let few = self.fix.satellites > 0 && self.fix.satellites < 4;
        few || self.accuracy_m.is_some_and(|a| a > Self::POOR_ACCURACY_M)
    }
}
