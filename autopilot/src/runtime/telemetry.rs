//! The vessel's state and events mapped onto the link's telemetry and downlink messages.

use crate::helm::{HelmEvent, HelmState};
use crate::modes::{InControl, ModeEvent, Servo, VehicleMode};
use crate::navigation::TackOrigin;
use crate::navigation::events::{NavEvent, TaskKind};
use crate::params::RcMapping;
use crate::pilot::health::FaultEvent;
use crate::vessel::{Vessel, VesselStep};
use drivers::boat::{FixQuality, Readings};
use link::telemetry::{
    Attitude, GpsFix, GpsRaw, Health, Home, MissionProgress, Nav, Position, Power, RcInput, Servos,
    Status, SystemStatus,
};
use link::windward::{self, Procedure, SailingState, TackEvent, TackEventKind, Wind};
use link::{Downlink, Severity, Telemetry};
use sailing::wrap_360;

fn helm_state(s: HelmState) -> (windward::HelmState, Option<sailing::Tack>) {
    match s {
        HelmState::Off => (windward::HelmState::Off, None),
        HelmState::Holding => (windward::HelmState::Holding, None),
        HelmState::Manoeuvring { to } => (windward::HelmState::Manoeuvring, Some(to)),
        HelmState::OnTack { tack } => (windward::HelmState::OnTack, Some(tack)),
    }
}

fn task_kind(k: TaskKind, returning: bool) -> windward::TaskKind {
    if returning {
        return windward::TaskKind::ReturnToSafetyZone;
    }
    match k {
        TaskKind::ToWaypoint => windward::TaskKind::ToWaypoint,
        TaskKind::KeepStation => windward::TaskKind::KeepStation,
        TaskKind::ObstacleWaypoints => windward::TaskKind::ObstacleWaypoints,
        TaskKind::StartTimer => windward::TaskKind::StartTimer,
        _ => windward::TaskKind::None,
    }
}

/// The selection strategy as WINDWARD_SAILING_STATE says it.
fn strategy(s: crate::helm::Strategy) -> windward::Strategy {
    use crate::helm::Strategy as S;
    match s {
        S::Aging => windward::Strategy::Aging,
        S::Paper => windward::Strategy::Paper,
        S::Adaptive => windward::Strategy::Adaptive,
        S::Fixed(_) => windward::Strategy::Fixed,
    }
}

/// The RC multiplexer's selector channel (the transmitter's channel 5).
pub const RC_SELECTOR_CHANNEL: u8 = 5;

/// The telemetry of one step. Every field that MAVLink gives no "unknown" value is filled
/// with a real figure or left out: WIND only with a true wind speed, VFR_HUD's airspeed the
/// apparent wind speed or 0 (the link's encoder).
pub fn telemetry(vessel: &Vessel, r: &Readings, step: &VesselStep) -> Telemetry {
    let pilot = &step.pilot;
    let helm = vessel.helm();
    let limit = vessel.params().boat.helm.rudder_limit_deg;
    let heading = pilot.heading.map(|(h, _)| h);
    let gps = r.gps.as_ref();
    let fix = |q: FixQuality| match q {
        FixQuality::NoFix => GpsFix::NoFix,
        FixQuality::Fix2d => GpsFix::Fix2d,
        _ => GpsFix::Fix3d,
    };
    let (helm_state, tack) = helm_state(pilot.helm_state);
    let names = helm.procedure_names();
    let ranking = helm.selector().ranking();
    let running = helm.current_procedure();
    let procedures = ranking
        .iter()
        .enumerate()
        .map(|(order, e)| {
            let name = names.get(e.procedure).copied().unwrap_or("?");
            let mean = if e.times.is_empty() {
                f32::NAN
            } else {
                (e.times.iter().sum::<f64>() / e.times.len() as f64) as f32
            };
            Procedure {
                index: order as u8,
                count: ranking.len() as u8,
                name: name.to_string(),
                weight: e.weight as f32,
                mean,
                last_times: e.times.iter().map(|t| *t as f32).collect(),
                attempts: e.attempts.min(u32::from(u16::MAX)) as u16,
                successes: e.successes.min(u32::from(u16::MAX)) as u16,
                failures: e.failures.min(u32::from(u16::MAX)) as u16,
                initial_position: e.procedure as u8,
                running: running == Some(name),
                explored: e.explored,
            }
        })
        .collect();
    let commands = step.commands;
    let nav = &pilot.nav;
    let target = nav.target.as_ref();
    let (target_bearing, distance) = match (target, pilot.position) {
        (Some(t), Some(p)) => (p.bearing_to(t.point), p.distance_to(t.point)),
        _ => (heading.unwrap_or(0.0), 0.0),
    };
    let nav_bearing = match nav.order {
        crate::helm::Order::Hold { heading } => heading,
        crate::helm::Order::ChangeTack { .. } => heading.unwrap_or(0.0),
    };
    let control = match step.modes.in_control {
        InControl::Autopilot => windward::Control::Autopilot,
        InControl::RcTransmitter => windward::Control::Rc,
        InControl::GroundStation => windward::Control::Gcs,
    };
    let wind = pilot.wind;
    Telemetry {
        time_boot_ms: (r.time.max(0.0) * 1000.0) as u32,
        status: Status {
            mode: step.modes.mode.rover(),
            armed: step.modes.armed,
            system_status: if pilot.degraded.is_some() || step.modes.gcs_lost {
                SystemStatus::Critical
            } else if !step.modes.armed {
                SystemStatus::Standby
            } else {
                SystemStatus::Active
            },
        },
        position: gps.filter(|f| f.quality.has_position()).map(|f| {
            // An unknown course gives no velocity direction: reported as standing still.
            let v = f
                .course_over_ground
                .map(|c| sailing::Velocity::from_course(c, f.speed_over_ground))
                .unwrap_or(sailing::Velocity {
                    east: 0.0,
                    north: 0.0,
                });
            Position {
                lat_deg: f.lat,
                lon_deg: f.lon,
                heading_deg: heading.or(f.course_over_ground).map(|h| h as f32),
                v_north: v.north as f32,
                v_east: v.east as f32,
            }
        }),
        gps: gps.map(|f| GpsRaw {
            fix: fix(f.quality),
            lat_deg: f.lat,
            lon_deg: f.lon,
            speed: f.speed_over_ground as f32,
            course_deg: f.course_over_ground.map(|c| wrap_360(c) as f32),
            hdop: None,
            satellites: Some(f.satellites),
        }),
        attitude: r.imu.as_ref().map(|i| Attitude {
            roll_deg: i.roll as f32,
            pitch_deg: 0.0,
            heading_deg: i.heading as f32,
            yaw_rate_dps: i.rate_of_turn as f32,
        }),
        // WIND has no "unknown": sent only with the true wind's speed (which needs an
        // anemometer); its direction alone is in WINDWARD_SAILING_STATE.
        wind: wind.and_then(|w| {
            Some(Wind {
                direction: w.direction as f32,
                speed: w.speed.filter(|s| s.is_finite())? as f32,
                speed_z: 0.0,
            })
        }),
        power: r.battery.as_ref().map(|b| Power {
            voltage: b.voltage as f32,
            current: Some(b.current as f32),
            remaining_pct: super::battery::remaining_pct(b.voltage),
            load_pct: 0.0,
        }),
        health: Health {
            gps: Some(pilot.position.is_some()),
            compass: Some(matches!(
                pilot.heading,
                Some((_, crate::pilot::health::HeadingSource::Imu))
            )),
            battery: r
                .battery
                .as_ref()
                .map(|b| vessel.pilot().health().battery_fresh(b.time, r.time)),
            // Present once the selector has been heard; unhealthy while its pulses stop.
            rc_receiver: vessel
                .rc_selector_heard()
                .then_some(r.rc_selector_us.is_some()),
            // The servos are driven while armed and the autopilot or the ground station has
            // them; a human on the transmitter has them through the multiplexer.
            servos: Some(step.modes.armed || commands.is_none()),
            safety_zone: vessel
                .mission()
                .safety_zone()
                .map(|_| !nav.returning_to_safety_zone),
        },
        servos: commands.map(|c| Servos {
            rudder_us: RcMapping::rudder_to_us(c.rudder_deg, limit),
            sheet_us: RcMapping::sheet_to_us(c.sheet),
        }),
        nav: Some(Nav {
            nav_bearing_deg: wrap_360(nav_bearing) as f32,
            target_bearing_deg: wrap_360(target_bearing) as f32,
            wp_distance_m: distance as f32,
            xtrack_error_m: 0.0,
        }),
        mission: Some(MissionProgress {
            current: nav.task_index as u16,
            total: vessel.pilot().navigator().task_count() as u16,
            active: step.modes.mode == VehicleMode::Auto,
        }),
        sailing: Some(SailingState {
            time_boot_ms: (r.time.max(0.0) * 1000.0) as u32,
            apparent_wind_angle: pilot.apparent_wind_angle.unwrap_or(f64::NAN) as f32,
            apparent_wind_speed: r
                .vane
                .as_ref()
                .and_then(|v| v.apparent_wind_speed)
                .unwrap_or(f64::NAN) as f32,
            true_wind_direction: wind.map(|w| w.direction).unwrap_or(f64::NAN) as f32,
            true_wind_speed: wind.and_then(|w| w.speed).unwrap_or(f64::NAN) as f32,
            rudder: commands.map(|c| c.rudder_deg).unwrap_or(f64::NAN) as f32,
            sheet: commands.map(|c| c.sheet).unwrap_or(f64::NAN) as f32,
            selector_timeout: helm.selector().timeout() as f32,
            selector_exploration: vessel.params().boat.tack.exploration as f32,
            task_index: nav.task_index as u16,
            helm_state,
            task_kind: task_kind(nav.task_kind, nav.returning_to_safety_zone),
            control,
            tack: tack.or(nav.tack),
            strategy: strategy(vessel.strategy()),
        }),
        procedures,
        steering: step.modes.steering,
        home: vessel
            .home()
            .map(|(lat_deg, lon_deg)| Home { lat_deg, lon_deg }),
        rc: vessel.rc_selector_heard().then_some(RcInput {
            channel: RC_SELECTOR_CHANNEL,
            pulse_us: r.rc_selector_us,
        }),
        utc_us: None,
    }
}

/// The downlink messages of the vessel's events, step after step.
///
/// A WINDWARD_TACK_EVENT names the attempt (from 1) and the tack it goes to. The helm says
/// both when an attempt starts; the encoder keeps them for the events that end the attempt
/// (succeeded, failed, in irons, abandoned), so none of those goes down as attempt 0 of an
/// unknown tack.
///
/// Every tack event also says who ordered the change of tack (`origin`): the navigation's
/// order of the step an attempt starts names it ([`crate::navigation::NavOutput::tack_origin`]),
/// and the encoder keeps it for the manoeuvre's events up to its completion; an event of no
/// known order goes down as `Unknown`, never as a guess.
#[derive(Debug, Clone, Default)]
pub struct EventEncoder {
    /// The tack and number of the attempt under way, from its `AttemptStarted`.
    attempt: Option<(sailing::Tack, u32)>,
    /// Who ordered the manoeuvre under way, from the navigation's order when an attempt started.
    origin: Option<TackOrigin>,
}

/// The wire's origin of the navigation's.
fn origin(o: Option<TackOrigin>) -> windward::TackOrigin {
    match o {
        None => windward::TackOrigin::Unknown,
        Some(TackOrigin::Navigation) => windward::TackOrigin::Navigation,
        Some(TackOrigin::GroundStation) => windward::TackOrigin::GroundStation,
    }
}

impl EventEncoder {
    /// An encoder with no attempt under way.
    pub fn new() -> Self {
        Self::default()
    }

    /// The downlink messages for the events of one step: tack events, and STATUSTEXT for
    /// faults, modes and navigation.
    pub fn events(&mut self, time: f64, step: &VesselStep) -> Vec<Downlink> {
        let mut out = self.tack_events(time, &step.pilot.helm_events, step.pilot.nav.tack_origin);
        out.extend(status_texts(step));
        out
    }

    fn tack_events(
        &mut self,
        time: f64,
        events: &[HelmEvent],
        ordered_by: Option<TackOrigin>,
    ) -> Vec<Downlink> {
        let ms = (time.max(0.0) * 1000.0) as u32;
        let event = |kind,
                     index: usize,
                     name: &str,
                     duration: f64,
                     attempt: Option<(_, u32)>,
                     by: Option<TackOrigin>| {
            Downlink::TackEvent(TackEvent {
                time_boot_ms: ms,
                duration: duration as f32,
                kind,
                procedure_index: index as u8,
                procedure_name: name.to_string(),
                tack: attempt.map(|(to, _)| to),
                attempt: attempt.map_or(0, |(_, n)| n.min(255) as u8),
                origin: origin(by),
            })
        };
        let mut out = Vec::new();
        for e in events {
            out.push(match e {
                HelmEvent::AttemptStarted {
                    procedure,
                    index,
                    to,
                    attempt,
                    ..
                } => {
                    self.attempt = Some((*to, *attempt));
                    self.origin = ordered_by;
                    let by = self.origin;
                    event(
                        TackEventKind::Started,
                        *index,
                        procedure,
                        0.0,
                        self.attempt,
                        by,
                    )
                }
                HelmEvent::AttemptSucceeded {
                    procedure,
                    index,
                    duration,
                    ..
                } => event(
                    TackEventKind::Succeeded,
                    *index,
                    procedure,
                    *duration,
                    self.attempt.take(),
                    self.origin,
                ),
                HelmEvent::AttemptFailed {
                    procedure,
                    index,
                    duration,
                    in_irons,
                    ..
                } => {
                    let kind = if *in_irons {
                        TackEventKind::InIrons
                    } else {
                        TackEventKind::Failed
                    };
                    event(
                        kind,
                        *index,
                        procedure,
                        *duration,
                        self.attempt.take(),
                        self.origin,
                    )
                }
                HelmEvent::AttemptAbandoned {
                    procedure,
                    index,
                    elapsed,
                    ..
                } => event(
                    TackEventKind::Abandoned,
                    *index,
                    procedure,
                    *elapsed,
                    self.attempt.take(),
                    self.origin,
                ),
                HelmEvent::TackCompleted {
                    to,
                    duration,
                    attempts,
                    ..
                } => event(
                    TackEventKind::Completed,
                    255,
                    "",
                    *duration,
                    Some((*to, *attempts)),
                    self.origin.take(),
                ),
            });
        }
        out
    }
}

/// STATUSTEXT for the faults, mode changes and navigation events of one step.
fn status_texts(step: &VesselStep) -> Vec<Downlink> {
    let mut out = Vec::new();
    let text = |severity, text: String| Downlink::StatusText { severity, text };
    for f in &step.pilot.faults {
        out.push(match f {
            FaultEvent::FaultRaised { sensor, what, .. } => text(
                Severity::Warning,
                format!("{} fault: {what}", sensor.name()),
            ),
            FaultEvent::FaultCleared { sensor, .. } => {
                text(Severity::Info, format!("{} back", sensor.name()))
            }
        });
    }
    for e in &step.modes.events {
        out.push(match e {
            ModeEvent::ModeChanged { mode, why, .. } => {
                text(Severity::Notice, format!("mode {}: {why}", mode.name()))
            }
            ModeEvent::ControlChanged { to, .. } => text(
                Severity::Notice,
                match to {
                    InControl::Autopilot => "autopilot in control".to_string(),
                    InControl::RcTransmitter => "RC transmitter in control".to_string(),
                    InControl::GroundStation => "ground station in control".to_string(),
                },
            ),
            ModeEvent::ArmedChanged { armed, .. } => text(
                Severity::Notice,
                if *armed {
                    "armed".to_string()
                } else {
                    "disarmed: rudder centred, sheet eased".to_string()
                },
            ),
            ModeEvent::GcsLost { .. } => text(Severity::Critical, "ground station lost".into()),
            ModeEvent::GcsRegained { .. } => text(Severity::Info, "ground station back".into()),
            ModeEvent::OverrideExpired { servo, .. } => text(
                Severity::Warning,
                match servo {
                    Servo::Rudder => "RC override expired: rudder centred".into(),
                    Servo::Sheet => "RC override expired: sheet held".into(),
                },
            ),
        });
    }
    for e in &step.pilot.nav.events {
        let t = match e {
            NavEvent::MarkReached { name } => Some(format!("mark {name} reached")),
            NavEvent::StationReached { name } => Some(format!("on station at {name}")),
            NavEvent::TaskStarted { index, kind, .. } => Some(format!("task {index} ({kind})")),
            NavEvent::ObstacleAvoided { .. } => Some("obstacle: alternative mark".to_string()),
            NavEvent::LeftSafetyZone => Some("left the safety zone".to_string()),
            NavEvent::ReenteredSafetyZone => Some("back in the safety zone".to_string()),
            NavEvent::TimerFired { .. } => Some("timer fired".to_string()),
            NavEvent::PositionLost => Some("navigation: position lost".to_string()),
            NavEvent::WindLost => Some("navigation: wind unknown".to_string()),
            _ => None,
        };
        if let Some(t) = t {
            out.push(text(Severity::Info, t));
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::helm::AbandonReason;
    use link::dialect::TackEvent;
    use sailing::Tack;

    fn started(attempt: u32, to: Tack) -> HelmEvent {
        HelmEvent::AttemptStarted {
            time: 0.0,
            procedure: "BasicTack",
            index: 0,
            to,
            attempt,
        }
    }

    fn tack_events(encoder: &mut EventEncoder, events: &[HelmEvent]) -> Vec<TackEvent> {
        tack_events_by(encoder, events, None)
    }

    fn tack_events_by(
        encoder: &mut EventEncoder,
        events: &[HelmEvent],
        by: Option<TackOrigin>,
    ) -> Vec<TackEvent> {
        encoder
            .tack_events(1.0, events, by)
            .into_iter()
            .filter_map(|d| match d {
                Downlink::TackEvent(e) => Some(e),
                _ => None,
            })
            .collect()
    }

    /// The console shows the strategy from WINDWARD_SAILING_STATE: every strategy is said,
    /// none as unknown.
    #[test]
    fn every_strategy_is_said_in_the_sailing_state() {
        use crate::helm::Strategy as S;
        let said = [
            strategy(S::Aging),
            strategy(S::Paper),
            strategy(S::Adaptive),
            strategy(S::Fixed(
                crate::helm::procedure::ProcedureId::from_name("BasicTack").expect("known"),
            )),
        ];
        assert!(!said.contains(&windward::Strategy::Unknown));
        for (i, a) in said.iter().enumerate() {
            assert!(said[i + 1..].iter().all(|b| b != a), "{said:?}");
        }
    }

    /// The origin named when the attempt started goes with the manoeuvre's events to its
    /// completion, even on a step whose order names none; after it, an event of no known
    /// order is `Unknown`.
    #[test]
    fn the_manoeuvres_events_carry_the_origin_of_its_order() {
        let mut encoder = EventEncoder::new();
        let by = Some(TackOrigin::GroundStation);
        let mut seen = tack_events_by(&mut encoder, &[started(1, Tack::Port)], by);
        seen.extend(tack_events_by(
            &mut encoder,
            &[HelmEvent::TackCompleted {
                time: 1.0,
                to: Tack::Port,
                duration: 12.0,
                attempts: 1,
            }],
            None,
        ));
        seen.extend(tack_events(
            &mut encoder,
            &[HelmEvent::TackCompleted {
                time: 2.0,
                to: Tack::Port,
                duration: 12.0,
                attempts: 1,
            }],
        ));
        let origins: Vec<_> = seen.iter().map(|e| e.origin).collect();
        use windward::TackOrigin as O;
        assert_eq!(origins, [O::GroundStation, O::GroundStation, O::Unknown]);
        let nav = tack_events_by(
            &mut encoder,
            &[started(1, Tack::Starboard)],
            Some(TackOrigin::Navigation),
        );
        assert_eq!(nav[0].origin, O::Navigation);
    }

    #[test]
    fn the_events_ending_an_attempt_carry_its_number_and_tack() {
        let mut encoder = EventEncoder::new();
        let first = tack_events(&mut encoder, &[started(1, Tack::Port)]);
        // The next step: a fallback, then its success and the completion.
        let rest = tack_events(
            &mut encoder,
            &[
                HelmEvent::AttemptFailed {
                    time: 1.0,
                    procedure: "BasicTack",
                    index: 0,
                    duration: 15.0,
                    recorded: 15.0,
                    in_irons: true,
                },
                started(2, Tack::Port),
                HelmEvent::AttemptSucceeded {
                    time: 1.0,
                    procedure: "BasicJibe",
                    index: 3,
                    duration: 9.0,
                    credit: None,
                },
                HelmEvent::TackCompleted {
                    time: 1.0,
                    to: Tack::Port,
                    duration: 24.0,
                    attempts: 2,
                },
            ],
        );
        let seen: Vec<_> = first
            .iter()
            .chain(&rest)
            .map(|e| (e.kind, e.attempt, e.tack))
            .collect();
        let port = Some(Tack::Port);
        assert_eq!(
            seen,
            [
                (TackEventKind::Started, 1, port),
                (TackEventKind::InIrons, 1, port),
                (TackEventKind::Started, 2, port),
                (TackEventKind::Succeeded, 2, port),
                (TackEventKind::Completed, 2, port),
            ]
        );
    }

    #[test]
    fn an_abandoned_attempt_is_named_and_the_next_order_starts_afresh() {
        let mut encoder = EventEncoder::new();
        let abandoned = HelmEvent::AttemptAbandoned {
            time: 1.0,
            procedure: "BasicTack",
            index: 0,
            elapsed: 3.0,
            reason: AbandonReason::Manual,
        };
        let seen = tack_events(
            &mut encoder,
            &[started(1, Tack::Starboard), abandoned.clone()],
        );
        assert_eq!(
            (seen[1].kind, seen[1].attempt, seen[1].tack),
            (TackEventKind::Abandoned, 1, Some(Tack::Starboard))
        );
        // An end with no start seen (the encoder began mid-attempt) claims nothing.
        let orphan = tack_events(&mut encoder, &[abandoned]);
        assert_eq!((orphan[0].attempt, orphan[0].tack), (0, None));
    }
}
