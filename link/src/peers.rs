//! Who the boat talks to (sans-IO): where a frame came from, where one goes, the peers of the
//! listening UDP sockets and the station in control.
//!
//! Rules:
//! - A transport with one fixed far end (a serial port, a `udpout:` address) is always a
//!   destination ([`Route::Fixed`]).
//! - A sender on a listening socket ([`Route::Udp`]) becomes a peer only by a valid frame: its
//!   checksum good, its message known and decoded, and, when signing is on, correctly signed.
//!   Garbage, a bad checksum, an unsigned or refused frame never adds nor refreshes a peer.
//! - The table holds at most [`MAX_PEERS`]; a peer silent for [`PEER_TIMEOUT`] is dropped.
//! - The station in control (the first peer whose ground-station heartbeat the boat accepted,
//!   kept while it is heard) is never evicted. When the table is full, a newcomer evicts the
//!   peer that earned its place last: the older a peer, the more it is worth, so a flood of new
//!   senders churns through one place and leaves the others alone.

use std::net::SocketAddr;
use std::time::Duration;

/// Most peers of the listening sockets, all together.
pub const MAX_PEERS: usize = 16;
/// A peer not heard (no valid frame) for this long is dropped.
pub const PEER_TIMEOUT: Duration = Duration::from_secs(15);

/// Where a frame came from, and where an answer goes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Route {
    /// Transport `n`'s one fixed far end (a serial port or a `udpout:` address).
    Fixed(usize),
    /// A sender on the listening UDP socket of a transport.
    Udp {
        /// Index of the transport in the server's list.
        transport: usize,
        /// The sender's address.
        addr: SocketAddr,
    },
}

/// Where an outgoing frame goes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Dest {
    /// Every fixed far end and every peer (telemetry, events).
    All,
    /// Only this route (an answer to a request).
    To(Route),
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
struct Peer {
    route: Route,
    earned: Duration,
    heard: Duration,
}

/// The peers of the listening sockets, bounded, and the station in control.
#[derive(Debug, Clone)]
pub struct PeerTable {
    peers: Vec<Peer>,
    control: Option<Route>,
    capacity: usize,
    timeout: Duration,
    evicted: u64,
}

impl Default for PeerTable {
    fn default() -> Self {
        Self::new(MAX_PEERS, PEER_TIMEOUT)
    }
}

impl PeerTable {
    /// A table of at most `capacity` peers (at least 1), each dropped after `timeout` of
    /// silence.
    pub fn new(capacity: usize, timeout: Duration) -> Self {
        Self {
            peers: Vec::new(),
            control: None,
            capacity: capacity.max(1),
            timeout,
            evicted: 0,
        }
    }

    /// A valid frame came from `route` at `now`: a fixed route needs nothing; a UDP sender
    /// becomes a peer (or is refreshed), evicting the newest other peer when the table is full.
    pub fn earn(&mut self, route: Route, now: Duration) {
        if matches!(route, Route::Fixed(_)) {
            return;
        }
        if let Some(p) = self.peers.iter_mut().find(|p| p.route == route) {
            p.heard = now;
            return;
        }
        if self.peers.len() >= self.capacity {
            self.expire(now);
        }
        if self.peers.len() >= self.capacity {
            let control = self.control;
            let newest = self
                .peers
                .iter()
                .enumerate()
                .filter(|(_, p)| Some(p.route) != control)
                .max_by_key(|(_, p)| p.earned)
                .map(|(i, _)| i);
            match newest {
                Some(i) => {
                    self.peers.swap_remove(i);
                    self.evicted += 1;
                }
                None => return,
            }
        }
        self.peers.push(Peer {
            route,
            earned: now,
            heard: now,
        });
    }

    /// An accepted ground-station heartbeat from `route`: a UDP peer takes control when no
    /// station holds it (a fixed route needs no protection: it is never evicted). Call
    /// [`earn`](Self::earn) for the frame first.
    pub fn heartbeat(&mut self, route: Route) {
        if self.control.is_none() && matches!(route, Route::Udp { .. }) && self.is_peer(route) {
            self.control = Some(route);
        }
    }

    /// Drops the peers silent for the timeout (the station in control too: it has left).
    pub fn expire(&mut self, now: Duration) {
        let timeout = self.timeout;
        let before = self.peers.len();
        self.peers.retain(|p| now.saturating_sub(p.heard) < timeout);
        if before != self.peers.len()
            && let Some(c) = self.control
            && !self.peers.iter().any(|p| p.route == c)
        {
            self.control = None;
        }
    }

    /// Whether `route` may be answered and sent telemetry: a fixed route always, a UDP sender
    /// once it has earned its place.
    pub fn is_peer(&self, route: Route) -> bool {
        match route {
            Route::Fixed(_) => true,
            Route::Udp { .. } => self.peers.iter().any(|p| p.route == route),
        }
    }

    /// The station in control, if one is.
    pub fn control(&self) -> Option<Route> {
        self.control
    }

    /// The UDP peers, in no particular order.
    pub fn peers(&self) -> impl Iterator<Item = Route> + '_ {
        self.peers.iter().map(|p| p.route)
    }

    /// How many peers there are.
    pub fn len(&self) -> usize {
        self.peers.len()
    }

    /// Whether there is no peer.
    pub fn is_empty(&self) -> bool {
        self.peers.is_empty()
    }

    /// Peers evicted so far to make room for a newcomer.
    pub fn evicted(&self) -> u64 {
        self.evicted
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn udp(port: u16) -> Route {
        Route::Udp {
            transport: 0,
            addr: SocketAddr::from(([127, 0, 0, 1], port)),
        }
    }

    fn ms(x: u64) -> Duration {
        Duration::from_millis(x)
    }

    #[test]
    fn fixed_routes_are_always_peers_and_never_stored() {
        let mut t = PeerTable::default();
        t.earn(Route::Fixed(2), ms(0));
        assert!(t.is_peer(Route::Fixed(2)));
        assert!(t.is_empty());
        t.heartbeat(Route::Fixed(2));
        assert_eq!(t.control(), None, "a fixed route is never evicted: no need");
        t.earn(udp(1), ms(0));
        t.heartbeat(udp(1));
        assert_eq!(t.control(), Some(udp(1)));
    }

    #[test]
    fn a_full_table_evicts_the_newest_never_the_control_nor_the_old() {
        let mut t = PeerTable::new(4, PEER_TIMEOUT);
        t.earn(udp(1), ms(0));
        t.heartbeat(udp(1));
        for (i, port) in (2..=4).enumerate() {
            t.earn(udp(port), ms(10 * (i as u64 + 1)));
        }
        // A flood of newcomers, the control's and the old peers' places are kept.
        for port in 100..200 {
            t.earn(udp(port), ms(100 + u64::from(port)));
        }
        for port in 1..=3 {
            assert!(t.is_peer(udp(port)), "peer {port}");
        }
        assert!(t.is_peer(udp(199)), "the last newcomer");
        assert_eq!(t.len(), 4);
        assert_eq!(t.evicted(), 100);
        assert_eq!(t.control(), Some(udp(1)));
    }

    #[test]
    fn the_control_is_kept_even_when_it_is_the_newest() {
        let mut t = PeerTable::new(2, PEER_TIMEOUT);
        t.earn(udp(1), ms(0));
        t.earn(udp(2), ms(10));
        t.heartbeat(udp(2));
        t.earn(udp(3), ms(20));
        assert!(t.is_peer(udp(2)));
        assert!(!t.is_peer(udp(1)), "the other, older, place was taken");
        assert!(t.is_peer(udp(3)));
    }

    #[test]
    fn a_table_of_controls_only_refuses_newcomers() {
        let mut t = PeerTable::new(1, PEER_TIMEOUT);
        t.earn(udp(1), ms(0));
        t.heartbeat(udp(1));
        t.earn(udp(2), ms(10));
        assert!(t.is_peer(udp(1)));
        assert!(!t.is_peer(udp(2)));
    }

    #[test]
    fn silent_peers_expire_and_release_control() {
        let mut t = PeerTable::new(4, Duration::from_secs(15));
        t.earn(udp(1), ms(0));
        t.heartbeat(udp(1));
        t.earn(udp(2), ms(0));
        t.earn(udp(2), ms(10_000));
        t.expire(ms(14_999));
        assert_eq!(t.len(), 2);
        t.expire(ms(15_000));
        assert!(!t.is_peer(udp(1)));
        assert_eq!(t.control(), None);
        assert!(t.is_peer(udp(2)));
        t.heartbeat(udp(2));
        assert_eq!(t.control(), Some(udp(2)));
    }

    #[test]
    fn only_a_peer_takes_control_and_only_when_none_holds_it() {
        let mut t = PeerTable::default();
        t.heartbeat(udp(1));
        assert_eq!(t.control(), None, "not a peer");
        t.earn(udp(1), ms(0));
        t.earn(udp(2), ms(0));
        t.heartbeat(udp(1));
        t.heartbeat(udp(2));
        assert_eq!(t.control(), Some(udp(1)));
    }
}
