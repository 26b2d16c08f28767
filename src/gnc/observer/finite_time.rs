//! The finite-time convergent observer (42)-(44) for the translational subsystem (33).
//!
//! In the coordinates `z1 = r`, `z2 = R(q) M1 v` (32) the Coriolis term cancels (33), and with
//! `z~1 = r - z^1` (the text's `f_i(z^_1)` is a typo for `f_i(z~_1)`):
//! ```text
//! z^1_dot = R M1^-1 R^T z^2 + l1 sig^alpha1(z~1)                                 (42), (43)
//! z^2_dot = R [tau1 - D1(v^) v^ - g1(q)] + l2 R M1^-1 R^T sig^alpha2(z~1)         (42), (44)
//! v^ = M1^-1 R^T z^2,   r^ = z^1,   alpha2 = 2 alpha1 - 1
//! ```
//! `tau1` is the *applied* (saturated) force. Inputs: `r` (m, inertial), `q` (body -> inertial);
//! nominal parameters throughout. Theorem 3: with the exact model and `tau_d1 = 0` the error
//! `(z~1, z~2)` reaches zero in finite time; `V_ob` of (C.1) is non-increasing along it.

use nalgebra::{Matrix3, Vector3};

use super::estimator::Estimate;
use super::estimator::Observer;
use super::estimator::ObserverInit;
use super::estimator::ObserverState;
use super::estimator::ZModel;
use crate::base::math::{Quat, Sig, sum_abs_pow};
use crate::gnc::sensing::OutputMeasurement;
use crate::model::vehicle::VehicleParams;

/// The observer (42)-(44) with its gains and the nominal model.
///
/// Generic over the number type ([`Real`](crate::base::real::Real)): `FtObserver<F4>` is the same
/// observer in every lane of a sweep ([`FtObserver::in_lanes`]).
#[derive(Clone, Debug)]
pub struct FtObserver<T: nalgebra::Scalar = f64> {
    nominal: VehicleParams<T>,
    l1: f64,
    l2: f64,
    a1: f64,
    a2: f64,
}

impl<T: Sig> FtObserver<T> {
    /// `o` in every lane.
    pub fn in_lanes(o: &FtObserver) -> Self {
        FtObserver { nominal: VehicleParams::splat(&o.nominal), l1: o.l1, l2: o.l2, a1: o.a1, a2: o.a2 }
    }

    /// `M1^-1 R^T l2 sig^alpha2(z~1)` (44) for the measured `r`.
    #[inline(always)]
    pub(crate) fn injection_with(&self, r: &Vector3<T>, rot: &Matrix3<T>, x: &ObserverState<T>) -> Vector3<T> {
        let (_, s2) = T::sig_pair3(&(r - x.z1), self.a1);
        (rot.transpose() * (s2 * T::splat(self.l2))).component_div(&self.nominal.m1)
    }

    /// `(z^1_dot, z^2_dot)` of (42) for measured `r`, `q` (`rot = R(q)`) and applied `tau1`
    /// (N, body).
    #[inline(always)]
    pub(crate) fn rate_with(
        &self,
        r: &Vector3<T>,
        q: &Quat<T>,
        rot: &Matrix3<T>,
        x: &ObserverState<T>,
        tau1: &Vector3<T>,
    ) -> ObserverState<T> {
        let model = ZModel::with_rotation(&self.nominal, q, rot, x, tau1);
        let (s1, s2) = T::sig_pair3(&(r - x.z1), self.a1);
        ObserverState { z1: model.z1_dot + s1 * T::splat(self.l1), z2: model.z2_dot + model.rmr(&s2) * T::splat(self.l2) }
    }
}

impl FtObserver {
    /// From validated gains `l1`, `l2 > 0`, `alpha1` in `[p1, 1)` (Theorem 4; checked with the
    /// other gains by `FiniteTimeGains::validate`) and the nominal parameters; `alpha2 = 2 alpha1 - 1`.
    pub fn new(l1: f64, l2: f64, alpha1: f64, nominal: &VehicleParams) -> Self {
        FtObserver { nominal: nominal.clone(), l1, l2, a1: alpha1, a2: 2.0 * alpha1 - 1.0 }
    }

    /// Initial state from `r^(0)` and `v^(0)`: `z^1 = r^(0)`, `z^2 = R(q0) M1 v^(0)`.
    pub fn initial(&self, q0: &Quat, r_hat0: &Vector3<f64>, v_hat0: &Vector3<f64>) -> ObserverState {
        ObserverState::initial(&self.nominal.m1, q0, r_hat0, v_hat0)
    }

    /// `v^ = M1^-1 R^T z^2` (m/s, body).
    #[inline]
    pub(crate) fn v_hat(&self, q: &Quat, x: &ObserverState) -> Vector3<f64> {
        x.v_hat(&self.nominal.m1, q)
    }

    /// `V_ob = l2/(1+alpha2) sum_i |z~1i|^(1+alpha2) + 1/2 z~2^T z~2` (C.1).
    pub fn lyapunov(&self, z1_tilde: &Vector3<f64>, z2_tilde: &Vector3<f64>) -> f64 {
        self.l2 / (1.0 + self.a2) * sum_abs_pow(z1_tilde, 1.0 + self.a2) + 0.5 * z2_tilde.norm_squared()
    }
}

impl Observer for FtObserver {
    type Meas = OutputMeasurement;
    type State = ObserverState;

    fn init(&self, y0: &OutputMeasurement, init: &ObserverInit) -> ObserverState {
        self.initial(&y0.q, &init.r_hat, &init.v_hat)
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

    /// `M1^-1 R^T l2 sig^alpha2(z~1)` (44).
    #[inline]
    fn injection(&self, y: &OutputMeasurement, rot: &Matrix3<f64>, x: &ObserverState) -> Vector3<f64> {
        self.injection_with(&y.r, rot, x)
    }

    fn logged(&self, y: &OutputMeasurement, x: &ObserverState) -> Option<Estimate> {
        Some(Estimate { r_hat: x.z1, v_hat: self.v_hat(&y.q, x) })
    }
}
