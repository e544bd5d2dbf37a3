//! An emulated u-blox M8 receiver: the simulated GPS's fixes as the receiver's own bytes
//! (NMEA GGA, GLL, RMC, VTG, ZDA with checksums, UBX NAV-PVT), and its UBX configuration
//! interface answered as an M8 answers it on UART1.
//!
//! Sans-IO: [`UbloxM8::receive`] takes what the host sent, [`UbloxM8::epoch`] one navigation
//! solution, and [`UbloxM8::take_output`] hands over the bytes the receiver sends.
//!
//! What is modelled (u-blox 8 / M8 receiver description, protocol 15-23):
//! - power-up defaults: one solution a second (CFG-RATE 1000 ms), NMEA GGA, GLL, RMC and VTG
//!   on every solution (the M8 also sends GSA and GSV, which are not modelled), no UBX output
//!   messages, UART1 protocols in and out UBX + NMEA;
//! - CFG-MSG (set on this port: 3 bytes; per port: 8 bytes, UART1 is index 1; poll: 2 bytes),
//!   CFG-RATE (set: 6 bytes, measurement period >= 25 ms, navigation rate >= 1; poll: empty),
//!   CFG-PRT (set: 20 bytes, UART1's protocol masks honoured; poll: empty or 1 byte): each set
//!   answered by ACK-ACK, a wrong length or value by ACK-NAK, a poll by the message then
//!   ACK-ACK; any other CFG message is acknowledged and otherwise ignored (the M8 accepts far
//!   more than this emulator models); a NAV-PVT poll (empty payload) is answered with the
//!   latest solution;
//! - with UBX out of UART1's output protocols nothing UBX is sent (acknowledgements
//!   included), with NMEA out of them no sentence is.
//!
//! Times: the fixes' `time` (s of simulated time) is mapped to UTC by adding the Unix time
//! of the simulation's start; GPS time (NAV-PVT's iTOW) is UTC plus 18 leap seconds.

use crate::boat::{FixQuality, GpsFix};
use crate::hw::nmea::{self, KNOT};
use crate::hw::ubx::{self, UbxFrame};

/// Class NAV.
pub const CLASS_NAV: u8 = 0x01;
/// NAV-PVT.
pub const ID_NAV_PVT: u8 = 0x07;
/// CFG-PRT.
pub const ID_CFG_PRT: u8 = 0x00;
/// The length of NAV-PVT's payload, bytes.
pub const NAV_PVT_LEN: usize = 92;
/// GPS time minus UTC, s (since 2017).
pub const LEAP_SECONDS: i64 = 18;
/// The Unix time of the GPS epoch, 1980-01-06.
const GPS_EPOCH_UNIX: i64 = 315_964_800;
/// Output protocol bits of CFG-PRT.
const PROTO_UBX: u16 = 0x01;
const PROTO_NMEA: u16 = 0x02;
/// UART1's port id.
const UART1: u8 = 1;
/// The longest UBX payload the emulator buffers from the host.
const MAX_INPUT_PAYLOAD: usize = 4096;

/// The emulated receiver.
#[derive(Debug, Clone)]
pub struct UbloxM8 {
    utc_start: f64,
    input: Vec<u8>,
    out: Vec<u8>,
    meas_rate_ms: u16,
    nav_rate: u16,
    time_ref: u16,
    rates: Vec<((u8, u8), u8)>,
    in_proto: u16,
    out_proto: u16,
    baud: u32,
    next_measurement: f64,
    measurements: u64,
    solutions: u64,
    last_pvt: Option<Vec<u8>>,
    acks: u64,
    naks: u64,
}

impl UbloxM8 {
    /// A receiver just powered up; the simulation started at `utc_start` (Unix seconds).
    pub fn new(utc_start: f64) -> Self {
        let defaults = [
            ubx::nmea_id::GGA,
            ubx::nmea_id::GLL,
            ubx::nmea_id::RMC,
            ubx::nmea_id::VTG,
        ];
        Self {
            utc_start,
            input: Vec::new(),
            out: Vec::new(),
            meas_rate_ms: 1000,
            nav_rate: 1,
            time_ref: 1,
            rates: defaults
                .iter()
                .map(|&id| ((ubx::CLASS_NMEA, id), 1))
                .collect(),
            in_proto: PROTO_UBX | PROTO_NMEA,
            out_proto: PROTO_UBX | PROTO_NMEA,
            baud: 9600,
            next_measurement: f64::NEG_INFINITY,
            measurements: 0,
            solutions: 0,
            last_pvt: None,
            acks: 0,
            naks: 0,
        }
    }

    /// The measurement period, ms (CFG-RATE).
    pub fn meas_rate_ms(&self) -> u16 {
        self.meas_rate_ms
    }

    /// Solutions between two outputs of message `(class, id)` on UART1; 0: never.
    pub fn message_rate(&self, class: u8, id: u8) -> u8 {
        self.rates
            .iter()
            .find(|(k, _)| *k == (class, id))
            .map_or(0, |(_, r)| *r)
    }

    /// UART1's output protocol mask (bit 0 UBX, bit 1 NMEA).
    pub fn output_protocols(&self) -> u16 {
        self.out_proto
    }

    /// ACK-ACK and ACK-NAK sent so far.
    pub fn acknowledgements(&self) -> (u64, u64) {
        (self.acks, self.naks)
    }

    /// Navigation solutions output so far.
    pub fn solutions(&self) -> u64 {
        self.solutions
    }

    /// The bytes the receiver sent since the last call.
    pub fn take_output(&mut self) -> Vec<u8> {
        std::mem::take(&mut self.out)
    }

    /// Takes bytes the host sent: UBX frames are answered (NMEA input is ignored).
    pub fn receive(&mut self, bytes: &[u8]) {
        if self.in_proto & PROTO_UBX == 0 {
            return;
        }
        self.input.extend_from_slice(bytes);
        loop {
            let Some(start) = self.input.windows(2).position(|w| w == ubx::SYNC) else {
                // Keep a trailing 0xB5: it may begin the next frame.
                let keep = usize::from(self.input.last() == Some(&ubx::SYNC[0]));
                let cut = self.input.len() - keep;
                self.input.drain(..cut);
                return;
            };
            self.input.drain(..start);
            if self.input.len() < 6 {
                return;
            }
            let len = usize::from(u16::from_le_bytes([self.input[4], self.input[5]]));
            if len > MAX_INPUT_PAYLOAD {
                self.input.drain(..2);
                continue;
            }
            if self.input.len() < 8 + len {
                return;
            }
            match UbxFrame::decode(&self.input[..8 + len]) {
                Ok(f) => {
                    self.input.drain(..8 + len);
                    self.answer(&f);
                }
                // Not a frame after all: look for the next sync from the next byte.
                Err(_) => {
                    self.input.drain(..1);
                }
            }
        }
    }

    fn send_ubx(&mut self, frame: UbxFrame) {
        if self.out_proto & PROTO_UBX == 0 {
            return;
        }
        if let Ok(bytes) = frame.encode() {
            self.out.extend_from_slice(&bytes);
        }
    }

    fn ack(&mut self, f: &UbxFrame, ok: bool) {
        let id = if ok {
            self.acks += 1;
            ubx::ID_ACK_ACK
        } else {
            self.naks += 1;
            ubx::ID_ACK_NAK
        };
        self.send_ubx(UbxFrame::new(ubx::CLASS_ACK, id, vec![f.class, f.id]));
    }

    fn set_rate(&mut self, key: (u8, u8), rate: u8) {
        match self.rates.iter_mut().find(|(k, _)| *k == key) {
            Some(e) => e.1 = rate,
            None => self.rates.push((key, rate)),
        }
    }

    fn prt_payload(&self, port: u8) -> Vec<u8> {
        let mut p = vec![0u8; 20];
        p[0] = port;
        // 8N1, as CFG-PRT's mode field says it.
        p[4..8].copy_from_slice(&0x0000_08D0u32.to_le_bytes());
        p[8..12].copy_from_slice(&self.baud.to_le_bytes());
        p[12..14].copy_from_slice(&self.in_proto.to_le_bytes());
        p[14..16].copy_from_slice(&self.out_proto.to_le_bytes());
        p
    }

    fn answer(&mut self, f: &UbxFrame) {
        let p = &f.payload;
        match (f.class, f.id) {
            (ubx::CLASS_CFG, ubx::ID_CFG_MSG) => match p.len() {
                2 => {
                    let rate = self.message_rate(p[0], p[1]);
                    let reply = vec![p[0], p[1], 0, rate, 0, 0, 0, 0];
                    self.send_ubx(UbxFrame::new(ubx::CLASS_CFG, ubx::ID_CFG_MSG, reply));
                    self.ack(f, true);
                }
                3 => {
                    self.set_rate((p[0], p[1]), p[2]);
                    self.ack(f, true);
                }
                8 => {
                    self.set_rate((p[0], p[1]), p[2 + usize::from(UART1)]);
                    self.ack(f, true);
                }
                _ => self.ack(f, false),
            },
            (ubx::CLASS_CFG, ubx::ID_CFG_RATE) => match p.len() {
                0 => {
                    let mut reply = Vec::with_capacity(6);
                    for v in [self.meas_rate_ms, self.nav_rate, self.time_ref] {
                        reply.extend_from_slice(&v.to_le_bytes());
                    }
                    self.send_ubx(UbxFrame::new(ubx::CLASS_CFG, ubx::ID_CFG_RATE, reply));
                    self.ack(f, true);
                }
                6 => {
                    let meas = u16::from_le_bytes([p[0], p[1]]);
                    let nav = u16::from_le_bytes([p[2], p[3]]);
                    let time_ref = u16::from_le_bytes([p[4], p[5]]);
                    if meas >= 25 && nav >= 1 && time_ref <= 4 {
                        self.meas_rate_ms = meas;
                        self.nav_rate = nav;
                        self.time_ref = time_ref;
                        self.next_measurement = f64::NEG_INFINITY;
                        self.ack(f, true);
                    } else {
                        self.ack(f, false);
                    }
                }
                _ => self.ack(f, false),
            },
            (ubx::CLASS_CFG, ID_CFG_PRT) => match p.len() {
                0 | 1 => {
                    let port = p.first().copied().unwrap_or(UART1);
                    let reply = self.prt_payload(port);
                    self.send_ubx(UbxFrame::new(ubx::CLASS_CFG, ID_CFG_PRT, reply));
                    self.ack(f, true);
                }
                20 => {
                    if p[0] == UART1 {
                        self.in_proto = u16::from_le_bytes([p[12], p[13]]);
                        self.baud = u32::from_le_bytes([p[8], p[9], p[10], p[11]]);
                        // The acknowledgement still goes out with the old settings.
                        self.ack(f, true);
                        self.out_proto = u16::from_le_bytes([p[14], p[15]]);
                    } else {
                        self.ack(f, true);
                    }
                }
                _ => self.ack(f, false),
            },
            (ubx::CLASS_CFG, _) => self.ack(f, true),
            (CLASS_NAV, ID_NAV_PVT) if p.is_empty() => {
                if let Some(pvt) = self.last_pvt.clone() {
                    self.send_ubx(UbxFrame::new(CLASS_NAV, ID_NAV_PVT, pvt));
                }
            }
            _ => {}
        }
    }

    /// One measurement of the simulated GPS (its `time` in simulated seconds): when the
    /// receiver's rate makes it a navigation solution, the enabled messages go out.
    pub fn epoch(&mut self, fix: &GpsFix) {
        let period = f64::from(self.meas_rate_ms) / 1000.0;
        if fix.time + 1e-6 < self.next_measurement {
            return;
        }
        self.next_measurement = ((fix.time + 1e-6) / period).floor() * period + period;
        self.measurements += 1;
        if !(self.measurements - 1).is_multiple_of(u64::from(self.nav_rate)) {
            return;
        }
        let n = self.solutions;
        self.solutions += 1;
        let utc = self.utc_start + fix.time;
        let pvt = nav_pvt(fix, utc);
        self.last_pvt = Some(pvt.clone());
        let due = |rate: u8| rate > 0 && n.is_multiple_of(u64::from(rate));
        if due(self.message_rate(CLASS_NAV, ID_NAV_PVT)) {
            self.send_ubx(UbxFrame::new(CLASS_NAV, ID_NAV_PVT, pvt));
        }
        if self.out_proto & PROTO_NMEA == 0 {
            return;
        }
        let sentences = [
            (ubx::nmea_id::GGA, gga as fn(&GpsFix, f64) -> String),
            (ubx::nmea_id::GLL, gll),
            (ubx::nmea_id::RMC, rmc),
            (ubx::nmea_id::VTG, vtg),
            (ubx::nmea_id::ZDA, zda),
        ];
        for (id, make) in sentences {
            if due(self.message_rate(ubx::CLASS_NMEA, id)) {
                self.out
                    .extend_from_slice(nmea::with_checksum(&make(fix, utc)).as_bytes());
            }
        }
    }
}

/// A UTC instant split for the receiver's outputs.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Civil {
    year: i64,
    month: u8,
    day: u8,
    hour: u8,
    minute: u8,
    /// Centiseconds within the minute.
    centis: u32,
}

fn civil(unix: f64) -> Civil {
    let centis_total = (unix * 100.0).round() as i64;
    let secs = centis_total.div_euclid(100);
    let days = secs.div_euclid(86_400);
    let sod = secs.rem_euclid(86_400);
    let date = sailing::calendar::civil_from_days(days);
    Civil {
        year: date.year,
        month: date.month,
        day: date.day,
        hour: (sod / 3600) as u8,
        minute: (sod / 60 % 60) as u8,
        centis: ((sod % 60) * 100 + centis_total.rem_euclid(100)) as u32,
    }
}

fn hhmmss(c: &Civil) -> String {
    format!(
        "{:02}{:02}{:02}.{:02}",
        c.hour,
        c.minute,
        c.centis / 100,
        c.centis % 100
    )
}

/// `ddmm.mmmmm` (or `dddmm.mmmmm`) and the hemisphere letter.
fn angle(value: f64, deg_digits: usize, pos: char, neg: char) -> (String, char) {
    let units = (value.abs() * 60.0 * 100_000.0).round() as u64;
    let deg = units / 6_000_000;
    let rem = units % 6_000_000;
    let s = format!(
        "{deg:0deg_digits$}{:02}.{:05}",
        rem / 100_000,
        rem % 100_000
    );
    (s, if value < 0.0 { neg } else { pos })
}

fn position_fields(fix: &GpsFix) -> String {
    let (lat, ns) = angle(fix.lat, 2, 'N', 'S');
    let (lon, ew) = angle(fix.lon, 3, 'E', 'W');
    format!("{lat},{ns},{lon},{ew}")
}

/// The NMEA mode indicator of a fix.
fn mode(fix: &GpsFix) -> char {
    match fix.quality {
        FixQuality::NoFix => 'N',
        FixQuality::Differential => 'D',
        FixQuality::Fix2d | FixQuality::Fix3d => 'A',
    }
}

/// Horizontal dilution of precision the receiver reports for a satellite count.
fn hdop(satellites: u8) -> f64 {
    if satellites == 0 {
        99.99
    } else {
        (8.0 / f64::from(satellites)).clamp(0.5, 99.99)
    }
}

fn gga(fix: &GpsFix, utc: f64) -> String {
    let c = civil(utc);
    let t = hhmmss(&c);
    if !fix.quality.has_position() {
        return format!("$GNGGA,{t},,,,,0,00,99.99,,,,,,");
    }
    let q = if fix.quality == FixQuality::Differential {
        2
    } else {
        1
    };
    format!(
        "$GNGGA,{t},{},{q},{:02},{:.2},10.0,M,47.0,M,,",
        position_fields(fix),
        fix.satellites,
        hdop(fix.satellites)
    )
}

fn gll(fix: &GpsFix, utc: f64) -> String {
    let t = hhmmss(&civil(utc));
    if !fix.quality.has_position() {
        return format!("$GNGLL,,,,,{t},V,N");
    }
    format!("$GNGLL,{},{t},A,{}", position_fields(fix), mode(fix))
}

fn rmc(fix: &GpsFix, utc: f64) -> String {
    let c = civil(utc);
    let t = hhmmss(&c);
    let date = format!("{:02}{:02}{:02}", c.day, c.month, c.year.rem_euclid(100));
    if !fix.quality.has_position() {
        return format!("$GNRMC,{t},V,,,,,,,{date},,,N");
    }
    format!(
        "$GNRMC,{t},A,{},{:.3},{},{date},,,{}",
        position_fields(fix),
        fix.speed_over_ground / KNOT,
        course_field(fix),
        mode(fix)
    )
}

fn vtg(fix: &GpsFix, _utc: f64) -> String {
    if !fix.quality.has_position() {
        return "$GNVTG,,,,,,,,,N".to_string();
    }
    format!(
        "$GNVTG,{},T,,M,{:.3},N,{:.3},K,{}",
        course_field(fix),
        fix.speed_over_ground / KNOT,
        fix.speed_over_ground * 3.6,
        mode(fix)
    )
}

/// The course field of RMC and VTG: empty when the course is unknown, as receivers send it.
fn course_field(fix: &GpsFix) -> String {
    fix.course_over_ground
        .map(|c| format!("{c:.2}"))
        .unwrap_or_default()
}

fn zda(_fix: &GpsFix, utc: f64) -> String {
    let c = civil(utc);
    format!(
        "$GNZDA,{},{:02},{:02},{:04},00,00",
        hhmmss(&c),
        c.day,
        c.month,
        c.year
    )
}

/// The NAV-PVT payload (92 bytes) of a fix at `utc` (Unix seconds).
pub fn nav_pvt(fix: &GpsFix, utc: f64) -> Vec<u8> {
    let mut p = vec![0u8; NAV_PVT_LEN];
    let c = civil(utc);
    let millis = (utc * 1000.0).round() as i64;
    let gps_ms = millis - GPS_EPOCH_UNIX * 1000 + LEAP_SECONDS * 1000;
    let itow = gps_ms.rem_euclid(604_800_000) as u32;
    let nano = (millis.rem_euclid(1000) * 1_000_000) as i32;
    p[0..4].copy_from_slice(&itow.to_le_bytes());
    p[4..6].copy_from_slice(&(c.year.clamp(0, 65_535) as u16).to_le_bytes());
    p[6] = c.month;
    p[7] = c.day;
    p[8] = c.hour;
    p[9] = c.minute;
    p[10] = (c.centis / 100) as u8;
    // validDate, validTime, fullyResolved.
    p[11] = 0x07;
    p[12..16].copy_from_slice(&50u32.to_le_bytes());
    p[16..20].copy_from_slice(&nano.to_le_bytes());
    let has = fix.quality.has_position();
    p[20] = match fix.quality {
        FixQuality::NoFix => 0,
        FixQuality::Fix2d => 2,
        FixQuality::Fix3d | FixQuality::Differential => 3,
    };
    p[21] = u8::from(has) | (u8::from(fix.quality == FixQuality::Differential) << 1);
    p[23] = fix.satellites;
    let deg7 = |v: f64| ((v * 1e7).round() as i32).to_le_bytes();
    let mm = |v: f64| ((v * 1000.0).round() as i32).to_le_bytes();
    p[24..28].copy_from_slice(&deg7(fix.lon));
    p[28..32].copy_from_slice(&deg7(fix.lat));
    p[32..36].copy_from_slice(&mm(57.0));
    p[36..40].copy_from_slice(&mm(10.0));
    let (h_acc, v_acc, s_acc) = if has {
        (2_500u32, 4_000u32, 300u32)
    } else {
        (u32::MAX, u32::MAX, 20_000)
    };
    p[40..44].copy_from_slice(&h_acc.to_le_bytes());
    p[44..48].copy_from_slice(&v_acc.to_le_bytes());
    let (sog, cog) = if has {
        (fix.speed_over_ground, fix.course_over_ground)
    } else {
        (0.0, None)
    };
    // An unknown course: heading 0 with the worst heading accuracy, as the receiver reports it.
    let (cog, head_acc) = match cog {
        Some(c) if has => (c, 500_000u32),
        _ => (0.0, 18_000_000),
    };
    let (s, co) = cog.to_radians().sin_cos();
    p[48..52].copy_from_slice(&mm(sog * co));
    p[52..56].copy_from_slice(&mm(sog * s));
    p[60..64].copy_from_slice(&mm(sog));
    p[64..68].copy_from_slice(&((cog * 1e5).round() as i32).to_le_bytes());
    p[68..72].copy_from_slice(&s_acc.to_le_bytes());
    p[72..76].copy_from_slice(&head_acc.to_le_bytes());
    p[76..78].copy_from_slice(&(if has { 150u16 } else { 9_999 }).to_le_bytes());
    // flags3 bit 0: invalid latitude, longitude and heights.
    p[78] = u8::from(!has);
    p
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::hw::gps::{GpsPacket, GpsStream};
    use crate::hw::nmea::Sentence;

    fn fix(time: f64) -> GpsFix {
        GpsFix {
            time,
            lat: 50.957_5,
            lon: -1.364_7,
            speed_over_ground: 1.2,
            course_over_ground: Some(45.0),
            quality: FixQuality::Fix3d,
            satellites: 9,
        }
    }

    /// 2024-06-01 12:00:00 UTC.
    const START: f64 = 1_717_243_200.0;

    fn sentences(bytes: &[u8]) -> Vec<Sentence> {
        GpsStream::new()
            .push_all(bytes)
            .into_iter()
            .filter_map(|p| match p {
                GpsPacket::Nmea(r) => Some(r.expect("a valid sentence")),
                GpsPacket::Ubx(_) => None,
            })
            .collect()
    }

    #[test]
    fn civil_dates_round_trip_known_days() {
        let date = |days| {
            let d = sailing::calendar::civil_from_days(days);
            (d.year, d.month, d.day)
        };
        assert_eq!(date(0), (1970, 1, 1));
        assert_eq!(date(19_875), (2024, 6, 1));
        assert_eq!(date(11_016), (2000, 2, 29));
        let c = civil(START + 3_599.996);
        assert_eq!(
            (c.hour, c.minute, c.centis),
            (13, 0, 0),
            "rounded up across the hour"
        );
    }

    #[test]
    fn power_up_defaults_are_one_hertz_nmea() {
        let mut m = UbloxM8::new(START);
        for i in 0..10 {
            m.epoch(&fix(f64::from(i) * 0.2));
        }
        let s = sentences(&m.take_output());
        // Two solutions (t = 0 and 1 s), GGA GLL RMC VTG each.
        assert_eq!(s.len(), 8, "{s:?}");
        let Sentence::Gga(g) = &s[0] else {
            panic!("GGA first: {s:?}");
        };
        let (lat, lon) = g.position.expect("a position");
        assert!((lat - 50.957_5).abs() < 1e-7 && (lon + 1.364_7).abs() < 1e-7);
        assert_eq!(g.satellites, Some(9));
        let Sentence::Rmc(r) = &s[2] else {
            panic!("RMC third: {s:?}");
        };
        assert!((r.speed_knots.unwrap_or(0.0) * KNOT - 1.2).abs() < 1e-3);
        assert_eq!(r.course_true, Some(45.0));
        let t = r.time.expect("time");
        assert_eq!((t.hour, t.minute), (12, 0));
    }

    #[test]
    fn the_windward_configuration_is_acknowledged_and_obeyed() {
        let mut m = UbloxM8::new(START);
        let frames = ubx::black_python_config(200, ubx::UbxPort::Uart { baud: 115_200 });
        for f in &frames {
            m.receive(&f.encode().expect("encode"));
        }
        let acks: Vec<_> = GpsStream::new()
            .push_all(&m.take_output())
            .into_iter()
            .filter_map(|p| match p {
                GpsPacket::Ubx(Ok(f)) => f.ack(),
                _ => None,
            })
            .collect();
        let expected: Vec<_> = frames.iter().map(|f| ubx::Ack::Ack(f.key())).collect();
        assert_eq!(acks, expected);
        assert_eq!(m.meas_rate_ms(), 200);
        for i in 0..5 {
            m.epoch(&fix(f64::from(i) * 0.2));
        }
        let kinds: Vec<&str> = sentences(&m.take_output())
            .iter()
            .map(|s| match s {
                Sentence::Gga(_) => "GGA",
                Sentence::Vtg(_) => "VTG",
                Sentence::Rmc(_) => "RMC",
                Sentence::Zda(_) => "ZDA",
                Sentence::Other { .. } | Sentence::Unsupported { .. } => "other",
            })
            .collect();
        assert_eq!(
            kinds.len(),
            20,
            "5 solutions of GGA, RMC, VTG, ZDA: {kinds:?}"
        );
        assert!(!kinds.contains(&"other"), "GLL is off: {kinds:?}");
    }

    #[test]
    fn bad_lengths_are_refused_and_ubx_off_silences_acks() {
        let mut m = UbloxM8::new(START);
        m.receive(&UbxFrame::new(6, 8, vec![0; 5]).encode().expect("encode"));
        m.receive(&ubx::cfg_rate(10, 1, 0).encode().expect("encode"));
        assert_eq!(m.acknowledgements(), (0, 2));
        assert_eq!(m.meas_rate_ms(), 1000);
        // CFG-PRT on UART1: NMEA only out. Its own ACK goes out, nothing UBX after it.
        let mut prt = vec![0u8; 20];
        prt[0] = 1;
        prt[12] = 0x03;
        prt[14] = 0x02;
        m.receive(&UbxFrame::new(6, 0, prt).encode().expect("encode"));
        assert_eq!(m.acknowledgements(), (1, 2));
        m.take_output();
        m.receive(
            &ubx::cfg_msg(CLASS_NAV, ID_NAV_PVT, 1)
                .encode()
                .expect("encode"),
        );
        assert!(m.take_output().is_empty(), "no UBX out, not even the ACK");
        assert_eq!(m.message_rate(CLASS_NAV, ID_NAV_PVT), 1);
    }

    #[test]
    fn nav_pvt_carries_the_fix() {
        let mut m = UbloxM8::new(START);
        m.receive(
            &ubx::cfg_msg(CLASS_NAV, ID_NAV_PVT, 1)
                .encode()
                .expect("encode"),
        );
        m.take_output();
        m.epoch(&fix(0.0));
        let out = m.take_output();
        let frames: Vec<UbxFrame> = GpsStream::new()
            .push_all(&out)
            .into_iter()
            .filter_map(|p| match p {
                GpsPacket::Ubx(Ok(f)) => Some(f),
                _ => None,
            })
            .collect();
        let pvt = frames
            .iter()
            .find(|f| (f.class, f.id) == (CLASS_NAV, ID_NAV_PVT))
            .expect("NAV-PVT");
        let p = &pvt.payload;
        assert_eq!(p.len(), 92);
        let i32_at = |o: usize| i32::from_le_bytes([p[o], p[o + 1], p[o + 2], p[o + 3]]);
        assert_eq!(i32_at(28), 509_575_000);
        assert_eq!(i32_at(24), -13_647_000);
        assert_eq!((p[20], p[21] & 1, p[23]), (3, 1, 9));
        assert_eq!(i32_at(60), 1_200);
        assert_eq!(i32_at(64), 4_500_000);
        // 2024-06-01 was a Saturday: 6 days, 12 h and 18 s into the GPS week.
        let itow = u32::from_le_bytes([p[0], p[1], p[2], p[3]]);
        assert_eq!(itow, (6 * 86_400 + 12 * 3600 + 18) * 1000);
        assert_eq!((p[4], p[5], p[6], p[7], p[8]), (0xE8, 0x07, 6, 1, 12));
    }

    #[test]
    fn no_fix_sentences_have_no_position() {
        let mut m = UbloxM8::new(START);
        let f = GpsFix {
            quality: FixQuality::NoFix,
            satellites: 2,
            ..fix(0.0)
        };
        m.epoch(&f);
        for s in sentences(&m.take_output()) {
            match s {
                Sentence::Gga(g) => assert_eq!((g.quality, g.position), (0, None)),
                Sentence::Rmc(r) => assert!(!r.valid && r.position.is_none()),
                Sentence::Vtg(v) => assert_eq!(v.mode, Some('N')),
                _ => {}
            }
        }
    }
}
