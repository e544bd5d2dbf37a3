//! NMEA 0183 sentences of the u-blox M8: GGA, VTG, RMC and ZDA, checksums verified.
//!
//! [`parse_sentence`] takes one complete sentence (`$...*hh`, with or without the trailing
//! CR LF) and returns a [`Sentence`] or an [`NmeaError`]. Sentences of other kinds that pass
//! their checksum come back as [`Sentence::Other`], proprietary and non-standard ones as
//! [`Sentence::Unsupported`]. Values that pass the checksum but cannot be (a negative or
//! absurd speed, a course outside 0..360, a latitude beyond 90) are refused as
//! [`NmeaError::BadField`]. Splitting a byte stream into sentences is
//! the job of [`super::gps::GpsStream`].

use thiserror::Error;

/// The longest sentence accepted, bytes from `$` to the checksum (NMEA says 82 with CR LF;
/// u-blox stays within it, some talkers exceed it slightly).
pub const MAX_SENTENCE_LEN: usize = 120;

/// Why a sentence was refused.
#[derive(Debug, Clone, PartialEq, Eq, Error)]
pub enum NmeaError {
    /// The sentence does not start with `$`.
    #[error("sentence does not start with '$'")]
    NoStart,
    /// No `*hh` checksum at the end.
    #[error("sentence has no checksum")]
    NoChecksum,
    /// The checksum does not match the bytes.
    #[error("checksum mismatch: sentence says {stated:02X}, bytes give {computed:02X}")]
    BadChecksum {
        /// The checksum written in the sentence.
        stated: u8,
        /// The XOR of the bytes between `$` and `*`.
        computed: u8,
    },
    /// A byte that is not printable ASCII.
    #[error("non-ASCII byte in sentence")]
    NotAscii,
    /// Longer than [`MAX_SENTENCE_LEN`].
    #[error("sentence too long")]
    TooLong,
    /// The address field is not a two-letter talker and a three-letter kind.
    #[error("malformed address field")]
    BadAddress,
    /// A field of a known sentence could not be parsed.
    #[error("{sentence}: field {field} is malformed")]
    BadField {
        /// The sentence kind, e.g. `"GGA"`.
        sentence: &'static str,
        /// Index of the field, 1 = the first after the address.
        field: usize,
    },
}

/// A time of day, UTC.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct UtcTime {
    /// Hour, 0..=23.
    pub hour: u8,
    /// Minute, 0..=59.
    pub minute: u8,
    /// Second with its fraction, `[0, 61)`.
    pub second: f64,
}

impl UtcTime {
    /// Seconds since midnight.
    pub fn seconds_of_day(&self) -> f64 {
        f64::from(self.hour) * 3600.0 + f64::from(self.minute) * 60.0 + self.second
    }
}

/// A calendar date, UTC.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Date {
    /// Full year, e.g. 2024.
    pub year: u16,
    /// Month, 1..=12.
    pub month: u8,
    /// Day of month, 1..=31.
    pub day: u8,
}

/// GGA: time, position and fix data.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Gga {
    /// Time of the fix.
    pub time: Option<UtcTime>,
    /// Latitude and longitude, degrees (north and east positive), when present.
    pub position: Option<(f64, f64)>,
    /// Fix quality indicator: 0 invalid, 1 GPS, 2 DGPS, 4 RTK fixed, 5 RTK float, 6 dead reckoning.
    pub quality: u8,
    /// Satellites used.
    pub satellites: Option<u8>,
    /// Horizontal dilution of precision.
    pub hdop: Option<f64>,
    /// Altitude above mean sea level, m.
    pub altitude: Option<f64>,
}

/// VTG: course and speed over ground.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Vtg {
    /// Course over ground, degrees true.
    pub course_true: Option<f64>,
    /// Speed over ground, knots.
    pub speed_knots: Option<f64>,
    /// Speed over ground, km/h.
    pub speed_kmh: Option<f64>,
    /// Mode indicator (`A` autonomous, `D` differential, `E` estimated, `N` not valid).
    pub mode: Option<char>,
}

/// RMC: recommended minimum data.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Rmc {
    /// Time of the fix.
    pub time: Option<UtcTime>,
    /// Status `A` (valid); `V` is a warning.
    pub valid: bool,
    /// Latitude and longitude, degrees, when present.
    pub position: Option<(f64, f64)>,
    /// Speed over ground, knots.
    pub speed_knots: Option<f64>,
    /// Course over ground, degrees true.
    pub course_true: Option<f64>,
    /// Date of the fix.
    pub date: Option<Date>,
    /// Mode indicator (NMEA 2.3 and later).
    pub mode: Option<char>,
}

/// ZDA: time and date.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Zda {
    /// Time of day.
    pub time: Option<UtcTime>,
    /// Date.
    pub date: Option<Date>,
}

/// One checked NMEA sentence.
#[derive(Debug, Clone, PartialEq)]
pub enum Sentence {
    /// Fix data.
    Gga(Gga),
    /// Course and speed.
    Vtg(Vtg),
    /// Recommended minimum.
    Rmc(Rmc),
    /// Time and date.
    Zda(Zda),
    /// Any other standard sentence with a correct checksum (e.g. GSV, TXT).
    Other {
        /// The sentence kind, e.g. `"GSV"`.
        kind: String,
    },
    /// A sentence with a correct checksum whose address is not a standard talker and kind:
    /// proprietary sentences (`$P` and a maker, e.g. `PUBX`, `PMTK001`, `PUNI`) and the
    /// non-standard addresses some receivers use (e.g. Unicore's `SNRSTAT`). Well formed, but
    /// nothing Windward reads: counted apart from malformed ones.
    Unsupported {
        /// The address field, e.g. `"PUBX"`.
        address: String,
    },
}

/// The fastest speed over ground believed, knots (about 514 m/s, above the receivers' own
/// export limit of 500 m/s): a faster or negative speed is a corrupt sentence.
pub const MAX_SPEED_KNOTS: f64 = 1000.0;

/// The longest address field accepted for an unsupported sentence.
pub const MAX_ADDRESS_LEN: usize = 10;

/// Knots to m/s.
pub const KNOT: f64 = 1852.0 / 3600.0;

/// The XOR checksum of the bytes between `$` and `*`.
pub fn checksum(body: &[u8]) -> u8 {
    body.iter().fold(0, |acc, b| acc ^ b)
}

/// Appends `*hh\r\n` to a sentence body (`$GPGGA,...`): for tests and for sending sentences.
pub fn with_checksum(sentence: &str) -> String {
    let body = sentence.strip_prefix('$').unwrap_or(sentence);
    format!("${body}*{:02X}\r\n", checksum(body.as_bytes()))
}

fn hex(b: u8) -> Option<u8> {
    match b {
        b'0'..=b'9' => Some(b - b'0'),
        b'A'..=b'F' => Some(b - b'A' + 10),
        b'a'..=b'f' => Some(b - b'a' + 10),
        _ => None,
    }
}

/// Verifies the framing and checksum of a sentence and returns its body (between `$` and `*`).
pub fn verify(raw: &[u8]) -> Result<&str, NmeaError> {
    let mut s = raw;
    while let [rest @ .., b'\r' | b'\n'] = s {
        s = rest;
    }
    if s.len() > MAX_SENTENCE_LEN {
        return Err(NmeaError::TooLong);
    }
    if s.first() != Some(&b'$') {
        return Err(NmeaError::NoStart);
    }
    if s.iter().any(|&b| !(0x20..0x7f).contains(&b)) {
        return Err(NmeaError::NotAscii);
    }
    let n = s.len();
    if n < 4 || s[n - 3] != b'*' {
        return Err(NmeaError::NoChecksum);
    }
    let stated = match (hex(s[n - 2]), hex(s[n - 1])) {
        (Some(h), Some(l)) => (h << 4) | l,
        _ => return Err(NmeaError::NoChecksum),
    };
    let body = &s[1..n - 3];
    let computed = checksum(body);
    if stated != computed {
        return Err(NmeaError::BadChecksum { stated, computed });
    }
    // Printable ASCII checked above, so this cannot fail.
    std::str::from_utf8(body).map_err(|_| NmeaError::NotAscii)
}

/// Parses one complete sentence, checksum verified.
pub fn parse_sentence(raw: &[u8]) -> Result<Sentence, NmeaError> {
    let body = verify(raw)?;
    let mut fields = body.split(',');
    let address = fields.next().ok_or(NmeaError::BadAddress)?;
    let standard = address.len() == 5
        && !address.starts_with('P')
        && address.bytes().all(|b| b.is_ascii_uppercase());
    if !standard {
        let plausible = (2..=MAX_ADDRESS_LEN).contains(&address.len())
            && address.as_bytes()[0].is_ascii_uppercase()
            && address
                .bytes()
                .all(|b| b.is_ascii_uppercase() || b.is_ascii_digit());
        return if plausible {
            Ok(Sentence::Unsupported {
                address: address.to_owned(),
            })
        } else {
            Err(NmeaError::BadAddress)
        };
    }
    let kind = &address[2..];
    let f: Vec<&str> = fields.collect();
    match kind {
        "GGA" => parse_gga(&f).map(Sentence::Gga),
        "VTG" => parse_vtg(&f).map(Sentence::Vtg),
        "RMC" => parse_rmc(&f).map(Sentence::Rmc),
        "ZDA" => parse_zda(&f).map(Sentence::Zda),
        other => Ok(Sentence::Other {
            kind: other.to_owned(),
        }),
    }
}

/// Field access for one sentence kind, naming the field in errors.
struct Fields<'a> {
    kind: &'static str,
    f: &'a [&'a str],
}

impl<'a> Fields<'a> {
    fn err(&self, i: usize) -> NmeaError {
        NmeaError::BadField {
            sentence: self.kind,
            field: i + 1,
        }
    }
    fn get(&self, i: usize) -> &'a str {
        self.f.get(i).copied().unwrap_or("")
    }
    fn need(&self, n: usize) -> Result<(), NmeaError> {
        if self.f.len() < n {
            Err(self.err(self.f.len()))
        } else {
            Ok(())
        }
    }
    fn opt_f64(&self, i: usize) -> Result<Option<f64>, NmeaError> {
        let s = self.get(i);
        if s.is_empty() {
            return Ok(None);
        }
        match s.parse::<f64>() {
            Ok(v) if v.is_finite() => Ok(Some(v)),
            _ => Err(self.err(i)),
        }
    }
    /// A speed in knots or km/h: `[0, limit]`.
    fn opt_speed(&self, i: usize, limit: f64) -> Result<Option<f64>, NmeaError> {
        match self.opt_f64(i)? {
            Some(v) if !(0.0..=limit).contains(&v) => Err(self.err(i)),
            v => Ok(v),
        }
    }
    /// A course, degrees: `[0, 360]`.
    fn opt_course(&self, i: usize) -> Result<Option<f64>, NmeaError> {
        match self.opt_f64(i)? {
            Some(v) if !(0.0..=360.0).contains(&v) => Err(self.err(i)),
            v => Ok(v),
        }
    }
    fn opt_u8(&self, i: usize) -> Result<Option<u8>, NmeaError> {
        let s = self.get(i);
        if s.is_empty() {
            return Ok(None);
        }
        s.parse::<u8>().map(Some).map_err(|_| self.err(i))
    }
    fn opt_char(&self, i: usize) -> Result<Option<char>, NmeaError> {
        let s = self.get(i);
        let mut c = s.chars();
        match (c.next(), c.next()) {
            (None, _) => Ok(None),
            (Some(ch), None) => Ok(Some(ch)),
            _ => Err(self.err(i)),
        }
    }
    fn time(&self, i: usize) -> Result<Option<UtcTime>, NmeaError> {
        let s = self.get(i);
        if s.is_empty() {
            return Ok(None);
        }
        let b = s.as_bytes();
        if b.len() < 6 || !b[..6].iter().all(u8::is_ascii_digit) {
            return Err(self.err(i));
        }
        let hour = (b[0] - b'0') * 10 + (b[1] - b'0');
        let minute = (b[2] - b'0') * 10 + (b[3] - b'0');
        let second: f64 = s[4..].parse().map_err(|_| self.err(i))?;
        if hour > 23 || minute > 59 || !(0.0..61.0).contains(&second) {
            return Err(self.err(i));
        }
        Ok(Some(UtcTime {
            hour,
            minute,
            second,
        }))
    }
    /// `ddmm.mmmm` (deg_digits = 2) or `dddmm.mmmm` (3) and a hemisphere letter.
    fn angle(
        &self,
        i: usize,
        deg_digits: usize,
        pos: char,
        neg: char,
    ) -> Result<Option<f64>, NmeaError> {
        let s = self.get(i);
        let h = self.get(i + 1);
        if s.is_empty() && h.is_empty() {
            return Ok(None);
        }
        let digits = s.bytes().all(|b| b.is_ascii_digit() || b == b'.');
        if s.len() < deg_digits + 2 || !digits {
            return Err(self.err(i));
        }
        let deg: f64 = s[..deg_digits].parse().map_err(|_| self.err(i))?;
        let min: f64 = s[deg_digits..].parse().map_err(|_| self.err(i))?;
        if !(0.0..60.0).contains(&min) || !(0.0..=180.0).contains(&deg) {
            return Err(self.err(i));
        }
        let v = deg + min / 60.0;
        let limit = if deg_digits == 2 { 90.0 } else { 180.0 };
        if v > limit {
            return Err(self.err(i));
        }
        match h.chars().next() {
            Some(c) if c == pos && h.len() == 1 => Ok(Some(v)),
            Some(c) if c == neg && h.len() == 1 => Ok(Some(-v)),
            _ => Err(self.err(i + 1)),
        }
    }
    fn position(&self, i: usize) -> Result<Option<(f64, f64)>, NmeaError> {
        let lat = self.angle(i, 2, 'N', 'S')?;
        let lon = self.angle(i + 2, 3, 'E', 'W')?;
        Ok(lat.zip(lon))
    }
    fn date_ddmmyy(&self, i: usize) -> Result<Option<Date>, NmeaError> {
        let s = self.get(i);
        if s.is_empty() {
            return Ok(None);
        }
        let b = s.as_bytes();
        if b.len() != 6 || !b.iter().all(u8::is_ascii_digit) {
            return Err(self.err(i));
        }
        let d = |k: usize| (b[k] - b'0') * 10 + (b[k + 1] - b'0');
        let date = Date {
            day: d(0),
            month: d(2),
            year: 2000 + u16::from(d(4)),
        };
        check_date(date).ok_or(self.err(i)).map(Some)
    }
}

fn check_date(d: Date) -> Option<Date> {
    ((1..=12).contains(&d.month) && (1..=31).contains(&d.day)).then_some(d)
}

fn parse_gga(f: &[&str]) -> Result<Gga, NmeaError> {
    let x = Fields { kind: "GGA", f };
    x.need(9)?;
    let quality = x.opt_u8(5)?.unwrap_or(0);
    if quality > 8 {
        return Err(x.err(5));
    }
    Ok(Gga {
        time: x.time(0)?,
        position: x.position(1)?,
        quality,
        satellites: x.opt_u8(6)?,
        hdop: match x.opt_f64(7)? {
            Some(h) if h < 0.0 => return Err(x.err(7)),
            h => h,
        },
        altitude: x.opt_f64(8)?,
    })
}

fn parse_vtg(f: &[&str]) -> Result<Vtg, NmeaError> {
    let x = Fields { kind: "VTG", f };
    x.need(8)?;
    Ok(Vtg {
        course_true: x.opt_course(0)?,
        speed_knots: x.opt_speed(4, MAX_SPEED_KNOTS)?,
        speed_kmh: x.opt_speed(6, MAX_SPEED_KNOTS * 1.852)?,
        mode: x.opt_char(8)?,
    })
}

fn parse_rmc(f: &[&str]) -> Result<Rmc, NmeaError> {
    let x = Fields { kind: "RMC", f };
    x.need(9)?;
    let valid = match x.get(1) {
        "A" => true,
        "V" | "" => false,
        _ => return Err(x.err(1)),
    };
    Ok(Rmc {
        time: x.time(0)?,
        valid,
        position: x.position(2)?,
        speed_knots: x.opt_speed(6, MAX_SPEED_KNOTS)?,
        course_true: x.opt_course(7)?,
        date: x.date_ddmmyy(8)?,
        mode: x.opt_char(11)?,
    })
}

fn parse_zda(f: &[&str]) -> Result<Zda, NmeaError> {
    let x = Fields { kind: "ZDA", f };
    x.need(4)?;
    let day = x.opt_u8(1)?;
    let month = x.opt_u8(2)?;
    let year = {
        let s = x.get(3);
        if s.is_empty() {
            None
        } else {
            Some(s.parse::<u16>().map_err(|_| x.err(3))?)
        }
    };
    let date = match (day, month, year) {
        (Some(day), Some(month), Some(year)) => {
            Some(check_date(Date { year, month, day }).ok_or(x.err(1))?)
        }
        (None, None, None) => None,
        _ => return Err(x.err(1)),
    };
    Ok(Zda {
        time: x.time(0)?,
        date,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn checksum_of_a_known_sentence() {
        let s = b"$GPGGA,092750.000,5321.6802,N,00630.3372,W,1,8,1.03,61.7,M,55.2,M,,*76";
        assert!(matches!(parse_sentence(s), Ok(Sentence::Gga(_))));
    }

    #[test]
    fn lowercase_hex_is_accepted() {
        let s = with_checksum("$GPZDA,082710.00,16,09,2002,00,00").to_lowercase();
        // Lowercasing also lowercases the body, so rebuild: only the hex digits lowercase.
        let body = "GPZDA,082710.00,16,09,2002,00,00";
        let sent = format!("${body}*{:02x}", checksum(body.as_bytes()));
        assert!(parse_sentence(sent.as_bytes()).is_ok());
        assert!(parse_sentence(s.as_bytes()).is_err());
    }
}
