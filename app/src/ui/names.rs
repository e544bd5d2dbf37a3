//! The procedures' short names, from one table: what a narrow column shows instead of cutting
//! a name (`BasicTack` is never shown as `Basic`, nor `TackSheetOut` as `SheetO`).

/// (the helm's name, the short name), for every procedure of `contract::params::PROCEDURES`.
pub const SHORT_NAMES: &[(&str, &str)] = &[
    ("BasicTack", "Basic tack"),
    ("TackSheetOut", "Sheet out"),
    ("TackIncreaseAngleToWind", "Wider angle"),
    ("BasicJibe", "Jibe"),
    ("InIronsRecovery", "Out of irons"),
    ("SeaTack", "Sea tack"),
    ("SeaJibe", "Sea jibe"),
];

/// The width a column needs for every short name.
pub const SHORT_WIDTH: usize = 12;

/// The short name of a procedure; an unknown one is cut to [`SHORT_WIDTH`] with a `…`.
pub fn short(name: &str) -> String {
    if let Some((_, s)) = SHORT_NAMES.iter().find(|(n, _)| *n == name) {
        return (*s).to_owned();
    }
    fit(name, SHORT_WIDTH)
}

/// `text` in at most `width` characters, the last a `…` when it is cut.
pub fn fit(text: &str, width: usize) -> String {
    if text.chars().count() <= width {
        return text.to_owned();
    }
    let mut s: String = text.chars().take(width.saturating_sub(1)).collect();
    s.push('…');
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_procedure_has_a_short_name_that_fits() {
        for p in contract::params::PROCEDURES {
            let s = SHORT_NAMES.iter().find(|(n, _)| n == p);
            let (_, s) = s.unwrap_or_else(|| panic!("{p} has no short name"));
            assert!(s.chars().count() <= SHORT_WIDTH, "{s}");
        }
        assert_eq!(short("TackSheetOut"), "Sheet out");
        assert_eq!(short("SomeNewProcedureName"), "SomeNewProc…");
        assert_eq!(short("Mine"), "Mine");
    }
}
