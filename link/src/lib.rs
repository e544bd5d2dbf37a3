//! Windward's MAVLink 2 link.
//!
//! It knows MAVLink and plain link-level types, nothing of the autopilot: the autopilot maps its
//! state onto [`Telemetry`] and the [`Uplink`] commands onto its own inputs.
//!
//! - [`dialect`]: `assets/mavlink/windward.xml` (MAVLink `common` plus Windward's messages),
//!   generated at build time by `mavlink-bindgen` (`build.rs`);
//! - [`frame`] and [`parser`]: MAVLink 1/2 framing ([`Framer`]: a sender's ids, sequence
//!   numbers and signing) and a resynchronising stream parser with its parse loop;
//! - [`connection`]: one end of a link, sans-IO (parser, framer, statistics): what a ground
//!   station holds, built of the same pieces as [`core`];
//! - [`signing`]: MAVLink 2 signing, its timestamps and its policy;
//! - [`address`]: `udpin:` / `udpout:` / `serial:` addresses;
//! - [`telemetry`]: what the boat reports, and the encoder to messages at configured rates;
//! - [`mission`]: what a mission is in MAVLink mission items (MISSION, FENCE, RALLY);
//! - [`uplink`]: commands decoded from the ground (RC override, modes, tack, mission, params);
//! - [`params`]: the parameter table and protocol (one PARAM_VALUE per PARAM_SET, the owner
//!   deciding what passes the table's own type and range check);
//! - [`gcs`] and [`rc`]: when each ground station was last heard, and what an RC override
//!   asks of each channel (sans-IO; the owner decides loss and expiry);
//! - [`peers`] and [`budget`]: who earns telemetry (a valid, signed when signing is on, frame)
//!   and how many answers a sender may cause;
//! - [`stats`]: link statistics, every table bounded;
//! - [`core`]: the sans-IO link (bytes and time in, uplink and bytes out);
//! - `testkit` (feature `testkit`): scaffolding for tests and examples of the link and its
//!   users (a ground station's frames, times, parameter tables, readers of the answers);
//! - [`server`] and [`transport`]: the tokio tasks serving a link on sockets and serial ports
//!   ([`transport::connect`] opens a ground station's one link on the same transports).
//!
//! # Who is answered
//! No stranger can blind the ground station nor make the boat flood it:
//! - a sender on a listening (`udpin:`) socket becomes a peer only by a valid frame (good
//!   checksum, known message, and correctly signed when signing is on); garbage, refused or
//!   unsigned frames never add nor refresh a peer. At most [`peers::MAX_PEERS`] peers, a silent
//!   one dropped after [`peers::PEER_TIMEOUT`]; the station in control (the first peer whose
//!   ground-station heartbeat was accepted, while it is heard) is never evicted, and a newcomer
//!   to a full table evicts the peer that came last;
//! - telemetry and events go to every fixed far end (serial, `udpout:`) and every peer; answers
//!   (PARAM_VALUE, COMMAND_ACK, a STATUSTEXT saying why) only to the route that asked;
//! - requests are admitted against a budget of answer frames per route
//!   ([`LinkConfig::answer_budget`], 100 at once and 50 a second by default; a parameter list
//!   costs one frame per parameter), the peers not in control sharing one more budget between
//!   them; over it, or from a sender that is not a peer, a request is dropped and counted;
//! - every table a sender fills is bounded: peers, the (system, component) streams of the
//!   statistics ([`stats::MAX_STREAMS`]), the commands awaiting their acknowledgement
//!   ([`crate::core::PENDING_ACKS`]), the answer budgets and parameter streams.

pub mod address;
pub mod budget;
pub mod connection;
pub mod core;
pub mod crc;
pub mod dialect;
pub mod frame;
pub mod gcs;
pub mod mission;
pub mod params;
pub mod parser;
pub mod peers;
pub mod rc;
pub mod server;
pub mod signing;
pub mod stats;
pub mod streams;
pub mod telemetry;
#[cfg(any(test, feature = "testkit"))]
pub mod testkit;
pub mod tlog;
pub mod transport;
pub mod uplink;

pub use address::{AddressError, LinkAddress};
pub use connection::Connection;
pub use core::{Downlink, LinkConfig, LinkCore, Now};
pub use dialect::{CommandResult, Message, windward};
pub use frame::{Frame, Framer, Header};
pub use gcs::GcsTracker;
pub use params::{ParamDef, ParamError, ParamRequest, ParamTable, ParamType};
pub use parser::{FrameError, FrameParser};
pub use peers::{Dest, PeerTable, Route};
pub use rc::{Field as RcField, RcChannels, RcOverride, RcOverrideState};
pub use server::{DownlinkSender, LinkHandle, LinkServer, StartError, unix_now};
pub use signing::{Signing, SigningConfig, SigningKey};
pub use stats::LinkStats;
pub use telemetry::{RoverMode, Severity, Telemetry, TelemetryEncoder, TelemetryRates};
pub use transport::Transport;
pub use uplink::{AckTarget, Command, CommandRequest, Uplink};
