//! SeaTack: a tack that reads the sea, from the boat's own motion.
//!
//! In a chop a tack stops head to wind: heading into the waves the boat meets their added
//! resistance, and full rudder is a brake besides. SeaTack does what a dinghy sailor does:
//! 1. **foot** on the old tack a little wider than close hauled (`foot_angle_deg`, sheet
//!    from the table), so the boat carries speed into the turn, watching its speed over
//!    ground rise and fall with the waves;
//! 2. **pick the moment**: after `foot_min_s`, when the IMU gives the wave under the hull
//!    ([`ManoeuvreState::wave`], from its pitch and heave), the turn starts at the phase of
//!    the encounter `turn_phase_deg` to `turn_phase_deg + phase_window_deg` (45-135 deg:
//!    just past a crest, the bow pitching down, the next crest furthest off); without it (no
//!    IMU, flat water) on the first step after a speed crest (the boat surged on a wave and
//!    now runs into the flat behind it) when that crest is at least the mean speed seen while
//!    footing; after `foot_max_s` at the latest;
//! 3. **turn progressively**: the rudder starts at `rudder_start` of the limit and reaches
//!    full over `ramp_s`, so the turn begins with the boat's way rather than stopping it,
//!    and holds until the completion window. (Handing over to the heading controller once
//!    through head to wind was tried and is slower: its gentler rudder lets the waves stop
//!    the bow short of close hauled.)
//!
//! It reads nothing the helm does not have: the speed, the apparent wind angle, the time and
//! the IMU's pitch and heave.
//!
//! Measured (README, "SeaTack"): the phase makes SeaTack a little quicker than the speed's
//! timing (2-3 % per order), not quick enough to beat SeaJibe in chop, nor to help aging
//! when it is carried: the waves' added resistance that stops a tack head to wind is the
//! sea's mean, whatever the phase the turn starts at.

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
    /// The encounter phase the turn starts from when the IMU gives the waves, degrees
    /// ([`super::WaveReading::phase_deg`]: 0 on a crest, 90 half way down its back).
    pub turn_phase_deg: f64,
    /// How far past `turn_phase_deg` the phase may be and the turn still start, degrees;
    /// 0 times the turn by the speed alone, as before the IMU gave the waves.
    pub phase_window_deg: f64,
    /// The turn starts by the phase only where the wave under the hull is at least this
    /// large, in deviations ([`super::WaveReading::envelope`]); 0: any.
    pub min_envelope: f64,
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
            turn_phase_deg: 45.0,
            phase_window_deg: 90.0,
            min_envelope: 0.0,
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

    /// Whether the waves say the turn may start now: the IMU's phase within
    /// `phase_window_deg` past `turn_phase_deg`, the wave at least `min_envelope`. False
    /// when the waves are unknown or the timing by phase is off.
    fn at_turn_phase(&self, state: &ManoeuvreState) -> bool {
        let p = &self.params;
        if p.phase_window_deg <= 0.0 || !state.wave.is_known() {
            return false;
        }
        let past = sailing::wrap_360(state.wave.phase_deg() - p.turn_phase_deg);
        past <= p.phase_window_deg && state.wave.envelope() >= p.min_envelope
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
        if state.elapsed >= p.foot_min_s && self.at_turn_phase(state) {
            return Phase::Turning {
                since: state.elapsed,
            };
        }
        let v = state.speed;
        if !v.is_finite() || v == *last {
            // No new reading (the GPS is slower than the helm).
            return phase;
        }
        let by_waves = p.phase_window_deg > 0.0 && state.wave.is_known();
        let crest =
            !by_waves && *rising && v < *last && *count > 0 && *last >= *sum / f64::from(*count);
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
    use crate::helm::procedure::{WaveReading, port_step};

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

    /// A step with the wave under the hull at `phase` degrees of the encounter (0: a crest),
    /// its envelope `size` deviations.
    fn on_wave(elapsed: f64, phase: f64, size: f64) -> ManoeuvreState {
        let r = phase.to_radians();
        ManoeuvreState {
            wave: WaveReading {
                elevation: size * r.cos(),
                slope: -size * r.sin(),
            },
            ..at(elapsed, 55.0, 0.8)
        }
    }

    #[test]
    fn with_the_waves_known_it_turns_just_past_a_crest() {
        let mut t = SeaTack::new(SeaTackParams::default());
        t.begin(Tack::Port);
        // Before foot_min_s, even at the right phase: footing.
        assert_eq!(turning(&t.step(&on_wave(0.0, 60.0, 1.4))), None);
        assert_eq!(turning(&t.step(&on_wave(0.4, 90.0, 1.4))), None);
        // Climbing the next wave, in the trough, on the crest: footing on (a speed crest does
        // not count when the waves are known).
        for (e, phase, v) in [(0.5, 200.0, 0.9), (0.6, 300.0, 0.7), (0.7, 20.0, 0.6)] {
            let s = ManoeuvreState {
                speed: v,
                ..on_wave(e, phase, 1.4)
            };
            assert_eq!(turning(&t.step(&s)), None, "at {phase} deg");
        }
        // Just past the crest, the bow pitching down: the turn starts, at half rudder.
        let first = turning(&t.step(&on_wave(0.8, 60.0, 1.4))).expect("turning");
        assert!((first - 0.5).abs() < 1e-9, "{first}");
    }

    #[test]
    fn the_phase_window_and_the_least_wave_are_parameters() {
        let p = SeaTackParams {
            turn_phase_deg: 300.0,
            phase_window_deg: 90.0,
            min_envelope: 1.0,
            ..SeaTackParams::default()
        };
        let mut t = SeaTack::new(p);
        t.begin(Tack::Port);
        // The window wraps through 0: 300..30 deg. Outside it, or in a lull, footing.
        for (e, phase, size) in [(0.5, 60.0, 1.4), (0.6, 290.0, 1.4), (0.7, 10.0, 0.5)] {
            assert_eq!(
                turning(&t.step(&on_wave(e, phase, size))),
                None,
                "{phase} {size}"
            );
        }
        assert!(turning(&t.step(&on_wave(0.8, 10.0, 1.4))).is_some());
        // A window of 0 times the turn by the speed only: the longest foot on a steady speed.
        let mut off = SeaTack::new(SeaTackParams {
            phase_window_deg: 0.0,
            ..SeaTackParams::default()
        });
        off.begin(Tack::Port);
        for i in 5..20 {
            let e = 0.1 * f64::from(i);
            assert_eq!(turning(&off.step(&on_wave(e, 60.0, 1.4))), None, "{e}");
        }
        assert!(turning(&off.step(&on_wave(2.0, 60.0, 1.4))).is_some());
    }

    #[test]
    fn never_at_the_phase_it_turns_after_the_longest_foot() {
        let mut t = SeaTack::new(SeaTackParams::default());
        t.begin(Tack::Port);
        for i in 0..20 {
            let e = 0.1 * f64::from(i);
            assert_eq!(turning(&t.step(&on_wave(e, 250.0, 1.4))), None, "{e}");
        }
        assert!(turning(&t.step(&on_wave(2.0, 250.0, 1.4))).is_some());
    }
}
