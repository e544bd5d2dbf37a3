//! Serial ports (feature `serial`): [`SerialLink`], a serialport port as a non-blocking
//! [`ByteLink`] for the supervised devices of [`super::device`].

use std::io::{ErrorKind, Write};
use std::time::Duration;

use serialport::SerialPort;

use super::device::ByteLink;

/// An open serial port (a UART, a USB adapter or a pseudo-terminal), raw, 8N1.
pub struct SerialLink {
    port: Box<dyn SerialPort>,
}

impl std::fmt::Debug for SerialLink {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("SerialLink")
            .field("name", &self.port.name())
            .finish()
    }
}

impl SerialLink {
    /// Opens `path` at `baud` (exclusively, with a 5 ms timeout on writes).
    pub fn open(path: &str, baud: u32) -> Result<Self, serialport::Error> {
        let port = serialport::new(path, baud)
            .timeout(Duration::from_millis(5))
            .open()?;
        Ok(Self { port })
    }
}

impl ByteLink for SerialLink {
    type Error = std::io::Error;

    fn send(&mut self, bytes: &[u8]) -> Result<(), std::io::Error> {
        self.port.write_all(bytes)
    }

    fn receive(&mut self, buf: &mut [u8]) -> Result<usize, std::io::Error> {
        let waiting = self.port.bytes_to_read().map_err(std::io::Error::from)?;
        let n = (waiting as usize).min(buf.len());
        if n == 0 {
            return Ok(0);
        }
        match self.port.read(&mut buf[..n]) {
            Ok(n) => Ok(n),
            Err(e) if matches!(e.kind(), ErrorKind::TimedOut | ErrorKind::WouldBlock) => Ok(0),
            Err(e) => Err(e),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_missing_port_is_an_error_naming_it() {
        let e = SerialLink::open("/nonexistent/windward-tty", 9600).expect_err("no such port");
        assert!(e.to_string().contains("No such file"), "{e}");
    }
}
