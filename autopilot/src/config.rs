//! The boat configuration: one TOML file (`assets/boat.toml` by default) holding every helming
//! parameter, read with serde and validated.
//!
//! Unknown keys are refused (a typo must not silently fall back to a default); missing keys take
//! the defaults documented on each field. Every error names the file, the key and the rule.

use crate::helm::pid::PidGains;
use crate::helm::procedure::{self, ProcedureParams};
use crate::helm::sail::SailTable;
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// Every parameter of the boat's helming.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields, default)]
pub struct BoatConfig {
    /// Heading control and completion of a change of tack.
    pub helm: HelmConfig,
    /// Sail trim.
    pub sail: SailConfig,
    /// The tack procedures and their selection.
    pub tack: TackConfig,
}

/// `[helm]`: heading control and when a change of tack is complete.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct HelmConfig {
    /// Rudder limit, degrees either side (40).
    pub rudder_limit_deg: f64,
    /// Beating angle: the lower bound of the completion window, degrees (50).
    pub beating_angle_deg: f64,
    /// Upper bound of the completion window, degrees (120).
    pub completion_max_deg: f64,
    /// `[helm.pid]`: the heading PID.
    pub pid: PidGains,
}

impl Default for HelmConfig {
    fn default() -> Self {
        Self {
            rudder_limit_deg: 40.0,
            beating_angle_deg: 50.0,
            completion_max_deg: 120.0,
            pid: PidGains::default(),
        }
    }
}

/// `[sail]`: the sail table and the easing used by the procedures that sheet out.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SailConfig {
    /// `[angle, sheet]` points: apparent wind angle folded to 0..180 deg -> sheet in [0, 1].
    pub table: Vec<[f64; 2]>,
    /// Added to the table's sheet by TackSheetOut and BasicJibe (0.2).
    pub sheet_out_offset: f64,
}

impl Default for SailConfig {
    fn default() -> Self {
        Self {
            table: SailTable::default().points().to_vec(),
            sheet_out_offset: 0.2,
        }
    }
}

/// `[tack]`: the procedures, their order and the selector's parameters.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct TackConfig {
    /// Seconds after which an attempt counts as failed (30, the paper's trial).
    pub timeout_s: f64,
    /// Exploration coefficient in [0, 1] (0.3, the paper's trial).
    pub exploration: f64,
    /// The procedure list in its initial order, by name.
    pub procedures: Vec<String>,
    /// `[tack.increase_angle_to_wind]`: TackIncreaseAngleToWind's bear-away.
    pub increase_angle_to_wind: IncreaseAngleConfig,
}

impl Default for TackConfig {
    fn default() -> Self {
        Self {
            timeout_s: 30.0,
            exploration: 0.3,
            procedures: procedure::NAMES.iter().map(|s| s.to_string()).collect(),
            increase_angle_to_wind: IncreaseAngleConfig::default(),
        }
    }
}

/// `[tack.increase_angle_to_wind]`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct IncreaseAngleConfig {
    /// Apparent wind angle held while bearing away, degrees (80).
    pub angle_deg: f64,
    /// How long it is held before tacking, seconds (4).
    pub duration_s: f64,
}

impl Default for IncreaseAngleConfig {
    fn default() -> Self {
        Self {
            angle_deg: 80.0,
            duration_s: 4.0,
        }
    }
}

/// A configuration that could not be used.
#[derive(Debug, thiserror::Error)]
pub enum ConfigError {
    /// The file could not be read.
    #[error("{path}: cannot read: {source}")]
    Io {
        /// The file.
        path: PathBuf,
        /// The cause.
        source: std::io::Error,
    },
    /// The file is not valid TOML for this schema (the message names the key and line).
    #[error("{path}: {message}")]
    Parse {
        /// The file.
        path: PathBuf,
        /// What the TOML reader said.
        message: String,
    },
    /// A value breaks a rule.
    #[error("{path}: {key}: {rule}")]
    Invalid {
        /// The file.
        path: PathBuf,
        /// The key, e.g. `tack.exploration`.
        key: String,
        /// The rule broken and the value found.
        rule: String,
    },
}

impl BoatConfig {
    /// Reads and validates a configuration file.
    pub fn load(path: impl AsRef<Path>) -> Result<Self, ConfigError> {
        let path = path.as_ref();
        let text = std::fs::read_to_string(path).map_err(|source| ConfigError::Io {
            path: path.to_path_buf(),
            source,
        })?;
        Self::from_toml_str(&text, path)
    }

    /// Parses and validates configuration text; `path` names it in errors.
    pub fn from_toml_str(text: &str, path: impl AsRef<Path>) -> Result<Self, ConfigError> {
        let path = path.as_ref();
        let config: BoatConfig = toml::from_str(text).map_err(|e| ConfigError::Parse {
            path: path.to_path_buf(),
            message: e.to_string().trim_end().to_string(),
        })?;
        config
            .validate()
            .map_err(|(key, rule)| ConfigError::Invalid {
                path: path.to_path_buf(),
                key,
                rule,
            })?;
        Ok(config)
    }

    /// Checks every rule; on failure returns the key and the rule broken.
    pub fn validate(&self) -> Result<(), (String, String)> {
        fn bad(key: &str, rule: String) -> Result<(), (String, String)> {
            Err((key.to_string(), rule))
        }
        let finite = |key: &str, v: f64| {
            if v.is_finite() {
                Ok(())
            } else {
                bad(key, format!("must be a finite number, got {v}"))
            }
        };
        let h = &self.helm;
        finite("helm.rudder_limit_deg", h.rudder_limit_deg)?;
        if !(h.rudder_limit_deg > 0.0 && h.rudder_limit_deg <= 90.0) {
            bad(
                "helm.rudder_limit_deg",
                format!("must be within (0, 90], got {}", h.rudder_limit_deg),
            )?;
        }
        finite("helm.beating_angle_deg", h.beating_angle_deg)?;
        finite("helm.completion_max_deg", h.completion_max_deg)?;
        if !(h.beating_angle_deg > 0.0 && h.beating_angle_deg < h.completion_max_deg) {
            bad(
                "helm.beating_angle_deg",
                format!(
                    "must be > 0 and below helm.completion_max_deg ({}), got {}",
                    h.completion_max_deg, h.beating_angle_deg
                ),
            )?;
        }
        if h.completion_max_deg > 180.0 {
            bad(
                "helm.completion_max_deg",
                format!("must be at most 180, got {}", h.completion_max_deg),
            )?;
        }
        finite("helm.pid.kp", h.pid.kp)?;
        finite("helm.pid.ki", h.pid.ki)?;
        finite("helm.pid.kd", h.pid.kd)?;
        finite("helm.pid.integral_limit_deg", h.pid.integral_limit_deg)?;
        if h.pid.integral_limit_deg < 0.0 {
            bad(
                "helm.pid.integral_limit_deg",
                format!("must be >= 0, got {}", h.pid.integral_limit_deg),
            )?;
        }
        if let Err(e) = SailTable::new(self.sail.table.clone()) {
            bad("sail.table", e.to_string())?;
        }
        finite("sail.sheet_out_offset", self.sail.sheet_out_offset)?;
        if !(-1.0..=1.0).contains(&self.sail.sheet_out_offset) {
            bad(
                "sail.sheet_out_offset",
                format!("must be within [-1, 1], got {}", self.sail.sheet_out_offset),
            )?;
        }
        let t = &self.tack;
        if !(t.timeout_s.is_finite() && t.timeout_s > 0.0) {
            bad(
                "tack.timeout_s",
                format!("must be a positive number of seconds, got {}", t.timeout_s),
            )?;
        }
        if !(t.exploration.is_finite() && (0.0..=1.0).contains(&t.exploration)) {
            bad(
                "tack.exploration",
                format!("must be within [0, 1], got {}", t.exploration),
            )?;
        }
        if t.procedures.is_empty() {
            bad(
                "tack.procedures",
                format!(
                    "must name at least one procedure (known: {})",
                    procedure::NAMES.join(", ")
                ),
            )?;
        }
        for (i, name) in t.procedures.iter().enumerate() {
            let key = format!("tack.procedures[{i}]");
            if !procedure::NAMES.contains(&name.as_str()) {
                bad(
                    &key,
                    format!(
                        "unknown procedure {name:?} (known: {})",
                        procedure::NAMES.join(", ")
                    ),
                )?;
            }
            if t.procedures[..i].contains(name) {
                bad(&key, format!("duplicate procedure {name:?}"))?;
            }
        }
        let ia = &t.increase_angle_to_wind;
        if !(ia.angle_deg.is_finite() && ia.angle_deg > 0.0 && ia.angle_deg < 180.0) {
            bad(
                "tack.increase_angle_to_wind.angle_deg",
                format!("must be within (0, 180), got {}", ia.angle_deg),
            )?;
        }
        if !(ia.duration_s.is_finite() && ia.duration_s >= 0.0) {
            bad(
                "tack.increase_angle_to_wind.duration_s",
                format!("must be a number of seconds >= 0, got {}", ia.duration_s),
            )?;
        }
        Ok(())
    }

    /// The sail table (validated by [`BoatConfig::validate`]; the default table if not).
    pub fn sail_table(&self) -> SailTable {
        SailTable::new(self.sail.table.clone()).unwrap_or_default()
    }

    /// The parameters the procedures read.
    pub fn procedure_params(&self) -> ProcedureParams {
        ProcedureParams {
            sheet_out_offset: self.sail.sheet_out_offset,
            bear_away_angle_deg: self.tack.increase_angle_to_wind.angle_deg,
            bear_away_duration_s: self.tack.increase_angle_to_wind.duration_s,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn err(text: &str) -> String {
        match BoatConfig::from_toml_str(text, "boat.toml") {
            Ok(_) => panic!("accepted: {text}"),
            Err(e) => e.to_string(),
        }
    }

    #[test]
    fn the_default_file_is_the_default_config() {
        let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../assets/boat.toml");
        let c = BoatConfig::load(path).expect("assets/boat.toml");
        assert_eq!(c, BoatConfig::default());
    }

    #[test]
    fn empty_file_takes_defaults() {
        let c = BoatConfig::from_toml_str("", "x.toml").expect("defaults");
        assert_eq!(c.tack.procedures.len(), 4);
        assert_eq!(c.helm.pid.kp, 0.5);
    }

    #[test]
    fn errors_name_the_key_and_the_rule() {
        let e = err("[tack]\nexploration = 1.5\n");
        assert!(
            e.starts_with("boat.toml: tack.exploration: must be within [0, 1]"),
            "{e}"
        );
        let e = err("[tack]\ntimeout_s = 0\n");
        assert!(e.contains("tack.timeout_s: must be a positive"), "{e}");
        let e = err("[tack]\nprocedures = []\n");
        assert!(e.contains("tack.procedures: must name at least one"), "{e}");
        let e = err("[tack]\nprocedures = [\"BasicTack\", \"Roll\"]\n");
        assert!(
            e.contains("tack.procedures[1]: unknown procedure \"Roll\""),
            "{e}"
        );
        let e = err("[tack]\nprocedures = [\"BasicTack\", \"BasicTack\"]\n");
        assert!(e.contains("tack.procedures[1]: duplicate"), "{e}");
        let e = err("[sail]\ntable = [[0, 0], [90, 0.5], [80, 0.6]]\n");
        assert!(
            e.contains("sail.table: point 2: angle 80 must be greater"),
            "{e}"
        );
        let e = err("[sail]\ntable = [[0, 0], [90, 1.2]]\n");
        assert!(
            e.contains("sail.table: point 1: sheet 1.2 must be within [0, 1]"),
            "{e}"
        );
        let e = err("[helm.pid]\nkp = nan\n");
        assert!(e.contains("helm.pid.kp: must be a finite number"), "{e}");
        let e = err("[helm.pid]\nkd = inf\n");
        assert!(e.contains("helm.pid.kd"), "{e}");
    }

    #[test]
    fn unknown_keys_and_types_are_refused_with_their_place() {
        let e = err("[tack]\ntimeout = 30\n");
        assert!(e.contains("unknown field `timeout`"), "{e}");
        let e = err("[tack]\nexploration = \"high\"\n");
        assert!(e.contains("exploration") && e.contains("line 2"), "{e}");
    }
}
