//! UTC calendar times from Unix timestamps, without a time-zone database: ISO-8601 for the
//! exports and `YYYYMMDD-HHMMSS` for log file names.

/// A UTC civil time.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Utc {
    /// Year.
    pub year: i64,
    /// Month, 1..=12.
    pub month: u32,
    /// Day of the month, 1..=31.
    pub day: u32,
    /// Hour, 0..=23.
    pub hour: u32,
    /// Minute, 0..=59.
    pub minute: u32,
    /// Second, 0..=59.
    pub second: u32,
    /// Microseconds within the second.
    pub micros: u32,
}

impl Utc {
    /// The UTC time `unix_us` microseconds after the Unix epoch.
    pub fn from_unix_us(unix_us: u64) -> Self {
        let secs = unix_us / 1_000_000;
        let micros = (unix_us % 1_000_000) as u32;
        let days = (secs / 86_400) as i64;
        let sod = (secs % 86_400) as u32;
        let date = sailing::calendar::civil_from_days(days);
        Self {
            year: date.year,
            month: u32::from(date.month),
            day: u32::from(date.day),
            hour: sod / 3600,
            minute: sod / 60 % 60,
            second: sod % 60,
            micros,
        }
    }

    /// ISO-8601 with milliseconds and a `Z`: `2025-12-06T05:46:40.123Z`.
    pub fn iso8601(&self) -> String {
        format!(
            "{:04}-{:02}-{:02}T{:02}:{:02}:{:02}.{:03}Z",
            self.year,
            self.month,
            self.day,
            self.hour,
            self.minute,
            self.second,
            self.micros / 1000
        )
    }

    /// `YYYYMMDD-HHMMSS`, for file names.
    pub fn file_stamp(&self) -> String {
        format!(
            "{:04}{:02}{:02}-{:02}{:02}{:02}",
            self.year, self.month, self.day, self.hour, self.minute, self.second
        )
    }

    /// `YYYY-MM-DD HH:MM:SS`, for the status bar.
    pub fn short(&self) -> String {
        format!(
            "{:04}-{:02}-{:02} {:02}:{:02}:{:02}",
            self.year, self.month, self.day, self.hour, self.minute, self.second
        )
    }
}

/// ISO-8601 UTC with milliseconds of a Unix time in microseconds.
pub fn iso8601_us(unix_us: u64) -> String {
    Utc::from_unix_us(unix_us).iso8601()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn known_dates() {
        assert_eq!(iso8601_us(0), "1970-01-01T00:00:00.000Z");
        assert_eq!(
            iso8601_us(1_765_000_000_123_456),
            "2025-12-06T05:46:40.123Z"
        );
        // A leap day and the turn of a century.
        assert_eq!(iso8601_us(951_782_400_000_000), "2000-02-29T00:00:00.000Z");
        assert_eq!(
            iso8601_us(4_107_542_399_999_999),
            "2100-02-28T23:59:59.999Z"
        );
        let u = Utc::from_unix_us(1_765_000_000_000_000);
        assert_eq!(u.file_stamp(), "20251206-054640");
        assert_eq!(u.short(), "2025-12-06 05:46:40");
    }
}
