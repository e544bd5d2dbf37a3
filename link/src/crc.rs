//! The MAVLink checksum: CRC-16/MCRF4XX (the "X.25" CRC of the MAVLink spec) and CRC_EXTRA.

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

/// One field of a message definition, as the CRC_EXTRA computation sees it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct FieldSpec {
    /// The MAVLink base type name, e.g. `"uint8_t"`, `"float"`, `"char"`.
    pub ty: &'static str,
    /// The field name.
    pub name: &'static str,
    /// Array length, 0 for a scalar.
    pub array_len: u8,
}

/// CRC_EXTRA of a message, computed as the MAVLink spec says: the CRC of the message name and a
/// space, then for every non-extension field in wire order its type, a space, its name, a space
/// and (arrays only) the array length as one byte; folded to 8 bits as `low ^ high`.
///
/// `fields` must be in wire order (sorted by type size, largest first, stable).
pub const fn crc_extra(name: &str, fields: &[FieldSpec]) -> u8 {
    let mut crc = Crc::new().push_all(name.as_bytes()).push(b' ');
    let mut i = 0;
    while i < fields.len() {
        let f = fields[i];
        crc = crc.push_all(f.ty.as_bytes()).push(b' ');
        crc = crc.push_all(f.name.as_bytes()).push(b' ');
        if f.array_len > 0 {
            crc = crc.push(f.array_len);
        }
        i += 1;
    }
    let v = crc.value();
    ((v & 0xFF) as u8) ^ ((v >> 8) as u8)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn check_value_of_crc16_mcrf4xx() {
        // The standard check value of CRC-16/MCRF4XX over "123456789".
        assert_eq!(Crc::new().push_all(b"123456789").value(), 0x6F91);
    }

    #[test]
    fn heartbeat_crc_extra_is_50() {
        let fields = [
            FieldSpec {
                ty: "uint32_t",
                name: "custom_mode",
                array_len: 0,
            },
            FieldSpec {
                ty: "uint8_t",
                name: "type",
                array_len: 0,
            },
            FieldSpec {
                ty: "uint8_t",
                name: "autopilot",
                array_len: 0,
            },
            FieldSpec {
                ty: "uint8_t",
                name: "base_mode",
                array_len: 0,
            },
            FieldSpec {
                ty: "uint8_t",
                name: "system_status",
                array_len: 0,
            },
            FieldSpec {
                ty: "uint8_t",
                name: "mavlink_version",
                array_len: 0,
            },
        ];
        assert_eq!(crc_extra("HEARTBEAT", &fields), 50);
    }
}
