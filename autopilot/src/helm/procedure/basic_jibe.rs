//! BasicJibe: full rudder the other way, bearing away through downwind, sheet eased.

use super::{Demand, ManoeuvreState, Steer, TackProcedure, jibe_rudder};
use sailing::Tack;

/// Full rudder away from the wind; the sheet at the table's value plus an offset.
#[derive(Debug, Clone, Copy)]
pub struct BasicJibe {
    offset: f64,
}

impl BasicJibe {
    /// The name in configuration files.
    pub const NAME: &'static str = "BasicJibe";

    /// A jibe that eases the sheet by `offset` (0.2 in the reference) to help bearing away.
    pub fn new(offset: f64) -> Self {
        Self { offset }
    }
}

impl TackProcedure for BasicJibe {
    fn name(&self) -> &'static str {
        Self::NAME
    }

    fn begin(&mut self, _to: Tack) {}

    fn step(&mut self, state: &ManoeuvreState) -> Demand {
        Demand {
            steer: Steer::Rudder(jibe_rudder(state.to)),
            sheet_offset: self.offset,
        }
    }
}
