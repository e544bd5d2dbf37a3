//! The rudder servo and the sail winch, driven by pulse widths.
//!
//! Every pulse goes through the servo's own limits ([`PulseLimits::clamp`]) before it reaches
//! the output, whatever asked for it (the reference implementation forgot this). The output is
//! any [`PulseOutput`]: an embedded-hal [`SetDutyCycle`] channel through [`DutyCyclePulse`], or
//! the Raspberry Pi's PWM in `hw::rpi` (feature `rpi`).

use embedded_hal::delay::DelayNs;
use embedded_hal::pwm::SetDutyCycle;
use serde::{Deserialize, Serialize};
use thiserror::Error;

use crate::boat::RUDDER_LIMIT_DEG;

/// Something that emits servo pulses of a given width.
pub trait PulseOutput {
    /// The output's error.
    type Error: core::fmt::Debug;
    /// Emits pulses `us` microseconds wide from now on.
    fn set_pulse_us(&mut self, us: f64) -> Result<(), Self::Error>;
}

impl<T: PulseOutput + ?Sized> PulseOutput for &mut T {
    type Error = T::Error;
    fn set_pulse_us(&mut self, us: f64) -> Result<(), Self::Error> {
        (**self).set_pulse_us(us)
    }
}

/// A [`PulseOutput`] over an embedded-hal PWM channel whose period is `period_us`
/// (20 000 us for servos): the duty cycle is `us / period_us`.
#[derive(Debug)]
pub struct DutyCyclePulse<P> {
    pwm: P,
    period_us: f64,
}

impl<P: SetDutyCycle> DutyCyclePulse<P> {
    /// Wraps a channel already running at the given period.
    pub fn new(pwm: P, period_us: f64) -> Self {
        Self { pwm, period_us }
    }

    /// Gives the channel back.
    pub fn release(self) -> P {
        self.pwm
    }
}

impl<P: SetDutyCycle> PulseOutput for DutyCyclePulse<P> {
    type Error = P::Error;
    fn set_pulse_us(&mut self, us: f64) -> Result<(), Self::Error> {
        let max = f64::from(self.pwm.max_duty_cycle());
        let duty = (us / self.period_us * max).round().clamp(0.0, max);
        self.pwm.set_duty_cycle(duty as u16)
    }
}

/// The pulse widths a servo accepts.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PulseLimits {
    /// Shortest pulse, us.
    pub min_us: f64,
    /// Longest pulse, us.
    pub max_us: f64,
}

impl PulseLimits {
    /// `us` within the limits; a non-finite value becomes the middle of the range.
    pub fn clamp(&self, us: f64) -> f64 {
        if us.is_finite() {
            us.clamp(self.min_us, self.max_us)
        } else {
            (self.min_us + self.max_us) / 2.0
        }
    }
}

/// Errors of a servo.
#[derive(Debug, Clone, PartialEq, Eq, Error)]
pub enum ServoError<E> {
    /// The output failed.
    #[error("PWM output error: {0:?}")]
    Output(E),
}

/// How a rudder angle becomes a pulse: `centre_us + trim_us - us_per_deg * deg`
/// (the Black Python: 1500 + 85 - 1000 * deg / 90).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RudderMap {
    /// Pulse of the servo's centre, us.
    pub centre_us: f64,
    /// Trim added so the rudder is straight, us.
    pub trim_us: f64,
    /// Pulse change per degree, us (positive: a starboard rudder angle shortens the pulse).
    pub us_per_deg: f64,
}

impl Default for RudderMap {
    fn default() -> Self {
        Self {
            centre_us: 1500.0,
            trim_us: 85.0,
            us_per_deg: 1000.0 / 90.0,
        }
    }
}

impl RudderMap {
    /// The unclamped pulse, us, for a rudder angle, deg (clamped to +-40 deg first).
    pub fn pulse(&self, deg: f64) -> f64 {
        let deg = if deg.is_finite() {
            deg.clamp(-RUDDER_LIMIT_DEG, RUDDER_LIMIT_DEG)
        } else {
            0.0
        };
        self.centre_us + self.trim_us - self.us_per_deg * deg
    }
}

/// How a sheet position becomes a pulse: `min_us + sheet * (max_us - min_us)`
/// (sail sets 2 and 3: 1100 .. 1380 us).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SheetMap {
    /// Pulse with the sheet fully in, us.
    pub min_us: f64,
    /// Pulse with the sheet fully out, us.
    pub max_us: f64,
}

impl Default for SheetMap {
    fn default() -> Self {
        Self {
            min_us: 1100.0,
            max_us: 1380.0,
        }
    }
}

impl SheetMap {
    /// The unclamped pulse, us, for a sheet in `[0, 1]` (clamped first; NaN is 0.5).
    pub fn pulse(&self, sheet: f64) -> f64 {
        let s = if sheet.is_finite() {
            sheet.clamp(0.0, 1.0)
        } else {
            0.5
        };
        self.min_us + s * (self.max_us - self.min_us)
    }
}

/// One servo: an output and its pulse limits.
#[derive(Debug)]
pub struct Servo<P> {
    out: P,
    limits: PulseLimits,
    last_us: Option<f64>,
}

impl<P: PulseOutput> Servo<P> {
    /// A servo on `out` with the given limits.
    pub fn new(out: P, limits: PulseLimits) -> Self {
        Self {
            out,
            limits,
            last_us: None,
        }
    }

    /// The limits.
    pub fn limits(&self) -> PulseLimits {
        self.limits
    }

    /// The last pulse sent, us.
    pub fn last_pulse(&self) -> Option<f64> {
        self.last_us
    }

    /// Gives the output back.
    pub fn release(self) -> P {
        self.out
    }

    /// Sends a pulse, clamped to the limits; returns the pulse sent.
    pub fn set_pulse(&mut self, us: f64) -> Result<f64, ServoError<P::Error>> {
        let us = self.limits.clamp(us);
        self.out.set_pulse_us(us).map_err(ServoError::Output)?;
        self.last_us = Some(us);
        Ok(us)
    }

    /// The self-test: from the middle of the range, to `min_us`, to `max_us` and back to the
    /// middle in `steps` equal steps per leg (at least 1), waiting `dwell_ms` after each.
    /// Returns every pulse commanded, in order.
    pub fn self_test<D: DelayNs>(
        &mut self,
        delay: &mut D,
        steps: u32,
        dwell_ms: u32,
    ) -> Result<Vec<f64>, ServoError<P::Error>> {
        let steps = steps.max(1);
        let PulseLimits { min_us, max_us } = self.limits;
        let mid = (min_us + max_us) / 2.0;
        let legs = [(mid, min_us), (min_us, max_us), (max_us, mid)];
        let mut sent = vec![self.set_pulse(mid)?];
        delay.delay_ms(dwell_ms);
        for (a, b) in legs {
            for k in 1..=steps {
                let us = a + (b - a) * f64::from(k) / f64::from(steps);
                sent.push(self.set_pulse(us)?);
                delay.delay_ms(dwell_ms);
            }
        }
        Ok(sent)
    }
}

/// The rudder: a [`RudderMap`] in front of a [`Servo`].
#[derive(Debug)]
pub struct Rudder<P> {
    /// The servo.
    pub servo: Servo<P>,
    /// The angle-to-pulse map.
    pub map: RudderMap,
}

impl<P: PulseOutput> Rudder<P> {
    /// Sets the rudder angle, deg (positive turns the bow to starboard); returns the pulse.
    pub fn set_angle(&mut self, deg: f64) -> Result<f64, ServoError<P::Error>> {
        self.servo.set_pulse(self.map.pulse(deg))
    }
}

/// The sail winch: a [`SheetMap`] in front of a [`Servo`].
#[derive(Debug)]
pub struct SailWinch<P> {
    /// The servo.
    pub servo: Servo<P>,
    /// The sheet-to-pulse map.
    pub map: SheetMap,
}

impl<P: PulseOutput> SailWinch<P> {
    /// Sets the sheet, 0 = fully in, 1 = fully out; returns the pulse.
    pub fn set_sheet(&mut self, sheet: f64) -> Result<f64, ServoError<P::Error>> {
        self.servo.set_pulse(self.map.pulse(sheet))
    }
}
