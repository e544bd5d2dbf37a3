//! The helm's parameters as plain values: what the core takes, whoever read them.
//!
//! The boat configuration (`crate::config`, TOML) is read and validated at the edge and turned
//! into these; the helm, its procedures and its selector know nothing of files or keys.

use super::completion::CompletionWindow;
use super::pid::PidGains;
use super::procedure::{InIronsParams, InIronsRecovery, ProcedureId, ProcedureParams};
use super::sail::SailTable;
use super::selector::{AdaptiveParams, AgingParams, Strategy};

/// Everything the helm is built from.
#[derive(Debug, Clone, PartialEq)]
pub struct HelmParams {
    /// Rudder limit, degrees either side.
    pub rudder_limit_deg: f64,
    /// The heading PID's gains.
    pub pid: PidGains,
    /// When a change of tack is complete.
    pub window: CompletionWindow,
    /// Apparent wind angle -> sheet.
    pub sail: SailTable,
    /// What the procedures read.
    pub procedure: ProcedureParams,
    /// The procedure list in its initial order.
    pub procedures: Vec<ProcedureId>,
    /// Whether the helm also carries InIronsRecovery after `procedures` when they do not name
    /// it.
    pub in_irons_recovery: bool,
    /// How the procedures are chosen.
    pub selector: SelectorParams,
}

/// How the helm chooses among its procedures.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SelectorParams {
    /// The selection strategy.
    pub strategy: Strategy,
    /// Seconds after which an attempt counts as failed.
    pub timeout_s: f64,
    /// Exploration coefficient in [0, 1].
    pub exploration: f64,
    /// The aging selector's parameters.
    pub aging: AgingParams,
    /// The adaptive selector's parameters.
    pub adaptive: AdaptiveParams,
    /// When the boat counts as in irons.
    pub in_irons: InIronsParams,
}

impl HelmParams {
    /// The helm's procedures: `procedures`, then InIronsRecovery when `in_irons_recovery` is
    /// set and the list does not name it. A selector's positions refer to these.
    pub fn helm_procedures(&self) -> Vec<ProcedureId> {
        let mut v = self.procedures.clone();
        if let Some(r) = ProcedureId::from_name(InIronsRecovery::NAME)
            && self.in_irons_recovery
            && !v.contains(&r)
        {
            v.push(r);
        }
        v
    }

    /// The position of InIronsRecovery among [`HelmParams::helm_procedures`], if there.
    pub fn recovery_index(&self) -> Option<usize> {
        self.helm_procedures()
            .iter()
            .position(|p| p.name() == InIronsRecovery::NAME)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn id(name: &str) -> ProcedureId {
        ProcedureId::from_name(name).expect("known")
    }

    #[test]
    fn the_recovery_is_carried_once_after_the_list() {
        let mut p = crate::config::BoatConfig::default().helm_params();
        assert_eq!(p.helm_procedures(), p.procedures);
        assert_eq!(p.recovery_index(), None);
        p.in_irons_recovery = true;
        assert_eq!(p.helm_procedures().len(), p.procedures.len() + 1);
        assert_eq!(p.recovery_index(), Some(p.procedures.len()));
        p.procedures = vec![id(InIronsRecovery::NAME), id("BasicTack")];
        assert_eq!(p.helm_procedures(), p.procedures);
        assert_eq!(p.recovery_index(), Some(0));
    }
}
