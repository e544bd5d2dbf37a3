//! `autopilot eval --station`: how well the boat keeps station, per day.
//!
//! Every day (a shipped scenario or a generated one) is sailed with the station-keeping
//! mission, seed by seed, by the boat configuration's strategy and by the paper's. A run is
//! watched on the simulator's ground truth (not the GPS): from [`WINDOW_START_S`] after the
//! boat first came within the first `keep_station` task's radius to [`WINDOW_END_MARGIN_S`]
//! before its linger time ends, it counts the share of control steps inside the radius and the
//! farthest the boat strayed from the mark; and over the whole window the changes of tack
//! ordered and how many of their attempts failed (a timeout or a stall seen).
//!
//! How long the approach may take follows the day, as a race committee's time limit does:
//! [`APPROACH_LIMIT_S`], or longer when the day's wind is too light for a boat to beat that
//! far in that time at all, [`DEADLINE_FACTOR`] times the best-case time (the upwind distance
//! to the circle at [`BEST_VMG_PER_WIND`] of the lightest wind of the approach), within the
//! day. A run that arrives after [`APPROACH_LIMIT_S`] but by the day's deadline counts as
//! `late` (and its window is measured); one that never arrives by the deadline as `missing`.

use super::EvalOptions;
use crate::config::BoatConfig;
use crate::helm::{HelmEvent, Strategy};
use crate::navigation::events::NavEvent;
use crate::navigation::geo::Point;
use crate::navigation::mission::TaskSpec;
use crate::sim::{Sail, Setup, SimOptions};
use crate::stats::Estimate;
use drivers::sim::Scenario;
use serde::Serialize;
use std::fmt::Write as _;
use std::path::Path;

/// Schema of `eval --station --json`.
pub const SCHEMA: &str = "windward.station/2";
/// The window starts this long after the first arrival within the radius, s.
pub const WINDOW_START_S: f64 = 20.0;
/// The window ends this long before the linger time does, s.
pub const WINDOW_END_MARGIN_S: f64 = 10.0;
/// A run that reaches the station later than this after the start is counted as late; the
/// shortest deadline of any day, s.
pub const APPROACH_LIMIT_S: f64 = 600.0;
/// The best speed made good to windward per m/s of true wind, close hauled without a tack, in
/// flat water and a steady breeze, measured on the simulated boat (`fixed:BasicTack`, a mark
/// 300 m upwind, 600 s, steady 0.5 / 0.6 / 0.7 / 0.85 / 1.0 / 1.2 m/s: 0.131 / 0.137 / 0.139 /
/// 0.140 / 0.141 / 0.143; README, "Station keeping").
pub const BEST_VMG_PER_WIND: f64 = 0.13;
/// The approach's deadline allows this many times the best-case time to beat to the circle.
pub const DEADLINE_FACTOR: f64 = 2.0;

/// The station a mission keeps: its first `keep_station` task.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Station {
    /// The mark, local metres.
    pub mark: Point,
    /// The radius, m.
    pub radius: f64,
    /// The linger time, s.
    pub linger_s: f64,
    /// How long after the start the boat may take to arrive, s ([`approach_deadline`]).
    pub deadline_s: f64,
}

impl Station {
    /// The first `keep_station` task of the setup's mission; an error naming the mission when
    /// it has none, or when its linger time leaves no window to measure.
    pub fn of(setup: &Setup) -> Result<Self, String> {
        let mission = &setup.mission;
        let found = mission.tasks().iter().find_map(|t| match t {
            TaskSpec::KeepStation {
                waypoint,
                linger,
                radius,
                ..
            } => Some((waypoint, *linger, *radius)),
            _ => None,
        });
        let Some((waypoint, linger_s, radius)) = found else {
            return Err(format!(
                "--station: mission `{}` has no keep_station task",
                mission.name()
            ));
        };
        if linger_s <= WINDOW_START_S + WINDOW_END_MARGIN_S {
            return Err(format!(
                "--station: mission `{}`: keep_station linger {linger_s} s leaves no window \
                 to measure (it must be longer than {} s)",
                mission.name(),
                WINDOW_START_S + WINDOW_END_MARGIN_S
            ));
        }
        let mark = mission.waypoint_local(waypoint).ok_or_else(|| {
            format!(
                "--station: mission `{}`: unknown waypoint `{waypoint}`",
                mission.name()
            )
        })?;
        let start = setup.start();
        let deadline_s = approach_deadline(
            &setup.scenario,
            Point::new(start.x, start.y),
            mark,
            radius,
            linger_s,
        );
        Ok(Self {
            mark,
            radius,
            linger_s,
            deadline_s,
        })
    }
}

/// The approach's deadline on `scenario` from `start` to the circle of `radius` round `mark`:
/// [`DEADLINE_FACTOR`] times the time to beat the upwind distance at [`BEST_VMG_PER_WIND`] of
/// the lightest mean wind the scenario sets within [`APPROACH_LIMIT_S`] (at the start or at a
/// keyframe), never less than [`APPROACH_LIMIT_S`], and never so late that the linger time
/// would outlast the day.
pub fn approach_deadline(
    scenario: &Scenario,
    start: Point,
    mark: Point,
    radius: f64,
    linger_s: f64,
) -> f64 {
    let wind = &scenario.weather.wind;
    let lightest = scenario
        .weather
        .keyframes
        .iter()
        .filter(|k| k.time <= APPROACH_LIMIT_S)
        .filter_map(|k| k.wind_speed)
        .fold(wind.speed, f64::min);
    // Along the wind: positive when the mark lies upwind of the start.
    let from = wind.direction.to_radians();
    let upwind = (mark.x - start.x) * from.sin() + (mark.y - start.y) * from.cos() - radius;
    let latest = (scenario.duration - linger_s).max(APPROACH_LIMIT_S);
    if upwind <= 0.0 {
        return APPROACH_LIMIT_S;
    }
    if lightest.is_nan() || lightest <= 0.0 {
        return latest;
    }
    (DEADLINE_FACTOR * upwind / (BEST_VMG_PER_WIND * lightest)).clamp(APPROACH_LIMIT_S, latest)
}

/// What one run of station keeping showed.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct StationRun {
    /// When the boat first came within the radius, s (`None`: it never did).
    pub arrived_s: Option<f64>,
    /// Share of the window's steps inside the radius.
    pub inside: f64,
    /// Farthest distance from the mark in the window, m.
    pub farthest_m: f64,
    /// Changes of tack begun in the window.
    pub orders: u32,
    /// Attempts of those that failed (a timeout or a stall seen).
    pub failed_attempts: u32,
}

/// Sails `setup` with `strategy` and `seed` until the station window ends.
pub fn sail_station(
    setup: &Setup,
    station: &Station,
    strategy: Strategy,
    seed: u64,
) -> Result<StationRun, String> {
    let window = (WINDOW_START_S, station.linger_s - WINDOW_END_MARGIN_S);
    let opts = SimOptions {
        seed,
        duration: station.deadline_s + station.linger_s,
        strategy,
        ..SimOptions::default()
    };
    let mut sail = Sail::new(setup, &opts)?;
    let steps = (opts.duration * opts.control_hz).round() as u64;
    let mut run = StationRun {
        arrived_s: None,
        inside: 0.0,
        farthest_m: 0.0,
        orders: 0,
        failed_attempts: 0,
    };
    let (mut inside, mut counted) = (0u64, 0u64);
    for _ in 0..steps {
        let out = sail.step();
        let t = sail.truth();
        if run.arrived_s.is_none() {
            if out
                .nav
                .events
                .iter()
                .any(|e| matches!(e, NavEvent::StationReached { .. }))
            {
                run.arrived_s = Some(t.time);
            } else if t.time > station.deadline_s {
                break;
            }
        }
        let Some(t0) = run.arrived_s else {
            continue;
        };
        let since = t.time - t0;
        if since >= window.1 {
            break;
        }
        if since <= window.0 {
            continue;
        }
        for e in &out.helm_events {
            match e {
                HelmEvent::AttemptStarted { attempt: 1, .. } => run.orders += 1,
                HelmEvent::AttemptFailed { .. } => run.failed_attempts += 1,
                _ => {}
            }
        }
        let d = (t.x - station.mark.x).hypot(t.y - station.mark.y);
        counted += 1;
        inside += u64::from(d <= station.radius);
        run.farthest_m = run.farthest_m.max(d);
    }
    if counted > 0 {
        run.inside = inside as f64 / counted as f64;
    }
    Ok(run)
}

/// One day and strategy over its seeds.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct StationCell {
    /// The day's name.
    pub scenario: String,
    /// The strategy's name.
    pub strategy: String,
    /// Runs that reached the station by the day's deadline.
    pub runs: usize,
    /// Of those, the runs that arrived after [`APPROACH_LIMIT_S`].
    pub late: usize,
    /// Runs that never did (by the deadline).
    pub missing: usize,
    /// The day's deadline for the approach, s ([`approach_deadline`]).
    pub deadline_s: f64,
    /// When the runs that arrived did, s after the start.
    pub arrival_s: Estimate,
    /// Share of the window inside the radius, over the runs.
    pub inside: Estimate,
    /// The lowest run's share.
    pub worst_inside: f64,
    /// Farthest from the mark, the mean over runs of each run's farthest, m.
    pub farthest_m: Estimate,
    /// The farthest any run strayed, m.
    pub farthest_max_m: f64,
    /// Changes of tack per run in the window.
    pub orders_per_run: Estimate,
    /// Failed attempts per change of tack (over all runs' orders).
    pub failed_per_order: f64,
}

impl StationCell {
    /// The figures of `runs`, the runs of one day and strategy, whose deadline was
    /// `deadline_s`.
    pub fn of(scenario: &str, strategy: &str, deadline_s: f64, runs: &[StationRun]) -> Self {
        let reached: Vec<&StationRun> = runs.iter().filter(|r| r.arrived_s.is_some()).collect();
        let col = |f: fn(&StationRun) -> f64| reached.iter().map(|r| f(r)).collect::<Vec<_>>();
        let orders: u32 = reached.iter().map(|r| r.orders).sum();
        let failed: u32 = reached.iter().map(|r| r.failed_attempts).sum();
        Self {
            scenario: scenario.to_string(),
            strategy: strategy.to_string(),
            runs: reached.len(),
            late: reached
                .iter()
                .filter(|r| r.arrived_s.is_some_and(|t| t > APPROACH_LIMIT_S))
                .count(),
            missing: runs.len() - reached.len(),
            deadline_s,
            arrival_s: Estimate::of(&col(|r| r.arrived_s.unwrap_or(f64::NAN))),
            inside: Estimate::of(&col(|r| r.inside)),
            worst_inside: col(|r| r.inside).into_iter().fold(f64::NAN, f64::min),
            farthest_m: Estimate::of(&col(|r| r.farthest_m)),
            farthest_max_m: col(|r| r.farthest_m).into_iter().fold(f64::NAN, f64::max),
            orders_per_run: Estimate::of(&col(|r| f64::from(r.orders))),
            failed_per_order: if orders > 0 {
                f64::from(failed) / f64::from(orders)
            } else {
                0.0
            },
        }
    }
}

/// The whole measurement.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct StationResults {
    /// [`SCHEMA`].
    pub schema: &'static str,
    /// The mission's name.
    pub mission: String,
    /// The station's radius, m.
    pub radius_m: f64,
    /// Seeds per day and strategy.
    pub seeds: u64,
    /// The first seed.
    pub first_seed: u64,
    /// One per day and strategy, days in order, strategies in order within a day.
    pub cells: Vec<StationCell>,
}

/// Measures station keeping on every setup (each with the same mission) for `strategies`,
/// seeds `first_seed ..`, on `threads` threads.
pub fn measure(
    setups: &[Setup],
    strategies: &[Strategy],
    (first_seed, seeds): (u64, u64),
    threads: usize,
) -> Result<StationResults, String> {
    let first = setups
        .first()
        .ok_or_else(|| "--station: no day to sail".to_string())?;
    // One mission, but each day its own deadline.
    let stations = setups
        .iter()
        .map(Station::of)
        .collect::<Result<Vec<_>, _>>()?;
    let station = stations[0];
    let jobs: Vec<(usize, usize, u64)> = (0..setups.len())
        .flat_map(|d| {
            (0..strategies.len())
                .flat_map(move |s| (first_seed..first_seed + seeds).map(move |k| (d, s, k)))
        })
        .collect();
    let runs = super::parallel_map(threads, &jobs, &|_| {}, |&(d, s, seed)| {
        sail_station(&setups[d], &stations[d], strategies[s], seed)
    })?;
    let per_cell = usize::try_from(seeds).map_err(|e| format!("--seeds: {e}"))?;
    let cells = jobs
        .chunks(per_cell)
        .zip(runs.chunks(per_cell))
        .map(|(j, r)| {
            let (d, s, _) = j[0];
            StationCell::of(
                &setups[d].scenario.name,
                &strategies[s].name(),
                stations[d].deadline_s,
                r,
            )
        })
        .collect();
    Ok(StationResults {
        schema: SCHEMA,
        mission: first.mission.name().to_string(),
        radius_m: station.radius,
        seeds,
        first_seed,
        cells,
    })
}

/// `eval --station MISSION`: every day of `scenarios` sailed with `mission` by the boat
/// configuration's strategy and the paper's, over `opts`' seeds and threads.
pub fn command(
    scenarios: Vec<Scenario>,
    mission: &Path,
    boat: &BoatConfig,
    opts: &EvalOptions,
) -> Result<StationResults, String> {
    super::check(opts)?;
    refuse_unused(opts)?;
    let setups = scenarios
        .into_iter()
        .map(|s| Setup::with_scenario(s, mission, boat.clone()))
        .collect::<Result<Vec<_>, _>>()?;
    let configured = setups
        .first()
        .map_or(boat.tack.strategy, |s| s.boat.tack.strategy);
    let mut strategies = vec![configured];
    if configured != Strategy::Paper {
        strategies.push(Strategy::Paper);
    }
    measure(
        &setups,
        &strategies,
        (opts.first_seed, opts.seeds),
        opts.threads,
    )
}

/// The evaluation's flags that station keeping does not take are refused, not ignored: its
/// sails last until the station window ends.
fn refuse_unused(opts: &EvalOptions) -> Result<(), String> {
    let unused = [
        (opts.clairvoyant, "--clairvoyant"),
        (opts.shard.is_some(), "--shard"),
        (opts.duration.is_some(), "--duration"),
    ];
    match unused.iter().find(|(given, _)| *given) {
        Some((_, flag)) => Err(format!("--station: cannot be combined with {flag}")),
        None => Ok(()),
    }
}

impl StationResults {
    /// The table, or the JSON document (schema [`SCHEMA`]).
    pub fn render(&self, json: bool) -> Result<String, String> {
        if json {
            serde_json::to_string_pretty(self)
                .map(|t| t + "\n")
                .map_err(|e| e.to_string())
        } else {
            Ok(self.table())
        }
    }

    /// The table the command prints.
    pub fn table(&self) -> String {
        let mut s = format!(
            "station keeping, mission {}: share of {WINDOW_START_S}..linger-{WINDOW_END_MARGIN_S} s \
             after arrival inside {} m (ground truth), seeds {}..={}\n",
            self.mission,
            self.radius_m,
            self.first_seed,
            self.first_seed + self.seeds - 1
        );
        let _ = writeln!(
            s,
            "arrival by the day's deadline ({APPROACH_LIMIT_S} s, or {DEADLINE_FACTOR} x the \
             best-case beat at {BEST_VMG_PER_WIND} x the lightest wind); late: after \
             {APPROACH_LIMIT_S} s; missing: not by the deadline"
        );
        s.push_str(
            "| day | strategy | runs | arrival s | deadline s | inside | worst run | farthest m (mean) | farthest m (max) | orders/run | failed/order |\n\
             |---|---|---|---|---|---|---|---|---|---|---|\n",
        );
        for c in &self.cells {
            let mut notes = Vec::new();
            if c.late > 0 {
                notes.push(format!("{} late", c.late));
            }
            if c.missing > 0 {
                notes.push(format!("{} missing", c.missing));
            }
            let notes = if notes.is_empty() {
                String::new()
            } else {
                format!(" ({})", notes.join(", "))
            };
            let _ = writeln!(
                s,
                "| {} | {} | {}{notes} | {:.0} ± {:.0} | {:.0} | {:.3} ± {:.3} | {:.3} | {:.1} ± {:.1} | {:.1} | {:.1} | {:.2} |",
                c.scenario,
                c.strategy,
                c.runs,
                c.arrival_s.mean,
                c.arrival_s.ci95,
                c.deadline_s,
                c.inside.mean,
                c.inside.ci95,
                c.worst_inside,
                c.farthest_m.mean,
                c.farthest_m.ci95,
                c.farthest_max_m,
                c.orders_per_run.mean,
                c.failed_per_order,
            );
        }
        s
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn run(inside: f64, farthest_m: f64, orders: u32, failed: u32) -> StationRun {
        StationRun {
            arrived_s: Some(10.0),
            inside,
            farthest_m,
            orders,
            failed_attempts: failed,
        }
    }

    /// The shipped medium-flat scenario with the shipped mission `mission`.
    fn medium_flat(mission: &str) -> Setup {
        let root = concat!(env!("CARGO_MANIFEST_DIR"), "/..");
        Setup::load(
            format!("{root}/assets/scenarios/medium-flat.toml").as_ref(),
            format!("{root}/assets/missions/{mission}.toml").as_ref(),
            BoatConfig::default(),
        )
        .expect("setup")
    }

    #[test]
    fn a_cell_counts_missing_runs_apart_and_keeps_the_worst() {
        let missing = StationRun {
            arrived_s: None,
            ..run(0.0, 0.0, 0, 0)
        };
        let late = StationRun {
            arrived_s: Some(700.0),
            ..run(0.7, 9.0, 10, 3)
        };
        let c = StationCell::of(
            "day",
            "aging",
            900.0,
            &[run(0.9, 6.0, 10, 1), missing, late],
        );
        assert_eq!((c.runs, c.late, c.missing), (2, 1, 1));
        assert!((c.arrival_s.mean - 355.0).abs() < 1e-12);
        assert!((c.inside.mean - 0.8).abs() < 1e-12);
        assert_eq!(c.worst_inside, 0.7);
        assert_eq!(c.farthest_max_m, 9.0);
        assert!((c.failed_per_order - 0.2).abs() < 1e-12);
        let t = StationResults {
            schema: SCHEMA,
            mission: "m".into(),
            radius_m: 5.0,
            seeds: 3,
            first_seed: 1000,
            cells: vec![c],
        }
        .table();
        assert!(
            t.contains("| day | aging | 2 (1 late, 1 missing) | 355 ± 4384 | 900 | 0.800 ± "),
            "{t}"
        );
    }

    #[test]
    fn the_deadline_grows_where_the_wind_is_too_light_to_beat_up_in_time() {
        let mut day = medium_flat("station-keeping").scenario;
        let (start, mark) = (Point::new(0.0, -25.0), Point::new(0.0, 20.0));
        // 40 m upwind to the circle: at 0.13 x 0.5 m/s, 615 s at best; twice that allowed.
        day.weather.wind.speed = 0.5;
        let d = approach_deadline(&day, start, mark, 5.0, 300.0);
        assert!((d - 2.0 * 40.0 / 0.065).abs() < 1e-9, "{d}");
        // A breeze that beats up in time keeps the floor; so does a mark downwind.
        day.weather.wind.speed = 3.0;
        assert_eq!(
            approach_deadline(&day, start, mark, 5.0, 300.0),
            APPROACH_LIMIT_S
        );
        day.weather.wind.speed = 0.5;
        assert_eq!(
            approach_deadline(&day, mark, start, 5.0, 300.0),
            APPROACH_LIMIT_S
        );
        // Never so late that the linger would outlast the day; a calm gets the latest.
        day.weather.wind.speed = 0.1;
        assert_eq!(
            approach_deadline(&day, start, mark, 5.0, 300.0),
            day.duration - 300.0
        );
        day.weather.wind.speed = 0.0;
        assert_eq!(
            approach_deadline(&day, start, mark, 5.0, 300.0),
            day.duration - 300.0
        );
        // A lull keyframed within the first 600 s counts; one later does not.
        day.weather.wind.speed = 3.0;
        let mut lull = drivers::sim::scenario::Keyframe {
            time: 400.0,
            wind_speed: Some(0.5),
            wind_direction: None,
            gust_strength: None,
            shift_amplitude: None,
            wave_height: None,
            wave_period: None,
        };
        day.weather.keyframes = vec![lull.clone()];
        assert!(approach_deadline(&day, start, mark, 5.0, 300.0) > 1200.0);
        lull.time = 700.0;
        day.weather.keyframes = vec![lull];
        assert_eq!(
            approach_deadline(&day, start, mark, 5.0, 300.0),
            APPROACH_LIMIT_S
        );
    }

    #[test]
    fn flags_station_keeping_does_not_take_are_refused() {
        let boat = BoatConfig::default();
        let mission = Path::new("/nonexistent/mission.toml");
        let ok = EvalOptions::default();
        for (opts, flag) in [
            (
                EvalOptions {
                    clairvoyant: true,
                    ..ok.clone()
                },
                "--clairvoyant",
            ),
            (
                EvalOptions {
                    duration: Some(60.0),
                    ..ok.clone()
                },
                "--duration",
            ),
        ] {
            let e = command(Vec::new(), mission, &boat, &opts).expect_err("refused");
            assert_eq!(e, format!("--station: cannot be combined with {flag}"));
        }
        let e = command(Vec::new(), mission, &boat, &ok).expect_err("no day");
        assert!(e.contains("no day to sail"), "{e}");
    }

    #[test]
    fn a_mission_without_a_station_is_refused_by_name() {
        let e = Station::of(&medium_flat("paper-trial")).expect_err("no station");
        assert!(e.contains("has no keep_station task"), "{e}");
        let s = Station::of(&medium_flat("station-keeping")).expect("station");
        assert_eq!((s.radius, s.linger_s), (5.0, 300.0));
        // S is 40 m north of HOME; the local frame is centred between them.
        assert!((s.mark.y - 20.0).abs() < 0.1, "{:?}", s.mark);
    }

    #[test]
    fn a_run_is_measured_on_the_window_after_arrival() {
        let setup = medium_flat("station-keeping");
        let station = Station {
            linger_s: 60.0,
            ..Station::of(&setup).expect("station")
        };
        assert_eq!(station.deadline_s, APPROACH_LIMIT_S);
        let r = sail_station(&setup, &station, Strategy::Aging, 3).expect("sail");
        let t0 = r.arrived_s.expect("arrived");
        assert!(t0 > 5.0 && t0 < 200.0, "{t0}");
        assert!(r.inside > 0.0 && r.inside <= 1.0, "{r:?}");
        assert!(r.farthest_m > 0.0 && r.farthest_m < 20.0, "{r:?}");
    }
}
