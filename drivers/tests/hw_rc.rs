//! The RC multiplexer's selector state machine, fed with edge timestamps.

use drivers::Controller;
use drivers::hw::rc::{Edge, RcMux, RcSettings};

/// Feeds pulses of `width` us every 20 ms from `t0` for `n` frames; returns the end time.
fn pulses(m: &mut RcMux, t0: u64, width: u64, n: u64) -> u64 {
    let mut t = t0;
    for _ in 0..n {
        m.edge(Edge::Rising, t);
        m.edge(Edge::Falling, t + width);
        t += 20_000;
    }
    t
}

#[test]
fn no_pulse_ever_is_the_autopilot() {
    let m = RcMux::new(RcSettings::default());
    assert_eq!(m.controller(0), Controller::Autopilot);
    assert_eq!(m.controller(10_000_000), Controller::Autopilot);
}

#[test]
fn long_pulses_hand_control_to_the_human_and_silence_hands_it_back() {
    let mut m = RcMux::new(RcSettings::default());
    let t = pulses(&mut m, 1_000, 1900, 10);
    assert_eq!(m.pulse_width(t), Some(1900));
    assert_eq!(m.controller(t), Controller::Human);
    // The last falling edge was at t - 20000 + 1900; 0.1 s later still human, then not.
    let last = t - 20_000 + 1900;
    assert_eq!(m.controller(last + 100_000), Controller::Human);
    assert_eq!(m.controller(last + 100_001), Controller::Autopilot);
    // Short pulses: the autopilot, at once.
    let t = pulses(&mut m, t, 1100, 1);
    assert_eq!(m.controller(t), Controller::Autopilot);
    // Exactly 1500 us is not above 1500.
    let t = pulses(&mut m, t, 1500, 1);
    assert_eq!(m.controller(t), Controller::Autopilot);
    let t = pulses(&mut m, t, 1501, 1);
    assert_eq!(m.controller(t), Controller::Human);
}

#[test]
fn glitches_and_missed_edges_are_ignored() {
    let mut m = RcMux::new(RcSettings::default());
    // A falling edge first (started mid-pulse): no pulse.
    m.edge(Edge::Falling, 500);
    assert_eq!(m.pulse_width(500), None);
    // A 20 us spike and a 5 ms "pulse" (a missed falling edge) are glitches.
    m.edge(Edge::Rising, 1_000);
    m.edge(Edge::Falling, 1_020);
    m.edge(Edge::Rising, 2_000);
    m.edge(Edge::Falling, 7_000);
    assert_eq!(m.glitches(), 2);
    assert_eq!(m.controller(7_000), Controller::Autopilot);
    // Two rising edges: the second one starts the pulse.
    m.edge(Edge::Rising, 10_000);
    m.edge(Edge::Rising, 30_000);
    m.edge(Edge::Falling, 31_800);
    assert_eq!(m.pulse_width(31_800), Some(1800));
    assert_eq!(m.controller(31_800), Controller::Human);
    // A glitch does not refresh the human's pulse: it still times out.
    m.edge(Edge::Rising, 100_000);
    m.edge(Edge::Falling, 100_010);
    assert_eq!(m.controller(131_801), Controller::Autopilot);
}

#[test]
fn settings_change_threshold_and_timeout() {
    let mut m = RcMux::new(RcSettings {
        human_above_us: 1700,
        timeout_us: 50_000,
        ..RcSettings::default()
    });
    let t = pulses(&mut m, 0, 1600, 1);
    assert_eq!(m.controller(t), Controller::Autopilot);
    let t = pulses(&mut m, t, 1800, 1);
    let last = t - 20_000 + 1800;
    assert_eq!(m.controller(last + 50_000), Controller::Human);
    assert_eq!(m.controller(last + 50_001), Controller::Autopilot);
}
