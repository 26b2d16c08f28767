//! Control schemes: a control law, the observer that feeds it (if any), and their state, as one
//! continuous-time system
//! ```text
//!   x_c_dot = f_c(t, y, x_c, tau_applied),     tau_commanded = h(t, y, x_c)
//! ```
//! driven by the measurement `y` (of type [`Scheme::Meas`]: output-feedback schemes cannot see `v`)
//! and the desired motion ([`Target`], computed by the loop from the reference and the measured
//! attitude and rate).
//! The closed loop ([`crate::sim::runner`]) saturates `tau_commanded`, feeds the applied value back to
//! the observer, and integrates `x_c` together with the plant.
//!
//! Every scheme is an observer feeding a controller ([`Composed`]):
//! - [`FtStateFeedback`] (`ft-state`): (35) + (39), measuring `v`;
//! - [`FtOutputFeedback`] (`ft-output`): observer (42) + (46) + (47), the paper's scheme;
//! - [`BacksteppingScheme`] (`backstepping`): observer (50) + (48) + (49), the baseline of \[15\];
//! - [`FtObserverBackstepping`] (`ft-observer-backstepping`): observer (42) + (48) + (49);
//! - [`PassiveObserverFt`] (`passive-observer-ft`): observer (50) + (46) + (47).

mod compose;


pub use crate::gnc::observer::{Estimate, ObserverInit};
pub use compose::Composed;

use std::fmt::Debug;



use crate::gnc::control::{Backstepping, BacksteppingGains, FiniteTimeGains, FtLaws};
use crate::base::integrate::OdeState;
use crate::gnc::observer::{FtObserver, Measured, PassiveObserver};
use crate::gnc::reference::Target;
use crate::gnc::sensing::Measurement;
use crate::model::vehicle::VehicleParams;
use crate::base::wrench::Wrench;

/// `ft-output`: the finite-time observer (42) feeding the finite-time laws (46), (47).
pub type FtOutputFeedback = Composed<FtObserver, FtLaws>;
/// `ft-state`: the finite-time laws (35), (39) with the measured `r`, `v`.
pub type FtStateFeedback = Composed<Measured, FtLaws>;
/// `backstepping`: the passive observer (50) feeding the backstepping laws (48), (49).
pub type BacksteppingScheme = Composed<PassiveObserver, Backstepping>;
/// `ft-observer-backstepping`: the finite-time observer (42) feeding the backstepping laws.
pub type FtObserverBackstepping = Composed<FtObserver, Backstepping>;
/// `passive-observer-ft`: the passive observer (50) feeding the finite-time laws (46), (47).
pub type PassiveObserverFt = Composed<PassiveObserver, FtLaws>;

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
    pub fn ft_state(g: &FiniteTimeGains, nominal: &VehicleParams) -> Self {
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
    pub fn ft_observer_backstepping(ft: &FiniteTimeGains, bs: &BacksteppingGains, nominal: &VehicleParams) -> Self {
        Composed::new(ft_observer(ft, nominal), Backstepping::new(bs, nominal))
    }
}

impl PassiveObserverFt {
    /// The passive observer with Table II's `K3`, `K4`, the finite-time laws with Table I.
    pub fn passive_observer_ft(ft: &FiniteTimeGains, bs: &BacksteppingGains, nominal: &VehicleParams) -> Self {
        Composed::new(passive_observer(bs, nominal), FtLaws::new(ft, nominal))
    }
}


/// A control scheme as a continuous-time system with state [`Scheme::State`].
pub trait Scheme: Send {
    /// What the scheme measures.
    type Meas: Measurement;
    /// Its internal state (observer, integrators).
    type State: OdeState + Debug + Send;

    /// Initialise at `t0` from the first measurement and desired motion: freezes
    /// `sgn(e_eta(0))` and sets the observer to `obs0`.
    fn init(&mut self, y0: &Self::Meas, target0: &Target, obs0: &ObserverInit) -> Self::State;

    /// The commanded wrench (before saturation), B frame, for the desired motion `target`
    /// (evaluated at the same instant with the measured attitude and rate).
    fn command(&self, y: &Self::Meas, xc: &Self::State, target: &Target) -> Wrench;

    /// The command of a digital implementation sampled every `h` seconds and discretised as `d`
    /// (by default the continuous law at the sample; see [`crate::gnc::control::Controller::command_sampled`]).
    fn command_sampled(
        &self,
        y: &Self::Meas,
        xc: &Self::State,
        target: &Target,
        h: f64,
        d: crate::gnc::control::Discretization,
    ) -> Wrench {
        let _ = (h, d);
        self.command(y, xc, target)
    }

    /// `x_c_dot` given the *applied* wrench.
    fn rate(&self, y: &Self::Meas, xc: &Self::State, target: &Target, applied: &Wrench) -> Self::State;

    /// Observer estimates, if the scheme has an observer.
    fn estimate(&self, y: &Self::Meas, xc: &Self::State) -> Option<Estimate>;
}

/// A scheme's own gains table that it cannot use.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("[scheme.custom.{scheme}]: {message}")]
pub struct SchemeGainsError {
    /// The scheme.
    pub scheme: String,
    /// What its parser said.
    pub message: String,
}

/// No scheme of that name is registered.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("unknown scheme `{}`; registered: {}", crate::io::input::shown(name), registered.join(", "))]
pub struct UnknownScheme {
    /// The name asked for.
    pub name: String,
    /// The names registered when it was asked for.
    pub registered: Vec<String>,
}
