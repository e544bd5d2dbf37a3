//! Station keeping on the real physics (`eval::station`), on generated days never tuned on:
//! the boat stays inside its 5 m circle far more than three quarters of the time.
//!
//! Before the keep_station pattern kept itself upwind, turned back on the position a second
//! ahead and turned downwind ways back through downwind (4 seeds from 1000, day seed 6):
//! shifty-6-0 0.786 inside (worst run 0.769), strong-gusty-6-0 0.794 (0.712); after: 0.929
//! (0.903) and 0.915 (0.886).

use autopilot::config::BoatConfig;
use autopilot::eval::station::measure;
use autopilot::helm::Strategy;
use autopilot::sim::Setup;
use std::path::Path;

#[test]
fn the_boat_keeps_inside_its_circle_on_days_it_was_not_tuned_on() {
    let mission = Path::new(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../assets/missions/station-keeping.toml"
    ));
    let mut setups = Vec::new();
    for family in ["shifty", "strong-gusty"] {
        for day in drivers::sim::family::family(family)
            .expect("family")
            .days(6, 1)
        {
            setups.push(Setup::with_scenario(day, mission, BoatConfig::default()).expect("setup"));
        }
    }
    let r = measure(&setups, &[Strategy::Aging], (1000, 4), 2).expect("measured");
    for c in &r.cells {
        assert_eq!((c.runs, c.missing), (4, 0), "{}", r.table());
        assert!(c.inside.mean >= 0.86, "{}", r.table());
        assert!(c.worst_inside >= 0.8, "{}", r.table());
        assert!(c.farthest_max_m < 12.0, "{}", r.table());
    }
}

/// In a steady 0.5 m/s breeze the boat cannot beat the 40 m to the station in 600 s (its best
/// close-hauled speed made good is about 0.065 m/s, `eval::station::BEST_VMG_PER_WIND`): the
/// day's deadline is twice that best case, the runs that arrive after 600 s count as late, not
/// missing, and their window is measured. Measured (seeds 1000-1003, aging): deadline 1231 s,
/// arrivals 698 ± 251 s, 3 of 4 late, none missing.
#[test]
fn in_light_air_the_deadline_follows_the_wind_and_late_arrivals_are_counted_apart() {
    let root = concat!(env!("CARGO_MANIFEST_DIR"), "/..");
    let mission = format!("{root}/assets/missions/station-keeping.toml");
    let mut day = drivers::Scenario::load(format!("{root}/assets/scenarios/light-flat.toml"))
        .expect("scenario");
    day.name = "steady-0.5".into();
    day.weather.wind.speed = 0.5;
    day.weather.wind.gust_strength = 0.0;
    day.weather.wind.direction_noise = 0.0;
    let setup =
        Setup::with_scenario(day, Path::new(&mission), BoatConfig::default()).expect("setup");
    let r = measure(&[setup], &[Strategy::Aging], (1000, 4), 2).expect("measured");
    let c = &r.cells[0];
    assert!(
        c.deadline_s > 1200.0 && c.deadline_s < 1300.0,
        "{}",
        r.table()
    );
    assert_eq!((c.runs, c.missing), (4, 0), "{}", r.table());
    assert!(c.late >= 2, "{}", r.table());
    assert!(c.arrival_s.mean > 600.0, "{}", r.table());
}
