//! Ground-station heartbeat records (sans-IO: the caller passes `now`).
//!
//! A ground station is any peer whose HEARTBEAT says MAV_TYPE_GCS. The link records when it
//! last heard each one, for the statistics and to tell its owner of a station heard for the
//! first time; it decides no loss. Whether the ground station is lost (FS_GCS_TIMEOUT) is the
//! owner's call, on its own clock, from the heartbeats the link reports (ArduPilot's split:
//! its GCS layer records when it last heard the ground station, the vehicle owns the timeout).

use std::collections::BTreeMap;
use std::time::Duration;

/// When each ground station was last heard, by system id.
#[derive(Debug, Clone, Default)]
pub struct GcsTracker {
    last_seen: BTreeMap<u8, Duration>,
}

impl GcsTracker {
    /// No ground station heard yet.
    pub fn new() -> Self {
        Self::default()
    }

    /// A heartbeat from `sysid` at `now`; true when it is the first heard from that station.
    pub fn heartbeat(&mut self, sysid: u8, now: Duration) -> bool {
        self.last_seen.insert(sysid, now).is_none()
    }

    /// Every ground station heard, with when it was last heard.
    pub fn peers(&self) -> impl Iterator<Item = (u8, Duration)> + '_ {
        self.last_seen.iter().map(|(&s, &t)| (s, t))
    }

    /// How long each ground station has been silent at `now`.
    pub fn silences(&self, now: Duration) -> Vec<(u8, Duration)> {
        self.peers()
            .map(|(sysid, t)| (sysid, now.saturating_sub(t)))
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn s(x: f64) -> Duration {
        Duration::from_secs_f64(x)
    }

    #[test]
    fn first_heard_once_then_only_recorded() {
        let mut t = GcsTracker::new();
        assert!(t.heartbeat(255, s(0.0)));
        assert!(!t.heartbeat(255, s(1.0)));
        // However long the silence, the link decides no loss: the next one is no news.
        assert!(!t.heartbeat(255, s(100.0)));
        assert_eq!(t.silences(s(103.0)), vec![(255, s(3.0))]);
    }

    #[test]
    fn stations_are_recorded_apart() {
        let mut t = GcsTracker::new();
        t.heartbeat(255, s(0.0));
        assert!(t.heartbeat(254, s(1.5)));
        assert_eq!(t.silences(s(2.0)), vec![(254, s(0.5)), (255, s(2.0))]);
    }
}
