//! Link addresses in MAVLink's usual form.
//!
//! | form | meaning |
//! |---|---|
//! | `udpin:HOST:PORT` | bind `HOST:PORT` and listen; reply to every peer that has sent us something |
//! | `udpout:HOST:PORT` | send to `HOST:PORT` (from an ephemeral port); also read its replies |
//! | `serial:DEVICE[:BAUD]` | a serial port (e.g. a SiK radio), 57600 baud by default |
//!
//! HOST is an IP address or a name (`localhost`); an IPv6 address goes in brackets:
//! `udpin:[::1]:14550`. `udp:` is accepted as a synonym of `udpin:`.

use std::fmt;
use std::str::FromStr;

/// The serial speed when an address gives none.
pub const DEFAULT_BAUD: u32 = 57_600;

/// Where a link talks.
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
pub enum LinkAddress {
    /// Bind this address and listen.
    UdpIn(String),
    /// Send to this address.
    UdpOut(String),
    /// A serial device at a speed.
    Serial {
        /// Device path, e.g. `/dev/ttyUSB0`.
        device: String,
        /// Baud rate.
        baud: u32,
    },
}

/// Why an address could not be parsed.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum AddressError {
    /// No `kind:` prefix, or an unknown one.
    #[error(
        "link address {0:?}: expected udpin:HOST:PORT, udpout:HOST:PORT or serial:DEVICE[:BAUD]"
    )]
    UnknownKind(String),
    /// A UDP address without a port or host.
    #[error("link address {0:?}: expected HOST:PORT after the kind")]
    MissingPort(String),
    /// A port that is not a number in 1..=65535 (0 is allowed for udpin).
    #[error("link address {address:?}: bad port {port:?}")]
    BadPort {
        /// The address.
        address: String,
        /// The port text.
        port: String,
    },
    /// A baud rate that is not a positive number.
    #[error("link address {address:?}: bad baud rate {baud:?}")]
    BadBaud {
        /// The address.
        address: String,
        /// The baud text.
        baud: String,
    },
    /// A serial address without a device.
    #[error("link address {0:?}: no serial device")]
    MissingDevice(String),
}

fn host_port(address: &str, rest: &str, allow_zero: bool) -> Result<String, AddressError> {
    let (host, port) = rest
        .rsplit_once(':')
        .ok_or_else(|| AddressError::MissingPort(address.into()))?;
    if host.is_empty() {
        return Err(AddressError::MissingPort(address.into()));
    }
    let bad = || AddressError::BadPort {
        address: address.into(),
        port: port.into(),
    };
    let n: u16 = port.parse().map_err(|_| bad())?;
    if n == 0 && !allow_zero {
        return Err(bad());
    }
    Ok(format!("{host}:{n}"))
}

impl FromStr for LinkAddress {
    type Err = AddressError;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        let (kind, rest) = s
            .split_once(':')
            .ok_or_else(|| AddressError::UnknownKind(s.into()))?;
        match kind {
            "udpin" | "udp" => Ok(Self::UdpIn(host_port(s, rest, true)?)),
            "udpout" => Ok(Self::UdpOut(host_port(s, rest, false)?)),
            "serial" => {
                let (device, baud) = match rest.rsplit_once(':') {
                    Some((d, b)) if !b.is_empty() && b.bytes().all(|c| c.is_ascii_digit()) => {
                        let baud = b.parse::<u32>().ok().filter(|&n| n > 0).ok_or_else(|| {
                            AddressError::BadBaud {
                                address: s.into(),
                                baud: b.into(),
                            }
                        })?;
                        (d, baud)
                    }
                    Some((_, b)) if b.is_empty() => {
                        return Err(AddressError::BadBaud {
                            address: s.into(),
                            baud: b.into(),
                        });
                    }
                    _ => (rest, DEFAULT_BAUD),
                };
                if device.is_empty() {
                    return Err(AddressError::MissingDevice(s.into()));
                }
                Ok(Self::Serial {
                    device: device.into(),
                    baud,
                })
            }
            _ => Err(AddressError::UnknownKind(s.into())),
        }
    }
}

impl fmt::Display for LinkAddress {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::UdpIn(a) => write!(f, "udpin:{a}"),
            Self::UdpOut(a) => write!(f, "udpout:{a}"),
            Self::Serial { device, baud } => write!(f, "serial:{device}:{baud}"),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn p(s: &str) -> Result<LinkAddress, AddressError> {
        s.parse()
    }

    #[test]
    fn parses_the_three_kinds() {
        let udp_in = |a: &str| LinkAddress::UdpIn(a.into());
        let serial = |device: &str, baud| LinkAddress::Serial {
            device: device.into(),
            baud,
        };
        for (text, address) in [
            ("udpin:127.0.0.1:14550", udp_in("127.0.0.1:14550")),
            ("udpin:0.0.0.0:0", udp_in("0.0.0.0:0")),
            ("udp:[::1]:14550", udp_in("[::1]:14550")),
            (
                "udpout:localhost:14551",
                LinkAddress::UdpOut("localhost:14551".into()),
            ),
            (
                "serial:/dev/ttyUSB0:115200",
                serial("/dev/ttyUSB0", 115_200),
            ),
            ("serial:/dev/ttyUSB0", serial("/dev/ttyUSB0", 57_600)),
        ] {
            assert_eq!(p(text), Ok(address), "{text}");
        }
    }

    #[test]
    fn display_round_trips() {
        for s in [
            "udpin:127.0.0.1:14550",
            "udpout:10.0.0.2:14550",
            "serial:/dev/ttyAMA0:57600",
        ] {
            assert_eq!(p(s).map(|a| a.to_string()), Ok(s.to_string()));
        }
    }

    #[test]
    fn clear_errors() {
        assert!(matches!(
            p("tcp:1.2.3.4:5"),
            Err(AddressError::UnknownKind(_))
        ));
        assert!(matches!(p("14550"), Err(AddressError::UnknownKind(_))));
        assert!(matches!(
            p("udpin:127.0.0.1"),
            Err(AddressError::MissingPort(_))
        ));
        assert!(matches!(
            p("udpin::14550"),
            Err(AddressError::MissingPort(_))
        ));
        assert!(matches!(
            p("udpout:127.0.0.1:0"),
            Err(AddressError::BadPort { .. })
        ));
        assert!(matches!(
            p("udpin:127.0.0.1:99999"),
            Err(AddressError::BadPort { .. })
        ));
        assert!(matches!(
            p("serial:/dev/ttyUSB0:0"),
            Err(AddressError::BadBaud { .. })
        ));
        assert!(matches!(p("serial:"), Err(AddressError::MissingDevice(_))));
        let msg = p("udpin:127.0.0.1:x")
            .err()
            .map(|e| e.to_string())
            .unwrap_or_default();
        assert!(msg.contains("bad port"), "{msg}");
    }
}
