//! The task runner driven against a kinematic boat.

use super::*;
use crate::navigation::geo::LatLon;
use crate::navigation::steering::close_hauled;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use sailing::signed_difference;

const DT: f64 = 0.1;
const SPEED: f64 = 0.75;
const M_PER_DEG: f64 = crate::navigation::geo::EARTH_RADIUS_M * std::f64::consts::PI / 180.0;

/// Latitude/longitude of a point given in metres from (50 N, 1 W).
fn ll(x: f64, y: f64) -> (f64, f64) {
    (
        50.0 + y / M_PER_DEG,
        -1.0 + x / (M_PER_DEG * 50f64.to_radians().cos()),
    )
}

fn wp(name: &str, x: f64, y: f64) -> String {
    let (lat, lon) = ll(x, y);
    format!("{name} = {{ lat = {lat:.9}, lon = {lon:.9} }}\n")
}

/// A mission with waypoints given in metres and the rest of the TOML as is.
fn mission(accept: f64, waypoints: &[(&str, f64, f64)], rest: &str) -> Mission {
    let mut text = format!("accept_radius = {accept}\n{rest}\n[waypoints]\n");
    for (n, x, y) in waypoints {
        text.push_str(&wp(n, *x, *y));
    }
    match Mission::from_toml_str(&text, "test.toml") {
        Ok(m) => m,
        Err(e) => panic!("{e}\n{text}"),
    }
}

/// A point given in metres from (50 N, 1 W), in the mission's frame.
fn local(m: &Mission, x: f64, y: f64) -> Point {
    let (lat, lon) = ll(x, y);
    m.frame().to_local(LatLon::new(lat, lon))
}

/// A kinematic boat: it turns at once to a held heading; a change of tack takes three steps
/// (reported `Manoeuvring`), then it is close hauled on the new tack and reports `OnTack`.
struct Boat {
    pos: Point,
    heading: f64,
    helm: HelmState,
    manoeuvre_steps: u32,
}

impl Boat {
    fn new(pos: Point, heading: f64) -> Self {
        Self {
            pos,
            heading,
            helm: HelmState::Holding,
            manoeuvre_steps: 0,
        }
    }

    fn apply(&mut self, order: Order, wind: f64) {
        match order {
            Order::Hold { heading } => {
                self.heading = heading;
                self.helm = HelmState::Holding;
                self.manoeuvre_steps = 0;
            }
            Order::ChangeTack { to } => {
                if self.helm != (HelmState::OnTack { tack: to }) {
                    self.manoeuvre_steps += 1;
                    if self.manoeuvre_steps >= 3 {
                        self.heading = close_hauled(to, wind, 50.0);
                        self.helm = HelmState::OnTack { tack: to };
                        self.manoeuvre_steps = 0;
                    } else {
                        self.helm = HelmState::Manoeuvring { to };
                    }
                }
            }
        }
        self.pos = self.pos.offset(self.heading, SPEED * DT);
    }
}

struct Record {
    t: f64,
    pos: Point,
    out: NavOutput,
}

/// Runs `steps` steps; `sense` turns the true position into the sensed one (GPS noise) and
/// `obstacles` gives the sightings. Checks at every step that no `Hold` is given while the
/// helm is manoeuvring for the tack ordered.
fn run(
    nav: &mut Navigator,
    boat: &mut Boat,
    wind: f64,
    steps: usize,
    mut sense: impl FnMut(Point) -> Option<Point>,
    mut obstacles: impl FnMut(&Boat) -> Vec<Obstacle>,
) -> Vec<Record> {
    let mut out = Vec::with_capacity(steps);
    let mut last_order: Option<Order> = None;
    for i in 0..steps {
        let t = i as f64 * DT;
        let input = NavInput {
            time_s: t,
            position: sense(boat.pos),
            heading_deg: boat.heading,
            velocity: Some(Velocity::from_course(boat.heading, SPEED)),
            wind_direction: Some(wind),
            obstacles: obstacles(boat),
            helm: boat.helm,
        };
        let o = nav.step(&input);
        if let (HelmState::Manoeuvring { to }, Some(Order::ChangeTack { to: asked })) =
            (boat.helm, last_order)
            && to == asked
        {
            assert_eq!(
                o.order,
                Order::ChangeTack { to },
                "aborted a manoeuvre at {t}"
            );
        }
        boat.apply(o.order, wind);
        last_order = Some(o.order);
        out.push(Record {
            t,
            pos: boat.pos,
            out: o,
        });
    }
    out
}

fn exact(p: Point) -> Option<Point> {
    Some(p)
}

fn none(_: &Boat) -> Vec<Obstacle> {
    Vec::new()
}

fn decisions(rec: &[Record]) -> Vec<(f64, Point, Tack)> {
    rec.iter()
        .flat_map(|r| {
            r.out.events.iter().filter_map(move |e| match e {
                NavEvent::TackDecided { to } => Some((r.t, r.pos, *to)),
                _ => None,
            })
        })
        .collect()
}

fn first_event(rec: &[Record], pred: impl Fn(&NavEvent) -> bool) -> Option<usize> {
    rec.iter().position(|r| r.out.events.iter().any(&pred))
}

#[test]
fn off_wind_mark_is_sailed_to_straight() {
    let m = mission(
        2.0,
        &[("S", 0.0, 0.0), ("M", 60.0, -80.0)],
        "[[tasks]]\nkind = \"to_waypoint\"\nwaypoint = \"M\"\n",
    );
    let mut nav = Navigator::new(&m, NavConfig::default()).expect("navigator");
    let start = local(&m, 0.0, 0.0);
    let mark = m.waypoint_local("M").expect("M");
    let mut boat = Boat::new(start, 90.0);
    let rec = run(&mut nav, &mut boat, 0.0, 1500, exact, none);
    match rec[0].out.order {
        Order::Hold { heading } => {
            assert!(signed_difference(heading, start.bearing_to(mark)).abs() < 1e-6)
        }
        other => panic!("{other:?}"),
    }
    assert_eq!(rec[0].out.laylines, None);
    let reached = first_event(
        &rec,
        |e| matches!(e, NavEvent::MarkReached { name } if name == "M"),
    )
    .expect("mark reached");
    // Straight: 100 m at 0.75 m/s, less the acceptance radius.
    let t = rec[reached].t;
    assert!((t - 98.0 / SPEED).abs() < 1.0, "{t}");
    assert!(decisions(&rec[..reached]).is_empty());
}

#[test]
fn upwind_mark_is_beaten_to_with_tacks_at_the_laylines() {
    let m = mission(
        2.0,
        &[("S", 0.0, 0.0), ("M", 0.0, 150.0)],
        "[[tasks]]\nkind = \"to_waypoint\"\nwaypoint = \"M\"\n",
    );
    let cfg = NavConfig::default();
    let mut nav = Navigator::new(&m, cfg).expect("navigator");
    let mark = m.waypoint_local("M").expect("M");
    // Start off the axis on starboard tack, heading away from the nearer layline.
    let mut boat = Boat::new(local(&m, 20.0, 0.0), 310.0);
    let rec = run(&mut nav, &mut boat, 0.0, 6000, exact, none);
    assert!(rec[0].out.laylines.is_some());
    assert_eq!(rec[0].out.order, Order::Hold { heading: 310.0 });
    let reached =
        first_event(&rec, |e| matches!(e, NavEvent::MarkReached { .. })).expect("mark reached");
    let tacks = decisions(&rec[..reached]);
    // One tack onto the layline suffices; no chatter.
    assert_eq!(tacks.len(), 1, "{:?}", tacks);
    let (t, pos, to) = tacks[0];
    assert_eq!(to, Tack::Port);
    // The tack came at the layline: the mark lay just beyond 50 deg off the wind.
    let off = signed_difference(pos.bearing_to(mark), 0.0);
    assert!(
        (50.0..52.0).contains(&off),
        "tacked at {off} deg off the wind, t {t}"
    );
    // And the leg to the mark was sailed straight at it on port.
    let after = &rec[(t / DT) as usize + 10..reached];
    assert!(after.iter().all(|r| r.out.tack == Some(Tack::Port)));
    // Distance sailed: about the two legs of the lay triangle.
    let sailed = reached as f64 * DT * SPEED;
    assert!(sailed < 1.25 * 150.0 / 50f64.to_radians().cos(), "{sailed}");
}

#[test]
fn no_tack_chatter_near_the_mark_with_a_noisy_gps() {
    // The paper's trial: a mark 20 m upwind, all within the voting radius, with GPS noise.
    let m = mission(
        1.5,
        &[("A", 0.0, 0.0), ("B", 0.0, 20.0)],
        "[[tasks]]\nkind = \"to_waypoint\"\nwaypoint = \"B\"\n",
    );
    let cfg = NavConfig::default();
    let start = m.waypoint_local("A").expect("A");
    for seed in 0..8u64 {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let mut nav = Navigator::new(&m, cfg).expect("navigator");
        let mut boat = Boat::new(start, 50.0);
        let noisy = |p: Point| {
            Some(Point::new(
                p.x + rng.random_range(-2.0..2.0),
                p.y + rng.random_range(-2.0..2.0),
            ))
        };
        let rec = run(&mut nav, &mut boat, 0.0, 3000, noisy, none);
        let reached = first_event(&rec, |e| matches!(e, NavEvent::MarkReached { .. }))
            .unwrap_or_else(|| panic!("seed {seed}: mark not reached"));
        let tacks = decisions(&rec[..reached]);
        assert!(
            tacks.len() <= 4,
            "seed {seed}: {} tacks: {tacks:?}",
            tacks.len()
        );
        for w in tacks.windows(2) {
            // 35 votes at 10 Hz after the new tack, on top of the manoeuvre.
            assert!(w[1].0 - w[0].0 >= 3.5, "seed {seed}: chatter {tacks:?}");
            assert_ne!(w[0].2, w[1].2);
        }
    }
}

#[test]
fn without_the_vote_the_same_noise_would_chatter() {
    // The previous test can fail: with a one-sample vote and no interval, noise makes tacks.
    let m = mission(
        1.5,
        &[("A", 0.0, 0.0), ("B", 0.0, 20.0)],
        "[[tasks]]\nkind = \"to_waypoint\"\nwaypoint = \"B\"\n\
         [navigation]\ntack_vote_samples = 1\ntack_vote_fraction = 1.0\nmin_tack_interval_s = 0\n",
    );
    let start = m.waypoint_local("A").expect("A");
    let mut rng = ChaCha8Rng::seed_from_u64(1);
    let mut nav = Navigator::new(&m, NavConfig::default()).expect("navigator");
    let mut boat = Boat::new(start, 50.0);
    let noisy = |p: Point| {
        Some(Point::new(
            p.x + rng.random_range(-2.0..2.0),
            p.y + rng.random_range(-2.0..2.0),
        ))
    };
    let rec = run(&mut nav, &mut boat, 0.0, 600, noisy, none);
    assert!(decisions(&rec).len() > 6, "{}", decisions(&rec).len());
}

#[test]
fn heading_through_the_wind_is_a_change_of_tack() {
    let m = mission(
        2.0,
        &[("S", 0.0, 0.0), ("M", 80.0, -50.0)],
        "[[tasks]]\nkind = \"to_waypoint\"\nwaypoint = \"M\"\n",
    );
    let mut nav = Navigator::new(&m, NavConfig::default()).expect("navigator");
    // Close hauled on starboard (310): the mark at 122 is off the wind, but the short turn
    // to it goes through north, the wind's eye.
    let mut boat = Boat::new(local(&m, 0.0, 0.0), 310.0);
    let rec = run(&mut nav, &mut boat, 0.0, 10, exact, none);
    assert_eq!(
        rec[0].out.order,
        Order::ChangeTack { to: Tack::Port },
        "{:?}",
        rec[0].out
    );
    // Once on port the mark is steered at.
    assert!(matches!(rec[5].out.order, Order::Hold { heading } if (heading - 122.0).abs() < 2.0));
}

#[test]
fn station_keeping_stays_inside_the_radius() {
    for wind in [0.0, 137.0, 250.0] {
        let m = mission(
            2.0,
            &[("S", 0.0, 0.0)],
            "[[tasks]]\nkind = \"keep_station\"\nwaypoint = \"S\"\nlinger = 300\n",
        );
        let mut nav = Navigator::new(&m, NavConfig::default()).expect("navigator");
        let centre = m.waypoint_local("S").expect("S");
        // Start 30 m downwind, close hauled.
        let start = centre.offset(wind + 180.0, 30.0);
        let mut boat = Boat::new(start, close_hauled(Tack::Starboard, wind, 50.0));
        let rec = run(&mut nav, &mut boat, wind, 5000, exact, none);
        let arrived =
            first_event(&rec, |e| matches!(e, NavEvent::StationReached { .. })).expect("arrived");
        let done = first_event(&rec, |e| {
            matches!(
                e,
                NavEvent::TaskCompleted {
                    kind: TaskKind::KeepStation,
                    ..
                }
            )
        })
        .expect("completed");
        let kept = rec[done].t - rec[arrived].t;
        assert!((kept - 300.0).abs() < 0.2, "wind {wind}: {kept}");
        let max = rec[arrived..done]
            .iter()
            .map(|r| r.pos.distance_to(centre))
            .fold(0.0, f64::max);
        assert!(max <= 5.0, "wind {wind}: went {max:.2} m from the station");
        // It does move about: not a degenerate circle round the mark. Its changes of tack are
        // ordered to the helm (the way back upwind) or steered through downwind (the way back
        // downwind): the tack the navigation holds the boat on changes either way.
        let changes = rec[arrived..done]
            .windows(2)
            .filter(|w| w[0].out.tack != w[1].out.tack)
            .count();
        assert!(changes >= 10, "wind {wind}: {changes} changes of tack");
    }
}

#[test]
fn obstacle_ahead_switches_to_the_alternative_mark() {
    let m = mission(
        2.0,
        &[("S", 0.0, 0.0), ("N", 0.0, -80.0), ("ALT", -40.0, -80.0)],
        "[[tasks]]\nkind = \"obstacle_waypoints\"\nnormal = \"N\"\nalternative = \"ALT\"\n",
    );
    let mut nav = Navigator::new(&m, NavConfig::default()).expect("navigator");
    let rock = local(&m, 0.0, -40.0);
    let mut boat = Boat::new(local(&m, 0.0, 0.0), 180.0);
    let sight = |b: &Boat| {
        let range = b.pos.distance_to(rock);
        if range < 30.0 {
            vec![Obstacle {
                bearing_deg: signed_difference(b.pos.bearing_to(rock), b.heading),
                range_m: range,
            }]
        } else {
            Vec::new()
        }
    };
    let rec = run(&mut nav, &mut boat, 0.0, 2000, exact, sight);
    assert_eq!(
        rec[0].out.target.as_ref().map(|t| t.name.as_str()),
        Some("N")
    );
    let switched =
        first_event(&rec, |e| matches!(e, NavEvent::ObstacleAvoided { .. })).expect("switched");
    // Seen at the 20 m detection range.
    let seen_at = rec[switched].pos.distance_to(rock);
    assert!((19.0..20.5).contains(&seen_at), "{seen_at}");
    let reached =
        first_event(&rec, |e| matches!(e, NavEvent::MarkReached { .. })).expect("reached");
    assert!(
        rec[reached]
            .out
            .events
            .contains(&NavEvent::MarkReached { name: "ALT".into() })
    );
    let closest = rec
        .iter()
        .map(|r| r.pos.distance_to(rock))
        .fold(f64::MAX, f64::min);
    assert!(closest > 10.0, "{closest}");
}

fn zone_mission(start_task: &str) -> Mission {
    let corners = [(-50.0, -50.0), (50.0, -50.0), (50.0, 50.0), (-50.0, 50.0)];
    let pts: Vec<String> = corners
        .iter()
        .map(|(x, y)| {
            let (lat, lon) = ll(*x, *y);
            format!("{{ lat = {lat:.9}, lon = {lon:.9} }}")
        })
        .collect();
    mission(
        2.0,
        &[("C", 0.0, 0.0), ("F", 0.0, -90.0), ("G", 0.0, 30.0)],
        &format!(
            "{start_task}\n[safety_zone]\nmargin = 5\npoints = [{}]\n",
            pts.join(", ")
        ),
    )
}

#[test]
fn leaving_the_safety_zone_brings_the_boat_back_then_the_task_resumes() {
    // The task sails out of the zone, downwind to F.
    let m = zone_mission("[[tasks]]\nkind = \"to_waypoint\"\nwaypoint = \"F\"\n");
    let mut nav = Navigator::new(&m, NavConfig::default()).expect("navigator");
    let mut boat = Boat::new(local(&m, 0.0, 0.0), 180.0);
    let rec = run(&mut nav, &mut boat, 0.0, 3000, exact, none);
    let left = first_event(&rec, |e| *e == NavEvent::LeftSafetyZone).expect("left");
    let back = first_event(&rec, |e| *e == NavEvent::ReenteredSafetyZone).expect("back");
    assert!(back > left);
    // Out when less than the margin (5 m) inside; back when 2 x margin inside.
    let edge = local(&m, 0.0, -50.0).y;
    assert!(
        (rec[left].pos.y - (edge + 5.0)).abs() < 0.2,
        "{}",
        rec[left].pos.y - edge
    );
    assert!(rec[back].pos.y - edge >= 10.0 - 0.2);
    assert!(
        rec[left + 1..back]
            .iter()
            .all(|r| r.out.returning_to_safety_zone
                && r.out.task_index == 0
                && r.out.target.as_ref().map(|t| t.name.as_str())
                    == Some(crate::navigation::return_to_safety_zone::CENTROID_NAME))
    );
    // The task resumes afterwards, and the boat never crosses the zone's real edge.
    assert_eq!(
        rec[back + 1].out.target.as_ref().map(|t| t.name.as_str()),
        Some("F")
    );
    assert!(rec.iter().all(|r| r.pos.y > edge), "crossed the edge");
    assert!(!rec.iter().any(|r| {
        r.out
            .events
            .iter()
            .any(|e| matches!(e, NavEvent::MarkReached { .. }))
    }));
}

#[test]
fn starting_outside_the_safety_zone_returns_first() {
    let m = zone_mission("[[tasks]]\nkind = \"to_waypoint\"\nwaypoint = \"G\"\n");
    let mut nav = Navigator::new(&m, NavConfig::default()).expect("navigator");
    let mut boat = Boat::new(local(&m, 80.0, 0.0), 0.0);
    let rec = run(&mut nav, &mut boat, 0.0, 3000, exact, none);
    assert!(rec[0].out.events.contains(&NavEvent::LeftSafetyZone));
    assert!(rec[0].out.returning_to_safety_zone);
    let back = first_event(&rec, |e| *e == NavEvent::ReenteredSafetyZone).expect("back");
    assert!(rec[back].pos.x <= local(&m, 40.0, 0.0).x + 0.2);
    assert!(
        first_event(
            &rec,
            |e| matches!(e, NavEvent::MarkReached { name } if name == "G")
        )
        .is_some_and(|i| i > back)
    );
}

#[test]
fn timer_jumps_to_its_label() {
    let m = mission(
        2.0,
        &[("S", 0.0, 0.0), ("F", 0.0, -40.0)],
        "[[tasks]]\nkind = \"start_timer\"\nseconds = 20\njump_to = \"go\"\n\
         [[tasks]]\nkind = \"keep_station\"\nwaypoint = \"S\"\nlinger = 1000\n\
         [[tasks]]\nkind = \"to_waypoint\"\nwaypoint = \"F\"\nlabel = \"go\"\n",
    );
    let mut nav = Navigator::new(&m, NavConfig::default()).expect("navigator");
    let mut boat = Boat::new(local(&m, 0.0, 0.0), 90.0);
    let rec = run(&mut nav, &mut boat, 0.0, 1000, exact, none);
    // The timer task finishes at once and the station keeping starts at the same step.
    assert!(rec[0].out.events.contains(&NavEvent::TimerStarted {
        seconds: 20.0,
        jump_to: "go".into()
    }));
    assert_eq!(rec[0].out.task_index, 1);
    assert!((rec[0].out.timer_remaining_s.expect("timer") - 20.0).abs() < 1e-9);
    let fired = first_event(&rec, |e| matches!(e, NavEvent::TimerFired { .. })).expect("fired");
    assert!((rec[fired].t - 20.0).abs() < 1e-6);
    assert_eq!(rec[fired].out.task_index, 2);
    assert_eq!(rec[fired].out.task_label.as_deref(), Some("go"));
    assert_eq!(rec[fired].out.timer_remaining_s, None);
    assert!(rec[fired - 1].out.task_index == 1);
    // After the last task the list starts over at 0, which arms the timer again.
    let restarted = first_event(&rec, |e| *e == NavEvent::MissionRestarted).expect("restart");
    assert!(
        rec[restarted]
            .out
            .events
            .iter()
            .any(|e| matches!(e, NavEvent::TimerStarted { .. }))
    );
}

#[test]
fn without_gps_the_heading_is_held_and_reported() {
    let m = mission(
        2.0,
        &[("S", 0.0, 0.0), ("M", 60.0, -80.0)],
        "[[tasks]]\nkind = \"to_waypoint\"\nwaypoint = \"M\"\n",
    );
    let mut nav = Navigator::new(&m, NavConfig::default()).expect("navigator");
    let mut boat = Boat::new(local(&m, 0.0, 0.0), 90.0);
    let mut n = 0;
    let rec = run(
        &mut nav,
        &mut boat,
        0.0,
        100,
        |p| {
            n += 1;
            (n <= 10).then_some(p)
        },
        none,
    );
    let held = rec[9].out.order;
    assert!(matches!(held, Order::Hold { .. }));
    assert!(!rec[9].out.degraded());
    assert!(rec[10].out.events.contains(&NavEvent::PositionLost));
    assert!(
        rec[10..]
            .iter()
            .all(|r| r.out.order == held && r.out.position_lost)
    );
    // No fix from the very start, nor any wind: the boat's own heading is held.
    let mut nav = Navigator::new(&m, NavConfig::default()).expect("navigator");
    let out = nav.step(&NavInput {
        time_s: 0.0,
        position: None,
        heading_deg: 211.0,
        velocity: None,
        wind_direction: None,
        obstacles: Vec::new(),
        helm: HelmState::Off,
    });
    assert_eq!(out.order, Order::Hold { heading: 211.0 });
    assert!(out.position_lost && out.wind_unknown);
}

#[test]
fn a_decided_change_of_tack_is_seen_through() {
    let m = mission(
        2.0,
        &[("S", 0.0, 0.0), ("M", 0.0, 100.0), ("N", 100.0, 0.0)],
        "[[tasks]]\nkind = \"to_waypoint\"\nwaypoint = \"M\"\n\
         [[tasks]]\nkind = \"to_waypoint\"\nwaypoint = \"N\"\n",
    );
    let mut nav = Navigator::new(&m, NavConfig::default()).expect("navigator");
    // Beyond the starboard layline on port tack: tack to starboard at once.
    let pos = local(&m, 150.0, 0.0);
    let mut input = NavInput {
        time_s: 0.0,
        position: Some(pos),
        heading_deg: 50.0,
        velocity: None,
        wind_direction: Some(0.0),
        obstacles: Vec::new(),
        helm: HelmState::Holding,
    };
    let out = nav.step(&input);
    assert_eq!(
        out.order,
        Order::ChangeTack {
            to: Tack::Starboard
        }
    );
    assert!(out.events.contains(&NavEvent::TackDecided {
        to: Tack::Starboard
    }));
    // Whatever happens while the helm manoeuvres, the order stands: a jump, the wind lost,
    // the fix lost, a manual phase.
    input.helm = HelmState::Manoeuvring {
        to: Tack::Starboard,
    };
    nav.jump_to(1).expect("jump");
    for i in 1..100 {
        input.time_s = i as f64 * DT;
        input.wind_direction = (i % 3 != 0).then_some(0.0);
        input.position = (i % 5 != 0).then_some(pos);
        input.helm = if i == 50 {
            HelmState::Off
        } else {
            HelmState::Manoeuvring {
                to: Tack::Starboard,
            }
        };
        let out = nav.step(&input);
        assert_eq!(
            out.order,
            Order::ChangeTack {
                to: Tack::Starboard
            },
            "step {i}"
        );
        assert_eq!(out.tack_pending, Some(Tack::Starboard));
        if i == 1 {
            assert_eq!(out.task_index, 1);
        }
    }
    // Done: back to headings, towards N on the new tack.
    input.helm = HelmState::OnTack {
        tack: Tack::Starboard,
    };
    input.heading_deg = 310.0;
    input.wind_direction = Some(0.0);
    input.position = Some(pos);
    let out = nav.step(&input);
    assert!(out.events.contains(&NavEvent::TackCompleted {
        tack: Tack::Starboard
    }));
    assert!(matches!(out.order, Order::Hold { .. }), "{:?}", out.order);
    assert_eq!(out.tack_pending, None);
}

#[test]
fn no_new_change_of_tack_while_the_human_steers() {
    let m = mission(
        2.0,
        &[("S", 0.0, 0.0), ("M", 0.0, 100.0)],
        "[[tasks]]\nkind = \"to_waypoint\"\nwaypoint = \"M\"\n",
    );
    let mut nav = Navigator::new(&m, NavConfig::default()).expect("navigator");
    let mut input = NavInput {
        time_s: 0.0,
        position: Some(local(&m, 150.0, 0.0)),
        heading_deg: 50.0,
        velocity: None,
        wind_direction: Some(0.0),
        obstacles: Vec::new(),
        helm: HelmState::Off,
    };
    let out = nav.step(&input);
    assert_eq!(out.order, Order::Hold { heading: 50.0 });
    assert!(
        out.events
            .iter()
            .all(|e| !matches!(e, NavEvent::TackDecided { .. }))
    );
    input.time_s = 0.1;
    input.helm = HelmState::Holding;
    assert_eq!(
        nav.step(&input).order,
        Order::ChangeTack {
            to: Tack::Starboard
        }
    );
}

#[test]
fn jumps_and_restart() {
    let m = mission(
        2.0,
        &[("A", 0.0, 0.0), ("B", 0.0, -50.0)],
        "[[tasks]]\nkind = \"to_waypoint\"\nwaypoint = \"A\"\n\
         [[tasks]]\nkind = \"to_waypoint\"\nwaypoint = \"B\"\nlabel = \"b\"\n",
    );
    let mut nav = Navigator::new(&m, NavConfig::default()).expect("navigator");
    let input = NavInput {
        time_s: 0.0,
        position: Some(local(&m, 30.0, -20.0)),
        heading_deg: 180.0,
        velocity: None,
        wind_direction: Some(0.0),
        obstacles: Vec::new(),
        helm: HelmState::Holding,
    };
    assert_eq!(nav.step(&input).task_index, 0);
    assert_eq!(
        nav.jump_to(2),
        Err(NavError::NoSuchTask { index: 2, len: 2 })
    );
    assert_eq!(
        nav.jump_to_label("x"),
        Err(NavError::NoSuchLabel("x".into()))
    );
    nav.jump_to_label("b").expect("label");
    let out = nav.step(&input);
    assert_eq!(out.task_index, 1);
    assert!(out.events.contains(&NavEvent::Jumped { index: 1 }));
    assert_eq!(out.target.map(|t| t.name), Some("B".to_string()));
    nav.restart();
    let out = nav.step(&input);
    assert_eq!(out.task_index, 0);
    assert!(out.events.contains(&NavEvent::TaskStarted {
        index: 0,
        kind: TaskKind::ToWaypoint,
        label: None
    }));
}

#[test]
fn mission_overrides_are_validated() {
    let m = mission(
        2.0,
        &[("A", 0.0, 0.0)],
        "[[tasks]]\nkind = \"to_waypoint\"\nwaypoint = \"A\"\n[navigation]\nbeating_angle = 45\n",
    );
    let nav = Navigator::new(&m, NavConfig::default()).expect("navigator");
    assert_eq!(nav.config().beating_angle, 45.0);
    let bad = NavConfig {
        tack_hysteresis: 60.0,
        ..NavConfig::default()
    };
    assert!(matches!(
        Navigator::new(&m, bad),
        Err(NavError::InvalidConfig(_))
    ));
}

#[test]
fn every_mission_sails_on_the_kinematic_boat_in_its_assumed_wind() {
    use crate::navigation::mission::tests::missions_dir;
    for (file, seconds, marks_expected) in [
        ("paper-trial.toml", 400.0, 6),
        ("station-keeping.toml", 900.0, 1),
        ("obstacle.toml", 900.0, 2),
        ("safety-zone.toml", 900.0, 2),
        ("timer.toml", 900.0, 2),
        ("triangle.toml", 3000.0, 5),
    ] {
        let m = Mission::load(missions_dir().join(file)).expect("mission");
        let start = m.start().expect("start");
        let mut nav = Navigator::new(&m, NavConfig::default()).expect("navigator");
        let pos = m.frame().to_local(LatLon::new(start.lat, start.lon));
        let mut boat = Boat::new(pos, start.heading);
        let rec = run(
            &mut nav,
            &mut boat,
            0.0,
            (seconds / DT) as usize,
            exact,
            none,
        );
        let marks = rec
            .iter()
            .flat_map(|r| r.out.events.iter())
            .filter(|e| matches!(e, NavEvent::MarkReached { .. }))
            .count();
        assert!(marks >= marks_expected, "{file}: {marks} marks reached");
        if file == "paper-trial.toml" {
            assert!(decisions(&rec).len() >= 2, "{file}: the beats need tacks");
        }
    }
}
