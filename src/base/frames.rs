//! The one mapping between the paper's frames and MuJoCo's.
//!
//! Paper: inertial frame N = North-East-Down (z down), body frame B = forward-right-down.
//! MuJoCo: world W with z up and gravity along -z; the vehicle's MuJoCo body frame is
//! forward-left-up. Both pairs are related by `T = diag(1, -1, -1)`, a rotation by pi about the
//! x axis (`T = T^T = T^-1`):
//! ```text
//!   r_W = T r_N                       positions (W: x north, y west, z up)
//!   b_FLU = T b_FRD                   every body-frame vector: v, omega, force, moment, r_B
//!   R_W = T R(q) T                    attitude, i.e. q_W = [eta, eps1, -eps2, -eps3]
//! ```
//! MuJoCo's free joint stores `qpos = [r_W; q_W (w x y z)]` and
//! `qvel = [world-frame velocity of the body origin; body-frame angular velocity]`, so
//! `qvel[0..3] = T R(q) v` and `qvel[3..6] = T omega`. Diagonal inertias and damping are the same in
//! both body frames.

use nalgebra::Vector3;

use crate::base::math::Quat;
use crate::base::state::PlantState;

/// `T = diag(1, -1, -1)` applied to a vector (its own inverse).
#[inline]
pub fn flip(a: &Vector3<f64>) -> Vector3<f64> {
    Vector3::new(a.x, -a.y, -a.z)
}

/// Paper attitude (B -> N) to MuJoCo attitude (FLU -> W), both scalar first.
#[inline]
pub fn quat_paper_to_mujoco(q: &Quat) -> Quat {
    Quat::new(q.eta, flip(&q.eps))
}

/// MuJoCo attitude (FLU -> W) to paper attitude (B -> N).
#[inline]
#[cfg(any(feature = "mujoco", test))]
pub(crate) fn quat_mujoco_to_paper(q: &Quat) -> Quat {
    Quat::new(q.eta, flip(&q.eps))
}

/// `R_W = T R T`: the MuJoCo rotation matrix of a paper attitude (the tests' check of the
/// quaternion mapping).
#[cfg(test)]
fn rotation_paper_to_mujoco(r: &nalgebra::Matrix3<f64>) -> nalgebra::Matrix3<f64> {
    let t = nalgebra::Matrix3::from_diagonal(&Vector3::new(1.0, -1.0, -1.0));
    t * r * t
}

/// The paper state of a MuJoCo free joint: `qpos` (7) and `qvel` (6).
#[inline]
#[cfg(any(feature = "mujoco", test))]
pub(crate) fn state_from_mujoco(qpos: &[f64], qvel: &[f64]) -> PlantState {
    let r = flip(&Vector3::new(qpos[0], qpos[1], qpos[2]));
    let q = quat_mujoco_to_paper(&Quat::from_wxyz([qpos[3], qpos[4], qpos[5], qpos[6]]));
    let v_inertial = flip(&Vector3::new(qvel[0], qvel[1], qvel[2]));
    let v = q.normalized().rot().transpose() * v_inertial;
    let w = flip(&Vector3::new(qvel[3], qvel[4], qvel[5]));
    PlantState { r, q, v, w }
}

/// `(qpos, qvel)` of a MuJoCo free joint for a paper state.
#[inline]
pub fn state_to_mujoco(x: &PlantState) -> ([f64; 7], [f64; 6]) {
    let r = flip(&x.r);
    let q = quat_paper_to_mujoco(&x.q).to_wxyz();
    let vi = flip(&(x.q.rot() * x.v));
    let w = flip(&x.w);
    ([r.x, r.y, r.z, q[0], q[1], q[2], q[3]], [vi.x, vi.y, vi.z, w.x, w.y, w.z])
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    fn state() -> PlantState {
        PlantState {
            r: Vector3::new(5.0, 18.0, -2.0),
            q: Quat::from_wxyz([-0.5, -0.6928, 0.1732, 0.4899]).normalized(),
            v: Vector3::new(1.2, -0.4, 0.3),
            w: Vector3::new(2.1, -1.3, 1.6),
        }
    }

    #[test]
    fn round_trip() {
        let x = state();
        let (qpos, qvel) = state_to_mujoco(&x);
        let y = state_from_mujoco(&qpos, &qvel);
        assert_relative_eq!(y.r, x.r, epsilon = 1e-14);
        assert_relative_eq!(y.q.as_vector4(), x.q.as_vector4(), epsilon = 1e-15);
        assert_relative_eq!(y.v, x.v, epsilon = 1e-14);
        assert_relative_eq!(y.w, x.w, epsilon = 1e-15);
    }

    #[test]
    fn quaternion_mapping_is_t_r_t() {
        let q = state().q;
        let rw = quat_paper_to_mujoco(&q).rot();
        assert_relative_eq!(rw, rotation_paper_to_mujoco(&q.rot()), epsilon = 1e-14);
        // a body-frame vector maps consistently: R_W (T b) = T (R b)
        let b = Vector3::new(0.3, -1.0, 2.0);
        assert_relative_eq!(rw * flip(&b), flip(&(q.rot() * b)), epsilon = 1e-14);
    }

    #[test]
    fn down_is_minus_z_up() {
        // level vehicle: the paper's body z (down) is MuJoCo's world -z
        let q = Quat::identity();
        let down_body_frd = Vector3::new(0.0, 0.0, 1.0);
        let in_world = quat_paper_to_mujoco(&q).rot() * flip(&down_body_frd);
        assert_relative_eq!(in_world, Vector3::new(0.0, 0.0, -1.0));
        // depth z_N = -5 (5 m above the reference) is MuJoCo z = +5
        assert_relative_eq!(flip(&Vector3::new(0.0, 0.0, -5.0)).z, 5.0);
    }
}
