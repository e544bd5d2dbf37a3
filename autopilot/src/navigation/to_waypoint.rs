//! Sailing to a mark: straight at it when it lies off the wind, beating when it is upwind.
//!
//! The beat follows the reference implementation:
//! - the *lay triangle* is the region between the two laylines, the lines from the mark at
//!   downwind +- `beating_angle`. Inside it the mark is in the no-go zone; the boat keeps its
//!   tack until it reaches a layline;
//! - outside it the *favourable* tack (the one on which the mark lies, i.e. the tack the boat
//!   would be on heading straight at it) fetches the mark: the boat keeps that tack, or tacks
//!   onto it, and then steers straight at the mark (which is at least `beating_angle` off the
//!   wind there);
//! - within `tack_voting_radius` of the mark, where the laylines are close and the position
//!   noise matters, the wanted tack goes through a rolling vote (50 samples, 70 % to tack);
//! - no vote is taken while a change of tack is under way, and the vote starts afresh on the
//!   new tack; the runner adds a minimum interval between tack decisions.
//!
//! A mark at least 90 degrees off the wind is sailed to straight, as the reference does.

use std::collections::VecDeque;

use sailing::Tack;

use super::events::{Laylines, NavEvent, Target, TaskCtx, TaskStep};
use super::geo::Point;
use super::steering::{NavConfig, SailCtx, Steer, close_hauled, off_wind};

/// A mark this far or further off the wind is sailed to straight, degrees.
pub const DIRECT_ANGLE: f64 = 90.0;

/// The steering towards one mark: the beat logic and its tack vote. Shared by every task that
/// goes somewhere (to_waypoint, keep_station, obstacle_waypoints, the safety zone return).
#[derive(Debug, Clone, Default)]
pub struct WaypointSteering {
    votes: VecDeque<Tack>,
}

/// The answer of [`WaypointSteering::steer`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SteerToMark {
    /// How to steer.
    pub steer: Steer,
    /// The laylines when the mark is upwind.
    pub laylines: Option<Laylines>,
}

impl WaypointSteering {
    /// A fresh steering, its vote empty.
    pub fn new() -> Self {
        Self::default()
    }

    fn reset_votes(&mut self, tack: Tack, n: usize) {
        self.votes.clear();
        self.votes.extend(std::iter::repeat_n(tack, n));
    }

    /// The steering from `position` to `mark` at this step.
    pub fn steer(
        &mut self,
        position: Point,
        mark: Point,
        sail: SailCtx,
        config: &NavConfig,
    ) -> SteerToMark {
        let n = config.tack_vote_samples.max(1);
        let bearing = position.bearing_to(mark);
        let distance = position.distance_to(mark);
        let off = off_wind(bearing, sail.wind);
        if off.abs() >= DIRECT_ANGLE {
            self.reset_votes(sail.tack, n);
            return SteerToMark {
                steer: Steer::Heading(bearing),
                laylines: None,
            };
        }
        let laylines = Some(laylines(mark, sail.wind, config.beating_angle, distance));
        let beating = |tack: Tack| Steer::OnTack {
            tack,
            heading: close_hauled(tack, sail.wind, config.beating_angle),
        };
        if sail.tacking {
            // The decision is made; no vote until the helm reports the new tack.
            self.reset_votes(sail.tack, n);
            return SteerToMark {
                steer: beating(sail.tack),
                laylines,
            };
        }
        let inside_triangle = off.abs() < config.beating_angle;
        let favourable = Tack::from_heading(bearing, sail.wind);
        let wanted = if inside_triangle {
            sail.tack
        } else {
            favourable
        };
        let decided = if distance <= config.tack_voting_radius {
            if self.votes.len() != n {
                self.reset_votes(sail.tack, n);
            }
            self.votes.pop_front();
            self.votes.push_back(wanted);
            let against = self.votes.iter().filter(|t| **t != sail.tack).count();
            if against >= config.votes_needed() {
                sail.tack.opposite()
            } else {
                sail.tack
            }
        } else {
            self.reset_votes(sail.tack, n);
            wanted
        };
        let steer = if decided == favourable && !inside_triangle {
            // Fetching: straight at the mark, which is sailable on this tack.
            Steer::OnTack {
                tack: decided,
                heading: bearing,
            }
        } else {
            beating(decided)
        };
        SteerToMark { steer, laylines }
    }
}

/// The laylines of `mark` in a wind from `wind`, drawn twice as long as the boat's distance
/// (at least 20 m).
pub fn laylines(mark: Point, wind: f64, beating_angle: f64, distance: f64) -> Laylines {
    let length = (2.0 * distance).max(20.0);
    let downwind = wind + 180.0;
    Laylines {
        mark,
        // A port-tack boat heads wind + beating_angle: it comes in from downwind + beating_angle.
        port_end: mark.offset(downwind + beating_angle, length),
        starboard_end: mark.offset(downwind - beating_angle, length),
    }
}

/// The to_waypoint task.
#[derive(Debug, Clone)]
pub struct ToWaypoint {
    name: String,
    mark: Point,
    accept_radius: f64,
    steering: WaypointSteering,
}

impl ToWaypoint {
    /// A task to reach `mark` (named `name`) within `accept_radius` metres.
    pub fn new(name: impl Into<String>, mark: Point, accept_radius: f64) -> Self {
        Self {
            name: name.into(),
            mark,
            accept_radius,
            steering: WaypointSteering::new(),
        }
    }

    /// The mark's name.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// The mark.
    pub fn mark(&self) -> Point {
        self.mark
    }

    /// One step: done (with a [`NavEvent::MarkReached`]) once within the acceptance radius.
    pub fn step(&mut self, ctx: &TaskCtx<'_>, events: &mut Vec<NavEvent>) -> TaskStep {
        let target = Some(Target {
            name: self.name.clone(),
            point: self.mark,
        });
        let Some(position) = ctx.position else {
            return TaskStep {
                target,
                ..TaskStep::default()
            };
        };
        if position.distance_to(self.mark) <= self.accept_radius {
            events.push(NavEvent::MarkReached {
                name: self.name.clone(),
            });
            return TaskStep {
                target,
                done: true,
                ..TaskStep::default()
            };
        }
        let Some(sail) = ctx.sail else {
            return TaskStep {
                target,
                ..TaskStep::default()
            };
        };
        let s = self.steering.steer(position, self.mark, sail, ctx.config);
        TaskStep {
            steer: Some(s.steer),
            target,
            laylines: s.laylines,
            done: false,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sail(tack: Tack) -> SailCtx {
        SailCtx {
            wind: 0.0,
            tack,
            tacking: false,
        }
    }

    #[test]
    fn off_wind_mark_is_steered_at() {
        let mut s = WaypointSteering::new();
        let cfg = NavConfig::default();
        // Wind from the north; the mark is to the south-east: straight at it.
        let out = s.steer(
            Point::new(0.0, 0.0),
            Point::new(30.0, -40.0),
            sail(Tack::Port),
            &cfg,
        );
        match out.steer {
            Steer::Heading(h) => {
                assert!((h - Point::new(0.0, 0.0).bearing_to(Point::new(30.0, -40.0))).abs() < 1e-9)
            }
            other => panic!("{other:?}"),
        }
        assert_eq!(out.laylines, None);
    }

    #[test]
    fn inside_the_lay_triangle_the_tack_is_kept() {
        let cfg = NavConfig::default();
        for tack in [Tack::Port, Tack::Starboard] {
            let mut s = WaypointSteering::new();
            // Mark 100 m upwind, slightly to the east: favourable is port, but inside the
            // triangle the current tack is kept.
            let out = s.steer(
                Point::new(0.0, 0.0),
                Point::new(10.0, 100.0),
                sail(tack),
                &cfg,
            );
            assert_eq!(
                out.steer,
                Steer::OnTack {
                    tack,
                    heading: close_hauled(tack, 0.0, 50.0)
                }
            );
            assert!(out.laylines.is_some());
        }
    }

    #[test]
    fn beyond_the_layline_the_favourable_tack_fetches() {
        let cfg = NavConfig::default();
        let mut s = WaypointSteering::new();
        // Mark 100 m north and 150 m east: 56 deg off the wind, outside the triangle on the
        // port side. On starboard: tack to port. On port: steer straight at it.
        let pos = Point::new(0.0, 0.0);
        let mark = Point::new(150.0, 100.0);
        let out = s.steer(pos, mark, sail(Tack::Starboard), &cfg);
        assert!(
            matches!(
                out.steer,
                Steer::OnTack {
                    tack: Tack::Port,
                    ..
                }
            ),
            "{out:?}"
        );
        let out = s.steer(pos, mark, sail(Tack::Port), &cfg);
        assert_eq!(
            out.steer,
            Steer::OnTack {
                tack: Tack::Port,
                heading: pos.bearing_to(mark)
            }
        );
    }

    #[test]
    fn near_the_mark_the_vote_needs_seventy_percent() {
        let cfg = NavConfig::default();
        let mut s = WaypointSteering::new();
        let pos = Point::new(0.0, 0.0);
        // 10 m away, beyond the port layline: every sample wants port while on starboard.
        let mark = Point::new(8.0, 5.0);
        for i in 1..=cfg.votes_needed() {
            let out = s.steer(pos, mark, sail(Tack::Starboard), &cfg);
            let want_port = matches!(
                out.steer,
                Steer::OnTack {
                    tack: Tack::Port,
                    ..
                }
            );
            assert_eq!(want_port, i == cfg.votes_needed(), "sample {i}: {out:?}");
        }
    }

    #[test]
    fn laylines_point_downwind_of_the_mark() {
        let l = laylines(Point::new(0.0, 0.0), 0.0, 50.0, 5.0);
        // Port layline comes from the south-west? downwind (180) + 50 = 230: south-west.
        assert!(l.port_end.x < 0.0 && l.port_end.y < 0.0, "{l:?}");
        assert!(l.starboard_end.x > 0.0 && l.starboard_end.y < 0.0, "{l:?}");
        // A port-tack boat on that line heads 050 to the mark.
        let b = l.port_end.bearing_to(l.mark);
        assert!((b - 50.0).abs() < 1e-9, "{b}");
    }
}
