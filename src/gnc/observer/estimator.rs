//! The interface every observer implements, what it estimates (`Estimate`), how it starts (`ObserverInit`), and the model terms (42) and (50) share (`ZModel`).

use std::fmt::Debug;
use nalgebra::{Matrix3, Vector3};
use serde::{Deserialize, Serialize};
use crate::base::integrate::OdeState;
use crate::base::math::Quat;
use crate::gnc::sensing::Measurement;
use crate::model::vehicle::{VehicleParams, damping, restoring};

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

/// A velocity observer for the translational subsystem (or none, [`Measured`](super::measured::Measured)).
pub trait Observer: Send + Sync {
    /// What it measures.
    type Meas: Measurement;
    /// Its state.
    type State: OdeState + Debug + Send;

    /// The state at `t0` from the first measurement and `r^(0)`, `v^(0)`.
    fn init(&self, y0: &Self::Meas, init: &ObserverInit) -> Self::State;

    /// `x_dot` for the measurement `y` (`rot = R(q)` of its attitude) and the *applied* force
    /// `tau1` (N, body).
    fn rate(&self, y: &Self::Meas, rot: &Matrix3<f64>, x: &Self::State, tau1: &Vector3<f64>) -> Self::State;

    /// `(r^, v^)`: the position (m, inertial) and velocity (m/s, body) a controller uses.
    fn estimate(&self, y: &Self::Meas, rot: &Matrix3<f64>, x: &Self::State) -> (Vector3<f64>, Vector3<f64>);

    /// `z^2 = R M1 v^` (N s, inertial), in the observer's own coordinates.
    fn z2(&self, y: &Self::Meas, rot: &Matrix3<f64>, x: &Self::State) -> Vector3<f64>;

    /// `M1^-1 R^T` times the injection of `z^2_dot` (m/s^2, body): the part of the estimate's
    /// rate that is not the model, for laws that differentiate the estimate (backstepping).
    fn injection(&self, y: &Self::Meas, rot: &Matrix3<f64>, x: &Self::State) -> Vector3<f64>;

    /// The estimates for the log, `None` when nothing is estimated (state feedback).
    fn logged(&self, y: &Self::Meas, x: &Self::State) -> Option<Estimate>;
}

/// What a controller sees of an observer at one instant.
pub struct Seen<'a, O: Observer> {
    /// The observer.
    pub observer: &'a O,
    /// Its measurement.
    pub y: &'a O::Meas,
    /// Its state.
    pub x: &'a O::State,
    /// `R(q)` of the measured attitude.
    pub rot: &'a Matrix3<f64>,
}

impl<O: Observer> Seen<'_, O> {
    /// `(r^, v^)`.
    #[inline]
    pub fn estimate(&self) -> (Vector3<f64>, Vector3<f64>) {
        self.observer.estimate(self.y, self.rot, self.x)
    }

    /// `z^2`.
    #[inline]
    pub fn z2(&self) -> Vector3<f64> {
        self.observer.z2(self.y, self.rot, self.x)
    }

    /// The body-frame injection of `z^2_dot`.
    #[inline]
    pub fn injection(&self) -> Vector3<f64> {
        self.observer.injection(self.y, self.rot, self.x)
    }
}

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
    pub(crate) fn v_hat(&self, m1: &Vector3<f64>, q: &Quat) -> Vector3<f64> {
        (q.rot().transpose() * self.z2).component_div(m1)
    }

    /// `(r^, v^) = (z^1, M1^-1 R^T z^2)` with `rot = R(q)` already computed.
    #[inline]
    pub fn estimate(&self, m1: &Vector3<f64>, rot: &Matrix3<f64>) -> (Vector3<f64>, Vector3<f64>) {
        (self.z1, (rot.transpose() * self.z2).component_div(m1))
    }
}

/// The model part of (42)/(50): `z1_dot = R M1^-1 R^T z^2`, `z2_dot = R [tau1 - D1(v^) v^ - g1(q)]`.
#[derive(Clone, Copy, Debug)]
pub(crate) struct ZModel {
    rot: Matrix3<f64>,
    m1: Vector3<f64>,
    /// `R M1^-1 R^T z^2` (m/s).
    pub z1_dot: Vector3<f64>,
    /// `R [tau1 - D1(v^) v^ - g1(q)]` (N).
    pub z2_dot: Vector3<f64>,
}

impl ZModel {

    /// [`ZModel::new`] with `R(q)` already computed.
    #[inline]
    pub(crate) fn with_rotation(p: &VehicleParams, q: &Quat, rot: &Matrix3<f64>, x: &ObserverState, tau1: &Vector3<f64>) -> Self {
        let rot = *rot;
        let v_hat = (rot.transpose() * x.z2).component_div(&p.m1);
        let force = tau1 - damping(p, &v_hat, &Vector3::zeros()).force - restoring(p, q).force;
        ZModel { rot, m1: p.m1, z1_dot: rot * v_hat, z2_dot: rot * force }
    }

    /// `R M1^-1 R^T a`.
    #[inline]
    pub(crate) fn rmr(&self, a: &Vector3<f64>) -> Vector3<f64> {
        self.rot * (self.rot.transpose() * a).component_div(&self.m1)
    }
}
