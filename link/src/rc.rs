//! RC_CHANNELS_OVERRIDE semantics: what each message asks of the rudder's and the sheet's
//! channels.
//!
//! Per MAVLink: on channels 1-8, 65535 means "ignore this field" and 0 "release the channel to
//! the radio"; on channels 9-18, 0 and 65535 mean "ignore" and 65534 "release". Any other value is
//! a pulse width in microseconds. The link reports what arrived ([`RcOverride`], one field per
//! channel) and nothing more: when an override expires (RC_TIMEOUT after the last message
//! that set its channel; MAVProxy resends at 5 Hz) is decided by the link's owner, on its own
//! clock (the autopilot's mode logic).
//!
//! A pulse outside [`PULSE_MIN_US`]..=[`PULSE_MAX_US`] (800..=2200 us, what any RC servo or
//! receiver produces) is a glitch or a bug, never a command: it is refused, counted
//! ([`RcOverrideState::refused_pulses`]) and reported as [`Field::Ignore`], so it changes nothing
//! on its channel (neither renews nor ends it) and can never become full deflection by clamping.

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

/// What one RC_CHANNELS_OVERRIDE asks of one channel, once its markers are read.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Field {
    /// Leave the channel as it is ("ignore", or an implausible pulse refused).
    #[default]
    Ignore,
    /// Give the channel back to the radio.
    Release,
    /// Override with this pulse, us (within [`PULSE_MIN_US`]..=[`PULSE_MAX_US`]).
    Pulse(u16),
}

/// What one RC_CHANNELS_OVERRIDE asks of the rudder's and the sheet's channels.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct RcOverride {
    /// The rudder's channel.
    pub rudder: Field,
    /// The sheet's channel.
    pub sheet: Field,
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

/// Reads RC_CHANNELS_OVERRIDE for the rudder's and the sheet's channels, counting refused
/// pulses. It keeps no override and no time: the owner decides what is in force.
#[derive(Debug, Clone)]
pub struct RcOverrideState {
    channels: RcChannels,
    refused: u64,
}

impl RcOverrideState {
    /// A reader of the rudder's and the sheet's `channels`.
    pub fn new(channels: RcChannels) -> Self {
        Self {
            channels,
            refused: 0,
        }
    }

    /// Implausible pulses refused so far, on the rudder and sheet channels.
    pub fn refused_pulses(&self) -> u64 {
        self.refused
    }

    /// The channels.
    pub fn channels(&self) -> RcChannels {
        self.channels
    }

    /// What one RC_CHANNELS_OVERRIDE's 18 raw channel values ask of the rudder and the sheet.
    /// An implausible pulse is counted and becomes [`Field::Ignore`].
    pub fn apply(&mut self, raw: &[u16; 18]) -> RcOverride {
        let mut field = |ch: u8| {
            let Some(&value) = raw.get(usize::from(ch).wrapping_sub(1)) else {
                return Field::Ignore;
            };
            match channel_field(ch, value) {
                ChannelField::Ignore => Field::Ignore,
                ChannelField::Release => Field::Release,
                ChannelField::Pulse(us) => Field::Pulse(us),
                ChannelField::Implausible(_) => {
                    self.refused += 1;
                    Field::Ignore
                }
            }
        };
        RcOverride {
            rudder: field(self.channels.rudder),
            sheet: field(self.channels.sheet),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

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

    fn over(rudder: Field, sheet: Field) -> RcOverride {
        RcOverride { rudder, sheet }
    }

    #[test]
    fn a_glitch_is_never_a_command() {
        for glitch in [1u16, 500, 3000, 65534] {
            let mut s = RcOverrideState::new(RcChannels::default());
            let o = s.apply(&raw(&[(1, glitch), (3, glitch)]));
            assert_eq!(o, RcOverride::default(), "{glitch} us");
            assert_eq!(s.refused_pulses(), 2);
            let o = s.apply(&raw(&[(1, glitch), (3, 1400)]));
            assert_eq!(o, over(Field::Ignore, Field::Pulse(1400)), "{glitch} us");
            assert_eq!(s.refused_pulses(), 3);
        }
        // On high channels too.
        let ch = RcChannels {
            rudder: 9,
            sheet: 10,
        };
        let mut s = RcOverrideState::new(ch);
        assert_eq!(
            s.apply(&raw(&[(9, 3000), (10, 500)])),
            RcOverride::default()
        );
        assert_eq!(s.refused_pulses(), 2);
    }

    /// Applies each override of `steps` in turn to one state on `channels`: what each asks.
    fn check_steps(channels: RcChannels, steps: &[(&[(usize, u16)], RcOverride)]) {
        let mut s = RcOverrideState::new(channels);
        for (fields, asked) in steps {
            assert_eq!(s.apply(&raw(fields)), *asked, "{fields:?}");
        }
    }

    #[test]
    fn set_ignore_release() {
        check_steps(
            RcChannels::default(),
            &[
                (
                    &[(1, 1600), (3, 1400)],
                    over(Field::Pulse(1600), Field::Pulse(1400)),
                ),
                (&[(1, 1700)], over(Field::Pulse(1700), Field::Ignore)),
                (
                    &[(1, 0), (3, 1400)],
                    over(Field::Release, Field::Pulse(1400)),
                ),
            ],
        );
    }

    #[test]
    fn high_channels_use_65534_to_release() {
        let ch = RcChannels {
            rudder: 9,
            sheet: 10,
        };
        check_steps(
            ch,
            &[
                (
                    &[(9, 1550), (10, 1450)],
                    over(Field::Pulse(1550), Field::Pulse(1450)),
                ),
                (&[(9, 0), (10, 65534)], over(Field::Ignore, Field::Release)),
            ],
        );
    }
}
