//! `autopilot run --simulate SCENARIO`: the boat's runtime on the simulated boat, its GPS and
//! IMU emulated on pseudo-terminals at the run configuration's serial ports and read through
//! the real serial drivers (`drivers::sim::devices::hil`).

use super::Backend;
use drivers::boat::{Boat, Commands, Readings};
use drivers::hw::device::DeviceStatus;
use drivers::sim::devices::hil::HilBoat;

/// The hardware-in-the-loop boat as a backend: its physics advance one control period per
/// tick, and the drivers' failures and reopenings are logged as they happen.
pub struct HilBackend {
    boat: HilBoat,
    seen: [(u32, u32); 2],
}

impl HilBackend {
    /// Wraps the boat.
    pub fn new(boat: HilBoat) -> Self {
        Self {
            boat,
            seen: [(0, 0); 2],
        }
    }

    /// The boat.
    pub fn boat(&self) -> &HilBoat {
        &self.boat
    }

    fn log_changes(&mut self, time: f64) {
        let s = self.boat.status();
        for (i, (name, d)) in [("GPS", &s.gps), ("IMU", &s.imu)].into_iter().enumerate() {
            let now = (d.opens, d.failures);
            if now == self.seen[i] {
                continue;
            }
            if d.failures > self.seen[i].1 {
                tracing::warn!(time, "{name} driver: closed: {}", last_error(d));
            }
            if d.opens > self.seen[i].0 {
                tracing::info!(time, "{name} driver: port opened ({} times)", d.opens);
            }
            self.seen[i] = now;
        }
    }
}

fn last_error(d: &DeviceStatus) -> &str {
    d.last_error.as_deref().unwrap_or("no error")
}

impl Backend for HilBackend {
    fn readings(&mut self) -> Readings {
        let r = self.boat.readings();
        self.log_changes(r.time);
        r
    }
    fn command(&mut self, c: Commands) {
        self.boat.command(c);
    }
    fn tick(&mut self, dt: f64) {
        self.boat.advance(dt);
    }
    fn gps_time(&mut self) -> Option<std::time::Duration> {
        super::boat_time::gps_time(self.boat.gps_receiver(), self.boat.simulator().time())
    }
}
