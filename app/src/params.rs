//! The parameter editor's model: the list fed by PARAM_VALUE, local checks by type and range,
//! and the fate of each value sent (accepted, or refused when the boat echoes the old value).

use std::time::Duration;

/// How long a PARAM_SET waits for its PARAM_VALUE before it is reported unanswered.
pub const PARAM_SET_TIMEOUT: Duration = Duration::from_secs(3);

/// Ranges of the Windward parameters the console knows (name, min, max); others are checked by
/// type only.
pub const KNOWN_RANGES: &[(&str, f32, f32)] = &[
    ("HELM_RUD_LIM", 1.0, 90.0),
    ("HELM_BEAT_ANG", 20.0, 80.0),
    ("HELM_DONE_MAX", 60.0, 180.0),
    ("HELM_KP", 0.0, 10.0),
    ("HELM_KI", 0.0, 10.0),
    ("HELM_KD", 0.0, 10.0),
    ("HELM_I_LIM", 0.0, 90.0),
    ("SAIL_OUT_OFS", -1.0, 1.0),
    ("TACK_TIMEOUT", 1.0, 600.0),
    ("TACK_EXPLORE", 0.0, 1.0),
    ("TIA_ANGLE", 1.0, 179.0),
    ("TIA_DURATION", 0.0, 60.0),
    ("TACK_PROC1", 0.0, 32.0),
    ("TACK_PROC2", 0.0, 32.0),
    ("TACK_PROC3", 0.0, 32.0),
    ("TACK_PROC4", 0.0, 32.0),
    ("TACK_PROC5", 0.0, 32.0),
    ("TACK_PROC6", 0.0, 32.0),
    ("FS_GCS_TIMEOUT", 1.0, 120.0),
    ("FS_GCS_ACTION", 0.0, 10.0),
    ("FS_GCS_ALL", 0.0, 1.0),
    ("RC_TIMEOUT", 0.1, 10.0),
    ("RC_RUD_CH", 1.0, 18.0),
    ("RC_SHEET_CH", 1.0, 18.0),
];

/// What became of the last value sent for a parameter.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ParamStatus {
    /// Nothing sent.
    Idle,
    /// Sent, waiting for its PARAM_VALUE.
    Pending {
        /// The value asked for.
        requested: f32,
        /// When it was sent.
        since: Duration,
    },
    /// The boat took it.
    Accepted,
    /// The boat answered with another value (its old one).
    Refused {
        /// The value asked for.
        requested: f32,
    },
    /// No answer within [`PARAM_SET_TIMEOUT`].
    Unanswered {
        /// The value asked for.
        requested: f32,
    },
}

/// One parameter as the boat reported it.
#[derive(Debug, Clone, PartialEq)]
pub struct ParamEntry {
    /// Name.
    pub name: String,
    /// Value last reported.
    pub value: f32,
    /// MAV_PARAM_TYPE number.
    pub ty: u8,
    /// Index in the boat's table.
    pub index: u16,
    /// Fate of the last value sent.
    pub status: ParamStatus,
}

/// Integer range of a MAV_PARAM_TYPE, None for REAL32.
pub fn type_range(ty: u8) -> Option<(f64, f64)> {
    match ty {
        1 => Some((0.0, 255.0)),
        2 => Some((-128.0, 127.0)),
        3 => Some((0.0, 65535.0)),
        4 => Some((-32768.0, 32767.0)),
        5 => Some((0.0, 4_294_967_295.0)),
        6 => Some((-2_147_483_648.0, 2_147_483_647.0)),
        _ => None,
    }
}

/// Short name of a MAV_PARAM_TYPE.
pub fn type_name(ty: u8) -> &'static str {
    match ty {
        1 => "u8",
        2 => "i8",
        3 => "u16",
        4 => "i16",
        5 => "u32",
        6 => "i32",
        9 => "f32",
        _ => "?",
    }
}

impl ParamEntry {
    /// The inclusive range known for this parameter, if any.
    pub fn known_range(&self) -> Option<(f32, f32)> {
        KNOWN_RANGES
            .iter()
            .find(|(n, _, _)| *n == self.name)
            .map(|&(_, lo, hi)| (lo, hi))
    }

    /// Checks text typed for this parameter: the value to send, or why it is refused locally.
    pub fn check(&self, text: &str) -> Result<f32, String> {
        let v: f64 = text
            .trim()
            .parse()
            .map_err(|_| format!("{:?} is not a number", text.trim()))?;
        if !v.is_finite() {
            return Err("not a finite number".into());
        }
        if let Some((lo, hi)) = type_range(self.ty) {
            if v.fract() != 0.0 {
                return Err(format!(
                    "{} is an integer ({})",
                    self.name,
                    type_name(self.ty)
                ));
            }
            if v < lo || v > hi {
                return Err(format!(
                    "{} ({}) must be within [{lo}, {hi}]",
                    self.name,
                    type_name(self.ty)
                ));
            }
        }
        if let Some((lo, hi)) = self.known_range()
            && (v < f64::from(lo) || v > f64::from(hi))
        {
            return Err(format!("{} must be within [{lo}, {hi}]", self.name));
        }
        Ok(v as f32)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn entry(name: &str, ty: u8) -> ParamEntry {
        ParamEntry {
            name: name.into(),
            value: 1.0,
            ty,
            index: 0,
            status: ParamStatus::Idle,
        }
    }

    #[test]
    fn checks_type_and_range() {
        assert_eq!(entry("TACK_TIMEOUT", 9).check("25.5"), Ok(25.5));
        assert!(entry("TACK_TIMEOUT", 9).check("0.5").is_err());
        assert!(entry("TACK_EXPLORE", 9).check("1.5").is_err());
        assert!(entry("TACK_PROC1", 6).check("1.5").is_err());
        assert_eq!(entry("TACK_PROC1", 6).check("2"), Ok(2.0));
        assert!(entry("X", 1).check("300").is_err());
        assert!(entry("X", 9).check("abc").is_err());
        assert_eq!(entry("X", 9).check("1e3"), Ok(1000.0));
    }
}
