//! The vessel's parameters as the link's parameter table: names, types and ranges from their
//! one declaration (`contract::params`), values from the vessel.

use crate::params::{ParamKind, Params};
use link::{ParamDef, ParamTable, ParamType};

/// The link's table for these parameters: type and range are checked by the link itself; the
/// rest (named values, the rules that tie parameters together) by the vessel, which answers.
pub fn param_table(params: &Params) -> Result<ParamTable, String> {
    let mut table = ParamTable::new();
    for (spec, value) in params.list() {
        let ty = match spec.kind {
            ParamKind::Float => ParamType::F32,
            ParamKind::Int => ParamType::I32,
        };
        let def = ParamDef::new(
            spec.name,
            value as f32,
            ty,
            spec.min as f32,
            spec.max as f32,
        );
        table
            .add(def)
            .map_err(|e| format!("parameter {}: {e}", spec.name))?;
    }
    Ok(table)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::BoatConfig;
    use crate::modes::ModeConfig;

    #[test]
    fn every_parameter_is_in_the_table_as_declared() {
        let p = Params {
            boat: BoatConfig::default(),
            modes: ModeConfig::default(),
        };
        let t = param_table(&p).expect("table");
        assert_eq!(t.len(), Params::specs().len());
        for (i, s) in Params::specs().iter().enumerate() {
            let d = t.get(i).expect("in order");
            assert_eq!(d.name(), s.name);
            assert_eq!(d.range(), (s.min as f32, s.max as f32), "{}", s.name);
            assert_eq!(d.value(), s.default as f32, "{}", s.name);
        }
        assert!(t.check("HELM_RUD_LIM", 60.0).is_err(), "beyond the servos");
        assert!(t.check("TACK_PROC1", 1.5).is_err(), "an integer");
    }
}
