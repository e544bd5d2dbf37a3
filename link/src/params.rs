//! The parameter table and its protocol rules.
//!
//! The owner (the autopilot) builds a [`ParamTable`] of its parameters (names of at most 16
//! characters, values as `f32`, a MAVLink type, a range and an optional validator) from their
//! one declaration (`contract::params`) and hands it to the link. The link answers
//! PARAM_REQUEST_LIST / PARAM_REQUEST_READ itself.
//!
//! A PARAM_SET gets exactly one PARAM_VALUE, with the value in force after it. One the table
//! refuses by itself ([`ParamTable::check`]: type, range, validator) is answered at once with
//! the old value and a STATUSTEXT saying why. Any other goes to the owner as
//! `Uplink::ParamSet` with a [`ParamRequest`], and nothing is stored yet: the owner checks the
//! rules that tie parameters together and answers `Downlink::ParamAnswer` with the values in
//! force (the new value, or the old one and why), which the link stores and sends to the
//! asker. The control loop never waits.

use std::fmt;
use std::sync::Arc;

/// Longest parameter name.
pub const MAX_NAME_LEN: usize = 16;

/// MAV_PARAM_TYPE of a parameter (the value always travels as an `f32`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum ParamType {
    /// MAV_PARAM_TYPE_UINT8 (1).
    U8,
    /// MAV_PARAM_TYPE_INT8 (2).
    I8,
    /// MAV_PARAM_TYPE_UINT16 (3).
    U16,
    /// MAV_PARAM_TYPE_INT16 (4).
    I16,
    /// MAV_PARAM_TYPE_UINT32 (5).
    U32,
    /// MAV_PARAM_TYPE_INT32 (6).
    I32,
    /// MAV_PARAM_TYPE_REAL32 (9).
    F32,
}

impl ParamType {
    /// The MAV_PARAM_TYPE number.
    pub fn code(self) -> u8 {
        match self {
            Self::U8 => 1,
            Self::I8 => 2,
            Self::U16 => 3,
            Self::I16 => 4,
            Self::U32 => 5,
            Self::I32 => 6,
            Self::F32 => 9,
        }
    }

    fn is_integer(self) -> bool {
        self != Self::F32
    }
}

/// A validator: Ok, or the reason the value is refused.
pub type Validator = Arc<dyn Fn(f32) -> Result<(), String> + Send + Sync>;

/// One parameter.
#[derive(Clone)]
pub struct ParamDef {
    name: String,
    value: f32,
    ty: ParamType,
    min: f32,
    max: f32,
    validator: Option<Validator>,
}

impl fmt::Debug for ParamDef {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("ParamDef")
            .field("name", &self.name)
            .field("value", &self.value)
            .field("ty", &self.ty)
            .field("min", &self.min)
            .field("max", &self.max)
            .field("validator", &self.validator.is_some())
            .finish()
    }
}

impl ParamDef {
    /// A parameter with its current value, type and inclusive range.
    pub fn new(name: impl Into<String>, value: f32, ty: ParamType, min: f32, max: f32) -> Self {
        Self {
            name: name.into(),
            value,
            ty,
            min,
            max,
            validator: None,
        }
    }

    /// Adds a validator, called after the range check.
    pub fn with_validator(
        mut self,
        validator: impl Fn(f32) -> Result<(), String> + Send + Sync + 'static,
    ) -> Self {
        self.validator = Some(Arc::new(validator));
        self
    }

    /// Name.
    pub fn name(&self) -> &str {
        &self.name
    }
    /// Current value.
    pub fn value(&self) -> f32 {
        self.value
    }
    /// Type.
    pub fn ty(&self) -> ParamType {
        self.ty
    }
    /// Inclusive range.
    pub fn range(&self) -> (f32, f32) {
        (self.min, self.max)
    }

    /// Checks a candidate value.
    pub fn validate(&self, value: f32) -> Result<(), ParamError> {
        let name = || self.name.clone();
        if !value.is_finite() {
            return Err(ParamError::NotFinite { name: name() });
        }
        if self.ty.is_integer() && value.fract() != 0.0 {
            return Err(ParamError::NotInteger {
                name: name(),
                value,
            });
        }
        if value < self.min || value > self.max {
            return Err(ParamError::OutOfRange {
                name: name(),
                value,
                min: self.min,
                max: self.max,
            });
        }
        if let Some(v) = &self.validator {
            v(value).map_err(|reason| ParamError::Invalid {
                name: name(),
                reason,
            })?;
        }
        Ok(())
    }
}

/// Why a parameter could not be added or set.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ParamError {
    /// Empty, longer than 16 bytes, or not printable ASCII.
    #[error("parameter name {0:?}: 1 to 16 printable ASCII characters")]
    BadName(String),
    /// The name is already in the table.
    #[error("parameter {0} defined twice")]
    Duplicate(String),
    /// No such parameter.
    #[error("no parameter {0}")]
    Unknown(String),
    /// NaN or infinite.
    #[error("{name}: value not finite")]
    NotFinite {
        /// Parameter.
        name: String,
    },
    /// A fraction for an integer parameter.
    #[error("{name}: {value} is not an integer")]
    NotInteger {
        /// Parameter.
        name: String,
        /// Value refused.
        value: f32,
    },
    /// Outside the range.
    #[error("{name}: {value} outside {min}..={max}")]
    OutOfRange {
        /// Parameter.
        name: String,
        /// Value refused.
        value: f32,
        /// Lowest allowed.
        min: f32,
        /// Highest allowed.
        max: f32,
    },
    /// Refused by the parameter's validator.
    #[error("{name}: {reason}")]
    Invalid {
        /// Parameter.
        name: String,
        /// The validator's reason.
        reason: String,
    },
}

/// A PARAM_SET forwarded to the owner, awaiting its answer: the link remembers who asked.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct ParamRequest(pub u32);

/// The parameters, in a fixed order (the PARAM_VALUE index).
#[derive(Debug, Clone, Default)]
pub struct ParamTable {
    params: Vec<ParamDef>,
}

impl ParamTable {
    /// An empty table.
    pub fn new() -> Self {
        Self::default()
    }

    /// Adds a parameter; its name must be new and valid, and its value valid.
    pub fn add(&mut self, def: ParamDef) -> Result<(), ParamError> {
        let n = &def.name;
        if n.is_empty() || n.len() > MAX_NAME_LEN || !n.bytes().all(|b| b.is_ascii_graphic()) {
            return Err(ParamError::BadName(n.clone()));
        }
        if self.index_of(n).is_some() {
            return Err(ParamError::Duplicate(n.clone()));
        }
        def.validate(def.value)?;
        self.params.push(def);
        Ok(())
    }

    /// Number of parameters.
    pub fn len(&self) -> usize {
        self.params.len()
    }

    /// Whether the table is empty.
    pub fn is_empty(&self) -> bool {
        self.params.is_empty()
    }

    /// Index of a parameter by name.
    pub fn index_of(&self, name: &str) -> Option<usize> {
        self.params.iter().position(|p| p.name == name)
    }

    /// A parameter by index.
    pub fn get(&self, index: usize) -> Option<&ParamDef> {
        self.params.get(index)
    }

    /// A parameter by name.
    pub fn by_name(&self, name: &str) -> Option<&ParamDef> {
        self.params.iter().find(|p| p.name == name)
    }

    /// Every parameter, in index order.
    pub fn iter(&self) -> impl Iterator<Item = &ParamDef> {
        self.params.iter()
    }

    /// Checks a candidate value as [`ParamTable::set`] would, storing nothing; returns the
    /// parameter's index.
    pub fn check(&self, name: &str, value: f32) -> Result<usize, ParamError> {
        let index = self
            .index_of(name)
            .ok_or_else(|| ParamError::Unknown(name.into()))?;
        self.params[index].validate(value)?;
        Ok(index)
    }

    /// Sets a parameter after validation; returns its index. On error the old value stays.
    pub fn set(&mut self, name: &str, value: f32) -> Result<usize, ParamError> {
        let index = self
            .index_of(name)
            .ok_or_else(|| ParamError::Unknown(name.into()))?;
        let p = &mut self.params[index];
        p.validate(value)?;
        p.value = value;
        Ok(index)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn table() -> ParamTable {
        let mut t = ParamTable::new();
        t.add(ParamDef::new(
            "SEL_TIMEOUT",
            30.0,
            ParamType::F32,
            1.0,
            120.0,
        ))
        .expect("ok");
        t.add(
            ParamDef::new("RC_RUDDER_CH", 1.0, ParamType::U8, 1.0, 18.0).with_validator(|v| {
                if v == 5.0 {
                    Err("channel 5 is the mux".into())
                } else {
                    Ok(())
                }
            }),
        )
        .expect("ok");
        t
    }

    #[test]
    fn names_are_checked() {
        let mut t = table();
        let long = ParamDef::new("A_NAME_OF_17_CHAR", 0.0, ParamType::F32, 0.0, 1.0);
        assert!(matches!(t.add(long), Err(ParamError::BadName(_))));
        let sixteen = ParamDef::new("A_NAME_OF_16_CHR", 0.0, ParamType::F32, 0.0, 1.0);
        assert!(t.add(sixteen).is_ok());
        let dup = ParamDef::new("SEL_TIMEOUT", 3.0, ParamType::F32, 1.0, 120.0);
        assert!(matches!(t.add(dup), Err(ParamError::Duplicate(_))));
    }

    #[test]
    fn set_validates_and_keeps_the_old_value() {
        let mut t = table();
        assert_eq!(t.set("SEL_TIMEOUT", 20.0), Ok(0));
        assert!(matches!(
            t.set("SEL_TIMEOUT", 500.0),
            Err(ParamError::OutOfRange { .. })
        ));
        assert!(matches!(
            t.set("SEL_TIMEOUT", f32::NAN),
            Err(ParamError::NotFinite { .. })
        ));
        assert_eq!(t.by_name("SEL_TIMEOUT").map(ParamDef::value), Some(20.0));
        assert_eq!(t.check("SEL_TIMEOUT", 25.0), Ok(0));
        assert!(t.check("SEL_TIMEOUT", 500.0).is_err());
        assert_eq!(
            t.by_name("SEL_TIMEOUT").map(ParamDef::value),
            Some(20.0),
            "check stores nothing"
        );
        assert!(matches!(
            t.set("RC_RUDDER_CH", 2.5),
            Err(ParamError::NotInteger { .. })
        ));
        let e = t.set("RC_RUDDER_CH", 5.0).expect_err("validator refuses");
        assert_eq!(e.to_string(), "RC_RUDDER_CH: channel 5 is the mux");
        assert!(matches!(t.set("NOPE", 1.0), Err(ParamError::Unknown(_))));
    }
}
