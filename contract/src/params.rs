//! The boat's parameters, declared once: name, type, range, units, default, a one-line
//! description and, where they exist, the names of its values.
//!
//! Everything else is derived from [`SPECS`]: the autopilot validates and applies a value
//! against it (`autopilot::params`), the link serves the table built from it, the console
//! checks what is typed and shows the description, units and value names, the metadata file
//! `assets/mavlink/parameters.json` ([`metadata_json`]) is written from it, and README's
//! parameter table ([`readme_table`]) is checked against it.
//!
//! A value is a number on the wire (MAVLink PARAM_VALUE carries an `f32`); an integer
//! parameter holds a whole number. The rules that tie parameters together (a procedure listed
//! twice, HELM_DONE_MAX above HELM_BEAT_ANG) are the boat's, checked before anything is applied.

use std::fmt::Write as _;

/// The rudder's mechanical limit, deg either way: the servos of both boat backends clamp the
/// rudder here, so the `HELM_RUD_LIM` parameter (and `helm.rudder_limit_deg`) cannot exceed it.
pub const RUDDER_MECHANICAL_LIMIT_DEG: f64 = 40.0;

/// Slots of the procedure list exposed as parameters (`TACK_PROC1` ..).
pub const PROCEDURE_SLOTS: usize = 6;

/// The tack procedures by number on the wire: `TACK_PROCn` = position here + 1, 0 for none.
/// The helm's procedures are these (`autopilot::helm::procedure::NAMES`).
pub const PROCEDURES: &[&str] = &[
    "BasicTack",
    "TackSheetOut",
    "TackIncreaseAngleToWind",
    "BasicJibe",
    "InIronsRecovery",
    "SeaTack",
    "SeaJibe",
];

/// How a parameter's value is typed.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ParamKind {
    /// A real number (MAV_PARAM_TYPE_REAL32).
    Float,
    /// A whole number (MAV_PARAM_TYPE_INT32, sent as a float holding it).
    Int,
}

impl ParamKind {
    /// The word used in the metadata file and README: `float` or `int`.
    pub fn word(self) -> &'static str {
        match self {
            Self::Float => "float",
            Self::Int => "int",
        }
    }
}

/// Names of some or all of a parameter's values.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Values {
    /// Any value within the range; none has a name.
    Any,
    /// Only these values, each with its name.
    Named(&'static [(i32, &'static str)]),
    /// A procedure number: 0 none, n the n-th of [`PROCEDURES`].
    Procedure,
}

/// One parameter's declaration.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ParamSpec {
    /// Its name, at most 16 characters.
    pub name: &'static str,
    /// Float or integer.
    pub kind: ParamKind,
    /// Smallest value accepted.
    pub min: f64,
    /// Largest value accepted.
    pub max: f64,
    /// Units (`deg`, `s`), empty when it has none.
    pub units: &'static str,
    /// The value when the configuration does not set it.
    pub default: f64,
    /// What it sets, in one line.
    pub description: &'static str,
    /// The names of its values.
    pub values: Values,
}

impl ParamSpec {
    /// Its range, `[min, max]`, as the boat configuration's rules take it (the TOML key a
    /// parameter sets has the parameter's range).
    pub const fn bounds(&self) -> sailing::Bounds {
        sailing::Bounds::closed(self.min, self.max)
    }

    /// The named values, in increasing order (empty when there are none).
    pub fn named_values(&self) -> Vec<(i32, &'static str)> {
        match self.values {
            Values::Any => Vec::new(),
            Values::Named(v) => v.to_vec(),
            Values::Procedure => std::iter::once((0, "none"))
                .chain((1..).zip(PROCEDURES.iter().copied()))
                .collect(),
        }
    }

    /// The name of a value, when it has one.
    pub fn value_name(&self, value: f64) -> Option<&'static str> {
        self.named_values()
            .into_iter()
            .find(|(v, _)| f64::from(*v) == value)
            .map(|(_, n)| n)
    }

    /// Checks a value by this declaration alone (finite, type, range, named values): Ok, or
    /// why it is refused, e.g. `must be within [1, 40], got 60`.
    pub fn check(&self, value: f64) -> Result<(), String> {
        if !value.is_finite() {
            return Err(format!("must be a finite number, got {value}"));
        }
        if self.kind == ParamKind::Int && value.fract() != 0.0 {
            return Err(format!("must be a whole number, got {value}"));
        }
        if value < self.min || value > self.max {
            return Err(format!(
                "must be within [{}, {}], got {value}",
                self.min, self.max
            ));
        }
        if let Values::Named(named) = self.values
            && !named.iter().any(|(v, _)| f64::from(*v) == value)
        {
            let list: Vec<String> = named.iter().map(|(v, n)| format!("{v} {n}")).collect();
            return Err(format!("must be one of {}, got {value}", list.join(", ")));
        }
        Ok(())
    }
}

const FS_GCS_ACTIONS: &[(i32, &str)] = &[(0, "none"), (4, "Hold"), (10, "Auto")];
const NO_YES: &[(i32, &str)] = &[(0, "no"), (1, "yes")];

/// Highest procedure number.
const LAST_PROCEDURE: f64 = PROCEDURES.len() as f64;

const fn float(
    name: &'static str,
    min: f64,
    max: f64,
    units: &'static str,
    default: f64,
    description: &'static str,
) -> ParamSpec {
    ParamSpec {
        name,
        kind: ParamKind::Float,
        min,
        max,
        units,
        default,
        description,
        values: Values::Any,
    }
}

const fn procedure(name: &'static str, default: f64, description: &'static str) -> ParamSpec {
    ParamSpec {
        name,
        kind: ParamKind::Int,
        min: 0.0,
        max: LAST_PROCEDURE,
        units: "",
        default,
        description,
        values: Values::Procedure,
    }
}

/// `HELM_RUD_LIM`.
pub const HELM_RUD_LIM: ParamSpec = float(
    "HELM_RUD_LIM",
    1.0,
    RUDDER_MECHANICAL_LIMIT_DEG,
    "deg",
    40.0,
    "rudder limit of the helm, up to the rudder's mechanical limit",
);

/// `HELM_BEAT_ANG`.
pub const HELM_BEAT_ANG: ParamSpec = float(
    "HELM_BEAT_ANG",
    21.0,
    80.0,
    "deg",
    50.0,
    "beating angle: close hauled, and the completion window's lower bound",
);

/// `HELM_DONE_MAX`.
pub const HELM_DONE_MAX: ParamSpec = float(
    "HELM_DONE_MAX",
    60.0,
    180.0,
    "deg",
    120.0,
    "completion window's upper bound, above HELM_BEAT_ANG",
);

/// `HELM_KP`.
pub const HELM_KP: ParamSpec = float(
    "HELM_KP",
    0.0,
    10.0,
    "",
    0.5,
    "heading PID proportional gain",
);

/// `HELM_KI`.
pub const HELM_KI: ParamSpec = float("HELM_KI", 0.0, 10.0, "", 0.0, "heading PID integral gain");

/// `HELM_KD`.
pub const HELM_KD: ParamSpec = float("HELM_KD", 0.0, 10.0, "", 0.1, "heading PID derivative gain");

/// `HELM_I_LIM`.
pub const HELM_I_LIM: ParamSpec = float(
    "HELM_I_LIM",
    0.0,
    90.0,
    "deg",
    40.0,
    "heading PID integral limit",
);

/// `SAIL_OUT_OFS`.
pub const SAIL_OUT_OFS: ParamSpec = float(
    "SAIL_OUT_OFS",
    -1.0,
    1.0,
    "",
    0.2,
    "sheet eased by the sheet-out procedures",
);

/// `TACK_TIMEOUT`.
pub const TACK_TIMEOUT: ParamSpec = float(
    "TACK_TIMEOUT",
    1.0,
    600.0,
    "s",
    30.0,
    "tack attempt timeout",
);

/// `TACK_EXPLORE`.
pub const TACK_EXPLORE: ParamSpec = float(
    "TACK_EXPLORE",
    0.0,
    1.0,
    "",
    0.3,
    "the selector's exploration coefficient",
);

/// `TIA_ANGLE`.
pub const TIA_ANGLE: ParamSpec = float(
    "TIA_ANGLE",
    1.0,
    179.0,
    "deg",
    80.0,
    "TackIncreaseAngleToWind's apparent wind angle before it tacks",
);

/// `TIA_DURATION`.
pub const TIA_DURATION: ParamSpec = float(
    "TIA_DURATION",
    0.0,
    60.0,
    "s",
    4.0,
    "TackIncreaseAngleToWind's time at that angle",
);

/// `TACK_PROC1`.
pub const TACK_PROC1: ParamSpec = procedure("TACK_PROC1", 1.0, "1st procedure tried");

/// `TACK_PROC2`.
pub const TACK_PROC2: ParamSpec =
    procedure("TACK_PROC2", 2.0, "2nd procedure, numbered as TACK_PROC1");

/// `TACK_PROC3`.
pub const TACK_PROC3: ParamSpec = procedure("TACK_PROC3", 3.0, "3rd procedure");

/// `TACK_PROC4`.
pub const TACK_PROC4: ParamSpec = procedure("TACK_PROC4", 7.0, "4th procedure");

/// `TACK_PROC5`.
pub const TACK_PROC5: ParamSpec = procedure("TACK_PROC5", 4.0, "5th procedure");

/// `TACK_PROC6`.
pub const TACK_PROC6: ParamSpec = procedure("TACK_PROC6", 0.0, "6th procedure");

/// `FS_GCS_TIMEOUT`.
pub const FS_GCS_TIMEOUT: ParamSpec = float(
    "FS_GCS_TIMEOUT",
    1.0,
    120.0,
    "s",
    5.0,
    "ground station lost after this long without its heartbeat",
);

/// `FS_GCS_ACTION`.
pub const FS_GCS_ACTION: ParamSpec = ParamSpec {
    name: "FS_GCS_ACTION",
    kind: ParamKind::Int,
    min: 0.0,
    max: 10.0,
    units: "",
    default: 10.0,
    description: "mode taken when the ground station steering is lost",
    values: Values::Named(FS_GCS_ACTIONS),
};

/// `FS_GCS_ALL`.
pub const FS_GCS_ALL: ParamSpec = ParamSpec {
    name: "FS_GCS_ALL",
    kind: ParamKind::Int,
    min: 0.0,
    max: 1.0,
    units: "",
    default: 0.0,
    description: "ground-station failsafe in every mode, not only Manual",
    values: Values::Named(NO_YES),
};

/// `RC_TIMEOUT`.
pub const RC_TIMEOUT: ParamSpec = float(
    "RC_TIMEOUT",
    0.1,
    10.0,
    "s",
    1.0,
    "an RC override channel expires after this long without a refresh",
);

/// Every parameter, in index order (the PARAM_VALUE index).
pub const SPECS: &[ParamSpec] = &[
    HELM_RUD_LIM,
    HELM_BEAT_ANG,
    HELM_DONE_MAX,
    HELM_KP,
    HELM_KI,
    HELM_KD,
    HELM_I_LIM,
    SAIL_OUT_OFS,
    TACK_TIMEOUT,
    TACK_EXPLORE,
    TIA_ANGLE,
    TIA_DURATION,
    TACK_PROC1,
    TACK_PROC2,
    TACK_PROC3,
    TACK_PROC4,
    TACK_PROC5,
    TACK_PROC6,
    FS_GCS_TIMEOUT,
    FS_GCS_ACTION,
    FS_GCS_ALL,
    RC_TIMEOUT,
];

/// The declaration of a parameter.
pub fn spec(name: &str) -> Option<&'static ParamSpec> {
    SPECS.iter().find(|s| s.name == name)
}

/// The list slot (0-based) of a `TACK_PROCn` parameter, None for any other name.
pub fn procedure_slot(name: &str) -> Option<usize> {
    let n: usize = name.strip_prefix("TACK_PROC")?.parse().ok()?;
    (1..=PROCEDURE_SLOTS).contains(&n).then(|| n - 1)
}

/// The procedure list the `TACK_PROCn` defaults give, in slot order (the paper's four): the
/// boat configuration's default `tack.procedures`.
pub fn default_procedures() -> Vec<&'static str> {
    SPECS
        .iter()
        .filter(|s| procedure_slot(s.name).is_some())
        .filter_map(|s| {
            PROCEDURES
                .get((s.default as usize).checked_sub(1)?)
                .copied()
        })
        .collect()
}

/// The `TACK_PROCn` name of a slot (0-based).
pub fn procedure_param(slot: usize) -> String {
    format!("TACK_PROC{}", slot + 1)
}

/// The schema name of the metadata file.
pub const METADATA_SCHEMA: &str = "windward.params/1";

/// The metadata file (`assets/mavlink/parameters.json`, schema [`METADATA_SCHEMA`]): every
/// parameter with its type, range, units, default, description and named values, as JSON
/// that ground stations and people read. Ends with a newline.
pub fn metadata_json() -> String {
    #[derive(serde::Serialize)]
    struct Named {
        value: i32,
        name: &'static str,
    }
    #[derive(serde::Serialize)]
    struct Param {
        name: &'static str,
        #[serde(rename = "type")]
        kind: &'static str,
        min: f64,
        max: f64,
        units: &'static str,
        default: f64,
        description: &'static str,
        values: Vec<Named>,
    }
    #[derive(serde::Serialize)]
    struct Metadata {
        schema: &'static str,
        rudder_mechanical_limit_deg: f64,
        parameters: Vec<Param>,
    }
    let doc = Metadata {
        schema: METADATA_SCHEMA,
        rudder_mechanical_limit_deg: RUDDER_MECHANICAL_LIMIT_DEG,
        parameters: SPECS
            .iter()
            .map(|s| Param {
                name: s.name,
                kind: s.kind.word(),
                min: s.min,
                max: s.max,
                units: s.units,
                default: s.default,
                description: s.description,
                values: s
                    .named_values()
                    .into_iter()
                    .map(|(value, name)| Named { value, name })
                    .collect(),
            })
            .collect(),
    };
    // Plain numbers and strings always serialise.
    let mut text = serde_json::to_string_pretty(&doc).unwrap_or_default();
    text.push('\n');
    text
}

/// README's parameter table (Markdown): one row per parameter, name, type, range, units,
/// default and description, with the named values after the description.
pub fn readme_table() -> String {
    let mut t = String::from(
        "| name | type | range | units | default | what |\n|---|---|---|---|---|---|\n",
    );
    for s in SPECS {
        let named = s.named_values();
        let what = if named.is_empty() || procedure_slot(s.name).is_some_and(|slot| slot > 0) {
            s.description.to_string()
        } else {
            let list: Vec<String> = named.iter().map(|(v, n)| format!("{v} {n}")).collect();
            format!("{}: {}", s.description, list.join(", "))
        };
        let units = if s.units.is_empty() { "" } else { s.units };
        // Writing to a String cannot fail.
        let _ = writeln!(
            t,
            "| `{}` | {} | {} to {} | {} | {} | {} |",
            s.name,
            s.kind.word(),
            s.min,
            s.max,
            units,
            s.default,
            what
        );
    }
    t
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_fit_mavlink_and_are_unique() {
        for (i, s) in SPECS.iter().enumerate() {
            assert!(
                !s.name.is_empty() && s.name.len() <= 16 && s.name.is_ascii(),
                "{}",
                s.name
            );
            assert!(
                SPECS[..i].iter().all(|o| o.name != s.name),
                "{} twice",
                s.name
            );
        }
    }

    #[test]
    fn the_default_procedures_are_the_papers_tacks_then_the_sea_jibe_then_the_papers_jibe() {
        assert_eq!(
            default_procedures(),
            [
                "BasicTack",
                "TackSheetOut",
                "TackIncreaseAngleToWind",
                "SeaJibe",
                "BasicJibe"
            ]
        );
    }

    #[test]
    fn every_default_is_valid_by_its_own_declaration() {
        for s in SPECS {
            assert_eq!(s.check(s.default), Ok(()), "{}", s.name);
            assert!(s.min <= s.max, "{}", s.name);
            assert!(!s.description.is_empty(), "{}", s.name);
        }
    }

    #[test]
    fn the_range_edges_are_accepted_and_just_outside_refused() {
        for s in SPECS {
            let step = match s.kind {
                ParamKind::Int => 1.0,
                ParamKind::Float => 1e-3,
            };
            for inside in [s.min, s.max] {
                if s.value_name(inside).is_some() || matches!(s.values, Values::Any) {
                    assert_eq!(s.check(inside), Ok(()), "{} = {inside}", s.name);
                }
            }
            for outside in [s.min - step, s.max + step, f64::NAN, f64::INFINITY] {
                let e = s.check(outside).expect_err(s.name);
                assert!(!e.is_empty());
            }
        }
    }

    #[test]
    fn the_rudder_limit_cannot_exceed_the_mechanical_limit() {
        let s = spec("HELM_RUD_LIM").expect("declared");
        assert_eq!(s.max, RUDDER_MECHANICAL_LIMIT_DEG);
        assert!(s.check(40.0).is_ok());
        assert_eq!(
            s.check(60.0),
            Err("must be within [1, 40], got 60".to_string())
        );
    }

    #[test]
    fn named_values_are_the_only_values_of_an_enumeration() {
        let a = spec("FS_GCS_ACTION").expect("declared");
        assert_eq!(
            a.named_values(),
            vec![(0, "none"), (4, "Hold"), (10, "Auto")]
        );
        assert!(a.check(4.0).is_ok());
        assert_eq!(
            a.check(7.0),
            Err("must be one of 0 none, 4 Hold, 10 Auto, got 7".to_string())
        );
        assert_eq!(a.value_name(10.0), Some("Auto"));
        let p = spec("TACK_PROC2").expect("declared");
        assert_eq!(p.value_name(0.0), Some("none"));
        assert_eq!(p.value_name(4.0), Some("BasicJibe"));
        assert_eq!(p.max, PROCEDURES.len() as f64);
        assert!(p.check(PROCEDURES.len() as f64 + 1.0).is_err());
        assert!(p.check(1.5).is_err());
    }

    #[test]
    fn procedure_slots_have_their_parameters() {
        for slot in 0..PROCEDURE_SLOTS {
            let name = procedure_param(slot);
            assert_eq!(procedure_slot(&name), Some(slot));
            assert!(spec(&name).is_some(), "{name}");
        }
        assert_eq!(procedure_slot("TACK_PROC0"), None);
        assert_eq!(procedure_slot("TACK_PROC7"), None);
        assert_eq!(procedure_slot("TACK_TIMEOUT"), None);
    }

    fn repo_file(path: &str) -> String {
        let full = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("..")
            .join(path);
        std::fs::read_to_string(&full).unwrap_or_else(|e| panic!("{}: {e}", full.display()))
    }

    #[test]
    fn the_metadata_file_is_up_to_date() {
        let committed = repo_file("assets/mavlink/parameters.json");
        assert!(
            committed == metadata_json(),
            "assets/mavlink/parameters.json is stale: write it again with \
             `cargo run -p autopilot -- params --metadata assets/mavlink/parameters.json`"
        );
        let doc: serde_json::Value = serde_json::from_str(&committed).expect("JSON");
        assert_eq!(doc["schema"], METADATA_SCHEMA);
        assert_eq!(
            doc["parameters"].as_array().map(Vec::len),
            Some(SPECS.len())
        );
    }

    #[test]
    fn the_readme_table_is_the_declaration() {
        let readme = repo_file("README.md");
        let table = readme_table();
        assert!(
            readme.contains(&table),
            "README.md's parameter table differs from contract::params::SPECS; it should read:\n{table}"
        );
    }
}
