//! UBX NAV-PVT (class 0x01, id 0x07): the u-blox receiver's navigation solution, time,
//! position, velocity, course and their accuracies in one message of one epoch.
//!
//! [`NavPvt::decode`] reads the payload (92 bytes from protocol 15, 84 before; the fields
//! Windward uses are in the first 84) and refuses values no receiver can produce.
//! [`NavPvt::solution`] turns it into a [`Solution`].

use thiserror::Error;

use super::nmea::{Date, UtcTime};
use super::solution::{Solution, SolutionSource};
use crate::boat::{FixQuality, GpsFix};

/// The shortest NAV-PVT payload (protocol 14), bytes.
pub const MIN_LEN: usize = 84;
/// The fastest ground speed believed, mm/s (the receivers' export limit, 500 m/s, with slack).
pub const MAX_SPEED_MM_S: i32 = 514_000;
/// A course whose accuracy is worse than this, degrees, is unknown: the receiver keeps the
/// last heading of motion when it stops, and says so through headAcc (180 deg when it knows
/// nothing). A poor course at walking speed stays a course: the sensor health steers by it
/// only above its own speed limit.
pub const MAX_HEAD_ACC_DEG: f64 = 90.0;

/// Why a NAV-PVT payload was refused.
#[derive(Debug, Clone, PartialEq, Eq, Error)]
pub enum NavPvtError {
    /// Shorter than [`MIN_LEN`].
    #[error("NAV-PVT payload of {0} bytes, expected at least 84")]
    TooShort(usize),
    /// A field holds a value no receiver produces.
    #[error("NAV-PVT field {0} out of range")]
    OutOfRange(&'static str),
}

/// The fields of NAV-PVT Windward reads.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NavPvt {
    /// GPS time of week of the epoch, ms.
    pub itow_ms: u32,
    /// UTC date, when the receiver marks it valid.
    pub date: Option<Date>,
    /// UTC time of day, when the receiver marks it valid.
    pub time: Option<UtcTime>,
    /// Fix type: 0 none, 1 dead reckoning, 2 2D, 3 3D, 4 GNSS and dead reckoning, 5 time.
    pub fix_type: u8,
    /// The receiver's own verdict that the fix is within its limits (flags bit 0).
    pub gnss_fix_ok: bool,
    /// Differential corrections applied (flags bit 1).
    pub differential: bool,
    /// Satellites used.
    pub satellites: u8,
    /// Latitude and longitude, degrees.
    pub lat: f64,
    /// Longitude, degrees.
    pub lon: f64,
    /// Horizontal accuracy estimate, m.
    pub h_acc_m: f64,
    /// Ground speed, m/s.
    pub ground_speed: f64,
    /// Heading of motion, degrees `[0, 360)`.
    pub heading_of_motion: f64,
    /// Accuracy of the heading of motion, degrees.
    pub head_acc_deg: f64,
}

fn u16_at(p: &[u8], i: usize) -> u16 {
    u16::from_le_bytes([p[i], p[i + 1]])
}
fn u32_at(p: &[u8], i: usize) -> u32 {
    u32::from_le_bytes([p[i], p[i + 1], p[i + 2], p[i + 3]])
}
fn i32_at(p: &[u8], i: usize) -> i32 {
    i32::from_le_bytes([p[i], p[i + 1], p[i + 2], p[i + 3]])
}

impl NavPvt {
    /// Decodes a NAV-PVT payload.
    pub fn decode(p: &[u8]) -> Result<Self, NavPvtError> {
        if p.len() < MIN_LEN {
            return Err(NavPvtError::TooShort(p.len()));
        }
        let valid = p[11];
        let year = u16_at(p, 4);
        let (month, day, hour, minute, sec) = (p[6], p[7], p[8], p[9], p[10]);
        let nano = i32_at(p, 16);
        let date = (valid & 0x01 != 0)
            .then_some(Date { year, month, day })
            .filter(|d| (1..=12).contains(&d.month) && (1..=31).contains(&d.day));
        let time = if valid & 0x02 != 0 {
            let second = f64::from(sec) + f64::from(nano) * 1e-9;
            if hour > 23 || minute > 59 || !(-1.0..61.0).contains(&second) {
                return Err(NavPvtError::OutOfRange("time"));
            }
            Some(UtcTime {
                hour,
                minute,
                second: second.max(0.0),
            })
        } else {
            None
        };
        let fix_type = p[20];
        if fix_type > 5 {
            return Err(NavPvtError::OutOfRange("fixType"));
        }
        let lon = f64::from(i32_at(p, 24)) * 1e-7;
        let lat = f64::from(i32_at(p, 28)) * 1e-7;
        if !(-90.0..=90.0).contains(&lat) {
            return Err(NavPvtError::OutOfRange("lat"));
        }
        if !(-180.0..=180.0).contains(&lon) {
            return Err(NavPvtError::OutOfRange("lon"));
        }
        let g_speed = i32_at(p, 60);
        if !(0..=MAX_SPEED_MM_S).contains(&g_speed) {
            return Err(NavPvtError::OutOfRange("gSpeed"));
        }
        let head_mot = i32_at(p, 64);
        if !(-36_000_000..=36_000_000).contains(&head_mot) {
            return Err(NavPvtError::OutOfRange("headMot"));
        }
        Ok(Self {
            itow_ms: u32_at(p, 0),
            date,
            time,
            fix_type,
            gnss_fix_ok: p[21] & 0x01 != 0,
            differential: p[21] & 0x02 != 0,
            satellites: p[23],
            lat,
            lon,
            h_acc_m: f64::from(u32_at(p, 40)) * 1e-3,
            ground_speed: f64::from(g_speed) * 1e-3,
            heading_of_motion: sailing::wrap_360(f64::from(head_mot) * 1e-5),
            head_acc_deg: f64::from(u32_at(p, 72)) * 1e-5,
        })
    }

    /// The fix quality, from the fix type: a position for 2D, 3D and GNSS with dead reckoning
    /// (dead reckoning alone and time-only fixes have none). gnssFixOK is not required: a
    /// receiver with strict masks clears it on fixes it still reports, and their accuracy
    /// (hAcc, poor when large) is what the jump filter weighs.
    pub fn quality(&self) -> FixQuality {
        match (self.fix_type, self.differential) {
            (2..=4, true) => FixQuality::Differential,
            (3 | 4, false) => FixQuality::Fix3d,
            (2, false) => FixQuality::Fix2d,
            _ => FixQuality::NoFix,
        }
    }

    /// The solution, received at host time `now`; `last_position` is kept by a fix without one.
    pub fn solution(&self, now: f64, last_position: Option<(f64, f64)>) -> Solution {
        let quality = self.quality();
        let has = quality.has_position();
        let (lat, lon) = if has {
            (self.lat, self.lon)
        } else {
            last_position.unwrap_or((0.0, 0.0))
        };
        let course =
            (has && self.head_acc_deg <= MAX_HEAD_ACC_DEG).then_some(self.heading_of_motion);
        Solution {
            fix: GpsFix {
                time: now,
                lat,
                lon,
                speed_over_ground: if has { self.ground_speed } else { 0.0 },
                course_over_ground: course,
                quality,
                satellites: self.satellites,
            },
            utc: self.time,
            date: self.date,
            accuracy_m: has.then_some(self.h_acc_m),
            source: SolutionSource::NavPvt,
        }
    }
}
