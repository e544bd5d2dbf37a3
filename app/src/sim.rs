//! `windward sim`: the autopilot on the simulated boat in real time, in this process, with a
//! loopback UDP link to the console (`autopilot::runtime::start_sim`).

use std::path::PathBuf;

use autopilot::runtime::{SimHost, SimHostOptions, start_sim};
use link::LinkAddress;

/// Starts the simulated boat with one `udpin` link on an ephemeral loopback port.
pub async fn start(
    scenario: PathBuf,
    mission: PathBuf,
    config: PathBuf,
    seed: u64,
) -> Result<SimHost, String> {
    start_sim(SimHostOptions {
        scenario,
        mission,
        config,
        seed,
        links: vec!["udpin:127.0.0.1:0".into()],
    })
    .await
}

/// The address the console connects to: udpout to the boat's bound port.
pub fn console_address(host: &SimHost) -> Result<LinkAddress, String> {
    let addr = host
        .udp_addr()
        .ok_or("the simulated boat has no UDP link")?;
    Ok(LinkAddress::UdpOut(addr.to_string()))
}
