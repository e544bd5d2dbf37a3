//! The dependency direction, checked: the sans-IO core (`helm`, with its procedures and
//! selector, `navigation`, `pilot`) imports nothing of the edge.
//!
//! Every source file of the core is read up to its tests (`#[cfg(test)]`: a test may build its
//! inputs from the boat configuration) and every path it names is checked: within the crate
//! only `crate::helm`, `crate::navigation` and `crate::pilot`; not the configuration's TOML
//! layer, the runtime, the batch simulator, the Monte Carlo, the CLI, the vessel, the modes,
//! the parameter protocol or the statistics files; outside it, no tokio, toml, clap, link,
//! simulated or hardware boat, and no clock, thread, socket, file or process of `std`.

use std::path::{Path, PathBuf};

/// The modules of the core, under `autopilot/src`.
const CORE: [&str; 3] = ["helm", "navigation", "pilot"];

/// What the core may name of its own crate.
const CRATE_ALLOWED: [&str; 3] = ["helm", "navigation", "pilot"];

/// Paths outside the crate the core must not name.
const FORBIDDEN: [&str; 14] = [
    "tokio::",
    "toml::",
    "clap::",
    "link::",
    "tracing_subscriber::",
    "drivers::sim",
    "drivers::hw",
    "std::time",
    "std::thread",
    "std::net",
    "std::fs",
    "std::process",
    "Instant::now",
    "SystemTime",
];

/// Files allowed one forbidden path each, with the reason; an exception no longer needed is
/// itself a failure, so the list only shrinks. None is left: the mission file's reader moved to
/// the `contract` crate.
const EXCEPTIONS: [(&str, &str, &str); 0] = [];

fn rust_files(dir: &Path, out: &mut Vec<PathBuf>) {
    let entries = std::fs::read_dir(dir).unwrap_or_else(|e| panic!("{}: {e}", dir.display()));
    for entry in entries {
        let path = entry.expect("a directory entry").path();
        if path.is_dir() {
            rust_files(&path, out);
        } else if path.extension().is_some_and(|e| e == "rs") {
            out.push(path);
        }
    }
}

/// The code of a file before its tests, without comments.
fn code(text: &str) -> String {
    text.lines()
        .take_while(|l| !l.trim_start().starts_with("#[cfg(test)]"))
        .map(|l| match l.find("//") {
            Some(i) => &l[..i],
            None => l,
        })
        .collect::<Vec<_>>()
        .join("\n")
}

/// The crate modules a piece of code names (`crate::x`, and each of `crate::{x, y}`).
fn crate_modules(code: &str) -> Vec<String> {
    let mut found = Vec::new();
    let mut rest = code;
    while let Some(i) = rest.find("crate::") {
        rest = &rest[i + "crate::".len()..];
        if let Some(group) = rest.strip_prefix('{') {
            let end = group.find('}').unwrap_or(group.len());
            for item in group[..end].split(',') {
                let name: String = item
                    .trim()
                    .chars()
                    .take_while(|c| c.is_alphanumeric() || *c == '_')
                    .collect();
                if !name.is_empty() {
                    found.push(name);
                }
            }
        } else {
            found.push(
                rest.chars()
                    .take_while(|c| c.is_alphanumeric() || *c == '_')
                    .collect(),
            );
        }
    }
    found
}

/// Whether `code` names `path` as a path of its own (not the tail of a longer one, as
/// `mavlink::` is not `link::`).
fn names(code: &str, path: &str) -> bool {
    code.match_indices(path).any(|(i, _)| {
        !code[..i]
            .chars()
            .next_back()
            .is_some_and(|c| c.is_alphanumeric() || c == '_' || c == ':')
    })
}

/// Every breach in one file's code, as `what it names`.
fn breaches(code: &str) -> Vec<String> {
    let mut v: Vec<String> = crate_modules(code)
        .into_iter()
        .filter(|m| !CRATE_ALLOWED.contains(&m.as_str()))
        .map(|m| format!("crate::{m}"))
        .collect();
    v.extend(
        FORBIDDEN
            .iter()
            .filter(|p| names(code, p))
            .map(|p| p.to_string()),
    );
    v
}

#[test]
fn the_scanner_sees_what_it_looks_for() {
    assert_eq!(
        breaches("use crate::config::BoatConfig;"),
        ["crate::config"]
    );
    assert_eq!(
        breaches("use crate::{helm::Helm, runtime, sim::Setup};"),
        ["crate::runtime", "crate::sim"]
    );
    assert_eq!(
        breaches("let t = std::time::Instant::now();"),
        ["std::time"]
    );
    assert_eq!(breaches("let t = Instant::now();"), ["Instant::now"]);
    assert_eq!(breaches("use tokio::sync::mpsc;"), ["tokio::"]);
    assert!(breaches(&code("use mavlink::common; // crate::config")).is_empty());
    assert!(
        breaches(&code(
            "use crate::helm::Helm;\n#[cfg(test)]\nuse crate::config;"
        ))
        .is_empty()
    );
}

#[test]
fn the_core_imports_nothing_of_the_edge() {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let mut files = Vec::new();
    for module in CORE {
        rust_files(&src.join(module), &mut files);
        let flat = src.join(format!("{module}.rs"));
        if flat.exists() {
            files.push(flat);
        }
    }
    assert!(files.len() > 20, "the core's files were found: {files:?}");
    let mut problems = Vec::new();
    let mut used = vec![false; EXCEPTIONS.len()];
    for file in &files {
        let rel = file
            .strip_prefix(&src)
            .expect("under src")
            .to_string_lossy()
            .replace('\\', "/");
        let text = std::fs::read_to_string(file).expect("readable");
        for what in breaches(&code(&text)) {
            match EXCEPTIONS
                .iter()
                .position(|(f, p, _)| *f == rel && *p == what)
            {
                Some(k) => used[k] = true,
                None => problems.push(format!("{rel}: names {what}")),
            }
        }
    }
    for (k, (file, path, why)) in EXCEPTIONS.iter().enumerate() {
        if !used[k] {
            problems.push(format!(
                "{file}: no longer names {path} ({why}): remove its exception"
            ));
        }
    }
    assert!(problems.is_empty(), "{}", problems.join("\n"));
}
