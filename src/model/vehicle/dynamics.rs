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
//!
//! Written once for any number type ([`Real`]): one vehicle (`f64`) or one per lane of a sweep.

use nalgebra::Vector3;

use super::params::VehicleParams;
use crate::base::math::Quat;
use crate::base::real::{Real, abs3, cross};
use crate::base::wrench::Wrench;

/// The model's generalized forces on the right-hand side of (24)-(25), B frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ForceTerms<T: nalgebra::Scalar = f64> {
    /// `-C(nu) nu` (21).
    pub coriolis: Wrench<T>,
    /// `-D(nu) nu` (18).
    pub damping: Wrench<T>,
    /// `-g(q)` (19).
    pub restoring: Wrench<T>,
}

impl<T: Real> ForceTerms<T> {
    /// Evaluate every model term at `(q, v, omega)`.
    #[inline(always)]
    pub fn at(p: &VehicleParams<T>, q: &Quat<T>, v: &Vector3<T>, w: &Vector3<T>) -> Self {
        ForceTerms { coriolis: -coriolis(p, v, w), damping: -damping(p, v, w), restoring: -restoring(p, q) }
    }

    /// `coriolis + damping + restoring`.
    #[inline(always)]
    pub fn total(&self) -> Wrench<T> {
        self.coriolis + self.damping + self.restoring
    }
}

/// `C(nu) nu` of (21): `[C1(v) omega; C1(v) v + C2(omega) omega]`
/// `= [-(M1 v) x omega; -(M1 v) x v - (M2 omega) x omega]`.
#[inline(always)]
pub fn coriolis<T: Real>(p: &VehicleParams<T>, v: &Vector3<T>, w: &Vector3<T>) -> Wrench<T> {
    coriolis_of(&p.m1, &p.m2, v, w)
}

/// `C(nu) nu` of (17)/(21) for any diagonal inertia `diag(m1, m2)` (the lumped `M`, the rigid
/// body's `M_RB` or the added mass `M_A`: (17) is linear in `M`).
#[inline(always)]
pub fn coriolis_of<T: Real>(m1: &Vector3<T>, m2: &Vector3<T>, v: &Vector3<T>, w: &Vector3<T>) -> Wrench<T> {
    let m1v = m1.component_mul(v);
    let m2w = m2.component_mul(w);
    Wrench { force: -cross(&m1v, w), moment: -cross(&m1v, v) - cross(&m2w, w) }
}

/// `D(nu) nu` of (18): `diag(d_lin + d_quad |nu|) nu`.
#[inline(always)]
pub fn damping<T: Real>(p: &VehicleParams<T>, v: &Vector3<T>, w: &Vector3<T>) -> Wrench<T> {
    let d1 = p.d1_lin + p.d1_quad.component_mul(&abs3(v));
    let d2 = p.d2_lin + p.d2_quad.component_mul(&abs3(w));
    Wrench { force: d1.component_mul(v), moment: d2.component_mul(w) }
}

/// The weight as a body-frame wrench about the B origin: `[f_G; r_G x f_G]`, `f_G = R^T [0 0 W]^T`.
#[inline(always)]
pub fn gravity_wrench<T: Real>(p: &VehicleParams<T>, q: &Quat<T>) -> Wrench<T> {
    let f_g = q.down() * p.weight;
    Wrench { force: f_g, moment: cross(&p.r_g, &f_g) }
}

/// The buoyancy as a body-frame wrench about the B origin: `[f_B; r_B x f_B]`, `f_B = -R^T [0 0 B]^T`.
#[inline(always)]
pub fn buoyancy_wrench<T: Real>(p: &VehicleParams<T>, q: &Quat<T>) -> Wrench<T> {
    let f_b = -q.down() * p.buoyancy;
    Wrench { force: f_b, moment: cross(&p.r_b, &f_b) }
}

/// `g(q)` of (19), in Fossen's form `-[f_G + f_B; r_G x f_G + r_B x f_B]` (NED, z down).
#[inline(always)]
pub fn restoring<T: Real>(p: &VehicleParams<T>, q: &Quat<T>) -> Wrench<T> {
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
#[inline(always)]
pub fn accelerations<T: Real>(
    p: &VehicleParams<T>,
    q: &Quat<T>,
    v: &Vector3<T>,
    w: &Vector3<T>,
    tau: &Wrench<T>,
) -> (Vector3<T>, Vector3<T>) {
    let f = ForceTerms::at(p, q, v, w).total() + *tau;
    (f.force.component_div(&p.m1), f.moment.component_div(&p.m2))
}

/// Kinetic energy `1/2 nu^T M nu` (J).
pub fn kinetic_energy(p: &VehicleParams, v: &Vector3<f64>, w: &Vector3<f64>) -> f64 {
    0.5 * (v.dot(&p.m1.component_mul(v)) + w.dot(&p.m2.component_mul(w)))
}
