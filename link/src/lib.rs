//! Windward's MAVLink 2 link.
//!
//! It knows MAVLink and plain link-level types, nothing of the autopilot: the autopilot maps its
//! state onto [`Telemetry`] and the [`Uplink`] commands onto its own inputs.
//!
//! - [`dialect`]: MAVLink `common` plus Windward's messages (`assets/mavlink/windward.xml`);
//! - [`frame`] and [`parser`]: MAVLink 1/2 framing and a resynchronising stream parser;
//! - [`signing`]: MAVLink 2 signing, its timestamps and its policy;
//! - [`address`]: `udpin:` / `udpout:` / `serial:` addresses;
//! - [`telemetry`]: what the boat reports, and the encoder to messages at configured rates;
//! - [`uplink`]: commands decoded from the ground (RC override, modes, tack, mission, params);
//! - [`params`]: the parameter table and protocol;
//! - [`gcs`] and [`rc`]: ground-station heartbeat tracking and RC override expiry (sans-IO);
//! - [`peers`] and [`budget`]: who earns telemetry (a valid, signed when signing is on, frame)
//!   and how many answers a sender may cause;
//! - [`stats`]: link statistics, every table bounded;
//! - [`core`]: the sans-IO link (bytes and time in, uplink and bytes out);
//! - [`server`] and [`transport`]: the tokio tasks serving a link on sockets and serial ports.

pub mod address;
pub mod budget;
pub mod core;
pub mod crc;
pub mod dialect;
pub mod frame;
pub mod gcs;
pub mod params;
pub mod parser;
pub mod peers;
pub mod rc;
pub mod server;
pub mod signing;
pub mod stats;
pub mod telemetry;
pub mod tlog;
pub mod transport;
pub mod uplink;

pub use address::{AddressError, LinkAddress};
pub use core::{Downlink, LinkConfig, LinkCore, Now};
pub use dialect::{CommandResult, Message, windward};
pub use frame::{Frame, Header};
pub use gcs::{GcsEvent, GcsTracker};
pub use params::{ParamDef, ParamError, ParamTable, ParamType};
pub use parser::{FrameError, FrameParser};
pub use peers::{Dest, PeerTable, Route};
pub use rc::{RcChannels, RcOverride, RcOverrideState};
pub use server::{DownlinkSender, LinkHandle, LinkServer, StartError, unix_now};
pub use signing::{Signing, SigningConfig, SigningKey};
pub use stats::LinkStats;
pub use telemetry::{RoverMode, Severity, Telemetry, TelemetryEncoder, TelemetryRates};
pub use transport::Transport;
pub use uplink::{AckTarget, Command, CommandRequest, Uplink};
