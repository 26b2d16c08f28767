//! The vehicle state of (24)-(25) in the paper's frames: what a plant holds, what the frame
//! mapping ([`crate::base::frames`]) converts to and from MuJoCo's, what the closed loop senses.

use nalgebra::Vector3;

use crate::base::integrate::OdeState;
use crate::base::math::Quat;
use crate::base::real::{Real, from_lanes3, lane3, mask, norm_squared};

/// The vehicle state of (24)-(25).
///
/// `r` (m): position of the B origin in the inertial NED frame I; `q`: attitude, body -> inertial
/// (scalar first); `v` (m/s), `w` (rad/s): translational and angular velocity in the body frame B.
///
/// Generic over the number type ([`Real`]): `PlantState<F4>` is one state per lane.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PlantState<T: nalgebra::Scalar = f64> {
    /// Position in I (NED), m.
    pub r: Vector3<T>,
    /// Attitude quaternion `[eta, eps]`, body -> inertial.
    pub q: Quat<T>,
    /// Translational velocity in B, m/s.
    pub v: Vector3<T>,
    /// Angular velocity in B, rad/s.
    pub w: Vector3<T>,
}

impl<T: Real> OdeState for PlantState<T> {
    #[inline(always)]
    fn add_scaled(&self, k: &Self, h: f64) -> Self {
        let hs = T::splat(h);
        PlantState { r: self.r + k.r * hs, q: self.q.add_scaled(&k.q, h), v: self.v + k.v * hs, w: self.w + k.w * hs }
    }
}

impl<T: Real> PlantState<T> {
    /// Lane `i`.
    #[inline(always)]
    pub fn lane(&self, i: usize) -> PlantState {
        PlantState { r: lane3(&self.r, i), q: self.q.lane(i), v: lane3(&self.v, i), w: lane3(&self.w, i) }
    }

    /// `f(i)` in lane `i`.
    pub fn from_lanes(f: impl Fn(usize) -> PlantState) -> Self {
        PlantState {
            r: from_lanes3(|i| f(i).r),
            q: Quat { eta: T::from_lanes(|i| f(i).q.eta), eps: from_lanes3(|i| f(i).q.eps) },
            v: from_lanes3(|i| f(i).v),
            w: from_lanes3(|i| f(i).w),
        }
    }

    /// Per lane (bit `i`), whether the state is inside the plausible region (finite, the bounds
    /// below, `|q|` within 1e-3 of 1): squared norms against squared bounds, NaN fails.
    #[inline(always)]
    pub fn plausible(&self) -> u64 {
        let (r, v, w, qn) = (norm_squared(&self.r), norm_squared(&self.v), norm_squared(&self.w), self.q.norm());
        mask(r, |r| r <= MAX_POSITION_M * MAX_POSITION_M)
            & mask(v, |v| v <= MAX_SPEED * MAX_SPEED)
            & mask(w, |w| w <= MAX_RATE * MAX_RATE)
            & mask(qn, |n| (n - 1.0).abs() <= 1e-3)
    }
}

/// Bounds beyond which a run is declared diverged (far outside anything an AUV does).
pub const MAX_POSITION_M: f64 = 1.0e5;
/// Translational speed bound (m/s).
pub const MAX_SPEED: f64 = 1.0e3;
/// Angular rate bound (rad/s).
pub const MAX_RATE: f64 = 1.0e4;

