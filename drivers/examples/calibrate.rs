//! Calibration printouts, not checks: the polar, the manoeuvre rates and a tack trace, printed
//! for re-tuning the constants of `sim::hull`. Run with
//! `cargo run --release -p drivers --example calibrate` (`SCEN` and `SEED` pick the trace).
//! The checks themselves are the tests `polar.rs` and `manoeuvres.rs`.
#[path = "../tests/common/mod.rs"]
mod common;
use common::*;

fn print_polar() {
    for (tws, area) in [(1.5, 0.6), (2.0, 0.6), (3.1, 0.6), (4.0, 0.6)] {
        let sc = steady(tws, area, 0.0, 1.3);
        let mut line = format!("{tws:>4}:");
        for twa in [
            25.0, 30.0, 35.0, 40.0, 45.0, 50.0, 60.0, 75.0, 90.0, 110.0, 135.0, 150.0,
        ] {
            let (v, r) = steady_speed(&sc, 360.0 - twa, 120.0, 1);
            line += &format!(" {twa}:{v:.2}({r:.0})");
        }
        println!("{line}");
    }
}

fn print_manoeuvres() {
    for name in [
        "medium-flat",
        "light-chop",
        "light-flat",
        "strong-gusty",
        "shifty",
    ] {
        let sc = scenario(name);
        for kind in [
            Manoeuvre::BasicTack,
            Manoeuvre::TackIncreaseAngleToWind,
            Manoeuvre::BasicJibe,
        ] {
            let (rate, mean) = success_rate(&sc, kind, 0..30);
            println!("{name} {kind:?}: {:.0}% mean {mean:.1} s", rate * 100.0);
        }
    }
}

fn print_tack_trace() {
    use drivers::{Boat, Simulator};
    let name = std::env::var("SCEN").unwrap_or_else(|_| "light-chop".into());
    let seed: u64 = std::env::var("SEED")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(3);
    let sc = scenario(&name);
    let (v, _) = steady_speed(&sc, 310.0, 120.0, 1);
    println!("{name} close hauled: {v:.2}");
    let mut sim = Simulator::new(&sc, start(310.0, 0.6), Vec::new(), seed);
    for _ in 0..200 {
        let t = sim.truth();
        sim.command(hold_heading(&t, 310.0));
        sim.advance(0.1);
    }
    for i in 0..150 {
        let t = sim.truth();
        let awa = sim.readings().vane.map_or(0.0, |v| v.apparent_wind_angle);
        if i % 3 == 0 {
            println!(
                "{:5.1} hdg {:6.1} u {:5.2} v {:5.2} r {:6.1} awa {:6.1} vane {:6.1} rud {:5.1} inflow {:4.2} raoa {:6.1} tws {:4.2} twd {:5.1}",
                t.time,
                t.heading,
                t.speed_through_water,
                t.sway,
                t.yaw_rate,
                t.apparent_wind.angle,
                awa,
                t.rudder,
                t.rudder_inflow,
                t.rudder_angle_of_attack,
                t.true_wind.speed,
                t.true_wind.direction
            );
        }
        sim.command(drivers::Commands {
            rudder_deg: 40.0,
            sheet: drivers::sim::human::trim_for(awa),
        });
        sim.advance(0.1);
    }
}

fn main() {
    print_polar();
    print_manoeuvres();
    print_tack_trace();
}
