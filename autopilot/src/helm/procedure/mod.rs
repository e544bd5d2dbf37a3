//! Tack procedures: small state machines that turn the boat's state into rudder and sheet
//! demands while the boat changes tack.
//!
//! Each procedure lives in its own module behind [`TackProcedure`]. The selector knows them
//! only by their position in the configured list, so adding a procedure means writing a module
//! and registering its name in [`build`]; the selector is untouched.

mod basic_jibe;
mod basic_tack;
mod in_irons;
mod increase_angle;
mod sea_jibe;
mod sea_tack;
mod sheet_out;

pub use basic_jibe::BasicJibe;
pub use basic_tack::BasicTack;
pub use in_irons::{InIronsParams, InIronsRecovery};
pub use increase_angle::TackIncreaseAngleToWind;
pub use sea_jibe::{SeaJibe, SeaJibeParams};
pub use sea_tack::{SeaTack, SeaTackParams};
pub use sheet_out::TackSheetOut;

pub use super::sea::WaveReading;
use sailing::Tack;
use serde::{Deserialize, Serialize};

/// The paper's four procedures, in the paper's order (what eval's `paper` row sails, and the
/// yardstick's "over the four" oracle). The default list is the parameters'
/// (`contract::params::default_procedures`): a test holds it to the paper's three tacks, then
/// SeaJibe, then BasicJibe (SeaJibe is the quicker jibe on every day measured, and an order
/// that begins with a jibe, where the sea doubts tacks, takes the jibes in list order).
pub const PAPER_NAMES: &[&str] = &[
    BasicTack::NAME,
    TackSheetOut::NAME,
    TackIncreaseAngleToWind::NAME,
    BasicJibe::NAME,
];

/// [`PAPER_NAMES`] as a configuration's procedure list (`tack.procedures`).
pub fn paper_list() -> Vec<String> {
    PAPER_NAMES.iter().map(|n| n.to_string()).collect()
}

/// What a procedure sees of the boat at each step of an attempt.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ManoeuvreState {
    /// Compass heading, degrees.
    pub heading: f64,
    /// Apparent wind angle from the bow, degrees, positive over starboard.
    pub apparent_wind_angle: f64,
    /// Boat speed, m/s.
    pub speed: f64,
    /// Seconds since this attempt started.
    pub elapsed: f64,
    /// The tack being sought.
    pub to: Tack,
    /// The wave under the hull from the IMU's pitch and heave ([`WaveReading::UNKNOWN`]
    /// without them).
    pub wave: WaveReading,
}

/// For tests: a step of an attempt towards port tack (the old side's wind angles positive),
/// heading north.
#[cfg(test)]
pub(crate) fn port_step(elapsed: f64, awa: f64, speed: f64) -> ManoeuvreState {
    ManoeuvreState {
        heading: 0.0,
        apparent_wind_angle: awa,
        speed,
        elapsed,
        to: Tack::Port,
        wave: WaveReading::UNKNOWN,
    }
}

/// For tests: the times of 0.1 s steps from `from` to `to`, both included.
#[cfg(test)]
pub(crate) fn steps(from: f64, to: f64) -> impl Iterator<Item = f64> {
    let n = ((to - from) / 0.1).round() as i32;
    (0..=n).map(move |i| from + 0.1 * f64::from(i))
}

/// How a procedure wants the boat steered.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Steer {
    /// A rudder angle as a fraction of the rudder limit, `[-1, 1]`, positive to starboard.
    Rudder(f64),
    /// A rudder angle in degrees, positive to starboard, clamped to the rudder limit (for a
    /// procedure that sets the rudder's angle to the flow, SeaJibe).
    RudderDeg(f64),
    /// Hold this signed apparent wind angle with the heading controller.
    WindAngle(f64),
}

/// A procedure's demand for one step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Demand {
    /// Steering.
    pub steer: Steer,
    /// Offset added to the sail table's sheet (0.2 for the procedures that sheet out).
    pub sheet_offset: f64,
}

/// The rudder fraction that turns the bow through the wind towards tack `to` (a tack):
/// towards the side the wind comes from now, that is away from the new tack's side.
pub fn tack_rudder(to: Tack) -> f64 {
    -to.sign()
}

/// The rudder fraction that turns the bow away from the wind, through downwind (a jibe).
pub fn jibe_rudder(to: Tack) -> f64 {
    to.sign()
}

/// A tack procedure: a state machine run from the start of an attempt to its end.
pub trait TackProcedure: std::fmt::Debug + Send + CloneProcedure {
    /// The procedure's name as written in the configuration.
    fn name(&self) -> &'static str;
    /// Starts a fresh attempt towards tack `to`, forgetting any earlier attempt.
    fn begin(&mut self, to: Tack);
    /// The demand for one step of the attempt.
    fn step(&mut self, state: &ManoeuvreState) -> Demand;
}

/// A copy of a boxed procedure, its state included (the clairvoyant yardstick forks a sail):
/// implemented for every procedure that is `Clone`.
pub trait CloneProcedure {
    /// A boxed copy.
    fn clone_box(&self) -> Box<dyn TackProcedure>;
}

impl<T: TackProcedure + Clone + 'static> CloneProcedure for T {
    fn clone_box(&self) -> Box<dyn TackProcedure> {
        Box::new(self.clone())
    }
}

impl Clone for Box<dyn TackProcedure> {
    fn clone(&self) -> Self {
        self.clone_box()
    }
}

/// Parameters the procedures read from the boat configuration.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ProcedureParams {
    /// Sheet offset of the procedures that sheet out (TackSheetOut, BasicJibe).
    pub sheet_out_offset: f64,
    /// TackIncreaseAngleToWind: the apparent wind angle to bear away to, degrees.
    pub bear_away_angle_deg: f64,
    /// TackIncreaseAngleToWind: how long to hold it before tacking, seconds.
    pub bear_away_duration_s: f64,
    /// InIronsRecovery: when the boat is in irons and how it sails out.
    #[serde(default)]
    pub in_irons: InIronsParams,
    /// SeaTack: how it foots, times and turns.
    #[serde(default)]
    pub sea_tack: SeaTackParams,
    /// SeaJibe.
    #[serde(default)]
    pub sea_jibe: SeaJibeParams,
}

impl Default for ProcedureParams {
    fn default() -> Self {
        Self {
            sheet_out_offset: 0.2,
            bear_away_angle_deg: 80.0,
            bear_away_duration_s: 4.0,
            in_irons: InIronsParams::default(),
            sea_tack: SeaTackParams::default(),
            sea_jibe: SeaJibeParams::default(),
        }
    }
}

/// The names of every procedure [`build`] knows, in the order the contract numbers them
/// (`TACK_PROCn` = position + 1; the test below builds each one).
pub const NAMES: &[&str] = contract::params::PROCEDURES;

/// A procedure [`build`] knows, by its place in [`NAMES`]: a name checked once, where it is
/// read (the configuration, a `--strategy fixed:NAME` flag), and never parsed again.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct ProcedureId(usize);

impl ProcedureId {
    /// The procedure of this name, or `None` when [`build`] does not know it.
    pub fn from_name(name: &str) -> Option<Self> {
        NAMES.iter().position(|n| *n == name).map(Self)
    }

    /// Its name, as written in the configuration.
    pub fn name(self) -> &'static str {
        NAMES.get(self.0).copied().unwrap_or("?")
    }

    /// Every procedure [`build`] knows, in [`NAMES`] order.
    pub fn all() -> impl Iterator<Item = Self> {
        (0..NAMES.len()).map(Self)
    }
}

impl std::fmt::Display for ProcedureId {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// How a procedure takes the boat onto the new tack.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Crossing {
    /// Through the wind, bow first (a tack): it can stall in irons.
    HeadToWind,
    /// Away from the wind, through downwind (a jibe): it cannot stall head to wind, so it is
    /// what a sailor does after missing stays.
    Downwind,
    /// InIronsRecovery: a tack that handles a stall itself.
    Recovery,
}

/// How the procedure of this name crosses (a name [`build`] does not know counts as a tack).
pub fn crossing(name: &str) -> Crossing {
    match name {
        BasicJibe::NAME | SeaJibe::NAME => Crossing::Downwind,
        InIronsRecovery::NAME => Crossing::Recovery,
        _ => Crossing::HeadToWind,
    }
}

/// Seconds the procedure of this name spends before it starts to turn (TackIncreaseAngleToWind
/// bears away first, SeaTack foots at least `foot_min_s`), so it can never complete quicker
/// than this plus a plain tack.
pub fn lead_time_s(name: &str, params: &ProcedureParams) -> f64 {
    match name {
        TackIncreaseAngleToWind::NAME => params.bear_away_duration_s.max(0.0),
        SeaTack::NAME => params.sea_tack.foot_min_s.max(0.0),
        _ => 0.0,
    }
}

/// What a selector may know of a procedure without running it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Traits {
    /// How it crosses onto the new tack.
    pub crossing: Crossing,
    /// Seconds before it starts to turn ([`lead_time_s`]).
    pub lead_time_s: f64,
}

impl Traits {
    /// A plain tack: through the wind at once.
    pub const TACK: Traits = Traits {
        crossing: Crossing::HeadToWind,
        lead_time_s: 0.0,
    };
}

/// The traits of the procedure of this name with these parameters.
pub fn traits(name: &str, params: &ProcedureParams) -> Traits {
    Traits {
        crossing: crossing(name),
        lead_time_s: lead_time_s(name, params),
    }
}

/// A procedure by name, or `None` when the name is unknown.
pub fn build(name: &str, params: &ProcedureParams) -> Option<Box<dyn TackProcedure>> {
    Some(match name {
        BasicTack::NAME => Box::new(BasicTack),
        TackSheetOut::NAME => Box::new(TackSheetOut::new(params.sheet_out_offset)),
        TackIncreaseAngleToWind::NAME => Box::new(TackIncreaseAngleToWind::new(
            params.bear_away_angle_deg,
            params.bear_away_duration_s,
        )),
        BasicJibe::NAME => Box::new(BasicJibe::new(params.sheet_out_offset)),
        InIronsRecovery::NAME => Box::new(InIronsRecovery::new(params.in_irons)),
        SeaTack::NAME => Box::new(SeaTack::new(params.sea_tack)),
        SeaJibe::NAME => Box::new(SeaJibe::new(params.sea_jibe, params.sheet_out_offset)),
        _ => return None,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_default_list_is_the_papers_tacks_then_the_sea_jibe_then_the_papers_jibe() {
        let list = contract::params::default_procedures();
        assert_eq!(PAPER_NAMES[..3], list[..3]);
        assert_eq!(&list[3..], [SeaJibe::NAME, BasicJibe::NAME]);
    }

    #[test]
    fn every_name_builds() {
        for name in NAMES {
            let p = build(name, &ProcedureParams::default()).expect("known");
            assert_eq!(p.name(), *name);
        }
        assert!(build("Capsize", &ProcedureParams::default()).is_none());
    }

    #[test]
    fn a_procedure_id_is_its_name() {
        for name in NAMES {
            let id = ProcedureId::from_name(name).expect("known");
            assert_eq!(id.name(), *name);
            assert_eq!(id.to_string(), *name);
        }
        assert_eq!(ProcedureId::all().count(), NAMES.len());
        assert_eq!(ProcedureId::from_name("Capsize"), None);
    }

    #[test]
    fn only_the_jibes_cross_downwind() {
        assert_eq!(crossing(BasicJibe::NAME), Crossing::Downwind);
        assert_eq!(crossing(SeaJibe::NAME), Crossing::Downwind);
        assert_eq!(crossing(InIronsRecovery::NAME), Crossing::Recovery);
        for name in [
            BasicTack::NAME,
            TackSheetOut::NAME,
            TackIncreaseAngleToWind::NAME,
            SeaTack::NAME,
        ] {
            assert_eq!(crossing(name), Crossing::HeadToWind, "{name}");
        }
    }

    #[test]
    fn only_bearing_away_first_takes_a_lead_time() {
        let params = ProcedureParams::default();
        assert_eq!(lead_time_s(TackIncreaseAngleToWind::NAME, &params), 4.0);
        assert_eq!(lead_time_s(SeaTack::NAME, &params), 0.5);
        for name in [
            BasicTack::NAME,
            TackSheetOut::NAME,
            BasicJibe::NAME,
            SeaJibe::NAME,
        ] {
            assert_eq!(lead_time_s(name, &params), 0.0, "{name}");
        }
    }

    #[test]
    fn rudder_directions() {
        // From port tack (wind over port) to starboard: a tack turns to port.
        assert_eq!(tack_rudder(Tack::Starboard), -1.0);
        assert_eq!(jibe_rudder(Tack::Starboard), 1.0);
        assert_eq!(tack_rudder(Tack::Port), 1.0);
    }
}
