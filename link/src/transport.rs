//! Transports: UDP sockets (tokio) and serial ports (the `serialport` crate on two threads).
//!
//! Every transport delivers what it reads as [`Inbound`] on one channel to the link task, and
//! takes frames to send without ever blocking it (`try_send`; a full queue drops and counts).
//! A listening socket sends only to the peers the link names (see [`crate::peers`]); a
//! `udpout:` socket hears only its far end (datagrams from any other address are dropped).
//!
//! The boat's [`crate::server::LinkServer`] starts every transport it serves; a ground station
//! opens its one link with [`connect`] and sends through the [`TransportWriter`] it returns:
//! the same sockets, serial threads and rules at both ends.

use std::io::{Read, Write};
use std::net::SocketAddr;
use std::sync::Arc;
use std::sync::mpsc as std_mpsc;
use std::time::Duration;

use tokio::net::UdpSocket;
use tokio::sync::mpsc;

use crate::address::LinkAddress;

/// Bytes read by a transport.
#[derive(Debug)]
pub struct Inbound {
    /// Index of the transport in the server's list.
    pub transport: usize,
    /// The UDP peer, None for serial.
    pub peer: Option<SocketAddr>,
    /// The bytes (one datagram for UDP).
    pub bytes: Vec<u8>,
}

/// Why a transport could not be opened.
#[derive(Debug, thiserror::Error)]
pub enum OpenError {
    /// A UDP bind or address resolution failed.
    #[error("{address}: {source}")]
    Udp {
        /// The address.
        address: LinkAddress,
        /// The error.
        source: std::io::Error,
    },
    /// The serial port could not be opened.
    #[error("{address}: {source}")]
    Serial {
        /// The address.
        address: LinkAddress,
        /// The error.
        source: serialport::Error,
    },
}

/// An opened transport, before the server starts its tasks.
pub enum Transport {
    /// Listening UDP socket: replies go to the peers that earned their place by a valid frame.
    UdpIn(UdpSocket),
    /// UDP socket sending to a fixed address.
    UdpOut(UdpSocket, SocketAddr),
    /// A serial port.
    Serial(Box<dyn serialport::SerialPort>),
}

impl std::fmt::Debug for Transport {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::UdpIn(s) => write!(f, "UdpIn({:?})", s.local_addr().ok()),
            Self::UdpOut(_, to) => write!(f, "UdpOut({to})"),
            Self::Serial(p) => write!(f, "Serial({:?})", p.name()),
        }
    }
}

impl Transport {
    /// Opens an address: binds `udpin`, binds an ephemeral port for `udpout` (resolving its
    /// host), opens a serial port.
    pub async fn open(address: &LinkAddress) -> Result<Self, OpenError> {
        let udp_err = |source| OpenError::Udp {
            address: address.clone(),
            source,
        };
        match address {
            LinkAddress::UdpIn(a) => Ok(Self::UdpIn(
                UdpSocket::bind(a.as_str()).await.map_err(udp_err)?,
            )),
            LinkAddress::UdpOut(a) => {
                let to = tokio::net::lookup_host(a.as_str())
                    .await
                    .map_err(udp_err)?
                    .next()
                    .ok_or_else(|| {
                        udp_err(std::io::Error::new(
                            std::io::ErrorKind::NotFound,
                            "no address",
                        ))
                    })?;
                let local = if to.is_ipv4() { "0.0.0.0:0" } else { "[::]:0" };
                let sock = UdpSocket::bind(local).await.map_err(udp_err)?;
                Ok(Self::UdpOut(sock, to))
            }
            LinkAddress::Serial { device, baud } => {
                let port = serialport::new(device, *baud)
                    .timeout(Duration::from_millis(100))
                    .open()
                    .map_err(|source| OpenError::Serial {
                        address: address.clone(),
                        source,
                    })?;
                Ok(Self::Serial(port))
            }
        }
    }
}

impl Transport {
    /// What it is, for a log: the address, and the local socket of a UDP link.
    pub fn describe(&self, address: &LinkAddress) -> String {
        let local = match self {
            Self::UdpIn(s) | Self::UdpOut(s, _) => s.local_addr().ok(),
            Self::Serial(_) => None,
        };
        match local {
            Some(l) => format!("{address} (local {l})"),
            None => address.to_string(),
        }
    }
}

/// The sending half of a ground station's transport ([`connect`]). It never blocks: a frame
/// the socket or the serial queue cannot take is dropped (and `false` returned).
#[derive(Debug)]
pub struct TransportWriter(Writer);

impl TransportWriter {
    /// Whether this is a listening (`udpin:`) socket, whose far end is whoever earned it by a
    /// valid frame ([`send_to`](Self::send_to)) rather than a fixed address.
    pub fn is_listening(&self) -> bool {
        self.0.is_listening()
    }

    /// Sends a frame to the fixed far end (`udpout:`, `serial:`); a listening socket has none
    /// and sends nothing. False when the frame was not sent.
    pub fn send(&self, bytes: &[u8]) -> bool {
        !self.0.is_listening() && self.0.send(bytes) == 0
    }

    /// Sends a frame to `peer` on a listening socket (to the fixed far end otherwise). False
    /// when it was dropped.
    pub fn send_to(&self, bytes: &[u8], peer: SocketAddr) -> bool {
        self.0.send_to(bytes, peer) == 0
    }
}

/// A ground station's link, open: what it reads comes on `inbound` (UDP datagrams with their
/// sender; serial reads with none), what it sends goes through `writer`.
#[derive(Debug)]
pub struct Connected {
    /// Bytes read.
    pub inbound: mpsc::Receiver<Inbound>,
    /// The sending half.
    pub writer: TransportWriter,
    /// What it is, for the log ([`Transport::describe`]).
    pub describe: String,
}

/// Opens `address` for a ground station (inside a tokio runtime) and starts its reader, as
/// the boat's server does: a `udpout:` socket hears only its far end.
pub async fn connect(address: &LinkAddress) -> Result<Connected, OpenError> {
    let t = Transport::open(address).await?;
    let describe = t.describe(address);
    let (tx, inbound) = mpsc::channel(1024);
    let writer = TransportWriter(spawn(0, t, tx));
    Ok(Connected {
        inbound,
        writer,
        describe,
    })
}

/// The sending half of a running transport.
#[derive(Debug)]
pub(crate) enum Writer {
    UdpIn(Arc<UdpSocket>),
    UdpOut {
        sock: Arc<UdpSocket>,
        to: SocketAddr,
    },
    Serial(std_mpsc::SyncSender<Vec<u8>>),
}

impl Writer {
    /// Whether this is a listening socket (its far ends are peers, not fixed).
    pub(crate) fn is_listening(&self) -> bool {
        matches!(self, Self::UdpIn(_))
    }

    /// Sends a frame to the fixed far end; returns 1 when it was dropped. A listening socket
    /// has none and sends nothing (see [`send_to`](Self::send_to)).
    pub(crate) fn send(&self, bytes: &[u8]) -> u64 {
        match self {
            Self::UdpIn(_) => 0,
            Self::UdpOut { sock, to } => u64::from(sock.try_send_to(bytes, *to).is_err()),
            Self::Serial(tx) => u64::from(tx.try_send(bytes.to_vec()).is_err()),
        }
    }

    /// Sends a frame to one peer of a listening socket (to the far end otherwise); returns 1
    /// when it was dropped.
    pub(crate) fn send_to(&self, bytes: &[u8], peer: SocketAddr) -> u64 {
        match self {
            Self::UdpIn(sock) => u64::from(sock.try_send_to(bytes, peer).is_err()),
            _ => self.send(bytes),
        }
    }
}

/// Starts the reading side of a transport (a tokio task for UDP, threads for serial) and
/// returns its writer.
pub(crate) fn spawn(index: usize, t: Transport, inbound: mpsc::Sender<Inbound>) -> Writer {
    match t {
        Transport::UdpIn(sock) => {
            let sock = Arc::new(sock);
            tokio::spawn(udp_reader(index, sock.clone(), None, inbound));
            Writer::UdpIn(sock)
        }
        Transport::UdpOut(sock, to) => {
            let sock = Arc::new(sock);
            tokio::spawn(udp_reader(index, sock.clone(), Some(to), inbound));
            Writer::UdpOut { sock, to }
        }
        Transport::Serial(port) => {
            let (tx, rx) = std_mpsc::sync_channel::<Vec<u8>>(64);
            match port.try_clone() {
                Ok(mut reader) => {
                    std::thread::spawn(move || {
                        let mut buf = [0u8; 512];
                        loop {
                            match reader.read(&mut buf) {
                                Ok(0) => {}
                                Ok(n) => {
                                    let item = Inbound {
                                        transport: index,
                                        peer: None,
                                        bytes: buf[..n].to_vec(),
                                    };
                                    if inbound.blocking_send(item).is_err() {
                                        break;
                                    }
                                }
                                Err(e) if e.kind() == std::io::ErrorKind::TimedOut => {
                                    if inbound.is_closed() {
                                        break;
                                    }
                                }
                                Err(_) => break,
                            }
                        }
                    });
                }
                Err(_) => drop(inbound),
            }
            let mut writer = port;
            std::thread::spawn(move || {
                while let Ok(bytes) = rx.recv() {
                    if writer.write_all(&bytes).is_err() {
                        break;
                    }
                }
            });
            Writer::Serial(tx)
        }
    }
}

/// Reads datagrams; with `only`, those from any other address are dropped (a `udpout:`
/// socket talks to its far end alone).
async fn udp_reader(
    index: usize,
    sock: Arc<UdpSocket>,
    only: Option<SocketAddr>,
    inbound: mpsc::Sender<Inbound>,
) {
    let mut buf = vec![0u8; 2048];
    loop {
        match sock.recv_from(&mut buf).await {
            Ok((_, peer)) if only.is_some_and(|o| o != peer) => {}
            Ok((n, peer)) => {
                let item = Inbound {
                    transport: index,
                    peer: Some(peer),
                    bytes: buf[..n].to_vec(),
                };
                // Awaiting here only slows this reader (the kernel drops datagrams when it
                // lags); the control loop never waits on it.
                if inbound.send(item).await.is_err() {
                    break;
                }
            }
            // ICMP "connection refused" from a peer that went away: keep listening.
            Err(_) if !inbound.is_closed() => tokio::time::sleep(Duration::from_millis(10)).await,
            Err(_) => break,
        }
    }
}
