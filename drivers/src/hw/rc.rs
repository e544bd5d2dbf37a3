//! The RC multiplexer's selector: the transmitter's channel-5 pulse on a GPIO.
//!
//! A pulse wider than 1500 us means a human is in control; no pulse for 0.1 s means the Pi is
//! (the multiplexer itself hands the servos to the Pi when the RC signal is lost). This is a
//! sans-IO state machine fed with edge timestamps in microseconds, so it can be tested
//! without a GPIO; the rppal interrupt glue feeds it on the boat.

use crate::boat::Controller;

/// An edge of the channel signal.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Edge {
    /// Low to high: a pulse starts.
    Rising,
    /// High to low: a pulse ends.
    Falling,
}

/// Settings of the selector.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RcSettings {
    /// A pulse wider than this, us, means a human is in control.
    pub human_above_us: u32,
    /// With no valid pulse for this long, us, the Pi is in control.
    pub timeout_us: u64,
    /// Narrowest plausible pulse, us (shorter ones are glitches and ignored).
    pub min_pulse_us: u32,
    /// Widest plausible pulse, us.
    pub max_pulse_us: u32,
}

impl Default for RcSettings {
    fn default() -> Self {
        Self {
            human_above_us: 1500,
            timeout_us: 100_000,
            min_pulse_us: 800,
            max_pulse_us: 2200,
        }
    }
}

/// The selector's state machine.
#[derive(Debug, Clone)]
pub struct RcMux {
    settings: RcSettings,
    rise: Option<u64>,
    last_pulse: Option<(u64, u32)>,
    glitches: u64,
}

impl RcMux {
    /// A selector that has seen nothing (the Pi in control).
    pub fn new(settings: RcSettings) -> Self {
        Self {
            settings,
            rise: None,
            last_pulse: None,
            glitches: 0,
        }
    }

    /// Feeds one edge at `t_us` (a monotonic microsecond clock).
    pub fn edge(&mut self, edge: Edge, t_us: u64) {
        match edge {
            Edge::Rising => self.rise = Some(t_us),
            Edge::Falling => {
                let Some(r) = self.rise.take() else {
                    // A falling edge without its rising edge (missed, or started mid-pulse).
                    return;
                };
                let width = t_us.saturating_sub(r);
                if (u64::from(self.settings.min_pulse_us)..=u64::from(self.settings.max_pulse_us))
                    .contains(&width)
                {
                    self.last_pulse = Some((t_us, width as u32));
                } else {
                    self.glitches += 1;
                }
            }
        }
    }

    /// The width of the latest valid pulse, us, if it is not older than the timeout.
    pub fn pulse_width(&self, now_us: u64) -> Option<u32> {
        match self.last_pulse {
            Some((t, w)) if now_us.saturating_sub(t) <= self.settings.timeout_us => Some(w),
            _ => None,
        }
    }

    /// Who is in control at `now_us`.
    pub fn controller(&self, now_us: u64) -> Controller {
        match self.pulse_width(now_us) {
            Some(w) if w > self.settings.human_above_us => Controller::Human,
            _ => Controller::Autopilot,
        }
    }

    /// Pulses refused as implausible so far.
    pub fn glitches(&self) -> u64 {
        self.glitches
    }
}
