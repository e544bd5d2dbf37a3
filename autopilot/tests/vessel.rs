//! The vessel on the simulated boat: modes, takeover, failsafe, commands and parameters.

use autopilot::config::BoatConfig;
use autopilot::helm::HelmState;
use autopilot::helm::Strategy;
use autopilot::modes::{ChannelDemand, InControl, ModeConfig, ModeEvent, VehicleMode};
use autopilot::navigation::events::NavEvent;
use autopilot::sim::Setup;
use autopilot::vessel::{CommandOutcome, GroundCommand, Vessel, VesselStep};
use drivers::boat::Boat;
use drivers::sim::Simulator;
use std::path::Path;

struct Rig {
    sim: Simulator,
    vessel: Vessel,
}

impl Rig {
    fn new() -> Self {
        Self::sailing("medium-flat", false)
    }

    /// The paper's mission in a scenario, with the paper's selector or the configured one.
    fn sailing(scenario: &str, configured: bool) -> Self {
        Self::with_modes(scenario, configured, ModeConfig::default())
    }

    /// [`sailing`](Self::sailing) with these mode settings.
    fn with_modes(scenario: &str, configured: bool, modes: ModeConfig) -> Self {
        let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../assets");
        let boat = BoatConfig::load(root.join("boat.toml")).expect("boat");
        Self::with_boat(scenario, configured, modes, boat)
    }

    /// [`with_modes`](Self::with_modes) with this boat configuration.
    fn with_boat(scenario: &str, configured: bool, modes: ModeConfig, boat: BoatConfig) -> Self {
        let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../assets");
        let setup = Setup::load(
            &root.join(format!("scenarios/{scenario}.toml")),
            &root.join("missions/paper-trial.toml"),
            boat,
        )
        .expect("setup");
        let sim = setup.simulator(1);
        let strategy = if configured {
            setup.boat.tack.strategy
        } else {
            Strategy::Paper
        };
        let vessel = Vessel::new(
            setup.boat.clone(),
            modes,
            setup.mission.clone(),
            strategy,
            1,
        )
        .expect("vessel");
        Self { sim, vessel }
    }

    fn step(&mut self) -> VesselStep {
        let r = self.sim.readings();
        let out = self.vessel.step(&r);
        if let Some(c) = out.commands {
            self.sim.command(c);
        }
        self.sim.advance(0.1);
        out
    }

    fn run(&mut self, seconds: f64) -> Vec<VesselStep> {
        (0..(seconds * 10.0) as usize)
            .map(|_| self.step())
            .collect()
    }
}

fn attempts(v: &Vessel) -> u32 {
    v.helm()
        .selector()
        .ranking()
        .iter()
        .map(|r| r.attempts)
        .sum()
}

#[test]
fn ground_station_takeover_relays_the_override_and_records_nothing() {
    let mut rig = Rig::new();
    rig.run(5.0);
    assert_eq!(
        rig.vessel
            .command(GroundCommand::SetMode(VehicleMode::Manual)),
        CommandOutcome::Accepted
    );
    let before = attempts(&rig.vessel);
    let mut last = None;
    for _ in 0..200 {
        rig.vessel.command(GroundCommand::GcsHeartbeat);
        rig.vessel.command(GroundCommand::RcOverride {
            rudder: ChannelDemand::Set(2000),
            sheet: ChannelDemand::Set(1200),
        });
        let s = rig.step();
        assert_eq!(s.modes.in_control, InControl::GroundStation);
        assert_eq!(s.pilot.helm_state, HelmState::Off);
        last = s.commands;
    }
    let c = last.expect("commands");
    assert_eq!(c.rudder_deg, 40.0);
    assert!((c.sheet - 0.2).abs() < 1e-9);
    assert_eq!(attempts(&rig.vessel), before);
    // The override stops: it expires and the rudder is centred.
    let steps = rig.run(2.0);
    assert!(steps.iter().any(|s| {
        s.modes
            .events
            .iter()
            .any(|e| matches!(e, ModeEvent::OverrideExpired { .. }))
    }));
    assert_eq!(
        steps.last().and_then(|s| s.commands).map(|c| c.rudder_deg),
        Some(0.0)
    );
}

#[test]
fn losing_the_ground_station_in_manual_returns_to_auto() {
    let mut rig = Rig::new();
    rig.vessel.command(GroundCommand::GcsHeartbeat);
    rig.vessel
        .command(GroundCommand::SetMode(VehicleMode::Manual));
    rig.step();
    assert_eq!(rig.vessel.mode(), VehicleMode::Manual);
    let steps = rig.run(6.0);
    assert!(steps.iter().any(|s| s.modes.gcs_lost));
    assert_eq!(rig.vessel.mode(), VehicleMode::Auto);
    let s = rig.step();
    assert_eq!(s.modes.in_control, InControl::Autopilot);
    assert!(s.commands.is_some());
}

#[test]
fn hold_centres_the_rudder_and_eases_the_sheet() {
    let mut rig = Rig::new();
    rig.vessel
        .command(GroundCommand::SetMode(VehicleMode::Hold));
    let s = rig.step();
    let c = s.commands.expect("commands");
    assert_eq!((c.rudder_deg, c.sheet), (0.0, 1.0));
    assert_eq!(s.pilot.helm_state, HelmState::Off);
}

#[test]
fn tack_now_orders_a_change_of_tack() {
    let mut rig = Rig::new();
    // Sail until the navigation knows the tack and no tack is under way.
    let mut ok = false;
    for _ in 0..600 {
        rig.step();
        if rig.vessel.command(GroundCommand::TackNow) == CommandOutcome::Accepted {
            ok = true;
            break;
        }
    }
    assert!(ok, "tack now never accepted");
    let steps = rig.run(20.0);
    assert!(steps.iter().any(|s| {
        s.pilot
            .nav
            .events
            .iter()
            .any(|e| matches!(e, NavEvent::TackCompleted { .. }))
    }));
}

#[test]
fn parameters_apply_or_are_refused() {
    let mut rig = Rig::new();
    rig.run(1.0);
    assert_eq!(
        rig.vessel.command(GroundCommand::SetParam {
            name: "TACK_TIMEOUT".into(),
            value: 12.0
        }),
        CommandOutcome::Accepted
    );
    assert_eq!(rig.vessel.helm().selector().timeout(), 12.0);
    assert_eq!(rig.vessel.params().get("TACK_TIMEOUT"), Some(12.0));
    let r = rig.vessel.command(GroundCommand::SetParam {
        name: "TACK_EXPLORE".into(),
        value: 2.0,
    });
    assert!(matches!(r, CommandOutcome::Refused(ref why) if why.contains("TACK_EXPLORE")));
    assert_eq!(rig.vessel.params().get("TACK_EXPLORE"), Some(0.3));
    assert!(matches!(
        rig.vessel.command(GroundCommand::JumpToTask(99)),
        CommandOutcome::Refused(_)
    ));
    assert_eq!(
        rig.vessel.command(GroundCommand::JumpToTask(1)),
        CommandOutcome::Accepted
    );
    let s = rig.step();
    assert_eq!(s.pilot.nav.task_index, 1);
}

#[test]
fn a_changed_timeout_parameter_is_the_vessels_alone() {
    use autopilot::runtime::handle_uplink;
    use link::Uplink;
    let mut rig = Rig::new();
    let set = |name: &str, value: f32| Uplink::ParamSet {
        request: link::ParamRequest(1),
        index: 0,
        name: name.to_string(),
        value,
    };
    // The one answer, and nothing else for the link: it times nothing.
    let mut missions = autopilot::runtime::mission_store::MissionStore::in_memory(&rig.vessel);
    assert_eq!(
        handle_uplink(&mut rig.vessel, &mut missions, set("FS_GCS_TIMEOUT", 8.0)),
        vec![link::Downlink::ParamAnswer {
            request: link::ParamRequest(1),
            values: vec![("FS_GCS_TIMEOUT".into(), 8.0)],
            refused: None,
        }]
    );
    rig.vessel.command(GroundCommand::GcsHeartbeat);
    rig.vessel
        .command(GroundCommand::SetMode(VehicleMode::Manual));
    // Lost after 8 s of silence, not 5.
    let steps = rig.run(7.5);
    assert!(!steps.iter().any(|s| s.modes.gcs_lost));
    let steps = rig.run(1.0);
    assert!(steps.iter().any(|s| s.modes.gcs_lost));
    // A refused value changes nothing: the old value goes back.
    let out = handle_uplink(&mut rig.vessel, &mut missions, set("FS_GCS_TIMEOUT", -3.0));
    assert!(!out.is_empty());
    assert_eq!(rig.vessel.params().modes.gcs_timeout_s, 8.0);
}

#[test]
fn a_refused_command_is_answered_to_its_sender_with_the_reason() {
    use autopilot::runtime::handle_uplink;
    use link::{AckTarget, CommandRequest, CommandResult, Downlink, RoverMode, Uplink};
    let mut rig = Rig::new();
    let target = AckTarget {
        command: 176,
        sysid: 255,
        compid: 190,
    };
    let mut missions = autopilot::runtime::mission_store::MissionStore::in_memory(&rig.vessel);
    let out = handle_uplink(
        &mut rig.vessel,
        &mut missions,
        Uplink::Command(CommandRequest {
            command: link::Command::SetMode(RoverMode::Loiter),
            ack: Some(target),
        }),
    );
    // Both go where the command came from: the reason as a reply, not a broadcast.
    assert!(
        matches!(out.as_slice(), [
            Downlink::CommandAck { target: t, result: CommandResult::Denied },
            Downlink::StatusReply { target: r, text, .. },
        ] if *t == target && *r == target && text.starts_with("refused: ")),
        "{out:?}"
    );
}

#[test]
fn a_tack_given_up_in_irons_goes_down_as_in_irons_not_as_a_timeout() {
    use autopilot::runtime::telemetry;
    use link::Downlink;
    use link::dialect::TackEventKind;
    // Light air and chop: the first BasicTack of the default selector stalls head to wind,
    // when the sea's prior does not jibe first (`tack_sea_s` 0).
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../assets");
    let mut boat = BoatConfig::load(root.join("boat.toml")).expect("boat");
    boat.tack.aging.tack_sea_s = 0.0;
    let mut rig = Rig::with_boat("light-chop", true, ModeConfig::default(), boat);
    let mut kinds = Vec::new();
    let mut encoder = telemetry::EventEncoder::new();
    for _ in 0..1200 {
        let time = rig.sim.readings().time;
        let step = rig.step();
        for d in encoder.events(time, &step) {
            if let Downlink::TackEvent(e) = d {
                kinds.push((e.kind, e.duration));
            }
        }
    }
    let in_irons: Vec<f32> = kinds
        .iter()
        .filter(|(k, _)| *k == TackEventKind::InIrons)
        .map(|(_, d)| *d)
        .collect();
    assert!(!in_irons.is_empty(), "{kinds:?}");
    // Given up well before the cold-start timeout of 15 s.
    assert!(in_irons.iter().all(|d| *d < 15.0), "{kinds:?}");
}

/// The tack events of `steps` steps, as the boat sends them.
fn tack_events(
    rig: &mut Rig,
    encoder: &mut autopilot::runtime::telemetry::EventEncoder,
    steps: usize,
) -> Vec<link::dialect::TackEvent> {
    let mut events = Vec::new();
    for _ in 0..steps {
        let time = rig.sim.readings().time;
        let step = rig.step();
        for d in encoder.events(time, &step) {
            if let link::Downlink::TackEvent(e) = d {
                events.push(e);
            }
        }
    }
    events
}

/// The boat says who ordered each tack: the navigation's own tacks go down as the
/// navigation's, a ground station's "tack now" as the ground station's, every event of its
/// manoeuvre up to the completion.
#[test]
fn tack_events_say_who_ordered_the_tack() {
    use autopilot::runtime::telemetry::EventEncoder;
    use link::dialect::{TackEventKind, TackOrigin};
    // The navigation's: light chop tacks within the first two minutes.
    let mut rig = Rig::sailing("light-chop", true);
    let mut encoder = EventEncoder::new();
    let events = tack_events(&mut rig, &mut encoder, 1200);
    assert!(
        events.iter().any(|e| e.kind == TackEventKind::Completed),
        "{events:?}"
    );
    assert!(
        events.iter().all(|e| e.origin == TackOrigin::Navigation),
        "{events:?}"
    );
    // The ground station's.
    let mut rig = Rig::new();
    let mut encoder = EventEncoder::new();
    let mut before = Vec::new();
    let mut ok = false;
    for _ in 0..600 {
        before.extend(tack_events(&mut rig, &mut encoder, 1));
        if rig.vessel.command(GroundCommand::TackNow) == CommandOutcome::Accepted {
            ok = true;
            break;
        }
    }
    assert!(ok, "tack now never accepted");
    assert!(
        before.iter().all(|e| e.origin == TackOrigin::Navigation),
        "{before:?}"
    );
    let after = tack_events(&mut rig, &mut encoder, 300);
    let end = after
        .iter()
        .position(|e| e.kind == TackEventKind::Completed)
        .expect("the ordered tack completes");
    assert!(after[0].kind == TackEventKind::Started, "{after:?}");
    assert!(
        after[..=end]
            .iter()
            .all(|e| e.origin == TackOrigin::GroundStation),
        "{after:?}"
    );
}

#[test]
fn every_tack_event_names_its_attempt_from_1_and_its_tack() {
    use autopilot::runtime::telemetry;
    use link::Downlink;
    use link::dialect::TackEventKind;
    // Light chop: stalls, fallbacks and successes within the first two minutes.
    let mut rig = Rig::sailing("light-chop", true);
    let mut encoder = telemetry::EventEncoder::new();
    let mut events = Vec::new();
    for _ in 0..1200 {
        let time = rig.sim.readings().time;
        let step = rig.step();
        for d in encoder.events(time, &step) {
            if let Downlink::TackEvent(e) = d {
                events.push(e);
            }
        }
    }
    let succeeded: Vec<_> = events
        .iter()
        .filter(|e| e.kind == TackEventKind::Succeeded)
        .collect();
    assert!(!succeeded.is_empty(), "{events:?}");
    assert!(
        events.iter().all(|e| e.attempt >= 1 && e.tack.is_some()),
        "{events:?}"
    );
    // A success is the attempt its manoeuvre's completion counts, on the tack it reached.
    for pair in events.windows(2) {
        if pair[0].kind == TackEventKind::Succeeded {
            assert_eq!(pair[1].kind, TackEventKind::Completed);
            assert_eq!(
                (pair[0].attempt, pair[0].tack),
                (pair[1].attempt, pair[1].tack)
            );
        }
    }
}

#[test]
fn the_hosted_simulator_sails_the_configured_selector() {
    use autopilot::runtime::{SimHostOptions, host_vessel};
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../assets");
    let opts = SimHostOptions {
        scenario: root.join("scenarios/light-chop.toml"),
        mission: root.join("missions/paper-trial.toml"),
        config: root.join("boat.toml"),
        seed: 1,
        links: Vec::new(),
    };
    let (vessel, _) = host_vessel(&opts).expect("vessel");
    // The default `aging`: before any success, half the mission's 30 s timeout (the paper's
    // would be 30 s).
    assert_eq!(vessel.helm().selector().timeout(), 15.0);
}

#[test]
fn a_helm_parameter_set_while_sailing_does_not_restart_the_navigation() {
    let mut rig = Rig::new();
    rig.run(60.0);
    let task = rig.vessel.pilot().navigator().task_index();
    assert_eq!(
        rig.vessel.command(GroundCommand::SetParam {
            name: "HELM_KP".into(),
            value: 0.6
        }),
        CommandOutcome::Accepted
    );
    let step = rig.step();
    // The task under way goes on (no task started again, no jump), and the planning wind is
    // still known: nothing waits for a warm-up.
    assert!(
        !step
            .pilot
            .nav
            .events
            .iter()
            .any(|e| matches!(e, NavEvent::TaskStarted { .. } | NavEvent::Jumped { .. })),
        "{:?}",
        step.pilot.nav.events
    );
    assert_eq!(rig.vessel.pilot().navigator().task_index(), task);
    assert!(step.pilot.wind.is_some(), "the planning wind was forgotten");
    assert_eq!(rig.vessel.params().get("HELM_KP"), Some(0.6));
}

#[test]
fn statistics_of_other_strategies_survive_learning_and_a_reset() {
    use autopilot::persist::{LoadedStatistics, ProcedureStatistics, StatisticsFile};
    let entry = |name: &str| ProcedureStatistics {
        name: name.into(),
        state: serde_json::json!({"times": [6.0], "attempts": 1, "successes": 1, "failures": 0}),
    };
    let mut document = StatisticsFile::default();
    document
        .strategies
        .insert("paper".into(), vec![entry("BasicTack"), entry("Retired")]);
    document
        .strategies
        .insert("aging".into(), vec![entry("BasicJibe")]);
    let mut rig = Rig::new();
    assert!(
        rig.vessel
            .restore_statistics(LoadedStatistics {
                document,
                writable: true,
                notes: Vec::new(),
            })
            .is_empty()
    );
    assert_eq!(attempts(&rig.vessel), 1, "paper's BasicTack restored");
    rig.run(300.0);
    let learned = rig.vessel.statistics();
    assert_eq!(learned.strategies["aging"], vec![entry("BasicJibe")]);
    let paper: Vec<&str> = learned.strategies["paper"]
        .iter()
        .map(|p| p.name.as_str())
        .collect();
    assert!(paper.contains(&"Retired") && paper.contains(&"BasicTack"));
    assert!(learned.strategy("paper").expect("paper").attempts() > 1);
    rig.vessel.command(GroundCommand::ResetSelector);
    let reset = rig.vessel.statistics();
    assert_eq!(reset.strategies["aging"], vec![entry("BasicJibe")]);
    let paper = reset.strategy("paper").expect("paper");
    assert_eq!(paper.attempts(), 0);
    assert!(paper.procedures.iter().all(|p| p.name != "Retired"));
}

/// A helm parameter changed from the ground during a change of tack: main rebuilt the helm,
/// which started the order again with no abandoned event, and the selector learned the time
/// from the change (10.9 s for 13.7 s sailed). Now the attempt under way is abandoned
/// (reason `reconfigured`), the boat finishes the tack under the new values, and nothing of
/// that order is recorded.
#[test]
fn a_parameter_changed_during_a_tack_abandons_the_attempt_and_records_nothing() {
    use autopilot::helm::{AbandonReason, HelmEvent};
    let mut rig = Rig::new();
    let mut steps = 0;
    while !matches!(rig.vessel.helm().state(), HelmState::Manoeuvring { .. }) {
        rig.step();
        steps += 1;
        assert!(steps < 20_000, "no change of tack in 2000 s");
    }
    rig.run(0.5);
    assert!(matches!(
        rig.vessel.helm().state(),
        HelmState::Manoeuvring { .. }
    ));
    let before = attempts(&rig.vessel);
    let procedure = rig.vessel.helm().current_procedure();
    rig.vessel.set_param("HELM_KP", 0.6).expect("accepted");
    assert_eq!(rig.vessel.params().boat.helm.pid.kp, 0.6);
    let mut events = Vec::new();
    for _ in 0..1200 {
        events.extend(rig.step().pilot.helm_events);
        if events
            .iter()
            .any(|e| matches!(e, HelmEvent::TackCompleted { .. }))
        {
            break;
        }
    }
    assert!(
        matches!(events.first(), Some(HelmEvent::AttemptAbandoned {
            reason: AbandonReason::Reconfigured,
            procedure: p,
            ..
        }) if Some(*p) == procedure),
        "{events:?}"
    );
    assert!(
        events
            .iter()
            .any(|e| matches!(e, HelmEvent::TackCompleted { .. })),
        "the tack is finished: {events:?}"
    );
    assert!(
        !events.iter().any(|e| matches!(
            e,
            HelmEvent::AttemptStarted { .. }
                | HelmEvent::AttemptSucceeded { .. }
                | HelmEvent::AttemptFailed { .. }
        )),
        "neither restarted nor recorded: {events:?}"
    );
    assert_eq!(
        attempts(&rig.vessel),
        before,
        "nothing learned of that order"
    );
}

fn disarmed_at_start() -> Rig {
    Rig::with_modes(
        "medium-flat",
        false,
        ModeConfig {
            armed_at_start: false,
            ..ModeConfig::default()
        },
    )
}

#[test]
fn disarmed_the_boat_luffs_learns_nothing_and_the_navigation_waits() {
    let mut rig = disarmed_at_start();
    let steps = rig.run(120.0);
    let task = steps[0].pilot.nav.task_index;
    for s in &steps {
        let c = s.commands.expect("the autopilot has the servos");
        assert_eq!((c.rudder_deg, c.sheet), (0.0, 1.0), "centred and eased");
        assert!(!s.modes.armed);
        assert_eq!(
            s.pilot.nav.task_index, task,
            "the navigation does not advance"
        );
        assert!(
            !s.pilot
                .nav
                .events
                .iter()
                .any(|e| matches!(e, NavEvent::MarkReached { .. })),
            "no mark reached"
        );
        assert!(s.pilot.helm_events.is_empty(), "the helm does nothing");
    }
    assert_eq!(attempts(&rig.vessel), 0, "nothing learned");
    // Armed, it sails its mission.
    let armed = rig.vessel.command(GroundCommand::Arm {
        arm: true,
        force: false,
    });
    assert_eq!(armed, CommandOutcome::Accepted);
    let steps = rig.run(30.0);
    assert!(steps.iter().all(|s| s.modes.armed));
    assert!(
        steps.iter().any(|s| s
            .commands
            .is_some_and(|c| c.rudder_deg != 0.0 || c.sheet != 1.0)),
        "the helm steers once armed"
    );
}

#[test]
fn arming_in_auto_is_refused_while_the_sensors_it_needs_are_silent() {
    let mut rig = disarmed_at_start();
    // Before the first step nothing has been read.
    let refused = rig.vessel.command(GroundCommand::Arm {
        arm: true,
        force: false,
    });
    let CommandOutcome::Refused(why) = refused else {
        panic!("armed blind: {refused:?}")
    };
    assert!(
        why.contains("GPS position") && why.contains("heading"),
        "{why}"
    );
    // Forced, it arms anyway (as ArduPilot's 21196).
    assert_eq!(
        rig.vessel.command(GroundCommand::Arm {
            arm: true,
            force: true
        }),
        CommandOutcome::Accepted
    );
    assert!(rig.vessel.armed());
    rig.vessel.command(GroundCommand::Arm {
        arm: false,
        force: false,
    });
    rig.run(5.0);
    assert_eq!(
        rig.vessel.command(GroundCommand::Arm {
            arm: true,
            force: false
        }),
        CommandOutcome::Accepted,
        "with its sensors read"
    );
}

#[test]
fn manual_control_steers_in_manual_and_is_ignored_and_counted_in_auto() {
    let mut rig = Rig::new();
    rig.run(2.0);
    let joystick = GroundCommand::ManualControl {
        rudder: ChannelDemand::Set(1750),
        sheet: ChannelDemand::Keep,
    };
    rig.vessel.command(joystick.clone());
    let s = rig.step();
    assert_eq!(s.modes.mode, VehicleMode::Auto);
    assert_eq!(rig.vessel.manual_control_ignored(), 1);
    assert!(!s.modes.steering);
    rig.vessel
        .command(GroundCommand::SetMode(VehicleMode::Manual));
    rig.step();
    rig.vessel.command(joystick);
    let s = rig.step();
    let limit = rig.vessel.params().boat.helm.rudder_limit_deg;
    assert_eq!(s.commands.map(|c| c.rudder_deg), Some(limit / 2.0));
    assert!(s.modes.steering, "a ground station steers");
    // The override's expiry (RC_TIMEOUT, 1 s) ends it.
    let later = rig.run(1.2);
    let last = later.last().expect("steps");
    assert_eq!(last.commands.map(|c| c.rudder_deg), Some(0.0));
    assert!(!last.modes.steering);
    assert_eq!(rig.vessel.manual_control_ignored(), 1);
}

#[test]
fn telemetry_tells_the_truth_armed_home_battery_and_no_nan() {
    use autopilot::runtime::telemetry;
    let mut rig = disarmed_at_start();
    let mut last = None;
    for _ in 0..50 {
        let r = rig.sim.readings();
        let step = rig.vessel.step(&r);
        if let Some(c) = step.commands {
            rig.sim.command(c);
        }
        rig.sim.advance(0.1);
        last = Some(telemetry::telemetry(&rig.vessel, &r, &step));
    }
    let t = last.expect("telemetry");
    assert!(!t.status.armed, "HEARTBEAT's SAFETY_ARMED tells the truth");
    let home = t.home.expect("home at the first fix");
    assert!(home.lat_deg.is_finite() && home.lat_deg != 0.0);
    let pct = t.power.and_then(|p| p.remaining_pct).expect("a percentage");
    assert!((1..=100).contains(&pct), "{pct}");
    assert_eq!(t.health.battery, Some(true));
    assert_eq!(
        t.health.servos,
        Some(false),
        "disarmed: the servos are not driven"
    );
    if let Some(w) = &t.wind {
        assert!(w.speed.is_finite() && w.direction.is_finite(), "{w:?}");
    }
    // The sim reads no RC selector pulses: no RC receiver is claimed.
    assert_eq!(t.health.rc_receiver, None);
    assert!(t.rc.is_none());
}
