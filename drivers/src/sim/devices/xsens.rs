//! An emulated Xsens MTi-3: the simulated IMU's samples as the device's own Xbus MTData2
//! frames, and its configuration interface answered as the MTi answers it.
//!
//! Sans-IO: [`XsensMti3::receive`] takes what the host sent, [`XsensMti3::sample`] one IMU
//! sample, and [`XsensMti3::take_output`] hands over the bytes the device sends.
//!
//! What is modelled (MT Low-Level Communication Protocol):
//! - power-up ([`XsensMti3::power_up`]): a WakeUp; a WakeUpAck within 500 ms keeps the device
//!   in configuration mode, otherwise it starts measuring with its stored configuration (the
//!   factory's: packet counter, sample time fine, quaternion and status word);
//! - GoToConfig (acknowledged, configuration mode), SetOutputConfiguration (in configuration
//!   mode: stored and echoed as OutputConfiguration; otherwise an Error 0x04), GoToMeasurement
//!   (acknowledged, measurement mode), Reset (acknowledged, then a new power-up);
//! - MTData2 packets: packet counter, sample time fine, quaternion, Euler angles, rate of
//!   turn, status word, each in the coordinate frame (ENU, NED, NWU) and number format
//!   (float32, fixed 12.20, FP16.32, float64) its data id asks for, at its configured rate
//!   (0xFFFF: in every packet); other data ids are accepted and not sent.
//!
//! The orientation follows the conventions of [`crate::hw::xbus`]: pitch 0, roll positive
//! with the starboard side down, yaw in the frame's sense.

use crate::boat::ImuReading;
use crate::hw::xbus::{self, XbusFrame, XbusStream, data_id, mid};

/// The error code of a message not valid in the current state.
pub const ERROR_INVALID_MESSAGE: u8 = 0x04;
/// The Reset acknowledgement.
const RESET_ACK: u8 = 0x41;
/// The wait for a WakeUpAck before measuring, s.
pub const WAKE_UP_WINDOW: f64 = 0.5;

/// The device's state.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum MtiMode {
    /// Just woke up at this time, waiting for a WakeUpAck.
    WakingUp(f64),
    /// Configuration mode: no data.
    Config,
    /// Measurement mode: MTData2 at the configured rates.
    Measurement,
}

/// The factory output configuration.
pub fn factory_outputs() -> Vec<(u16, u16)> {
    vec![
        (data_id::PACKET_COUNTER, 0xFFFF),
        (data_id::SAMPLE_TIME_FINE, 0xFFFF),
        (data_id::QUATERNION, 100),
        (data_id::STATUS_WORD, 0xFFFF),
    ]
}

/// The emulated MTi-3.
#[derive(Debug, Clone)]
pub struct XsensMti3 {
    stream: XbusStream,
    out: Vec<u8>,
    mode: MtiMode,
    outputs: Vec<(u16, u16)>,
    next_due: Vec<f64>,
    counter: u16,
    packets: u64,
}

impl Default for XsensMti3 {
    fn default() -> Self {
        Self::new()
    }
}

impl XsensMti3 {
    /// A device with its factory configuration, not yet powered (see [`XsensMti3::power_up`]).
    pub fn new() -> Self {
        let outputs = factory_outputs();
        Self {
            stream: XbusStream::new(),
            out: Vec::new(),
            mode: MtiMode::Config,
            next_due: vec![f64::NEG_INFINITY; outputs.len()],
            outputs,
            counter: 0,
            packets: 0,
        }
    }

    /// Powers up (or restarts) at `now` (s): sends WakeUp.
    pub fn power_up(&mut self, now: f64) {
        self.stream.reset();
        self.mode = MtiMode::WakingUp(now);
        self.send(XbusFrame::new(mid::WAKE_UP, Vec::new()));
    }

    /// The state.
    pub fn mode(&self) -> MtiMode {
        self.mode
    }

    /// The output configuration in use: `(data id, Hz)`.
    pub fn outputs(&self) -> &[(u16, u16)] {
        &self.outputs
    }

    /// MTData2 packets sent so far.
    pub fn packets(&self) -> u64 {
        self.packets
    }

    /// The bytes the device sent since the last call.
    pub fn take_output(&mut self) -> Vec<u8> {
        std::mem::take(&mut self.out)
    }

    fn send(&mut self, f: XbusFrame) {
        if let Ok(bytes) = f.encode() {
            self.out.extend_from_slice(&bytes);
        }
    }

    fn start_measuring(&mut self) {
        self.mode = MtiMode::Measurement;
        self.next_due = vec![f64::NEG_INFINITY; self.outputs.len()];
    }

    /// Takes bytes the host sent and answers the messages in them.
    pub fn receive(&mut self, bytes: &[u8]) {
        for frame in self.stream.push(bytes).into_iter().flatten() {
            match frame.mid {
                mid::WAKE_UP_ACK => {
                    if matches!(self.mode, MtiMode::WakingUp(_)) {
                        self.mode = MtiMode::Config;
                    }
                }
                mid::GO_TO_CONFIG => {
                    self.mode = MtiMode::Config;
                    self.send(XbusFrame::new(mid::GO_TO_CONFIG_ACK, Vec::new()));
                }
                mid::GO_TO_MEASUREMENT => {
                    self.send(XbusFrame::new(mid::GO_TO_MEASUREMENT_ACK, Vec::new()));
                    self.start_measuring();
                }
                mid::SET_OUTPUT_CONFIGURATION => {
                    let valid = frame.data.len().is_multiple_of(4) && !frame.data.is_empty();
                    if self.mode == MtiMode::Config && valid {
                        self.outputs = frame
                            .data
                            .chunks_exact(4)
                            .map(|c| {
                                (
                                    u16::from_be_bytes([c[0], c[1]]),
                                    u16::from_be_bytes([c[2], c[3]]),
                                )
                            })
                            .collect();
                        self.next_due = vec![f64::NEG_INFINITY; self.outputs.len()];
                        self.send(XbusFrame::new(mid::OUTPUT_CONFIGURATION, frame.data));
                    } else {
                        self.send(XbusFrame::new(mid::ERROR, vec![ERROR_INVALID_MESSAGE]));
                    }
                }
                mid::RESET => {
                    self.send(XbusFrame::new(RESET_ACK, Vec::new()));
                    // The WakeUp follows; its window starts at the next sample's time.
                    self.mode = MtiMode::WakingUp(f64::NAN);
                    self.send(XbusFrame::new(mid::WAKE_UP, Vec::new()));
                }
                _ => {}
            }
        }
    }

    /// One sample of the simulated IMU: an MTData2 packet when measuring and an output is due.
    pub fn sample(&mut self, r: &ImuReading) {
        if let MtiMode::WakingUp(since) = self.mode {
            if since.is_nan() {
                self.mode = MtiMode::WakingUp(r.time);
                return;
            }
            if r.time - since < WAKE_UP_WINDOW {
                return;
            }
            self.start_measuring();
        }
        if self.mode != MtiMode::Measurement {
            return;
        }
        let t = r.time;
        let mut due = vec![false; self.outputs.len()];
        let mut any = false;
        for (i, &(_, hz)) in self.outputs.iter().enumerate() {
            if hz == 0xFFFF || hz == 0 {
                continue;
            }
            if t + 1e-6 >= self.next_due[i] {
                let period = 1.0 / f64::from(hz);
                self.next_due[i] = ((t + 1e-6) / period).floor() * period + period;
                due[i] = true;
                any = true;
            }
        }
        if !any {
            return;
        }
        let mut data = Vec::with_capacity(64);
        for (i, &(id, hz)) in self.outputs.iter().enumerate() {
            if (hz == 0xFFFF || due[i])
                && let Some(p) = packet(id, r, self.counter)
            {
                data.extend_from_slice(&id.to_be_bytes());
                data.push(p.len() as u8);
                data.extend_from_slice(&p);
            }
        }
        self.counter = self.counter.wrapping_add(1);
        self.packets += 1;
        self.send(XbusFrame::new(mid::MT_DATA2, data));
    }
}

/// Encodes reals in the number format of the id's low two bits.
fn reals(id: u16, values: &[f64]) -> Vec<u8> {
    let mut out = Vec::with_capacity(values.len() * 8);
    for &v in values {
        match id & 0x3 {
            0 => out.extend_from_slice(&(v as f32).to_be_bytes()),
            1 => out.extend_from_slice(&((v * f64::from(1u32 << 20)).round() as i32).to_be_bytes()),
            2 => {
                let fixed = (v * 4_294_967_296.0).round() as i64;
                out.extend_from_slice(&(fixed as u32).to_be_bytes());
                out.extend_from_slice(&((fixed >> 32) as i16).to_be_bytes());
            }
            _ => out.extend_from_slice(&v.to_be_bytes()),
        }
    }
    out
}

/// The yaw, deg, of a compass heading in the frame of the id's bits 2..3 (`None`: reserved).
fn yaw_of(id: u16, heading: f64) -> Option<f64> {
    let yaw = match id & 0x000C {
        0x0 => 90.0 - heading,
        0x4 => heading,
        0x8 => -heading,
        _ => return None,
    };
    Some(sailing::wrap_180(yaw))
}

/// The Euler pitch, deg, of a bow-up pitch in the id's frame (y left in ENU and NWU: bow up
/// is a negative pitch; y right in NED).
fn pitch_of(id: u16, bow_up: f64) -> f64 {
    if id & 0x000C == 0x4 { bow_up } else { -bow_up }
}

/// The gyroscope z value, rad/s, of a clockwise rate of turn (deg/s) in the id's frame.
fn gyro_z(id: u16, clockwise: f64) -> f64 {
    if id & 0x000C == 0x4 {
        clockwise.to_radians()
    } else {
        -clockwise.to_radians()
    }
}

fn packet(id: u16, r: &ImuReading, counter: u16) -> Option<Vec<u8>> {
    match id & 0xFFF0 {
        data_id::PACKET_COUNTER => Some(counter.to_be_bytes().to_vec()),
        data_id::SAMPLE_TIME_FINE => {
            let fine = (r.time * 10_000.0).round().rem_euclid(4_294_967_296.0) as u32;
            Some(fine.to_be_bytes().to_vec())
        }
        data_id::STATUS_WORD => Some(0x0000_0003u32.to_be_bytes().to_vec()),
        data_id::EULER_ANGLES => {
            let yaw = yaw_of(id, r.heading)?;
            Some(reals(id, &[r.roll, pitch_of(id, r.pitch), yaw]))
        }
        data_id::QUATERNION => {
            // Z-Y-X (yaw, pitch, roll), as the decoder reads it back.
            let yaw = yaw_of(id, r.heading)?.to_radians();
            let (sr, cr) = (r.roll.to_radians() / 2.0).sin_cos();
            let (sp, cp) = (pitch_of(id, r.pitch).to_radians() / 2.0).sin_cos();
            let (sy, cy) = (yaw / 2.0).sin_cos();
            Some(reals(
                id,
                &[
                    cr * cp * cy + sr * sp * sy,
                    sr * cp * cy - cr * sp * sy,
                    cr * sp * cy + sr * cp * sy,
                    cr * cp * sy - sr * sp * cy,
                ],
            ))
        }
        data_id::RATE_OF_TURN => Some(reals(id, &[0.0, 0.0, gyro_z(id, r.rate_of_turn)])),
        // A reading without a heave sends no free acceleration (as an MTi that has none).
        data_id::FREE_ACCELERATION => {
            let up = r.heave_acceleration?;
            let z = if id & 0x000C == 0x4 { -up } else { up };
            Some(reals(id, &[0.0, 0.0, z]))
        }
        _ => None,
    }
}

/// The host's frames a test or the driver would send, for convenience.
pub fn configuration(hz: u16) -> Vec<XbusFrame> {
    xbus::configuration_sequence(hz)
        .into_iter()
        .map(|(f, _)| f)
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::hw::xbus::{MtData2, XbusMessage};

    fn reading(time: f64) -> ImuReading {
        ImuReading {
            time,
            heading: 300.0,
            rate_of_turn: -4.0,
            roll: 12.0,
            pitch: -3.5,
            heave_acceleration: Some(1.25),
        }
    }

    fn messages(bytes: &[u8]) -> Vec<XbusMessage> {
        XbusStream::new()
            .push(bytes)
            .into_iter()
            .map(|f| XbusMessage::from_frame(&f.expect("frame")).expect("message"))
            .collect()
    }

    fn configured(hz: u16) -> XsensMti3 {
        let mut m = XsensMti3::new();
        m.power_up(0.0);
        for f in configuration(hz) {
            m.receive(&f.encode().expect("encode"));
        }
        m
    }

    #[test]
    fn the_configuration_is_acknowledged_step_by_step() {
        let mut m = configured(20);
        let acks: Vec<XbusMessage> = messages(&m.take_output());
        let expected: Vec<XbusMessage> = std::iter::once(XbusMessage::WakeUp)
            .chain(
                xbus::configuration_sequence(20)
                    .into_iter()
                    .map(|(_, ack)| XbusMessage::Ack(ack)),
            )
            .collect();
        assert_eq!(acks, expected);
        assert_eq!(m.mode(), MtiMode::Measurement);
        assert_eq!(m.outputs(), &xbus::windward_outputs(20)[..]);
    }

    #[test]
    fn samples_decode_to_the_reading_in_every_frame_and_format() {
        for (frame_bits, format, orientation) in [0x0, 0x4, 0x8]
            .into_iter()
            .flat_map(|f| (0..4u16).map(move |n| (f, n)))
            .flat_map(|(f, n)| [(f, n, data_id::EULER_ANGLES), (f, n, data_id::QUATERNION)])
        {
            {
                let mut m = XsensMti3::new();
                m.receive(&xbus::go_to_config().encode().expect("encode"));
                let outputs = [
                    (orientation | frame_bits | format, 20),
                    (data_id::RATE_OF_TURN | frame_bits | format, 20),
                    (data_id::FREE_ACCELERATION | frame_bits | format, 20),
                ];
                m.receive(
                    &xbus::set_output_configuration(&outputs)
                        .encode()
                        .expect("e"),
                );
                m.receive(&xbus::go_to_measurement().encode().expect("encode"));
                m.take_output();
                m.sample(&reading(1.0));
                let msgs = messages(&m.take_output());
                let Some(XbusMessage::MtData2(d)) = msgs.first() else {
                    panic!("MTData2: {msgs:?}");
                };
                let r = d.to_reading(1.0).expect("a reading");
                // float32 and fixed 12.20 (1e-6 rad/s) are the coarse ones.
                let tol = if format <= 1 { 1e-4 } else { 1e-6 };
                assert!(
                    (sailing::wrap_180(r.heading - 300.0)).abs() < tol
                        && (r.rate_of_turn + 4.0).abs() < tol
                        && (r.roll - 12.0).abs() < tol
                        && (r.pitch + 3.5).abs() < tol
                        && r.heave_acceleration.is_some_and(|a| (a - 1.25).abs() < tol),
                    "frame {frame_bits:#x} format {format} {orientation:#x}: {r:?}"
                );
            }
        }
    }

    #[test]
    fn a_reading_without_heave_sends_no_free_acceleration() {
        let mut m = configured(20);
        m.take_output();
        m.sample(&ImuReading {
            heave_acceleration: None,
            ..reading(1.0)
        });
        let msgs = messages(&m.take_output());
        let Some(XbusMessage::MtData2(d)) = msgs.first() else {
            panic!("MTData2: {msgs:?}");
        };
        assert_eq!(d.free_acceleration, None);
        let r = d.to_reading(1.0).expect("a reading");
        assert_eq!(r.heave_acceleration, None);
        assert!((r.pitch + 3.5).abs() < 1e-4, "{r:?}");
    }

    #[test]
    fn unacknowledged_wake_up_measures_the_factory_quaternion() {
        let mut m = XsensMti3::new();
        m.power_up(0.0);
        m.sample(&reading(0.2));
        assert!(matches!(m.mode(), MtiMode::WakingUp(_)));
        m.sample(&reading(0.6));
        assert_eq!(m.mode(), MtiMode::Measurement);
        let msgs = messages(&m.take_output());
        let Some(XbusMessage::MtData2(d)) = msgs.last() else {
            panic!("MTData2: {msgs:?}");
        };
        let MtData2 {
            quaternion,
            rate_of_turn,
            packet_counter,
            ..
        } = *d;
        let (roll, yaw, _) = quaternion.expect("a quaternion").roll_yaw();
        assert!((roll - 12.0).abs() < 1e-4 && (yaw - sailing::wrap_180(90.0 - 300.0)).abs() < 1e-4);
        assert_eq!((rate_of_turn, packet_counter), (None, Some(0)));
        assert!(d.to_reading(0.6).is_none(), "no rate of turn: no reading");
    }

    #[test]
    fn output_configuration_outside_config_mode_is_an_error() {
        let mut m = configured(20);
        m.take_output();
        m.receive(
            &xbus::set_output_configuration(&[(0x2030, 10)])
                .encode()
                .expect("e"),
        );
        assert_eq!(
            messages(&m.take_output()),
            vec![XbusMessage::Error(ERROR_INVALID_MESSAGE)]
        );
        assert_eq!(m.outputs(), &xbus::windward_outputs(20)[..]);
    }

    #[test]
    fn rates_decimate_the_samples() {
        let mut m = configured(10);
        m.take_output();
        for i in 0..20 {
            m.sample(&reading(f64::from(i) * 0.05));
        }
        assert_eq!(m.packets(), 10, "10 Hz out of 20 Hz samples");
    }
}
