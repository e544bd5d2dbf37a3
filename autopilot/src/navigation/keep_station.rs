//! Keeping station near a mark for a while.
//!
//! A sailing boat cannot stop, so it shuttles across a circle round the mark:
//! - outside the circle (`radius`) it sails to the mark, as to_waypoint does;
//! - inside it reaches on its current tack, at `wind_angle` off the wind where it is
//!   [`UPWIND_BIAS`] of the radius upwind of the mark, higher (up to close hauled) when it is further downwind, lower (up to [`FREEST_REACH`]) when it is
//!   further upwind, [`HOLD_GAIN`] degrees per radius: every failed or slow turn and the
//!   leeway push a boat downwind, so the pattern keeps itself on the windward side;
//! - when its position [`LOOKAHEAD_S`] ahead (at its velocity over ground) comes to
//!   [`TURN_FRACTION`] of the radius heading outwards, it turns back towards the mark on the
//!   sailable heading nearest to the mark's bearing. When that heading is on the other tack,
//!   the turn goes the shorter way round: through downwind, as a heading change the
//!   navigation steers itself ([`Steer::Heading`], at most [`BEAR_AWAY_LEAD`] ahead of the
//!   bow, so that it never takes the bow through the wind), or through the wind, as a change
//!   of tack ordered to the helm when that way is shorter (the way back lies upwind). A tack
//!   begun from a reach to a heading that lies downwind is the turn that ends in irons most
//!   often, and the longest; it is never ordered. The tack for the way back is chosen once at
//!   the turn, so that a mark dead downwind does not make it hesitate between two jibes;
//! - on the way back, once within [`INNER_FRACTION`] of the radius or once past its closest
//!   approach to the mark, it reaches again on the tack it is on.
//!
//! The linger time counts from the first arrival within the radius, so the task is "keep
//! station for N seconds", however long the approach takes.
//!
//! Measured with `autopilot eval --station` (README, "Station keeping").

use sailing::{Tack, Velocity, signed_difference, wrap_360};

use super::events::{NavEvent, Target, TaskCtx, TaskStep};
use super::geo::Point;
use super::steering::{Steer, clamp_to_tack, heading_on_tack, off_wind, out_of_no_go};
use super::to_waypoint::WaypointSteering;

/// Fraction of the radius at which the boat turns back when heading outwards (its position
/// [`LOOKAHEAD_S`] ahead).
pub const TURN_FRACTION: f64 = 0.6;
/// Fraction of the radius within which the way back ends and reaching resumes.
pub const INNER_FRACTION: f64 = 0.3;
/// The turn back is decided on the position this far ahead at the velocity over ground, s:
/// a fast boat turns sooner than a drifter.
pub const LOOKAHEAD_S: f64 = 1.0;
/// Where the reaches aim to be along the wind: this fraction of the radius upwind of the mark.
pub const UPWIND_BIAS: f64 = 0.3;
/// Degrees the reaching angle changes per radius the boat is downwind (higher) or upwind
/// (lower) of where it aims to be.
pub const HOLD_GAIN: f64 = 100.0;
/// The lowest reach, degrees off the wind.
pub const FREEST_REACH: f64 = 115.0;
/// While the navigation steers a turn through downwind, the heading it asks for leads the bow
/// by at most this much, degrees (less than 180, so the heading controller turns the way the
/// turn goes).
pub const BEAR_AWAY_LEAD: f64 = 90.0;
/// The turn through downwind is done once on the new tack within this many degrees of the way
/// back.
pub const BEAR_AWAY_DONE: f64 = 20.0;
/// A turn through downwind is seen through as long as the boat is within this many radii of
/// the mark (further out the task sails to the mark again).
pub const BEAR_AWAY_RANGE: f64 = 1.5;
/// Below this speed over ground the heading stands for the course, m/s.
const MIN_COURSE_SPEED: f64 = 0.1;
/// A mark within this many degrees of dead downwind is run to on the current tack.
const DEAD_RUN_BAND: f64 = 15.0;

#[derive(Debug, Clone, Copy, PartialEq)]
enum Mode {
    /// Outside the circle: sailing to the mark.
    Approach,
    /// Inside: reaching on the tack the boat is on.
    Reach,
    /// Turned back at the edge, towards the mark on this tack.
    Return(Tack),
    /// Turning back at the edge through downwind onto this tack, steered by the heading.
    BearAway(Tack),
}

/// The keep_station task.
#[derive(Debug, Clone)]
pub struct KeepStation {
    name: String,
    mark: Point,
    radius: f64,
    linger_s: f64,
    wind_angle: f64,
    arrived_at: Option<f64>,
    mode: Mode,
    /// In [`Mode::Return`]: the boat has headed inwards since the turn.
    inbound: bool,
    steering: WaypointSteering,
}

impl KeepStation {
    /// A task to stay within `radius` metres of `mark` for `linger_s` seconds, reaching at
    /// about `wind_angle` degrees off the wind.
    pub fn new(
        name: impl Into<String>,
        mark: Point,
        radius: f64,
        linger_s: f64,
        wind_angle: f64,
    ) -> Self {
        Self {
            name: name.into(),
            mark,
            radius,
            linger_s,
            wind_angle,
            arrived_at: None,
            mode: Mode::Approach,
            inbound: false,
            steering: WaypointSteering::new(),
        }
    }

    /// Seconds kept on station so far (0 before the first arrival).
    pub fn time_on_station(&self, now_s: f64) -> f64 {
        self.arrived_at.map_or(0.0, |t| (now_s - t).max(0.0))
    }

    /// One step; done once the linger time has passed since the first arrival.
    pub fn step(&mut self, ctx: &TaskCtx<'_>, events: &mut Vec<NavEvent>) -> TaskStep {
        let target = Some(Target {
            name: self.name.clone(),
            point: self.mark,
        });
        if let Some(p) = ctx.position
            && self.arrived_at.is_none()
            && p.distance_to(self.mark) <= self.radius
        {
            self.arrived_at = Some(ctx.time_s);
            events.push(NavEvent::StationReached {
                name: self.name.clone(),
            });
        }
        if self.arrived_at.is_some() && self.time_on_station(ctx.time_s) >= self.linger_s {
            return TaskStep {
                target,
                done: true,
                ..TaskStep::default()
            };
        }
        let (Some(pos), Some(sail)) = (ctx.position, ctx.sail) else {
            return TaskStep {
                target,
                ..TaskStep::default()
            };
        };
        let dist = pos.distance_to(self.mark);
        let course = match ctx.velocity {
            Some(v) if v.speed() >= MIN_COURSE_SPEED => v.course(),
            _ => ctx.heading,
        };
        // Positive when moving away from the mark.
        let outward = dist > 1e-9
            && signed_difference(course, self.mark.bearing_to(pos))
                .abs()
                .to_radians()
                .cos()
                > 0.0;
        let to_mark = pos.bearing_to(self.mark);
        let beat = ctx.config.beating_angle;
        let turn_at = TURN_FRACTION * self.radius;
        let ahead = distance_ahead(pos, ctx.velocity, self.mark);
        self.mode = match self.mode {
            Mode::BearAway(t) if dist <= BEAR_AWAY_RANGE * self.radius => {
                let back = clamp_to_tack(to_mark, t, sail.wind, beat);
                if sail.tack == t && signed_difference(back, ctx.heading).abs() <= BEAR_AWAY_DONE {
                    self.inbound = false;
                    Mode::Return(t)
                } else {
                    Mode::BearAway(t)
                }
            }
            _ if dist > self.radius => Mode::Approach,
            Mode::Approach if dist > turn_at => Mode::Approach,
            Mode::Approach => Mode::Reach,
            Mode::Reach if outward && ahead >= turn_at => {
                self.inbound = false;
                turn_back(to_mark, sail.wind, sail.tack, ctx.heading, beat)
            }
            // Home, or past the closest approach: reach again.
            Mode::Return(_)
                if dist <= INNER_FRACTION * self.radius || (outward && self.inbound) =>
            {
                Mode::Reach
            }
            // Still turning back at the edge, or on the way back: keep the tack chosen at the turn.
            Mode::Return(t) => {
                self.inbound |= !outward;
                Mode::Return(t)
            }
            other => other,
        };
        let mut laylines = None;
        let steer = match self.mode {
            Mode::Approach => {
                let s = self.steering.steer(pos, self.mark, sail, ctx.config);
                laylines = s.laylines;
                s.steer
            }
            Mode::Reach => {
                let down = wrap_360(sail.wind + 180.0).to_radians();
                let downwind = ((pos.x - self.mark.x) * down.sin()
                    + (pos.y - self.mark.y) * down.cos())
                    / self.radius;
                Steer::OnTack {
                    tack: sail.tack,
                    heading: heading_on_tack(
                        sail.tack,
                        sail.wind,
                        reach_angle(self.wind_angle, downwind + UPWIND_BIAS, beat),
                    ),
                }
            }
            Mode::Return(tack) => Steer::OnTack {
                tack,
                heading: clamp_to_tack(to_mark, tack, sail.wind, beat),
            },
            Mode::BearAway(tack) => {
                let back = clamp_to_tack(to_mark, tack, sail.wind, beat);
                bear_away(ctx.heading, back, sail.tack, tack)
            }
        };
        TaskStep {
            steer: Some(steer),
            target,
            laylines,
            done: false,
        }
    }
}

/// How far from `mark` the boat will be [`LOOKAHEAD_S`] from now at its velocity over ground
/// (where it is, without a velocity).
fn distance_ahead(pos: Point, velocity: Option<Velocity>, mark: Point) -> f64 {
    match velocity {
        Some(v) if v.east.is_finite() && v.north.is_finite() => {
            Point::new(pos.x + v.east * LOOKAHEAD_S, pos.y + v.north * LOOKAHEAD_S)
                .distance_to(mark)
        }
        _ => pos.distance_to(mark),
    }
}

/// The reaching angle off the wind: `wind_angle` where the boat is where it aims to be,
/// higher by [`HOLD_GAIN`] per radius it is `downwind` of it (negative: upwind), within close
/// hauled and [`FREEST_REACH`].
fn reach_angle(wind_angle: f64, downwind: f64, beating_angle: f64) -> f64 {
    (wind_angle - HOLD_GAIN * downwind).clamp(beating_angle, FREEST_REACH.max(beating_angle))
}

/// Degrees the bow turns from `heading` to `goal` bearing away through downwind from tack
/// `from`, `[0, 360)`: clockwise from port tack, anticlockwise from starboard.
fn downwind_turn(heading: f64, goal: f64, from: Tack) -> f64 {
    wrap_360(-from.sign() * (goal - heading))
}

/// The turn back at the edge towards the mark at `to_mark`: onto the tack of the way back,
/// through downwind when that is no longer a turn than through the wind.
fn turn_back(to_mark: f64, wind: f64, current: Tack, heading: f64, beating_angle: f64) -> Mode {
    let tack = return_tack(to_mark, wind, current, beating_angle);
    let back = clamp_to_tack(to_mark, tack, wind, beating_angle);
    if tack != current && downwind_turn(heading, back, current) <= 180.0 {
        Mode::BearAway(tack)
    } else {
        Mode::Return(tack)
    }
}

/// The steering of a turn through downwind from the bow's `heading` towards `back` on tack
/// `to`, while the navigation holds the boat on tack `now`: a heading at most
/// [`BEAR_AWAY_LEAD`] ahead of the bow the way the turn goes, until the navigation sees the
/// new tack; then the way back on it.
fn bear_away(heading: f64, back: f64, now: Tack, to: Tack) -> Steer {
    if now == to {
        return Steer::OnTack {
            tack: to,
            heading: back,
        };
    }
    let left = downwind_turn(heading, back, now);
    // Past the heading wanted (by less than a quarter turn): steer it.
    if left > 270.0 {
        return Steer::Heading(back);
    }
    Steer::Heading(wrap_360(heading - now.sign() * left.min(BEAR_AWAY_LEAD)))
}

/// The tack to turn back on: that of the sailable heading nearest to the mark's bearing, or
/// the current tack when the mark is about dead downwind (either tack runs to it).
fn return_tack(to_mark: f64, wind: f64, current: Tack, beat: f64) -> Tack {
    let h = out_of_no_go(to_mark, wind, beat);
    if off_wind(h, wind).abs() > 180.0 - DEAD_RUN_BAND {
        current
    } else {
        Tack::from_heading(h, wind)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::navigation::steering::{NavConfig, SailCtx, turn_crosses_wind};

    #[test]
    fn clamping_to_a_tack() {
        // Wind from the north. Starboard tack sails headings 180..310.
        assert_eq!(clamp_to_tack(250.0, Tack::Starboard, 0.0, 50.0), 250.0);
        assert_eq!(clamp_to_tack(340.0, Tack::Starboard, 0.0, 50.0), 310.0);
        assert_eq!(clamp_to_tack(20.0, Tack::Starboard, 0.0, 50.0), 310.0);
        assert_eq!(clamp_to_tack(150.0, Tack::Starboard, 0.0, 50.0), 180.0);
        assert_eq!(return_tack(255.0, 0.0, Tack::Port, 50.0), Tack::Starboard);
        assert_eq!(return_tack(175.0, 0.0, Tack::Port, 50.0), Tack::Port);
        assert_eq!(return_tack(185.0, 0.0, Tack::Port, 50.0), Tack::Port);
    }

    fn ctx<'a>(cfg: &'a NavConfig, x: f64, y: f64, heading: f64, tack: Tack) -> TaskCtx<'a> {
        TaskCtx {
            time_s: 0.0,
            position: Some(Point::new(x, y)),
            heading,
            velocity: None,
            sail: Some(SailCtx {
                wind: 0.0,
                tack,
                tacking: false,
            }),
            obstacles: &[],
            config: cfg,
        }
    }

    /// A task already reaching inside its 5 m circle round the origin (wind from the north).
    fn reaching(cfg: &NavConfig) -> (KeepStation, Vec<NavEvent>) {
        let mut ks = KeepStation::new("S", Point::new(0.0, 0.0), 5.0, 300.0, 75.0);
        let mut events = Vec::new();
        ks.step(&ctx(cfg, 0.0, 0.0, 75.0, Tack::Port), &mut events);
        assert!(matches!(events[0], NavEvent::StationReached { .. }));
        (ks, events)
    }

    fn on_tack(s: &TaskStep) -> (Tack, f64) {
        match s.steer {
            Some(Steer::OnTack { tack, heading }) => (tack, heading),
            other => panic!("{other:?}"),
        }
    }

    #[test]
    fn the_reach_keeps_the_boat_on_the_windward_side_of_the_mark() {
        let cfg = NavConfig::default();
        let aim = UPWIND_BIAS * 5.0;
        // Where it aims to be: the configured angle, on the tack it is on.
        let (mut ks, mut ev) = reaching(&cfg);
        let (tack, h) = on_tack(&ks.step(&ctx(&cfg, 0.0, aim, 75.0, Tack::Port), &mut ev));
        assert_eq!(tack, Tack::Port);
        assert!((h - 75.0).abs() < 1e-9, "{h}");
        // A metre downwind of that: 20 degrees higher; two and more: close hauled.
        let s = ks.step(&ctx(&cfg, 0.0, aim - 1.0, 75.0, Tack::Port), &mut ev);
        assert!((on_tack(&s).1 - 55.0).abs() < 1e-9, "{s:?}");
        let s = ks.step(&ctx(&cfg, 0.0, -3.0, 75.0, Tack::Port), &mut ev);
        assert!((on_tack(&s).1 - cfg.beating_angle).abs() < 1e-9, "{s:?}");
        // Upwind of it: freer, never beyond the freest reach; the same on starboard.
        let s = ks.step(&ctx(&cfg, 0.0, aim + 0.5, 285.0, Tack::Starboard), &mut ev);
        assert_eq!(on_tack(&s), (Tack::Starboard, 360.0 - 85.0));
        let s = ks.step(&ctx(&cfg, 0.0, 4.5, 200.0, Tack::Starboard), &mut ev);
        assert_eq!(on_tack(&s), (Tack::Starboard, 360.0 - FREEST_REACH));
    }

    #[test]
    fn a_fast_boat_turns_back_sooner_than_a_drifter() {
        let cfg = NavConfig::default();
        let edge = Point::new(0.0, 0.0).offset(75.0, 2.8);
        for (speed, turns) in [(0.1, false), (1.5, true)] {
            let (mut ks, mut ev) = reaching(&cfg);
            let mut c = ctx(&cfg, edge.x, edge.y, 75.0, Tack::Port);
            c.velocity = Some(Velocity::from_course(75.0, speed));
            let s = ks.step(&c, &mut ev);
            let reached = matches!(
                s.steer,
                Some(Steer::OnTack {
                    tack: Tack::Port,
                    ..
                })
            );
            assert_eq!(!reached, turns, "{speed} m/s: {s:?}");
        }
    }

    #[test]
    fn a_way_back_downwind_is_a_turn_through_downwind_never_a_tack() {
        let cfg = NavConfig::default();
        let (mut ks, mut ev) = reaching(&cfg);
        // At the north-east edge, heading out on port: the mark lies at 255, on starboard.
        let edge = Point::new(0.0, 0.0).offset(75.0, 3.6);
        let mut heading = 75.0;
        let mut tack = Tack::Port;
        let mut turned = 0.0;
        for _ in 0..40 {
            let s = ks.step(&ctx(&cfg, edge.x, edge.y, heading, tack), &mut ev);
            match s.steer {
                Some(Steer::Heading(h)) => {
                    assert_eq!(tack, Tack::Port, "steered by heading on the old tack only");
                    assert!(!turn_crosses_wind(heading, h, 0.0), "{heading} -> {h}");
                    let turn = signed_difference(h, heading);
                    assert!(turn > 0.0 && turn <= BEAR_AWAY_LEAD, "{heading} -> {h}");
                    // The bow follows 30 degrees a step; past downwind the runner sees the
                    // new tack.
                    heading = wrap_360(heading + turn.min(30.0));
                    turned += turn.min(30.0);
                    if off_wind(heading, 0.0) < 0.0 && off_wind(heading, 0.0) > -165.0 {
                        tack = Tack::Starboard;
                    }
                }
                Some(Steer::OnTack {
                    tack: t,
                    heading: h,
                }) => {
                    assert_eq!((t, tack), (Tack::Starboard, Tack::Starboard), "{s:?}");
                    assert!((h - 255.0).abs() < 1e-9, "{h}");
                    break;
                }
                other => panic!("{other:?}"),
            }
        }
        assert!(
            turned > 90.0 && tack == Tack::Starboard,
            "{turned} {tack:?}"
        );
    }

    #[test]
    fn a_way_back_upwind_is_a_change_of_tack() {
        let cfg = NavConfig::default();
        let (mut ks, mut ev) = reaching(&cfg);
        // South-east of the mark, heading out on port: the way back, 295, is on starboard
        // and 140 degrees away through the wind against 220 through downwind.
        let s = ks.step(&ctx(&cfg, 3.2, -1.5, 75.0, Tack::Port), &mut ev);
        let (tack, h) = on_tack(&s);
        assert_eq!(tack, Tack::Starboard);
        assert!((h - Point::new(3.2, -1.5).bearing_to(Point::new(0.0, 0.0))).abs() < 1e-9);
    }

    #[test]
    fn turns_through_downwind_go_the_way_the_wind_allows() {
        assert_eq!(downwind_turn(75.0, 255.0, Tack::Port), 180.0);
        assert_eq!(downwind_turn(285.0, 105.0, Tack::Starboard), 180.0);
        assert_eq!(downwind_turn(75.0, 295.0, Tack::Port), 220.0);
        assert_eq!(downwind_turn(310.0, 50.0, Tack::Starboard), 260.0);
        // Past the way back: steer it; otherwise lead the bow by at most a quarter turn.
        assert_eq!(
            bear_away(200.0, 190.0, Tack::Port, Tack::Starboard),
            Steer::Heading(190.0)
        );
        assert_eq!(
            bear_away(75.0, 255.0, Tack::Port, Tack::Starboard),
            Steer::Heading(165.0)
        );
        assert_eq!(
            bear_away(285.0, 105.0, Tack::Starboard, Tack::Port),
            Steer::Heading(195.0)
        );
        assert_eq!(reach_angle(75.0, 0.0, 50.0), 75.0);
        assert_eq!(reach_angle(75.0, 10.0, 50.0), 50.0);
        assert_eq!(reach_angle(75.0, -10.0, 50.0), FREEST_REACH);
    }

    #[test]
    fn the_linger_time_ends_the_task() {
        let cfg = NavConfig::default();
        let (mut ks, mut ev) = reaching(&cfg);
        let mut c = ctx(&cfg, 1.0, 1.0, 75.0, Tack::Port);
        c.time_s = 299.0;
        assert!(!ks.step(&c, &mut ev).done);
        c.time_s = 300.0;
        assert!(ks.step(&c, &mut ev).done);
    }
}
