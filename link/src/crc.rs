//! The MAVLink checksum: CRC-16/MCRF4XX (the "X.25" CRC of the MAVLink spec). Each message's
//! CRC_EXTRA is the generated dialect's ([`crate::dialect::crc_extra`]).

/// Running MAVLink checksum (CRC-16/MCRF4XX, initial value 0xFFFF).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Crc(u16);

impl Default for Crc {
    fn default() -> Self {
        Self::new()
    }
}

impl Crc {
    /// A checksum over no bytes yet.
    pub const fn new() -> Self {
        Self(0xFFFF)
    }

    /// Adds one byte.
    pub const fn push(self, byte: u8) -> Self {
        let mut tmp = byte ^ (self.0 & 0xFF) as u8;
        tmp ^= tmp << 4;
        let tmp = tmp as u16;
        Self((self.0 >> 8) ^ (tmp << 8) ^ (tmp << 3) ^ (tmp >> 4))
    }

    /// Adds every byte of `bytes`.
    pub const fn push_all(mut self, bytes: &[u8]) -> Self {
        let mut i = 0;
        while i < bytes.len() {
            self = self.push(bytes[i]);
            i += 1;
        }
        self
    }

    /// The checksum so far.
    pub const fn value(self) -> u16 {
        self.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn check_value_of_crc16_mcrf4xx() {
        // The standard check value of CRC-16/MCRF4XX over "123456789".
        assert_eq!(Crc::new().push_all(b"123456789").value(), 0x6F91);
    }
}
