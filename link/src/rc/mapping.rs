//! What a pulse means, and how RC_CHANNELS_OVERRIDE's fields are written and read: the one
//! mapping of both ends. The boat reads a ground station's override pulses as rudder and sheet
//! and reports its servos in them (SERVO_OUTPUT_RAW); the console sends its rudder and sheet
//! as pulses and shows the boat's servos from them.
//!
//! Rudder: [`SERVO_MIN_US`] full to port, [`SERVO_CENTRE_US`] centred, [`SERVO_MAX_US`] full to
//! starboard (the rudder limit is full deflection). Sheet: [`SERVO_MIN_US`] fully in,
//! [`SERVO_MAX_US`] fully out. Which channels carry them is [`RcChannels`].

use crate::dialect::generated::RC_CHANNELS_OVERRIDE_DATA;

use super::{ChannelField, RcChannels};

/// Rudder full to port, sheet fully in, us.
pub const SERVO_MIN_US: u16 = 1000;
/// Rudder centred, sheet half out, us.
pub const SERVO_CENTRE_US: u16 = 1500;
/// Rudder full to starboard, sheet fully out, us.
pub const SERVO_MAX_US: u16 = 2000;

const HALF_RANGE_US: f64 = (SERVO_MAX_US - SERVO_CENTRE_US) as f64;
const RANGE_US: f64 = (SERVO_MAX_US - SERVO_MIN_US) as f64;

/// The rudder angle of a pulse, degrees within `±limit` (the rudder limit).
pub fn rudder_from_us(us: u16, limit: f64) -> f64 {
    ((f64::from(us) - f64::from(SERVO_CENTRE_US)) / HALF_RANGE_US).clamp(-1.0, 1.0) * limit
}

/// The sheet of a pulse, within [0, 1].
pub fn sheet_from_us(us: u16) -> f64 {
    ((f64::from(us) - f64::from(SERVO_MIN_US)) / RANGE_US).clamp(0.0, 1.0)
}

/// The pulse of a rudder angle (degrees, full deflection at `limit`); a value that is not a
/// number is centred.
pub fn rudder_to_us(deg: f64, limit: f64) -> u16 {
    let f = deg / limit;
    if !f.is_finite() {
        return SERVO_CENTRE_US;
    }
    (f64::from(SERVO_CENTRE_US) + HALF_RANGE_US * f.clamp(-1.0, 1.0)).round() as u16
}

/// The pulse of a sheet (0 fully in .. 1 fully out); a value that is not a number is half out.
pub fn sheet_to_us(sheet: f64) -> u16 {
    if !sheet.is_finite() {
        return SERVO_CENTRE_US;
    }
    (f64::from(SERVO_MIN_US) + RANGE_US * sheet.clamp(0.0, 1.0)).round() as u16
}

/// What a MANUAL_CONTROL's axes ask of the rudder and the sheet, as the pulses an RC override
/// would carry (ArduPilot Rover's mapping: y steers, z is the throttle channel): y from -1000
/// (full to port) to 1000 (full to starboard) onto [`SERVO_MIN_US`]..=[`SERVO_MAX_US`]; z from
/// 0 (sheet fully in) to 1000 (fully out), a negative z as 0. `i16::MAX` marks an axis
/// "invalid": its channel is left as it is. x (pitch) and r (yaw) have nothing to drive.
pub fn manual_control(y: i16, z: i16) -> super::RcOverride {
    let axis = |v: i16, lo: i32, hi: i32, to_us: &dyn Fn(i32) -> i32| {
        if v == i16::MAX {
            super::Field::Ignore
        } else {
            super::Field::Pulse(to_us(i32::from(v).clamp(lo, hi)) as u16)
        }
    };
    let centre = i32::from(SERVO_CENTRE_US);
    let min = i32::from(SERVO_MIN_US);
    super::RcOverride {
        rudder: axis(y, -1000, 1000, &|v| centre + v / 2),
        sheet: axis(z, 0, 1000, &|v| min + v),
    }
}

/// Where a pulse lies between [`SERVO_MIN_US`] (0) and [`SERVO_MAX_US`] (1), clamped.
pub fn pulse_fraction(us: u16) -> f64 {
    f64::from(us.clamp(SERVO_MIN_US, SERVO_MAX_US) - SERVO_MIN_US) / RANGE_US
}

/// A pulse moved by `steps` of `step_us`, kept within [`SERVO_MIN_US`]..=[`SERVO_MAX_US`].
pub fn step_pulse(us: u16, steps: i8, step_us: u16) -> u16 {
    let v = i32::from(us) + i32::from(steps) * i32::from(step_us);
    v.clamp(i32::from(SERVO_MIN_US), i32::from(SERVO_MAX_US)) as u16
}

impl ChannelField {
    /// The raw value of this field on `channel` (1-based), as MAVLink writes it: the inverse
    /// of [`super::channel_field`].
    pub fn raw(self, channel: u8) -> u16 {
        match self {
            Self::Ignore if channel <= 8 => u16::MAX,
            Self::Ignore => 0,
            Self::Release if channel <= 8 => 0,
            Self::Release => 65534,
            Self::Pulse(us) | Self::Implausible(us) => us,
        }
    }
}

/// The 18 raw fields of an override of the rudder and the sheet on `channels`; every other
/// channel is left alone.
pub fn override_fields(
    channels: RcChannels,
    rudder: ChannelField,
    sheet: ChannelField,
) -> [u16; 18] {
    let mut raw = [0u16; 18];
    for (i, r) in raw.iter_mut().enumerate() {
        *r = ChannelField::Ignore.raw(i as u8 + 1);
    }
    for (channel, field) in [(channels.rudder, rudder), (channels.sheet, sheet)] {
        if let Some(slot) = raw.get_mut(usize::from(channel).wrapping_sub(1)) {
            *slot = field.raw(channel);
        }
    }
    raw
}

/// RC_CHANNELS_OVERRIDE to `target` (system, component) with these 18 raw fields.
pub fn override_message(target: (u8, u8), raw: [u16; 18]) -> RC_CHANNELS_OVERRIDE_DATA {
    let [
        c1,
        c2,
        c3,
        c4,
        c5,
        c6,
        c7,
        c8,
        c9,
        c10,
        c11,
        c12,
        c13,
        c14,
        c15,
        c16,
        c17,
        c18,
    ] = raw;
    RC_CHANNELS_OVERRIDE_DATA {
        target_system: target.0,
        target_component: target.1,
        chan1_raw: c1,
        chan2_raw: c2,
        chan3_raw: c3,
        chan4_raw: c4,
        chan5_raw: c5,
        chan6_raw: c6,
        chan7_raw: c7,
        chan8_raw: c8,
        chan9_raw: c9,
        chan10_raw: c10,
        chan11_raw: c11,
        chan12_raw: c12,
        chan13_raw: c13,
        chan14_raw: c14,
        chan15_raw: c15,
        chan16_raw: c16,
        chan17_raw: c17,
        chan18_raw: c18,
    }
}

/// The 18 raw fields of an RC_CHANNELS_OVERRIDE, channel 1 first.
pub fn fields_of(m: &RC_CHANNELS_OVERRIDE_DATA) -> [u16; 18] {
    [
        m.chan1_raw,
        m.chan2_raw,
        m.chan3_raw,
        m.chan4_raw,
        m.chan5_raw,
        m.chan6_raw,
        m.chan7_raw,
        m.chan8_raw,
        m.chan9_raw,
        m.chan10_raw,
        m.chan11_raw,
        m.chan12_raw,
        m.chan13_raw,
        m.chan14_raw,
        m.chan15_raw,
        m.chan16_raw,
        m.chan17_raw,
        m.chan18_raw,
    ]
}

#[cfg(test)]
mod tests {
    use super::super::channel_field;
    use super::*;

    #[test]
    fn pulses_and_angles() {
        assert_eq!(rudder_from_us(1500, 40.0), 0.0);
        assert_eq!(rudder_from_us(2000, 40.0), 40.0);
        assert_eq!(rudder_from_us(900, 40.0), -40.0);
        assert_eq!(sheet_from_us(1500), 0.5);
        assert_eq!(rudder_to_us(-20.0, 40.0), 1250);
        assert_eq!(rudder_to_us(f64::NAN, 40.0), SERVO_CENTRE_US);
        assert_eq!(sheet_to_us(1.0), 2000);
        assert_eq!(sheet_to_us(0.25), 1250);
        assert_eq!(sheet_to_us(f64::NAN), SERVO_CENTRE_US);
        assert_eq!(pulse_fraction(900), 0.0);
        assert_eq!(pulse_fraction(1750), 0.75);
        assert_eq!(step_pulse(1950, 2, 50), SERVO_MAX_US);
        assert_eq!(step_pulse(1500, -1, 50), 1450);
        for us in [1000u16, 1250, 1500, 1999, 2000] {
            assert_eq!(sheet_to_us(sheet_from_us(us)), us);
            assert_eq!(rudder_to_us(rudder_from_us(us, 35.0), 35.0), us);
        }
    }

    #[test]
    fn fields_read_back_as_written_on_every_channel() {
        for ch in 1..=18u8 {
            for f in [
                ChannelField::Ignore,
                ChannelField::Release,
                ChannelField::Pulse(1234),
            ] {
                assert_eq!(channel_field(ch, f.raw(ch)), f, "channel {ch}");
            }
        }
        let ch = RcChannels {
            rudder: 9,
            sheet: 2,
        };
        let raw = override_fields(ch, ChannelField::Pulse(1700), ChannelField::Release);
        let m = override_message((1, 1), raw);
        assert_eq!(fields_of(&m), raw);
        assert_eq!(
            (m.chan9_raw, m.chan2_raw, m.chan1_raw, m.chan10_raw),
            (1700, 0, u16::MAX, 0)
        );
    }
}

#[cfg(test)]
mod manual_control_tests {
    use super::*;
    use crate::rc::Field;

    #[test]
    fn manual_control_axes_are_pulses() {
        let o = manual_control(0, 0);
        assert_eq!(
            (o.rudder, o.sheet),
            (Field::Pulse(1500), Field::Pulse(1000))
        );
        let o = manual_control(-1000, 1000);
        assert_eq!(
            (o.rudder, o.sheet),
            (Field::Pulse(1000), Field::Pulse(2000))
        );
        let o = manual_control(i16::MIN, -500);
        assert_eq!(
            (o.rudder, o.sheet),
            (Field::Pulse(1000), Field::Pulse(1000))
        );
        let o = manual_control(i16::MAX, i16::MAX);
        assert_eq!((o.rudder, o.sheet), (Field::Ignore, Field::Ignore));
    }
}
