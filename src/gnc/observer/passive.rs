//! The passivity-based observer (50) of the backstepping baseline (\[15\]), as corrected in the
//! `docs/paper-corrections.md`: the injections use `z~1 = r - z^1` (as printed, with `z^1`, the measurement would
//! never be used):
//! ```text
//!   z^1_dot = R M1^-1 R^T z^2 + K3 z~1
//!   z^2_dot = R [tau1 - D1(v^) v^ - g1(q)] + R M1^-1 R^T K4 z~1
//! ```
//! It is (42) with `alpha1 = alpha2 = 1` and diagonal gains: globally exponentially convergent
//! with the exact model. Nominal parameters; fed the applied `tau1`.

use nalgebra::{Matrix3, Vector3};

use super::estimator::Estimate;
use super::estimator::Observer;
use super::estimator::ObserverInit;
use super::estimator::ObserverState;
use super::estimator::ZModel;
use crate::base::math::Quat;
use crate::base::real::{Real, splat3};
use crate::gnc::sensing::OutputMeasurement;
use crate::model::vehicle::VehicleParams;

/// The observer (50); generic over the number type ([`Real`]: one run, or one per lane).
#[derive(Clone, Debug)]
pub struct PassiveObserver<T: nalgebra::Scalar = f64> {
    nominal: VehicleParams<T>,
    k3: Vector3<T>,
    k4: Vector3<T>,
}

impl PassiveObserver {
    /// From validated gains `diag(K3)`, `diag(K4)` (positive; checked with the other gains by
    /// `BacksteppingGains::validate`) and the nominal parameters.
    pub fn new(k3: [f64; 3], k4: [f64; 3], nominal: &VehicleParams) -> Self {
        PassiveObserver { nominal: nominal.clone(), k3: Vector3::from(k3), k4: Vector3::from(k4) }
    }
}

impl<T: Real> PassiveObserver<T> {
    /// `o` in every lane.
    pub fn in_lanes(o: &PassiveObserver) -> Self {
        PassiveObserver { nominal: VehicleParams::splat(&o.nominal), k3: splat3(&o.k3), k4: splat3(&o.k4) }
    }

    /// `(z^1_dot, z^2_dot)` of (50) for the measured `r`, `q` (`rot = R(q)`) and the applied
    /// `tau1` (N, body).
    #[inline(always)]
    pub(crate) fn rate_with(&self, r: &Vector3<T>, q: &Quat<T>, rot: &Matrix3<T>, x: &ObserverState<T>, tau1: &Vector3<T>) -> ObserverState<T> {
        let model = ZModel::with_rotation(&self.nominal, q, rot, x, tau1);
        let z1t = r - x.z1;
        ObserverState { z1: model.z1_dot + self.k3.component_mul(&z1t), z2: model.z2_dot + model.rmr(&self.k4.component_mul(&z1t)) }
    }

    /// `M1^-1 R^T K4 z~1` (50) for the measured `r`.
    #[inline(always)]
    pub(crate) fn injection_with(&self, r: &Vector3<T>, rot: &Matrix3<T>, x: &ObserverState<T>) -> Vector3<T> {
        (rot.transpose() * self.k4.component_mul(&(r - x.z1))).component_div(&self.nominal.m1)
    }
}

impl Observer for PassiveObserver {
    type Meas = OutputMeasurement;
    type State = ObserverState;

    fn init(&self, y0: &OutputMeasurement, init: &ObserverInit) -> ObserverState {
        ObserverState::initial(&self.nominal.m1, &y0.q, &init.r_hat, &init.v_hat)
    }

    #[inline]
    fn rate(&self, y: &OutputMeasurement, rot: &Matrix3<f64>, x: &ObserverState, tau1: &Vector3<f64>) -> ObserverState {
        self.rate_with(&y.r, &y.q, rot, x, tau1)
    }

    #[inline]
    fn estimate(&self, _: &OutputMeasurement, rot: &Matrix3<f64>, x: &ObserverState) -> (Vector3<f64>, Vector3<f64>) {
        x.estimate(&self.nominal.m1, rot)
    }

    #[inline]
    fn z2(&self, _: &OutputMeasurement, _: &Matrix3<f64>, x: &ObserverState) -> Vector3<f64> {
        x.z2
    }

    /// `M1^-1 R^T K4 z~1` (50).
    #[inline]
    fn injection(&self, y: &OutputMeasurement, rot: &Matrix3<f64>, x: &ObserverState) -> Vector3<f64> {
        self.injection_with(&y.r, rot, x)
    }

    fn logged(&self, y: &OutputMeasurement, x: &ObserverState) -> Option<Estimate> {
        Some(Estimate { r_hat: x.z1, v_hat: x.v_hat(&self.nominal.m1, &y.q) })
    }
}
