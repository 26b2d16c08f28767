//! The Fossen terms of the 6-DOF model (15)-(25) with the diagonal inertia (20):
//!
//! ```text
//!   M1 v_dot     = (M1 v) x omega                  - D1(v) v     - g1(q) + tau1 + tau_d1   (24)
//!   M2 omega_dot = (M1 v) x v + (M2 omega) x omega - D2(omega) w - g2(q) + tau2 + tau_d2   (25)
//! ```
//!
//! `C(nu) nu` of (21) is `[-(M1 v) x omega; -(M1 v) x v - (M2 omega) x omega]` (with
//! `C1(v) = -S(M1 v)`, `C2(omega) = -S(M2 omega)`); `D(nu) nu` is (18); `g(q)` is (19), which equals
//! Fossen's restoring vector `g = -[f_G + f_B; r_G x f_G + r_B x f_B]`, `f_G = R^T [0 0 W]^T`,
//! `f_B = -R^T [0 0 B]^T` in the NED inertial frame.
//!
//! All functions take the B-frame velocities `v` (m/s), `omega` (rad/s) and return B-frame
//! generalized forces (N, N m). [`ForceTerms`] holds them with the sign they have on the right-hand
//! side of (24)-(25), so that `M nu_dot = coriolis + damping + restoring + tau + tau_d`.

use nalgebra::Vector3;

use super::params::VehicleParams;
use crate::base::math::Quat;
use crate::base::wrench::Wrench;

/// The model's generalized forces on the right-hand side of (24)-(25), B frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ForceTerms {
    /// `-C(nu) nu` (21).
    pub coriolis: Wrench,
    /// `-D(nu) nu` (18).
    pub damping: Wrench,
    /// `-g(q)` (19).
    pub restoring: Wrench,
}

impl ForceTerms {
    /// Evaluate every model term at `(q, v, omega)`.
    #[inline]
    pub fn at(p: &VehicleParams, q: &Quat, v: &Vector3<f64>, w: &Vector3<f64>) -> Self {
        ForceTerms { coriolis: -coriolis(p, v, w), damping: -damping(p, v, w), restoring: -restoring(p, q) }
    }

    /// `coriolis + damping + restoring`.
    #[inline]
    pub fn total(&self) -> Wrench {
        self.coriolis + self.damping + self.restoring
    }
}

/// `C(nu) nu` of (21): `[C1(v) omega; C1(v) v + C2(omega) omega]`
/// `= [-(M1 v) x omega; -(M1 v) x v - (M2 omega) x omega]`.
#[inline]
pub fn coriolis(p: &VehicleParams, v: &Vector3<f64>, w: &Vector3<f64>) -> Wrench {
    coriolis_of(&p.m1, &p.m2, v, w)
}

/// `C(nu) nu` of (17)/(21) for any diagonal inertia `diag(m1, m2)` (the lumped `M`, the rigid
/// body's `M_RB` or the added mass `M_A`: (17) is linear in `M`).
#[inline]
pub fn coriolis_of(m1: &Vector3<f64>, m2: &Vector3<f64>, v: &Vector3<f64>, w: &Vector3<f64>) -> Wrench {
    let m1v = m1.component_mul(v);
    let m2w = m2.component_mul(w);
    Wrench { force: -m1v.cross(w), moment: -m1v.cross(v) - m2w.cross(w) }
}

/// `D(nu) nu` of (18): `diag(d_lin + d_quad |nu|) nu`.
#[inline]
pub fn damping(p: &VehicleParams, v: &Vector3<f64>, w: &Vector3<f64>) -> Wrench {
    let d1 = p.d1_lin + p.d1_quad.component_mul(&v.abs());
    let d2 = p.d2_lin + p.d2_quad.component_mul(&w.abs());
    Wrench { force: d1.component_mul(v), moment: d2.component_mul(w) }
}

/// `R^T e3`: the inertial "down" axis (NED) seen in the body frame (third row of `R(q)`).
#[inline]
fn down(q: &Quat) -> Vector3<f64> {
    let (w, x, y, z) = (q.eta, q.eps.x, q.eps.y, q.eps.z);
    Vector3::new(2.0 * (x * z - w * y), 2.0 * (y * z + w * x), 1.0 - 2.0 * (x * x + y * y))
}

/// The weight as a body-frame wrench about the B origin: `[f_G; r_G x f_G]`, `f_G = R^T [0 0 W]^T`.
#[inline]
pub fn gravity_wrench(p: &VehicleParams, q: &Quat) -> Wrench {
    let f_g = down(q) * p.weight;
    Wrench { force: f_g, moment: p.r_g.cross(&f_g) }
}

/// The buoyancy as a body-frame wrench about the B origin: `[f_B; r_B x f_B]`, `f_B = -R^T [0 0 B]^T`.
#[inline]
pub fn buoyancy_wrench(p: &VehicleParams, q: &Quat) -> Wrench {
    let f_b = -down(q) * p.buoyancy;
    Wrench { force: f_b, moment: p.r_b.cross(&f_b) }
}

/// `g(q)` of (19), in Fossen's form `-[f_G + f_B; r_G x f_G + r_B x f_B]` (NED, z down).
#[inline]
pub fn restoring(p: &VehicleParams, q: &Quat) -> Wrench {
    -(gravity_wrench(p, q) + buoyancy_wrench(p, q))
}

/// `g(q)` exactly as printed in (19), for checking [`restoring`] against the paper.
pub fn restoring_eq19(p: &VehicleParams, q: &Quat) -> Wrench {
    let (eta, e1, e2, e3) = (q.eta, q.eps.x, q.eps.y, q.eps.z);
    let (w, b) = (p.weight, p.buoyancy);
    let (xg, yg, zg) = (p.r_g.x, p.r_g.y, p.r_g.z);
    let (xb, yb, zb) = (p.r_b.x, p.r_b.y, p.r_b.z);
    let a = 2.0 * (eta * e2 - e1 * e3);
    let c = 2.0 * (eta * e1 + e2 * e3);
    let d = -eta * eta + e1 * e1 + e2 * e2 - e3 * e3;
    Wrench {
        force: Vector3::new(a * (w - b), -c * (w - b), d * (w - b)),
        moment: Vector3::new(
            d * (yg * w - yb * b) + c * (zg * w - zb * b),
            -d * (xg * w - xb * b) + a * (zg * w - zb * b),
            -c * (xg * w - xb * b) - a * (yg * w - yb * b),
        ),
    }
}

/// `(v_dot, omega_dot)` of (24)-(25) for the total external wrench `tau + tau_d`.
#[inline]
pub fn accelerations(
    p: &VehicleParams,
    q: &Quat,
    v: &Vector3<f64>,
    w: &Vector3<f64>,
    tau: &Wrench,
) -> (Vector3<f64>, Vector3<f64>) {
    let f = ForceTerms::at(p, q, v, w).total() + *tau;
    (f.force.component_div(&p.m1), f.moment.component_div(&p.m2))
}

/// Kinetic energy `1/2 nu^T M nu` (J).
pub fn kinetic_energy(p: &VehicleParams, v: &Vector3<f64>, w: &Vector3<f64>) -> f64 {
    0.5 * (v.dot(&p.m1.component_mul(v)) + w.dot(&p.m2.component_mul(w)))
}
