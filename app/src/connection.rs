//! The link to the boat: `udpout:` (send to the boat), `udpin:` (listen, reply to whoever
//! spoke last) and `serial:` (a telemetry radio), as channels of bytes.

use std::io::{Read, Write};
use std::net::SocketAddr;
use std::time::Duration;

use link::LinkAddress;
use tokio::net::UdpSocket;
use tokio::sync::mpsc;

/// Bytes received: the bytes and whether they are one whole datagram.
pub type Received = (Vec<u8>, bool);

/// An open link: bytes in, frames out.
#[derive(Debug)]
pub struct LinkIo {
    /// Bytes received.
    pub rx: mpsc::Receiver<Received>,
    /// Frames to send.
    pub tx: mpsc::Sender<Vec<u8>>,
    /// What it is, for the log.
    pub describe: String,
}

async fn resolve(host_port: &str) -> Result<SocketAddr, String> {
    tokio::net::lookup_host(host_port)
        .await
        .map_err(|e| format!("{host_port}: {e}"))?
        .next()
        .ok_or_else(|| format!("{host_port}: no address"))
}

/// Opens a link (inside a tokio runtime).
pub async fn open(address: &LinkAddress) -> Result<LinkIo, String> {
    let (in_tx, rx) = mpsc::channel::<Received>(1024);
    let (tx, mut out_rx) = mpsc::channel::<Vec<u8>>(256);
    match address {
        LinkAddress::UdpOut(hp) | LinkAddress::UdpIn(hp) => {
            let out = matches!(address, LinkAddress::UdpOut(_));
            let addr = resolve(hp).await?;
            let socket = if out {
                let any: SocketAddr = if addr.is_ipv4() {
                    ([0, 0, 0, 0], 0).into()
                } else {
                    ([0u16; 8], 0).into()
                };
                UdpSocket::bind(any).await
            } else {
                UdpSocket::bind(addr).await
            }
            .map_err(|e| format!("{address}: {e}"))?;
            let describe = match socket.local_addr() {
                Ok(local) => format!("{address} (local {local})"),
                Err(_) => address.to_string(),
            };
            tokio::spawn(async move {
                let mut peer = out.then_some(addr);
                let mut buf = vec![0u8; 65536];
                loop {
                    tokio::select! {
                        r = socket.recv_from(&mut buf) => match r {
                            Ok((n, from)) => {
                                if !out {
                                    peer = Some(from);
                                }
                                if in_tx.send((buf[..n].to_vec(), true)).await.is_err() {
                                    break;
                                }
                            }
                            // ICMP port unreachable on a connectionless socket: the boat is not
                            // up yet; keep going.
                            Err(_) => tokio::time::sleep(Duration::from_millis(50)).await,
                        },
                        frame = out_rx.recv() => match frame {
                            Some(f) => {
                                if let Some(p) = peer {
                                    let _ = socket.send_to(&f, p).await;
                                }
                            }
                            None => break,
                        },
                    }
                }
            });
            Ok(LinkIo { rx, tx, describe })
        }
        LinkAddress::Serial { device, baud } => {
            let port = serialport::new(device, *baud)
                .timeout(Duration::from_millis(100))
                .open()
                .map_err(|e| format!("{address}: {e}"))?;
            let mut reader = port.try_clone().map_err(|e| format!("{address}: {e}"))?;
            let mut writer = port;
            std::thread::spawn(move || {
                let mut buf = [0u8; 1024];
                loop {
                    match reader.read(&mut buf) {
                        Ok(0) => {}
                        Ok(n) => {
                            if in_tx.blocking_send((buf[..n].to_vec(), false)).is_err() {
                                break;
                            }
                        }
                        Err(e) if e.kind() == std::io::ErrorKind::TimedOut => {
                            if in_tx.is_closed() {
                                break;
                            }
                        }
                        Err(_) => break,
                    }
                }
            });
            std::thread::spawn(move || {
                while let Some(f) = out_rx.blocking_recv() {
                    if writer.write_all(&f).is_err() {
                        break;
                    }
                }
            });
            Ok(LinkIo {
                rx,
                tx,
                describe: address.to_string(),
            })
        }
    }
}
