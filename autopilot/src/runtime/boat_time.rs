//! The boat's own clock for the link's signing: GPS time while the receiver has a fix, else the
//! system clock (see `link::signing` for what a clock that is not trusted means).
//!
//! At each control tick the backend may give the UTC time of its latest fix
//! ([`super::Backend::gps_time`]); [`GpsClockFeed`] hands it to the link's [`BoatClock`] as the
//! time reference. The date and the time of day can come from different NMEA sentences, so a
//! time within [`MIDNIGHT_SEAM_S`] of midnight is not used (the date may still be yesterday's).

use std::time::Duration;

use drivers::hw::gps::GpsReceiver;
use drivers::hw::nmea::{Date, UtcTime};
use link::signing::BoatClock;

/// Seconds either side of midnight UTC in which a GPS time is not used.
pub const MIDNIGHT_SEAM_S: f64 = 2.0;
/// A fix older than this, s, no longer dates the clock.
pub const GPS_TIME_MAX_AGE_S: f64 = 2.0;

/// The UTC time of `receiver`'s latest solution, as the time since the Unix epoch, when it is
/// fresh (at most [`GPS_TIME_MAX_AGE_S`] old at `now`, the backend's clock in s) and has a
/// position: a receiver without a fix may send the time of its own, unset, real-time clock.
/// The date and the time of day are the same epoch's.
pub fn gps_time(receiver: &GpsReceiver, now: f64) -> Option<Duration> {
    let s = receiver.latest_solution()?;
    if !s.fix.quality.has_position() || now - s.fix.time > GPS_TIME_MAX_AGE_S {
        return None;
    }
    unix_from_utc(s.date?, s.utc?)
}

/// The time since the Unix epoch of a UTC date and time of day; None when either is not a real
/// date or time, before 1970, or within [`MIDNIGHT_SEAM_S`] of midnight.
pub fn unix_from_utc(date: Date, time: UtcTime) -> Option<Duration> {
    let valid_date = (1..=12).contains(&date.month)
        && date.day >= 1
        && date.day <= sailing::calendar::days_in_month(i64::from(date.year), date.month)
        && date.year >= 1970;
    let valid_time = time.hour < 24 && time.minute < 60 && (0.0..61.0).contains(&time.second);
    if !valid_date || !valid_time {
        return None;
    }
    let of_day = time.seconds_of_day();
    if !(MIDNIGHT_SEAM_S..=86_400.0 - MIDNIGHT_SEAM_S).contains(&of_day) {
        return None;
    }
    let days = sailing::calendar::days_from_civil(
        i64::from(date.year),
        i64::from(date.month),
        i64::from(date.day),
    );
    let secs = days as f64 * 86_400.0 + of_day;
    Duration::try_from_secs_f64(secs).ok()
}

/// Hands GPS time to the link's boat clock, and says once when the clock first follows GPS.
#[derive(Debug, Clone)]
pub struct GpsClockFeed {
    clock: BoatClock,
    announced: bool,
}

impl GpsClockFeed {
    /// A feed into `clock`.
    pub fn new(clock: BoatClock) -> Self {
        Self {
            clock,
            announced: false,
        }
    }

    /// GPS said `gps_unix` when the system clock said `system_unix`. Returns a line to log and
    /// tell the ground the first time.
    pub fn feed(&mut self, gps_unix: Duration, system_unix: Duration) -> Option<String> {
        self.clock.set_reference(gps_unix, system_unix);
        if self.announced {
            return None;
        }
        self.announced = true;
        let offset = gps_unix.as_secs_f64() - system_unix.as_secs_f64();
        Some(format!(
            "signing clock follows GPS time (system clock {offset:+.1} s off)"
        ))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn date(year: u16, month: u8, day: u8) -> Date {
        Date { year, month, day }
    }

    fn time(hour: u8, minute: u8, second: f64) -> UtcTime {
        UtcTime {
            hour,
            minute,
            second,
        }
    }

    #[test]
    fn known_dates() {
        let cases = [
            (date(1970, 1, 1), time(0, 0, 10.0), 10.0),
            (
                date(2015, 1, 1),
                time(12, 0, 0.0),
                1_420_070_400.0 + 43_200.0,
            ),
            (date(2000, 2, 29), time(1, 2, 3.5), 951_786_123.5),
            (date(2026, 5, 1), time(10, 0, 0.0), 1_777_629_600.0),
            (date(2100, 3, 1), time(6, 0, 0.0), 4_107_564_000.0),
        ];
        for (d, t, want) in cases {
            let got = unix_from_utc(d, t).map(|u| u.as_secs_f64());
            assert_eq!(got, Some(want), "{d:?} {t:?}");
        }
    }

    #[test]
    fn impossible_dates_and_the_midnight_seam_give_nothing() {
        let noon = time(12, 0, 0.0);
        for d in [
            date(2026, 0, 1),
            date(2026, 13, 1),
            date(2026, 2, 29),
            date(2100, 2, 29),
            date(2026, 4, 31),
            date(2026, 1, 0),
            date(1969, 12, 31),
        ] {
            assert_eq!(unix_from_utc(d, noon), None, "{d:?}");
        }
        assert!(unix_from_utc(date(2024, 2, 29), noon).is_some());
        let d = date(2026, 5, 1);
        for t in [
            time(24, 0, 0.0),
            time(12, 60, 0.0),
            time(12, 0, 61.0),
            time(12, 0, -1.0),
            time(12, 0, f64::NAN),
            time(0, 0, 1.0),
            time(23, 59, 59.0),
        ] {
            assert_eq!(unix_from_utc(d, t), None, "{t:?}");
        }
    }

    #[test]
    fn the_feed_sets_the_reference_and_says_so_once() {
        let clock = BoatClock::new();
        let mut feed = GpsClockFeed::new(clock.clone());
        let gps = Duration::from_secs(1_777_629_600);
        let line = feed.feed(gps, Duration::from_secs(30)).expect("first");
        assert!(line.contains("GPS"), "{line}");
        assert!(clock.has_reference());
        let r = clock.read(Duration::from_secs(31));
        assert!(r.trusted);
        assert_eq!(r.unix, gps + Duration::from_secs(1));
        assert_eq!(feed.feed(gps, Duration::from_secs(30)), None);
    }

    /// A receiver fed NMEA epochs at `times` (host s), each at 10:00:0N UTC on 2026-05-01,
    /// with a fix or without.
    fn receiver_with(epochs: &[(f64, bool)]) -> GpsReceiver {
        use drivers::hw::nmea::with_checksum;
        let mut rx = GpsReceiver::new(Default::default());
        for (i, &(t, fix)) in epochs.iter().enumerate() {
            let utc = format!("1000{:02}.00", i);
            let (status, quality) = if fix { ("A", "1") } else { ("V", "0") };
            let rmc = with_checksum(&format!(
                "$GPRMC,{utc},{status},5057.45000,N,00121.88200,W,0.5,45.0,010526,,,A"
            ));
            let gga = with_checksum(&format!(
                "$GPGGA,{utc},5057.45000,N,00121.88200,W,{quality},08,1.0,10.0,M,47.0,M,,"
            ));
            rx.push_bytes(format!("{rmc}\r\n{gga}\r\n").as_bytes(), t);
        }
        rx
    }

    #[test]
    fn a_fresh_fix_dates_the_clock_with_its_own_epochs_date_and_time() {
        // The second epoch completes the first: 10:00:00 on 2026-05-01.
        let rx = receiver_with(&[(100.0, true), (101.0, true)]);
        let got = gps_time(&rx, 101.5).expect("a fresh fix");
        let epoch = rx.latest_solution().expect("solution");
        let want = unix_from_utc(epoch.date.expect("date"), epoch.utc.expect("time"));
        assert_eq!(Some(got), want);
        assert!(got.as_secs() >= 1_777_629_600 && got.as_secs() < 1_777_629_600 + 3);
    }

    #[test]
    fn a_stale_fix_or_no_fix_dates_nothing() {
        let rx = receiver_with(&[(100.0, true), (101.0, true)]);
        let at = rx.latest_solution().expect("solution").fix.time;
        assert!(gps_time(&rx, at + GPS_TIME_MAX_AGE_S).is_some());
        assert_eq!(gps_time(&rx, at + GPS_TIME_MAX_AGE_S + 0.1), None);
        let none = receiver_with(&[(100.0, false), (101.0, false)]);
        assert_eq!(gps_time(&none, 101.5), None);
        assert_eq!(gps_time(&GpsReceiver::new(Default::default()), 0.0), None);
    }
}
