//! The command line: `windward connect ADDRESS` and `windward sim`.

use std::path::{Path, PathBuf};

use clap::{Parser, Subcommand};

use link::LinkAddress;

/// Windward's operator console.
#[derive(Debug, Parser)]
#[command(
    name = "windward",
    version,
    about = "Windward's operator console: a terminal ground station"
)]
pub struct Cli {
    /// What to do.
    #[command(subcommand)]
    pub command: CliCommand,
}

/// The subcommands.
#[derive(Debug, Subcommand)]
pub enum CliCommand {
    /// Connect to a boat: udpout:HOST:PORT, udpin:HOST:PORT or serial:DEVICE[:BAUD].
    Connect {
        /// The link address.
        address: LinkAddress,
        /// A mission file to draw on the map (marks, zone, obstacles).
        #[arg(long)]
        mission: Option<PathBuf>,
        /// A signing key file (32 bytes, hex, or a passphrase): sign what the console sends.
        #[arg(long)]
        key: Option<PathBuf>,
    },
    /// Run the autopilot on the simulated boat in real time and open the console on it.
    Sim {
        /// Scenario file.
        #[arg(long, default_value = "assets/scenarios/light-chop.toml")]
        scenario: PathBuf,
        /// Mission file.
        #[arg(long, default_value = "assets/missions/paper-trial.toml")]
        mission: PathBuf,
        /// Random seed.
        #[arg(long, default_value_t = 1)]
        seed: u64,
        /// Boat configuration file.
        #[arg(long, default_value = "assets/boat.toml")]
        config: PathBuf,
    },
}

/// A default asset path: as given when it exists, else relative to the workspace the binary
/// was built in (so `windward sim` works from any directory of a checkout).
pub fn asset(path: &Path) -> PathBuf {
    if path.exists() || path.is_absolute() {
        return path.to_owned();
    }
    let ws = Path::new(env!("CARGO_MANIFEST_DIR")).join("..").join(path);
    if ws.exists() { ws } else { path.to_owned() }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_connect_and_sim() {
        let c =
            Cli::try_parse_from(["windward", "connect", "udpout:127.0.0.1:14550"]).expect("parses");
        assert!(matches!(
            c.command,
            CliCommand::Connect {
                address: LinkAddress::UdpOut(_),
                ..
            }
        ));
        let c = Cli::try_parse_from(["windward", "sim", "--seed", "7"]).expect("parses");
        let CliCommand::Sim { seed, scenario, .. } = c.command else {
            panic!("sim")
        };
        assert_eq!(seed, 7);
        assert_eq!(scenario, PathBuf::from("assets/scenarios/light-chop.toml"));
        assert!(Cli::try_parse_from(["windward", "connect", "tcp:1.2.3.4:5"]).is_err());
    }
}
