//! Velocity observers: they reconstruct the unmeasured body velocity `v` from the measured
//! position `r`, attitude `q` and the applied force `tau1`.
//!
//! Both observe the translational subsystem in the coordinates `z1 = r`, `z2 = R(q) M1 v` (32),
//! where (33) has no Coriolis term, with the same model part ([`ZModel`], nominal parameters) and
//! different injections of `z~1 = r - z^1`:
//! - [`finite_time`]: the finite-time convergent observer (42)-(44), `sig^alpha` injections;
//! - [`passive`]: the passivity-based observer (50) of the backstepping baseline, linear
//!   injections (it is (42) with `alpha1 = 1`).

pub mod finite_time;
pub mod passive;

pub use finite_time::FtObserver;
pub use passive::PassiveObserver;

use nalgebra::{Matrix3, Vector3};

use crate::integrate::OdeState;
use crate::math::Quat;
use crate::vehicle::{VehicleParams, damping, restoring};

/// Observer state `(z^1, z^2)`: `z^1` (m) and `z^2` (N s), inertial frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ObserverState {
    /// `z^1 = r^` (m).
    pub z1: Vector3<f64>,
    /// `z^2 = R M1 v^` (N s).
    pub z2: Vector3<f64>,
}

impl OdeState for ObserverState {
    #[inline]
    fn add_scaled(&self, k: &Self, h: f64) -> Self {
        ObserverState { z1: self.z1 + k.z1 * h, z2: self.z2 + k.z2 * h }
    }
}

impl ObserverState {
    /// From `r^(0)` and `v^(0)`: `z^1 = r^(0)`, `z^2 = R(q0) M1 v^(0)`.
    pub fn initial(m1: &Vector3<f64>, q0: &Quat, r_hat0: &Vector3<f64>, v_hat0: &Vector3<f64>) -> Self {
        ObserverState { z1: *r_hat0, z2: q0.rot() * m1.component_mul(v_hat0) }
    }

    /// `v^ = M1^-1 R^T z^2` (m/s, body).
    #[inline]
    pub fn v_hat(&self, m1: &Vector3<f64>, q: &Quat) -> Vector3<f64> {
        (q.rot().transpose() * self.z2).component_div(m1)
    }
}

/// The model part of (42)/(50): `z1_dot = R M1^-1 R^T z^2`, `z2_dot = R [tau1 - D1(v^) v^ - g1(q)]`.
#[derive(Clone, Copy, Debug)]
pub struct ZModel {
    rot: Matrix3<f64>,
    m1: Vector3<f64>,
    /// `R M1^-1 R^T z^2` (m/s).
    pub z1_dot: Vector3<f64>,
    /// `R [tau1 - D1(v^) v^ - g1(q)]` (N).
    pub z2_dot: Vector3<f64>,
}

impl ZModel {
    /// Evaluate with the nominal parameters at the measured `q`, the estimate `x` and the
    /// applied `tau1` (N, body).
    #[inline]
    pub fn new(p: &VehicleParams, q: &Quat, x: &ObserverState, tau1: &Vector3<f64>) -> Self {
        Self::with_rotation(p, q, &q.rot(), x, tau1)
    }

    /// [`ZModel::new`] with `R(q)` already computed.
    #[inline]
    pub fn with_rotation(p: &VehicleParams, q: &Quat, rot: &Matrix3<f64>, x: &ObserverState, tau1: &Vector3<f64>) -> Self {
        let rot = *rot;
        let v_hat = (rot.transpose() * x.z2).component_div(&p.m1);
        let force = tau1 - damping(p, &v_hat, &Vector3::zeros()).force - restoring(p, q).force;
        ZModel { rot, m1: p.m1, z1_dot: rot * v_hat, z2_dot: rot * force }
    }

    /// `R M1^-1 R^T a`.
    #[inline]
    pub fn rmr(&self, a: &Vector3<f64>) -> Vector3<f64> {
        self.rot * (self.rot.transpose() * a).component_div(&self.m1)
    }
}
