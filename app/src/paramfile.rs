//! Parameter sets in a file: MAVProxy's `param save` format, so a set saved here loads in
//! MAVProxy (`param load FILE`) and the other way round.
//!
//! One parameter a line, `NAME VALUE`: the name (at most 16 characters, padded to 16 as
//! MAVProxy writes it), white space, the value (a decimal number with a `.`, as many digits as
//! the `f32` it travels as needs). `#` starts a comment; blank lines are skipped. Lines written
//! by Mission Planner (`NAME,VALUE`) are read too. A line that is not one of these, a name
//! given twice or a value that is not a finite number is refused with the file, the line and
//! what was expected.

use std::collections::BTreeMap;

use crate::params::{ParamEntry, type_range};

/// Longest parameter name (MAVLink's `param_id`).
pub const MAX_NAME: usize = 16;

/// A parameter set: name to value, in name order.
pub type ParamSet = BTreeMap<String, f32>;

/// The text of a parameter file holding `entries`, with a comment line `header` on top.
pub fn format(header: &str, entries: &[ParamEntry]) -> String {
    let mut out = format!("# {header}\n");
    let mut sorted: Vec<&ParamEntry> = entries.iter().collect();
    sorted.sort_by(|a, b| a.name.cmp(&b.name));
    for e in sorted {
        out.push_str(&format!("{:<16} {}\n", e.name, value_text(e.value, e.ty)));
    }
    out
}

/// A value as the file writes it: integers without a fraction, reals as the shortest decimal
/// that reads back as the same `f32`.
pub fn value_text(v: f32, ty: u8) -> String {
    if type_range(ty).is_some() {
        format!("{}", v.round() as i64)
    } else {
        format!("{v}")
    }
}

/// Reads the text of a parameter file named `file` (for the errors).
pub fn parse(file: &str, text: &str) -> Result<ParamSet, String> {
    let mut set = ParamSet::new();
    for (i, raw) in text.lines().enumerate() {
        let n = i + 1;
        let line = raw.split('#').next().unwrap_or("").trim();
        if line.is_empty() {
            continue;
        }
        let mut fields = line
            .split(|c: char| c == ',' || c.is_whitespace())
            .filter(|f| !f.is_empty());
        let (Some(name), Some(value), None) = (fields.next(), fields.next(), fields.next()) else {
            return Err(format!(
                "{file}:{n}: expected NAME VALUE (MAVProxy's param file), got {line:?}"
            ));
        };
        if name.len() > MAX_NAME || !name.chars().all(|c| c.is_ascii_graphic()) {
            return Err(format!(
                "{file}:{n}: {name:?} is not a parameter name (at most {MAX_NAME} printable characters)"
            ));
        }
        let v: f32 = value
            .parse()
            .ok()
            .filter(|v: &f32| v.is_finite())
            .ok_or_else(|| format!("{file}:{n}: {name}: expected a number, got {value:?}"))?;
        if set.insert(name.to_owned(), v).is_some() {
            return Err(format!("{file}:{n}: {name} is given twice"));
        }
    }
    Ok(set)
}

/// One parameter that differs between the boat and a set.
#[derive(Debug, Clone, PartialEq)]
pub struct DiffRow {
    /// The parameter's name.
    pub name: String,
    /// The boat's value, None when the boat has no such parameter.
    pub boat: Option<f32>,
    /// The set's value, None when the set does not give it.
    pub set: Option<f32>,
    /// Whether the console would send the set's value: Ok, or why not (out of range, not on
    /// the boat).
    pub sendable: Result<(), String>,
}

/// The differences between the boat's parameters and a set: a row per parameter whose
/// values differ or that only one side has, in name order; `partial` when the set gives only
/// some parameters (a set loaded from a file), so the boat's others are not listed.
pub fn diff(entries: &[ParamEntry], set: &ParamSet, partial: bool) -> Vec<DiffRow> {
    let mut rows = Vec::new();
    for (name, &v) in set {
        match entries.iter().find(|e| &e.name == name) {
            None => rows.push(DiffRow {
                name: name.clone(),
                boat: None,
                set: Some(v),
                sendable: Err("not a parameter of this boat".into()),
            }),
            Some(e) if e.value != v => rows.push(DiffRow {
                name: name.clone(),
                boat: Some(e.value),
                set: Some(v),
                sendable: e.check(&v.to_string()).map(|_| ()),
            }),
            Some(_) => {}
        }
    }
    if !partial {
        for e in entries.iter().filter(|e| !set.contains_key(&e.name)) {
            rows.push(DiffRow {
                name: e.name.clone(),
                boat: Some(e.value),
                set: None,
                sendable: Err("not in the set".into()),
            });
        }
        rows.sort_by(|a, b| a.name.cmp(&b.name));
    }
    rows
}

/// The declared defaults of every parameter (`contract::params`), as a set.
pub fn defaults() -> ParamSet {
    contract::params::SPECS
        .iter()
        .map(|s| (s.name.to_owned(), s.default as f32))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::params::ParamStatus;

    fn e(name: &str, value: f32, ty: u8) -> ParamEntry {
        ParamEntry {
            name: name.into(),
            value,
            ty,
            index: 0,
            status: ParamStatus::Idle,
        }
    }

    #[test]
    fn saves_as_mavproxy_and_reads_back() {
        let entries = vec![e("TACK_TIMEOUT", 25.5, 9), e("TACK_PROC1", 2.0, 6)];
        let text = format("windward parameters", &entries);
        assert_eq!(
            text,
            "# windward parameters\nTACK_PROC1       2\nTACK_TIMEOUT     25.5\n"
        );
        let set = parse("a.parm", &text).expect("reads");
        assert_eq!(set.get("TACK_TIMEOUT"), Some(&25.5));
        assert_eq!(set.get("TACK_PROC1"), Some(&2.0));
        // MAVProxy's %f and Mission Planner's commas.
        let set = parse("b.parm", "TACK_TIMEOUT 25.500000\nHELM_KP,0.5 # gain\n\n").expect("reads");
        assert_eq!(set.len(), 2);
    }

    #[test]
    fn bad_lines_name_the_file_and_line() {
        assert_eq!(
            parse("a.parm", "TACK_TIMEOUT\n"),
            Err(
                "a.parm:1: expected NAME VALUE (MAVProxy's param file), got \"TACK_TIMEOUT\""
                    .into()
            )
        );
        assert_eq!(
            parse("a.parm", "# x\nTACK_TIMEOUT abc\n"),
            Err("a.parm:2: TACK_TIMEOUT: expected a number, got \"abc\"".into())
        );
        assert!(
            parse("a.parm", "A 1\nA 2\n")
                .expect_err("twice")
                .contains("given twice")
        );
        assert!(parse("a.parm", "A nan\n").is_err());
        assert!(
            parse("a.parm", "AVERYLONGPARAMETERNAME 1\n")
                .expect_err("long")
                .contains("at most 16")
        );
    }

    #[test]
    fn diff_lists_what_differs_and_what_can_be_sent() {
        let entries = vec![e("TACK_TIMEOUT", 30.0, 9), e("HELM_KP", 0.5, 9)];
        let set: ParamSet = [
            ("TACK_TIMEOUT".to_owned(), 20.0),
            ("HELM_KP".to_owned(), 0.5),
            ("HELM_RUD_LIM".to_owned(), 30.0),
        ]
        .into();
        let rows = diff(&entries, &set, true);
        assert_eq!(rows.len(), 2);
        assert_eq!(rows[0].name, "HELM_RUD_LIM");
        assert!(rows[0].sendable.is_err());
        assert_eq!((rows[1].boat, rows[1].set), (Some(30.0), Some(20.0)));
        assert_eq!(rows[1].sendable, Ok(()));
        let mut bad = set.clone();
        bad.insert("TACK_TIMEOUT".into(), 9999.0);
        assert!(diff(&entries, &bad, true)[1].sendable.is_err());
    }
}
