//! The desired motion: position `r_d(t)` and attitude `q_d(t)` in the inertial frame, and the
//! body-frame quantities derived from them with the *measured* attitude (Sec. III-D, IV-A).
//!
//! - Spiral reference (51): `r_d = [R sin(a t), y0 + R cos(a t), z0 + c t]` with `R = 20 m`,
//!   `a = 0.1 rad/s`, `y0 = 6 m`, `z0 = -5 m`, `c = -0.05 m/s` (an ascent in NED), and a constant
//!   `q_d` (principal angle pi/9), normalised.
//! - (26): `v_d = R^T(q) r_d_dot` with the actual `q`; `omega_d = R^T(e_q) w_dd`, where
//!   `w_dd = 2 U^T(q_d) q_d_dot` is the desired frame's angular velocity in that frame.
//! - (31): `v_d_dot = R^T r_d_ddot - S(omega) v_d`,
//!   `omega_d_dot = R^T(e_q) w_dd_dot - S(e_omega) R^T(e_q) w_dd`.
//! - (32): `z_1d = r_d`, `z_2d = R M1 v_d = R M1 R^T r_d_dot`, and
//!   `z_2d_dot = R [S(omega) M1 - M1 S(omega)] R^T r_d_dot + R M1 R^T r_d_ddot`.

use nalgebra::{Matrix3, Vector3};
use serde::{Deserialize, Serialize};

use crate::io::input::num;
use crate::base::math::Quat;
use crate::base::real::{Real, cross, mtv, mv, splat3};

/// The desired motion at one instant (inertial frame).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RefSample {
    /// `r_d` (m).
    pub r_d: Vector3<f64>,
    /// `r_d_dot` (m/s).
    pub r_d_dot: Vector3<f64>,
    /// `r_d_ddot` (m/s^2).
    pub r_d_ddot: Vector3<f64>,
    /// `q_d`, unit.
    pub q_d: Quat,
    /// Angular velocity of the desired frame, in the desired frame (rad/s): `2 U^T(q_d) q_d_dot`.
    pub w_dd: Vector3<f64>,
    /// Its time derivative (rad/s^2).
    pub w_dd_dot: Vector3<f64>,
}

/// A desired trajectory.
pub trait Reference: Send + Sync {
    /// The desired motion at time `t` (s).
    fn at(&self, t: f64) -> RefSample;
}

/// The spiral trajectory (51) with a constant desired attitude.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Spiral {
    /// Circle radius (m); 20 in (51).
    pub radius_m: f64,
    /// Angular rate of the circle (rad/s); 0.1 in (51).
    pub rate_rad_s: f64,
    /// Centre of the circle `[x, y]` in I (m); `[0, 6]` in (51).
    #[serde(deserialize_with = "crate::io::input::arrays::exact")]
    pub center_m: [f64; 2],
    /// Depth at t = 0 (m, NED z); -5 in (51).
    pub z0_m: f64,
    /// Vertical rate (m/s, NED z); -0.05 in (51).
    pub climb_m_s: f64,
    /// Constant desired attitude `[eta, eps]` (normalised on use).
    #[serde(deserialize_with = "crate::io::input::arrays::exact")]
    pub q_d: [f64; 4],
}

impl Spiral {
    /// The reference of (51).
    pub fn paper() -> Self {
        Spiral {
            radius_m: 20.0,
            rate_rad_s: 0.1,
            center_m: [0.0, 6.0],
            z0_m: -5.0,
            climb_m_s: -0.05,
            q_d: [0.9848, 0.1042, 0.0868, 0.1084],
        }
    }
}

/// A reference that cannot be tracked inside the plausible region (the message names the field).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{0}")]
pub struct ReferenceError(pub String);

/// The fastest desired speed a spiral may ask for (m/s): ten times any AUV's.
pub(crate) const MAX_REFERENCE_SPEED: f64 = 100.0;
/// The fastest turn rate of the circle (rad/s).
pub(crate) const MAX_REFERENCE_RATE: f64 = 100.0;

impl Spiral {
    /// Check that the spiral is finite, stays inside the region where a run is not declared
    /// diverged over `duration_s`, and asks for at most `MAX_REFERENCE_SPEED`.
    pub fn validate(&self, duration_s: f64) -> Result<(), ReferenceError> {
        self.check(duration_s).map_err(ReferenceError)
    }

    fn check(&self, duration_s: f64) -> Result<(), String> {
        let named = [
            ("radius_m", self.radius_m),
            ("rate_rad_s", self.rate_rad_s),
            ("center_m[0]", self.center_m[0]),
            ("center_m[1]", self.center_m[1]),
            ("z0_m", self.z0_m),
            ("climb_m_s", self.climb_m_s),
        ];
        if let Some((n, v)) = named.iter().find(|(_, v)| !v.is_finite()) {
            return Err(format!("reference.{n} = {v} must be finite"));
        }
        if !(self.radius_m >= 0.0) {
            return Err(format!("reference.radius_m = {} must be >= 0", num(self.radius_m)));
        }
        if !(self.rate_rad_s.abs() <= MAX_REFERENCE_RATE) {
            return Err(format!(
                "reference.rate_rad_s = {} must lie in [-{MAX_REFERENCE_RATE}, {MAX_REFERENCE_RATE}] rad/s",
                num(self.rate_rad_s)
            ));
        }
        let speed = (self.radius_m * self.rate_rad_s).hypot(self.climb_m_s);
        if !(speed <= MAX_REFERENCE_SPEED) {
            return Err(format!(
                "reference: radius_m * rate_rad_s = {} m/s and climb_m_s = {} m/s ask for {speed:.4e} m/s; at most {MAX_REFERENCE_SPEED} m/s",
                num(self.radius_m * self.rate_rad_s),
                num(self.climb_m_s)
            ));
        }
        let reach =
            self.center_m[0].hypot(self.center_m[1]) + self.radius_m + self.z0_m.abs() + self.climb_m_s.abs() * duration_s;
        if !(reach <= 0.5 * crate::model::plant::MAX_POSITION_M) {
            return Err(format!(
                "reference: centre, radius, z0_m and climb over {duration_s} s reach {reach:.4e} m from the origin; at most {:e} m (half the divergence bound)",
                0.5 * crate::model::plant::MAX_POSITION_M
            ));
        }
        Ok(())
    }
}

impl Reference for Spiral {
    #[inline]
    fn at(&self, t: f64) -> RefSample {
        let (a, rr) = (self.rate_rad_s, self.radius_m);
        let (s, c) = (a * t).sin_cos();
        RefSample {
            r_d: Vector3::new(self.center_m[0] + rr * s, self.center_m[1] + rr * c, self.z0_m + self.climb_m_s * t),
            r_d_dot: Vector3::new(rr * a * c, -rr * a * s, self.climb_m_s),
            r_d_ddot: Vector3::new(-rr * a * a * s, -rr * a * a * c, 0.0),
            q_d: Quat::from_wxyz(self.q_d).normalized(),
            w_dd: Vector3::zeros(),
            w_dd_dot: Vector3::zeros(),
        }
    }
}

/// The body-frame desired quantities and errors that depend on the measured attitude and rate;
/// generic over the number type ([`Real`]: one run, or one per lane of a sweep, which share the
/// reference sample).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Desired<T: nalgebra::Scalar = f64> {
    /// `R(q)` of the measured attitude.
    pub rot: Matrix3<T>,
    /// Attitude error `e_q = q_d_bar (x) q` (28).
    pub e_q: Quat<T>,
    /// `v_d = R^T(q) r_d_dot` (26), m/s, B frame.
    pub v_d: Vector3<T>,
    /// `omega_d = R^T(e_q) w_dd` (26), rad/s, B frame.
    pub omega_d: Vector3<T>,
    /// `omega_d_dot` (31), rad/s^2, B frame.
    pub omega_d_dot: Vector3<T>,
    /// `z_2d = R M1 v_d` (32), N s, I frame.
    pub z2d: Vector3<T>,
    /// `z_2d_dot` (N), I frame.
    pub z2d_dot: Vector3<T>,
}

/// The attitude error and desired body velocities of (26), (28) — the part of [`Desired`] the
/// log needs.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Tracking<T: nalgebra::Scalar = f64> {
    /// `e_q = q_d_bar (x) q` (28).
    pub e_q: Quat<T>,
    /// `v_d = R^T(q) r_d_dot` (26), m/s, B frame.
    pub v_d: Vector3<T>,
    /// `omega_d = R^T(e_q) w_dd` (26), rad/s, B frame.
    pub omega_d: Vector3<T>,
    /// `omega_d_dot` (31), rad/s^2, B frame.
    pub omega_d_dot: Vector3<T>,
}

impl<T: Real> Tracking<T> {
    /// With the measured attitude `q` (rotation `rot = R(q)`) and rate `w`.
    #[inline(always)]
    pub fn new(rs: &RefSample, q: &Quat<T>, rot: &Matrix3<T>, w: &Vector3<T>) -> Self {
        let e_q = Quat::<T>::splat(&rs.q_d).conj().mul(q);
        let (omega_d, omega_d_dot) = if rs.w_dd == Vector3::zeros() && rs.w_dd_dot == Vector3::zeros() {
            (Vector3::zeros(), Vector3::zeros())
        } else {
            let re_t = e_q.rot().transpose();
            let omega_d = mv(&re_t, &splat3(&rs.w_dd));
            let e_w = w - omega_d;
            (omega_d, mv(&re_t, &splat3(&rs.w_dd_dot)) - cross(&e_w, &omega_d))
        };
        Tracking { e_q, v_d: mtv(rot, &splat3(&rs.r_d_dot)), omega_d, omega_d_dot }
    }
}

impl<T: Real> Desired<T> {
    /// Evaluate with the measured attitude `q` and angular rate `w` and the nominal `diag(M1)`.
    #[inline(always)]
    pub fn new(rs: &RefSample, m1: &Vector3<T>, q: &Quat<T>, w: &Vector3<T>) -> Self {
        let rot = q.rot();
        let rt = rot.transpose();
        let Tracking { e_q, v_d, omega_d, omega_d_dot } = Tracking::new(rs, q, &rot, w);
        let m1vd = m1.component_mul(&v_d);
        let z2d = mv(&rot, &m1vd);
        // [S(w) M1 - M1 S(w)] v_d = w x (M1 v_d) - M1 (w x v_d)
        let z2d_dot =
            mv(&rot, &(cross(w, &m1vd) - m1.component_mul(&cross(w, &v_d)) + m1.component_mul(&mv(&rt, &splat3(&rs.r_d_ddot)))));
        Desired { rot, e_q, v_d, omega_d, omega_d_dot, z2d, z2d_dot }
    }
}

/// The desired motion at one instant as the control loop sees it: the reference sample and the
/// quantities derived from it with the measured attitude and rate. The loop computes it once per
/// evaluation and hands it to the scheme and the log.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Target<T: nalgebra::Scalar = f64> {
    /// The instant `t` (s) it is evaluated at.
    pub t: f64,
    /// The reference at `t`.
    pub rs: RefSample,
    /// Derived with the measured `q`, `omega` and the nominal `M1`.
    pub des: Desired<T>,
}

impl<T: Real> Target<T> {
    /// Evaluate `reference` at `t` with the measured `q`, `w` and the nominal `diag(M1)`.
    #[inline(always)]
    pub fn new(reference: &dyn Reference, t: f64, m1: &Vector3<T>, q: &Quat<T>, w: &Vector3<T>) -> Self {
        let rs = reference.at(t);
        Target { t, rs, des: Desired::new(&rs, m1, q, w) }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn spiral_derivatives_match_finite_differences() {
        let s = Spiral::paper();
        let (t, h) = (3.7, 1e-5);
        let d = (s.at(t + h).r_d - s.at(t - h).r_d) / (2.0 * h);
        assert_relative_eq!(d, s.at(t).r_d_dot, epsilon = 1e-8);
        let dd = (s.at(t + h).r_d_dot - s.at(t - h).r_d_dot) / (2.0 * h);
        assert_relative_eq!(dd, s.at(t).r_d_ddot, epsilon = 1e-8);
        assert_relative_eq!(s.at(0.0).r_d, Vector3::new(0.0, 26.0, -5.0));
    }
}
