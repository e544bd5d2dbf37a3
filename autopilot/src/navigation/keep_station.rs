//! Keeping station near a mark for a while.
//!
//! A sailing boat cannot stop, so it shuttles across a circle round the mark:
//! - outside the circle (`radius`) it sails to the mark, as to_waypoint does;
//! - inside it reaches at `wind_angle` off the wind (75 degrees by default) on its current tack;
//! - when it comes to [`TURN_FRACTION`] of the radius heading outwards, it turns back towards
//!   the mark on the sailable heading nearest to the mark's bearing; when that heading is on
//!   the other tack this is a change of tack (a tack or a jibe, whichever the helm's procedure
//!   does), ordered as such. The tack for the way back is chosen once at the turn, so that a
//!   mark dead downwind does not make it hesitate between two jibes;
//! - on the way back, once within [`INNER_FRACTION`] of the radius or once past its closest
//!   approach to the mark, it reaches again on the tack it is on.
//!
//! Turning at 70 % of the radius leaves 30 % (1.5 m with the default 5 m) for the turn itself.
//! The linger time counts from the first arrival within the radius, so the task is "keep
//! station for N seconds", however long the approach takes.

use sailing::{Tack, signed_difference};

use super::events::{NavEvent, Target, TaskCtx, TaskStep};
use super::geo::Point;
use super::steering::{Steer, clamp_to_tack, heading_on_tack, off_wind, out_of_no_go};
use super::to_waypoint::WaypointSteering;

/// Fraction of the radius at which the boat turns back when heading outwards.
pub const TURN_FRACTION: f64 = 0.7;
/// Fraction of the radius within which the way back ends and reaching resumes.
pub const INNER_FRACTION: f64 = 0.3;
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
    steering: WaypointSteering,
}

impl KeepStation {
    /// A task to stay within `radius` metres of `mark` for `linger_s` seconds, reaching at
    /// `wind_angle` degrees off the wind.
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
        self.mode = if dist > self.radius {
            Mode::Approach
        } else {
            match self.mode {
                Mode::Approach if dist > TURN_FRACTION * self.radius => Mode::Approach,
                Mode::Approach => Mode::Reach,
                Mode::Reach if outward && dist >= TURN_FRACTION * self.radius => Mode::Return(
                    return_tack(to_mark, sail.wind, sail.tack, ctx.config.beating_angle),
                ),
                // Still turning back at the edge: keep the tack chosen at the turn.
                Mode::Return(t) if outward && dist >= TURN_FRACTION * self.radius => {
                    Mode::Return(t)
                }
                // Home, or past the closest approach: reach again.
                Mode::Return(_) if dist <= INNER_FRACTION * self.radius || outward => Mode::Reach,
                other => other,
            }
        };
        let mut laylines = None;
        let steer = match self.mode {
            Mode::Approach => {
                let s = self.steering.steer(pos, self.mark, sail, ctx.config);
                laylines = s.laylines;
                s.steer
            }
            Mode::Reach => Steer::OnTack {
                tack: sail.tack,
                heading: heading_on_tack(sail.tack, sail.wind, self.wind_angle),
            },
            Mode::Return(tack) => Steer::OnTack {
                tack,
                heading: clamp_to_tack(to_mark, tack, sail.wind, ctx.config.beating_angle),
            },
        };
        TaskStep {
            steer: Some(steer),
            target,
            laylines,
            done: false,
        }
    }
}

/// The tack to turn back on: that of the sailable heading nearest to the mark's bearing, or
/// the current tack when the mark is about dead downwind (either tack runs to it).
fn return_tack(to_mark: f64, wind: f64, current: Tack, beating_angle: f64) -> Tack {
    let h = out_of_no_go(to_mark, wind, beating_angle);
    if off_wind(h, wind).abs() > 180.0 - DEAD_RUN_BAND {
        current
    } else {
        Tack::from_heading(h, wind)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::navigation::steering::{NavConfig, SailCtx};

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

    #[test]
    fn turns_back_at_the_edge_with_a_change_of_tack() {
        let cfg = NavConfig::default();
        let mut ks = KeepStation::new("S", Point::new(0.0, 0.0), 5.0, 300.0, 75.0);
        let sail = SailCtx {
            wind: 0.0,
            tack: Tack::Port,
            tacking: false,
        };
        let mut events = Vec::new();
        // Near the centre, reaching on port.
        let mut ctx = TaskCtx {
            time_s: 0.0,
            position: Some(Point::new(0.5, 0.0)),
            heading: 75.0,
            velocity: None,
            sail: Some(sail),
            obstacles: &[],
            config: &cfg,
        };
        let s = ks.step(&ctx, &mut events);
        assert_eq!(
            s.steer,
            Some(Steer::OnTack {
                tack: Tack::Port,
                heading: 75.0
            })
        );
        assert!(matches!(events[0], NavEvent::StationReached { .. }));
        // At the east edge still heading out: back on starboard towards the mark.
        ctx.time_s = 5.0;
        ctx.position = Some(Point::new(0.0, 0.0).offset(75.0, 3.6));
        let s = ks.step(&ctx, &mut events);
        match s.steer {
            Some(Steer::OnTack {
                tack: Tack::Starboard,
                heading,
            }) => assert!((heading - 255.0).abs() < 1e-9, "{heading}"),
            other => panic!("{other:?}"),
        }
        // The linger time ends the task.
        ctx.time_s = 300.0;
        assert!(ks.step(&ctx, &mut events).done);
    }
}
