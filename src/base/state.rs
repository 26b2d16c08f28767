//! The vehicle state of (24)-(25) in the paper's frames: what a plant holds, what the frame
//! mapping ([`crate::base::frames`]) converts to and from MuJoCo's, what the closed loop senses.

use nalgebra::Vector3;

use crate::base::integrate::OdeState;
use crate::base::math::Quat;

/// The vehicle state of (24)-(25).
///
/// `r` (m): position of the B origin in the inertial NED frame I; `q`: attitude, body -> inertial
/// (scalar first); `v` (m/s), `w` (rad/s): translational and angular velocity in the body frame B.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PlantState {
    /// Position in I (NED), m.
    pub r: Vector3<f64>,
    /// Attitude quaternion `[eta, eps]`, body -> inertial.
    pub q: Quat,
    /// Translational velocity in B, m/s.
    pub v: Vector3<f64>,
    /// Angular velocity in B, rad/s.
    pub w: Vector3<f64>,
}

impl OdeState for PlantState {
    #[inline]
    fn add_scaled(&self, k: &Self, h: f64) -> Self {
        PlantState { r: self.r + k.r * h, q: self.q.add_scaled(&k.q, h), v: self.v + k.v * h, w: self.w + k.w * h }
    }
}

/// Bounds beyond which a run is declared diverged (far outside anything an AUV does).
pub const MAX_POSITION_M: f64 = 1.0e5;
/// Translational speed bound (m/s).
pub const MAX_SPEED: f64 = 1.0e3;
/// Angular rate bound (rad/s).
pub const MAX_RATE: f64 = 1.0e4;

