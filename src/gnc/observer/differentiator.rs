//! No observer but a differentiated position: the naive alternative to (42) that the paper
//! rejects, `v^` from differentiating the measured position. A first-order "dirty derivative"
//! (the usual practical differentiator; a finite difference of a held fix is zero between fixes
//! and an impulse at each):
//! ```text
//!   z_dot = (r - z) / T,     v^ = R^T (r - z) / T,     r^ = r
//! ```
//! with `T` = [`TIME_CONSTANT_S`] = 1 s, one period of the realistic 1 Hz position fix
//! ([`crate::gnc::sensors::position_fix`]). `z` starts at `r(0) - T R(q0) v^(0)`, so that the first
//! estimate is the scenario's `v^(0)`. Frames: `r`, `z` inertial; `v^` body.

use nalgebra::{Matrix3, Vector3};

use super::estimator::Estimate;
use super::estimator::Observer;
use super::estimator::ObserverInit;
use crate::base::integrate::OdeState;
use crate::gnc::sensing::OutputMeasurement;

/// The differentiator's time constant (s).
pub(crate) const TIME_CONSTANT_S: f64 = 1.0;

/// Its state: the filtered position `z` (m, inertial).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Filtered(pub Vector3<f64>);

impl OdeState for Filtered {
    #[inline]
    fn add_scaled(&self, k: &Self, h: f64) -> Self {
        Filtered(self.0 + k.0 * h)
    }
}

/// `v^` from the dirty derivative of the measured position.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Differentiator {
    /// Nominal `diag(M1)` (for `z2 = R M1 v^`).
    pub m1: Vector3<f64>,
}

impl Differentiator {
    fn v_hat(&self, y: &OutputMeasurement, rot: &Matrix3<f64>, x: &Filtered) -> Vector3<f64> {
        rot.transpose() * (y.r - x.0) / TIME_CONSTANT_S
    }
}

impl Observer for Differentiator {
    type Meas = OutputMeasurement;
    type State = Filtered;

    fn init(&self, y0: &OutputMeasurement, init: &ObserverInit) -> Filtered {
        Filtered(y0.r - y0.q.rot() * init.v_hat * TIME_CONSTANT_S)
    }

    #[inline]
    fn rate(&self, y: &OutputMeasurement, _: &Matrix3<f64>, x: &Filtered, _: &Vector3<f64>) -> Filtered {
        Filtered((y.r - x.0) / TIME_CONSTANT_S)
    }

    #[inline]
    fn estimate(&self, y: &OutputMeasurement, rot: &Matrix3<f64>, x: &Filtered) -> (Vector3<f64>, Vector3<f64>) {
        (y.r, self.v_hat(y, rot, x))
    }

    #[inline]
    fn z2(&self, y: &OutputMeasurement, rot: &Matrix3<f64>, x: &Filtered) -> Vector3<f64> {
        rot * self.m1.component_mul(&self.v_hat(y, rot, x))
    }

    #[inline]
    fn injection(&self, _: &OutputMeasurement, _: &Matrix3<f64>, _: &Filtered) -> Vector3<f64> {
        Vector3::zeros()
    }

    fn logged(&self, y: &OutputMeasurement, x: &Filtered) -> Option<Estimate> {
        Some(Estimate { r_hat: y.r, v_hat: self.v_hat(y, &y.q.rot(), x) })
    }
}
