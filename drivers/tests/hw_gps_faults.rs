//! The GPS faults of issue 16, one test each (each failed on the driver before it): what real
//! receivers send that fooled it. Families of cases, not the shipped logs (those are compared
//! with gpsd in `gpsd_logs.rs`).

use drivers::FixQuality;
use drivers::hw::gps::{GpsPacket, GpsReceiver, GpsReceiverSettings, GpsStream, JumpDetector};
use drivers::hw::handshake::HandshakeState;
use drivers::hw::nmea::{self, NmeaError, Sentence};
use drivers::hw::ubx::{self, UbxError, UbxFrame, UbxPort};
use sailing::geo::{LatLon, LocalFrame, Point};

const ORIGIN: (f64, f64) = (50.9, -1.4);

/// `ddmm.mmmmm,H,dddmm.mmmmm,H` of a point `x` m east and `y` m north of [`ORIGIN`].
fn nmea_position(x: f64, y: f64) -> String {
    let LatLon { lat, lon } =
        LocalFrame::new(LatLon::new(ORIGIN.0, ORIGIN.1)).to_latlon(Point::new(x, y));
    let part = |v: f64, width: usize, pos: char, neg: char| {
        let a = v.abs();
        let deg = a.trunc();
        let min = (a - deg) * 60.0;
        let h = if v >= 0.0 { pos } else { neg };
        format!("{deg:0width$}{min:08.5},{h}", deg = deg as u32)
    };
    format!("{},{}", part(lat, 2, 'N', 'S'), part(lon, 3, 'E', 'W'))
}

fn hhmmss(t: f64) -> String {
    let s = t.rem_euclid(86_400.0);
    let (h, m) = ((s / 3600.0) as u32, ((s % 3600.0) / 60.0) as u32);
    format!("{h:02}{m:02}{:05.2}", s % 60.0)
}

fn gga(t: f64, x: f64, y: f64, sats: u8, hdop: f64) -> String {
    nmea::with_checksum(&format!(
        "$GNGGA,{},{},1,{sats:02},{hdop:.2},12.3,M,47.1,M,,",
        hhmmss(t),
        nmea_position(x, y)
    ))
}

fn rmc(t: f64, x: f64, y: f64, knots: f64, course: Option<f64>) -> String {
    let c = course.map(|c| format!("{c:.2}")).unwrap_or_default();
    nmea::with_checksum(&format!(
        "$GNRMC,{},A,{},{knots:.3},{c},140624,,,A",
        hhmmss(t),
        nmea_position(x, y)
    ))
}

/// The fixes accepted while `bytes` arrive one by one (when one byte completes two epochs,
/// the earlier is counted with the later's value).
fn fixes_of(rx: &mut GpsReceiver, bytes: &[u8], now: f64) -> Vec<drivers::GpsFix> {
    let mut out = Vec::new();
    for &b in bytes {
        let n = rx.push_bytes(&[b], now);
        let f = rx.latest_fix();
        out.extend(f.into_iter().cycle().take(n));
    }
    out
}

fn receiver() -> GpsReceiver {
    GpsReceiver::new(GpsReceiverSettings::default())
}

#[test]
fn an_empty_course_is_unknown_never_north() {
    // Moving at 1..4 kn with an empty course field, in RMC and VTG, as the UM621 does.
    for knots in [0.6, 1.0, 2.5, 4.0] {
        let mut rx = receiver();
        let mut got = Vec::new();
        for k in 0..4 {
            let t = 36_000.0 + f64::from(k);
            let mut s = rmc(t, 0.0, f64::from(k), knots, None);
            s += &nmea::with_checksum(&format!("$GNVTG,,T,,M,{knots:.3},N,,K,A"));
            s += &gga(t, 0.0, f64::from(k), 9, 0.9);
            got.extend(fixes_of(&mut rx, s.as_bytes(), t));
        }
        assert_eq!(got.len(), 4);
        for f in got {
            assert_eq!(f.course_over_ground, None, "{knots} kn: {f:?}");
            assert!((f.speed_over_ground - knots * nmea::KNOT).abs() < 1e-6);
        }
    }
}

#[test]
fn gga_first_epochs_get_their_own_speed_and_course() {
    // Trimble order: GGA then RMC, the course turning 10 degrees an epoch.
    let mut rx = receiver();
    let mut got = Vec::new();
    for k in 0..10 {
        let t = 48_000.0 + 0.1 * f64::from(k);
        let course = 10.0 * f64::from(k);
        let knots = 1.0 + 0.2 * f64::from(k);
        let s = gga(t, 0.0, 0.1 * f64::from(k), 10, 0.9)
            + &rmc(t, 0.0, 0.1 * f64::from(k), knots, Some(course));
        got.extend(
            fixes_of(&mut rx, s.as_bytes(), t)
                .into_iter()
                .map(|f| (k, f)),
        );
    }
    assert_eq!(got.len(), 10);
    for (k, f) in got {
        assert_eq!(f.course_over_ground, Some(10.0 * f64::from(k)), "epoch {k}");
        let v = (1.0 + 0.2 * f64::from(k)) * nmea::KNOT;
        assert!((f.speed_over_ground - v).abs() < 1e-3, "epoch {k}: {f:?}");
    }
}

#[test]
fn rmc_only_epochs_give_fixes() {
    // GGA lost (a checksum error) every other epoch: those epochs still make their fix.
    let mut rx = receiver();
    let mut n = 0;
    for k in 0..20 {
        let t = 50_000.0 + 0.2 * f64::from(k);
        let mut s = rmc(t, 0.0, 0.0, 0.5, Some(90.0));
        if k % 2 == 0 {
            s += &gga(t, 0.0, 0.0, 9, 0.9);
        }
        n += fixes_of(&mut rx, s.as_bytes(), t).len();
    }
    // Every epoch but the last, whose end is not yet known (it closes with the next).
    assert_eq!(n, 19);
    // RMC-made fixes are not 3D and carry no other sentence's satellite count.
    let mut rx = receiver();
    let mut last = None;
    for k in 0..5 {
        let t = 51_000.0 + f64::from(k);
        last = fixes_of(&mut rx, rmc(t, 0.0, 0.0, 0.5, Some(90.0)).as_bytes(), t)
            .last()
            .copied()
            .or(last);
    }
    let f = last.expect("RMC alone makes fixes");
    assert_eq!((f.quality, f.satellites), (FixQuality::Fix2d, 0));
    // Even after a GGA with 12 satellites, an RMC-only epoch does not borrow its count.
    let mut rx = receiver();
    let s = rmc(52_000.0, 0.0, 0.0, 0.5, None) + &gga(52_000.0, 0.0, 0.0, 12, 0.8);
    fixes_of(&mut rx, s.as_bytes(), 0.0);
    let mut fixes = Vec::new();
    for k in 1..4 {
        let t = 52_000.0 + f64::from(k);
        fixes.extend(fixes_of(
            &mut rx,
            rmc(t, 0.0, 0.0, 0.5, None).as_bytes(),
            f64::from(k),
        ));
    }
    assert!(!fixes.is_empty());
    assert!(
        fixes
            .iter()
            .all(|f| f.satellites == 0 && f.quality == FixQuality::Fix2d),
        "{fixes:?}"
    );
}

#[test]
fn slow_polls_do_not_duplicate_fixes() {
    // u-blox order (RMC, VTG, GGA), read every 0.5 to 3 s: one fix per epoch, whatever the
    // poll interval.
    for poll in [0.5, 1.6, 2.0, 3.0] {
        let mut rx = receiver();
        let mut n = 0;
        for k in 0..10 {
            let t = 60_000.0 + f64::from(k);
            let mut s = rmc(t, 0.0, 0.0, 0.5, Some(10.0));
            s += &nmea::with_checksum("$GNVTG,10.0,T,,M,0.5,N,0.9,K,A");
            s += &gga(t, 0.0, 0.0, 9, 0.9);
            n += rx.push_bytes(s.as_bytes(), poll * f64::from(k));
        }
        assert_eq!(n, 10, "poll every {poll} s");
    }
}

#[test]
fn a_poor_first_fix_does_not_hold_out_against_good_ones() {
    // 3 satellites and HDOP 10, then good fixes (9 satellites, HDOP 1) some distance away.
    for distance in [150.0, 400.0, 880.0, 2500.0] {
        let mut rx = receiver();
        let mut t = 11_000.0;
        let mut epoch = |rx: &mut GpsReceiver, y: f64, sats: u8, hdop: f64| {
            t += 1.0;
            let s = rmc(t, 0.0, y, 0.0, None) + &gga(t, 0.0, y, sats, hdop);
            rx.push_bytes(s.as_bytes(), t)
        };
        epoch(&mut rx, 0.0, 3, 9.97);
        epoch(&mut rx, 0.5, 3, 9.97);
        let poor = rx
            .latest_fix()
            .expect("the poor fix is used while nothing better");
        assert_eq!(poor.satellites, 3);
        for _ in 0..3 {
            assert_eq!(epoch(&mut rx, distance, 9, 1.0), 1, "{distance} m");
        }
        assert_eq!(rx.stats().jumps, 0, "{distance} m");
        // The good reference then holds against a poor fix far from it.
        assert_eq!(epoch(&mut rx, -2.0 * distance, 3, 9.97), 0, "{distance} m");
        assert_eq!(rx.stats().jumps, 1);
    }
}

#[test]
fn a_good_reference_still_refuses_a_good_fix_that_jumped() {
    let mut d = JumpDetector::new(15.0, 5);
    let mut rx = receiver();
    let mut t = 20_000.0;
    for y in [0.0, 0.2, 0.4, 40.0, 0.6] {
        t += 0.2;
        let s = rmc(t, 0.0, y, 0.0, None) + &gga(t, 0.0, y, 9, 0.9);
        rx.push_bytes(s.as_bytes(), t);
    }
    assert_eq!(rx.stats().jumps, 1);
    assert!(JumpDetector::distance(ORIGIN, ORIGIN) < 1e-9);
    // A bare detector keeps its old behaviour for fixes of unknown accuracy.
    let f = rx.latest_fix().unwrap();
    assert_eq!(d.check(&f), drivers::hw::gps::JumpVerdict::Accepted);
}

/// A UBX frame of `len` payload bytes that holds a valid NMEA sentence, as NAV-SIG's binary
/// may hold `$` and text-like bytes.
fn long_frame_with_text(len: usize) -> Vec<u8> {
    let zda = nmea::with_checksum("$GPZDA,010203.00,16,09,2002,00,00");
    let mut payload = vec![0u8; len];
    payload[100..100 + zda.len()].copy_from_slice(zda.as_bytes());
    UbxFrame::new(0x01, 0x43, payload)
        .encode()
        .expect("a payload within u16 encodes")
}

#[test]
fn long_ubx_frames_are_taken_whole_never_scanned_as_text() {
    for len in [1_025, 1_224, 1_928, 4_000, ubx::MAX_PAYLOAD] {
        let mut bytes = long_frame_with_text(len);
        let real = nmea::with_checksum("$GPZDA,082710.00,16,09,2002,00,00");
        bytes.extend_from_slice(real.as_bytes());
        let p = GpsStream::new().push_all(&bytes);
        assert_eq!(p.len(), 2, "{len}: {p:?}");
        assert!(matches!(&p[0], GpsPacket::Ubx(Ok(f)) if f.payload.len() == len));
        let GpsPacket::Nmea(Ok(Sentence::Zda(z))) = &p[1] else {
            panic!("{len}: {:?}", p[1])
        };
        assert_eq!(
            z.time.unwrap().hour,
            8,
            "{len}: the phantom sentence was read"
        );
    }
}

#[test]
fn after_a_ubx_checksum_failure_the_bytes_are_scanned_again() {
    // A false sync (binary data holding 0xB5 0x62) announcing lengths that swallow real
    // sentences and frames: all of them are found again.
    let ack = UbxFrame::new(ubx::CLASS_ACK, ubx::ID_ACK_ACK, vec![0x06, 0x01])
        .encode()
        .unwrap();
    let zda = nmea::with_checksum("$GPZDA,082710.00,16,09,2002,00,00");
    for len in [10u16, 60, 200, 9000] {
        let mut bytes = vec![0xB5, 0x62, 0x01, 0x07];
        bytes.extend_from_slice(&len.to_le_bytes());
        bytes.extend_from_slice(zda.as_bytes());
        bytes.extend_from_slice(&ack);
        bytes.extend(std::iter::repeat_n(b' ', 300));
        let p = GpsStream::new().push_all(&bytes);
        let zdas = p
            .iter()
            .filter(|p| matches!(p, GpsPacket::Nmea(Ok(Sentence::Zda(_)))))
            .count();
        let acks = p
            .iter()
            .filter(|p| matches!(p, GpsPacket::Ubx(Ok(f)) if f.ack().is_some()))
            .count();
        assert_eq!((zdas, acks), (1, 1), "{len}: {p:?}");
        assert!(matches!(
            p[0],
            GpsPacket::Ubx(Err(UbxError::BadChecksum | UbxError::TooLong(_)))
        ));
    }
}

#[test]
fn impossible_motion_and_positions_are_refused() {
    for bad in [
        "$GNRMC,101530.00,A,5053.526,N,00123.688,W,-1.0,45.0,140624,,,A",
        "$GNRMC,101530.00,A,5053.526,N,00123.688,W,1e300,45.0,140624,,,A",
        "$GNRMC,101530.00,A,5053.526,N,00123.688,W,1.0,400.0,140624,,,A",
        "$GNRMC,101530.00,A,5053.526,N,00123.688,W,1.0,-5.0,140624,,,A",
        "$GNVTG,45.0,T,,M,-0.5,N,0.9,K,A",
        "$GNVTG,45.0,T,,M,2000,N,0.9,K,A",
        "$GNVTG,45.0,T,,M,0.5,N,-0.9,K,A",
        "$GNGGA,101530.00,-053.526,N,00123.688,W,1,09,0.95,12.3,M,47.1,M,,",
        "$GNGGA,101530.00,5053.526,N,18123.688,W,1,09,0.95,12.3,M,47.1,M,,",
        "$GNGGA,101530.00,5053.526,N,00123.688,W,1,09,-1.0,12.3,M,47.1,M,,",
    ] {
        let r = nmea::parse_sentence(nmea::with_checksum(bad).as_bytes());
        assert!(matches!(r, Err(NmeaError::BadField { .. })), "{bad}: {r:?}");
    }
}

#[test]
fn a_start_followed_by_endless_returns_stays_bounded() {
    for filler in [b'\r', b'A', b','] {
        let mut st = GpsStream::new();
        let mut packets = Vec::new();
        st.push(b'$', &mut packets);
        for _ in 0..100_000 {
            st.push(filler, &mut packets);
            assert!(st.buffered() <= nmea::MAX_SENTENCE_LEN + 1);
        }
    }
}

#[test]
fn proprietary_sentences_are_unsupported_not_malformed() {
    let mut rx = receiver();
    let mut s = String::new();
    for p in [
        "$PUBX,00,081350.00,4717.113210,N,00833.915187,E,546.589,G3,2.1,2.0,0.007,77.52,0.007,,0.92,1.19,0.77,9,0,0",
        "$PMTK001,604,3",
        "$PUNI,1,2,3",
        "$SNRSTAT,1,2,3",
        "$GYOACC,1,2,3",
    ] {
        s += &nmea::with_checksum(p);
    }
    s += "$$GYOACC,1*00\r\n";
    rx.push_bytes(s.as_bytes(), 0.0);
    let st = rx.stats();
    assert_eq!((st.malformed, st.checksum_errors), (0, 1), "{st:?}");
    assert_eq!(st.unsupported, 5, "{st:?}");
    assert!(matches!(
        nmea::parse_sentence(nmea::with_checksum("$PMTK001,604,3").as_bytes()),
        Ok(Sentence::Unsupported { address }) if address == "PMTK001"
    ));
    // Garbage in the address is still malformed.
    assert_eq!(
        nmea::parse_sentence(nmea::with_checksum("$gp,1").as_bytes()),
        Err(NmeaError::BadAddress)
    );
}

/// A NAV-PVT payload (92 bytes).
#[allow(clippy::too_many_arguments)]
fn nav_pvt(
    (hour, minute, second): (u8, u8, u8),
    fix_type: u8,
    sats: u8,
    (lat, lon): (f64, f64),
    h_acc_mm: u32,
    speed_mm_s: i32,
    head: f64,
    head_acc_deg: f64,
) -> Vec<u8> {
    let mut p = vec![0u8; 92];
    p[4..6].copy_from_slice(&2024u16.to_le_bytes());
    p[6] = 6;
    p[7] = 14;
    p[8] = hour;
    p[9] = minute;
    p[10] = second;
    p[11] = 0x07;
    p[20] = fix_type;
    p[21] = 0x01;
    p[23] = sats;
    p[24..28].copy_from_slice(&((lon * 1e7).round() as i32).to_le_bytes());
    p[28..32].copy_from_slice(&((lat * 1e7).round() as i32).to_le_bytes());
    p[40..44].copy_from_slice(&h_acc_mm.to_le_bytes());
    p[60..64].copy_from_slice(&speed_mm_s.to_le_bytes());
    p[64..68].copy_from_slice(&((head * 1e5).round() as i32).to_le_bytes());
    p[72..76].copy_from_slice(&((head_acc_deg * 1e5).round() as u32).to_le_bytes());
    UbxFrame::new(ubx::CLASS_NAV, ubx::ID_NAV_PVT, p)
        .encode()
        .expect("a 92-byte payload encodes")
}

#[test]
fn a_ubx_only_receiver_gives_fixes_from_nav_pvt() {
    let mut rx = receiver();
    let mut fixes = Vec::new();
    for k in 0..5u8 {
        let lat = ORIGIN.0 + f64::from(k) * 1e-6;
        let b = nav_pvt(
            (10, 15, 30 + k),
            3,
            11,
            (lat, ORIGIN.1),
            1_500,
            1_200,
            45.0,
            2.0,
        );
        fixes.extend(fixes_of(&mut rx, &b, f64::from(k)));
    }
    assert_eq!(fixes.len(), 5);
    let f = fixes[4];
    assert_eq!((f.quality, f.satellites), (FixQuality::Fix3d, 11));
    assert!((f.lat - (ORIGIN.0 + 4e-6)).abs() < 1e-9);
    assert!((f.speed_over_ground - 1.2).abs() < 1e-9);
    assert!((f.course_over_ground.unwrap() - 45.0).abs() < 1e-9);
    let s = rx.latest_solution().unwrap();
    assert_eq!(s.accuracy_m, Some(1.5));
    assert_eq!(s.utc.unwrap().second, 34.0);
    // Its silence timer runs on UBX frames too.
    assert_eq!(rx.last_sentence_time(), Some(4.0));
    // A course the receiver does not know (headAcc 180 deg) is unknown; no fix, no position.
    let b = nav_pvt((10, 15, 40), 3, 11, ORIGIN, 1_500, 50, 0.0, 180.0);
    assert_eq!(fixes_of(&mut rx, &b, 5.0)[0].course_over_ground, None);
    let b = nav_pvt((10, 15, 41), 0, 0, (0.0, 0.0), 0, 0, 0.0, 180.0);
    let f = fixes_of(&mut rx, &b, 6.0)[0];
    assert_eq!(f.quality, FixQuality::NoFix);
    // Impossible values are refused.
    let before = rx.stats().ubx_errors;
    for b in [
        nav_pvt((10, 15, 42), 3, 11, ORIGIN, 1_500, -5, 0.0, 1.0),
        nav_pvt((10, 15, 42), 3, 11, (95.0, 0.0), 1_500, 5, 0.0, 1.0),
        nav_pvt((10, 15, 42), 3, 11, ORIGIN, 1_500, 600_000, 0.0, 1.0),
    ] {
        assert!(fixes_of(&mut rx, &b, 7.0).is_empty());
    }
    assert_eq!(rx.stats().ubx_errors, before + 3);
}

#[test]
fn nav_pvt_is_primary_and_nmea_the_fallback() {
    let mut rx = receiver();
    let far = nmea_position(3.0, 0.0);
    let nmea_epoch = |t: &str| {
        nmea::with_checksum(&format!("$GNRMC,{t},A,{far},0.1,,140624,,,A"))
            + &nmea::with_checksum(&format!("$GNGGA,{t},{far},1,09,0.90,1,M,1,M,,"))
    };
    for k in 0..4u8 {
        let now = f64::from(k);
        rx.push_bytes(&nav_pvt((10, 0, k), 3, 12, ORIGIN, 800, 0, 0.0, 180.0), now);
        rx.push_bytes(nmea_epoch(&format!("1000{k:02}.00")).as_bytes(), now + 0.05);
        let s = rx.latest_solution().unwrap();
        assert_eq!(s.source, drivers::hw::gps::SolutionSource::NavPvt, "{k}");
    }
    // NAV-PVT stops: NMEA takes over once it is older than the hold.
    let now = 3.0 + GpsReceiver::PVT_HOLD_S + 0.5;
    let mut n = 0;
    for k in 0..3u8 {
        n += rx.push_bytes(
            nmea_epoch(&format!("1001{k:02}.00")).as_bytes(),
            now + f64::from(k),
        );
    }
    assert!(n >= 2, "{n}");
    let s = rx.latest_solution().unwrap();
    assert_eq!(s.source, drivers::hw::gps::SolutionSource::Nmea);
}

#[test]
fn the_configuration_sets_the_port_then_asks_for_nav_pvt() {
    for port in [
        UbxPort::Ddc { address: 0x42 },
        UbxPort::Uart { baud: 38_400 },
    ] {
        let cfg = ubx::black_python_config(200, port);
        let prt = &cfg[0];
        assert_eq!((prt.class, prt.id, prt.payload.len()), (0x06, 0x00, 20));
        let (id, mode, baud) = match port {
            UbxPort::Ddc { address } => (0, u32::from(address) << 1, 0),
            UbxPort::Uart { baud } => (1, 0x8C0, baud),
        };
        assert_eq!(prt.payload[0], id);
        assert_eq!(prt.payload[4..8], mode.to_le_bytes());
        assert_eq!(prt.payload[8..12], baud.to_le_bytes());
        // UBX and NMEA, in and out.
        assert_eq!(prt.payload[12..16], [3, 0, 3, 0]);
        assert!(
            cfg.iter()
                .any(|f| f.id == ubx::ID_CFG_MSG && f.payload == [0x01, 0x07, 1])
        );
    }
}

#[test]
fn a_late_cfg_ack_does_not_complete_the_next_step() {
    let mut rx = receiver();
    rx.start_configuration().unwrap();
    let ack = |f: &UbxFrame| {
        UbxFrame::new(ubx::CLASS_ACK, ubx::ID_ACK_ACK, vec![f.class, f.id])
            .encode()
            .unwrap()
    };
    // The port, acknowledged at once.
    let prt = UbxFrame::decode(&rx.poll_transmit(0.0).unwrap()).unwrap();
    rx.push_bytes(&ack(&prt), 0.1);
    // The first CFG-MSG is acknowledged late: it was resent meanwhile.
    let m1 = rx.poll_transmit(0.2).unwrap();
    assert_eq!(rx.poll_transmit(1.2).unwrap(), m1);
    let m1f = UbxFrame::decode(&m1).unwrap();
    rx.push_bytes(&ack(&m1f), 1.25); // the first copy's ACK
    let m2 = rx.poll_transmit(1.3).unwrap();
    assert_ne!(m2, m1);
    rx.push_bytes(&ack(&m1f), 1.35); // the second copy's ACK: not m2's
    assert!(rx.poll_transmit(1.4).is_none(), "m2 taken as acknowledged");
    rx.push_bytes(&ack(&UbxFrame::decode(&m2).unwrap()), 1.5);
    let m3 = rx.poll_transmit(1.6).unwrap();
    assert_ne!(m3, m2);
    assert_eq!(rx.configuration(), Some(HandshakeState::Running));
}
