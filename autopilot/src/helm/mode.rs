//! Who steers: the autopilot or a human.

use serde::{Deserialize, Serialize};

/// The helming mode.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Mode {
    /// The autopilot steers and trims.
    Auto,
    /// A human steers: the helm commands nothing and records nothing.
    Manual,
}
