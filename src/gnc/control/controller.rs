//! The interface every control law implements: a continuous-time controller fed by an observer (its inputs in the body frame, its output the commanded wrench).

use std::fmt::Debug;
use crate::base::integrate::OdeState;
use crate::gnc::observer::{Observer, Seen};
use crate::gnc::reference::Target;
use crate::gnc::sensing::OutputMeasurement;
use crate::base::wrench::Wrench;
use super::discrete::Discretization;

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
    /// sample, discretised as `d`: called once per sample, in order, so a law may keep what it
    /// computed at the previous sample (the finite-time laws keep their backward-Euler roots,
    /// where the next solves start). By default the continuous law evaluated at the sample (the
    /// same for either `d`); the finite-time laws implement `Implicit` ([`discrete`](super::discrete)).
    fn command_sampled<O: Observer>(
        &mut self,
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
