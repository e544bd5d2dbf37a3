//! The command line: `windward connect ADDRESS`, `windward sim`, `windward replay FILE.tlog`
//! and `windward export FILE.tlog --tacks FILE.csv --track FILE.gpx`.

use std::path::{Path, PathBuf};

use clap::{Args, Parser, Subcommand};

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

/// Where a live session logs what it receives.
#[derive(Debug, Clone, Default, Args)]
pub struct TlogArgs {
    /// The flight log to write (default: ~/.local/share/windward/logs/YYYYMMDD-HHMMSS.tlog, UTC).
    #[arg(long, value_name = "FILE", conflicts_with = "no_tlog")]
    pub tlog: Option<PathBuf>,
    /// Do not write a flight log.
    #[arg(long)]
    pub no_tlog: bool,
}

/// Who the console is on the link.
#[derive(Debug, Clone, Copy, Default, Args)]
pub struct IdArgs {
    /// The console's MAVLink component id (default: one drawn for the session among
    /// MAV_COMP_ID_USER1..75, 25..=99, so two consoles on one boat differ).
    #[arg(long, value_name = "ID", value_parser = clap::value_parser!(u8).range(1..=255))]
    pub component: Option<u8>,
}

impl IdArgs {
    /// The console's (system, component) ids: the component given, else one drawn from the
    /// process id and the start time ([`crate::outgoing::pick_component`]).
    pub fn ids(&self) -> (u8, u8) {
        let component = self.component.unwrap_or_else(|| {
            let t = link::unix_now().as_nanos() as u64;
            crate::outgoing::pick_component(t ^ (u64::from(std::process::id()) << 32))
        });
        (crate::outgoing::GCS_SYSTEM_ID, component)
    }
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
        /// A mission file to upload to the boat once connected, after a confirmation (`U`
        /// asks again): TOML, QGroundControl .plan or QGC WPL waypoints, by extension.
        #[arg(long, value_name = "FILE")]
        upload: Option<PathBuf>,
        /// A signing key file (32 bytes, hex, or a passphrase): sign what the console sends.
        #[arg(long)]
        key: Option<PathBuf>,
        /// The flight log.
        #[command(flatten)]
        tlog: TlogArgs,
        /// The console's ids.
        #[command(flatten)]
        ids: IdArgs,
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
        /// The flight log.
        #[command(flatten)]
        tlog: TlogArgs,
        /// The console's ids.
        #[command(flatten)]
        ids: IdArgs,
    },
    /// Replay a flight log in the console (space pause, 1 2 3 speed, Left Right seek).
    Replay {
        /// The .tlog file.
        file: PathBuf,
        /// A mission file to draw on the map.
        #[arg(long)]
        mission: Option<PathBuf>,
    },
    /// Export a flight log: the tack attempts as CSV, the track as GPX 1.1, the report as SVG.
    #[command(group = clap::ArgGroup::new("outputs").required(true).multiple(true))]
    Export {
        /// The .tlog file.
        file: PathBuf,
        /// Write the tack attempts to this CSV file.
        #[arg(long, value_name = "FILE.csv", group = "outputs")]
        tacks: Option<PathBuf>,
        /// Write the track to this GPX file.
        #[arg(long, value_name = "FILE.gpx", group = "outputs")]
        track: Option<PathBuf>,
        /// Draw the tack report (times against wind and success rate per procedure, the
        /// track coloured by outcome) to this SVG file.
        #[arg(long, value_name = "FILE.svg", group = "outputs")]
        plot: Option<PathBuf>,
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
        let c = Cli::try_parse_from([
            "windward",
            "connect",
            "udpin:0.0.0.0:14550",
            "--upload",
            "m.plan",
        ])
        .expect("parses");
        let CliCommand::Connect { upload, .. } = c.command else {
            panic!("connect")
        };
        assert_eq!(upload, Some(PathBuf::from("m.plan")));
    }

    #[test]
    fn parses_flight_data_commands() {
        let c = Cli::try_parse_from(["windward", "sim", "--tlog", "a.tlog"]).expect("parses");
        let CliCommand::Sim { tlog, .. } = c.command else {
            panic!("sim")
        };
        assert_eq!(tlog.tlog, Some(PathBuf::from("a.tlog")));
        let c = Cli::try_parse_from(["windward", "connect", "udpin:0.0.0.0:14550", "--no-tlog"])
            .expect("parses");
        assert!(matches!(
            c.command,
            CliCommand::Connect {
                tlog: TlogArgs { no_tlog: true, .. },
                ..
            }
        ));
        assert!(
            Cli::try_parse_from(["windward", "sim", "--tlog", "a", "--no-tlog"]).is_err(),
            "--tlog and --no-tlog conflict"
        );
        let c = Cli::try_parse_from(["windward", "sim", "--component", "77"]).expect("parses");
        let CliCommand::Sim { ids, .. } = c.command else {
            panic!("sim")
        };
        assert_eq!(ids.ids(), (255, 77));
        let drawn = IdArgs::default().ids();
        assert!(crate::outgoing::COMPONENT_RANGE.contains(&drawn.1));
        assert!(Cli::try_parse_from(["windward", "sim", "--component", "0"]).is_err());
        let c = Cli::try_parse_from(["windward", "replay", "x.tlog"]).expect("parses");
        assert!(matches!(c.command, CliCommand::Replay { .. }));
        let c = Cli::try_parse_from(["windward", "export", "x.tlog", "--track", "t.gpx"])
            .expect("parses");
        let CliCommand::Export { tacks, track, .. } = c.command else {
            panic!("export")
        };
        assert_eq!((tacks, track), (None, Some(PathBuf::from("t.gpx"))));
        assert!(
            Cli::try_parse_from(["windward", "export", "x.tlog"]).is_err(),
            "export needs --tacks, --track or --plot"
        );
        let c = Cli::try_parse_from(["windward", "export", "x.tlog", "--plot", "r.svg"])
            .expect("parses");
        let CliCommand::Export { plot, .. } = c.command else {
            panic!("export")
        };
        assert_eq!(plot, Some(PathBuf::from("r.svg")));
    }
}
