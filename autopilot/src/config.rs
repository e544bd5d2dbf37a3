//! The boat configuration: one TOML file (`assets/boat.toml` by default) holding every helming
//! parameter, read with serde and validated.
//!
//! Unknown keys are refused (a typo must not silently fall back to a default); missing keys take
//! the defaults documented on each field. Every error names the file, the key and the rule.

use crate::helm::pid::PidGains;
use crate::helm::procedure::{self, InIronsParams, InIronsRecovery, ProcedureParams};
use crate::helm::sail::SailTable;
use crate::helm::selector::{self, AdaptiveParams, AgingParams};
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
    /// The selection strategy: `aging` (the default: the paper's with aging, an adaptive
    /// timeout and distance made good), `paper` (Algorithm 1, exact) or `adaptive`.
    pub strategy: String,
    /// Seconds after which an attempt counts as failed (30, the paper's trial); the adaptive
    /// strategy starts from it.
    pub timeout_s: f64,
    /// Exploration coefficient in [0, 1] (0.3, the paper's trial); the paper's strategy only.
    pub exploration: f64,
    /// The procedure list in its initial order, by name.
    pub procedures: Vec<String>,
    /// Whether the helm also carries InIronsRecovery, after the listed procedures when they do
    /// not name it: the adaptive strategy's last resort (true). The paper's never uses it.
    pub in_irons_recovery: bool,
    /// `[tack.increase_angle_to_wind]`: TackIncreaseAngleToWind's bear-away.
    pub increase_angle_to_wind: IncreaseAngleConfig,
    /// `[tack.adaptive]`: the adaptive strategy's parameters.
    pub adaptive: AdaptiveParams,
    /// `[tack.aging]`: the aging selector's parameters.
    pub aging: AgingParams,
    /// `[tack.in_irons]`: when the boat counts as in irons, and how InIronsRecovery sails out.
    pub in_irons: InIronsParams,
}

impl Default for TackConfig {
    fn default() -> Self {
        Self {
            strategy: selector::AgingSelector::NAME.to_string(),
            timeout_s: 30.0,
            exploration: 0.3,
            procedures: procedure::PAPER_NAMES
                .iter()
                .map(|s| s.to_string())
                .collect(),
            in_irons_recovery: false,
            increase_angle_to_wind: IncreaseAngleConfig::default(),
            adaptive: AdaptiveParams::default(),
            aging: AgingParams::default(),
            in_irons: InIronsParams::default(),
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
        // The navigation sails close hauled at this angle too: its rule, said here with the
        // key, rather than later by the navigator with none.
        let nav = crate::navigation::steering::NavConfig {
            beating_angle: h.beating_angle_deg,
            ..Default::default()
        };
        if let Some((_, why)) = nav
            .problems()
            .into_iter()
            .find(|(f, _)| *f == "beating_angle")
        {
            bad("helm.beating_angle_deg", format!("navigation: {why}"))?;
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
        if !selector::STRATEGY_NAMES.contains(&t.strategy.as_str()) {
            bad(
                "tack.strategy",
                format!(
                    "unknown strategy {:?} (known: {})",
                    t.strategy,
                    selector::STRATEGY_NAMES.join(", ")
                ),
            )?;
        }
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
        validate_adaptive(&t.adaptive)?;
        validate_aging(&t.aging)?;
        validate_in_irons(&t.in_irons)?;
        Ok(())
    }

    /// The helm's procedures: the configured list, then InIronsRecovery when
    /// `tack.in_irons_recovery` is set and the list does not name it.
    pub fn helm_procedures(&self) -> Vec<String> {
        let mut v = self.tack.procedures.clone();
        if self.tack.in_irons_recovery && !v.iter().any(|p| p == InIronsRecovery::NAME) {
            v.push(InIronsRecovery::NAME.to_string());
        }
        v
    }

    /// The position of InIronsRecovery among [`BoatConfig::helm_procedures`], if there.
    pub fn recovery_index(&self) -> Option<usize> {
        self.helm_procedures()
            .iter()
            .position(|p| p == InIronsRecovery::NAME)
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
            in_irons: self.tack.in_irons,
        }
    }
}

type Rule = Result<(), (String, String)>;

fn check(ok: bool, key: &str, rule: &str, value: f64) -> Rule {
    if ok && value.is_finite() {
        Ok(())
    } else {
        Err((key.to_string(), format!("{rule}, got {value}")))
    }
}

fn validate_aging(a: &AgingParams) -> Rule {
    let k = |name: &str| format!("tack.aging.{name}");
    check(
        a.recency > 0.0 && a.recency <= 1.0,
        &k("recency"),
        "must be within (0, 1]",
        a.recency,
    )?;
    check(
        a.timeout_factor >= 1.0,
        &k("timeout_factor"),
        "must be a finite number >= 1",
        a.timeout_factor,
    )?;
    check(
        a.distance_weight_s_per_m >= 0.0,
        &k("distance_weight_s_per_m"),
        "must be >= 0 seconds per metre",
        a.distance_weight_s_per_m,
    )?;
    check(
        a.cold_start > 0.0 && a.cold_start <= 1.0,
        &k("cold_start"),
        "must be within (0, 1]",
        a.cold_start,
    )
}

fn validate_adaptive(a: &AdaptiveParams) -> Rule {
    let k = |name: &str| format!("tack.adaptive.{name}");
    check(
        a.discount > 0.0 && a.discount <= 1.0,
        &k("discount"),
        "must be within (0, 1]",
        a.discount,
    )?;
    check(
        a.distance_weight_s_per_m >= 0.0,
        &k("distance_weight_s_per_m"),
        "must be >= 0 seconds per metre",
        a.distance_weight_s_per_m,
    )?;
    check(
        a.prior_duration_s > 0.0,
        &k("prior_duration_s"),
        "must be a positive number of seconds",
        a.prior_duration_s,
    )?;
    check(
        a.timeout_min_s > 0.0,
        &k("timeout_min_s"),
        "must be a positive number of seconds",
        a.timeout_min_s,
    )?;
    check(
        a.timeout_max_s >= a.timeout_min_s,
        &k("timeout_max_s"),
        &format!(
            "must be >= tack.adaptive.timeout_min_s ({})",
            a.timeout_min_s
        ),
        a.timeout_max_s,
    )?;
    check(
        a.timeout_factor >= 1.0,
        &k("timeout_factor"),
        "must be >= 1",
        a.timeout_factor,
    )?;
    check(
        a.timeout_raise >= 1.0,
        &k("timeout_raise"),
        "must be >= 1",
        a.timeout_raise,
    )
}

fn validate_in_irons(p: &InIronsParams) -> Rule {
    let k = |name: &str| format!("tack.in_irons.{name}");
    check(
        p.speed_mps > 0.0,
        &k("speed_mps"),
        "must be a positive speed",
        p.speed_mps,
    )?;
    check(
        p.awa_deg > 0.0 && p.awa_deg < 180.0,
        &k("awa_deg"),
        "must be within (0, 180)",
        p.awa_deg,
    )?;
    check(
        p.speed_fraction > 0.0 && p.speed_fraction <= 1.0,
        &k("speed_fraction"),
        "must be within (0, 1]",
        p.speed_fraction,
    )?;
    check(
        (15.0..100.0).contains(&p.fall_back_deg),
        &k("fall_back_deg"),
        "must be within [15, 100) degrees (the bow within 15 degrees of the wind is head to wind)",
        p.fall_back_deg,
    )?;
    check(p.dwell_s >= 0.0, &k("dwell_s"), "must be >= 0", p.dwell_s)?;
    check(
        p.min_elapsed_s >= 0.0,
        &k("min_elapsed_s"),
        "must be >= 0",
        p.min_elapsed_s,
    )?;
    check(p.luff_s >= 0.0, &k("luff_s"), "must be >= 0", p.luff_s)?;
    check(
        p.bear_away_deg > 0.0 && p.bear_away_deg < 180.0,
        &k("bear_away_deg"),
        "must be within (0, 180)",
        p.bear_away_deg,
    )?;
    check(
        (0.0..=1.0).contains(&p.luff_sheet_offset),
        &k("luff_sheet_offset"),
        "must be within [0, 1]",
        p.luff_sheet_offset,
    )?;
    check(
        (-1.0..=1.0).contains(&p.jibe_sheet_offset),
        &k("jibe_sheet_offset"),
        "must be within [-1, 1]",
        p.jibe_sheet_offset,
    )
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
        // Each bad file, and what its error must say.
        let cases = [
            (
                "[tack]\ntimeout_s = 0\n",
                "tack.timeout_s: must be a positive",
            ),
            (
                "[tack]\nprocedures = []\n",
                "tack.procedures: must name at least one",
            ),
            (
                "[tack]\nprocedures = [\"BasicTack\", \"Roll\"]\n",
                "tack.procedures[1]: unknown procedure \"Roll\"",
            ),
            (
                "[tack]\nprocedures = [\"BasicTack\", \"BasicTack\"]\n",
                "tack.procedures[1]: duplicate",
            ),
            (
                "[sail]\ntable = [[0, 0], [90, 0.5], [80, 0.6]]\n",
                "sail.table: point 2: angle 80 must be greater",
            ),
            (
                "[sail]\ntable = [[0, 0], [90, 1.2]]\n",
                "sail.table: point 1: sheet 1.2 must be within [0, 1]",
            ),
            (
                "[helm.pid]\nkp = nan\n",
                "helm.pid.kp: must be a finite number",
            ),
            ("[helm.pid]\nkd = inf\n", "helm.pid.kd"),
            (
                "[tack.in_irons]\nspeed_fraction = 0\n",
                "tack.in_irons.speed_fraction: must be within (0, 1]",
            ),
            (
                "[tack.in_irons]\nfall_back_deg = 120\n",
                "tack.in_irons.fall_back_deg",
            ),
            (
                "[tack.in_irons]\nfall_back_deg = 10\n",
                "tack.in_irons.fall_back_deg: must be within [15, 100)",
            ),
            (
                "[helm]\nbeating_angle_deg = 15\n",
                "helm.beating_angle_deg: navigation: 15 is not within (20, 90) degrees",
            ),
        ];
        for (text, says) in cases {
            let e = err(text);
            assert!(e.contains(says), "{text:?}: {e}");
        }
        let e = err("[tack.aging]\nin_irons = \"yes\"\n");
        assert!(e.contains("in_irons") && e.contains("line 2"), "{e}");
    }

    #[test]
    fn unknown_keys_and_types_are_refused_with_their_place() {
        let e = err("[tack]\ntimeout = 30\n");
        assert!(e.contains("unknown field `timeout`"), "{e}");
        let e = err("[tack]\nexploration = \"high\"\n");
        assert!(e.contains("exploration") && e.contains("line 2"), "{e}");
    }
}
