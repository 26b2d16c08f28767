//! A scheme as one continuous-time system (the `Scheme` trait), the built-in pairings of observers and laws, and the errors of scheme look-up and gains tables.

use std::fmt::Debug;
use crate::base::integrate::OdeState;
use crate::gnc::reference::Target;
use crate::gnc::sensing::Measurement;
use crate::base::wrench::Wrench;
use crate::gnc::observer::{Estimate, ObserverInit};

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

    /// The command of a digital implementation sampled every `h` seconds and discretised as `d`,
    /// once per sample, in order (by default the continuous law at the sample; see
    /// [`crate::gnc::control::Controller::command_sampled`]).
    fn command_sampled(
        &mut self,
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

    /// Why the scheme cannot command any more, if it cannot: a controller outside the crate
    /// (one written in Python) that raised or returned no wrench. The loop asks after every
    /// evaluation and ends the run as a failure naming this reason; the wrench it
    /// returned then is never applied to a later step. A scheme written in Rust never fails (the
    /// default, which costs nothing).
    #[inline(always)]
    fn failure(&self) -> Option<String> {
        None
    }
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
