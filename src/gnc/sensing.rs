//! What a control scheme is allowed to measure.
//!
//! The paper's output-feedback schemes measure the position `r`, the attitude `q` and the
//! angular rate `omega` (compass, rate gyro, USBL/LBL), but **not** the translational velocity `v`
//! (no DVL). [`OutputMeasurement`] has no velocity field, so a scheme that takes it cannot use
//! `v`: this is enforced by the type, for every plant. State-feedback schemes take
//! [`FullMeasurement`].

use nalgebra::Vector3;

use crate::base::math::Quat;
use crate::model::plant::PlantState;

/// Position, attitude and angular rate: what the output-feedback schemes (46)-(50) see.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct OutputMeasurement {
    /// Position `r` (m), inertial NED.
    pub r: Vector3<f64>,
    /// Attitude `q`, body -> inertial.
    pub q: Quat,
    /// Angular rate `omega` (rad/s), body.
    pub w: Vector3<f64>,
}

/// The whole state, for the state-feedback laws (35), (39).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FullMeasurement {
    /// Position `r` (m), inertial NED.
    pub r: Vector3<f64>,
    /// Attitude `q`, body -> inertial.
    pub q: Quat,
    /// Translational velocity `v` (m/s), body.
    pub v: Vector3<f64>,
    /// Angular rate `omega` (rad/s), body.
    pub w: Vector3<f64>,
}

/// A measurement a scheme can be given, taken from a plant state.
pub trait Measurement: Copy + Send + Sync + 'static {
    /// Whether this measurement contains the translational velocity.
    const HAS_VELOCITY: bool;
    /// Sense the plant state.
    fn sense(x: &PlantState) -> Self;
    /// The position, attitude and rate part.
    fn output(&self) -> OutputMeasurement;
}

impl Measurement for OutputMeasurement {
    const HAS_VELOCITY: bool = false;
    #[inline]
    fn sense(x: &PlantState) -> Self {
        OutputMeasurement { r: x.r, q: x.q, w: x.w }
    }
    fn output(&self) -> OutputMeasurement {
        *self
    }
}

impl Measurement for FullMeasurement {
    const HAS_VELOCITY: bool = true;
    #[inline]
    fn sense(x: &PlantState) -> Self {
        FullMeasurement { r: x.r, q: x.q, v: x.v, w: x.w }
    }
    fn output(&self) -> OutputMeasurement {
        OutputMeasurement { r: self.r, q: self.q, w: self.w }
    }
}
