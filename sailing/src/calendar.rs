//! The proleptic Gregorian calendar in UTC, without a time-zone database: days since the Unix
//! epoch to a date and back (Howard Hinnant's `civil_from_days` / `days_from_civil`), and the
//! length of a month. The console's export times, the emulated GPS receiver's dates and the
//! signing clock's GPS time all count days with these.

/// A calendar date.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct CivilDate {
    /// Year (proleptic Gregorian; may be before 1970).
    pub year: i64,
    /// Month, 1..=12.
    pub month: u8,
    /// Day of the month, 1..=31.
    pub day: u8,
}

/// The date `days` days after 1970-01-01 (negative: before).
pub fn civil_from_days(days: i64) -> CivilDate {
    let z = days + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z.rem_euclid(146_097);
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let day = (doy - (153 * mp + 2) / 5 + 1) as u8;
    let month = if mp < 10 { mp + 3 } else { mp - 9 } as u8;
    CivilDate {
        year: yoe + era * 400 + i64::from(month <= 2),
        month,
        day,
    }
}

/// Days from 1970-01-01 to `year`-`month`-`day` (negative: before). The inverse of
/// [`civil_from_days`] for real dates; check them with [`days_in_month`] first.
pub fn days_from_civil(year: i64, month: i64, day: i64) -> i64 {
    let y = if month <= 2 { year - 1 } else { year };
    let era = y.div_euclid(400);
    let yoe = y - era * 400;
    let mp = (month + 9) % 12;
    let doy = (153 * mp + 2) / 5 + day - 1;
    let doe = yoe * 365 + yoe / 4 - yoe / 100 + doy;
    era * 146_097 + doe - 719_468
}

/// Days in `month` (1..=12) of `year`; 0 for a month that does not exist.
pub fn days_in_month(year: i64, month: u8) -> u8 {
    let leap = (year % 4 == 0 && year % 100 != 0) || year % 400 == 0;
    match month {
        1 | 3 | 5 | 7 | 8 | 10 | 12 => 31,
        4 | 6 | 9 | 11 => 30,
        2 if leap => 29,
        2 => 28,
        _ => 0,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn known_dates() {
        for (days, (year, month, day)) in [
            (0, (1970, 1, 1)),
            (-1, (1969, 12, 31)),
            (16_436, (2015, 1, 1)),
            (11_016, (2000, 2, 29)),
            (20_574, (2026, 5, 1)),
            (47_541, (2100, 3, 1)),
        ] {
            assert_eq!(civil_from_days(days), CivilDate { year, month, day });
            assert_eq!(
                days_from_civil(year, i64::from(month), i64::from(day)),
                days
            );
        }
    }

    #[test]
    fn every_day_of_four_centuries_round_trips_in_order() {
        let mut last: Option<CivilDate> = None;
        for days in -146_097..146_097 {
            let d = civil_from_days(days);
            assert!(
                d.day >= 1 && d.day <= days_in_month(d.year, d.month),
                "{d:?}"
            );
            assert_eq!(
                days_from_civil(d.year, i64::from(d.month), i64::from(d.day)),
                days
            );
            if let Some(l) = last {
                assert!((d.year, d.month, d.day) > (l.year, l.month, l.day));
            }
            last = Some(d);
        }
    }

    #[test]
    fn month_lengths() {
        assert_eq!(days_in_month(2024, 2), 29);
        assert_eq!(days_in_month(2100, 2), 28);
        assert_eq!(days_in_month(2000, 2), 29);
        assert_eq!(days_in_month(2026, 4), 30);
        assert_eq!(days_in_month(2026, 13), 0);
        assert_eq!(days_in_month(2026, 0), 0);
    }
}
