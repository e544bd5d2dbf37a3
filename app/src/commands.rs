//! The commands this console sent and is waiting to hear about, and whose a COMMAND_ACK is.
//!
//! The boat answers a COMMAND_LONG with a COMMAND_ACK naming the requester in its MAVLink 2
//! extension fields (`target_system`, `target_component`). An acknowledgement is this console's
//! when it names this console's ids, or names nobody (0, 0: a sender without the extension)
//! and answers a command this console sent and has not heard about yet. Another console's
//! acknowledgement (a second ground station on the same boat) is not this console's news.

use std::time::Duration;

use link::dialect::CommandAck;
use link::dialect::command::{
    MAV_CMD_DO_SET_MISSION_CURRENT, MAV_CMD_DO_SET_MODE, MAV_CMD_MISSION_START,
    MAV_CMD_WINDWARD_RESET_SELECTOR, MAV_CMD_WINDWARD_TACK_NOW,
};

/// How long a command waits for its acknowledgement before it is forgotten.
pub const ACK_TIMEOUT: Duration = Duration::from_secs(5);

/// Most commands remembered at once (older ones are forgotten first).
const MAX_PENDING: usize = 16;

/// Whose an acknowledgement is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum AckFor {
    /// This console's command.
    Us,
    /// Another ground station's (system, component).
    Other((u8, u8)),
    /// Names nobody and answers nothing this console is waiting for.
    Unasked,
}

/// One command sent and not yet acknowledged.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
struct Pending {
    command: u16,
    since: Duration,
}

/// The commands waiting for their acknowledgement.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct Requests {
    pending: Vec<Pending>,
}

impl Requests {
    /// Notes that `command` was sent at `now`.
    pub fn sent(&mut self, command: u16, now: Duration) {
        if self.pending.len() >= MAX_PENDING {
            self.pending.remove(0);
        }
        self.pending.push(Pending {
            command,
            since: now,
        });
    }

    /// Whether `command` was sent and is not acknowledged yet.
    pub fn waiting(&self, command: u16) -> bool {
        self.pending.iter().any(|p| p.command == command)
    }

    /// Whose `ack` is, for a console whose ids are `me`; this console's answers its oldest
    /// command of that number.
    pub fn answer(&mut self, ack: &CommandAck, me: (u8, u8)) -> AckFor {
        let to = (ack.target_system, ack.target_component);
        if to != (0, 0) && to != me {
            return AckFor::Other(to);
        }
        match self.pending.iter().position(|p| p.command == ack.command) {
            Some(i) => {
                self.pending.remove(i);
                AckFor::Us
            }
            None if to == me => AckFor::Us,
            None => AckFor::Unasked,
        }
    }

    /// Forgets the commands sent at least [`ACK_TIMEOUT`] before `now`; returns their numbers.
    pub fn expire(&mut self, now: Duration) -> Vec<u16> {
        let (old, keep): (Vec<Pending>, Vec<Pending>) = self
            .pending
            .iter()
            .partition(|p| now.saturating_sub(p.since) >= ACK_TIMEOUT);
        self.pending = keep;
        old.into_iter().map(|p| p.command).collect()
    }
}

/// A command's name in the log.
pub fn command_name(c: u16) -> String {
    match c {
        MAV_CMD_DO_SET_MODE | 11 => "set mode".into(),
        MAV_CMD_WINDWARD_TACK_NOW => "tack now".into(),
        MAV_CMD_DO_SET_MISSION_CURRENT => "jump to task".into(),
        MAV_CMD_MISSION_START => "restart mission".into(),
        MAV_CMD_WINDWARD_RESET_SELECTOR => "reset selector".into(),
        n => format!("command {n}"),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use link::dialect::CommandResult;

    const ME: (u8, u8) = (255, 42);

    fn ack(command: u16, to: (u8, u8)) -> CommandAck {
        CommandAck::new(command, CommandResult::Accepted, to.0, to.1)
    }

    #[test]
    fn an_ack_naming_another_console_is_not_ours() {
        let mut r = Requests::default();
        r.sent(MAV_CMD_DO_SET_MODE, Duration::ZERO);
        assert_eq!(
            r.answer(&ack(MAV_CMD_DO_SET_MODE, (255, 190)), ME),
            AckFor::Other((255, 190))
        );
        assert!(r.waiting(MAV_CMD_DO_SET_MODE));
        assert_eq!(r.answer(&ack(MAV_CMD_DO_SET_MODE, ME), ME), AckFor::Us);
        assert!(!r.waiting(MAV_CMD_DO_SET_MODE));
    }

    #[test]
    fn an_ack_naming_nobody_is_ours_only_when_we_asked() {
        let mut r = Requests::default();
        assert_eq!(
            r.answer(&ack(MAV_CMD_WINDWARD_TACK_NOW, (0, 0)), ME),
            AckFor::Unasked
        );
        r.sent(MAV_CMD_WINDWARD_TACK_NOW, Duration::ZERO);
        assert_eq!(
            r.answer(&ack(MAV_CMD_WINDWARD_TACK_NOW, (0, 0)), ME),
            AckFor::Us
        );
    }

    #[test]
    fn unanswered_commands_expire() {
        let mut r = Requests::default();
        r.sent(MAV_CMD_MISSION_START, Duration::from_secs(1));
        assert!(r.expire(Duration::from_secs(5)).is_empty());
        assert_eq!(
            r.expire(Duration::from_secs(6)),
            vec![MAV_CMD_MISSION_START]
        );
        assert!(!r.waiting(MAV_CMD_MISSION_START));
    }
}
