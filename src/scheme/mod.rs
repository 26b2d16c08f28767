//! Control schemes: a control law, the observer that feeds it (if any), and their state, as one
//! continuous-time system
//! ```text
//!   x_c_dot = f_c(t, y, x_c, tau_applied),     tau_commanded = h(t, y, x_c)
//! ```
//! driven by the measurement `y` (of type [`Scheme::Meas`]: output-feedback schemes cannot see `v`)
//! and the desired motion ([`Target`], computed by the loop from the reference and the measured
//! attitude and rate).
//! The closed loop ([`crate::runner`]) saturates `tau_commanded`, feeds the applied value back to
//! the observer, and integrates `x_c` together with the plant.
//!
//! - [`FtStateFeedback`] (`ft-state`): (35) + (39), measuring `v`;
//! - [`FtOutputFeedback`] (`ft-output`): observer (42) + (46) + (47), the paper's scheme;
//! - [`BacksteppingScheme`] (`backstepping`): observer (50) + (48) + (49), the baseline of \[15\].

mod backstepping;
mod ft_output;
mod ft_state;

pub use backstepping::{BacksteppingScheme, BacksteppingState};
pub use ft_output::FtOutputFeedback;
pub use ft_state::FtStateFeedback;

use std::fmt::Debug;

use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

use crate::integrate::OdeState;
use crate::reference::Target;
use crate::sensing::Measurement;
use crate::wrench::Wrench;

/// The observer's estimates, for logs and metrics.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Estimate {
    /// `r^` (m), inertial.
    pub r_hat: Vector3<f64>,
    /// `v^` (m/s), body.
    pub v_hat: Vector3<f64>,
}

/// Initial observer estimates `r^(0)`, `v^(0)` (Sec. V).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct ObserverInit {
    /// `r^(0)` (m), inertial.
    pub r_hat: Vector3<f64>,
    /// `v^(0)` (m/s), body.
    pub v_hat: Vector3<f64>,
}

/// The schemes the toolkit has, by CLI name.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize, clap::ValueEnum)]
#[serde(rename_all = "kebab-case")]
pub enum SchemeKind {
    /// Finite-time output feedback: observer (42) + controllers (46), (47).
    FtOutput,
    /// Finite-time state feedback (35), (39) with measured `v`.
    FtState,
    /// Observer backstepping (48)-(50) of \[15\], the paper's baseline.
    Backstepping,
}

impl SchemeKind {
    /// CLI/output name.
    pub fn name(&self) -> &'static str {
        match self {
            SchemeKind::FtOutput => "ft-output",
            SchemeKind::FtState => "ft-state",
            SchemeKind::Backstepping => "backstepping",
        }
    }

    /// Every scheme.
    pub const ALL: [SchemeKind; 3] = [SchemeKind::FtOutput, SchemeKind::FtState, SchemeKind::Backstepping];
}

/// A control scheme as a continuous-time system with state [`Scheme::State`].
pub trait Scheme: Send {
    /// What the scheme measures.
    type Meas: Measurement;
    /// Its internal state (observer, integrators).
    type State: OdeState + Debug + Send;

    /// Which scheme this is.
    fn kind(&self) -> SchemeKind;

    /// Initialise at `t0` from the first measurement and desired motion: freezes
    /// `sgn(e_eta(0))` and sets the observer to `obs0`.
    fn init(&mut self, y0: &Self::Meas, target0: &Target, obs0: &ObserverInit) -> Self::State;

    /// The commanded wrench (before saturation), B frame, for the desired motion `target`
    /// (evaluated at the same instant with the measured attitude and rate).
    fn command(&self, y: &Self::Meas, xc: &Self::State, target: &Target) -> Wrench;

    /// `x_c_dot` given the *applied* wrench.
    fn rate(&self, y: &Self::Meas, xc: &Self::State, target: &Target, applied: &Wrench) -> Self::State;

    /// Observer estimates, if the scheme has an observer.
    fn estimate(&self, y: &Self::Meas, xc: &Self::State) -> Option<Estimate>;
}
