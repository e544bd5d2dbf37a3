//! Sensor health: which readings are fresh enough to steer by, and the faults to report.
//!
//! A sensor is healthy while its latest sample is younger than its limit. The wind vane is also
//! declared stuck when its reading has not changed at all for a while although the boat turned.
//! Every change of health is reported once, as a [`FaultEvent`].

use drivers::boat::Readings;
use sailing::signed_difference;
use serde::{Deserialize, Serialize};

/// The sensors whose health is tracked.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Sensor {
    /// The GPS receiver.
    Gps,
    /// The IMU (heading, rate of turn).
    Imu,
    /// The wind vane.
    Vane,
}

impl Sensor {
    /// The lowercase name used in telemetry.
    pub fn name(self) -> &'static str {
        match self {
            Sensor::Gps => "gps",
            Sensor::Imu => "imu",
            Sensor::Vane => "vane",
        }
    }
}

/// A sensor fault raised or cleared.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "event", rename_all = "snake_case")]
pub enum FaultEvent {
    /// The sensor stopped being usable.
    FaultRaised {
        /// Time, s.
        time: f64,
        /// Which sensor.
        sensor: Sensor,
        /// What is wrong.
        what: String,
    },
    /// The sensor is usable again.
    FaultCleared {
        /// Time, s.
        time: f64,
        /// Which sensor.
        sensor: Sensor,
    },
}

/// Age limits and the stuck-vane rule.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HealthLimits {
    /// Oldest usable GPS fix, s.
    pub gps_max_age: f64,
    /// Oldest usable IMU sample, s.
    pub imu_max_age: f64,
    /// Oldest usable vane sample, s.
    pub vane_max_age: f64,
    /// A vane reading unchanged for this long while the boat turned is stuck, s.
    pub vane_stuck_after: f64,
    /// How much the boat must have turned meanwhile, degrees.
    pub vane_stuck_turn: f64,
    /// Oldest battery reading still reported healthy, s (the monitor samples about once a
    /// second; its health is reported, not steered by).
    pub battery_max_age: f64,
}

impl Default for HealthLimits {
    fn default() -> Self {
        Self {
            gps_max_age: 2.0,
            imu_max_age: 1.0,
            vane_max_age: 1.0,
            vane_stuck_after: 5.0,
            vane_stuck_turn: 20.0,
            battery_max_age: 5.0,
        }
    }
}

/// Where the heading came from at this step.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum HeadingSource {
    /// The IMU.
    Imu,
    /// The GPS course over ground (the IMU is down and the boat moves).
    GpsCourse,
    /// Nothing fresh: the last known heading, held.
    Stale,
}

/// The health of every sensor, updated at each step.
#[derive(Debug, Clone)]
pub struct SensorHealth {
    limits: HealthLimits,
    faulty: [Option<String>; 3],
    vane_last: Option<(f64, f64, f64)>,
}

/// What the health check lets the autopilot use this step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Usable {
    /// The heading to steer by and where it came from; `None` before any heading was known.
    pub heading: Option<(f64, HeadingSource)>,
    /// The apparent wind angle from a healthy vane.
    pub apparent_wind_angle: Option<f64>,
    /// The GPS fix, when fresh and with a position.
    pub gps: bool,
}

fn index(s: Sensor) -> usize {
    match s {
        Sensor::Gps => 0,
        Sensor::Imu => 1,
        Sensor::Vane => 2,
    }
}

impl SensorHealth {
    /// Every sensor presumed absent until it speaks.
    pub fn new(limits: HealthLimits) -> Self {
        Self {
            limits,
            faulty: [None, None, None],
            vane_last: None,
        }
    }

    /// The limits this health check applies.
    pub fn limits(&self) -> &HealthLimits {
        &self.limits
    }

    /// Whether a battery reading taken at `reading_time` is still fresh at `now`.
    pub fn battery_fresh(&self, reading_time: f64, now: f64) -> bool {
        now - reading_time < self.limits.battery_max_age
    }

    /// Whether a sensor is faulty now, and why.
    pub fn fault(&self, s: Sensor) -> Option<&str> {
        self.faulty[index(s)].as_deref()
    }

    /// Checks the readings; reports changes in `events`; `last_heading` is the heading used at
    /// the previous step.
    pub fn update(
        &mut self,
        r: &Readings,
        last_heading: Option<f64>,
        events: &mut Vec<FaultEvent>,
    ) -> Usable {
        let now = r.time;
        let l = self.limits;

        let gps_problem = match &r.gps {
            None => Some("no fix received".to_string()),
            Some(f) if now - f.time > l.gps_max_age => {
                Some(format!("no fix for {:.1} s", now - f.time))
            }
            Some(f) if !f.quality.has_position() => Some("fix without a position".to_string()),
            Some(f) if !(f.lat.is_finite() && f.lon.is_finite()) => {
                Some("position not a number".to_string())
            }
            Some(_) => None,
        };
        let imu_problem = match &r.imu {
            None => Some("no sample received".to_string()),
            Some(i) if now - i.time > l.imu_max_age => {
                Some(format!("silent for {:.1} s", now - i.time))
            }
            Some(i) if !i.heading.is_finite() => Some("heading not a number".to_string()),
            Some(_) => None,
        };
        let mut vane_problem = match &r.vane {
            None => Some("no sample received".to_string()),
            Some(v) if now - v.time > l.vane_max_age => {
                Some(format!("silent for {:.1} s", now - v.time))
            }
            Some(v) if !v.apparent_wind_angle.is_finite() => Some("angle not a number".to_string()),
            Some(_) => None,
        };

        let heading = if imu_problem.is_none() {
            r.imu.as_ref().map(|i| (i.heading, HeadingSource::Imu))
        } else {
            None
        }
        .or_else(|| match (&r.gps, gps_problem.is_none()) {
            (Some(f), true) if f.speed_over_ground > 0.3 => f
                .course_over_ground
                .filter(|c| c.is_finite())
                .map(|c| (c, HeadingSource::GpsCourse)),
            _ => None,
        })
        .or_else(|| last_heading.map(|h| (h, HeadingSource::Stale)));

        // A stuck vane: the very same reading for a while, although the boat turned.
        if let (Some(v), None) = (&r.vane, &vane_problem) {
            let h = heading.map(|(h, _)| h).unwrap_or(0.0);
            match self.vane_last {
                Some((angle, since, h0)) if angle == v.apparent_wind_angle => {
                    if now - since > l.vane_stuck_after
                        && signed_difference(h, h0).abs() > l.vane_stuck_turn
                    {
                        vane_problem = Some(format!(
                            "stuck at {angle:.1} deg for {:.0} s while the boat turned",
                            now - since
                        ));
                    }
                }
                _ => self.vane_last = Some((v.apparent_wind_angle, now, h)),
            }
        }

        self.set(Sensor::Gps, gps_problem, now, events);
        self.set(Sensor::Imu, imu_problem, now, events);
        self.set(Sensor::Vane, vane_problem, now, events);

        Usable {
            heading,
            apparent_wind_angle: if self.fault(Sensor::Vane).is_none() {
                r.vane.as_ref().map(|v| v.apparent_wind_angle)
            } else {
                None
            },
            gps: self.fault(Sensor::Gps).is_none(),
        }
    }

    fn set(&mut self, s: Sensor, problem: Option<String>, time: f64, ev: &mut Vec<FaultEvent>) {
        let slot = &mut self.faulty[index(s)];
        match (&slot, problem) {
            (None, Some(what)) => {
                ev.push(FaultEvent::FaultRaised {
                    time,
                    sensor: s,
                    what: what.clone(),
                });
                *slot = Some(what);
            }
            (Some(_), None) => {
                ev.push(FaultEvent::FaultCleared { time, sensor: s });
                *slot = None;
            }
            _ => {}
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use drivers::boat::{Controller, FixQuality, GpsFix, ImuReading, VaneReading};

    fn readings(time: f64, imu_at: f64, vane_angle: f64) -> Readings {
        Readings {
            time,
            gps: Some(GpsFix {
                time,
                lat: 50.9,
                lon: -1.4,
                speed_over_ground: 0.8,
                course_over_ground: Some(47.0),
                quality: FixQuality::Fix3d,
                satellites: 9,
            }),
            imu: Some(ImuReading {
                time: imu_at,
                heading: 45.0,
                rate_of_turn: 0.0,
                roll: 0.0,
                pitch: 0.0,
                heave_acceleration: None,
            }),
            vane: Some(VaneReading {
                time,
                apparent_wind_angle: vane_angle,
                apparent_wind_speed: None,
            }),
            battery: None,
            control: Controller::Autopilot,
            rc_selector_us: None,
            obstacles: Vec::new(),
        }
    }

    #[test]
    fn a_battery_reading_is_fresh_only_within_its_limit() {
        let h = SensorHealth::new(HealthLimits {
            battery_max_age: 3.0,
            ..HealthLimits::default()
        });
        assert!(h.battery_fresh(10.0, 12.9));
        assert!(!h.battery_fresh(10.0, 13.0));
        assert_eq!(HealthLimits::default().battery_max_age, 5.0);
    }

    #[test]
    fn a_silent_imu_hands_the_heading_to_the_gps_course_and_is_reported_once() {
        let mut h = SensorHealth::new(HealthLimits::default());
        let mut ev = Vec::new();
        let u = h.update(&readings(0.0, 0.0, -40.0), None, &mut ev);
        assert_eq!(u.heading, Some((45.0, HeadingSource::Imu)));
        assert!(ev.is_empty(), "{ev:?}");
        let u = h.update(&readings(2.0, 0.0, -41.0), Some(45.0), &mut ev);
        assert_eq!(u.heading, Some((47.0, HeadingSource::GpsCourse)));
        h.update(&readings(2.1, 0.0, -40.5), Some(47.0), &mut ev);
        assert!(matches!(
            ev.as_slice(),
            [FaultEvent::FaultRaised {
                sensor: Sensor::Imu,
                ..
            }]
        ));
        ev.clear();
        h.update(&readings(3.0, 3.0, -40.0), Some(47.0), &mut ev);
        assert!(matches!(
            ev.as_slice(),
            [FaultEvent::FaultCleared {
                sensor: Sensor::Imu,
                ..
            }]
        ));
        assert_eq!(h.fault(Sensor::Imu), None);
    }

    #[test]
    fn an_unknown_course_is_never_steered_by() {
        let mut h = SensorHealth::new(HealthLimits::default());
        let mut ev = Vec::new();
        // The IMU is silent and the boat moves, but the receiver knows no course.
        let mut r = readings(2.0, 0.0, -40.0);
        r.gps = r.gps.map(|g| GpsFix {
            course_over_ground: None,
            ..g
        });
        let u = h.update(&r, Some(123.0), &mut ev);
        assert_eq!(u.heading, Some((123.0, HeadingSource::Stale)));
        assert!(u.gps);
        // Nothing held either: no heading at all rather than north.
        let u = h.update(&r, None, &mut ev);
        assert_eq!(u.heading, None);
    }

    #[test]
    fn a_vane_that_never_moves_while_the_boat_turns_is_stuck() {
        let mut h = SensorHealth::new(HealthLimits::default());
        let mut ev = Vec::new();
        let mut r = readings(0.0, 0.0, -40.0);
        let mut last = None;
        for i in 0..80 {
            r.time = f64::from(i) * 0.1;
            r.vane = r.vane.map(|v| VaneReading { time: r.time, ..v });
            r.gps = r.gps.map(|g| GpsFix { time: r.time, ..g });
            r.imu = r.imu.map(|m| ImuReading {
                time: r.time,
                heading: 45.0 + f64::from(i),
                ..m
            });
            last = Some(h.update(&r, None, &mut ev));
        }
        assert!(h.fault(Sensor::Vane).is_some_and(|w| w.contains("stuck")));
        assert_eq!(last.and_then(|u| u.apparent_wind_angle), None);
        // The same reading on a steady heading is a steady wind, not a fault.
        let mut h = SensorHealth::new(HealthLimits::default());
        let mut r = readings(0.0, 0.0, -40.0);
        for i in 0..80 {
            r.time = f64::from(i) * 0.1;
            r.vane = r.vane.map(|v| VaneReading { time: r.time, ..v });
            r.imu = r.imu.map(|m| ImuReading { time: r.time, ..m });
            r.gps = r.gps.map(|g| GpsFix { time: r.time, ..g });
            h.update(&r, None, &mut Vec::new());
        }
        assert_eq!(h.fault(Sensor::Vane), None);
    }
}
