//! BasicTack: full rudder towards the new tack, sheet from the sail table.

use super::{Demand, ManoeuvreState, Steer, TackProcedure, tack_rudder};
use sailing::Tack;

/// Full rudder through the wind; the sail trimmed by the table.
#[derive(Debug, Clone, Copy, Default)]
pub struct BasicTack;

impl BasicTack {
    /// The name in configuration files.
    pub const NAME: &'static str = "BasicTack";
}

impl TackProcedure for BasicTack {
    fn name(&self) -> &'static str {
        Self::NAME
    }

    fn begin(&mut self, _to: Tack) {}

    fn step(&mut self, state: &ManoeuvreState) -> Demand {
        Demand {
            steer: Steer::Rudder(tack_rudder(state.to)),
            sheet_offset: 0.0,
        }
    }
}
