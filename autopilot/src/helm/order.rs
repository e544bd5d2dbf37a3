//! What the navigation asks of the helm.

use sailing::Tack;
use serde::{Deserialize, Serialize};

/// The navigation's order to the helm, given afresh at every step.
///
/// A change of tack is an order that lasts: the navigation keeps asking for the tack it wants,
/// and the helm starts a manoeuvre when that request begins (or when it differs from the tack
/// being sought). Once the boat is on the requested tack the helm sails close hauled on it
/// until the navigation gives a heading again.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum Order {
    /// Steer this compass heading, degrees.
    Hold {
        /// Goal heading, degrees, `[0, 360)`.
        heading: f64,
    },
    /// Get onto this tack by one of the tack procedures.
    ChangeTack {
        /// The tack wanted.
        to: Tack,
    },
}

/// What the helm is doing, reported at every step so that the navigation knows when a change
/// of tack it ordered is done.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum HelmState {
    /// Manual mode: the helm commands nothing.
    Off,
    /// Steering the goal heading of a `Hold` order.
    Holding,
    /// A change of tack is under way.
    Manoeuvring {
        /// The tack being sought.
        to: Tack,
    },
    /// The `ChangeTack` order is satisfied: the boat is on that tack, sailing close hauled.
    OnTack {
        /// The tack reached.
        tack: Tack,
    },
}
