//! The link to the boat on the link's own transports ([`link::transport::connect`]):
//! `udpout:` (send to the boat; hear only it), `udpin:` (listen; reply to the sender of the
//! last whole frame, so that a stray datagram cannot take the console's commands away from the
//! boat) and `serial:` (a telemetry radio).

use std::net::SocketAddr;

use link::LinkAddress;
use link::transport::{Inbound, TransportWriter};
use tokio::sync::mpsc;

/// An open link: bytes in, frames out.
#[derive(Debug)]
pub struct LinkIo {
    inbound: mpsc::Receiver<Inbound>,
    writer: TransportWriter,
    far_end: Option<SocketAddr>,
    /// What it is, for the log.
    pub describe: String,
}

/// Opens a link (inside a tokio runtime).
pub async fn open(address: &LinkAddress) -> Result<LinkIo, String> {
    let c = link::transport::connect(address)
        .await
        .map_err(|e| e.to_string())?;
    Ok(LinkIo {
        inbound: c.inbound,
        writer: c.writer,
        far_end: None,
        describe: c.describe,
    })
}

impl LinkIo {
    /// The next bytes read: a whole datagram (UDP) with its sender, or what a serial read gave
    /// (no sender). None when the transport has stopped.
    pub async fn recv(&mut self) -> Option<Inbound> {
        self.inbound.recv().await
    }

    /// The bytes read so far and not yet taken, without waiting.
    pub fn try_recv(&mut self) -> Option<Inbound> {
        self.inbound.try_recv().ok()
    }

    /// After `inbound` was parsed: on a listening socket, a sender whose datagram held a whole
    /// frame (`frames` > 0) becomes the far end the console sends to.
    pub fn heard(&mut self, inbound: &Inbound, frames: usize) {
        if frames > 0 && self.writer.is_listening() {
            self.far_end = inbound.peer.or(self.far_end);
        }
    }

    /// Sends a frame to the far end, without waiting; false when it was not sent (a listening
    /// socket that has heard no frame yet, or a full queue).
    pub fn send(&self, bytes: &[u8]) -> bool {
        match self.far_end {
            Some(peer) if self.writer.is_listening() => self.writer.send_to(bytes, peer),
            _ => self.writer.send(bytes),
        }
    }
}
