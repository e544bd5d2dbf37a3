//! The console's link quality is the link's own sequence-loss count: the boat's frames lost are
//! counted as the boat's link and pymavlink count them, whatever the gap.

use std::time::Duration;

use app::state::App;
use link::stats::StreamStats;
use link::{FrameParser, Message};

mod common;

/// Today's fault: the console took a gap of more than 128 frames for a restart and counted no
/// loss (quality 100 % after 200 frames lost), while the boat counts every one.
#[test]
fn a_long_gap_is_loss_on_the_console_as_on_the_boat() {
    let hb = Message::decode(0, &[0, 0, 0, 0, 11, 3, 81, 4, 3]).expect("heartbeat");
    let frames: Vec<Vec<u8>> = (0..420u32).map(|i| common::frame(i as u8, &hb)).collect();
    let mut app = App::new(None);
    let mut counted = StreamStats::default();
    let mut parser = FrameParser::new();
    for (i, bytes) in frames.iter().enumerate() {
        if (10..210).contains(&i) || i >= 220 {
            continue;
        }
        for f in parser.parse_all(bytes) {
            let f = f.expect("whole");
            counted.record(f.header.seq);
            app.receive(Duration::from_millis(i as u64 * 20), &f);
        }
    }
    let q = app.link.quality().expect("frames came");
    assert_eq!(Some(q), counted.recent_quality());
    assert!(q < 0.5, "200 of 220 frames lost, quality {q}");
}
