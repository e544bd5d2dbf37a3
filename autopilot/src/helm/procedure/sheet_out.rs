//! TackSheetOut: as BasicTack, with both sails eased a little to depower the jib.

use super::{Demand, ManoeuvreState, Steer, TackProcedure, tack_rudder};
use sailing::Tack;

/// Full rudder through the wind; the sheet at the table's value plus an offset.
#[derive(Debug, Clone, Copy)]
pub struct TackSheetOut {
    offset: f64,
}

impl TackSheetOut {
    /// The name in configuration files.
    pub const NAME: &'static str = "TackSheetOut";

    /// A procedure that eases the sheet by `offset` (0.2 in the reference).
    pub fn new(offset: f64) -> Self {
        Self { offset }
    }
}

impl TackProcedure for TackSheetOut {
    fn name(&self) -> &'static str {
        Self::NAME
    }

    fn begin(&mut self, _to: Tack) {}

    fn step(&mut self, state: &ManoeuvreState) -> Demand {
        Demand {
            steer: Steer::Rudder(tack_rudder(state.to)),
            sheet_offset: self.offset,
        }
    }
}
