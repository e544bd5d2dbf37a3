//! The boat's parameters as the MAVLink parameter protocol sees them, each declared once in
//! [`contract::params::SPECS`] (name, type, range, units, default, description, named values):
//! here they are read from and written to the boat configuration and the mode settings.
//!
//! A value is checked by its declaration, then the whole configuration it makes is validated
//! (the rules that tie parameters together: a procedure listed twice or a gap in the list,
//! HELM_DONE_MAX above HELM_BEAT_ANG) before anything is applied; a refused value leaves
//! everything as it was and says why. A change answers with every parameter whose value it
//! changed ([`Change`]): emptying a `TACK_PROCn` closes the gap, so the slots after it move
//! up, and `TACK_PROCn` always read back the list the boat sails.

use crate::config::BoatConfig;
use crate::helm::procedure;
use crate::modes::{FailsafeAction, ModeConfig};
pub use contract::params::{PROCEDURE_SLOTS, ParamKind, ParamSpec};
use contract::params::{SPECS, procedure_slot};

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

/// What an accepted change did.
#[derive(Debug, Clone, PartialEq)]
pub struct Change {
    /// What the owner must rebuild.
    pub affects: Affects,
    /// The value in force of the parameter set, then of every other parameter whose value
    /// changed with it (the `TACK_PROCn` after an emptied slot), in index order.
    pub values: Vec<(&'static str, f64)>,
}

impl Params {
    /// Every parameter's declaration, in their index order.
    pub fn specs() -> &'static [ParamSpec] {
        SPECS
    }

    /// The declaration of a parameter.
    pub fn spec(name: &str) -> Option<&'static ParamSpec> {
        contract::params::spec(name)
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

    /// Sets a parameter: checked by its declaration, then the whole configuration it makes
    /// is validated before anything changes; on refusal nothing changes.
    pub fn set(&mut self, name: &str, value: f64) -> Result<Change, ParamError> {
        let spec = Self::spec(name).ok_or_else(|| ParamError::Unknown(name.to_string()))?;
        let refuse = |why: String| ParamError::Refused {
            name: name.to_string(),
            why,
        };
        spec.check(value).map_err(refuse)?;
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
        let mut values: Vec<(&'static str, f64)> =
            vec![(spec.name, next.get(name).unwrap_or(value))];
        values.extend(
            next.list()
                .into_iter()
                .filter(|(s, v)| s.name != spec.name && self.get(s.name) != Some(*v))
                .map(|(s, v)| (s.name, v)),
        );
        *self = next;
        Ok(Change { affects, values })
    }
}

fn set(field: &mut f64, value: f64) -> Affects {
    *field = value;
    Affects::Helm
}

/// Puts procedure number `code` (1-based in [`procedure::NAMES`], 0 = none) in `slot` of the
/// list; an emptied slot closes the gap (the procedures after it move up).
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
        assert_eq!(
            p.set("TACK_TIMEOUT", 20.0).map(|c| c.affects),
            Ok(Affects::Helm)
        );
        assert_eq!(p.get("TACK_TIMEOUT"), Some(20.0));
        assert_eq!(p.boat.tack.timeout_s, 20.0);
        assert_eq!(
            p.set("FS_GCS_ACTION", 4.0).map(|c| c.affects),
            Ok(Affects::Modes)
        );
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
        assert_eq!(p.get("TACK_PROC4"), Some(7.0));
        assert_eq!(p.get("TACK_PROC5"), Some(4.0));
        assert_eq!(p.get("TACK_PROC6"), Some(0.0));
        // BasicJibe first is refused while it is 5th; remove it, then put it first.
        assert!(p.set("TACK_PROC1", 4.0).is_err());
        p.set("TACK_PROC5", 0.0).expect("remove");
        p.set("TACK_PROC1", 4.0).expect("BasicJibe first");
        assert_eq!(
            p.boat.tack.procedures,
            [
                "BasicJibe",
                "TackSheetOut",
                "TackIncreaseAngleToWind",
                "SeaJibe"
            ]
        );
        p.set("TACK_PROC5", 1.0).expect("BasicTack last");
        assert_eq!(p.boat.tack.procedures.len(), 5);
        p.set("TACK_PROC5", 0.0).expect("remove the last");
        assert!(p.set("TACK_PROC6", 1.0).is_err(), "gap");
    }

    #[test]
    fn every_default_is_the_declared_default() {
        let p = params();
        for s in Params::specs() {
            assert_eq!(p.get(s.name), Some(s.default), "{}", s.name);
        }
    }

    /// Every parameter's range edges, table-driven from the declaration: each edge is
    /// accepted (where the rest of the default configuration allows it), just outside refused.
    #[test]
    fn every_range_edge() {
        for s in Params::specs() {
            let step = match s.kind {
                ParamKind::Int => 1.0,
                ParamKind::Float => 1e-3,
            };
            for outside in [s.min - step, s.max + step] {
                let mut p = params();
                let before = p.clone();
                let e = p.set(s.name, outside).expect_err(s.name);
                assert!(e.to_string().starts_with(s.name), "{e}");
                assert_eq!(p, before, "{} = {outside}", s.name);
            }
            // Edges the declaration names or that are free values; the procedure list and the
            // failsafe action have their own rules below.
            if procedure_slot(s.name).is_some() || s.name == "FS_GCS_ACTION" {
                continue;
            }
            for edge in [s.min, s.max] {
                let mut p = params();
                if s.name == "HELM_BEAT_ANG" {
                    p.set("HELM_DONE_MAX", 180.0).expect("room above");
                }
                let c = p.set(s.name, edge).unwrap_or_else(|e| panic!("{e}"));
                assert_eq!(c.values, vec![(s.name, edge)]);
                assert_eq!(p.get(s.name), Some(edge));
            }
        }
    }

    #[test]
    fn the_rudder_limit_stops_at_the_mechanical_limit() {
        let mut p = params();
        assert!(p.set("HELM_RUD_LIM", 40.0).is_ok());
        let e = p.set("HELM_RUD_LIM", 60.0).expect_err("beyond the servos");
        assert_eq!(
            e.to_string(),
            "HELM_RUD_LIM: must be within [1, 40], got 60"
        );
        assert_eq!(p.boat.helm.rudder_limit_deg, 40.0);
    }

    #[test]
    fn cross_parameter_rules_are_checked_before_anything_changes() {
        let cases: &[(&str, f64, &str)] = &[
            (
                "FS_GCS_ACTION",
                7.0,
                "must be one of 0 none, 4 Hold, 10 Auto",
            ),
            ("TACK_PROC2", 1.0, "BasicTack is already procedure 1"),
            ("TACK_PROC6", 7.0, "SeaJibe is already procedure 4"),
            ("HELM_DONE_MAX", 60.0, "HELM_DONE_MAX"),
        ];
        for (name, value, why) in cases {
            let mut p = params();
            p.set("HELM_BEAT_ANG", 70.0).expect("beating angle");
            let before = p.clone();
            let e = p.set(name, *value).expect_err(name).to_string();
            assert!(e.contains(why) || e.contains("beating"), "{name}: {e}");
            assert_eq!(p, before, "{name}");
        }
    }

    /// TACK_PROC1=0 then TACK_PROC2=1: the slots read back the list the boat sails
    /// (today's link table read [0, 1, 3, 4] while the boat sailed [TackSheetOut, BasicTack,
    /// BasicJibe]); a refused TACK_PROC1=1 then leaves TACK_PROC1 as it was, 2.
    #[test]
    fn procedure_slots_read_back_the_list_sailed() {
        let mut p = params();
        let c = p.set("TACK_PROC1", 0.0).expect("remove the first");
        assert_eq!(
            c.values,
            vec![
                ("TACK_PROC1", 2.0),
                ("TACK_PROC2", 3.0),
                ("TACK_PROC3", 7.0),
                ("TACK_PROC4", 4.0),
                ("TACK_PROC5", 0.0)
            ]
        );
        let c = p.set("TACK_PROC2", 1.0).expect("BasicTack second");
        assert_eq!(c.values, vec![("TACK_PROC2", 1.0)]);
        let slots: Vec<f64> = (1..=PROCEDURE_SLOTS)
            .map(|n| p.get(&format!("TACK_PROC{n}")).expect("slot"))
            .collect();
        assert_eq!(slots, [2.0, 1.0, 7.0, 4.0, 0.0, 0.0]);
        assert_eq!(
            p.boat.tack.procedures,
            ["TackSheetOut", "BasicTack", "SeaJibe", "BasicJibe"]
        );
        assert!(p.set("TACK_PROC1", 1.0).is_err(), "BasicTack is 2nd");
        assert_eq!(p.get("TACK_PROC1"), Some(2.0));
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
