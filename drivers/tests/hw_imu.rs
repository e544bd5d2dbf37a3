//! The Xsens Xbus protocol on recorded byte streams: framing and checksums, extended length,
//! resynchronisation through garbage, MTData2 packets and the heading convention, and the
//! configuration messages.

use drivers::hw::xbus::{
    self, CoordinateFrame, MtData2, Orientation, XbusError, XbusFrame, XbusMessage, XbusStream,
    data_id, mid,
};

const GOOD: &[u8] = include_bytes!("data/xbus_good.bin");
const CORRUPT: &[u8] = include_bytes!("data/xbus_corrupt.bin");

fn close(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol
}

#[test]
fn config_messages_encode_as_the_manual_shows() {
    assert_eq!(
        xbus::go_to_config().encode().unwrap(),
        [0xFA, 0xFF, 0x30, 0x00, 0xD1]
    );
    assert_eq!(
        xbus::go_to_measurement().encode().unwrap(),
        [0xFA, 0xFF, 0x10, 0x00, 0xF1]
    );
    let soc = xbus::set_output_configuration(&[(0x2030, 100), (0x8020, 100)])
        .encode()
        .unwrap();
    assert_eq!(
        soc,
        [
            0xFA, 0xFF, 0xC0, 0x08, 0x20, 0x30, 0x00, 0x64, 0x80, 0x20, 0x00, 0x64, 0x81
        ]
    );
    // Every frame's bytes after the preamble sum to 0 mod 256.
    for (f, _) in xbus::configuration_sequence(20) {
        let b = f.encode().unwrap();
        assert_eq!(b[1..].iter().fold(0u8, |a, &x| a.wrapping_add(x)), 0);
    }
    let seq: Vec<u8> = xbus::configuration_sequence(20)
        .iter()
        .map(|(_, ack)| *ack)
        .collect();
    assert_eq!(seq, vec![0x31, 0xC1, 0x11]);
}

#[test]
fn extended_length_round_trip() {
    let f = XbusFrame::new(mid::MT_DATA2, (0..300u16).map(|i| i as u8).collect());
    let b = f.encode().unwrap();
    assert_eq!(&b[..6], &[0xFA, 0xFF, 0x36, 0xFF, 0x01, 0x2C]);
    assert_eq!(b.len(), 300 + 7);
    assert_eq!(XbusFrame::decode(&b).unwrap(), f);
    let mut s = XbusStream::new();
    let (a, c) = b.split_at(100);
    assert!(s.push(a).is_empty());
    assert_eq!(s.push(c), vec![Ok(f)]);
    assert_eq!(
        XbusFrame::new(0x36, vec![0; 3000]).encode(),
        Err(XbusError::TooLong(3000))
    );
}

#[test]
fn decode_refuses_bad_frames() {
    assert_eq!(
        XbusFrame::decode(&[0xFA, 0xFF, 0x30, 0x00, 0xD2]),
        Err(XbusError::BadChecksum)
    );
    assert_eq!(
        XbusFrame::decode(&[0xFA, 0xFF, 0x36, 0x05, 0x00]),
        Err(XbusError::Truncated)
    );
    assert_eq!(
        XbusFrame::decode(&[0xFF, 0x30, 0x00, 0xD1]),
        Err(XbusError::NoPreamble)
    );
}

#[test]
fn recorded_stream_gives_headings_in_compass_convention() {
    let mut s = XbusStream::new();
    let mut readings = Vec::new();
    for (k, chunk) in GOOD.chunks(13).enumerate() {
        for f in s.push(chunk) {
            let f = f.unwrap();
            let XbusMessage::MtData2(d) = XbusMessage::from_frame(&f).unwrap() else {
                panic!("not MTData2")
            };
            assert_eq!(d.packet_counter, Some(100 + readings.len() as u16));
            readings.push(d.to_reading(k as f64 * 0.05).unwrap());
        }
    }
    assert_eq!(readings.len(), 10);
    assert_eq!(s.garbage_bytes(), 0);
    // ENU yaw 30 deg (30 deg counter-clockwise from east) is compass heading 60.
    assert!(close(readings[0].heading, 60.0, 1e-4));
    assert!(close(readings[9].heading, 69.0, 1e-4));
    // Gyro z -20 deg/s (z up, so clockwise): +20 deg/s to starboard.
    assert!(close(readings[0].rate_of_turn, 20.0, 1e-4));
    // Roll -5: port side down.
    assert!(close(readings[0].roll, -5.0, 1e-5));
}

#[test]
fn recorded_corrupt_stream_resynchronises() {
    let mut s = XbusStream::new();
    let out = s.push(CORRUPT);
    let good: Vec<_> = out.iter().filter_map(|r| r.as_ref().ok()).collect();
    let bad = out.iter().filter(|r| r.is_err()).count();
    // 10 frames: number 3 has a corrupted byte, number 6 was cut short (its remains are
    // skipped when the next frame fails to check out), the rest survive.
    assert_eq!(good.len(), 8, "{out:?}");
    assert!(bad >= 1);
    assert!(s.garbage_bytes() > 0);
    let counters: Vec<u16> = good
        .iter()
        .map(|f| match XbusMessage::from_frame(f).unwrap() {
            XbusMessage::MtData2(d) => d.packet_counter.unwrap(),
            m => panic!("{m:?}"),
        })
        .collect();
    assert_eq!(counters, vec![100, 101, 102, 104, 105, 107, 108, 109]);
}

fn packet(id: u16, data: &[u8]) -> Vec<u8> {
    let mut v = id.to_be_bytes().to_vec();
    v.push(data.len() as u8);
    v.extend_from_slice(data);
    v
}

fn f32s(v: &[f32]) -> Vec<u8> {
    v.iter().flat_map(|x| x.to_be_bytes()).collect()
}

#[test]
fn quaternion_and_other_frames_and_formats() {
    // A quaternion for ENU yaw 90 deg (facing north): heading 0.
    let h = std::f32::consts::FRAC_PI_4;
    let mut data = packet(data_id::QUATERNION, &f32s(&[h.cos(), 0.0, 0.0, h.sin()]));
    data.extend(packet(data_id::RATE_OF_TURN, &f32s(&[0.0, 0.0, 0.1])));
    let d = MtData2::parse(&data).unwrap();
    let r = d.to_reading(1.0).unwrap();
    assert!(
        r.heading < 1e-4 || r.heading > 360.0 - 1e-4,
        "{}",
        r.heading
    );
    assert!(close(r.rate_of_turn, -0.1f64.to_degrees(), 1e-4));

    // NED Euler (0x2034), float64 (format 3): yaw is the heading; gyro z down is clockwise.
    let mut data = packet(
        data_id::EULER_ANGLES | 0x4 | 0x3,
        &[2.0f64, 0.0, 250.0]
            .iter()
            .flat_map(|x| x.to_be_bytes())
            .collect::<Vec<u8>>(),
    );
    data.extend(packet(data_id::RATE_OF_TURN | 0x4, &f32s(&[0.0, 0.0, 0.1])));
    let r = MtData2::parse(&data).unwrap().to_reading(0.0).unwrap();
    assert!(close(r.heading, 250.0, 1e-9));
    assert!(close(r.rate_of_turn, 0.1f64.to_degrees(), 1e-4));
    assert!(close(r.roll, 2.0, 1e-9));

    // Fixed point 12.20: 1.5 is 0x00180000.
    let mut data = packet(
        data_id::EULER_ANGLES | 0x1,
        &[0x0018_0000i32, 0, 0x0300_0000]
            .iter()
            .flat_map(|x| x.to_be_bytes())
            .collect::<Vec<u8>>(),
    );
    data.extend(packet(data_id::RATE_OF_TURN, &f32s(&[0.0, 0.0, 0.0])));
    let d = MtData2::parse(&data).unwrap();
    let Some(Orientation::Euler { roll, yaw, .. }) = d.euler else {
        panic!()
    };
    assert!(close(roll, 1.5, 1e-9) && close(yaw, 48.0, 1e-9));

    // Orientation without rate of turn is no reading; unknown packets are skipped.
    let mut data = packet(0x4020, &f32s(&[0.0, 0.0, 9.81]));
    data.extend(packet(data_id::EULER_ANGLES, &f32s(&[0.0, 0.0, 0.0])));
    assert!(MtData2::parse(&data).unwrap().to_reading(0.0).is_none());

    // A packet whose size does not match, or that runs past the end.
    assert!(matches!(
        MtData2::parse(&packet(data_id::EULER_ANGLES, &[0; 8])),
        Err(XbusError::PacketSize { .. })
    ));
    let mut trunc = packet(data_id::EULER_ANGLES, &[0; 12]);
    trunc.truncate(10);
    assert_eq!(
        MtData2::parse(&trunc),
        Err(XbusError::PacketTruncated(data_id::EULER_ANGLES))
    );

    // Acks, errors and wake-ups are told apart.
    let ack = XbusFrame::new(mid::GO_TO_CONFIG_ACK, vec![]);
    assert_eq!(
        XbusMessage::from_frame(&ack).unwrap(),
        XbusMessage::Ack(0x31)
    );
    let err = XbusFrame::new(mid::ERROR, vec![0x04]);
    assert_eq!(
        XbusMessage::from_frame(&err).unwrap(),
        XbusMessage::Error(4)
    );
    let wake = XbusFrame::new(mid::WAKE_UP, vec![]);
    assert_eq!(XbusMessage::from_frame(&wake).unwrap(), XbusMessage::WakeUp);
}

#[test]
fn heading_conversions() {
    let enu = CoordinateFrame::Enu;
    assert_eq!(enu.heading_of_yaw(90.0), 0.0); // north
    assert_eq!(enu.heading_of_yaw(0.0), 90.0); // east
    assert_eq!(enu.heading_of_yaw(180.0), 270.0); // west
    assert_eq!(enu.heading_of_yaw(-90.0), 180.0); // south
    assert_eq!(enu.heading_of_yaw(135.0), 315.0); // north-west
    assert_eq!(CoordinateFrame::Nwu.heading_of_yaw(90.0), 270.0);
    assert_eq!(CoordinateFrame::Ned.heading_of_yaw(-10.0), 350.0);
}

#[test]
fn free_acceleration_and_pitch_decode_byte_for_byte() {
    // Euler ENU float32 roll 0, pitch -4 (bow up 4 deg: y points left), yaw 90; rate of turn
    // 0; free acceleration ENU float32 (0x4030) x 0.5, y 0, z 1.25 m/s2 (up). Spelled out
    // byte by byte as the MTi sends them.
    let data: Vec<u8> = vec![
        0x20, 0x30, 0x0C, // Euler angles, 12 bytes
        0x00, 0x00, 0x00, 0x00, // roll 0.0
        0xC0, 0x80, 0x00, 0x00, // pitch -4.0
        0x42, 0xB4, 0x00, 0x00, // yaw 90.0
        0x80, 0x20, 0x0C, // rate of turn, 12 bytes
        0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, //
        0x40, 0x30, 0x0C, // free acceleration, 12 bytes
        0x3F, 0x00, 0x00, 0x00, // x 0.5
        0x00, 0x00, 0x00, 0x00, // y 0.0
        0x3F, 0xA0, 0x00, 0x00, // z 1.25
    ];
    let d = MtData2::parse(&data).unwrap();
    assert_eq!(
        d.free_acceleration,
        Some(([0.5, 0.0, 1.25], CoordinateFrame::Enu))
    );
    let r = d.to_reading(2.0).unwrap();
    assert!(close(r.heading, 0.0, 1e-9), "{r:?}");
    assert!(close(r.pitch, 4.0, 1e-9), "{r:?}");
    assert_eq!(r.heave_acceleration, Some(1.25));

    // NED (0x4034): z is down, so z -1.25 is 1.25 up; NED's pitch is bow-up positive.
    let mut data = packet(data_id::EULER_ANGLES | 0x4, &f32s(&[0.0, 4.0, 0.0]));
    data.extend(packet(data_id::RATE_OF_TURN | 0x4, &f32s(&[0.0, 0.0, 0.0])));
    data.extend([0x40, 0x34, 0x0C]);
    data.extend(f32s(&[0.0, 0.0, -1.25]));
    let r = MtData2::parse(&data).unwrap().to_reading(0.0).unwrap();
    assert!(close(r.pitch, 4.0, 1e-9), "{r:?}");
    assert_eq!(r.heave_acceleration, Some(1.25));

    // Float64 free acceleration (0x4033), NWU: z up.
    let mut data = packet(data_id::EULER_ANGLES, &f32s(&[0.0, 0.0, 0.0]));
    data.extend(packet(data_id::RATE_OF_TURN, &f32s(&[0.0, 0.0, 0.0])));
    data.extend(packet(
        data_id::FREE_ACCELERATION | 0x8 | 0x3,
        &[0.0f64, 0.0, -0.75]
            .iter()
            .flat_map(|x| x.to_be_bytes())
            .collect::<Vec<u8>>(),
    ));
    let r = MtData2::parse(&data).unwrap().to_reading(0.0).unwrap();
    assert_eq!(r.heave_acceleration, Some(-0.75));

    // Without the item the heave is unknown, not zero; a short item is refused.
    let mut data = packet(data_id::EULER_ANGLES, &f32s(&[0.0, 0.0, 0.0]));
    data.extend(packet(data_id::RATE_OF_TURN, &f32s(&[0.0, 0.0, 0.0])));
    let r = MtData2::parse(&data).unwrap().to_reading(0.0).unwrap();
    assert_eq!(r.heave_acceleration, None);
    assert!(matches!(
        MtData2::parse(&packet(data_id::FREE_ACCELERATION, &[0; 8])),
        Err(XbusError::PacketSize { .. })
    ));
}

#[test]
fn windward_asks_for_the_free_acceleration() {
    assert!(
        xbus::windward_outputs(20).contains(&(data_id::FREE_ACCELERATION, 20)),
        "{:?}",
        xbus::windward_outputs(20)
    );
}
