//! InIronsRecovery: a tack that knows what to do when the boat stalls head to wind.
//!
//! A boat "in irons" has lost its way with the bow near the wind: the rudder has no flow and
//! full helm does nothing. The procedure tacks as BasicTack until [`InIronsDetector`] sees the
//! stall (or starts in it, when the selector hands over a stalled attempt), then:
//! 1. **luff and drift**: the sheet fully eased so the sail stops driving, the rudder reversed
//!    (a boat drifting astern steers backwards), until the bow falls off one side;
//! 2. **bear away**: on the new side, hold a reaching wind angle on the new tack until the
//!    completion window is reached; fallen back onto the old side (or no fall-off within the
//!    luff time), bear away through downwind, that is complete by a jibe, sheet eased.

use super::{Demand, ManoeuvreState, Steer, TackProcedure, jibe_rudder, tack_rudder};
use crate::helm::stall::{InIronsDetector, new_side_angle};
use sailing::Tack;
use serde::{Deserialize, Serialize};

/// When a boat counts as in irons, and how the recovery sails out of it.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct InIronsParams {
    /// Speed below which the boat has lost its way, m/s (0.15), when the speed at the order
    /// is not known (see `speed_fraction`).
    pub speed_mps: f64,
    /// Below this fraction of the boat's speed when the change of tack was ordered, the boat
    /// has lost its way (0.25): a drift that means in irons in a breeze is a light-air tack's
    /// normal pace.
    pub speed_fraction: f64,
    /// The apparent wind within this angle of the bow, degrees (50).
    pub awa_deg: f64,
    /// Both must hold this long, seconds (2).
    pub dwell_s: f64,
    /// Not before this many seconds into an attempt (the boat slows in every tack), s (3).
    pub min_elapsed_s: f64,
    /// Fallen back: after the bow came within 15 degrees of the wind, the apparent wind
    /// again this far on the old side, degrees (30).
    pub fall_back_deg: f64,
    /// Longest luff waiting for the bow to fall off, s (6).
    pub luff_s: f64,
    /// Apparent wind angle held on the new tack while bearing away, degrees (75).
    pub bear_away_deg: f64,
    /// Sheet offset of the luff (1: fully eased).
    pub luff_sheet_offset: f64,
    /// Sheet offset of the jibe that completes from the old side (0.2, as BasicJibe).
    pub jibe_sheet_offset: f64,
}

impl Default for InIronsParams {
    fn default() -> Self {
        Self {
            speed_mps: 0.15,
            speed_fraction: 0.25,
            awa_deg: 50.0,
            dwell_s: 2.0,
            min_elapsed_s: 3.0,
            fall_back_deg: 30.0,
            luff_s: 6.0,
            bear_away_deg: 75.0,
            luff_sheet_offset: 1.0,
            jibe_sheet_offset: 0.2,
        }
    }
}

#[derive(Debug, Clone, Copy, PartialEq)]
enum Phase {
    Tacking,
    Luffing { since: f64 },
    BearingAway,
    Jibing,
}

/// A tack that recovers from irons: see the module documentation.
#[derive(Debug, Clone, Copy)]
pub struct InIronsRecovery {
    params: InIronsParams,
    detector: InIronsDetector,
    phase: Phase,
    first_step: bool,
}

impl InIronsRecovery {
    /// The name in configuration files.
    pub const NAME: &'static str = "InIronsRecovery";

    /// A recovery with these thresholds and angles.
    pub fn new(params: InIronsParams) -> Self {
        Self {
            params,
            detector: InIronsDetector::new(params),
            phase: Phase::Tacking,
            first_step: true,
        }
    }

    /// Whether the procedure is past its tack and recovering (for tests and telemetry).
    pub fn recovering(&self) -> bool {
        self.phase != Phase::Tacking
    }
}

impl TackProcedure for InIronsRecovery {
    fn name(&self) -> &'static str {
        Self::NAME
    }

    fn begin(&mut self, _to: Tack) {
        self.detector.reset();
        self.phase = Phase::Tacking;
        self.first_step = true;
    }

    fn step(&mut self, state: &ManoeuvreState) -> Demand {
        let side = new_side_angle(state);
        if self.first_step {
            self.first_step = false;
            // Handed a boat already stalled: recover at once.
            if self.detector.looks_stalled(state) {
                self.phase = Phase::Luffing {
                    since: state.elapsed,
                };
            }
        }
        if self.phase == Phase::Tacking && self.detector.update(state) {
            self.phase = Phase::Luffing {
                since: state.elapsed,
            };
        }
        if self.phase == Phase::BearingAway && self.detector.update(state) {
            // Stalled again (it fell back while gathering way): luff and drift once more.
            self.phase = Phase::Luffing {
                since: state.elapsed,
            };
        }
        if let Phase::Luffing { since } = self.phase {
            if side >= self.params.awa_deg.min(self.params.bear_away_deg) * 0.7 {
                // The bow fell off onto the new side: sail out of it on the new tack.
                self.phase = Phase::BearingAway;
            } else if -side >= self.params.awa_deg || state.elapsed - since >= self.params.luff_s {
                // Fallen back onto the old tack, or stuck: bear away through downwind.
                self.phase = Phase::Jibing;
            }
        }
        match self.phase {
            Phase::Tacking => Demand {
                steer: Steer::Rudder(tack_rudder(state.to)),
                sheet_offset: 0.0,
            },
            Phase::Luffing { .. } => Demand {
                // Drifting astern the rudder works backwards: reversed, it turns the bow the
                // way the tack wanted.
                steer: Steer::Rudder(jibe_rudder(state.to)),
                sheet_offset: self.params.luff_sheet_offset,
            },
            Phase::BearingAway if state.speed < self.params.speed_mps => Demand {
                // Still drifting: rudder centred (it may be going astern), sail trimmed so
                // that it gathers way on the new tack.
                steer: Steer::Rudder(0.0),
                sheet_offset: 0.0,
            },
            Phase::BearingAway => Demand {
                steer: Steer::WindAngle(state.to.sign() * self.params.bear_away_deg),
                sheet_offset: 0.0,
            },
            Phase::Jibing => Demand {
                steer: Steer::Rudder(jibe_rudder(state.to)),
                sheet_offset: self.params.jibe_sheet_offset,
            },
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    use crate::helm::procedure::port_step as state;

    #[test]
    fn tacks_then_luffs_then_jibes_from_the_old_side() {
        let mut p = InIronsRecovery::new(InIronsParams::default());
        p.begin(Tack::Port);
        // Port tack sought: the new side is negative. Sailing, it tacks.
        let d = p.step(&state(0.0, 40.0, 0.6));
        assert_eq!(d.steer, Steer::Rudder(tack_rudder(Tack::Port)));
        // Stalled at 40 deg on the old side for 2.5 s: luff, rudder reversed, sheet out.
        for i in 0..=25 {
            p.step(&state(4.0 + 0.1 * f64::from(i), 40.0, 0.1));
        }
        let d = p.step(&state(6.6, 40.0, 0.1));
        assert_eq!(d.steer, Steer::Rudder(jibe_rudder(Tack::Port)));
        assert_eq!(d.sheet_offset, 1.0);
        // The bow falls off on the old side: jibe.
        let d = p.step(&state(8.0, 60.0, 0.1));
        assert_eq!(d.steer, Steer::Rudder(jibe_rudder(Tack::Port)));
        assert_eq!(d.sheet_offset, 0.2);
        assert!(p.recovering());
    }

    #[test]
    fn handed_a_stalled_boat_it_recovers_onto_the_new_side() {
        let mut p = InIronsRecovery::new(InIronsParams::default());
        p.begin(Tack::Port);
        let d = p.step(&state(0.0, -5.0, 0.05));
        assert_eq!(d.sheet_offset, 1.0);
        // The bow falls off onto the new (port) side: reach on the new tack.
        let d = p.step(&state(2.0, -40.0, 0.1));
        assert_eq!(d.steer, Steer::Rudder(0.0));
        assert_eq!(d.sheet_offset, 0.0);
        // Under way again: bear away to a reach on the new tack.
        let d = p.step(&state(3.0, -45.0, 0.4));
        assert_eq!(d.steer, Steer::WindAngle(-75.0));
    }
}
