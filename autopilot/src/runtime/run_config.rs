//! The configuration of `autopilot run` on the boat: one TOML file naming the boat
//! configuration and the mission, and holding the link, modes and hardware settings.
//!
//! Paths inside are relative to the file itself. Unknown keys are refused; every error names
//! the file and the key.

use crate::modes::ModeConfig;
use drivers::hw::config::HwConfig;
use sailing::Bounds;
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// `[link]` of the run configuration.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct LinkSection {
    /// Addresses served.
    pub addresses: Vec<String>,
    /// MAVLink system id.
    pub system_id: u8,
    /// RC override channel of the rudder (1-18).
    pub rudder_channel: u8,
    /// RC override channel of the sheet (1-18).
    pub sheet_channel: u8,
    /// Signing key file (32 bytes, 64 hex digits, or a passphrase); none: no signing.
    pub signing_key: Option<PathBuf>,
    /// Accept unsigned read-only traffic when signing.
    pub allow_unsigned_read_only: bool,
    /// The flight log (.tlog of every frame sent and received, rotated at 64 MiB).
    pub tlog: Option<PathBuf>,
}

impl Default for LinkSection {
    fn default() -> Self {
        Self {
            addresses: vec!["udpin:0.0.0.0:14550".into()],
            system_id: 1,
            rudder_channel: 1,
            sheet_channel: 3,
            signing_key: None,
            allow_unsigned_read_only: true,
            tlog: None,
        }
    }
}

/// The whole run configuration.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RunConfig {
    /// The boat configuration file (helming parameters).
    pub boat: PathBuf,
    /// The mission file.
    pub mission: PathBuf,
    /// Where the selector's statistics persist.
    #[serde(default)]
    pub statistics: Option<PathBuf>,
    /// Where a mission uploaded by a ground station persists; one found there at start is
    /// sailed instead of `mission` (`runtime::mission_store`).
    #[serde(default)]
    pub mission_store: Option<PathBuf>,
    /// Control steps per second.
    #[serde(default = "default_hz")]
    pub control_hz: f64,
    /// The link.
    #[serde(default)]
    pub link: LinkSection,
    /// Modes and failsafes.
    #[serde(default)]
    pub modes: ModeConfig,
    /// The hardware: pins, buses, addresses, calibrations.
    #[serde(default)]
    pub hardware: HwConfig,
}

fn default_hz() -> f64 {
    10.0
}

/// The numeric keys of the run configuration outside `[hardware]` (which
/// `drivers::hw::config` checks), with their values and ranges: the control rate as
/// `--control-hz` ([`crate::limits::CONTROL_HZ`]), the failsafe times as the parameters
/// `FS_GCS_TIMEOUT` and `RC_TIMEOUT` that set them live.
pub fn numeric_rules(c: &RunConfig) -> [(&'static str, f64, Bounds); 3] {
    [
        ("control_hz", c.control_hz, crate::limits::CONTROL_HZ),
        (
            "modes.gcs_timeout_s",
            c.modes.gcs_timeout_s,
            contract::params::FS_GCS_TIMEOUT.bounds(),
        ),
        (
            "modes.rc_override_timeout_s",
            c.modes.rc_override_timeout_s,
            contract::params::RC_TIMEOUT.bounds(),
        ),
    ]
}

impl RunConfig {
    /// Reads and checks a run configuration; relative paths are made relative to its folder.
    pub fn load(path: &Path) -> Result<Self, String> {
        let text = std::fs::read_to_string(path)
            .map_err(|e| format!("{}: cannot read: {e}", path.display()))?;
        let mut c: RunConfig = toml::from_str(&text)
            .map_err(|e| format!("{}: {}", path.display(), e.to_string().trim_end()))?;
        let dir = path.parent().unwrap_or(Path::new("."));
        let fix = |p: &mut PathBuf| {
            if p.is_relative() {
                *p = dir.join(&*p);
            }
        };
        fix(&mut c.boat);
        fix(&mut c.mission);
        if let Some(s) = &mut c.statistics {
            fix(s);
        }
        if let Some(s) = &mut c.mission_store {
            fix(s);
        }
        if let Some(k) = &mut c.link.signing_key {
            fix(k);
        }
        if let Some(t) = &mut c.link.tlog {
            fix(t);
        }
        let bad = |key: &str, rule: String| Err(format!("{}: {key}: {rule}", path.display()));
        for (key, value, bounds) in numeric_rules(&c) {
            if let Err(rule) = bounds.check(value) {
                return bad(key, rule);
            }
        }
        if c.link.system_id == 0 {
            return bad(
                "link.system_id",
                "must be a MAVLink system id within [1, 255] (0 is broadcast), got 0".into(),
            );
        }
        for (key, ch) in [
            ("link.rudder_channel", c.link.rudder_channel),
            ("link.sheet_channel", c.link.sheet_channel),
        ] {
            if !(1..=18).contains(&ch) {
                return bad(key, format!("must be an RC channel 1-18, got {ch}"));
            }
        }
        if c.link.rudder_channel == c.link.sheet_channel {
            return bad(
                "link.sheet_channel",
                "must differ from link.rudder_channel".into(),
            );
        }
        if c.link.addresses.is_empty() {
            return bad("link.addresses", "must list at least one address".into());
        }
        for (i, a) in c.link.addresses.iter().enumerate() {
            if let Err(e) = a.parse::<link::LinkAddress>() {
                return bad(&format!("link.addresses[{i}]"), e.to_string());
            }
        }
        c.hardware
            .validate()
            .map_err(|e| format!("{}: hardware.{e}", path.display()))?;
        Ok(c)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_black_python_config_loads() {
        let p = Path::new(env!("CARGO_MANIFEST_DIR")).join("../assets/black-python.toml");
        let c = RunConfig::load(&p).expect("assets/black-python.toml");
        // Relative paths are resolved beside the file, so they exist from any folder.
        assert!(c.boat.exists(), "{}", c.boat.display());
        assert!(c.mission.exists(), "{}", c.mission.display());
        assert_eq!(c.control_hz, 10.0);
    }

    #[test]
    fn errors_name_the_key() {
        let dir = std::env::temp_dir().join(format!("windward-runcfg-{}", std::process::id()));
        std::fs::create_dir_all(&dir).expect("dir");
        let p = dir.join("bad.toml");
        std::fs::write(
            &p,
            "boat = \"b.toml\"\nmission = \"m.toml\"\n[link]\nrudder_channel = 3\n",
        )
        .expect("write");
        let e = RunConfig::load(&p).expect_err("same channel");
        assert!(e.contains("link.sheet_channel"), "{e}");
        std::fs::write(
            &p,
            "boat = \"b.toml\"\nmission = \"m.toml\"\n[link]\naddresses = [\"tcp:x\"]\n",
        )
        .expect("write");
        let e = RunConfig::load(&p).expect_err("bad address");
        assert!(e.contains("link.addresses[0]"), "{e}");
        let _ = std::fs::remove_dir_all(&dir);
    }

    /// Loads `boat`/`mission` plus `extra` from a file of its own; the error, if any.
    fn load_with(name: &str, extra: &str) -> Result<RunConfig, String> {
        let dir =
            std::env::temp_dir().join(format!("windward-runcfg-{name}-{}", std::process::id()));
        std::fs::create_dir_all(&dir).expect("dir");
        let p = dir.join("run.toml");
        std::fs::write(
            &p,
            format!("boat = \"b.toml\"\nmission = \"m.toml\"\n{extra}"),
        )
        .expect("write");
        let r = RunConfig::load(&p);
        let _ = std::fs::remove_dir_all(&dir);
        r
    }

    #[test]
    fn every_numeric_key_refuses_values_outside_its_range() {
        let family = [
            "0",
            "-1",
            "0.05",
            "1",
            "5",
            "nan",
            "inf",
            "-inf",
            "1e300",
            "1e-300",
            "1e308",
            "-1e-300",
            "1000",
            "18446744073709551615",
        ];
        for (key, default, bounds) in numeric_rules(&load_with("defaults", "").expect("defaults")) {
            assert!(bounds.contains(default), "{key}: {default}");
            let (table, field) = key.rsplit_once('.').map_or(("", key), |(t, f)| (t, f));
            for value in family {
                let extra = if table.is_empty() {
                    format!("{field} = {value}\n")
                } else {
                    format!("[{table}]\n{field} = {value}\n")
                };
                let inside = value.parse::<f64>().is_ok_and(|v| bounds.contains(v));
                match load_with("family", &extra) {
                    Ok(_) => assert!(inside, "{key} = {value} accepted"),
                    Err(e) => {
                        assert!(!inside, "{key} = {value}: {e}");
                        assert!(
                            e.contains(&format!("{key}: must be within {bounds}")),
                            "{e}"
                        );
                    }
                }
            }
        }
        let e = load_with("hz", "control_hz = 1e-300\n").expect_err("1e-300 Hz");
        assert!(
            e.ends_with("control_hz: must be within [1, 100], got 1e-300"),
            "{e}"
        );
        let e = load_with("gcs", "[modes]\ngcs_timeout_s = 1e-300\n").expect_err("1e-300 s");
        assert!(
            e.ends_with("modes.gcs_timeout_s: must be within [1, 120], got 1e-300"),
            "{e}"
        );
        let e = load_with("sysid", "[link]\nsystem_id = 0\n").expect_err("broadcast id");
        assert!(
            e.contains("link.system_id: must be a MAVLink system id"),
            "{e}"
        );
        let e = load_with("sysid", "[link]\nsystem_id = 256\n").expect_err("too big");
        assert!(e.contains("system_id"), "{e}");
    }
}
