//! SeaJibe: a jibe that carries its way through the turn, the procedure that wins in chop.
//!
//! What limits a change of tack in a chop, in the simulator's physics (`drivers::sim::hull`):
//! - **A tack** coasts through the 70 deg either side of head to wind where the sail gives no
//!   drive, against the luffing sail's drag, the windage, and the waves' added resistance,
//!   largest heading into them (in 0.2 m of chop about 0.2 N, as much as the hull's own
//!   resistance at close-hauled speed): from 0.8 m/s the boat stops head to wind before the
//!   bow is through, whatever the rudder does (a rudder held at its best angle of attack
//!   instead of full fails the same way: measured, 0.9-2.6x the jibe's time).
//! - **A jibe** never loses its drive, so it always gets round; what makes it slow is the
//!   speed it sheds on the way, because the turn rate goes with the flow at the rudder. Two
//!   things shed it: the sail eased 0.2 beyond the table (BasicJibe), which luffs it as the
//!   boat bears away, and full rudder, which stalls the foil (its angle of attack swings from
//!   0 to 25 deg with the waves' orbital flow at the rudder): stalled, its drag is several
//!   times the hull's, a brake, and its lift no more than at the stall angle.
//!
//! SeaJibe keeps the sail drawing (the table's trim while it bears away,
//! `sheet_offset_after` once past dead downwind) and holds the rudder near its best angle of
//! attack instead of full: the flow meets the rudder at about `atan(lever x turn rate /
//! speed)` when the bow swings, so the rudder is set at that angle plus `rudder_lead_deg`
//! (at least `min_rudder_deg`, at most the helm's limit), the turn rate measured from the
//! compass. The boat keeps its speed, the rudder its grip, and the apparent wind comes
//! forward sooner on the new side (the completion window reads the apparent angle).
//! Three guards, each from a failure seen on tuning days:
//! - in a breeze (a start faster than `strong_speed`, near hull speed) the sheet is eased
//!   `strong_sheet_offset`: the heeled, drawing sail's weather helm fights the bear-away;
//! - past dead downwind a turn faster than `max_rate_after_deg_s` gives up most of the lead,
//!   so the bow does not swing through the new course into irons once the heading
//!   controller takes over (in 6-7 m/s it came round at 80-90 deg/s and stopped, blown
//!   astern, for 40 s);
//! - a bow that turned less than `stuck_turn_deg` the way of the jibe in the last
//!   `stuck_check_s`, or a start slower than `speed_floor` (a boat stopped in irons after a
//!   missed tack, or blown astern, where a rudder works backwards), gets BasicJibe's full lock
//!   and eased sheet until it turns again: sheeted in, a stopped boat's sail holds its bow in
//!   the wind (aging's fallback jibe timed out so, 20-30 s).
//!
//! It reads what the helm has: heading, speed, apparent wind angle and time. The helm's
//! input carries no rate of turn (the IMU's is not passed to the helm), so it differentiates
//! the compass. It does not read the wave phase the IMU's pitch and heave give
//! ([`ManoeuvreState::wave`]).

use super::{Demand, ManoeuvreState, Steer, TackProcedure, jibe_rudder};
use sailing::{Tack, wrap_180};
use serde::{Deserialize, Serialize};

/// SeaJibe's parameters (tuned on generated days only: `light-chop`, `strong-gusty` and
/// `swell` of day seeds 2 to 4 and 6, seeds 1000-1007; never the evaluation's day seed 101
/// nor its seeds 1-100, nor the shipped scenarios).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SeaJibeParams {
    /// Rudder angle beyond the flow's angle at the rudder, deg (16).
    pub rudder_lead_deg: f64,
    /// Distance from the turning point to the rudder used for the flow's angle, m (0.4).
    pub rudder_lever_m: f64,
    /// Least rudder, deg (20): what the turn starts with, before the bow swings.
    pub min_rudder_deg: f64,
    /// Sheet offset from the sail table while bearing away (0: the sail keeps drawing).
    pub sheet_offset: f64,
    /// Sheet offset once past dead downwind, luffing to the new course (-0.1: a little
    /// harder than the table).
    pub sheet_offset_after: f64,
    /// The speed the flow's angle is computed with at least, m/s (0.2), so that a boat all
    /// but stopped gets full rudder, not a division by zero.
    pub speed_floor: f64,
    /// Time constant of the turn rate's low-pass filter, s (0.15).
    pub rate_time_constant_s: f64,
    /// The bow is checked every this many seconds (1): when it turned less than
    /// `stuck_turn_deg` the way of the jibe since the last check, the rudder goes to full lock
    /// until a check sees the turn again.
    pub stuck_check_s: f64,
    /// The least turn between two checks, deg (15).
    pub stuck_turn_deg: f64,
    /// Past dead downwind, the turn rate above which the rudder's lead drops to
    /// `lead_over_deg`, deg/s (70): the bow reaches the new course without so much swing that
    /// the heading controller overshoots it into irons (seen in 6-7 m/s).
    pub max_rate_after_deg_s: f64,
    /// The rudder's lead when turning faster than that, deg (8).
    pub lead_over_deg: f64,
    /// The speed at the start above which the boat is near its hull speed, in a breeze that
    /// heels it, m/s (1.0).
    pub strong_speed: f64,
    /// Sheet offset bearing away from that speed (0.1): eased a little, the heeled sail's
    /// weather helm does not fight the bear-away.
    pub strong_sheet_offset: f64,
}

impl Default for SeaJibeParams {
    fn default() -> Self {
        Self {
            rudder_lead_deg: 16.0,
            rudder_lever_m: 0.4,
            min_rudder_deg: 20.0,
            sheet_offset: 0.0,
            sheet_offset_after: -0.1,
            speed_floor: 0.2,
            rate_time_constant_s: 0.15,
            stuck_check_s: 1.0,
            stuck_turn_deg: 15.0,
            max_rate_after_deg_s: 70.0,
            lead_over_deg: 8.0,
            strong_speed: 1.0,
            strong_sheet_offset: 0.1,
        }
    }
}

/// A jibe that carries its way: see the module documentation.
#[derive(Debug, Clone, Copy)]
pub struct SeaJibe {
    params: SeaJibeParams,
    /// BasicJibe's sheet offset, used with its full lock while the bow is stuck.
    sheet_out_offset: f64,
    /// The last step's time into the attempt and heading.
    last: Option<(f64, f64)>,
    /// Filtered turn rate, deg/s, positive to starboard.
    rate: f64,
    /// Past dead downwind: the apparent wind more than 90 deg on the new side.
    past_downwind: bool,
    /// Degrees turned the way of the jibe since the start.
    turned: f64,
    /// The last check: its time into the attempt and `turned` then.
    check: (f64, f64),
    /// The last check saw the bow stuck: full lock.
    stuck: bool,
    /// The speed at the attempt's first step.
    entry: Option<f64>,
}

impl SeaJibe {
    /// The name in configuration files.
    pub const NAME: &'static str = "SeaJibe";

    /// A SeaJibe with these parameters; `sheet_out_offset` is BasicJibe's (the procedures'
    /// sheet-out offset), what it eases while the bow is stuck.
    pub fn new(params: SeaJibeParams, sheet_out_offset: f64) -> Self {
        Self {
            params,
            sheet_out_offset,
            last: None,
            rate: 0.0,
            past_downwind: false,
            turned: 0.0,
            check: (0.0, 0.0),
            stuck: false,
            entry: None,
        }
    }

    /// Updates the turn rate from this step's heading.
    fn measure_rate(&mut self, state: &ManoeuvreState) {
        if !(state.heading.is_finite() && state.elapsed.is_finite()) {
            return;
        }
        if let Some((t, h)) = self.last {
            let dt = state.elapsed - t;
            if dt <= 0.0 {
                return;
            }
            let change = wrap_180(state.heading - h);
            self.turned += change * jibe_rudder(state.to);
            let rate = change / dt;
            let a = (dt / self.params.rate_time_constant_s.max(1e-3)).min(1.0);
            self.rate += a * (rate - self.rate);
        }
        self.last = Some((state.elapsed, state.heading));
        let (at, turned) = self.check;
        if state.elapsed - at >= self.params.stuck_check_s {
            self.stuck = self.turned - turned < self.params.stuck_turn_deg;
            self.check = (state.elapsed, self.turned);
        }
    }

    /// The rudder angle, deg, unsigned: the flow's angle at the rudder plus the lead.
    fn rudder_deg(&self, state: &ManoeuvreState) -> f64 {
        let p = &self.params;
        // The turn's rate in the jibe's direction, rad/s; turning the wrong way counts as none.
        let rate = (self.rate * jibe_rudder(state.to)).max(0.0).to_radians();
        let speed = if state.speed.is_finite() {
            state.speed.max(p.speed_floor)
        } else {
            p.speed_floor
        };
        let flow = (p.rudder_lever_m * rate).atan2(speed).to_degrees();
        if self.past_downwind && rate.to_degrees() > p.max_rate_after_deg_s {
            return flow + p.lead_over_deg;
        }
        (flow + p.rudder_lead_deg).max(p.min_rudder_deg)
    }
}

impl TackProcedure for SeaJibe {
    fn name(&self) -> &'static str {
        Self::NAME
    }

    fn begin(&mut self, _to: Tack) {
        *self = Self::new(self.params, self.sheet_out_offset);
    }

    fn step(&mut self, state: &ManoeuvreState) -> Demand {
        self.measure_rate(state);
        if self.entry.is_none() && state.speed.is_finite() {
            self.entry = Some(state.speed);
            // From a boat all but stopped (after a tack missed stays): BasicJibe at once.
            self.stuck = state.speed < self.params.speed_floor;
        }
        if wrap_180(state.apparent_wind_angle) * state.to.sign() > 90.0 {
            self.past_downwind = true;
        }
        let steer = if self.stuck {
            // The bow does not come round (the boat all but stopped, or blown astern, where
            // the rudder works backwards): BasicJibe's full lock.
            Steer::Rudder(jibe_rudder(state.to))
        } else {
            // The helm clamps it to its rudder limit.
            Steer::RudderDeg(self.rudder_deg(state) * jibe_rudder(state.to))
        };
        Demand {
            steer,
            sheet_offset: if self.stuck {
                // Eased, the sail's weather helm lets a stopped bow fall off the wind.
                self.sheet_out_offset
            } else if self.past_downwind {
                self.params.sheet_offset_after
            } else if self.entry.unwrap_or(0.0) > self.params.strong_speed {
                self.params.strong_sheet_offset
            } else {
                self.params.sheet_offset
            },
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::helm::procedure::{port_step, steps};

    /// The rudder in degrees, full lock (a fraction of 1) as `f64::INFINITY`, signed.
    fn rudder(d: &Demand) -> f64 {
        match d.steer {
            Steer::RudderDeg(deg) => deg,
            Steer::Rudder(f) if f.abs() == 1.0 => f * f64::INFINITY,
            other => panic!("not a rudder angle: {other:?}"),
        }
    }

    /// A step towards port (in a jibe from starboard tack the bow turns to port, the heading
    /// going down) turning at `rate` deg/s.
    fn turning(elapsed: f64, rate: f64, awa: f64, speed: f64) -> ManoeuvreState {
        ManoeuvreState {
            heading: sailing::wrap_360(100.0 - rate * elapsed),
            ..port_step(elapsed, awa, speed)
        }
    }

    /// The unsigned rudder after 2 s at this rate and speed, the apparent wind at `awa`.
    fn settled(rate: f64, speed: f64, awa: f64) -> f64 {
        let mut j = SeaJibe::new(SeaJibeParams::default(), 0.2);
        j.begin(Tack::Port);
        let mut last = 0.0;
        for e in steps(0.0, 2.0) {
            last = rudder(&j.step(&turning(e, rate, awa, speed))).abs();
        }
        last
    }

    #[test]
    fn starts_with_the_least_rudder_away_from_the_wind() {
        let mut j = SeaJibe::new(SeaJibeParams::default(), 0.2);
        // Towards port from starboard tack: away from the wind over starboard, the bow to port.
        j.begin(Tack::Port);
        let d = j.step(&port_step(0.0, 45.0, 0.8));
        assert_eq!(rudder(&d), 20.0 * jibe_rudder(Tack::Port));
        let mut j = SeaJibe::new(SeaJibeParams::default(), 0.2);
        j.begin(Tack::Starboard);
        let d = j.step(&ManoeuvreState {
            to: Tack::Starboard,
            ..port_step(0.0, -45.0, 0.8)
        });
        assert_eq!(rudder(&d), 20.0 * jibe_rudder(Tack::Starboard));
    }

    #[test]
    fn the_rudder_follows_the_flow_at_the_rudder_not_full_lock() {
        // 20 deg/s at 0.5 m/s: the flow meets the rudder at atan(0.4 x 0.349 / 0.5) = 15.6
        // deg, so 31.6 deg of rudder.
        let expected = (0.4 * 20f64.to_radians()).atan2(0.5).to_degrees() + 16.0;
        let got = settled(20.0, 0.5, 100.0);
        assert!((got - expected).abs() < 0.5, "{got} against {expected}");
        // Slower through the water, the same turn meets the rudder wider: more rudder.
        assert!(settled(20.0, 0.3, 100.0) > got + 5.0);
        // All but stopped yet turning fast: the speed floor keeps it finite (and large); the
        // helm clamps it.
        let slow = settled(40.0, 0.2, 100.0);
        assert!(slow.is_finite() && slow > 40.0, "{slow}");
    }

    #[test]
    fn from_a_stopped_boat_it_is_basic_jibe_until_the_bow_turns() {
        let mut j = SeaJibe::new(SeaJibeParams::default(), 0.2);
        j.begin(Tack::Port);
        // In irons after a missed tack, 0.05 m/s: full lock and the sheet eased at once.
        let d = j.step(&turning(0.0, 0.0, 25.0, 0.05));
        assert_eq!(rudder(&d), -f64::INFINITY);
        assert_eq!(d.sheet_offset, 0.2);
        // The bow falls off at 30 deg/s: the first check lets go, the sail drawing again.
        let mut last = Demand {
            steer: Steer::Rudder(0.0),
            sheet_offset: f64::NAN,
        };
        for e in steps(0.1, 1.2) {
            last = j.step(&turning(e, 30.0, 60.0, 0.3));
        }
        assert!(rudder(&last).is_finite(), "{last:?}");
        assert_eq!(last.sheet_offset, 0.0);
    }

    #[test]
    fn a_bow_that_does_not_come_round_gets_full_lock_until_it_turns() {
        // Turning 1 deg/s, or the wrong way: full lock after the first check.
        assert_eq!(settled(1.0, 0.8, 100.0), f64::INFINITY);
        assert_eq!(settled(-30.0, 0.5, 100.0), f64::INFINITY);
        let mut j = SeaJibe::new(SeaJibeParams::default(), 0.2);
        j.begin(Tack::Port);
        for e in steps(0.0, 0.9) {
            assert!(
                rudder(&j.step(&turning(e, 0.0, 60.0, 0.3))).is_finite(),
                "{e}"
            );
        }
        assert_eq!(
            rudder(&j.step(&turning(1.0, 0.0, 60.0, 0.3))),
            -f64::INFINITY,
            "towards port"
        );
        // The bow comes round (from heading 100 at 30 deg/s): the next check lets go.
        let mut last = 0.0;
        for e in steps(1.1, 2.2) {
            last = rudder(&j.step(&ManoeuvreState {
                heading: 100.0 - 30.0 * (e - 1.0),
                ..port_step(e, 80.0, 0.4)
            }));
        }
        assert!(last.is_finite() && last < 0.0, "{last}");
    }

    #[test]
    fn past_dead_downwind_a_fast_swing_gives_up_its_lead() {
        let flow = |rate: f64, speed: f64| (0.4 * rate.to_radians()).atan2(speed).to_degrees();
        // On the new side (port: negative angles), 80 deg/s: only 8 deg beyond the flow.
        let got = settled(80.0, 1.2, -150.0);
        assert!((got - (flow(80.0, 1.2) + 8.0)).abs() < 0.5, "{got}");
        // 50 deg/s: the whole lead.
        let got = settled(50.0, 1.2, -150.0);
        assert!((got - (flow(50.0, 1.2) + 16.0)).abs() < 0.5, "{got}");
        // Before dead downwind it never gives it up.
        let got = settled(80.0, 1.2, 150.0);
        assert!((got - (flow(80.0, 1.2) + 16.0)).abs() < 0.5, "{got}");
    }

    #[test]
    fn keeps_the_sail_drawing_then_trims_harder_past_dead_downwind() {
        let mut j = SeaJibe::new(SeaJibeParams::default(), 0.2);
        j.begin(Tack::Port);
        // Bearing away at 40 deg/s on starboard tack (positive angles): the table's trim.
        for (e, awa) in [(0.0, 45.0), (1.0, 120.0), (2.0, 179.0)] {
            assert_eq!(
                j.step(&turning(e, 40.0, awa, 0.6)).sheet_offset,
                0.0,
                "{awa}"
            );
        }
        // Through dead downwind onto port (negative angles): a little harder, kept so.
        for (e, awa) in [(2.5, -170.0), (3.0, -130.0), (3.5, -85.0)] {
            assert_eq!(
                j.step(&turning(e, 40.0, awa, 0.6)).sheet_offset,
                -0.1,
                "{awa}"
            );
        }
        // A new attempt starts over, its turn rate forgotten.
        j.begin(Tack::Port);
        let d = j.step(&port_step(0.0, 45.0, 0.6));
        assert_eq!(d.sheet_offset, 0.0);
        assert_eq!(rudder(&d).abs(), 20.0);
    }

    #[test]
    fn in_a_breeze_it_eases_the_sheet_a_little_to_bear_away() {
        let mut j = SeaJibe::new(SeaJibeParams::default(), 0.2);
        j.begin(Tack::Port);
        // Started at 1.2 m/s, near hull speed: eased 0.1, whatever the speed later.
        for (e, awa, v) in [(0.0, 45.0, 1.2), (1.0, 120.0, 0.9)] {
            assert_eq!(j.step(&turning(e, 40.0, awa, v)).sheet_offset, 0.1, "{awa}");
        }
        assert_eq!(j.step(&turning(2.0, 40.0, -150.0, 1.1)).sheet_offset, -0.1);
    }

    #[test]
    fn a_reading_that_is_not_a_number_changes_nothing() {
        let mut j = SeaJibe::new(SeaJibeParams::default(), 0.2);
        j.begin(Tack::Port);
        j.step(&turning(0.0, 20.0, 100.0, 0.5));
        let d = j.step(&ManoeuvreState {
            heading: f64::NAN,
            speed: f64::NAN,
            ..turning(0.1, 20.0, 100.0, 0.5)
        });
        assert!(rudder(&d).is_finite());
        let d = j.step(&turning(0.2, 20.0, 100.0, 0.5));
        assert!(rudder(&d).is_finite());
    }
}
