//! The built-in pairings of an observer and a control law, and their constructors from the
//! gains tables (Table I for the finite-time laws and observer (42), Table II for backstepping and
//! observer (50)).

use crate::gnc::control::{Backstepping, BacksteppingGains, FiniteTimeGains, FtLaws};
use crate::gnc::observer::{FtObserver, Measured, PassiveObserver};
use crate::model::vehicle::VehicleParams;
use super::compose::Composed;



/// `ft-output`: the finite-time observer (42) feeding the finite-time laws (46), (47).
pub type FtOutputFeedback = Composed<FtObserver, FtLaws>;
/// `ft-state`: the finite-time laws (35), (39) with the measured `r`, `v`.
pub(crate) type FtStateFeedback = Composed<Measured, FtLaws>;
/// `backstepping`: the passive observer (50) feeding the backstepping laws (48), (49).
pub(crate) type BacksteppingScheme = Composed<PassiveObserver, Backstepping>;
/// `ft-observer-backstepping`: the finite-time observer (42) feeding the backstepping laws.
pub(crate) type FtObserverBackstepping = Composed<FtObserver, Backstepping>;
/// `passive-observer-ft`: the passive observer (50) feeding the finite-time laws (46), (47).
pub(crate) type PassiveObserverFt = Composed<PassiveObserver, FtLaws>;

/// The observers' gains come with their own schemes' tables: (42) from Table I (`l1`, `l2`,
/// `alpha1`), (50) from Table II (`K3`, `K4`).
fn ft_observer(g: &FiniteTimeGains, nominal: &VehicleParams) -> FtObserver {
    FtObserver::new(g.l1, g.l2, g.alpha1.value(), nominal)
}

fn passive_observer(g: &BacksteppingGains, nominal: &VehicleParams) -> PassiveObserver {
    PassiveObserver::new(g.k3, g.k4, nominal)
}

impl FtOutputFeedback {
    /// From validated gains and the nominal parameters.
    pub fn ft_output(g: &FiniteTimeGains, nominal: &VehicleParams) -> Self {
        Composed::new(ft_observer(g, nominal), FtLaws::new(g, nominal))
    }
}

impl FtStateFeedback {
    /// From validated gains and the nominal parameters.
    pub(crate) fn ft_state(g: &FiniteTimeGains, nominal: &VehicleParams) -> Self {
        Composed::new(Measured { m1: nominal.m1 }, FtLaws::new(g, nominal))
    }
}

impl BacksteppingScheme {
    /// From validated gains and the nominal parameters.
    pub fn backstepping(g: &BacksteppingGains, nominal: &VehicleParams) -> Self {
        Composed::new(passive_observer(g, nominal), Backstepping::new(g, nominal))
    }
}

impl FtObserverBackstepping {
    /// The finite-time observer with Table I's `l1`, `l2`, `alpha1`, the backstepping laws with
    /// Table II.
    pub(crate) fn ft_observer_backstepping(ft: &FiniteTimeGains, bs: &BacksteppingGains, nominal: &VehicleParams) -> Self {
        Composed::new(ft_observer(ft, nominal), Backstepping::new(bs, nominal))
    }
}

impl PassiveObserverFt {
    /// The passive observer with Table II's `K3`, `K4`, the finite-time laws with Table I.
    pub(crate) fn passive_observer_ft(ft: &FiniteTimeGains, bs: &BacksteppingGains, nominal: &VehicleParams) -> Self {
        Composed::new(passive_observer(bs, nominal), FtLaws::new(ft, nominal))
    }
}
