//! Generates the Windward dialect's Rust messages from `assets/mavlink/windward.xml` (which
//! includes `common.xml`) with the `mavlink` crate's own generator, `mavlink-bindgen`.
//!
//! One change is made to the definitions before generating, in a copy under `OUT_DIR` (the
//! files in `assets/mavlink/` stay verbatim, as pymavlink reads them): fields typed by the
//! `MAV_CMD` enum (COMMAND_LONG.command, COMMAND_ACK.command, MISSION_ITEM_INT.command, ...)
//! are generated as plain `uint16_t`. The set of commands is open: a receiver must answer a
//! command it does not know with COMMAND_ACK UNSUPPORTED, and mission items may name commands
//! the boat cannot run, so such a frame must decode. The wire format and CRC_EXTRA are the
//! same (the `enum` attribute enters neither); the `MavCmd` enum itself is still generated.

use std::env;
use std::fs;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

/// The definitions folder, relative to this crate.
const DEFINITIONS: &str = "../assets/mavlink";
/// The dialect generated; the others in the folder are its includes.
const DIALECT: &str = "windward.xml";
/// The attribute removed from `<field>` elements (see the module documentation).
const OPEN_ENUM_ATTRIBUTE: &str = " enum=\"MAV_CMD\"";

fn main() -> ExitCode {
    match run() {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("link/build.rs: {e}");
            ExitCode::FAILURE
        }
    }
}

fn run() -> Result<(), String> {
    let manifest =
        env::var("CARGO_MANIFEST_DIR").map_err(|e| format!("CARGO_MANIFEST_DIR: {e}"))?;
    let out = PathBuf::from(env::var("OUT_DIR").map_err(|e| format!("OUT_DIR: {e}"))?);
    let source = Path::new(&manifest).join(DEFINITIONS);
    let definitions = out.join("definitions");
    fs::create_dir_all(&definitions)
        .map_err(|e| format!("{}: cannot create: {e}", definitions.display()))?;
    println!("cargo:rerun-if-changed={}", source.display());
    // The generated code has optional derives behind features of the `mavlink` crate that this
    // crate does not have; they stay off, and are declared so that rustc does not warn.
    println!("cargo::rustc-check-cfg=cfg(feature, values(\"serde\", \"arbitrary\", \"ts-rs\"))");
    let entries =
        fs::read_dir(&source).map_err(|e| format!("{}: cannot read: {e}", source.display()))?;
    for entry in entries {
        let path = entry
            .map_err(|e| format!("{}: cannot read: {e}", source.display()))?
            .path();
        if path.extension().is_none_or(|x| x != "xml") {
            continue;
        }
        println!("cargo:rerun-if-changed={}", path.display());
        let text = fs::read_to_string(&path)
            .map_err(|e| format!("{}: cannot read: {e}", path.display()))?;
        let target = definitions.join(path.file_name().unwrap_or_default());
        fs::write(&target, open_commands(&text))
            .map_err(|e| format!("{}: cannot write: {e}", target.display()))?;
    }
    let generated = out.join("generated");
    fs::create_dir_all(&generated)
        .map_err(|e| format!("{}: cannot create: {e}", generated.display()))?;
    let dialect = definitions.join(DIALECT);
    let result = mavlink_bindgen::generate(
        mavlink_bindgen::XmlDefinitions::Files(vec![dialect.clone()]),
        &generated,
    )
    .map_err(|e| format!("{}: {e}", dialect.display()))?;
    let module = result
        .bindings
        .first()
        .map(|b| b.rust_module.clone())
        .ok_or_else(|| format!("{}: nothing generated", dialect.display()))?;
    // The file `link::dialect` includes: the generated file as the submodule `generated` (so
    // its inner attributes stay valid), with the lints generated code does not meet allowed.
    let wrapper = out.join("dialect.rs");
    fs::write(
        &wrapper,
        format!(
            "/// The Windward dialect as generated from `assets/mavlink/windward.xml`.\n\
             #[allow(warnings, missing_docs, clippy::all, clippy::pedantic)]\n\
             #[path = {:?}]\npub mod generated;\n",
            module.display().to_string()
        ),
    )
    .map_err(|e| format!("{}: cannot write: {e}", wrapper.display()))?;
    Ok(())
}

/// The definitions with every `enum="MAV_CMD"` removed from `<field>` elements.
fn open_commands(xml: &str) -> String {
    xml.lines()
        .map(|line| {
            if line.trim_start().starts_with("<field ") {
                line.replacen(OPEN_ENUM_ATTRIBUTE, "", 1)
            } else {
                line.to_owned()
            }
        })
        .collect::<Vec<_>>()
        .join("\n")
}
