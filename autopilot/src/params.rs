//! The boat's parameters as the MAVLink parameter protocol sees them: names of at most 16
//! characters, values as numbers, each with its range, read from and written to the boat
//! configuration, the mode settings and the RC override mapping.
//!
//! A value is accepted only if the whole configuration stays valid; a refused value leaves
//! everything as it was and says why.

use crate::config::BoatConfig;
use crate::helm::procedure;
use crate::modes::{FailsafeAction, ModeConfig};
use serde::{Deserialize, Serialize};

/// How a parameter's value is typed on the wire.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum ParamKind {
    /// A real number.
    Float,
    /// An integer (sent as a float holding an integer value).
    Int,
}

/// One parameter's description.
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
    /// What it sets.
    pub doc: &'static str,
}

/// What a change of parameter requires of its owner.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Affects {
    /// The helm (and its selector) must be rebuilt from the boat configuration.
    Helm,
    /// The mode settings changed.
    Modes,
}

/// How a ground station's RC override pulses map onto the servos: the link's one mapping
/// ([`link::rc::mapping`]: rudder 1000 us full port, 1500 centre, 2000 full starboard; sheet
/// 1000 us fully in, 2000 us fully out), which the console uses too. (Which channels carry them
/// is the link's setting, `[link]` of the run configuration.)
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RcMapping;

impl RcMapping {
    /// Rudder degrees for a pulse, within `±limit`.
    pub fn rudder_from_us(us: u16, limit: f64) -> f64 {
        link::rc::mapping::rudder_from_us(us, limit)
    }

    /// Sheet for a pulse, within [0, 1].
    pub fn sheet_from_us(us: u16) -> f64 {
        link::rc::mapping::sheet_from_us(us)
    }

    /// The pulse for a rudder angle (as SERVO_OUTPUT_RAW reports it).
    pub fn rudder_to_us(deg: f64, limit: f64) -> u16 {
        link::rc::mapping::rudder_to_us(deg, limit)
    }

    /// The pulse for a sheet.
    pub fn sheet_to_us(sheet: f64) -> u16 {
        link::rc::mapping::sheet_to_us(sheet)
    }
}

/// Slots of the procedure list exposed as parameters.
pub const PROCEDURE_SLOTS: usize = 6;

const SPECS: &[ParamSpec] = &[
    spec(
        "HELM_RUD_LIM",
        ParamKind::Float,
        1.0,
        90.0,
        "rudder limit, deg",
    ),
    spec(
        "HELM_BEAT_ANG",
        ParamKind::Float,
        20.0,
        80.0,
        "beating angle, deg",
    ),
    spec(
        "HELM_DONE_MAX",
        ParamKind::Float,
        60.0,
        180.0,
        "completion window upper bound, deg",
    ),
    spec(
        "HELM_KP",
        ParamKind::Float,
        0.0,
        10.0,
        "heading PID proportional gain",
    ),
    spec(
        "HELM_KI",
        ParamKind::Float,
        0.0,
        10.0,
        "heading PID integral gain",
    ),
    spec(
        "HELM_KD",
        ParamKind::Float,
        0.0,
        10.0,
        "heading PID derivative gain",
    ),
    spec(
        "HELM_I_LIM",
        ParamKind::Float,
        0.0,
        90.0,
        "heading PID integral limit, deg",
    ),
    spec(
        "SAIL_OUT_OFS",
        ParamKind::Float,
        -1.0,
        1.0,
        "sheet eased by sheet-out procedures",
    ),
    spec(
        "TACK_TIMEOUT",
        ParamKind::Float,
        1.0,
        600.0,
        "tack attempt timeout, s",
    ),
    spec(
        "TACK_EXPLORE",
        ParamKind::Float,
        0.0,
        1.0,
        "exploration coefficient",
    ),
    spec(
        "TIA_ANGLE",
        ParamKind::Float,
        1.0,
        179.0,
        "TackIncreaseAngleToWind bear-away, deg",
    ),
    spec(
        "TIA_DURATION",
        ParamKind::Float,
        0.0,
        60.0,
        "TackIncreaseAngleToWind duration, s",
    ),
    spec(
        "TACK_PROC1",
        ParamKind::Int,
        0.0,
        32.0,
        "1st procedure (0 none, 1.. see docs)",
    ),
    spec("TACK_PROC2", ParamKind::Int, 0.0, 32.0, "2nd procedure"),
    spec("TACK_PROC3", ParamKind::Int, 0.0, 32.0, "3rd procedure"),
    spec("TACK_PROC4", ParamKind::Int, 0.0, 32.0, "4th procedure"),
    spec("TACK_PROC5", ParamKind::Int, 0.0, 32.0, "5th procedure"),
    spec("TACK_PROC6", ParamKind::Int, 0.0, 32.0, "6th procedure"),
    spec(
        "FS_GCS_TIMEOUT",
        ParamKind::Float,
        1.0,
        120.0,
        "ground station lost after, s",
    ),
    spec(
        "FS_GCS_ACTION",
        ParamKind::Int,
        0.0,
        10.0,
        "on loss: 0 none, 4 hold, 10 auto",
    ),
    spec(
        "FS_GCS_ALL",
        ParamKind::Int,
        0.0,
        1.0,
        "failsafe in every mode, not only manual",
    ),
    spec(
        "RC_TIMEOUT",
        ParamKind::Float,
        0.1,
        10.0,
        "RC override expiry, s",
    ),
];

const fn spec(
    name: &'static str,
    kind: ParamKind,
    min: f64,
    max: f64,
    doc: &'static str,
) -> ParamSpec {
    ParamSpec {
        name,
        kind,
        min,
        max,
        doc,
    }
}

/// The parameters' backing state.
#[derive(Debug, Clone, PartialEq)]
pub struct Params {
    /// The boat configuration.
    pub boat: BoatConfig,
    /// The mode settings.
    pub modes: ModeConfig,
}

/// A refused value.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum ParamError {
    /// No parameter has that name.
    #[error("no parameter named {0:?}")]
    Unknown(String),
    /// The value is outside the parameter's range or breaks a rule.
    #[error("{name}: {why}")]
    Refused {
        /// The parameter.
        name: String,
        /// Why.
        why: String,
    },
}

impl Params {
    /// Every parameter's description, in their index order.
    pub fn specs() -> &'static [ParamSpec] {
        SPECS
    }

    /// The description of a parameter.
    pub fn spec(name: &str) -> Option<&'static ParamSpec> {
        SPECS.iter().find(|s| s.name == name)
    }

    /// The value of a parameter.
    pub fn get(&self, name: &str) -> Option<f64> {
        let b = &self.boat;
        Some(match name {
            "HELM_RUD_LIM" => b.helm.rudder_limit_deg,
            "HELM_BEAT_ANG" => b.helm.beating_angle_deg,
            "HELM_DONE_MAX" => b.helm.completion_max_deg,
            "HELM_KP" => b.helm.pid.kp,
            "HELM_KI" => b.helm.pid.ki,
            "HELM_KD" => b.helm.pid.kd,
            "HELM_I_LIM" => b.helm.pid.integral_limit_deg,
            "SAIL_OUT_OFS" => b.sail.sheet_out_offset,
            "TACK_TIMEOUT" => b.tack.timeout_s,
            "TACK_EXPLORE" => b.tack.exploration,
            "TIA_ANGLE" => b.tack.increase_angle_to_wind.angle_deg,
            "TIA_DURATION" => b.tack.increase_angle_to_wind.duration_s,
            "FS_GCS_TIMEOUT" => self.modes.gcs_timeout_s,
            "FS_GCS_ACTION" => f64::from(self.modes.gcs_action.code()),
            "FS_GCS_ALL" => f64::from(u8::from(self.modes.gcs_failsafe_in_all_modes)),
            "RC_TIMEOUT" => self.modes.rc_override_timeout_s,
            _ => {
                let slot = procedure_slot(name)?;
                match b.tack.procedures.get(slot) {
                    Some(p) => procedure::NAMES
                        .iter()
                        .position(|n| n == p)
                        .map(|i| (i + 1) as f64)
                        .unwrap_or(0.0),
                    None => 0.0,
                }
            }
        })
    }

    /// Every parameter with its value, in index order.
    pub fn list(&self) -> Vec<(&'static ParamSpec, f64)> {
        SPECS
            .iter()
            .filter_map(|s| self.get(s.name).map(|v| (s, v)))
            .collect()
    }

    /// Sets a parameter; on refusal nothing changes.
    pub fn set(&mut self, name: &str, value: f64) -> Result<Affects, ParamError> {
        let spec = Self::spec(name).ok_or_else(|| ParamError::Unknown(name.to_string()))?;
        let refuse = |why: String| ParamError::Refused {
            name: name.to_string(),
            why,
        };
        if !value.is_finite() {
            return Err(refuse(format!("must be a finite number, got {value}")));
        }
        if value < spec.min || value > spec.max {
            return Err(refuse(format!(
                "must be within [{}, {}], got {value}",
                spec.min, spec.max
            )));
        }
        if spec.kind == ParamKind::Int && value.fract() != 0.0 {
            return Err(refuse(format!("must be an integer, got {value}")));
        }
        let mut next = self.clone();
        let b = &mut next.boat;
        let affects = match name {
            "HELM_RUD_LIM" => set(&mut b.helm.rudder_limit_deg, value),
            "HELM_BEAT_ANG" => set(&mut b.helm.beating_angle_deg, value),
            "HELM_DONE_MAX" => set(&mut b.helm.completion_max_deg, value),
            "HELM_KP" => set(&mut b.helm.pid.kp, value),
            "HELM_KI" => set(&mut b.helm.pid.ki, value),
            "HELM_KD" => set(&mut b.helm.pid.kd, value),
            "HELM_I_LIM" => set(&mut b.helm.pid.integral_limit_deg, value),
            "SAIL_OUT_OFS" => set(&mut b.sail.sheet_out_offset, value),
            "TACK_TIMEOUT" => set(&mut b.tack.timeout_s, value),
            "TACK_EXPLORE" => set(&mut b.tack.exploration, value),
            "TIA_ANGLE" => set(&mut b.tack.increase_angle_to_wind.angle_deg, value),
            "TIA_DURATION" => set(&mut b.tack.increase_angle_to_wind.duration_s, value),
            "FS_GCS_TIMEOUT" => {
                next.modes.gcs_timeout_s = value;
                Affects::Modes
            }
            "FS_GCS_ACTION" => {
                next.modes.gcs_action = FailsafeAction::from_code(value as u32)
                    .ok_or_else(|| refuse(format!("must be 0, 4 or 10, got {value}")))?;
                Affects::Modes
            }
            "FS_GCS_ALL" => {
                next.modes.gcs_failsafe_in_all_modes = value != 0.0;
                Affects::Modes
            }
            "RC_TIMEOUT" => {
                next.modes.rc_override_timeout_s = value;
                Affects::Modes
            }
            _ => {
                let slot = procedure_slot(name).ok_or_else(|| ParamError::Unknown(name.into()))?;
                set_procedure(&mut b.tack.procedures, slot, value as usize).map_err(refuse)?;
                Affects::Helm
            }
        };
        next.boat
            .validate()
            .map_err(|(key, rule)| refuse(format!("{key}: {rule}")))?;
        *self = next;
        Ok(affects)
    }
}

fn set(field: &mut f64, value: f64) -> Affects {
    *field = value;
    Affects::Helm
}

fn procedure_slot(name: &str) -> Option<usize> {
    let n: usize = name.strip_prefix("TACK_PROC")?.parse().ok()?;
    (1..=PROCEDURE_SLOTS).contains(&n).then(|| n - 1)
}

/// Puts procedure number `code` (1-based in [`procedure::NAMES`], 0 = none) in `slot` of the
/// list; an emptied slot closes the gap.
fn set_procedure(list: &mut Vec<String>, slot: usize, code: usize) -> Result<(), String> {
    if code > procedure::NAMES.len() {
        return Err(format!(
            "no procedure {code} (1..{}: {})",
            procedure::NAMES.len(),
            procedure::NAMES.join(", ")
        ));
    }
    if code == 0 {
        if slot < list.len() {
            list.remove(slot);
        }
        return Ok(());
    }
    let name = procedure::NAMES[code - 1].to_string();
    if let Some(i) = list.iter().position(|p| *p == name)
        && i != slot
    {
        return Err(format!("{name} is already procedure {}", i + 1));
    }
    if slot < list.len() {
        list[slot] = name;
    } else if slot == list.len() {
        list.push(name);
    } else {
        return Err(format!(
            "the list has {} procedures: fill slot {} first",
            list.len(),
            list.len() + 1
        ));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn params() -> Params {
        Params {
            boat: BoatConfig::default(),
            modes: ModeConfig::default(),
        }
    }

    #[test]
    fn names_fit_mavlink() {
        for s in Params::specs() {
            assert!(s.name.len() <= 16, "{}", s.name);
            assert!(params().get(s.name).is_some(), "{}", s.name);
        }
    }

    #[test]
    fn set_and_read_back() {
        let mut p = params();
        assert_eq!(p.get("TACK_TIMEOUT"), Some(30.0));
        assert_eq!(p.set("TACK_TIMEOUT", 20.0), Ok(Affects::Helm));
        assert_eq!(p.get("TACK_TIMEOUT"), Some(20.0));
        assert_eq!(p.boat.tack.timeout_s, 20.0);
        assert_eq!(p.set("FS_GCS_ACTION", 4.0), Ok(Affects::Modes));
        assert_eq!(p.modes.gcs_action, FailsafeAction::Hold);
    }

    #[test]
    fn refused_values_change_nothing() {
        let mut p = params();
        let before = p.clone();
        assert!(matches!(
            p.set("TACK_EXPLORE", 1.5),
            Err(ParamError::Refused { .. })
        ));
        assert!(p.set("TACK_TIMEOUT", f64::NAN).is_err());
        assert!(p.set("FS_GCS_ACTION", 3.0).is_err());
        assert!(p.set("HELM_BEAT_ANG", 50.5).is_ok());
        assert!(p.set("TACK_PROC1", 1.5).is_err());
        assert_eq!(p.set("NOPE", 1.0), Err(ParamError::Unknown("NOPE".into())));
        p.set("HELM_BEAT_ANG", 50.0).expect("back");
        assert_eq!(p, before);
    }

    #[test]
    fn the_procedure_order_is_editable() {
        let mut p = params();
        assert_eq!(p.get("TACK_PROC1"), Some(1.0));
        assert_eq!(p.get("TACK_PROC4"), Some(4.0));
        assert_eq!(p.get("TACK_PROC5"), Some(0.0));
        // BasicJibe first is refused while it is 4th; remove it, then put it first.
        assert!(p.set("TACK_PROC1", 4.0).is_err());
        p.set("TACK_PROC4", 0.0).expect("remove");
        p.set("TACK_PROC1", 4.0).expect("BasicJibe first");
        assert_eq!(
            p.boat.tack.procedures,
            ["BasicJibe", "TackSheetOut", "TackIncreaseAngleToWind"]
        );
        p.set("TACK_PROC4", 1.0).expect("BasicTack last");
        assert_eq!(p.boat.tack.procedures.len(), 4);
        assert!(p.set("TACK_PROC6", 1.0).is_err(), "gap");
    }

    #[test]
    fn rc_pulses() {
        assert_eq!(RcMapping::rudder_from_us(1500, 40.0), 0.0);
        assert_eq!(RcMapping::rudder_from_us(2000, 40.0), 40.0);
        assert_eq!(RcMapping::rudder_from_us(900, 40.0), -40.0);
        assert_eq!(RcMapping::sheet_from_us(1500), 0.5);
        assert_eq!(RcMapping::rudder_to_us(-20.0, 40.0), 1250);
        assert_eq!(RcMapping::sheet_to_us(1.0), 2000);
    }
}
