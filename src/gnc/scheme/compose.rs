//! A scheme composed of an observer and a controller: `Composed<O, C>` is the continuous-time
//! system with state `(x_o, x_c)`
//! ```text
//!   x_o_dot = f_o(y, x_o, tau1_applied)           (the observer, O)
//!   x_c_dot = f_c(y, seen(x_o), x_c, target)      (the controller's integrators, C)
//!   tau_cmd = h_c(y, seen(x_o), x_c, target)
//! ```
//! where `seen(x_o)` is what the observer hands the controller ([`Seen`]: `r^`, `v^`, `z^2`,
//! its injection). Any [`Observer`] pairs with any [`Controller`]; both use the nominal model.

use crate::gnc::control::Controller;
use crate::gnc::observer::{Estimate, Observer, ObserverInit, Seen};
use crate::gnc::reference::Target;
use crate::gnc::sensing::Measurement;
use crate::base::wrench::Wrench;

use super::system::Scheme;

/// An observer and a controller as one scheme.
#[derive(Clone, Debug)]
pub struct Composed<O, C> {
    observer: O,
    controller: C,
}

impl<O: Observer, C: Controller> Composed<O, C> {
    /// `observer` feeding `controller`.
    pub fn new(observer: O, controller: C) -> Self {
        Composed { observer, controller }
    }

    /// The observer.
    pub fn observer(&self) -> &O {
        &self.observer
    }

    /// The controller.
    pub fn controller(&self) -> &C {
        &self.controller
    }
}

impl<O: Observer, C: Controller> Scheme for Composed<O, C> {
    type Meas = O::Meas;
    type State = (O::State, C::State);

    fn init(&mut self, y0: &O::Meas, target0: &Target, obs0: &ObserverInit) -> Self::State {
        (self.observer.init(y0, obs0), self.controller.init(target0))
    }

    #[inline]
    fn command(&self, y: &O::Meas, xc: &Self::State, target: &Target) -> Wrench {
        let seen = Seen { observer: &self.observer, y, x: &xc.0, rot: &target.des.rot };
        self.controller.command(&y.output(), &seen, &xc.1, target)
    }

    #[inline]
    fn command_sampled(
        &mut self,
        y: &O::Meas,
        xc: &Self::State,
        target: &Target,
        h: f64,
        d: crate::gnc::control::Discretization,
    ) -> Wrench {
        let seen = Seen { observer: &self.observer, y, x: &xc.0, rot: &target.des.rot };
        self.controller.command_sampled(&y.output(), &seen, &xc.1, target, h, d)
    }

    #[inline]
    fn rate(&self, y: &O::Meas, xc: &Self::State, target: &Target, applied: &Wrench) -> Self::State {
        let seen = Seen { observer: &self.observer, y, x: &xc.0, rot: &target.des.rot };
        (self.observer.rate(y, &target.des.rot, &xc.0, &applied.force), self.controller.rate(&y.output(), &seen, &xc.1, target))
    }

    fn estimate(&self, y: &O::Meas, xc: &Self::State) -> Option<Estimate> {
        self.observer.logged(y, &xc.0)
    }
}
