//! Which selection strategy the helm uses, parsed once where it is read, and the one factory
//! that builds it.

use super::{
    AdaptiveSelector, AgingSelector, FixedSelector, PaperSelector, SelectionStrategy,
    procedure_traits,
};
use crate::helm::params::HelmParams;
use crate::helm::procedure::ProcedureId;
use std::fmt;
use std::str::FromStr;

/// A selection strategy.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum Strategy {
    /// The paper's selector with aging, an adaptive timeout and distance made good (the
    /// default).
    #[default]
    Aging,
    /// The paper's Algorithm 1, exact.
    Paper,
    /// Discounted Thompson sampling on censored times.
    Adaptive,
    /// Always this procedure (one of the helm's): the yardstick.
    Fixed(ProcedureId),
}

/// The prefix of a fixed strategy's name: `fixed:BasicTack`.
const FIXED: &str = "fixed:";

impl Strategy {
    /// The strategies a configuration may name by a word, in the order errors list them.
    pub const NAMED: [Strategy; 3] = [Strategy::Aging, Strategy::Paper, Strategy::Adaptive];

    /// The strategy's name: `aging`, `paper`, `adaptive` or `fixed:NAME`.
    pub fn name(&self) -> String {
        match self {
            Self::Aging => AgingSelector::NAME.to_string(),
            Self::Paper => PaperSelector::NAME.to_string(),
            Self::Adaptive => AdaptiveSelector::NAME.to_string(),
            Self::Fixed(p) => format!("{FIXED}{p}"),
        }
    }

    /// A fresh selector of this strategy over the helm's procedures
    /// ([`HelmParams::helm_procedures`]): the one place a selector is built.
    pub fn build(&self, params: &HelmParams) -> Result<Box<dyn SelectionStrategy>, StrategyError> {
        let s = &params.selector;
        let procedures = params.helm_procedures();
        Ok(match self {
            Self::Paper => Box::new(PaperSelector::new(
                params.procedures.len(),
                s.timeout_s,
                s.exploration,
            )),
            Self::Aging => Box::new(
                AgingSelector::new(procedures.len(), s.timeout_s, s.exploration, s.aging)
                    .with_traits(&procedure_traits(params)),
            ),
            Self::Adaptive => Box::new(AdaptiveSelector::new(
                procedures.len(),
                params.recovery_index(),
                s.timeout_s,
                s.adaptive,
            )),
            Self::Fixed(p) => {
                let at = procedures.iter().position(|q| q == p).ok_or_else(|| {
                    StrategyError::NotCarried {
                        procedure: *p,
                        carried: procedures.iter().map(|q| q.name()).collect(),
                    }
                })?;
                Box::new(FixedSelector::new(at, procedures.len(), s.timeout_s))
            }
        })
    }
}

impl fmt::Display for Strategy {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.name())
    }
}

/// A strategy that cannot be read or built.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum StrategyError {
    /// Not a strategy's name.
    #[error(
        "expected `aging`, `paper`, `adaptive` or `fixed:NAME` (NAME one of {names}), got {0:?}",
        names = crate::helm::procedure::NAMES.join(", ")
    )]
    Unknown(String),
    /// A fixed strategy whose procedure the helm does not carry.
    #[error("fixed:{procedure}: {procedure} is not one of the helm's procedures ({})", carried.join(", "))]
    NotCarried {
        /// The procedure asked for.
        procedure: ProcedureId,
        /// The helm's procedures.
        carried: Vec<&'static str>,
    },
}

impl serde::Serialize for Strategy {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(&self.name())
    }
}

impl<'de> serde::Deserialize<'de> for Strategy {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let text = String::deserialize(d)?;
        text.parse().map_err(serde::de::Error::custom)
    }
}

impl FromStr for Strategy {
    type Err = StrategyError;

    fn from_str(text: &str) -> Result<Self, Self::Err> {
        if let Some(s) = Self::NAMED.into_iter().find(|s| s.name() == text) {
            return Ok(s);
        }
        text.strip_prefix(FIXED)
            .and_then(ProcedureId::from_name)
            .map(Self::Fixed)
            .ok_or_else(|| StrategyError::Unknown(text.to_string()))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::helm::procedure::NAMES;

    #[test]
    fn every_name_reads_back_as_its_strategy() {
        let fixed = ProcedureId::all().map(Strategy::Fixed);
        for s in Strategy::NAMED.into_iter().chain(fixed) {
            assert_eq!(s.name().parse::<Strategy>(), Ok(s));
        }
        assert_eq!("paper".parse::<Strategy>(), Ok(Strategy::Paper));
        assert_eq!(Strategy::default(), Strategy::Aging);
        let json = serde_json::to_string(&Strategy::Paper).expect("json");
        assert_eq!(json, "\"paper\"");
        assert_eq!(
            serde_json::from_str::<Strategy>(&json).ok(),
            Some(Strategy::Paper)
        );
    }

    #[test]
    fn a_bad_name_is_refused_with_what_was_expected() {
        for bad in ["", "Paper", "config", "fixed:", "fixed:Capsize", "random"] {
            let e = bad.parse::<Strategy>().expect_err(bad).to_string();
            assert!(
                e.starts_with("expected `aging`, `paper`, `adaptive` or `fixed:NAME`")
                    && e.contains(NAMES[0])
                    && e.ends_with(&format!("got {bad:?}")),
                "{bad}: {e}"
            );
        }
    }
}
