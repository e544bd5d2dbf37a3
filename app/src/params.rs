//! The parameter editor's model: the list fed by PARAM_VALUE, local checks by type and by the
//! parameter's one declaration (`contract::params`: range, named values, description, units),
//! and the fate of each value sent: accepted, refused (the boat answers its old value) or
//! changed (the boat took the request and answers another value in force, as TACK_PROC1 = 0
//! answered 2 when the procedure list closes up).

use contract::params::ParamSpec;

use std::time::Duration;

/// How long a PARAM_SET waits for its PARAM_VALUE before it is reported unanswered.
pub const PARAM_SET_TIMEOUT: Duration = Duration::from_secs(3);

/// What became of the last value sent for a parameter.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ParamStatus {
    /// Nothing sent.
    Idle,
    /// Sent, waiting for its PARAM_VALUE.
    Pending {
        /// The value asked for.
        requested: f32,
        /// The value before.
        previous: f32,
        /// When it was sent.
        since: Duration,
    },
    /// The boat took it.
    Accepted,
    /// The boat answered with its old value.
    Refused {
        /// The value asked for.
        requested: f32,
    },
    /// The boat answered with a value neither asked for nor the old one: the value in force
    /// after the request (it took it, and the rules that tie parameters together moved it).
    Changed {
        /// The value asked for.
        requested: f32,
        /// The value in force.
        got: f32,
    },
    /// No answer within [`PARAM_SET_TIMEOUT`].
    Unanswered {
        /// The value asked for.
        requested: f32,
        /// The value before.
        previous: f32,
    },
}

fn same(a: f32, b: f32) -> bool {
    (a - b).abs() <= f32::EPSILON * b.abs().max(1.0)
}

impl ParamStatus {
    /// The fate of a value `requested` over `previous` when the boat answers `got`.
    pub fn answered(requested: f32, previous: f32, got: f32) -> Self {
        if same(got, requested) {
            Self::Accepted
        } else if same(got, previous) {
            Self::Refused { requested }
        } else {
            Self::Changed { requested, got }
        }
    }

    /// As the editor shows it (empty when nothing was sent).
    pub fn label(&self) -> String {
        match *self {
            Self::Idle => String::new(),
            Self::Pending { requested, .. } => format!("sent {requested}"),
            Self::Accepted => "accepted".into(),
            Self::Refused { requested } => format!("REFUSED {requested}"),
            Self::Changed { requested, got } => format!("asked {requested}, changed to {got}"),
            Self::Unanswered { requested, .. } => format!("no answer {requested}"),
        }
    }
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
    /// The parameter's declaration, when it is one of Windward's.
    pub fn spec(&self) -> Option<&'static ParamSpec> {
        contract::params::spec(&self.name)
    }

    /// The inclusive range declared for this parameter, if any.
    pub fn known_range(&self) -> Option<(f32, f32)> {
        self.spec().map(|s| (s.min as f32, s.max as f32))
    }

    /// One line about the parameter for the editor: its description, units and the name of
    /// its value (`1st procedure tried; 1 = BasicTack`); None when it is not declared.
    pub fn about(&self) -> Option<String> {
        let s = self.spec()?;
        let mut line = s.description.to_string();
        if !s.units.is_empty() {
            line.push_str(&format!(" ({})", s.units));
        }
        if let Some(name) = s.value_name(f64::from(self.value)) {
            line.push_str(&format!("; {} = {name}", self.value));
        }
        Some(line)
    }

    /// The declared default, its name when it has one: `30`, `1 BasicTack`.
    pub fn default_text(&self) -> Option<String> {
        let s = self.spec()?;
        Some(match s.value_name(s.default) {
            Some(n) => format!("{} {n}", s.default),
            None => s.default.to_string(),
        })
    }

    /// The value with its name when it has one: `2 TackSheetOut`, `25.5`.
    pub fn value_text(&self) -> String {
        let v = crate::paramfile::value_text(self.value, self.ty);
        match self
            .spec()
            .and_then(|s| s.value_name(f64::from(self.value)))
        {
            Some(n) => format!("{v} {n}"),
            None => v,
        }
    }

    /// The named values to choose from (`0 none`, `1 BasicTack`, ...), empty when any value
    /// in the range goes.
    pub fn choices(&self) -> Vec<(i32, &'static str)> {
        self.spec().map(|s| s.named_values()).unwrap_or_default()
    }

    /// The choice after the one `text` holds (the first when it holds none), cycling.
    pub fn next_choice(&self, text: &str) -> Option<(i32, &'static str)> {
        let choices = self.choices();
        let at = text
            .trim()
            .parse::<f64>()
            .ok()
            .and_then(|v| choices.iter().position(|(c, _)| f64::from(*c) == v));
        let next = at.map_or(0, |i| (i + 1) % choices.len().max(1));
        choices.get(next).copied()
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
        if let Some(spec) = self.spec() {
            // Checked as the boat checks it: as the f32 that travels.
            spec.check(f64::from(v as f32))
                .map_err(|why| format!("{} {why}", self.name))?;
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

    /// The console's ranges are the declaration's: main's own copy let HELM_RUD_LIM 60 and
    /// TACK_PROC1 9 through, and FS_GCS_ACTION 7.
    #[test]
    fn checks_by_the_one_declaration() {
        for s in contract::params::SPECS {
            let ty = match s.kind {
                contract::params::ParamKind::Float => 9,
                contract::params::ParamKind::Int => 6,
            };
            let e = entry(s.name, ty);
            assert_eq!(e.known_range(), Some((s.min as f32, s.max as f32)));
            assert_eq!(e.check(&s.default.to_string()), Ok(s.default as f32));
            let above = if ty == 6 { s.max + 1.0 } else { s.max + 0.01 };
            assert!(e.check(&above.to_string()).is_err(), "{} = {above}", s.name);
        }
        assert_eq!(
            entry("HELM_RUD_LIM", 9).check("60"),
            Err("HELM_RUD_LIM must be within [1, 40], got 60".into())
        );
        assert!(entry("TACK_PROC1", 6).check("9").is_err());
        assert_eq!(
            entry("FS_GCS_ACTION", 6).check("7"),
            Err("FS_GCS_ACTION must be one of 0 none, 4 Hold, 10 Auto, got 7".into())
        );
    }

    #[test]
    fn an_answer_is_accepted_refused_or_changed() {
        assert_eq!(
            ParamStatus::answered(25.0, 30.0, 25.0),
            ParamStatus::Accepted
        );
        assert_eq!(
            ParamStatus::answered(25.0, 30.0, 30.0),
            ParamStatus::Refused { requested: 25.0 }
        );
        let changed = ParamStatus::answered(0.0, 1.0, 2.0);
        assert_eq!(
            changed,
            ParamStatus::Changed {
                requested: 0.0,
                got: 2.0
            }
        );
        assert_eq!(changed.label(), "asked 0, changed to 2");
        assert!(!changed.label().contains("REFUSED"));
    }

    #[test]
    fn named_values_are_offered_in_turn() {
        let e = entry("FS_GCS_ACTION", 6);
        assert_eq!(e.choices(), vec![(0, "none"), (4, "Hold"), (10, "Auto")]);
        assert_eq!(e.next_choice("4"), Some((10, "Auto")));
        assert_eq!(e.next_choice("10"), Some((0, "none")));
        assert_eq!(e.next_choice(""), Some((0, "none")));
        assert_eq!(
            entry("TACK_PROC2", 6).next_choice("1"),
            Some((2, "TackSheetOut"))
        );
        assert_eq!(entry("TACK_TIMEOUT", 9).next_choice("1"), None);
        assert_eq!(
            entry("TACK_PROC1", 6).default_text().as_deref(),
            Some("1 BasicTack")
        );
        let mut p = entry("TACK_PROC1", 6);
        p.value = 2.0;
        assert_eq!(p.value_text(), "2 TackSheetOut");
    }

    #[test]
    fn says_what_a_parameter_is() {
        let mut e = entry("TACK_PROC1", 6);
        assert_eq!(
            e.about().as_deref(),
            Some("1st procedure tried; 1 = BasicTack")
        );
        e.name = "TACK_TIMEOUT".into();
        e.value = 30.0;
        assert_eq!(e.about().as_deref(), Some("tack attempt timeout (s)"));
        e.name = "X".into();
        assert_eq!(e.about(), None);
    }
}
