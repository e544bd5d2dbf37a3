//! Prints the driver's fixes against gpsd's decoding for every `*.log` (with its `.chk`) in a
//! folder: `cargo run -p drivers --example gpsd_compare -- DIR` (default: the logs shipped in
//! `drivers/tests/data/gpsd`). The test `gpsd_logs.rs` asserts the bounds.
#[path = "../tests/gpsd_compare/mod.rs"]
mod gpsd_compare;

use std::path::PathBuf;

fn main() {
    let dir = std::env::args_os()
        .nth(1)
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/data/gpsd"));
    println!("{}", gpsd_compare::HEADER);
    for log in gpsd_compare::logs_in(&dir) {
        println!("{}", gpsd_compare::row(&gpsd_compare::compare(&log)));
    }
}
