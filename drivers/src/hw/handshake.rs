//! A sans-IO sequence of configuration messages, each sent and then acknowledged before the
//! next, with retries on timeout: used for the UBX configuration of the GPS and the Xbus
//! configuration of the IMU, so that configuring never blocks the control loop.
//!
//! The owner calls [`Handshake::poll`] with the time, sends whatever bytes it returns, and
//! feeds [`Handshake::on_ack`] / [`Handshake::on_nak`] with the keys of the acknowledgements
//! the device sends back.
//!
//! An acknowledgement names only a message kind (UBX: class and id), and consecutive steps
//! often share it (every CFG-MSG is acknowledged as `(0x06, 0x01)`). A step sent more than
//! once (its first acknowledgement was late) may be acknowledged more than once: those late
//! copies are counted and absorbed, so they never complete the next step, until the next step
//! is itself resent.

/// How a handshake stands.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum HandshakeState {
    /// Steps remain.
    Running,
    /// Every step was acknowledged.
    Done,
    /// A step failed after all its attempts.
    Failed {
        /// Index of the step that failed.
        step: usize,
        /// Whether the device refused it (NAK) rather than stayed silent.
        refused: bool,
    },
}

/// One message and the acknowledgement key that confirms it.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Step<K> {
    /// Bytes to send.
    pub bytes: Vec<u8>,
    /// The key of the acknowledgement that completes the step.
    pub ack: K,
}

/// A sequence of acknowledged steps.
#[derive(Debug, Clone)]
pub struct Handshake<K> {
    steps: Vec<Step<K>>,
    index: usize,
    sent_at: Option<f64>,
    attempts: u32,
    naks: u32,
    /// Acknowledgements still expected for the previous step (it was sent more than once).
    stale: u32,
    timeout: f64,
    max_attempts: u32,
    state: HandshakeState,
}

impl<K: PartialEq> Handshake<K> {
    /// A handshake over `steps`, each waited for `timeout` s and tried `max_attempts` times.
    pub fn new(steps: Vec<Step<K>>, timeout: f64, max_attempts: u32) -> Self {
        let state = if steps.is_empty() {
            HandshakeState::Done
        } else {
            HandshakeState::Running
        };
        Self {
            steps,
            index: 0,
            sent_at: None,
            attempts: 0,
            naks: 0,
            stale: 0,
            timeout,
            max_attempts: max_attempts.max(1),
            state,
        }
    }

    /// The current state.
    pub fn state(&self) -> HandshakeState {
        self.state
    }

    /// Index of the step being waited for.
    pub fn current_step(&self) -> usize {
        self.index
    }

    /// Bytes to send now: the current step when it has not been sent yet or its
    /// acknowledgement timed out (until its attempts run out).
    pub fn poll(&mut self, now: f64) -> Option<&[u8]> {
        if self.state != HandshakeState::Running {
            return None;
        }
        let due = match self.sent_at {
            None => true,
            Some(t) => now - t >= self.timeout,
        };
        if !due {
            return None;
        }
        if self.attempts >= self.max_attempts {
            self.state = HandshakeState::Failed {
                step: self.index,
                refused: self.naks > 0,
            };
            return None;
        }
        if self.attempts > 0 {
            // Resending: whatever the previous step still owed is not waited for any more.
            self.stale = 0;
        }
        self.attempts += 1;
        self.sent_at = Some(now);
        Some(&self.steps[self.index].bytes)
    }

    /// Whether `key` is a late copy for the previous step (absorbed when it is).
    fn absorb_stale(&mut self, key: &K) -> bool {
        let previous = self.index.checked_sub(1).map(|i| &self.steps[i].ack);
        if self.stale > 0 && previous == Some(key) {
            self.stale -= 1;
            return true;
        }
        false
    }

    /// An acknowledgement arrived; it completes the current step when its key matches and it
    /// is not a late copy for the previous step.
    pub fn on_ack(&mut self, key: &K) {
        if self.state != HandshakeState::Running || self.sent_at.is_none() {
            return;
        }
        if self.absorb_stale(key) {
            return;
        }
        if self.steps[self.index].ack == *key {
            self.stale = self.attempts.saturating_sub(1);
            self.index += 1;
            self.sent_at = None;
            self.attempts = 0;
            self.naks = 0;
            if self.index == self.steps.len() {
                self.state = HandshakeState::Done;
            }
        }
    }

    /// A refusal arrived; the current step is retried at once (when attempts remain).
    pub fn on_nak(&mut self, key: &K) {
        if self.state != HandshakeState::Running || self.sent_at.is_none() {
            return;
        }
        if self.absorb_stale(key) {
            return;
        }
        if self.steps[self.index].ack == *key {
            self.naks += 1;
            self.sent_at = Some(f64::NEG_INFINITY);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn hs() -> Handshake<u8> {
        Handshake::new(
            vec![
                Step {
                    bytes: vec![1],
                    ack: 10,
                },
                Step {
                    bytes: vec![2],
                    ack: 20,
                },
            ],
            1.0,
            2,
        )
    }

    #[test]
    fn steps_in_order_with_acks() {
        let mut h = hs();
        assert_eq!(h.poll(0.0), Some(&[1u8][..]));
        assert_eq!(h.poll(0.5), None);
        h.on_ack(&20); // wrong key: ignored
        assert_eq!(h.poll(0.6), None);
        h.on_ack(&10);
        assert_eq!(h.poll(0.7), Some(&[2u8][..]));
        h.on_ack(&20);
        assert_eq!(h.state(), HandshakeState::Done);
        assert_eq!(h.poll(5.0), None);
    }

    #[test]
    fn a_late_ack_of_a_resent_step_does_not_complete_the_next_one() {
        // Two steps acknowledged alike, as two CFG-MSG are.
        let step = |b: u8| Step {
            bytes: vec![b],
            ack: 7u8,
        };
        let mut h = Handshake::new(vec![step(1), step(2), step(3)], 1.0, 3);
        assert_eq!(h.poll(0.0), Some(&[1u8][..]));
        assert_eq!(h.poll(1.0), Some(&[1u8][..])); // no ACK in time: resent
        h.on_ack(&7); // the first copy's ACK, late
        assert_eq!(h.poll(1.1), Some(&[2u8][..]));
        h.on_ack(&7); // the second copy's ACK: still step 1's
        assert_eq!(h.current_step(), 1);
        h.on_ack(&7); // step 2's own
        assert_eq!(h.current_step(), 2);
        assert_eq!(h.poll(1.3), Some(&[3u8][..]));
        h.on_ack(&7);
        assert_eq!(h.state(), HandshakeState::Done);
    }

    #[test]
    fn timeouts_retry_then_fail() {
        let mut h = hs();
        assert!(h.poll(0.0).is_some());
        assert!(h.poll(1.0).is_some());
        assert!(h.poll(2.0).is_none());
        assert_eq!(
            h.state(),
            HandshakeState::Failed {
                step: 0,
                refused: false
            }
        );
    }

    #[test]
    fn nak_retries_at_once_and_is_reported() {
        let mut h = hs();
        assert!(h.poll(0.0).is_some());
        h.on_nak(&10);
        assert!(h.poll(0.1).is_some());
        h.on_nak(&10);
        assert!(h.poll(0.2).is_none());
        assert_eq!(
            h.state(),
            HandshakeState::Failed {
                step: 0,
                refused: true
            }
        );
    }
}
