//! RC_CHANNELS_OVERRIDE semantics and expiry (sans-IO: the caller passes `now`).
//!
//! Per MAVLink: on channels 1-8, 65535 means "ignore this field" and 0 "release the channel to
//! the radio"; on channels 9-18, 0 and 65535 mean "ignore" and 65534 "release". Any other value is
//! a pulse width in microseconds. An overridden channel expires `timeout` after the last message
//! that set it (MAVProxy resends overrides at 5 Hz).
//!
//! A pulse outside [`PULSE_MIN_US`]..=[`PULSE_MAX_US`] (800..=2200 us, what any RC servo or
//! receiver produces) is a glitch or a bug, never a command: it is refused, counted
//! ([`RcOverrideState::refused_pulses`]) and changes nothing on its channel (the last good pulse
//! stays in force until it expires), so it can never become full deflection by clamping.

use std::time::Duration;

pub mod mapping;

/// Which RC channels (1-based, 1..=18) carry the rudder and the sheet.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct RcChannels {
    /// Rudder channel (default 1, ArduPilot Rover's steering).
    pub rudder: u8,
    /// Sheet channel (default 3, ArduPilot Rover's throttle / sailboat mainsail input).
    pub sheet: u8,
}

impl Default for RcChannels {
    fn default() -> Self {
        Self {
            rudder: 1,
            sheet: 3,
        }
    }
}

/// The override in force: a pulse width per actuator, None when not overridden.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct RcOverride {
    /// Rudder pulse, us.
    pub rudder_us: Option<u16>,
    /// Sheet pulse, us.
    pub sheet_us: Option<u16>,
}

impl RcOverride {
    /// Whether any actuator is overridden.
    pub fn is_active(&self) -> bool {
        self.rudder_us.is_some() || self.sheet_us.is_some()
    }
}

/// The narrowest plausible override pulse, us.
pub const PULSE_MIN_US: u16 = 800;
/// The widest plausible override pulse, us.
pub const PULSE_MAX_US: u16 = 2200;

/// What one field of an RC_CHANNELS_OVERRIDE asks for.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ChannelField {
    /// Leave the channel as it is.
    Ignore,
    /// Give the channel back to the radio.
    Release,
    /// Override with this pulse, us (within [`PULSE_MIN_US`]..=[`PULSE_MAX_US`]).
    Pulse(u16),
    /// A value that is neither a marker nor a plausible pulse: refused.
    Implausible(u16),
}

fn pulse(us: u16) -> ChannelField {
    if (PULSE_MIN_US..=PULSE_MAX_US).contains(&us) {
        ChannelField::Pulse(us)
    } else {
        ChannelField::Implausible(us)
    }
}

/// Interprets the raw value of channel `channel` (1-based).
pub fn channel_field(channel: u8, raw: u16) -> ChannelField {
    if channel <= 8 {
        match raw {
            u16::MAX => ChannelField::Ignore,
            0 => ChannelField::Release,
            us => pulse(us),
        }
    } else {
        match raw {
            0 | u16::MAX => ChannelField::Ignore,
            65534 => ChannelField::Release,
            us => pulse(us),
        }
    }
}

/// The override state: last pulse per actuator and when it was set.
#[derive(Debug, Clone)]
pub struct RcOverrideState {
    channels: RcChannels,
    timeout: Duration,
    rudder: Option<(u16, Duration)>,
    sheet: Option<(u16, Duration)>,
    refused: u64,
}

impl RcOverrideState {
    /// No override yet; overrides last `timeout` after they were set.
    pub fn new(channels: RcChannels, timeout: Duration) -> Self {
        Self {
            channels,
            timeout,
            rudder: None,
            sheet: None,
            refused: 0,
        }
    }

    /// Implausible pulses refused so far, on the rudder and sheet channels.
    pub fn refused_pulses(&self) -> u64 {
        self.refused
    }

    /// Changes how long an override lasts (the owner's parameter changed).
    pub fn set_timeout(&mut self, timeout: Duration) {
        self.timeout = timeout;
    }

    /// The channels.
    pub fn channels(&self) -> RcChannels {
        self.channels
    }

    /// Applies one RC_CHANNELS_OVERRIDE's 18 raw channel values received at `now`, and returns
    /// the override then in force.
    /// An implausible pulse leaves its channel as it was and is counted.
    pub fn apply(&mut self, raw: &[u16; 18], now: Duration) -> RcOverride {
        let mut refused = 0;
        let mut set = |slot: &mut Option<(u16, Duration)>, ch: u8| {
            let Some(&value) = raw.get(usize::from(ch).wrapping_sub(1)) else {
                return;
            };
            match channel_field(ch, value) {
                ChannelField::Ignore => {}
                ChannelField::Release => *slot = None,
                ChannelField::Pulse(us) => *slot = Some((us, now)),
                ChannelField::Implausible(_) => refused += 1,
            }
        };
        set(&mut self.rudder, self.channels.rudder);
        set(&mut self.sheet, self.channels.sheet);
        self.refused += refused;
        self.current(now)
    }

    /// The override in force at `now` (expired channels are not).
    pub fn current(&self, now: Duration) -> RcOverride {
        let live = |slot: Option<(u16, Duration)>| {
            slot.filter(|&(_, at)| now.saturating_sub(at) < self.timeout)
                .map(|(us, _)| us)
        };
        RcOverride {
            rudder_us: live(self.rudder),
            sheet_us: live(self.sheet),
        }
    }

    /// Forgets channels that expired by `now`; true when the override was active and no longer
    /// is (the moment to tell the owner).
    pub fn expire(&mut self, now: Duration) -> bool {
        let was_active = self.rudder.is_some() || self.sheet.is_some();
        let timeout = self.timeout;
        let keep = |slot: &mut Option<(u16, Duration)>| {
            if slot.is_some_and(|(_, at)| now.saturating_sub(at) >= timeout) {
                *slot = None;
            }
        };
        keep(&mut self.rudder);
        keep(&mut self.sheet);
        was_active && self.rudder.is_none() && self.sheet.is_none()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const S: Duration = Duration::from_secs(1);

    fn raw(pairs: &[(usize, u16)]) -> [u16; 18] {
        // Channels 1-8 "ignore" = 65535, 9-18 "ignore" = 0.
        let mut r = [0u16; 18];
        r[..8].fill(u16::MAX);
        for &(ch, v) in pairs {
            r[ch - 1] = v;
        }
        r
    }

    #[test]
    fn field_semantics() {
        assert_eq!(channel_field(1, 65535), ChannelField::Ignore);
        assert_eq!(channel_field(8, 0), ChannelField::Release);
        assert_eq!(channel_field(3, 1500), ChannelField::Pulse(1500));
        assert_eq!(channel_field(9, 0), ChannelField::Ignore);
        assert_eq!(channel_field(18, 65535), ChannelField::Ignore);
        assert_eq!(channel_field(10, 65534), ChannelField::Release);
        assert_eq!(channel_field(9, 1700), ChannelField::Pulse(1700));
    }

    #[test]
    fn implausible_pulses_are_refused_on_every_channel() {
        for ch in 1..=18u8 {
            for us in [1, 500, 799, 2201, 3000, 60000, 65533] {
                assert_eq!(
                    channel_field(ch, us),
                    ChannelField::Implausible(us),
                    "ch{ch} {us}"
                );
            }
            for us in [PULSE_MIN_US, 1000, 1500, 2000, PULSE_MAX_US] {
                assert_eq!(
                    channel_field(ch, us),
                    ChannelField::Pulse(us),
                    "ch{ch} {us}"
                );
            }
        }
        // 65534 releases channels 9-18 only; on 1-8 it is no pulse at all.
        assert_eq!(channel_field(1, 65534), ChannelField::Implausible(65534));
        assert_eq!(channel_field(9, 65534), ChannelField::Release);
    }

    #[test]
    fn a_glitch_is_never_full_deflection() {
        for glitch in [1u16, 500, 3000, 65534] {
            // Nothing in force: the glitch sets nothing.
            let mut s = RcOverrideState::new(RcChannels::default(), S);
            let o = s.apply(&raw(&[(1, glitch), (3, glitch)]), Duration::ZERO);
            assert_eq!(o, RcOverride::default(), "{glitch} us");
            assert_eq!(s.refused_pulses(), 2);
            // A good pulse in force: it stays, and expires on its own time.
            let o = s.apply(&raw(&[(1, 1600), (3, 1400)]), Duration::ZERO);
            assert_eq!(o.rudder_us, Some(1600));
            let o = s.apply(&raw(&[(1, glitch)]), Duration::from_millis(500));
            assert_eq!(o.rudder_us, Some(1600), "{glitch} us");
            assert_eq!(o.sheet_us, Some(1400));
            assert_eq!(s.refused_pulses(), 3);
            assert_eq!(
                s.current(S).rudder_us,
                None,
                "the glitch did not refresh it"
            );
        }
        // On high channels too.
        let ch = RcChannels {
            rudder: 9,
            sheet: 10,
        };
        let mut s = RcOverrideState::new(ch, S);
        let o = s.apply(&raw(&[(9, 3000), (10, 500)]), Duration::ZERO);
        assert!(!o.is_active());
        assert_eq!(s.refused_pulses(), 2);
    }

    #[test]
    fn set_ignore_release() {
        let mut s = RcOverrideState::new(RcChannels::default(), S);
        let o = s.apply(&raw(&[(1, 1600), (3, 1400)]), Duration::ZERO);
        assert_eq!(
            o,
            RcOverride {
                rudder_us: Some(1600),
                sheet_us: Some(1400)
            }
        );
        let o = s.apply(&raw(&[(1, 1700)]), Duration::from_millis(100));
        assert_eq!(
            o,
            RcOverride {
                rudder_us: Some(1700),
                sheet_us: Some(1400)
            }
        );
        let o = s.apply(&raw(&[(3, 0)]), Duration::from_millis(200));
        assert_eq!(
            o,
            RcOverride {
                rudder_us: Some(1700),
                sheet_us: None
            }
        );
    }

    #[test]
    fn high_channels_use_65534_to_release() {
        let ch = RcChannels {
            rudder: 9,
            sheet: 10,
        };
        let mut s = RcOverrideState::new(ch, S);
        let o = s.apply(&raw(&[(9, 1550), (10, 1450)]), Duration::ZERO);
        assert_eq!(
            o,
            RcOverride {
                rudder_us: Some(1550),
                sheet_us: Some(1450)
            }
        );
        let o = s.apply(&raw(&[(9, 0), (10, 65534)]), Duration::ZERO);
        assert_eq!(
            o,
            RcOverride {
                rudder_us: Some(1550),
                sheet_us: None
            }
        );
    }

    #[test]
    fn expires_after_the_timeout_without_refresh() {
        let mut s = RcOverrideState::new(RcChannels::default(), S);
        s.apply(&raw(&[(1, 1600), (3, 1400)]), Duration::ZERO);
        s.apply(&raw(&[(1, 1600)]), Duration::from_millis(600));
        assert!(!s.expire(Duration::from_millis(999)));
        assert_eq!(s.current(Duration::from_millis(1000)).sheet_us, None);
        assert_eq!(s.current(Duration::from_millis(1000)).rudder_us, Some(1600));
        assert!(!s.expire(Duration::from_millis(1000)), "rudder still live");
        assert!(s.expire(Duration::from_millis(1600)));
        assert!(!s.current(Duration::from_millis(1600)).is_active());
        assert!(!s.expire(Duration::from_millis(5000)), "reported once");
    }

    #[test]
    fn a_timeout_set_later_applies_to_the_override_in_force() {
        let mut s = RcOverrideState::new(RcChannels::default(), S);
        s.apply(&raw(&[(1, 1700)]), Duration::ZERO);
        s.set_timeout(3 * S);
        assert_eq!(s.current(2 * S).rudder_us, Some(1700));
        assert!(!s.expire(2 * S));
        assert!(s.expire(3 * S));
    }
}
