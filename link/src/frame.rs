//! MAVLink frames: the bytes around a payload (header, checksum, optional signature).
//!
//! MAVLink 2: `0xFD len incompat compat seq sysid compid msgid[3] payload crc[2] (signature[13])`;
//! MAVLink 1: `0xFE len seq sysid compid msgid payload crc[2]`. The checksum covers everything
//! after the start byte, then the message's CRC_EXTRA.

use crate::crc::Crc;
use crate::dialect::{self, DecodeError, Message};

/// Start byte of a MAVLink 2 frame.
pub const STX_V2: u8 = 0xFD;
/// Start byte of a MAVLink 1 frame.
pub const STX_V1: u8 = 0xFE;
/// Incompatibility flag: the frame is signed.
pub const IFLAG_SIGNED: u8 = 0x01;
/// Length of a MAVLink 2 header, start byte included.
pub const HEADER_LEN_V2: usize = 10;
/// Length of a MAVLink 1 header, start byte included.
pub const HEADER_LEN_V1: usize = 6;
/// Length of the signature block (link id, timestamp, signature).
pub const SIGNATURE_LEN: usize = 13;
/// Longest frame on the wire.
pub const MAX_FRAME_LEN: usize = HEADER_LEN_V2 + 255 + 2 + SIGNATURE_LEN;

/// Protocol version of a frame.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Version {
    /// MAVLink 1 (read only).
    V1,
    /// MAVLink 2.
    V2,
}

/// Who sent a frame, and its sequence number.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub struct Header {
    /// Sequence number, wrapping per sender.
    pub seq: u8,
    /// Sender's system id.
    pub sysid: u8,
    /// Sender's component id.
    pub compid: u8,
}

/// The signature block of a signed MAVLink 2 frame.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct Signature {
    /// Link id (one signing stream per sysid, compid, link id).
    pub link_id: u8,
    /// Timestamp, in 10 us units since 2015-01-01 00:00 UTC (48 bits).
    pub timestamp: u64,
    /// First 6 bytes of the SHA-256.
    pub value: [u8; 6],
}

/// One frame read off the wire, checksum verified; the raw bytes are kept for signature checks.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Frame {
    /// Protocol version.
    pub version: Version,
    /// Incompatibility flags (MAVLink 2; 0 for MAVLink 1).
    pub incompat_flags: u8,
    /// Compatibility flags (MAVLink 2; 0 for MAVLink 1).
    pub compat_flags: u8,
    /// Sender and sequence number.
    pub header: Header,
    /// Message id.
    pub msgid: u32,
    /// Signature block, when signed.
    pub signature: Option<Signature>,
    raw: Vec<u8>,
    payload_len: usize,
}

impl Frame {
    /// The payload as received (possibly truncated by MAVLink 2).
    pub fn payload(&self) -> &[u8] {
        let start = match self.version {
            Version::V1 => HEADER_LEN_V1,
            Version::V2 => HEADER_LEN_V2,
        };
        &self.raw[start..start + self.payload_len]
    }

    /// The whole frame's bytes.
    pub fn bytes(&self) -> &[u8] {
        &self.raw
    }

    /// The bytes the signature covers: header, payload, checksum, link id and timestamp
    /// (everything but the last 6 bytes). None for unsigned frames.
    pub fn signed_part(&self) -> Option<&[u8]> {
        self.signature.map(|_| &self.raw[..self.raw.len() - 6])
    }

    /// Decodes the payload into a [`Message`].
    pub fn message(&self) -> Result<Message, DecodeError> {
        Message::decode(self.msgid, self.payload())
    }

    pub(crate) fn from_raw(version: Version, raw: Vec<u8>, payload_len: usize) -> Self {
        match version {
            Version::V1 => Self {
                version,
                incompat_flags: 0,
                compat_flags: 0,
                header: Header {
                    seq: raw[2],
                    sysid: raw[3],
                    compid: raw[4],
                },
                msgid: u32::from(raw[5]),
                signature: None,
                raw,
                payload_len,
            },
            Version::V2 => {
                let incompat_flags = raw[2];
                let signature = (incompat_flags & IFLAG_SIGNED != 0).then(|| {
                    let s = &raw[raw.len() - SIGNATURE_LEN..];
                    let mut ts = [0u8; 8];
                    ts[..6].copy_from_slice(&s[1..7]);
                    let mut value = [0u8; 6];
                    value.copy_from_slice(&s[7..13]);
                    Signature {
                        link_id: s[0],
                        timestamp: u64::from_le_bytes(ts),
                        value,
                    }
                });
                Self {
                    version,
                    incompat_flags,
                    compat_flags: raw[3],
                    header: Header {
                        seq: raw[4],
                        sysid: raw[5],
                        compid: raw[6],
                    },
                    msgid: u32::from_le_bytes([raw[7], raw[8], raw[9], 0]),
                    signature,
                    raw,
                    payload_len,
                }
            }
        }
    }
}

/// Why a message could not be framed.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum EncodeError {
    /// The dialect does not know the message id, so it has no CRC_EXTRA.
    #[error("unknown message id {0}")]
    UnknownMessage(u32),
    /// A payload longer than 255 bytes.
    #[error("payload of {0} bytes, at most 255")]
    PayloadTooLong(usize),
}

/// Signs the bytes of a frame up to its checksum: returns the link id, the timestamp and the
/// 6-byte signature to append.
pub type SignFn<'a> = &'a mut dyn FnMut(&[u8]) -> (u8, u64, [u8; 6]);

/// Builds a MAVLink 2 frame; `sign` (when given) computes the 6-byte signature of the bytes
/// before it and returns it with the link id and timestamp it signed.
///
/// Trailing zero bytes of the payload are dropped (at least one byte is kept), as MAVLink 2 does.
pub fn encode_v2(
    header: Header,
    msgid: u32,
    payload: &[u8],
    sign: Option<SignFn<'_>>,
) -> Result<Vec<u8>, EncodeError> {
    let crc_extra = dialect::crc_extra(msgid).ok_or(EncodeError::UnknownMessage(msgid))?;
    if payload.len() > 255 {
        return Err(EncodeError::PayloadTooLong(payload.len()));
    }
    let mut len = payload.len();
    while len > 1 && payload[len - 1] == 0 {
        len -= 1;
    }
    let payload = &payload[..len];
    let incompat = if sign.is_some() { IFLAG_SIGNED } else { 0 };
    let id = msgid.to_le_bytes();
    let mut out = Vec::with_capacity(HEADER_LEN_V2 + len + 2 + SIGNATURE_LEN);
    out.extend_from_slice(&[
        STX_V2,
        len as u8,
        incompat,
        0,
        header.seq,
        header.sysid,
        header.compid,
        id[0],
        id[1],
        id[2],
    ]);
    out.extend_from_slice(payload);
    let crc = Crc::new().push_all(&out[1..]).push(crc_extra).value();
    out.extend_from_slice(&crc.to_le_bytes());
    if let Some(sign) = sign {
        // The signer sees header..crc followed by link id and timestamp; it returns them with
        // the signature, and we append all three.
        let (link_id, timestamp, value) = sign(&out);
        out.push(link_id);
        out.extend_from_slice(&timestamp.to_le_bytes()[..6]);
        out.extend_from_slice(&value);
    }
    Ok(out)
}

/// Builds a MAVLink 1 frame (for tests and old peers; Windward itself sends MAVLink 2).
pub fn encode_v1(header: Header, msgid: u8, payload: &[u8]) -> Result<Vec<u8>, EncodeError> {
    let crc_extra =
        dialect::crc_extra(u32::from(msgid)).ok_or(EncodeError::UnknownMessage(msgid.into()))?;
    if payload.len() > 255 {
        return Err(EncodeError::PayloadTooLong(payload.len()));
    }
    let mut out = Vec::with_capacity(HEADER_LEN_V1 + payload.len() + 2);
    out.extend_from_slice(&[
        STX_V1,
        payload.len() as u8,
        header.seq,
        header.sysid,
        header.compid,
        msgid,
    ]);
    out.extend_from_slice(payload);
    let crc = Crc::new().push_all(&out[1..]).push(crc_extra).value();
    out.extend_from_slice(&crc.to_le_bytes());
    Ok(out)
}

/// The MAVLink 2 frame of `msg` under `header`, signed with `signing` at `unix_now` (the wall
/// clock since the Unix epoch) when it is given: [`encode_v2`] of a [`Message`].
pub fn encode_message(
    header: Header,
    msg: &Message,
    signing: Option<&mut crate::signing::Signing>,
    unix_now: std::time::Duration,
) -> Result<Vec<u8>, EncodeError> {
    let payload = msg.encode();
    match signing {
        Some(s) => {
            let mut sign = |part: &[u8]| s.sign(unix_now, part);
            encode_v2(header, msg.id(), &payload, Some(&mut sign))
        }
        None => encode_v2(header, msg.id(), &payload, None),
    }
}

/// Frames the messages of one sender: its (system, component) ids and its own sequence number,
/// MAVLink 2, signed when a [`Signing`](crate::signing::Signing) is handed in. The boat
/// ([`crate::core::LinkCore`]) and the ground station ([`crate::connection::Connection`]) both
/// frame with it.
#[derive(Debug, Clone)]
pub struct Framer {
    sysid: u8,
    compid: u8,
    seq: u8,
}

impl Framer {
    /// A framer for the sender `sysid`, `compid`, starting at sequence number 0.
    pub fn new(sysid: u8, compid: u8) -> Self {
        Self {
            sysid,
            compid,
            seq: 0,
        }
    }

    /// The sender's (system, component) ids.
    pub fn ids(&self) -> (u8, u8) {
        (self.sysid, self.compid)
    }

    /// The frame of `msg` with the next sequence number, signed with `signing` at `unix_now`
    /// (the wall clock since the Unix epoch) when it is given. A message that cannot be framed
    /// uses no sequence number.
    pub fn frame(
        &mut self,
        msg: &Message,
        signing: Option<&mut crate::signing::Signing>,
        unix_now: std::time::Duration,
    ) -> Result<Vec<u8>, EncodeError> {
        let header = Header {
            seq: self.seq,
            sysid: self.sysid,
            compid: self.compid,
        };
        let bytes = encode_message(header, msg, signing, unix_now)?;
        self.seq = self.seq.wrapping_add(1);
        Ok(bytes)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::parser::FrameParser;

    #[test]
    fn a_framer_numbers_its_frames_and_names_its_sender() {
        let mut f = Framer::new(255, 190);
        let hb = Message::decode(0, &[0, 0, 0, 0, 6, 8, 0, 4, 3]).expect("heartbeat");
        let mut bytes = Vec::new();
        for _ in 0..300 {
            bytes.extend(
                f.frame(&hb, None, std::time::Duration::ZERO)
                    .expect("frames"),
            );
        }
        let frames: Vec<Frame> = FrameParser::new()
            .parse_all(&bytes)
            .into_iter()
            .map(|r| r.expect("whole"))
            .collect();
        assert_eq!(frames.len(), 300);
        assert_eq!(frames[299].header.seq, (299 % 256) as u8);
        assert!(
            frames
                .iter()
                .all(|fr| (fr.header.sysid, fr.header.compid) == (255, 190))
        );
        assert_eq!(f.ids(), (255, 190));
    }
}
