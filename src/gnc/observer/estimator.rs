//! The interface every observer implements, what it estimates (`Estimate`), how it starts (`ObserverInit`), and the model terms (42) and (50) share (`ZModel`).

use std::fmt::Debug;
use nalgebra::{Matrix3, Vector3};
use serde::{Deserialize, Serialize};
use crate::base::integrate::OdeState;
use crate::base::math::Quat;
use crate::base::real::{Real, from_lanes3, lane3, mtv, mv};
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

/// Observer state `(z^1, z^2)`: `z^1` (m) and `z^2` (N s), inertial frame; generic over the
/// number type ([`Real`]: one run, or one per lane).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ObserverState<T: nalgebra::Scalar = f64> {
    /// `z^1 = r^` (m), inertial.
    pub z1: Vector3<T>,
    /// `z^2 = R M1 v^` (N s), inertial.
    pub z2: Vector3<T>,
}

impl<T: Real> OdeState for ObserverState<T> {
    #[inline(always)]
    fn add_scaled(&self, k: &Self, h: f64) -> Self {
        let h = T::splat(h);
        ObserverState { z1: self.z1 + k.z1 * h, z2: self.z2 + k.z2 * h }
    }
}

impl ObserverState {
    /// From `r^(0)` and `v^(0)`: `z^1 = r^(0)`, `z^2 = R(q0) M1 v^(0)`.
    pub fn initial(m1: &Vector3<f64>, q0: &Quat, r_hat0: &Vector3<f64>, v_hat0: &Vector3<f64>) -> Self {
        ObserverState { z1: *r_hat0, z2: q0.rot() * m1.component_mul(v_hat0) }
    }
}

impl<T: Real> ObserverState<T> {
    /// `v^ = M1^-1 R^T z^2` (m/s, body).
    #[inline(always)]
    pub(crate) fn v_hat(&self, m1: &Vector3<T>, q: &Quat<T>) -> Vector3<T> {
        mtv(&q.rot(), &self.z2).component_div(m1)
    }

    /// `(r^, v^) = (z^1, M1^-1 R^T z^2)` with `rot = R(q)` already computed.
    #[inline(always)]
    pub fn estimate(&self, m1: &Vector3<T>, rot: &Matrix3<T>) -> (Vector3<T>, Vector3<T>) {
        (self.z1, mtv(rot, &self.z2).component_div(m1))
    }

    /// Lane `i`.
    #[inline(always)]
    pub fn lane(&self, i: usize) -> ObserverState {
        ObserverState { z1: lane3(&self.z1, i), z2: lane3(&self.z2, i) }
    }

    /// `f(i)` in lane `i`.
    pub fn from_lanes(f: impl Fn(usize) -> ObserverState) -> Self {
        ObserverState { z1: from_lanes3(|i| f(i).z1), z2: from_lanes3(|i| f(i).z2) }
    }
}

/// The model part of (42)/(50): `z1_dot = R M1^-1 R^T z^2`, `z2_dot = R [tau1 - D1(v^) v^ - g1(q)]`.
#[derive(Clone, Copy, Debug)]
pub(crate) struct ZModel<T: nalgebra::Scalar = f64> {
    rot: Matrix3<T>,
    m1: Vector3<T>,
    /// `R M1^-1 R^T z^2` (m/s).
    pub z1_dot: Vector3<T>,
    /// `R [tau1 - D1(v^) v^ - g1(q)]` (N).
    pub z2_dot: Vector3<T>,
}

impl<T: Real> ZModel<T> {
    /// The model part with `R(q)` already computed.
    #[inline(always)]
    pub(crate) fn with_rotation(p: &VehicleParams<T>, q: &Quat<T>, rot: &Matrix3<T>, x: &ObserverState<T>, tau1: &Vector3<T>) -> Self {
        let rot = *rot;
        let v_hat = mtv(&rot, &x.z2).component_div(&p.m1);
        let force = tau1 - damping(p, &v_hat, &Vector3::zeros()).force - restoring(p, q).force;
        ZModel { rot, m1: p.m1, z1_dot: mv(&rot, &v_hat), z2_dot: mv(&rot, &force) }
    }

    /// `R M1^-1 R^T a`.
    #[inline(always)]
    pub(crate) fn rmr(&self, a: &Vector3<T>) -> Vector3<T> {
        mv(&self.rot, &mtv(&self.rot, a).component_div(&self.m1))
    }
}
