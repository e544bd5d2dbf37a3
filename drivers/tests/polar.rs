//! The steady polar: speed at a true wind angle with a P helmsman holding the heading and the
//! sheet from the reference sail table (sets 2 and 3), wind from the north, no gusts, flat water.
//!
//! Calibration targets (facts section 4): about 0.75 m/s close hauled at 50 deg in 2 m/s; no
//! steady sailing inside the no-go zone; the reference polar's shape (fastest on a reach).
//! Measured with the committed constants (m/s):
//!
//! | TWS | 25 | 30 | 35 | 40 | 45 | 50 | 60 | 75 | 90 | 110 | 135 | 150 |
//! |---|---|---|---|---|---|---|---|---|---|---|---|---|
//! | 1.5 | .18 | .27 | .36 | .45 | .54 | .61 | .69 | .77 | .78 | .75 | .66 | .63 |
//! | 2.0 | .24 | .36 | .48 | .60 | .71 | .81 | .90 | .97 | .98 | .96 | .86 | .83 |
//! | 3.1 | .37 | .54 | .73 | .89 | 1.02 | 1.10 | 1.18 | 1.24 | 1.25 | 1.24 | 1.17 | 1.16 |
//! | 4.0 | .47 | .68 | .91 | 1.07 | 1.18 | 1.24 | 1.32 | 1.36 | 1.39 | 1.38 | 1.33 | 1.33 |
mod common;
use common::*;

fn speed(tws: f64, twa: f64) -> f64 {
    // Starboard tack: wind from the north over the starboard bow.
    steady_speed(&steady(tws, 0.6, 0.0, 1.3), 360.0 - twa, 120.0, 1).0
}

#[test]
fn close_hauled_in_two_metres_a_second_makes_about_three_quarters() {
    let v = speed(2.0, 50.0);
    assert!((0.68..=0.88).contains(&v), "{v}");
}

#[test]
fn polar_has_the_reference_shape() {
    let close = speed(2.0, 50.0);
    let reach = speed(2.0, 90.0);
    let run = speed(2.0, 150.0);
    assert!(reach > close * 1.1, "reach {reach} close {close}");
    assert!(run < reach && run > close * 0.8, "run {run}");
    // More wind, more speed, but never far past hull speed.
    let strong = speed(4.0, 90.0);
    assert!(strong > reach && strong < 1.5, "{strong}");
    // A stronger breeze at a fine angle (VPP: 1.107 m/s at 33 deg in 3.1 m/s; ours is slower
    // there because of the no-go zone, faster at 45-50 deg).
    let fine = speed(3.1, 33.0);
    assert!((0.5..=1.0).contains(&fine), "{fine}");
    assert!(speed(3.1, 50.0) > 1.0);
}

#[test]
fn no_steady_sailing_inside_the_no_go_zone() {
    let v50 = speed(2.0, 50.0);
    let v25 = speed(2.0, 25.0);
    assert!(v25 < 0.35 * v50, "25 deg: {v25} vs 50 deg: {v50}");
    // Pinching does not pay: the speed made to windward at 30 deg is lower than at 45.
    let vmg = |twa: f64| speed(2.0, twa) * twa.to_radians().cos();
    assert!(vmg(30.0) < vmg(45.0), "{} {}", vmg(30.0), vmg(45.0));
}

#[test]
fn nearly_balanced_on_a_reach() {
    // Rudder centred at 90 deg true: the boat neither spins up nor bears away hard; the
    // steady rudder the helmsman needs on every point is small.
    let sc = steady(2.0, 0.6, 0.0, 1.3);
    let mut sim = drivers::Simulator::new(&sc, start(270.0, 0.8), Vec::new(), 1);
    use drivers::Boat;
    for _ in 0..300 {
        let t = sim.truth();
        sim.command(drivers::Commands {
            rudder_deg: 0.0,
            sheet: drivers::sim::human::trim_for(t.apparent_wind.angle),
        });
        sim.advance(0.1);
    }
    let t = sim.truth();
    let twa = sailing::signed_difference(0.0, t.heading);
    assert!(
        (50.0..=130.0).contains(&twa),
        "after 30 s rudder centred: twa {twa}"
    );
    assert!(t.speed_through_water > 0.4, "{}", t.speed_through_water);
    for twa in [50.0, 90.0, 135.0] {
        let (_, rudder) = steady_speed(&sc, 360.0 - twa, 90.0, 1);
        assert!(rudder < 4.0, "{twa}: {rudder}");
    }
}
