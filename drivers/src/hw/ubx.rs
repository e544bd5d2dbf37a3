//! The u-blox UBX binary protocol: frames, the configuration messages Windward sends
//! (CFG-PRT, CFG-MSG, CFG-RATE) and the acknowledgements (ACK-ACK, ACK-NAK). The navigation
//! solution NAV-PVT is decoded in [`super::nav_pvt`].
//!
//! A frame is `0xB5 0x62 class id len_lo len_hi payload ck_a ck_b`, the checksum being the
//! 8-bit Fletcher sum over class, id, length and payload.

use thiserror::Error;

/// The two sync characters.
pub const SYNC: [u8; 2] = [0xB5, 0x62];
/// The largest payload accepted when decoding, bytes. Real frames reach about 2 kB (a ZED-F9
/// NAV-SIG with 120 signals is 1,928 bytes, RXM-RAWX about 3 kB); a longer announced length is
/// a corrupted header or a false sync, and bounds what a stream buffers.
pub const MAX_PAYLOAD: usize = 8192;

/// Class CFG.
pub const CLASS_CFG: u8 = 0x06;
/// Class ACK.
pub const CLASS_ACK: u8 = 0x05;
/// Class of the standard NMEA messages (as addressed by CFG-MSG).
pub const CLASS_NMEA: u8 = 0xF0;
/// Class NAV.
pub const CLASS_NAV: u8 = 0x01;
/// NAV-PVT, the navigation solution.
pub const ID_NAV_PVT: u8 = 0x07;
/// CFG-PRT.
pub const ID_CFG_PRT: u8 = 0x00;
/// CFG-MSG.
pub const ID_CFG_MSG: u8 = 0x01;
/// CFG-RATE.
pub const ID_CFG_RATE: u8 = 0x08;
/// ACK-ACK.
pub const ID_ACK_ACK: u8 = 0x01;
/// ACK-NAK.
pub const ID_ACK_NAK: u8 = 0x00;

/// NMEA message ids within class 0xF0.
pub mod nmea_id {
    /// GGA.
    pub const GGA: u8 = 0x00;
    /// GLL.
    pub const GLL: u8 = 0x01;
    /// GSA.
    pub const GSA: u8 = 0x02;
    /// GSV.
    pub const GSV: u8 = 0x03;
    /// RMC.
    pub const RMC: u8 = 0x04;
    /// VTG.
    pub const VTG: u8 = 0x05;
    /// GRS.
    pub const GRS: u8 = 0x06;
    /// GST.
    pub const GST: u8 = 0x07;
    /// ZDA.
    pub const ZDA: u8 = 0x08;
    /// GBS.
    pub const GBS: u8 = 0x09;
    /// DTM.
    pub const DTM: u8 = 0x0A;
    /// GNS.
    pub const GNS: u8 = 0x0D;
    /// VLW.
    pub const VLW: u8 = 0x0F;
}

/// Why a UBX frame was refused.
#[derive(Debug, Clone, PartialEq, Eq, Error)]
pub enum UbxError {
    /// The frame does not start with 0xB5 0x62.
    #[error("missing UBX sync characters")]
    NoSync,
    /// Fewer bytes than the header and the length announce.
    #[error("UBX frame truncated")]
    Truncated,
    /// The announced payload is longer than [`MAX_PAYLOAD`].
    #[error("UBX payload length {0} too large")]
    TooLong(usize),
    /// The Fletcher checksum does not match.
    #[error("UBX checksum mismatch")]
    BadChecksum,
    /// A payload too large to encode (more than 65535 bytes).
    #[error("UBX payload too large to encode")]
    PayloadTooLarge,
}

/// One UBX frame.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct UbxFrame {
    /// Message class.
    pub class: u8,
    /// Message id.
    pub id: u8,
    /// Payload.
    pub payload: Vec<u8>,
}

/// The 8-bit Fletcher checksum of the bytes (class, id, length and payload).
pub fn fletcher(bytes: &[u8]) -> [u8; 2] {
    let (mut a, mut b) = (0u8, 0u8);
    for &x in bytes {
        a = a.wrapping_add(x);
        b = b.wrapping_add(a);
    }
    [a, b]
}

impl UbxFrame {
    /// A frame from its parts.
    pub fn new(class: u8, id: u8, payload: Vec<u8>) -> Self {
        Self { class, id, payload }
    }

    /// The bytes on the wire.
    pub fn encode(&self) -> Result<Vec<u8>, UbxError> {
        let len = u16::try_from(self.payload.len()).map_err(|_| UbxError::PayloadTooLarge)?;
        let mut out = Vec::with_capacity(8 + self.payload.len());
        out.extend_from_slice(&SYNC);
        out.push(self.class);
        out.push(self.id);
        out.extend_from_slice(&len.to_le_bytes());
        out.extend_from_slice(&self.payload);
        let ck = fletcher(&out[2..]);
        out.extend_from_slice(&ck);
        Ok(out)
    }

    /// Decodes exactly one frame (trailing bytes are ignored).
    pub fn decode(bytes: &[u8]) -> Result<Self, UbxError> {
        if bytes.len() < 2 || bytes[..2] != SYNC {
            return Err(UbxError::NoSync);
        }
        if bytes.len() < 6 {
            return Err(UbxError::Truncated);
        }
        let len = usize::from(u16::from_le_bytes([bytes[4], bytes[5]]));
        if len > MAX_PAYLOAD {
            return Err(UbxError::TooLong(len));
        }
        if bytes.len() < 8 + len {
            return Err(UbxError::Truncated);
        }
        let ck = fletcher(&bytes[2..6 + len]);
        if ck != [bytes[6 + len], bytes[7 + len]] {
            return Err(UbxError::BadChecksum);
        }
        Ok(Self {
            class: bytes[2],
            id: bytes[3],
            payload: bytes[6..6 + len].to_vec(),
        })
    }

    /// The acknowledgement this frame carries, if it is ACK-ACK or ACK-NAK.
    pub fn ack(&self) -> Option<Ack> {
        if self.class != CLASS_ACK || self.payload.len() != 2 {
            return None;
        }
        let key = (self.payload[0], self.payload[1]);
        match self.id {
            ID_ACK_ACK => Some(Ack::Ack(key)),
            ID_ACK_NAK => Some(Ack::Nak(key)),
            _ => None,
        }
    }

    /// `(class, id)`, the key an acknowledgement names.
    pub fn key(&self) -> (u8, u8) {
        (self.class, self.id)
    }
}

/// An acknowledgement of a CFG message, naming its `(class, id)`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Ack {
    /// ACK-ACK: the message was accepted.
    Ack((u8, u8)),
    /// ACK-NAK: the message was refused.
    Nak((u8, u8)),
}

/// CFG-MSG for the current port: send message `(class, id)` once every `rate` navigation
/// solutions (0 disables it).
pub fn cfg_msg(class: u8, id: u8, rate: u8) -> UbxFrame {
    UbxFrame::new(CLASS_CFG, ID_CFG_MSG, vec![class, id, rate])
}

/// CFG-RATE: a measurement every `meas_rate_ms`, a navigation solution every `nav_rate`
/// measurements, aligned to UTC (`time_ref` 0) or GPS time (1).
pub fn cfg_rate(meas_rate_ms: u16, nav_rate: u16, time_ref: u16) -> UbxFrame {
    let mut p = Vec::with_capacity(6);
    p.extend_from_slice(&meas_rate_ms.to_le_bytes());
    p.extend_from_slice(&nav_rate.to_le_bytes());
    p.extend_from_slice(&time_ref.to_le_bytes());
    UbxFrame::new(CLASS_CFG, ID_CFG_RATE, p)
}

/// The receiver port a CFG-PRT configures (the one Windward talks to).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum UbxPort {
    /// The DDC (I2C) port, at this 7-bit address.
    Ddc {
        /// The receiver's address, normally 0x42.
        address: u8,
    },
    /// UART1, 8 data bits, no parity, 1 stop bit, at this baud rate (kept as it is).
    Uart {
        /// Baud rate.
        baud: u32,
    },
}

/// Protocol mask bit of UBX in CFG-PRT.
pub const PROTO_UBX: u16 = 0x0001;
/// Protocol mask bit of NMEA in CFG-PRT.
pub const PROTO_NMEA: u16 = 0x0002;

/// CFG-PRT: UBX and NMEA both in and out on `port`, which keeps its address or baud rate.
pub fn cfg_prt(port: UbxPort) -> UbxFrame {
    let (id, mode, baud): (u8, u32, u32) = match port {
        UbxPort::Ddc { address } => (0, u32::from(address) << 1, 0),
        // charLen 8 bits (0b11 << 6), no parity (0b100 << 9), 1 stop bit.
        UbxPort::Uart { baud } => (1, 0x0000_08C0, baud),
    };
    let protocols = PROTO_UBX | PROTO_NMEA;
    let mut p = Vec::with_capacity(20);
    p.extend_from_slice(&[id, 0, 0, 0]);
    p.extend_from_slice(&mode.to_le_bytes());
    p.extend_from_slice(&baud.to_le_bytes());
    p.extend_from_slice(&protocols.to_le_bytes());
    p.extend_from_slice(&protocols.to_le_bytes());
    p.extend_from_slice(&[0, 0, 0, 0]);
    UbxFrame::new(CLASS_CFG, ID_CFG_PRT, p)
}

/// The NMEA messages Windward wants, one per navigation solution.
pub const ENABLED_NMEA: [u8; 4] = [nmea_id::GGA, nmea_id::VTG, nmea_id::RMC, nmea_id::ZDA];
/// The NMEA messages Windward switches off (the receiver's defaults and other common ones).
pub const DISABLED_NMEA: [u8; 9] = [
    nmea_id::GLL,
    nmea_id::GSA,
    nmea_id::GSV,
    nmea_id::GRS,
    nmea_id::GST,
    nmea_id::GBS,
    nmea_id::DTM,
    nmea_id::GNS,
    nmea_id::VLW,
];

/// The whole configuration of the Black Python's receiver, in order: the port (UBX and NMEA
/// out, CFG-PRT), the message set (disable the unused NMEA sentences; enable GGA, VTG, RMC,
/// ZDA as the fallback and NAV-PVT as the primary source) then the rate.
pub fn black_python_config(meas_rate_ms: u16, port: UbxPort) -> Vec<UbxFrame> {
    let mut v = vec![cfg_prt(port)];
    v.extend(DISABLED_NMEA.iter().map(|&id| cfg_msg(CLASS_NMEA, id, 0)));
    v.extend(ENABLED_NMEA.iter().map(|&id| cfg_msg(CLASS_NMEA, id, 1)));
    v.push(cfg_msg(CLASS_NAV, ID_NAV_PVT, 1));
    v.push(cfg_rate(meas_rate_ms, 1, 0));
    v
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn round_trip() {
        let f = cfg_rate(200, 1, 1);
        let bytes = f.encode().unwrap();
        assert_eq!(UbxFrame::decode(&bytes).unwrap(), f);
    }
}
