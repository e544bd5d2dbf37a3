//! SeaJibe against BasicJibe in a chop, on the simulated boat: the jibe that carries its way
//! (the sail drawing, the rudder at its angle to the flow instead of full lock) is quicker
//! than the paper's jibe, on generated chop days of a tuning day seed (never the
//! evaluation's day seed 101 nor its seeds 1-100).

use autopilot::config::BoatConfig;
use autopilot::sim::{Setup, SimOptions, run};
use drivers::sim::family::family;
use std::path::Path;

/// Mean time per completed tack order and the orders left unfinished, over the seeds.
fn sail(family_name: &str, day: u64, procedure: &str, seeds: std::ops::Range<u64>) -> (f64, usize) {
    let scenario = family(family_name).expect("family").day(3, day);
    let mut setup = Setup::with_scenario(
        scenario,
        Path::new(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../assets/missions/paper-trial.toml"
        )),
        BoatConfig::default(),
    )
    .expect("setup");
    setup.boat.tack.procedures = vec!["BasicJibe".to_owned(), "SeaJibe".to_owned()];
    let (mut total, mut orders, mut unfinished) = (0.0, 0, 0);
    for seed in seeds {
        let opts = SimOptions {
            seed,
            duration: 300.0,
            strategy: format!("fixed:{procedure}").parse().expect("strategy"),
            ..SimOptions::default()
        };
        let report = run(&setup, &opts).expect("sail");
        let o = &report.tack_orders;
        total += o.mean_time_s.expect("orders completed") * o.completed as f64;
        orders += o.completed;
        unfinished += o.unfinished;
    }
    (total / orders as f64, unfinished)
}

#[test]
fn sea_jibe_is_quicker_than_the_papers_jibe_in_a_chop() {
    for (family_name, day) in [("light-chop", 0), ("swell", 2)] {
        let (jibe, _) = sail(family_name, day, "BasicJibe", 1000..1003);
        let (sea, unfinished) = sail(family_name, day, "SeaJibe", 1000..1003);
        assert_eq!(unfinished, 0, "{family_name}-3-{day}");
        assert!(
            sea < 0.93 * jibe,
            "{family_name}-3-{day}: SeaJibe {sea:.2} s per order against BasicJibe {jibe:.2} s"
        );
    }
}
