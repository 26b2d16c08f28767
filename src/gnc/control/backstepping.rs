//! The observer-backstepping baseline of Remark 2, (48)-(49) (the paper's reference \[15\]), as
//! reconstructed in `docs/paper-corrections.md`, with Table II's gains.
//!
//! **Translation** (48), with `e = z^1 - r_d` (the observer's position estimate) and
//! `x2 = R M1^-1 R^T z^2 = R v^`:
//! ```text
//!   mu1 = e + K1 int(e)
//!   mu2 = (E1 + F1) mu1 - r_d_dot + K1 e + x2
//!   Lambda1 = R S(w) M1^-1 R^T z^2 + R M1^-1 S^T(w) R^T z^2
//!           + R M1^-1 [-D1(v^) v^ - g1(q) + M1^-1 R^T K4 z~1]
//!           + (E1 + F1) [-(E1 + F1) mu1 + mu2] - r_d_ddot + K1 [x2 - r_d_dot]
//!   tau1 = -M1 R^T [Lambda1 + (E2 + F2) mu2 + mu1]
//! ```
//! Choices the printed text leaves open, made here: `mu2` uses `z^2` (the printed `z^1` has the
//! wrong units); the `K4` term of `Lambda1` uses `z~1 = r - z^1` (the printed `z^1` would make the
//! measurement unused); the terms `K3 z~1` of `mu1_dot` are left out of `Lambda1`, as printed,
//! and dominated by the damping gains; `F1`, `F2` are constant (Table II gives numbers).
//!
//! **Rotation** (49) in 4-D quaternion coordinates, with `J = 1/2 U(q)` (so that `q_dot = J w`),
//! `J_dot w = 1/2 U(q_dot) w`, and `J^+ = (J^T J)^-1 J^T = 2 U^T(q)`:
//! ```text
//!   mu3 = q - q_d + K2 int(q - q_d)
//!   mu4 = E3 mu3 + K2 (q - q_d) - q_d_dot + J w
//!   Lambda2 = J_dot w + J M2^-1 [(M2 w) x w - D2(w) w - g2(q)] + E3 (-E3 mu3 + mu4)
//!           - q_d_ddot + K2 (J w - q_d_dot)
//!   tau2 = -M2 J^+ (Lambda2 + E4 mu4 + mu3) - (M1 v^) x v^
//! ```
//! (the printed `U^T(q)` and `U(q) w` are taken with the factor 1/2 of (10), `J^+` rather than
//! `J^T`, and the printed `E3 z3` is `E3 mu3`). This law regulates `q` to `q_d` itself, not to the
//! set `{+q_d, -q_d}`: from Sec. V's `q(0)` it unwinds the long way round, to `e_eta = +1`.
//! No anti-windup is applied to the integrals (the text has none).

use nalgebra::{Matrix3, Matrix4x3, Vector3, Vector4};
use serde::{Deserialize, Serialize};

use super::gains::GainError;
use super::gains::check_positive;
use crate::base::math::{Quat, skew};
use crate::base::real::{Real, splat3};
use crate::gnc::reference::RefSample;
use crate::gnc::sensing::OutputMeasurement;
use crate::model::vehicle::{VehicleParams, damping, restoring};

/// Table II: diagonals of the gain matrices of (48)-(50).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BacksteppingGains {
    /// `diag(K1)` (1/s): position-error integral weight.
    #[serde(deserialize_with = "crate::io::input::arrays::exact")]
    pub k1: [f64; 3],
    /// `diag(E1)` (1/s).
    #[serde(deserialize_with = "crate::io::input::arrays::exact")]
    pub e1: [f64; 3],
    /// `diag(F1)` (1/s): nonlinear-damping part of the first step.
    #[serde(deserialize_with = "crate::io::input::arrays::exact")]
    pub f1: [f64; 3],
    /// `diag(E2)` (1/s).
    #[serde(deserialize_with = "crate::io::input::arrays::exact")]
    pub e2: [f64; 3],
    /// `diag(F2)` (1/s).
    #[serde(deserialize_with = "crate::io::input::arrays::exact")]
    pub f2: [f64; 3],
    /// `diag(K2)` (1/s): attitude-error integral weight (4-D).
    #[serde(deserialize_with = "crate::io::input::arrays::exact")]
    pub k2: [f64; 4],
    /// `diag(E3)` (1/s).
    #[serde(deserialize_with = "crate::io::input::arrays::exact")]
    pub e3: [f64; 4],
    /// `diag(E4)` (1/s).
    #[serde(deserialize_with = "crate::io::input::arrays::exact")]
    pub e4: [f64; 4],
    /// `diag(K3)` (1/s): observer position injection.
    #[serde(deserialize_with = "crate::io::input::arrays::exact")]
    pub k3: [f64; 3],
    /// `diag(K4)` (1/s^2 scaled by M1): observer momentum injection.
    #[serde(deserialize_with = "crate::io::input::arrays::exact")]
    pub k4: [f64; 3],
}

impl BacksteppingGains {
    /// Table II of the paper.
    pub(crate) fn table2() -> Self {
        BacksteppingGains {
            k1: [1.0; 3],
            e1: [0.02; 3],
            f1: [0.02; 3],
            e2: [0.2; 3],
            f2: [151.6; 3],
            k2: [1.0; 4],
            e3: [0.4; 4],
            e4: [1.6; 4],
            k3: [5.0; 3],
            k4: [1.0; 3],
        }
    }

    /// All gains must be positive (strictly positive diagonal matrices, Remark 2).
    pub fn validate(&self) -> Result<(), GainError> {
        let names = ["K1", "E1", "F1", "E2", "F2", "K3", "K4"];
        for (n, v) in names.iter().zip([&self.k1, &self.e1, &self.f1, &self.e2, &self.f2, &self.k3, &self.k4]) {
            for x in v {
                check_positive(n, *x)?;
            }
        }
        for (n, v) in ["K2", "E3", "E4"].iter().zip([&self.k2, &self.e3, &self.e4]) {
            for x in v {
                check_positive(n, *x)?;
            }
        }
        Ok(())
    }
}

fn v3(a: &[f64; 3]) -> Vector3<f64> {
    Vector3::new(a[0], a[1], a[2])
}

fn v4(a: &[f64; 4]) -> Vector4<f64> {
    Vector4::new(a[0], a[1], a[2], a[3])
}

/// `q_d_dot = 1/2 U(q_d) w_dd` and `q_d_ddot = 1/2 U(q_d_dot) w_dd + 1/2 U(q_d) w_dd_dot`.
pub(crate) fn desired_quaternion_rates(rs: &RefSample) -> (Vector4<f64>, Vector4<f64>) {
    let qd_dot = rs.q_d.rate(&rs.w_dd);
    let qd_ddot = qd_dot.rate(&rs.w_dd).add_scaled(&rs.q_d.rate(&rs.w_dd_dot), 1.0);
    (qd_dot.as_vector4(), qd_ddot.as_vector4())
}

/// (48) and (49) with their constant gains and the nominal model; generic over the number type
/// ([`Real`]: one run, or one per lane of a sweep with the same gains and nominal model).
#[derive(Clone, Debug)]
pub struct Backstepping<T: nalgebra::Scalar = f64> {
    nominal: VehicleParams<T>,
    k1: Vector3<T>,
    e1f1: Vector3<T>,
    e2f2: Vector3<T>,
    k2: Vector4<T>,
    e3: Vector4<T>,
    e4: Vector4<T>,
}

/// The integral states the laws need.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Integrals<T: nalgebra::Scalar = f64> {
    /// `int(z^1 - r_d)` (m s).
    pub e: Vector3<T>,
    /// `int(q - q_d)` (s).
    pub q: Vector4<T>,
}

impl Backstepping {
    /// From validated gains and the nominal parameters.
    pub fn new(g: &BacksteppingGains, nominal: &VehicleParams) -> Self {
        Backstepping {
            nominal: nominal.clone(),
            k1: v3(&g.k1),
            e1f1: v3(&g.e1) + v3(&g.f1),
            e2f2: v3(&g.e2) + v3(&g.f2),
            k2: v4(&g.k2),
            e3: v4(&g.e3),
            e4: v4(&g.e4),
        }
    }
}

impl<T: Real> Integrals<T> {
    /// Zero: where the integrals start.
    pub fn zero() -> Self {
        Integrals { e: Vector3::zeros(), q: Vector4::zeros() }
    }

    /// `d/dt int(z^1 - r_d) = z^1 - r_d`, `d/dt int(q - q_d) = q - q_d`.
    #[inline(always)]
    pub fn rate(rs: &RefSample, z1: &Vector3<T>, q: &Quat<T>) -> Self {
        Integrals { e: z1 - splat3(&rs.r_d), q: q.as_vector4() - Quat::<T>::splat(&rs.q_d).as_vector4() }
    }
}

impl<T: Real> Backstepping<T> {
    /// `b` in every lane.
    pub fn in_lanes(b: &Backstepping) -> Self {
        let s4 = |v: &Vector4<f64>| v.map(T::splat);
        Backstepping {
            nominal: VehicleParams::splat(&b.nominal),
            k1: splat3(&b.k1),
            e1f1: splat3(&b.e1f1),
            e2f2: splat3(&b.e2f2),
            k2: s4(&b.k2),
            e3: s4(&b.e3),
            e4: s4(&b.e4),
        }
    }

    /// `tau1` of (48) from the measured `q`, `w` (`rot = R(q)`), the observer's `z^1`, `z^2`,
    /// the body-frame injection `M1^-1 R^T` of its `z^2_dot` (for (50): `M1^-1 R^T K4 z~1`) and
    /// the integral of `e`. With another observer its own injection takes the place of (50)'s
    /// in `Lambda1` (the derivative of the estimate the law differentiates).
    // always inlined: out of line, the lanes' copy would be compiled for the baseline, not for
    // the SIMD level of the loop that calls it
    #[inline(always)]
    #[allow(clippy::too_many_arguments)]
    pub fn tau1(
        &self,
        rs: &RefSample,
        q: &Quat<T>,
        w: &Vector3<T>,
        rot: &Matrix3<T>,
        z1: &Vector3<T>,
        z2: &Vector3<T>,
        injection: &Vector3<T>,
        int_e: &Vector3<T>,
    ) -> Vector3<T> {
        let p = &self.nominal;
        let m1 = &p.m1;
        let rot = *rot;
        let rt = rot.transpose();
        let rmr = |a: &Vector3<T>| rot * (rt * a).component_div(m1);
        let (r_d, r_d_dot, r_d_ddot) = (splat3::<T>(&rs.r_d), splat3::<T>(&rs.r_d_dot), splat3::<T>(&rs.r_d_ddot));
        let e = z1 - r_d;
        let x2 = rmr(z2);
        let v_hat = (rt * z2).component_div(m1);
        let mu1 = e + self.k1.component_mul(int_e);
        let mu2 = self.e1f1.component_mul(&mu1) - r_d_dot + self.k1.component_mul(&e) + x2;
        let sw = skew(w);
        let rtz2 = rt * z2;
        let force = -damping(p, &v_hat, &Vector3::zeros()).force - restoring(p, q).force + injection;
        let lambda1 = rot * sw * rtz2.component_div(m1)
            + rot * (sw.transpose() * rtz2).component_div(m1)
            + rot * force.component_div(m1)
            + self.e1f1.component_mul(&(mu2 - self.e1f1.component_mul(&mu1)))
            - r_d_ddot
            + self.k1.component_mul(&(x2 - r_d_dot));
        -m1.component_mul(&(rt * (lambda1 + self.e2f2.component_mul(&mu2) + mu1)))
    }

    /// `tau2` of (49) from the measured `q`, `w`, the estimate `v^` and the integral of `q - q_d`.
    #[inline(always)] // as `tau1`
    pub fn tau2(&self, rs: &RefSample, q: &Quat<T>, w: &Vector3<T>, v_hat: &Vector3<T>, int_q: &Vector4<T>) -> Vector3<T> {
        let p = &self.nominal;
        let (qd_dot, qd_ddot) = desired_quaternion_rates(rs);
        let (qd_dot, qd_ddot) = (qd_dot.map(T::splat), qd_ddot.map(T::splat));
        let dq = q.as_vector4() - Quat::<T>::splat(&rs.q_d).as_vector4();
        let j: Matrix4x3<T> = q.u_mat() * T::splat(0.5);
        let q_dot = q.rate(w);
        let jdot_w = (q_dot.u_mat() * T::splat(0.5)) * w;
        let jw = j * w;
        let mu3 = dq + self.k2.component_mul(int_q);
        let mu4 = self.e3.component_mul(&mu3) + self.k2.component_mul(&dq) - qd_dot + jw;
        let m2w = p.m2.component_mul(w);
        let rot_terms = (m2w.cross(w) - damping(p, &Vector3::zeros(), w).moment - restoring(p, q).moment).component_div(&p.m2);
        let lambda2 = jdot_w + j * rot_terms + self.e3.component_mul(&(mu4 - self.e3.component_mul(&mu3))) - qd_ddot
            + self.k2.component_mul(&(jw - qd_dot));
        let j_pinv = q.u_mat().transpose() * T::splat(2.0);
        let m1v = p.m1.component_mul(v_hat);
        -p.m2.component_mul(&(j_pinv * (lambda2 + self.e4.component_mul(&mu4) + mu3))) - m1v.cross(v_hat)
    }
}

impl<T: Real> crate::base::integrate::OdeState for Integrals<T> {
    #[inline(always)]
    fn add_scaled(&self, k: &Self, h: f64) -> Self {
        let h = T::splat(h);
        Integrals { e: self.e + k.e * h, q: self.q + k.q * h }
    }
}

impl super::controller::Controller for Backstepping {
    type State = Integrals;

    /// The integrals start at zero.
    fn init(&mut self, _: &crate::gnc::reference::Target) -> Integrals {
        Integrals::zero()
    }

    #[inline]
    fn command<O: crate::gnc::observer::Observer>(
        &self,
        y: &OutputMeasurement,
        seen: &crate::gnc::observer::Seen<'_, O>,
        xc: &Integrals,
        target: &crate::gnc::reference::Target,
    ) -> crate::base::wrench::Wrench {
        let (z1, v_hat) = seen.estimate();
        let f = self.tau1(&target.rs, &y.q, &y.w, seen.rot, &z1, &seen.z2(), &seen.injection(), &xc.e);
        let m = self.tau2(&target.rs, &y.q, &y.w, &v_hat, &xc.q);
        crate::base::wrench::Wrench::new(f, m)
    }

    /// `d/dt int(z^1 - r_d) = z^1 - r_d`, `d/dt int(q - q_d) = q - q_d`.
    #[inline]
    fn rate<O: crate::gnc::observer::Observer>(
        &self,
        y: &OutputMeasurement,
        seen: &crate::gnc::observer::Seen<'_, O>,
        _: &Integrals,
        target: &crate::gnc::reference::Target,
    ) -> Integrals {
        let (z1, _) = seen.estimate();
        Integrals::rate(&target.rs, &z1, &y.q)
    }
}
