//! Sensor models: each samples the ground truth on its own schedule with its own noise and
//! keeps its latest sample, which is what [`crate::Readings`] reports (see the freshness rule
//! in [`crate::boat`]). Scripted faults silence, freeze or corrupt them.

use super::TruthState;
use super::faults::FaultSchedule;
use super::noise::{GaussianDraw, OrnsteinUhlenbeck, Stream, gaussian, stream_rng, uniform};
use super::scenario::{FaultKind, SensorConfig};
use super::waves::{SurfaceSnapshot, Waves};
use crate::boat::{BatteryReading, FixQuality, GpsFix, ImuReading, ObstacleSighting, VaneReading};
use rand_chacha::ChaCha8Rng;
use sailing::geo::{LocalFrame, Point};
use sailing::{wrap_180, wrap_360};

/// An obstacle in the simulated world: a circle on the water.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct SimObstacle {
    /// Centre, m east of the origin.
    pub x: f64,
    /// Centre, m north of the origin.
    pub y: f64,
    /// Radius, m.
    pub radius: f64,
}

/// When a periodic sensor is next due: sample times are multiples of its period.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Schedule {
    period: f64,
    next: u64,
}

impl Schedule {
    fn new(rate_hz: f64) -> Self {
        Self {
            period: 1.0 / rate_hz,
            next: 0,
        }
    }

    fn is_due(&self, t: f64) -> bool {
        t + 1e-9 >= self.next as f64 * self.period
    }

    /// Whether a sample is due at `t` (at most one per call; catches up without bursts).
    fn due(&mut self, t: f64) -> bool {
        // A small tolerance so that a 0.2 s period lands on the 0.2 s physics step.
        if self.is_due(t) {
            self.next = ((t + 1e-9) / self.period).floor() as u64 + 1;
            true
        } else {
            false
        }
    }
}

/// An IMU sample as taken: the truth it saw, the noise drawn for it (the streams move on at
/// once, as if it were evaluated) and the wave field under the hull, turned into an
/// [`ImuReading`] only when read. The control loop reads the IMU at 10 Hz while it samples at
/// 20 Hz, so half the samples are overwritten unread and never pay for their logarithms,
/// cosines and the surface's sines; a read one is the same, bit for bit.
#[derive(Debug, Clone, Copy, PartialEq)]
struct TakenImu {
    time: f64,
    heading: f64,
    yaw_rate: f64,
    heel: f64,
    x: f64,
    y: f64,
    velocity: (f64, f64),
    /// Heading, rate and roll noise (the IMU's stream), then pitch and heave noise (the
    /// motion stream).
    noise: [GaussianDraw; 5],
    sea: SurfaceSnapshot,
}

impl TakenImu {
    fn reading(&self, c: &super::scenario::ImuConfig) -> ImuReading {
        let [n_heading, n_rate, n_roll, n_pitch, n_heave] = self.noise;
        let heading = wrap_360(self.heading + c.heading_noise * n_heading.value());
        let rate_of_turn = self.yaw_rate + c.rate_noise * n_rate.value();
        let roll = self.heel + c.roll_noise * n_roll.value();
        let h = self.heading.to_radians();
        let sea = self
            .sea
            .surface_at(self.x, self.y, (h.sin(), h.cos()), self.velocity);
        ImuReading {
            time: self.time,
            heading,
            rate_of_turn,
            roll,
            pitch: sea.slope.atan().to_degrees() + c.pitch_noise * n_pitch.value(),
            heave_acceleration: Some(sea.vertical_acceleration + c.heave_noise * n_heave.value()),
        }
    }
}

/// All the sensors of the boat.
#[derive(Debug, Clone)]
pub struct Sensors {
    config: SensorConfig,
    frame: LocalFrame,
    gps_due: Schedule,
    imu_due: Schedule,
    vane_due: Schedule,
    battery_due: Schedule,
    camera_due: Schedule,
    gps_rng: ChaCha8Rng,
    imu_rng: ChaCha8Rng,
    /// The pitch and heave noise: its own stream ([`Stream::ImuMotion`]), so the other
    /// readings of a seed are what they were before the IMU reported them.
    imu_motion_rng: ChaCha8Rng,
    vane_rng: ChaCha8Rng,
    battery_rng: ChaCha8Rng,
    camera_rng: ChaCha8Rng,
    gps_error: (OrnsteinUhlenbeck, OrnsteinUhlenbeck),
    stuck_vane: Option<f64>,
    /// Latest GPS fix.
    pub gps: Option<GpsFix>,
    /// Latest IMU sample, when evaluated ([`Sensors::imu`]).
    imu: Option<ImuReading>,
    /// A later IMU sample, taken but not yet evaluated.
    imu_taken: Option<TakenImu>,
    /// Latest vane sample.
    pub vane: Option<VaneReading>,
    /// Latest battery sample.
    pub battery: Option<BatteryReading>,
    /// Latest camera frame's sightings.
    pub obstacles: Vec<ObstacleSighting>,
}

impl Sensors {
    /// The sensors of a scenario, for a seed, reporting positions around `frame`'s origin.
    pub fn new(config: &SensorConfig, frame: LocalFrame, seed: u64) -> Self {
        let mut gps_rng = stream_rng(seed, Stream::Gps);
        let gps_error = (
            OrnsteinUhlenbeck::new(1.0, &mut gps_rng),
            OrnsteinUhlenbeck::new(1.0, &mut gps_rng),
        );
        Self {
            config: config.clone(),
            frame,
            gps_due: Schedule::new(config.gps.rate),
            imu_due: Schedule::new(config.imu.rate),
            vane_due: Schedule::new(config.vane.rate),
            battery_due: Schedule::new(config.battery.rate),
            camera_due: Schedule::new(config.camera.rate),
            gps_rng,
            imu_rng: stream_rng(seed, Stream::Imu),
            imu_motion_rng: stream_rng(seed, Stream::ImuMotion),
            vane_rng: stream_rng(seed, Stream::Vane),
            battery_rng: stream_rng(seed, Stream::Battery),
            camera_rng: stream_rng(seed, Stream::Camera),
            gps_error,
            stuck_vane: None,
            gps: None,
            imu: None,
            imu_taken: None,
            vane: None,
            battery: None,
            obstacles: Vec::new(),
        }
    }

    /// The latest IMU sample (evaluated now if it was not yet).
    pub fn imu(&mut self) -> Option<ImuReading> {
        if let Some(taken) = self.imu_taken.take() {
            self.imu = Some(taken.reading(&self.config.imu));
        }
        self.imu
    }

    /// Whether any sensor has a sample due at `t`.
    pub fn any_due(&self, t: f64) -> bool {
        [
            &self.gps_due,
            &self.imu_due,
            &self.vane_due,
            &self.battery_due,
            &self.camera_due,
        ]
        .iter()
        .any(|s| s.is_due(t))
    }

    /// Takes the samples due at the truth's time; the IMU's pitch and heave are those of the
    /// surface under the hull ([`Waves::surface_at`]).
    pub fn sample(
        &mut self,
        truth: &TruthState,
        battery: (f64, f64),
        obstacles: &[SimObstacle],
        faults: &FaultSchedule,
        waves: &Waves,
    ) {
        let t = truth.time;
        if self.gps_due.due(t) {
            self.sample_gps(truth, faults);
        }
        if self.imu_due.due(t) && !faults.active(FaultKind::ImuLost, t) {
            let (r, m) = (&mut self.imu_rng, &mut self.imu_motion_rng);
            let noise = [
                GaussianDraw::take(r),
                GaussianDraw::take(r),
                GaussianDraw::take(r),
                GaussianDraw::take(m),
                GaussianDraw::take(m),
            ];
            let v = truth.velocity_over_ground;
            let taken = TakenImu {
                time: t,
                heading: truth.heading,
                yaw_rate: truth.yaw_rate,
                heel: truth.heel,
                x: truth.x,
                y: truth.y,
                velocity: (v.east, v.north),
                noise,
                sea: waves.snapshot(),
            };
            self.imu_taken = Some(taken);
        }
        if self.vane_due.due(t) {
            self.sample_vane(truth, faults);
        }
        if self.battery_due.due(t) {
            let c = &self.config.battery;
            let r = &mut self.battery_rng;
            self.battery = Some(BatteryReading {
                time: t,
                voltage: battery.0 + c.voltage_noise * gaussian(r),
                current: battery.1 + c.current_noise * gaussian(r),
            });
        }
        if self.camera_due.due(t) && !faults.active(FaultKind::CameraLost, t) {
            self.sample_camera(truth, obstacles);
        }
    }

    fn sample_gps(&mut self, truth: &TruthState, faults: &FaultSchedule) {
        let t = truth.time;
        let c = &self.config.gps;
        let r = &mut self.gps_rng;
        // The correlated error wanders whether or not a fix gets through.
        let dt = 1.0 / c.rate;
        let ex = self.gps_error.0.step(1.0, c.position_time_constant, dt, r) * c.position_noise;
        let ey = self.gps_error.1.step(1.0, c.position_time_constant, dt, r) * c.position_noise;
        let dropped = uniform(r) < c.dropout_probability;
        if faults.active(FaultKind::GpsLost, t) || dropped {
            return;
        }
        if faults.active(FaultKind::GpsNoFix, t) {
            let (lat, lon) = self.gps.map_or((0.0, 0.0), |g| (g.lat, g.lon));
            self.gps = Some(GpsFix {
                time: t,
                lat,
                lon,
                speed_over_ground: 0.0,
                course_over_ground: None,
                quality: FixQuality::NoFix,
                satellites: 2,
            });
            return;
        }
        let jumps = faults.find(FaultKind::GpsJumps, t);
        let (jump_p, jump_max) = match jumps {
            Some(f) => (1.0, f.magnitude.unwrap_or(20.0)),
            None => (c.jump_probability, c.jump_max),
        };
        let (mut jx, mut jy) = (0.0, 0.0);
        if uniform(r) < jump_p {
            let d = jump_max * uniform(r).sqrt();
            let a = uniform(r) * std::f64::consts::TAU;
            jx = d * a.sin();
            jy = d * a.cos();
        }
        let sailing::geo::LatLon { lat, lon } = self
            .frame
            .to_latlon(Point::new(truth.x + ex + jx, truth.y + ey + jy));
        let ve = truth.velocity_over_ground.east + c.velocity_noise * gaussian(r);
        let vn = truth.velocity_over_ground.north + c.velocity_noise * gaussian(r);
        let v = sailing::Velocity {
            east: ve,
            north: vn,
        };
        self.gps = Some(GpsFix {
            time: t,
            lat,
            lon,
            speed_over_ground: v.speed(),
            course_over_ground: Some(v.course()),
            quality: FixQuality::Fix3d,
            satellites: c.satellites,
        });
    }

    fn sample_vane(&mut self, truth: &TruthState, faults: &FaultSchedule) {
        let t = truth.time;
        if faults.active(FaultKind::VaneLost, t) {
            return;
        }
        let c = &self.config.vane;
        let r = &mut self.vane_rng;
        let measured = wrap_180(truth.apparent_wind.angle + c.angle_noise * gaussian(r));
        let angle = if faults.active(FaultKind::VaneStuck, t) {
            *self.stuck_vane.get_or_insert(
                self.vane
                    .map_or(measured, |v: VaneReading| v.apparent_wind_angle),
            )
        } else {
            self.stuck_vane = None;
            measured
        };
        let speed = c
            .reports_speed
            .then(|| (truth.apparent_wind.speed + c.speed_noise * gaussian(r)).max(0.0));
        self.vane = Some(VaneReading {
            time: t,
            apparent_wind_angle: angle,
            apparent_wind_speed: speed,
        });
    }

    fn sample_camera(&mut self, truth: &TruthState, obstacles: &[SimObstacle]) {
        let c = &self.config.camera;
        let r = &mut self.camera_rng;
        self.obstacles.clear();
        for o in obstacles {
            let (dx, dy) = (o.x - truth.x, o.y - truth.y);
            let range = (dx.hypot(dy) - o.radius).max(0.0);
            let bearing = wrap_180(dx.atan2(dy).to_degrees() - truth.heading);
            if range <= c.range && bearing.abs() <= c.half_field_of_view {
                self.obstacles.push(ObstacleSighting {
                    time: truth.time,
                    bearing: wrap_180(bearing + c.bearing_noise * gaussian(r)),
                    range: (range + c.range_noise * gaussian(r)).max(0.0),
                });
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    use crate::boat::Controller;
    use crate::sim::scenario::WavesConfig;
    use sailing::geo::LatLon;
    use sailing::{ApparentWind, TrueWind, Velocity};

    fn truth(i: u32) -> TruthState {
        let t = f64::from(i) * 0.02;
        TruthState {
            time: t,
            x: 0.4 * t,
            y: 5.0 - 0.3 * t,
            heading: wrap_360(100.0 + 37.0 * t),
            speed_through_water: 0.5,
            sway: 0.01,
            velocity_over_ground: Velocity {
                east: 0.4,
                north: -0.3,
            },
            yaw_rate: 3.0,
            heel: 8.0,
            true_wind: TrueWind {
                direction: 0.0,
                speed: 3.0,
            },
            apparent_wind: ApparentWind {
                angle: 40.0,
                speed: 3.2,
            },
            rudder: 0.0,
            sheet: 0.3,
            sail_angle_of_attack: 10.0,
            rudder_inflow: 0.5,
            rudder_angle_of_attack: 0.0,
            wave_height: 0.15,
            controller: Controller::Autopilot,
        }
    }

    /// The IMU sample as it was computed when taken, before samples were evaluated when read.
    fn eager(
        c: &super::super::scenario::ImuConfig,
        r: &mut ChaCha8Rng,
        m: &mut ChaCha8Rng,
        truth: &TruthState,
        waves: &Waves,
    ) -> ImuReading {
        let heading = wrap_360(truth.heading + c.heading_noise * gaussian(r));
        let rate_of_turn = truth.yaw_rate + c.rate_noise * gaussian(r);
        let roll = truth.heel + c.roll_noise * gaussian(r);
        let h = truth.heading.to_radians();
        let v = truth.velocity_over_ground;
        let sea = waves.surface_at(truth.x, truth.y, (h.sin(), h.cos()), (v.east, v.north));
        ImuReading {
            time: truth.time,
            heading,
            rate_of_turn,
            roll,
            pitch: sea.slope.atan().to_degrees() + c.pitch_noise * gaussian(m),
            heave_acceleration: Some(sea.vertical_acceleration + c.heave_noise * gaussian(m)),
        }
    }

    fn reading_bits(r: &ImuReading) -> [u64; 6] {
        [
            r.time.to_bits(),
            r.heading.to_bits(),
            r.rate_of_turn.to_bits(),
            r.roll.to_bits(),
            r.pitch.to_bits(),
            r.heave_acceleration.unwrap_or(f64::NAN).to_bits(),
        ]
    }

    #[test]
    fn an_imu_sample_read_late_or_never_is_the_one_computed_when_taken() {
        let waves_config = WavesConfig {
            height: 0.2,
            period: 1.3,
            direction: Some(10.0),
            components: 4,
            spread: 20.0,
        };
        let mut waves = Waves::new(&waves_config, &[], 0.0, 21);
        let config = SensorConfig::default();
        let mut s = Sensors::new(&config, LocalFrame::new(LatLon::new(50.0, -1.0)), 21);
        let (mut r, mut m) = (
            stream_rng(21, Stream::Imu),
            stream_rng(21, Stream::ImuMotion),
        );
        let faults = FaultSchedule::new(&[]);
        let mut read = 0;
        for i in 0..2000 {
            let t = truth(i);
            waves.advance(t.time, 0.02);
            let due = s.imu_due.is_due(t.time);
            s.sample(&t, (12.0, 0.5), &[], &faults, &waves);
            if !due {
                continue;
            }
            let expected = eager(&config.imu, &mut r, &mut m, &t, &waves);
            // Read one sample in three (and some twice); the others are overwritten unread.
            if i % 3 == 0 {
                let got = s.imu().expect("a sample");
                assert_eq!(reading_bits(&got), reading_bits(&expected), "{i}");
                let again = s.imu().expect("a sample");
                assert_eq!(reading_bits(&again), reading_bits(&expected), "{i}");
                read += 1;
            }
        }
        assert!(read > 100, "{read}");
    }

    #[test]
    fn schedules_land_on_their_period() {
        let mut s = Schedule::new(5.0);
        let due: Vec<u32> = (0..=50)
            .filter(|i| s.due(f64::from(*i) * 0.02))
            .map(|i| i as u32)
            .collect();
        assert_eq!(due, vec![0, 10, 20, 30, 40, 50]);
        let mut s = Schedule::new(20.0);
        let n = (0..500).filter(|i| s.due(f64::from(*i) * 0.02)).count();
        // 10 s at 20 Hz sampled on a 50 Hz grid.
        assert!((199..=201).contains(&n), "{n}");
    }
}
