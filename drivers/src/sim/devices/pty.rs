//! Pseudo-terminals for the emulated devices (feature `serial`): the device writes on the
//! master side, the driver opens the slave side as the serial port it is, by a stable path
//! (a symbolic link, as `socat`'s `link=` makes one).
//!
//! The master never blocks (it is non-blocking): what does not fit in the line discipline's
//! 4 KiB input buffer (about: the kernel moves bytes there a moment after a write, so a
//! burst may pass into its 64 KiB staging buffers first) is dropped and counted, as a UART drops what nobody reads. The emulator keeps a slave
//! descriptor of its own open (never read), so that the pty lives on while the driver closes
//! and reopens it; dropping a [`Pty`] closes both ends and removes its link, which the driver
//! sees as a device unplugged.

use std::io::{ErrorKind, Read, Write};
use std::os::fd::AsRawFd;
use std::path::{Path, PathBuf};
use std::time::Duration;

use serialport::{SerialPort, TTYPort};
use thiserror::Error;

/// Bytes the slave side's input buffer holds (Linux's N_TTY).
pub const INPUT_BUFFER: usize = 4096;

/// Why a pseudo-terminal could not be made.
#[derive(Debug, Error)]
pub enum PtyError {
    /// The system refused a pty.
    #[error("cannot open a pseudo-terminal: {0}")]
    Open(#[from] serialport::Error),
    /// The pty's master side could not be made non-blocking.
    #[error("cannot make a pseudo-terminal non-blocking: {0}")]
    NonBlocking(#[from] nix::Error),
    /// The link path is taken by something that is not a symbolic link.
    #[error("{0}: exists and is not a symbolic link; refusing to replace it")]
    Occupied(PathBuf),
    /// The link could not be made.
    #[error("{0}: cannot make the link: {1}")]
    Link(PathBuf, std::io::Error),
}

/// One pseudo-terminal pair.
pub struct Pty {
    master: TTYPort,
    _keeper: TTYPort,
    slave: PathBuf,
    link: Option<PathBuf>,
    dropped: u64,
    accepted: u64,
}

impl std::fmt::Debug for Pty {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Pty")
            .field("slave", &self.slave)
            .field("link", &self.link)
            .field("dropped", &self.dropped)
            .finish()
    }
}

impl Pty {
    /// A new pty; with `link`, a symbolic link there points at its slave side (an existing
    /// symbolic link is replaced, anything else is refused).
    pub fn open(link: Option<&Path>) -> Result<Self, PtyError> {
        let (mut master, keeper) = TTYPort::pair()?;
        master.set_timeout(Duration::ZERO)?;
        nix::fcntl::fcntl(
            master.as_raw_fd(),
            nix::fcntl::FcntlArg::F_SETFL(nix::fcntl::OFlag::O_NONBLOCK),
        )?;
        let slave = PathBuf::from(keeper.name().unwrap_or_default());
        if let Some(l) = link {
            make_link(&slave, l)?;
        }
        Ok(Self {
            master,
            _keeper: keeper,
            slave,
            link: link.map(Path::to_path_buf),
            dropped: 0,
            accepted: 0,
        })
    }

    /// The path a driver opens: the link, or the slave device itself.
    pub fn path(&self) -> &Path {
        self.link.as_deref().unwrap_or(&self.slave)
    }

    /// The slave device (`/dev/pts/N`).
    pub fn slave(&self) -> &Path {
        &self.slave
    }

    /// Bytes dropped because the driver did not read them.
    pub fn dropped(&self) -> u64 {
        self.dropped
    }

    /// Bytes accepted for the driver since the pty was made (written, not dropped).
    pub fn accepted(&self) -> u64 {
        self.accepted
    }

    /// Sends bytes to the driver; what does not fit is dropped (see [`Pty::dropped`]).
    pub fn write(&mut self, bytes: &[u8]) {
        if bytes.is_empty() {
            return;
        }
        let waiting = self._keeper.bytes_to_read().unwrap_or(0) as usize;
        let room = INPUT_BUFFER.saturating_sub(waiting + 1);
        let n = bytes.len().min(room);
        let written = match self.master.write(&bytes[..n]) {
            Ok(w) => w,
            Err(e) if matches!(e.kind(), ErrorKind::TimedOut | ErrorKind::WouldBlock) => 0,
            Err(_) => 0,
        };
        self.accepted += written as u64;
        self.dropped += (bytes.len() - written) as u64;
    }

    /// Reads what the driver sent, without blocking.
    pub fn read(&mut self, buf: &mut [u8]) -> usize {
        let waiting = self.master.bytes_to_read().unwrap_or(0) as usize;
        let n = waiting.min(buf.len());
        if n == 0 {
            return 0;
        }
        self.master.read(&mut buf[..n]).unwrap_or(0)
    }
}

impl Drop for Pty {
    fn drop(&mut self) {
        if let Some(l) = &self.link
            && std::fs::read_link(l).is_ok_and(|t| t == self.slave)
        {
            let _ = std::fs::remove_file(l);
        }
    }
}

/// Points `link` at `target` atomically (a temporary link renamed over it).
fn make_link(target: &Path, link: &Path) -> Result<(), PtyError> {
    match std::fs::symlink_metadata(link) {
        Ok(m) if !m.file_type().is_symlink() => return Err(PtyError::Occupied(link.into())),
        _ => {}
    }
    let mut tmp = link.as_os_str().to_owned();
    tmp.push(format!(".{}.tmp", std::process::id()));
    let tmp = PathBuf::from(tmp);
    let _ = std::fs::remove_file(&tmp);
    std::os::unix::fs::symlink(target, &tmp).map_err(|e| PtyError::Link(link.into(), e))?;
    std::fs::rename(&tmp, link).map_err(|e| {
        let _ = std::fs::remove_file(&tmp);
        PtyError::Link(link.into(), e)
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::hw::device::ByteLink;
    use crate::hw::serial::SerialLink;

    fn dir(name: &str) -> PathBuf {
        let d = std::env::temp_dir().join(format!("windward-pty-{name}-{}", std::process::id()));
        std::fs::create_dir_all(&d).expect("temp dir");
        d
    }

    fn wait_receive(link: &mut SerialLink, want: usize) -> Vec<u8> {
        let mut got = Vec::new();
        let mut buf = [0u8; 256];
        for _ in 0..200 {
            let n = link.receive(&mut buf).expect("receive");
            got.extend_from_slice(&buf[..n]);
            if got.len() >= want {
                break;
            }
            std::thread::sleep(Duration::from_millis(1));
        }
        got
    }

    #[test]
    fn bytes_cross_both_ways_through_the_link() {
        let d = dir("cross");
        let l = d.join("gps");
        let mut pty = Pty::open(Some(&l)).expect("pty");
        let mut port = SerialLink::open(&l.to_string_lossy(), 9600).expect("open the link");
        pty.write(b"$GPTXT\r\n\x00\xff");
        assert_eq!(wait_receive(&mut port, 10), b"$GPTXT\r\n\x00\xff");
        port.send(&[0xB5, 0x62, 0x0A]).expect("send");
        let mut buf = [0u8; 16];
        let mut n = 0;
        for _ in 0..200 {
            n += pty.read(&mut buf[n..]);
            if n >= 3 {
                break;
            }
            std::thread::sleep(Duration::from_millis(1));
        }
        assert_eq!(&buf[..n], &[0xB5, 0x62, 0x0A]);
        drop(pty);
        assert!(!l.exists(), "the link goes with the pty");
        let _ = std::fs::remove_dir_all(&d);
    }

    #[test]
    fn unread_bytes_are_dropped_not_blocking() {
        let mut pty = Pty::open(None).expect("pty");
        // 256 kB that nobody reads: returns (the master is non-blocking) and keeps at most
        // the kernel's buffers' worth (4 KiB plus the staging buffers' 64 KiB).
        for _ in 0..256 {
            pty.write(&[b'x'; 1000]);
        }
        let passed = 256_000 - pty.dropped();
        assert!((1..=70_000).contains(&passed), "{passed}");
    }

    #[test]
    fn a_file_in_the_way_is_refused() {
        let d = dir("occupied");
        let l = d.join("imu");
        std::fs::write(&l, b"keep me").expect("write");
        let e = Pty::open(Some(&l)).expect_err("occupied");
        assert!(e.to_string().contains("not a symbolic link"), "{e}");
        assert_eq!(std::fs::read(&l).expect("still there"), b"keep me");
        let _ = std::fs::remove_dir_all(&d);
    }
}
