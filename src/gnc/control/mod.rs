//! Control laws of Sec. IV and their gains.
//!
//! - [`finite_time`]: the finite-time laws `tau1` (35)/(46) and `tau2` (39)/(47);
//! - [`backstepping`]: the observer-backstepping baseline (48), (49) with Table II's gains;
//! - [`discrete`]: the finite-time laws in a sampled controller (explicit or implicit);
//! - [`gains`]: Table I's parameters, their validation, and the lower bounds of Theorems 1, 2, 4;
//! - [`pid`]: the PID baseline (not from the paper) with anti-windup;
//! - [`saturation`]: actuator limits applied to the commanded wrench;
//! - [`exponent`]: fractional powers given as ratios of (odd) integers.
//!
//! All laws use the *nominal* vehicle parameters and return body-frame force (N) and moment (N m).
//! Each is a [`Controller`]: it takes the measured attitude and rate, what an observer estimates
//! ([`Seen`]), and the desired motion, so that any observer can feed it.

pub mod backstepping;
pub mod discrete;
pub mod exponent;
pub mod finite_time;
pub mod gains;
pub mod pid;
pub mod saturation;

pub use backstepping::{Backstepping, BacksteppingGains};
pub use discrete::Discretization;
pub use exponent::Exponent;
pub use finite_time::FtLaws;
pub use finite_time::{FtRotational, FtTranslational};
pub use gains::{FiniteTimeGains, GainError};
pub use saturation::{Saturation, SaturationError, SaturationMode};

use std::fmt::Debug;

use crate::base::integrate::OdeState;
use crate::gnc::observer::{Observer, Seen};
use crate::gnc::reference::Target;
use crate::gnc::sensing::OutputMeasurement;
use crate::base::wrench::Wrench;

/// A control law with its own state (integrators; `()` if none).
pub trait Controller: Send + Sync {
    /// Its state.
    type State: OdeState + Debug + Send;

    /// Initialise at `t0` from the desired motion (e.g. freeze `sgn(e_eta(0))`).
    fn init(&mut self, target0: &Target) -> Self::State;

    /// The commanded wrench (before saturation), B frame, from the measured `q`, `omega` (in
    /// `y`), what the observer estimates and the desired motion.
    fn command<O: Observer>(&self, y: &OutputMeasurement, seen: &Seen<'_, O>, xc: &Self::State, target: &Target) -> Wrench;

    /// The command of a digital implementation sampled every `h` seconds, held until the next
    /// sample, discretised as `d`. By default the continuous law evaluated at the sample (the
    /// same for either `d`); the finite-time laws implement `Implicit` ([`discrete`]).
    fn command_sampled<O: Observer>(
        &self,
        y: &OutputMeasurement,
        seen: &Seen<'_, O>,
        xc: &Self::State,
        target: &Target,
        h: f64,
        d: Discretization,
    ) -> Wrench {
        let _ = (h, d);
        self.command(y, seen, xc, target)
    }

    /// `x_c_dot`.
    fn rate<O: Observer>(&self, y: &OutputMeasurement, seen: &Seen<'_, O>, xc: &Self::State, target: &Target) -> Self::State;
}
