//! SeaTack: a tack that reads the sea, from the boat's own motion.
//!
//! In a chop a tack stops head to wind: heading into the waves the boat meets their added
//! resistance, and full rudder is a brake besides. SeaTack does what a dinghy sailor does:
//! 1. **foot** on the old tack a little wider than close hauled (`foot_angle_deg`, sheet
//!    from the table), so the boat carries speed into the turn, watching its speed over
//!    ground rise and fall with the waves;
//! 2. **pick the moment**: after `foot_min_s`, the turn starts on the first step after a
//!    speed crest (the boat surged on a wave and now runs into the flat behind it) when that
//!    crest is at least the mean speed seen while footing; after `foot_max_s` at the latest;
//! 3. **turn progressively**: the rudder starts at `rudder_start` of the limit and reaches
//!    full over `ramp_s`, so the turn begins with the boat's way rather than stopping it,
//!    and holds until the completion window. (Handing over to the heading controller once
//!    through head to wind was tried and is slower: its gentler rudder lets the waves stop
//!    the bow short of close hauled.)
//!
//! It reads nothing the helm does not have: the speed, the apparent wind angle and the time.

use super::{Demand, ManoeuvreState, Steer, TackProcedure, tack_rudder};
use sailing::Tack;
use serde::{Deserialize, Serialize};

/// SeaTack's parameters.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SeaTackParams {
    /// Apparent wind angle held while footing, degrees (55).
    pub foot_angle_deg: f64,
    /// Shortest footing before the turn may start, s (0.5).
    pub foot_min_s: f64,
    /// Longest footing: the turn starts then whatever the waves, s (2).
    pub foot_max_s: f64,
    /// Rudder at the start of the turn, a fraction of the limit (0.5).
    pub rudder_start: f64,
    /// Seconds from `rudder_start` to full rudder (1).
    pub ramp_s: f64,
}

impl Default for SeaTackParams {
    /// Tuned on generated chop days (2.5 m/s with 0.15 m waves, 1.6 m/s with 0.2 m), never on
    /// the shipped scenarios.
    fn default() -> Self {
        Self {
            foot_angle_deg: 55.0,
            foot_min_s: 0.5,
            foot_max_s: 2.0,
            rudder_start: 0.5,
            ramp_s: 1.0,
        }
    }
}

#[derive(Debug, Clone, Copy, PartialEq)]
enum Phase {
    /// Footing, with what it saw of the speed: its sum and count (the mean), the last
    /// distinct reading and whether the one before it was lower (the speed was rising).
    Footing {
        sum: f64,
        count: u32,
        last: f64,
        rising: bool,
    },
    /// Turning since this many seconds into the attempt.
    Turning { since: f64 },
}

/// A tack that reads the sea: see the module documentation.
#[derive(Debug, Clone, Copy)]
pub struct SeaTack {
    params: SeaTackParams,
    phase: Phase,
}

const FOOTING: Phase = Phase::Footing {
    sum: 0.0,
    count: 0,
    last: f64::NAN,
    rising: false,
};

impl SeaTack {
    /// The name in configuration files.
    pub const NAME: &'static str = "SeaTack";

    /// A SeaTack with these parameters.
    pub fn new(params: SeaTackParams) -> Self {
        Self {
            params,
            phase: FOOTING,
        }
    }

    /// The next phase from footing, given this step.
    fn foot(&self, state: &ManoeuvreState, mut phase: Phase) -> Phase {
        let Phase::Footing {
            sum,
            count,
            last,
            rising,
        } = &mut phase
        else {
            return phase;
        };
        let p = &self.params;
        if state.elapsed >= p.foot_max_s {
            return Phase::Turning {
                since: state.elapsed,
            };
        }
        let v = state.speed;
        if !v.is_finite() || v == *last {
            // No new reading (the GPS is slower than the helm).
            return phase;
        }
        let crest = *rising && v < *last && *count > 0 && *last >= *sum / f64::from(*count);
        *rising = last.is_finite() && v > *last;
        *last = v;
        *sum += v;
        *count += 1;
        if crest && state.elapsed >= p.foot_min_s {
            return Phase::Turning {
                since: state.elapsed,
            };
        }
        phase
    }
}

impl TackProcedure for SeaTack {
    fn name(&self) -> &'static str {
        Self::NAME
    }

    fn begin(&mut self, _to: Tack) {
        self.phase = FOOTING;
    }

    fn step(&mut self, state: &ManoeuvreState) -> Demand {
        let p = self.params;
        if matches!(self.phase, Phase::Footing { .. }) {
            self.phase = self.foot(state, self.phase);
        }
        let steer = match self.phase {
            // Still on the old tack: its wind angles have the opposite sign of the new one's.
            Phase::Footing { .. } => {
                Steer::WindAngle(state.to.opposite().sign() * p.foot_angle_deg)
            }
            Phase::Turning { since } => {
                let ramp = if p.ramp_s > 0.0 {
                    ((state.elapsed - since) / p.ramp_s).clamp(0.0, 1.0)
                } else {
                    1.0
                };
                let fraction = p.rudder_start + (1.0 - p.rudder_start) * ramp;
                Steer::Rudder(fraction.clamp(0.0, 1.0) * tack_rudder(state.to))
            }
        };
        Demand {
            steer,
            sheet_offset: 0.0,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::helm::procedure::port_step;

    fn at(elapsed: f64, awa: f64, speed: f64) -> ManoeuvreState {
        port_step(elapsed, awa, speed)
    }

    fn turning(d: &Demand) -> Option<f64> {
        match d.steer {
            Steer::Rudder(f) => Some(f),
            Steer::WindAngle(_) | Steer::RudderDeg(_) => None,
        }
    }

    #[test]
    fn foots_then_turns_after_a_speed_crest_with_a_progressive_rudder() {
        let mut t = SeaTack::new(SeaTackParams::default());
        t.begin(Tack::Port);
        // Footing on starboard tack (wind over starboard, positive angles): wider than close
        // hauled.
        let d = t.step(&at(0.0, 45.0, 0.60));
        assert_eq!(d.steer, Steer::WindAngle(55.0));
        // The speed rises and falls with the waves: a crest before foot_min_s does not count.
        for (e, v) in [
            (0.1, 0.70),
            (0.2, 0.70),
            (0.3, 0.65),
            (0.4, 0.60),
            (0.5, 0.63),
        ] {
            assert_eq!(turning(&t.step(&at(e, 50.0, v))), None, "at {e} s");
        }
        // A crest lower than the mean seen is not the one.
        for (e, v) in [(0.6, 0.62), (0.7, 0.61)] {
            assert_eq!(turning(&t.step(&at(e, 50.0, v))), None, "at {e} s");
        }
        assert_eq!(turning(&t.step(&at(0.8, 52.0, 0.72))), None);
        // Past the crest (0.72 then 0.68), the turn starts, at half rudder towards port.
        let first = turning(&t.step(&at(0.9, 53.0, 0.68))).expect("turning");
        assert!((first - 0.5).abs() < 1e-9, "{first}");
        // Full rudder 1 s later, and held through the wind.
        let later = turning(&t.step(&at(1.4, 30.0, 0.6))).expect("turning");
        assert!(later > first && later < 1.0, "{later}");
        assert_eq!(turning(&t.step(&at(1.9, 10.0, 0.5))), Some(1.0));
        assert_eq!(turning(&t.step(&at(2.5, -30.0, 0.4))), Some(1.0));
    }

    #[test]
    fn flat_water_turns_after_the_longest_foot() {
        let mut t = SeaTack::new(SeaTackParams::default());
        t.begin(Tack::Port);
        for i in 0..20 {
            let e = 0.1 * f64::from(i);
            assert_eq!(turning(&t.step(&at(e, 55.0, 0.8))), None, "at {e} s");
        }
        assert!(turning(&t.step(&at(2.0, 55.0, 0.8))).is_some());
        // A new attempt foots again.
        t.begin(Tack::Port);
        assert_eq!(turning(&t.step(&at(0.0, 55.0, 0.8))), None);
    }
}
