//! The GPS pipeline on recorded byte streams: NMEA parsing and checksums, stream assembly
//! through garbage, fixes, position jumps, UBX frames and the configuration handshake, and
//! the I2C DDC transport against embedded-hal-mock.

use drivers::FixQuality;
use drivers::GpsFix;
use drivers::hw::gps::{
    FixAssembler, GpsPacket, GpsReceiver, GpsReceiverSettings, GpsStream, JumpDetector,
    JumpVerdict, UbloxDdc,
};
use drivers::hw::handshake::HandshakeState;
use drivers::hw::nmea::{self, NmeaError, Sentence};
use drivers::hw::ubx::{self, Ack, UbxError, UbxFrame};
use embedded_hal_mock::eh1::i2c::{Mock as I2cMock, Transaction as I2cT};
use sailing::geo::{LatLon, LocalFrame, Point};

const GOOD: &[u8] = include_bytes!("data/nmea_good.nmea");
const CORRUPT: &[u8] = include_bytes!("data/nmea_corrupt.bin");

fn close(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol
}

#[test]
fn parses_gga_fields() {
    let s = nmea::parse_sentence(
        b"$GNGGA,101530.00,5053.52600,N,00123.68800,W,1,09,0.95,12.3,M,47.1,M,,*65\r\n",
    )
    .unwrap();
    let Sentence::Gga(g) = s else {
        panic!("not GGA: {s:?}")
    };
    let t = g.time.unwrap();
    assert_eq!((t.hour, t.minute), (10, 15));
    assert!(close(t.second, 30.0, 1e-9));
    let (lat, lon) = g.position.unwrap();
    assert!(close(lat, 50.0 + 53.526 / 60.0, 1e-9));
    assert!(close(lon, -(1.0 + 23.688 / 60.0), 1e-9));
    assert_eq!(g.quality, 1);
    assert_eq!(g.satellites, Some(9));
    assert_eq!(g.hdop, Some(0.95));
    assert_eq!(g.altitude, Some(12.3));
}

#[test]
fn parses_vtg_rmc_zda() {
    let vtg = nmea::with_checksum("$GPVTG,77.52,T,,M,0.004,N,0.008,K,A");
    let Sentence::Vtg(v) = nmea::parse_sentence(vtg.as_bytes()).unwrap() else {
        panic!()
    };
    assert_eq!(v.course_true, Some(77.52));
    assert_eq!(v.speed_knots, Some(0.004));
    assert_eq!(v.mode, Some('A'));

    let rmc =
        nmea::with_checksum("$GPRMC,083559.00,A,4717.11437,N,00833.91522,E,0.004,77.52,091202,,,A");
    let Sentence::Rmc(r) = nmea::parse_sentence(rmc.as_bytes()).unwrap() else {
        panic!()
    };
    assert!(r.valid);
    let d = r.date.unwrap();
    assert_eq!((d.year, d.month, d.day), (2002, 12, 9));
    assert!(close(r.position.unwrap().1, 8.0 + 33.91522 / 60.0, 1e-9));

    let zda = nmea::with_checksum("$GPZDA,082710.00,16,09,2002,00,00");
    let Sentence::Zda(z) = nmea::parse_sentence(zda.as_bytes()).unwrap() else {
        panic!()
    };
    let d = z.date.unwrap();
    assert_eq!((d.year, d.month, d.day), (2002, 9, 16));

    // An RMC without a fix (status V, empty fields) parses, invalid.
    let rmc = nmea::with_checksum("$GPRMC,235316.000,V,,,,,,,,,,N");
    let Sentence::Rmc(r) = nmea::parse_sentence(rmc.as_bytes()).unwrap() else {
        panic!()
    };
    assert!(!r.valid && r.position.is_none());
}

#[test]
fn other_kinds_pass_and_bad_ones_are_refused() {
    let gsv =
        nmea::with_checksum("$GPGSV,3,1,11,03,03,111,00,04,15,270,00,06,01,010,00,13,06,292,00");
    assert_eq!(
        nmea::parse_sentence(gsv.as_bytes()).unwrap(),
        Sentence::Other { kind: "GSV".into() }
    );
    // Checksum mismatch.
    let s = b"$GNGGA,101530.00,5053.52600,N,00123.68800,W,1,09,0.95,12.3,M,47.1,M,,*66";
    assert_eq!(
        nmea::parse_sentence(s),
        Err(NmeaError::BadChecksum {
            stated: 0x66,
            computed: 0x65
        })
    );
    // No checksum, no '$', a malformed latitude (checksum right), a bad hemisphere.
    assert_eq!(
        nmea::parse_sentence(b"$GPZDA,082710.00,16,09,2002,00,00"),
        Err(NmeaError::NoChecksum)
    );
    assert_eq!(nmea::parse_sentence(b"GPZDA*00"), Err(NmeaError::NoStart));
    let bad_lat =
        nmea::with_checksum("$GPGGA,101530.00,50x3.5,N,00123.688,W,1,09,0.95,12.3,M,,M,,");
    assert_eq!(
        nmea::parse_sentence(bad_lat.as_bytes()),
        Err(NmeaError::BadField {
            sentence: "GGA",
            field: 2
        })
    );
    let bad_h = nmea::with_checksum("$GPGGA,101530.00,5053.5,Q,00123.688,W,1,09,0.95,12.3,M,,M,,");
    assert!(matches!(
        nmea::parse_sentence(bad_h.as_bytes()),
        Err(NmeaError::BadField { field: 3, .. })
    ));
    let bad_time = nmea::with_checksum("$GPZDA,256010.00,16,09,2002,00,00");
    assert!(nmea::parse_sentence(bad_time.as_bytes()).is_err());
}

#[test]
fn recorded_good_stream_gives_every_fix() {
    let mut rx = GpsReceiver::new(GpsReceiverSettings::default());
    let mut fixes = Vec::new();
    // Fed in irregular chunks as the I2C reads would deliver it, 5 epochs per second.
    for (k, chunk) in GOOD.chunks(37).enumerate() {
        if rx.push_bytes(chunk, k as f64 * 0.05) > 0 {
            fixes.push(rx.latest_fix().unwrap());
        }
    }
    let st = rx.stats();
    assert_eq!(st.sentences, 100);
    assert_eq!(st.checksum_errors + st.malformed + st.garbage_bytes, 0);
    // One per epoch (RMC, VTG, GGA, ZDA of one UTC time).
    assert_eq!(fixes.len(), 25);
    let last = fixes.last().unwrap();
    assert_eq!(last.quality, FixQuality::Fix3d);
    assert_eq!(last.satellites, 9);
    assert!(close(last.speed_over_ground, 0.75, 0.001));
    assert_eq!(last.course_over_ground, Some(45.0));
    // 24 epochs of 0.2 s at 0.75 m/s north-east: 3.6 m.
    let first = fixes[0];
    let d = JumpDetector::distance((first.lat, first.lon), (last.lat, last.lon));
    assert!(close(d, 3.6, 0.05), "{d}");
    let (date, time) = rx.utc();
    assert_eq!(date.unwrap().year, 2024);
    assert!(time.is_some());
    assert_eq!(rx.stats().jumps, 0);
}

#[test]
fn recorded_corrupt_stream_counts_and_drops_bad_sentences() {
    let mut rx = GpsReceiver::new(GpsReceiverSettings::default());
    let mut accepted = 0;
    for (k, chunk) in CORRUPT.chunks(29).enumerate() {
        accepted += rx.push_bytes(chunk, k as f64 * 0.05);
    }
    let st = rx.stats();
    // 100 sentences: 20 with a flipped bit, 20 with a dropped byte, 10 cut short.
    assert_eq!(st.sentences, 50, "{st:?}");
    assert_eq!(st.checksum_errors, 40, "{st:?}");
    assert_eq!(st.malformed, 10, "{st:?}");
    assert!(st.garbage_bytes > 0);
    // One fix per epoch of which a GGA or an RMC survived.
    let mut times: Vec<String> = CORRUPT
        .split(|&b| b == b'\n')
        .filter_map(|l| match nmea::parse_sentence(l) {
            Ok(Sentence::Gga(g)) => g.time,
            Ok(Sentence::Rmc(r)) => r.time,
            _ => None,
        })
        .map(|t| format!("{:.2}", t.seconds_of_day()))
        .collect();
    times.dedup();
    assert!(times.len() > 10, "{times:?}");
    assert_eq!(accepted, times.len());
}

#[test]
fn stream_resynchronises_on_garbage_and_splits_ubx_from_nmea() {
    let mut st = GpsStream::new();
    let ack = UbxFrame::new(ubx::CLASS_ACK, ubx::ID_ACK_ACK, vec![0x06, 0x08])
        .encode()
        .unwrap();
    let zda = nmea::with_checksum("$GPZDA,082710.00,16,09,2002,00,00");
    let mut bytes = vec![0xFF, 0xFF, 0x00, 0xB5, 0x00];
    bytes.extend_from_slice(b"$GPG\x01");
    bytes.extend_from_slice(&ack);
    bytes.extend_from_slice(zda.as_bytes());
    bytes.extend_from_slice(b"$GPZDA,0827"); // cut short by the next sentence
    bytes.extend_from_slice(zda.as_bytes());
    let packets = st.push_all(&bytes);
    // `$GPG` broken by a control byte before its address ended is garbage, not a sentence.
    assert_eq!(packets.len(), 4, "{packets:?}");
    let GpsPacket::Ubx(Ok(f)) = &packets[0] else {
        panic!("{:?}", packets[0])
    };
    assert_eq!(f.ack(), Some(Ack::Ack((0x06, 0x08))));
    assert!(matches!(packets[1], GpsPacket::Nmea(Ok(Sentence::Zda(_)))));
    assert_eq!(packets[2], GpsPacket::Nmea(Err(NmeaError::NoChecksum)));
    assert!(matches!(packets[3], GpsPacket::Nmea(Ok(Sentence::Zda(_)))));
    assert_eq!(st.garbage_bytes(), 6 + "$GPG".len() as u64);
    // A sentence cut by a control byte after its address is a malformed sentence.
    let p = GpsStream::new().push_all(b"$GPGGA,12\x01");
    assert_eq!(p, vec![GpsPacket::Nmea(Err(NmeaError::NotAscii))]);
    // An endless line without a line feed is cut at the length limit.
    let mut st = GpsStream::new();
    let mut long = b"$GPGGA,".to_vec();
    long.extend(std::iter::repeat_n(b'1', 200));
    let p = st.push_all(&long);
    assert_eq!(p, vec![GpsPacket::Nmea(Err(NmeaError::TooLong))]);
}

#[test]
fn ubx_known_frames() {
    // CFG-RATE 200 ms, 1 cycle, GPS time: the frame every u-blox guide quotes.
    assert_eq!(
        ubx::cfg_rate(200, 1, 1).encode().unwrap(),
        [
            0xB5, 0x62, 0x06, 0x08, 0x06, 0x00, 0xC8, 0x00, 0x01, 0x00, 0x01, 0x00, 0xDE, 0x6A
        ]
    );
    // CFG-MSG: GLL off on the current port.
    assert_eq!(
        ubx::cfg_msg(0xF0, 0x01, 0).encode().unwrap(),
        [
            0xB5, 0x62, 0x06, 0x01, 0x03, 0x00, 0xF0, 0x01, 0x00, 0xFB, 0x11
        ]
    );
    // ACK-ACK of a CFG-MSG, as the receiver sends it.
    let ack =
        UbxFrame::decode(&[0xB5, 0x62, 0x05, 0x01, 0x02, 0x00, 0x06, 0x01, 0x0F, 0x38]).unwrap();
    assert_eq!(ack.ack(), Some(Ack::Ack((0x06, 0x01))));
    let nak =
        UbxFrame::decode(&[0xB5, 0x62, 0x05, 0x00, 0x02, 0x00, 0x06, 0x08, 0x15, 0x3A]).unwrap();
    assert_eq!(nak.ack(), Some(Ack::Nak((0x06, 0x08))));
    assert_eq!(
        UbxFrame::decode(&[0xB5, 0x62, 0x05, 0x01, 0x02, 0x00, 0x06, 0x01, 0x0F, 0x39]),
        Err(UbxError::BadChecksum)
    );
    assert_eq!(
        UbxFrame::decode(&[0xB5, 0x62, 0x05, 0x01, 0x02]),
        Err(UbxError::Truncated)
    );
    assert_eq!(UbxFrame::decode(&[0x24, 0x62]), Err(UbxError::NoSync));
    assert_eq!(
        UbxFrame::decode(&[0xB5, 0x62, 0x05, 0x01, 0xFF, 0xFF, 0, 0]),
        Err(UbxError::TooLong(0xFFFF))
    );
}

#[test]
fn black_python_configuration_enables_four_sentences_and_5hz() {
    let cfg = ubx::black_python_config(200, ubx::UbxPort::Ddc { address: 0x42 });
    let enabled = |class: u8| -> Vec<u8> {
        cfg.iter()
            .filter(|f| f.id == ubx::ID_CFG_MSG && f.payload[0] == class && f.payload[2] == 1)
            .map(|f| f.payload[1])
            .collect()
    };
    assert_eq!(enabled(ubx::CLASS_NMEA), vec![0x00, 0x05, 0x04, 0x08]); // GGA, VTG, RMC, ZDA
    assert_eq!(enabled(ubx::CLASS_NAV), vec![ubx::ID_NAV_PVT]);
    let disabled = cfg
        .iter()
        .filter(|f| f.id == ubx::ID_CFG_MSG && f.payload[2] == 0)
        .count();
    assert_eq!(disabled, 9);
    let rate = cfg.last().unwrap();
    assert_eq!((rate.class, rate.id), (0x06, 0x08));
    assert_eq!(&rate.payload[..2], &200u16.to_le_bytes());
}

fn ack_bytes(class: u8, id: u8, ok: bool) -> Vec<u8> {
    let mid = if ok { ubx::ID_ACK_ACK } else { ubx::ID_ACK_NAK };
    UbxFrame::new(ubx::CLASS_ACK, mid, vec![class, id])
        .encode()
        .expect("a 2-byte payload encodes")
}

#[test]
fn configuration_handshake_waits_for_each_ack_retries_and_fails() {
    let mut rx = GpsReceiver::new(GpsReceiverSettings::default());
    assert_eq!(rx.configuration(), None);
    rx.start_configuration().unwrap();
    let n = ubx::black_python_config(200, GpsReceiverSettings::default().port).len();
    let mut t = 0.0;
    let mut sent = 0;
    while let Some(frame) = rx.poll_transmit(t) {
        sent += 1;
        let f = UbxFrame::decode(&frame).unwrap();
        // Nothing more until this one is acknowledged.
        assert!(rx.poll_transmit(t + 0.1).is_none());
        // The ACK arrives in the middle of NMEA traffic.
        let mut bytes = nmea::with_checksum("$GPZDA,082710.00,16,09,2002,00,00").into_bytes();
        bytes.extend(ack_bytes(f.class, f.id, true));
        rx.push_bytes(&bytes, t + 0.1);
        t += 0.2;
    }
    assert_eq!(sent, n);
    assert_eq!(rx.configuration(), Some(HandshakeState::Done));

    // A receiver that refuses CFG-RATE: retried, then reported.
    let mut rx = GpsReceiver::new(GpsReceiverSettings::default());
    rx.start_configuration().unwrap();
    let mut t = 0.0;
    let mut rate_tries = 0;
    while let Some(frame) = rx.poll_transmit(t) {
        let f = UbxFrame::decode(&frame).unwrap();
        let ok = f.id != ubx::ID_CFG_RATE;
        rate_tries += usize::from(!ok);
        rx.push_bytes(&ack_bytes(f.class, f.id, ok), t);
        t += 0.01;
    }
    assert_eq!(rate_tries, 3);
    assert_eq!(
        rx.configuration(),
        Some(HandshakeState::Failed {
            step: n - 1,
            refused: true
        })
    );

    // A silent receiver: the first message is resent after each timeout, then it fails.
    let mut rx = GpsReceiver::new(GpsReceiverSettings::default());
    rx.start_configuration().unwrap();
    let first = rx.poll_transmit(0.0).unwrap();
    assert!(rx.poll_transmit(0.5).is_none());
    assert_eq!(rx.poll_transmit(1.0).unwrap(), first);
    assert_eq!(rx.poll_transmit(2.0).unwrap(), first);
    assert!(rx.poll_transmit(3.0).is_none());
    assert!(matches!(
        rx.configuration(),
        Some(HandshakeState::Failed {
            step: 0,
            refused: false
        })
    ));
}

fn fix(t: f64, x: f64, y: f64, speed: f64) -> GpsFix {
    let LatLon { lat, lon } = LocalFrame::new(LatLon::new(50.9, -1.4)).to_latlon(Point::new(x, y));
    GpsFix {
        time: t,
        lat,
        lon,
        speed_over_ground: speed,
        course_over_ground: None,
        quality: FixQuality::Fix3d,
        satellites: 9,
    }
}

#[test]
fn jump_detector_flags_jumps_beyond_the_distance_sailed() {
    let mut d = JumpDetector::new(10.0, 3);
    assert_eq!(d.check(&fix(0.0, 0.0, 0.0, 1.0)), JumpVerdict::Accepted);
    // 1 m/s for 1 s, plus 10 m of slack: 10.9 m is fine.
    assert_eq!(d.check(&fix(1.0, 0.0, 10.9, 1.0)), JumpVerdict::Accepted);
    // A 20 m jump in 0.2 s at 1 m/s is not.
    let v = d.check(&fix(1.2, 0.0, 30.9, 1.0));
    let JumpVerdict::Jump { distance, allowed } = v else {
        panic!("{v:?}")
    };
    assert!(close(distance, 20.0, 0.01) && close(allowed, 10.2, 1e-6));
    // The reference stays at the last good fix: the next fix near it is accepted.
    assert_eq!(d.check(&fix(1.4, 0.0, 11.3, 1.0)), JumpVerdict::Accepted);
    // A faster boat is allowed further: 3 m/s for 5 s + 10 m = 25 m.
    assert_eq!(d.check(&fix(6.4, 24.0, 11.3, 3.0)), JumpVerdict::Accepted);
    // No-fix samples are not judged.
    let mut nf = fix(7.0, 500.0, 500.0, 0.0);
    nf.quality = FixQuality::NoFix;
    assert_eq!(d.check(&nf), JumpVerdict::Accepted);
}

#[test]
fn jump_detector_reanchors_after_persistent_jumps() {
    let mut d = JumpDetector::new(10.0, 3);
    d.check(&fix(0.0, 0.0, 0.0, 0.0));
    for k in 1..=3 {
        assert!(matches!(
            d.check(&fix(f64::from(k) * 0.2, 100.0, 0.0, 0.0)),
            JumpVerdict::Jump { .. }
        ));
    }
    assert!(matches!(
        d.check(&fix(0.8, 100.0, 0.0, 0.0)),
        JumpVerdict::Reanchored { .. }
    ));
    assert_eq!(d.check(&fix(1.0, 100.5, 0.0, 0.0)), JumpVerdict::Accepted);
}

#[test]
fn receiver_drops_jumped_fixes() {
    let mut rx = GpsReceiver::new(GpsReceiverSettings {
        jump_threshold: 10.0,
        ..GpsReceiverSettings::default()
    });
    let gga = |t: &str, lat: &str| {
        nmea::with_checksum(&format!(
            "$GNGGA,{t},{lat},N,00123.68800,W,1,09,0.95,12.3,M,47.1,M,,"
        )) + &nmea::with_checksum("$GNVTG,,T,,M,0.0,N,0.0,K,A")
    };
    assert_eq!(
        rx.push_bytes(gga("101530.00", "5053.52600").as_bytes(), 0.0),
        1
    );
    // 0.001' of latitude is 1.85 m: fine. 0.0200' is 37 m in 0.2 s: a jump.
    assert_eq!(
        rx.push_bytes(gga("101530.20", "5053.52700").as_bytes(), 0.2),
        1
    );
    assert_eq!(
        rx.push_bytes(gga("101530.40", "5053.54700").as_bytes(), 0.4),
        0
    );
    assert_eq!(rx.stats().jumps, 1);
    let f = rx.latest_fix().unwrap();
    assert!(close(f.lat, 50.0 + 53.527 / 60.0, 1e-9));
    assert_eq!(f.time, 0.2);
}

fn sentence(b: &str) -> Sentence {
    nmea::parse_sentence(nmea::with_checksum(b).as_bytes()).expect("a valid test sentence")
}

#[test]
fn fix_quality_and_motion_mapping() {
    let mut a = FixAssembler::new();
    let s = sentence;
    // A GGA alone makes no fix until its epoch closes (the receiver's set is not known yet).
    assert!(
        a.push(
            &s("$GPGGA,101530.00,5053.5,N,00123.6,W,1,03,2.0,1,M,,M,,"),
            0.0
        )
        .is_empty()
    );
    // The next epoch's VTG-less GGA closes it: 2D (3 satellites), no speed, no course.
    let f = a.push(
        &s("$GPGGA,101531.00,5053.5,N,00123.6,W,2,08,1.0,1,M,,M,,"),
        1.0,
    );
    let f = f[0].fix;
    assert_eq!((f.quality, f.speed_over_ground), (FixQuality::Fix2d, 0.0));
    assert_eq!(f.course_over_ground, None);
    // Its VTG completes the second epoch: differential, with this epoch's motion.
    let f = a.push(&s("$GPVTG,350.0,T,,M,2.0,N,3.7,K,D"), 1.1)[0];
    assert_eq!(f.fix.quality, FixQuality::Differential);
    assert!(close(f.fix.speed_over_ground, 2.0 * 1852.0 / 3600.0, 1e-9));
    assert_eq!(f.fix.course_over_ground, Some(350.0));
    assert_eq!(f.fix.time, 1.0);
    assert_eq!(f.accuracy_m, Some(5.0));
    let f = f.fix;
    // Lost fix: quality 0 keeps the last position, no speed.
    let lost = a.push(&s("$GPGGA,101532.00,,,,,0,00,99.9,,M,,M,,"), 2.0);
    let lost = a
        .push(&s("$GPVTG,,T,,M,,N,,K,N"), 2.1)
        .into_iter()
        .chain(lost)
        .next()
        .unwrap()
        .fix;
    assert_eq!(lost.quality, FixQuality::NoFix);
    assert_eq!((lost.lat, lost.lon), (f.lat, f.lon));
    assert_eq!(lost.speed_over_ground, 0.0);
    // Dead reckoning (6) is not a measured position.
    a.push(
        &s("$GPGGA,101533.00,5053.5,N,00123.6,W,6,00,99.9,1,M,,M,,"),
        3.0,
    );
    let dr = a.push(&s("$GPVTG,,T,,M,,N,,K,E"), 3.1)[0].fix;
    assert_eq!(dr.quality, FixQuality::NoFix);
}

#[test]
fn ddc_reads_bytes_available_then_the_stream() {
    let zda = nmea::with_checksum("$GPZDA,082710.00,16,09,2002,00,00").into_bytes();
    let n = zda.len() as u16;
    let expectations = [
        I2cT::write_read(0x42, vec![0xFD], n.to_be_bytes().to_vec()),
        I2cT::write_read(0x42, vec![0xFF], zda.clone()),
        // Nothing waiting: no stream read.
        I2cT::write_read(0x42, vec![0xFD], vec![0x00, 0x00]),
        // A bus reading all ones counts as nothing.
        I2cT::write_read(0x42, vec![0xFD], vec![0xFF, 0xFF]),
        // More waiting than the buffer holds: read what fits.
        I2cT::write_read(0x42, vec![0xFD], vec![0x01, 0x00]),
        I2cT::write_read(0x42, vec![0xFF], vec![b'$'; 64]),
        // Configuration is written as raw UBX.
        I2cT::write(0x42, ubx::cfg_rate(200, 1, 0).encode().unwrap()),
    ];
    let mut i2c = I2cMock::new(&expectations);
    let mut ddc = UbloxDdc::new(&mut i2c, 0x42);
    let mut buf = [0u8; 64];
    let got = ddc.read(&mut buf).unwrap();
    assert_eq!(&buf[..got], &zda[..]);
    assert_eq!(ddc.read(&mut buf).unwrap(), 0);
    assert_eq!(ddc.read(&mut buf).unwrap(), 0);
    assert_eq!(ddc.read(&mut buf).unwrap(), 64);
    ddc.write(&ubx::cfg_rate(200, 1, 0).encode().unwrap())
        .unwrap();
    let mut rx = GpsReceiver::new(GpsReceiverSettings::default());
    rx.push_bytes(&zda, 0.0);
    assert_eq!(rx.stats().sentences, 1);
    i2c.done();
}

#[test]
fn ddc_bus_errors_are_returned() {
    use embedded_hal::i2c::ErrorKind;
    let expectations =
        [I2cT::write_read(0x42, vec![0xFD], vec![0, 0]).with_error(ErrorKind::Other)];
    let mut i2c = I2cMock::new(&expectations);
    let mut ddc = UbloxDdc::new(&mut i2c, 0x42);
    assert!(ddc.read(&mut [0u8; 8]).is_err());
    i2c.done();
}
