//! Light air: a slow tack that keeps turning is neither cut by the timeout nor taken for a
//! stall in irons; one that stops head to wind still is. And credit after a cut: a success
//! straight after a cut attempt that had nearly done the tack is the cut one's.

use autopilot::config::BoatConfig;
use autopilot::helm::selector::{RankedEntry, Scripted};
use autopilot::helm::{Helm, HelmEvent, HelmInput, Mode, Order, Strategy};
use sailing::{Tack, wrap_180, wrap_360};

/// A drifter: the bow turns at `rate` degrees a second per unit of rudder fraction until
/// `stop_at` (a compass heading it cannot turn past, head to wind or wherever), the speed is
/// `speed_at_order` until the order and `speed_in_tack` after, the wind from the north.
struct Drifter {
    heading: f64,
    time: f64,
    rate: f64,
    stop_at: Option<f64>,
    speed_at_order: f64,
    speed_in_tack: f64,
    /// After the first failure, the bow falls off by itself at this rate (degrees a second,
    /// towards the new tack): a puff fills in, whatever the rudder.
    falls_off_after_cut: Option<f64>,
    cut: bool,
}

impl Drifter {
    fn awa(&self) -> f64 {
        wrap_180(-self.heading)
    }

    /// Sails `seconds` of an order to tack onto starboard from close hauled on port (heading
    /// 050), after 5 s of holding; returns the events.
    fn tack(&mut self, helm: &mut Helm, seconds: f64) -> Vec<HelmEvent> {
        let mut rng = Scripted::new(vec![0.9]);
        let mut events = Vec::new();
        let steps = ((seconds + 5.0) * 10.0) as usize;
        for i in 0..steps {
            let ordered = i >= 50;
            let input = HelmInput {
                time: self.time,
                heading: self.heading,
                apparent_wind_angle: self.awa(),
                // The first step of the order still has the speed of before.
                speed: if i > 50 {
                    self.speed_in_tack
                } else {
                    self.speed_at_order
                },
                mode: Mode::Auto,
                order: if ordered {
                    Order::ChangeTack {
                        to: Tack::Starboard,
                    }
                } else {
                    Order::Hold { heading: 50.0 }
                },
            };
            let out = helm.step(&input, &mut rng);
            self.cut |= out
                .events
                .iter()
                .any(|e| matches!(e, HelmEvent::AttemptFailed { .. }));
            if let (true, Some(rate)) = (self.cut, self.falls_off_after_cut) {
                self.heading = wrap_360(self.heading - rate * 0.1);
            } else if ordered && let Some(c) = out.command {
                // Towards starboard tack the bow turns to port (negative rudder) through the
                // wind.
                let turn = self.rate * (c.rudder_deg / 40.0) * 0.1;
                let next = wrap_360(self.heading + turn);
                self.heading = match self.stop_at {
                    Some(stop) if wrap_180(next - stop) < 0.0 && turn < 0.0 => stop,
                    _ => next,
                };
            }
            let done = out
                .events
                .iter()
                .any(|e| matches!(e, HelmEvent::TackCompleted { .. }));
            events.extend(out.events);
            if done {
                break;
            }
            self.time += 0.1;
        }
        events
    }
}

fn drifter(rate: f64, stop_at: Option<f64>) -> Drifter {
    Drifter {
        heading: 50.0,
        time: 0.0,
        rate,
        stop_at,
        speed_at_order: 0.3,
        // A drifter's tack: a fifth of the speed it had, below the stall speed (a quarter).
        speed_in_tack: 0.06,
        falls_off_after_cut: None,
        cut: false,
    }
}

fn helm(strategy: Strategy, in_irons: bool) -> Helm {
    let mut c = BoatConfig::default();
    c.tack.procedures = vec!["BasicTack".into(), "BasicJibe".into()];
    c.tack.exploration = 0.0;
    c.tack.strategy = strategy;
    c.tack.aging.in_irons = in_irons;
    Helm::new(&c.helm_params()).expect("helm")
}

fn failures(events: &[HelmEvent]) -> Vec<(&'static str, f64, bool)> {
    events
        .iter()
        .filter_map(|e| match e {
            HelmEvent::AttemptFailed {
                procedure,
                duration,
                in_irons,
                ..
            } => Some((*procedure, *duration, *in_irons)),
            _ => None,
        })
        .collect()
}

/// What the strategy recorded of the procedure at `position`.
fn record(ranking: &[RankedEntry], position: usize) -> RankedEntry {
    ranking
        .iter()
        .find(|r| r.procedure == position)
        .cloned()
        .expect("every procedure is ranked")
}

fn successes(events: &[HelmEvent]) -> Vec<(&'static str, f64)> {
    events
        .iter()
        .filter_map(|e| match e {
            HelmEvent::AttemptSucceeded {
                procedure,
                duration,
                ..
            } => Some((*procedure, *duration)),
            _ => None,
        })
        .collect()
}

/// From 050 to 310 (close hauled on port, the window's edge) is 100 degrees: at 5 degrees a
/// second, 20 s, longer than the aging strategy's cold-start timeout (15 s), slower than
/// its stall speed all the way.
#[test]
fn a_slow_tack_still_turning_is_neither_cut_nor_taken_for_a_stall() {
    let mut h = helm(Strategy::Aging, true);
    assert_eq!(h.selector().timeout(), 15.0);
    let events = drifter(5.0, None).tack(&mut h, 40.0);
    assert_eq!(failures(&events), vec![], "{events:?}");
    let ok = successes(&events);
    assert_eq!(ok.len(), 1, "{events:?}");
    assert_eq!(ok[0].0, "BasicTack");
    assert!((19.0..=21.0).contains(&ok[0].1), "{ok:?}");
}

/// The same drifter stopped head to wind (heading 000) stops turning: the stall watcher sees
/// it; without the watcher the cold-start timeout cuts it at 15 s, not later.
#[test]
fn a_tack_that_stops_turning_is_still_cut() {
    let mut h = helm(Strategy::Aging, true);
    let events = drifter(5.0, Some(0.0)).tack(&mut h, 30.0);
    let f = failures(&events);
    let (procedure, duration, in_irons) = f.first().copied().expect("a failure");
    assert_eq!(procedure, "BasicTack");
    // Head to wind after 10 s, then 1.5 s of no progress and the 2 s dwell.
    assert!(in_irons && (12.0..=14.5).contains(&duration), "{f:?}");

    let mut h = helm(Strategy::Aging, false);
    let events = drifter(5.0, Some(0.0)).tack(&mut h, 30.0);
    let f = failures(&events);
    let (_, duration, in_irons) = f.first().copied().expect("a failure");
    assert!(!in_irons && (duration - 15.0).abs() < 0.15, "{f:?}");
}

/// The paper's strategy keeps its one timeout (Algorithm 1): the slow tack is cut at 30 s.
#[test]
fn the_papers_timeout_is_not_stretched() {
    let mut h = helm(Strategy::Paper, false);
    let events = drifter(3.0, None).tack(&mut h, 40.0);
    let f = failures(&events);
    assert_eq!(f.len(), 1, "{events:?}");
    assert!((f[0].1 - 30.0).abs() < 0.15, "{f:?}");
}

/// Stopped 20 degrees through the wind (heading 340), the tack is cut; the jibe that takes
/// over "succeeds" 2.5 s later because the bow falls off onto the new tack by itself. The
/// aging strategy records one success of BasicTack, its time the sum of both, and nothing
/// for the jibe, neither a near-zero time nor a failure of the tack that had nearly done it.
#[test]
fn a_success_straight_after_a_cut_is_credited_to_the_tack_that_nearly_did_it() {
    let mut h = helm(Strategy::Aging, true);
    let mut boat = Drifter {
        falls_off_after_cut: Some(12.0),
        ..drifter(5.0, Some(340.0))
    };
    let events = boat.tack(&mut h, 40.0);
    let f = failures(&events);
    assert_eq!(f.len(), 1, "{events:?}");
    let (cut_procedure, cut_at, _) = f[0];
    assert_eq!(cut_procedure, "BasicTack");
    let credit = events.iter().find_map(|e| match e {
        HelmEvent::AttemptSucceeded {
            procedure,
            duration,
            credit,
            ..
        } => Some((*procedure, *duration, *credit)),
        _ => None,
    });
    let (procedure, duration, credit) = credit.expect("a success");
    assert_eq!(procedure, "BasicJibe");
    assert!(duration < 3.0, "{duration}");
    let credit = credit.expect("credited");
    assert_eq!((credit.procedure, credit.index), ("BasicTack", 0));
    assert!((credit.duration - (cut_at + duration)).abs() < 1e-9);
    let ranking = h.selector().ranking();
    let [tack, jibe] = [0, 1].map(|p| record(&ranking, p));
    assert_eq!((tack.successes, tack.failures), (1, 0), "{ranking:?}");
    // Its cost: the summed time and the distance made good lost over both attempts.
    assert_eq!(tack.times.len(), 1);
    assert!(tack.times[0] >= cut_at + duration, "{ranking:?}");
    assert!(jibe.times.is_empty(), "{ranking:?}");
}

/// Cut before head to wind (stopped at 010), the tack had not nearly done it: the quick
/// success that follows is the jibe's, and the tack's failure stands.
#[test]
fn a_cut_short_of_the_wind_earns_no_credit() {
    let mut h = helm(Strategy::Aging, true);
    let mut boat = Drifter {
        falls_off_after_cut: Some(30.0),
        ..drifter(5.0, Some(10.0))
    };
    let events = boat.tack(&mut h, 40.0);
    let ranking = h.selector().ranking();
    let [tack, jibe] = [0, 1].map(|p| record(&ranking, p));
    assert_eq!((tack.successes, tack.failures), (0, 1), "{events:?}");
    assert_eq!((jibe.successes, jibe.failures), (1, 0), "{events:?}");
}

/// The paper's Algorithm 1 records what came, as it came: no credit.
#[test]
fn the_papers_strategy_gives_no_credit() {
    let mut h = helm(Strategy::Paper, false);
    let mut boat = Drifter {
        falls_off_after_cut: Some(12.0),
        ..drifter(5.0, Some(340.0))
    };
    let events = boat.tack(&mut h, 60.0);
    assert!(
        events.iter().any(|e| matches!(
            e,
            HelmEvent::AttemptSucceeded {
                procedure: "BasicJibe",
                credit: None,
                ..
            }
        )),
        "{events:?}"
    );
    assert_eq!(record(&h.selector().ranking(), 0).times, vec![45.0]);
}
