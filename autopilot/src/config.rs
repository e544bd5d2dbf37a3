//! The boat configuration: one TOML file (`assets/boat.toml` by default) holding every helming
//! parameter, read with serde and validated.
//!
//! Unknown keys are refused (a typo must not silently fall back to a default); missing keys take
//! the defaults documented on each field. Every error names the file, the key and the rule.
//!
//! This is the edge: the core (helm, navigation, pilot) never sees this module. A validated
//! configuration is turned into the plain parameters the core takes
//! ([`BoatConfig::helm_params`], [`BoatConfig::nav_config`], [`BoatConfig::pilot_params`]).

use crate::helm::completion::CompletionWindow;
use crate::helm::params::{HelmParams, SelectorParams};
use crate::helm::pid::PidGains;
use crate::helm::procedure::{self, InIronsParams, ProcedureId, ProcedureParams};
use crate::helm::sail::SailTable;
use crate::helm::selector::{AdaptiveParams, AgingParams, Strategy};
use crate::navigation::mission::Mission;
use crate::navigation::steering::NavConfig;
use crate::pilot::PilotParams;
use contract::params;
use sailing::Bounds;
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

/// The defaults of the keys a parameter sets are that parameter's declared default
/// (`contract::params`), here and in [`SailConfig`], [`TackConfig`] and
/// [`IncreaseAngleConfig`].
impl Default for HelmConfig {
    fn default() -> Self {
        Self {
            rudder_limit_deg: params::HELM_RUD_LIM.default,
            beating_angle_deg: params::HELM_BEAT_ANG.default,
            completion_max_deg: params::HELM_DONE_MAX.default,
            pid: PidGains::default(),
        }
    }
}

/// `[sail]`: the sail table and the easing used by the procedures that sheet out.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SailConfig {
    /// `[angle, sheet]` points: apparent wind angle folded to 0..180 deg -> sheet in [0, 1].
    /// A row of another length is refused with its index (serde alone would drop a third
    /// number).
    #[serde(deserialize_with = "sail_rows")]
    pub table: Vec<[f64; 2]>,
    /// Added to the table's sheet by TackSheetOut and BasicJibe (0.2).
    pub sheet_out_offset: f64,
}

/// Reads `tack.strategy`, naming the key in the error.
fn strategy_name<'de, D: serde::Deserializer<'de>>(d: D) -> Result<Strategy, D::Error> {
    let text = String::deserialize(d)?;
    text.parse()
        .map_err(|e| serde::de::Error::custom(format!("tack.strategy: {e}")))
}

/// Reads `sail.table` row by row, refusing a row that is not exactly `[angle, sheet]`.
fn sail_rows<'de, D: serde::Deserializer<'de>>(d: D) -> Result<Vec<[f64; 2]>, D::Error> {
    let rows = Vec::<Vec<f64>>::deserialize(d)?;
    rows.into_iter()
        .enumerate()
        .map(|(i, row)| {
            <[f64; 2]>::try_from(row.as_slice()).map_err(|_| {
                serde::de::Error::custom(format!(
                    "sail.table[{i}]: a row must be [angle, sheet], two numbers, got {}",
                    row.len()
                ))
            })
        })
        .collect()
}

impl Default for SailConfig {
    fn default() -> Self {
        Self {
            table: SailTable::default().points().to_vec(),
            sheet_out_offset: params::SAIL_OUT_OFS.default,
        }
    }
}

/// `[tack]`: the procedures, their order and the selector's parameters.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct TackConfig {
    /// The selection strategy: `aging` (the default: the paper's with aging, an adaptive
    /// timeout and distance made good), `paper` (Algorithm 1, exact), `adaptive`, or
    /// `fixed:NAME` (always NAME, one of the helm's procedures). Read once, here.
    #[serde(deserialize_with = "strategy_name")]
    pub strategy: Strategy,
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
            strategy: Strategy::Aging,
            timeout_s: params::TACK_TIMEOUT.default,
            exploration: params::TACK_EXPLORE.default,
            procedures: params::default_procedures()
                .into_iter()
                .map(str::to_owned)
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
            angle_deg: params::TIA_ANGLE.default,
            duration_s: params::TIA_DURATION.default,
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
    ///
    /// Every number has a range that makes sense on the boat ([`numeric_rules`]); the rules
    /// between keys and on the lists follow.
    pub fn validate(&self) -> Result<(), (String, String)> {
        fn bad(key: &str, rule: String) -> Result<(), (String, String)> {
            Err((key.to_string(), rule))
        }
        for (key, value, bounds) in numeric_rules(self) {
            bounds
                .check(value)
                .map_err(|rule| (key.to_string(), rule))?;
        }
        let h = &self.helm;
        if h.beating_angle_deg >= h.completion_max_deg {
            bad(
                "helm.beating_angle_deg",
                format!(
                    "must be below helm.completion_max_deg ({}), got {}",
                    h.completion_max_deg, h.beating_angle_deg
                ),
            )?;
        }
        if self.sail.table.len() > MAX_SAIL_POINTS {
            bad(
                "sail.table",
                format!(
                    "must have at most {MAX_SAIL_POINTS} points, got {}",
                    self.sail.table.len()
                ),
            )?;
        }
        if let Err(e) = SailTable::new(self.sail.table.clone()) {
            bad("sail.table", e.to_string())?;
        }
        let t = &self.tack;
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
        if t.aging.memory_orders > MAX_MEMORY_ORDERS {
            bad(
                "tack.aging.memory_orders",
                format!(
                    "must be a whole number of tack orders within [0, {MAX_MEMORY_ORDERS}] \
                     (0: never forget), got {}",
                    t.aging.memory_orders
                ),
            )?;
        }
        let a = &t.adaptive;
        if a.timeout_max_s < a.timeout_min_s {
            bad(
                "tack.adaptive.timeout_max_s",
                format!(
                    "must be >= tack.adaptive.timeout_min_s ({}), got {}",
                    a.timeout_min_s, a.timeout_max_s
                ),
            )?;
        }
        if let Err(e) = self.check_strategy(t.strategy) {
            bad("tack.strategy", e)?;
        }
        Ok(())
    }

    /// Whether `strategy` can steer this boat: a fixed one must name one of the helm's
    /// procedures.
    fn check_strategy(&self, strategy: Strategy) -> Result<(), String> {
        let params = self.helm_params();
        strategy.build(&params).map(drop).map_err(|e| e.to_string())
    }

    /// The strategy a `--strategy` flag names: `config` (the one `tack.strategy` names),
    /// `aging`, `paper`, `adaptive` or `fixed:NAME`, NAME one of this boat's helm procedures.
    /// The error names the flag and what was expected.
    pub fn strategy_flag(&self, text: &str) -> Result<Strategy, String> {
        let strategy = match text {
            "config" => self.tack.strategy,
            _ => text
                .parse::<Strategy>()
                .map_err(|e| format!("--strategy: {e}, or `config`"))?,
        };
        self.check_strategy(strategy)
            .map_err(|e| format!("--strategy: {e}"))?;
        Ok(strategy)
    }

    /// The helm's parameters (of a validated configuration: a procedure name no build knows is
    /// left out).
    pub fn helm_params(&self) -> HelmParams {
        let (h, t) = (&self.helm, &self.tack);
        HelmParams {
            rudder_limit_deg: h.rudder_limit_deg,
            pid: h.pid,
            window: CompletionWindow {
                beating_angle_deg: h.beating_angle_deg,
                max_angle_deg: h.completion_max_deg,
            },
            sail: SailTable::new(self.sail.table.clone()).unwrap_or_default(),
            procedure: ProcedureParams {
                sheet_out_offset: self.sail.sheet_out_offset,
                bear_away_angle_deg: t.increase_angle_to_wind.angle_deg,
                bear_away_duration_s: t.increase_angle_to_wind.duration_s,
                in_irons: t.in_irons,
                sea_tack: Default::default(),
                sea_jibe: Default::default(),
            },
            procedures: t
                .procedures
                .iter()
                .filter_map(|n| ProcedureId::from_name(n))
                .collect(),
            in_irons_recovery: t.in_irons_recovery,
            selector: SelectorParams {
                strategy: t.strategy,
                timeout_s: t.timeout_s,
                exploration: t.exploration,
                aging: t.aging,
                adaptive: t.adaptive,
                in_irons: t.in_irons,
            },
        }
    }

    /// The navigation's settings: it sails close hauled at the helm's beating angle.
    pub fn nav_config(&self) -> NavConfig {
        NavConfig {
            beating_angle: self.helm.beating_angle_deg,
            ..NavConfig::default()
        }
    }

    /// Everything the autopilot core takes, with the strategy `tack.strategy` names.
    pub fn pilot_params(&self) -> PilotParams {
        PilotParams {
            helm: self.helm_params(),
            nav: self.nav_config(),
        }
    }

    /// This configuration with a mission's `[tack]` overrides applied, validated again.
    pub fn with_mission_overrides(&self, mission: &Mission) -> Result<BoatConfig, String> {
        let mut c = self.clone();
        if let Some(t) = mission.tack() {
            if let Some(v) = t.timeout_s {
                c.tack.timeout_s = v;
            }
            if let Some(v) = t.exploration {
                c.tack.exploration = v;
            }
            if let Some(v) = &t.procedures {
                c.tack.procedures = v.clone();
            }
        }
        c.validate().map_err(|(key, rule)| {
            format!("{} [tack] overrides: {key}: {rule}", mission.source())
        })?;
        Ok(c)
    }
}

/// Most points a sail table may have.
pub const MAX_SAIL_POINTS: usize = 64;
/// Most tack orders `tack.aging.memory_orders` may count (0 is "never forget").
pub const MAX_MEMORY_ORDERS: u32 = 10_000;

/// Every numeric key of the boat configuration with its value and its range, in file order.
///
/// The ranges are those that make sense on a 1 m yacht: where a ground station has the
/// parameter (`HELM_*`, `TACK_TIMEOUT`, `TIA_*`), its declared range (`contract::params`; the
/// beating angle keeps the navigation's close-hauled range, which contains it), and elsewhere the span from "does nothing" to "never happens" (a 600 s attempt timeout, a luff
/// of a minute, 100 seconds per metre of distance lost).
pub fn numeric_rules(c: &BoatConfig) -> Vec<(&'static str, f64, Bounds)> {
    use contract::params as P;
    let (h, t) = (&c.helm, &c.tack);
    let (ia, ag, ad, ir) = (
        &t.increase_angle_to_wind,
        &t.aging,
        &t.adaptive,
        &t.in_irons,
    );
    let fraction = Bounds::above(0.0, 1.0);
    let timeout = Bounds::closed(1.0, 600.0);
    let factor = Bounds::closed(1.0, 20.0);
    let weight = Bounds::closed(0.0, 100.0);
    let short = Bounds::closed(0.0, 60.0);
    let angle = Bounds::open(0.0, 180.0);
    vec![
        (
            "helm.rudder_limit_deg",
            h.rudder_limit_deg,
            // Up to the rudder's mechanical limit, where the servos clamp it.
            P::HELM_RUD_LIM.bounds(),
        ),
        // The navigation sails close hauled at this angle too: its range.
        (
            "helm.beating_angle_deg",
            h.beating_angle_deg,
            Bounds::open(20.0, 90.0),
        ),
        (
            "helm.completion_max_deg",
            h.completion_max_deg,
            P::HELM_DONE_MAX.bounds(),
        ),
        ("helm.pid.kp", h.pid.kp, P::HELM_KP.bounds()),
        ("helm.pid.ki", h.pid.ki, P::HELM_KI.bounds()),
        ("helm.pid.kd", h.pid.kd, P::HELM_KD.bounds()),
        (
            "helm.pid.integral_limit_deg",
            h.pid.integral_limit_deg,
            P::HELM_I_LIM.bounds(),
        ),
        (
            "sail.sheet_out_offset",
            c.sail.sheet_out_offset,
            P::SAIL_OUT_OFS.bounds(),
        ),
        ("tack.timeout_s", t.timeout_s, P::TACK_TIMEOUT.bounds()),
        ("tack.exploration", t.exploration, P::TACK_EXPLORE.bounds()),
        (
            "tack.increase_angle_to_wind.angle_deg",
            ia.angle_deg,
            P::TIA_ANGLE.bounds(),
        ),
        (
            "tack.increase_angle_to_wind.duration_s",
            ia.duration_s,
            P::TIA_DURATION.bounds(),
        ),
        ("tack.aging.recency", ag.recency, fraction),
        ("tack.aging.timeout_factor", ag.timeout_factor, factor),
        (
            "tack.aging.distance_weight_s_per_m",
            ag.distance_weight_s_per_m,
            weight,
        ),
        (
            "tack.aging.distance_vmg_k",
            ag.distance_vmg_k,
            Bounds::closed(0.0, 10.0),
        ),
        ("tack.aging.cold_start", ag.cold_start, fraction),
        (
            "tack.aging.tack_sea_s",
            ag.tack_sea_s,
            Bounds::closed(0.0, 10.0),
        ),
        ("tack.adaptive.discount", ad.discount, fraction),
        (
            "tack.adaptive.attempt_discount",
            ad.attempt_discount,
            fraction,
        ),
        (
            "tack.adaptive.distance_weight_s_per_m",
            ad.distance_weight_s_per_m,
            weight,
        ),
        (
            "tack.adaptive.prior_duration_s",
            ad.prior_duration_s,
            Bounds::above(0.0, 600.0),
        ),
        ("tack.adaptive.timeout_min_s", ad.timeout_min_s, timeout),
        ("tack.adaptive.timeout_max_s", ad.timeout_max_s, timeout),
        ("tack.adaptive.timeout_factor", ad.timeout_factor, factor),
        (
            "tack.adaptive.timeout_raise",
            ad.timeout_raise,
            Bounds::closed(1.0, 10.0),
        ),
        (
            "tack.in_irons.speed_mps",
            ir.speed_mps,
            Bounds::above(0.0, 5.0),
        ),
        ("tack.in_irons.speed_fraction", ir.speed_fraction, fraction),
        ("tack.in_irons.awa_deg", ir.awa_deg, angle),
        ("tack.in_irons.dwell_s", ir.dwell_s, short),
        (
            "tack.in_irons.min_elapsed_s",
            ir.min_elapsed_s,
            Bounds::closed(0.0, 600.0),
        ),
        // The bow within 15 degrees of the wind is head to wind.
        (
            "tack.in_irons.fall_back_deg",
            ir.fall_back_deg,
            Bounds::below(15.0, 100.0),
        ),
        ("tack.in_irons.luff_s", ir.luff_s, short),
        ("tack.in_irons.bear_away_deg", ir.bear_away_deg, angle),
        (
            "tack.in_irons.luff_sheet_offset",
            ir.luff_sheet_offset,
            Bounds::closed(0.0, 1.0),
        ),
        (
            "tack.in_irons.jibe_sheet_offset",
            ir.jibe_sheet_offset,
            Bounds::closed(-1.0, 1.0),
        ),
    ]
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
        assert_eq!(c.tack.procedures.len(), 5);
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
                "tack.timeout_s: must be within [1, 600], got 0",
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
                "helm.pid.kp: must be within [0, 10], got NaN",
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
                "helm.beating_angle_deg: must be within (20, 90), got 15",
            ),
        ];
        for (text, says) in cases {
            let e = err(text);
            assert!(e.contains(says), "{text:?}: {e}");
        }
        let e = err("[tack.aging]\nin_irons = \"yes\"\n");
        assert!(e.contains("in_irons") && e.contains("line 2"), "{e}");
    }

    /// `[table]\nfield = value` for a dotted key such as `tack.in_irons.dwell_s`.
    fn set(key: &str, value: &str) -> String {
        let (table, field) = key.rsplit_once('.').expect("a dotted key");
        format!("[{table}]\n{field} = {value}\n")
    }

    #[test]
    fn the_named_absurd_values_are_refused() {
        let cases = [
            (
                "tack.timeout_s",
                "1e-300",
                "must be within [1, 600], got 1e-300",
            ),
            ("helm.pid.kp", "1e308", "must be within [0, 10], got 1e308"),
            ("helm.pid.kd", "-0.1", "must be within [0, 10], got -0.1"),
            ("helm.rudder_limit_deg", "1e-300", "must be within [1, 40]"),
            (
                "helm.rudder_limit_deg",
                "60",
                "must be within [1, 40], got 60",
            ),
            (
                "tack.adaptive.attempt_discount",
                "0",
                "must be within (0, 1], got 0",
            ),
            (
                "tack.adaptive.attempt_discount",
                "1e300",
                "must be within (0, 1]",
            ),
            (
                "tack.aging.timeout_factor",
                "1e300",
                "must be within [1, 20]",
            ),
            ("tack.in_irons.dwell_s", "1e300", "must be within [0, 60]"),
            (
                "tack.increase_angle_to_wind.duration_s",
                "86400",
                "must be within [0, 60], got 86400",
            ),
            (
                "tack.aging.memory_orders",
                "4294967295",
                "must be a whole number of tack orders within [0, 10000]",
            ),
        ];
        for (key, value, says) in cases {
            let e = err(&set(key, value));
            assert!(
                e.contains(&format!("boat.toml: {key}: {says}")),
                "{key} = {value}: {e}"
            );
        }
    }

    #[test]
    fn every_numeric_key_refuses_every_value_outside_its_range() {
        let family = sailing::testkit::family(&["1", "0.5", "1000000", "600.5", "90.000001"]);
        let rules = numeric_rules(&BoatConfig::default());
        assert!(rules.len() >= 34, "every numeric key has a rule");
        for (key, default, bounds) in rules {
            assert!(
                bounds.contains(default),
                "{key}: default {default} outside {bounds}"
            );
            let edges = [bounds.lo(), bounds.hi()].map(|v| v.to_string());
            for value in family
                .iter()
                .copied()
                .chain(edges.iter().map(String::as_str))
            {
                let x: f64 = value.parse().expect("a number");
                let text = set(key, value);
                let rule = format!("boat.toml: {key}: must be within {bounds}");
                match BoatConfig::from_toml_str(&text, "boat.toml") {
                    Ok(_) => assert!(bounds.contains(x), "{key} = {value} accepted"),
                    Err(e) => {
                        let e = e.to_string();
                        if bounds.contains(x) {
                            // Only a rule between keys may refuse a value inside the range.
                            assert!(!e.contains(&rule), "{key} = {value}: {e}");
                        } else {
                            assert!(e.contains(&rule), "{key} = {value}: {e}");
                        }
                    }
                }
            }
            // An integer too large for any integer type: refused by the range or by the reader.
            let e = err(&set(key, "18446744073709551615"));
            assert!(e.contains(&format!("{key}: must be within")), "{key}: {e}");
        }
    }

    #[test]
    fn the_beating_angle_range_is_the_navigations() {
        use crate::navigation::steering::NavConfig;
        for angle in [0.0, 15.0, 20.0, 20.01, 45.0, 50.0, 89.9, 90.0, 100.0] {
            let nav_ok = NavConfig {
                beating_angle: angle,
                ..Default::default()
            }
            .problems()
            .iter()
            .all(|(f, _)| *f != "beating_angle");
            let text = format!("[helm]\nbeating_angle_deg = {angle:?}\ncompletion_max_deg = 180\n");
            let ok = BoatConfig::from_toml_str(&text, "boat.toml").is_ok();
            assert_eq!(ok, nav_ok, "beating angle {angle}");
        }
    }

    #[test]
    fn the_strategy_is_read_once_and_refused_with_its_key() {
        use crate::helm::Strategy;
        use crate::helm::procedure::ProcedureId;
        let c = BoatConfig::from_toml_str("[tack]\nstrategy = \"paper\"\n", "boat.toml")
            .expect("paper");
        assert_eq!(c.tack.strategy, Strategy::Paper);
        assert_eq!(c.helm_params().selector.strategy, Strategy::Paper);
        let e = err("[tack]\nstrategy = \"papr\"\n");
        assert!(
            e.contains("tack.strategy: expected `aging`, `paper`, `adaptive` or `fixed:NAME`")
                && e.contains("got \"papr\"")
                && e.contains("line 2"),
            "{e}"
        );
        let fixed = "[tack]\nstrategy = \"fixed:BasicJibe\"\n";
        let c = BoatConfig::from_toml_str(fixed, "boat.toml").expect("fixed");
        let jibe = ProcedureId::from_name("BasicJibe").expect("known");
        assert_eq!(c.tack.strategy, Strategy::Fixed(jibe));
        let e = err(&format!("{fixed}procedures = [\"BasicTack\"]\n"));
        assert!(
            e.contains("boat.toml: tack.strategy: fixed:BasicJibe: BasicJibe is not one of"),
            "{e}"
        );
    }

    #[test]
    fn the_strategy_flag_names_itself_and_what_it_expects() {
        use crate::helm::Strategy;
        let c = BoatConfig::default();
        assert_eq!(c.strategy_flag("config"), Ok(Strategy::Aging));
        assert_eq!(c.strategy_flag("adaptive"), Ok(Strategy::Adaptive));
        let e = c.strategy_flag("fixed:Capsize").expect_err("unknown");
        assert!(
            e.starts_with("--strategy: expected `aging`") && e.contains("Capsize"),
            "{e}"
        );
        let mut short = c.clone();
        short.tack.procedures = vec!["BasicTack".into()];
        let e = short
            .strategy_flag("fixed:BasicJibe")
            .expect_err("not carried");
        assert!(
            e.starts_with(
                "--strategy: fixed:BasicJibe: BasicJibe is not one of the helm's \
                           procedures (BasicTack)"
            ),
            "{e}"
        );
    }

    #[test]
    fn sail_table_rows_must_be_pairs() {
        for (rows, index, got) in [
            ("[[0, 0], [90, 0.5, 7], [180, 1]]", 1, 3),
            ("[[0, 0, 0], [180, 1]]", 0, 3),
            ("[[0, 0], [180]]", 1, 1),
            ("[[0, 0], []]", 1, 0),
            ("[[0, 0], [90, 0.5], [180, 1, 1, 1]]", 2, 4),
        ] {
            let e = err(&format!("[sail]\ntable = {rows}\n"));
            assert!(
                e.contains(&format!(
                    "sail.table[{index}]: a row must be [angle, sheet], two numbers, got {got}"
                )) && e.contains("line 2"),
                "{rows}: {e}"
            );
        }
        let table: Vec<String> = (0..=MAX_SAIL_POINTS)
            .map(|i| format!("[{}, 0.5]", i as f64 * 180.0 / MAX_SAIL_POINTS as f64))
            .collect();
        let e = err(&format!("[sail]\ntable = [{}]\n", table.join(", ")));
        assert!(
            e.contains("sail.table: must have at most 64 points, got 65"),
            "{e}"
        );
        let ok = format!("[sail]\ntable = [{}]\n", table[1..].join(", "));
        assert!(BoatConfig::from_toml_str(&ok, "boat.toml").is_ok());
    }

    #[test]
    fn unknown_keys_and_types_are_refused_with_their_place() {
        let e = err("[tack]\ntimeout = 30\n");
        assert!(e.contains("unknown field `timeout`"), "{e}");
        let e = err("[tack]\nexploration = \"high\"\n");
        assert!(e.contains("exploration") && e.contains("line 2"), "{e}");
    }
}
