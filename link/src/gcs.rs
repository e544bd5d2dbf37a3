//! Ground-station heartbeat tracking (sans-IO: the caller passes `now`).
//!
//! A ground station is any peer whose HEARTBEAT says MAV_TYPE_GCS. It is lost when no heartbeat
//! came for `timeout` (5 s by default, ArduPilot's FS_GCS_TIMEOUT; HEARTBEAT is 1 Hz).

use std::collections::BTreeMap;
use std::time::Duration;

/// The default loss timeout.
pub const DEFAULT_GCS_TIMEOUT: Duration = Duration::from_secs(5);

/// A change of a ground station's state.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum GcsEvent {
    /// First heartbeat, or the first after a loss.
    Connected {
        /// Its system id.
        sysid: u8,
    },
    /// No heartbeat for the timeout.
    Lost {
        /// Its system id.
        sysid: u8,
    },
}

/// One ground station's state.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct GcsPeer {
    /// When its last heartbeat came.
    pub last_seen: Duration,
    /// Whether it is lost.
    pub lost: bool,
}

/// Last heartbeat per ground-station system id.
#[derive(Debug, Clone)]
pub struct GcsTracker {
    timeout: Duration,
    peers: BTreeMap<u8, GcsPeer>,
}

impl Default for GcsTracker {
    fn default() -> Self {
        Self::new(DEFAULT_GCS_TIMEOUT)
    }
}

impl GcsTracker {
    /// A tracker with a loss timeout.
    pub fn new(timeout: Duration) -> Self {
        Self {
            timeout,
            peers: BTreeMap::new(),
        }
    }

    /// Changes the loss timeout (the owner's parameter changed); peers keep their last
    /// heartbeat.
    pub fn set_timeout(&mut self, timeout: Duration) {
        self.timeout = timeout;
    }

    /// A heartbeat from `sysid` at `now`; `Connected` if it is new or was lost.
    pub fn heartbeat(&mut self, sysid: u8, now: Duration) -> Option<GcsEvent> {
        let peer = self.peers.insert(
            sysid,
            GcsPeer {
                last_seen: now,
                lost: false,
            },
        );
        match peer {
            Some(p) if !p.lost => None,
            _ => Some(GcsEvent::Connected { sysid }),
        }
    }

    /// Marks stations silent for the timeout as lost; returns those lost now.
    pub fn poll(&mut self, now: Duration) -> Vec<GcsEvent> {
        let mut events = Vec::new();
        for (&sysid, peer) in &mut self.peers {
            if !peer.lost && now.saturating_sub(peer.last_seen) >= self.timeout {
                peer.lost = true;
                events.push(GcsEvent::Lost { sysid });
            }
        }
        events
    }

    /// Whether any ground station is connected (as of the last [`poll`](Self::poll)).
    pub fn any_connected(&self) -> bool {
        self.peers.values().any(|p| !p.lost)
    }

    /// Every ground station seen.
    pub fn peers(&self) -> impl Iterator<Item = (u8, GcsPeer)> + '_ {
        self.peers.iter().map(|(&s, &p)| (s, p))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn s(x: f64) -> Duration {
        Duration::from_secs_f64(x)
    }

    #[test]
    fn connect_lose_reconnect() {
        let mut t = GcsTracker::default();
        assert_eq!(
            t.heartbeat(255, s(0.0)),
            Some(GcsEvent::Connected { sysid: 255 })
        );
        assert_eq!(t.heartbeat(255, s(1.0)), None);
        assert!(t.poll(s(5.9)).is_empty());
        assert!(t.any_connected());
        assert_eq!(t.poll(s(6.0)), vec![GcsEvent::Lost { sysid: 255 }]);
        assert!(t.poll(s(7.0)).is_empty(), "lost once");
        assert!(!t.any_connected());
        assert_eq!(
            t.heartbeat(255, s(8.0)),
            Some(GcsEvent::Connected { sysid: 255 })
        );
    }

    #[test]
    fn stations_are_tracked_apart() {
        let mut t = GcsTracker::new(s(2.0));
        t.heartbeat(255, s(0.0));
        t.heartbeat(254, s(1.5));
        assert_eq!(t.poll(s(2.0)), vec![GcsEvent::Lost { sysid: 255 }]);
        assert!(t.any_connected());
        assert_eq!(t.poll(s(3.5)), vec![GcsEvent::Lost { sysid: 254 }]);
    }

    #[test]
    fn a_longer_timeout_set_later_delays_the_loss() {
        let mut t = GcsTracker::new(s(2.0));
        t.heartbeat(255, s(0.0));
        t.set_timeout(s(5.0));
        assert!(t.poll(s(4.9)).is_empty());
        assert_eq!(t.poll(s(5.0)), vec![GcsEvent::Lost { sysid: 255 }]);
    }
}
