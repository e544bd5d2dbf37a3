//! The vessel's parameters as the link's parameter table: names, types, ranges, validators.

use crate::params::{ParamKind, Params};
use link::{ParamDef, ParamTable, ParamType};

/// The link's table for these parameters: range and type are checked by the link itself;
/// the rules that tie parameters together are checked when the change reaches the vessel.
pub fn param_table(params: &Params) -> Result<ParamTable, String> {
    let mut table = ParamTable::new();
    for (spec, value) in params.list() {
        let ty = match spec.kind {
            ParamKind::Float => ParamType::F32,
            ParamKind::Int => ParamType::I32,
        };
        let kind = spec.kind;
        let def = ParamDef::new(
            spec.name,
            value as f32,
            ty,
            spec.min as f32,
            spec.max as f32,
        )
        .with_validator(move |v| {
            if kind == ParamKind::Int && v.fract() != 0.0 {
                Err(format!("must be an integer, got {v}"))
            } else {
                Ok(())
            }
        });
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
    fn every_parameter_is_in_the_table() {
        let p = Params {
            boat: BoatConfig::default(),
            modes: ModeConfig::default(),
        };
        let t = param_table(&p).expect("table");
        assert_eq!(t.len(), Params::specs().len());
        assert_eq!(t.by_name("TACK_TIMEOUT").map(|d| d.value()), Some(30.0));
    }
}
