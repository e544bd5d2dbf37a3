//! SeaJibe against BasicJibe in a chop, on the simulated boat: the jibe that carries its way
//! (the sail drawing, the rudder at its angle to the flow instead of full lock) is quicker
//! than the paper's jibe, on generated chop days of a tuning day seed (never the
//! evaluation's day seed 101 nor its seeds 1-100).

mod common;

use autopilot::sim::{Setup, SimOptions, SimReport, run};

/// Day `day` of the family with day seed `day_seed`, the paper's mission, the helm carrying
/// both jibes.
fn setup(family_name: &str, day_seed: u64, day: u64) -> Setup {
    let mut setup = common::generated_day(family_name, day_seed, day);
    setup.boat.tack.procedures = vec!["BasicJibe".to_owned(), "SeaJibe".to_owned()];
    setup
}

/// One sail of `duration` s always with `procedure`.
fn sail_fixed(setup: &Setup, procedure: &str, seed: u64, duration: f64) -> SimReport {
    let opts = SimOptions {
        seed,
        duration,
        strategy: format!("fixed:{procedure}").parse().expect("strategy"),
        ..SimOptions::default()
    };
    run(setup, &opts).expect("sail")
}

/// Mean time per completed tack order and the orders left unfinished, over the seeds (300 s
/// sails of day seed 3).
fn sail(family_name: &str, day: u64, procedure: &str, seeds: std::ops::Range<u64>) -> (f64, usize) {
    let setup = setup(family_name, 3, day);
    let (mut total, mut orders, mut unfinished) = (0.0, 0, 0);
    for seed in seeds {
        let report = sail_fixed(&setup, procedure, seed, 300.0);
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

/// In 6-7 m/s the jibe came round at 80-90 deg/s; the heading controller taking over swung the
/// bow on through the new course into irons, the boat blown astern, and every jibe after that
/// timed out (strong-gusty-2-0, seed 1003, from 268 s; 24 failed attempts in 1800 s). The
/// breeze's two guards (past dead downwind a fast swing gives up most of the rudder's lead;
/// from near hull speed the sheet is eased 0.1) keep it out: without both this fails.
#[test]
fn sea_jibe_does_not_swing_into_irons_in_a_breeze() {
    let report = sail_fixed(&setup("strong-gusty", 2, 0), "SeaJibe", 1003, 400.0);
    let o = &report.tack_orders;
    assert!(o.completed >= 6, "{o:?}");
    assert_eq!(o.unfinished, 0, "{o:?}");
    assert_eq!(o.failed_attempts_per_order, Some(0.0), "{o:?}");
}
