//! What the link's integration tests share: explicit times and UDP routes.

use std::net::SocketAddr;
use std::time::Duration;

use link::Route;
use link::core::Now;
use link::signing::EPOCH_2015_UNIX_S;

/// `ms` milliseconds into a test: the monotonic clock from 0, the wall clock well after the
/// signing epoch.
pub fn at(ms: u64) -> Now {
    Now {
        mono: Duration::from_millis(ms),
        unix: Duration::from_secs(EPOCH_2015_UNIX_S + 100_000) + Duration::from_millis(ms),
    }
}

/// A sender on the first transport's listening socket, at loopback `port`.
pub fn udp(port: u16) -> Route {
    Route::Udp {
        transport: 0,
        addr: SocketAddr::from(([127, 0, 0, 1], port)),
    }
}
