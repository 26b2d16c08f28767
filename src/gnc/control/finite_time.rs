//! The finite-time control laws of Sec. IV-A and IV-C, with the corrections of `docs/paper-corrections.md`.
//!
//! **Translation**, state feedback (35) and output feedback (46) (the latter is (35) evaluated at
//! the observer's `z^1, z^2`, i.e. at `r^, v^`). With `z1 = r`, `z2 = R M1 v` (32),
//! `e_z1 = z1 - r_d`, `e_z2 = z2 - z_2d`, `beta2 = R M1^-1 R^T e_z2 = R v - r_d_dot` (36),
//! `phi = sig^(1/p1)(beta2) + k1^(1/p1) e_z1`:
//! ```text
//! tau1 = -k2 M1 R^T sig^(2p1-1)(phi) - M1 [S(w) M1^-1 R^T - M1^-1 S(w) R^T] e_z2
//!        + D1(v) v + g1(q) + R^T z_2d_dot                                                (35)
//! ```
//! (the printed `R^T z^_2d` of (46) is `R^T z_2d_dot`, as in (35), (38), (D.3)). With the exact
//! model and true velocity this gives `d/dt beta2 = -k2 sig^(2p1-1)(phi)` (A.15).
//!
//! **Rotation**, (39) and (47) (which uses `v^` in the Coriolis term). With
//! `xi = sig^(1/p2)(e_w) + s k3^(1/p2) e_eps`, `s = sgn(e_eta(0))` frozen at t = 0:
//! ```text
//! tau2 = -k4 M2 sig^(2p2-1)(xi) + C1(v) v + C2(w) w + D2(w) w + g2(q) + M2 omega_d_dot    (39)
//! ```
//! with `C1(v) v = -(M1 v) x v`, `C2(w) w = -(M2 w) x w`. With the exact model, (B.19) holds:
//! `d/dt e_w = -k4 sig^(2p2-1)(xi)`.
//!
//! Frames: `r`, `r_d`, `z1`, `z2` inertial (NED); `v`, `w`, `tau` body. Units SI.

//!
//! Written once for any number type ([`Solve3`]): the single run calls it with `f64`, the sweep's
//! lanes with one run per lane ([`crate::sim::lanes`]); the implicit discretisation is the single
//! run's.

use nalgebra::{Matrix3, Vector3};

use super::gains::FiniteTimeGains;
use super::discrete::{Discretization, Feedback, Solve3};
use crate::base::math::Quat;
use crate::base::real::{cross, mv, splat3};
use crate::base::wrench::Wrench;
use crate::gnc::reference::{Desired, RefSample, Target};
use crate::model::vehicle::{ForceTerms, VehicleParams};

/// `tau1` of (35)/(46), with exponents and `k1^(1/p1)` precomputed; generic over the number type
/// ([`Solve3`]: one run, or one per lane of a sweep with the nominal model in every lane).
#[derive(Clone, Debug)]
pub struct FtTranslational<T: nalgebra::Scalar = f64> {
    nominal: VehicleParams<T>,
    /// The feedback per axis, (A.15): `k = k2`, `q = 2p1 - 1`, `1/p = 1/p1`, `c = k1^(1/p1)`,
    /// for both laws.
    fb: Feedback,
}

/// What (35) reads of the errors at one instant: `R^T`, `e_z1`, `beta2` (36),
/// `phi = sig^(1/p1)(beta2) + k1^(1/p1) e_z1` and the coupling term.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Tau1Errors<T: nalgebra::Scalar> {
    rt: Matrix3<T>,
    e_z1: Vector3<T>,
    beta2: Vector3<T>,
    phi: Vector3<T>,
    coupling: Vector3<T>,
}

impl FtTranslational {
    /// From validated gains and the nominal parameters.
    pub fn new(g: &FiniteTimeGains, nominal: &VehicleParams) -> Self {
        let p1 = g.p1.value();
        FtTranslational { nominal: nominal.clone(), fb: Feedback::new(g.k2, 2.0 * p1 - 1.0, 1.0 / p1, g.k1.powf(1.0 / p1)) }
    }

}

impl<T: Solve3> FtTranslational<T> {
    /// `tau1` (35) at position (estimate) `r`, body velocity (estimate) `v`, measured `q`, `w`;
    /// with `implicit = (h, warm)`, its implicit discretisation over the sample period `h`
    /// ([`super::discrete`]), started from the earlier samples' roots in `warm` (extrapolated).
    ///
    /// `model` holds the nominal model's terms at `(q, v, w)` ([`ForceTerms::at`]); `des` the
    /// desired motion derived from the reference sample `rs` with `des.rot = R(q)`.
    #[inline(always)]
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn eval(
        &self,
        rs: &RefSample,
        des: &Desired<T>,
        r: &Vector3<T>,
        v: &Vector3<T>,
        w: &Vector3<T>,
        model: &ForceTerms<T>,
        implicit: Option<(f64, &mut T::Warm)>,
    ) -> Vector3<T> {
        let e = self.errors(rs, des, r, v, w);
        let feedback = match implicit {
            None => self.explicit(&e),
            // the backward-Euler step of d/dt beta2 = -k2 sig^(2p1-1)(phi), d/dt e_z1 = beta2
            Some((h, warm)) => {
                let a = T::implicit_rate_v(&self.fb, &e.beta2, &e.e_z1, T::splat(1.0), h, warm);
                self.nominal.m1.component_mul(&mv(&e.rt, &a))
            }
        };
        self.assemble(&feedback, &e, model, des)
    }

    /// `f` in every lane.
    pub fn in_lanes(f: &FtTranslational) -> Self {
        FtTranslational { nominal: VehicleParams::splat(&f.nominal), fb: f.fb }
    }

    /// The errors of (35)-(36) at the position (estimate) `r`, velocity (estimate) `v` and the
    /// measured rate `w`, with `des.rot = R(q)`.
    #[inline(always)]
    pub(crate) fn errors(&self, rs: &RefSample, des: &Desired<T>, r: &Vector3<T>, v: &Vector3<T>, w: &Vector3<T>) -> Tau1Errors<T> {
        let m1 = &self.nominal.m1;
        let rot = des.rot;
        let rt = rot.transpose();
        let z2 = mv(&rot, &m1.component_mul(v));
        let e_z1 = r - splat3(&rs.r_d);
        let e_z2 = z2 - des.z2d;
        let rt_ez2 = mv(&rt, &e_z2);
        let beta2 = mv(&rot, &rt_ez2.component_div(m1));
        let phi = T::sig3(&beta2, self.fb.inv_p) + e_z1 * T::splat(self.fb.c);
        // M1 [S(w) M1^-1 R^T - M1^-1 S(w) R^T] e_z2 = M1 (w x M1^-1 R^T e_z2) - w x R^T e_z2
        let coupling = m1.component_mul(&cross(w, &rt_ez2.component_div(m1))) - cross(w, &rt_ez2);
        Tau1Errors { rt, e_z1, beta2, phi, coupling }
    }

    /// The continuous law's feedback `-k2 M1 R^T sig^(2p1-1)(phi)` (what the explicit sampled
    /// law commands).
    #[inline(always)]
    pub(crate) fn explicit(&self, e: &Tau1Errors<T>) -> Vector3<T> {
        self.nominal.m1.component_mul(&mv(&e.rt, &T::sig3(&e.phi, self.fb.q))) * T::splat(-self.fb.k)
    }

    /// `tau1` of (35) for the feedback term `feedback`.
    #[inline(always)]
    pub(crate) fn assemble(&self, feedback: &Vector3<T>, e: &Tau1Errors<T>, model: &ForceTerms<T>, des: &Desired<T>) -> Vector3<T> {
        // + D1(v) v + g1(q): the model terms enter with the opposite of their right-hand-side sign
        feedback - e.coupling - model.damping.force - model.restoring.force + mv(&e.rt, &des.z2d_dot)
    }
}

/// `tau2` of (39)/(47), with exponents and `k3^(1/p2)` precomputed; generic as [`FtTranslational`].
#[derive(Clone, Debug)]
pub struct FtRotational<T: nalgebra::Scalar = f64> {
    nominal: VehicleParams<T>,
    /// The feedback per axis, (B.19): `k = k4`, `q = 2p2 - 1`, `1/p = 1/p2`, `c = k3^(1/p2)`,
    /// for both laws.
    fb: Feedback,
}

impl FtRotational {
    /// From validated gains and the nominal parameters.
    pub fn new(g: &FiniteTimeGains, nominal: &VehicleParams) -> Self {
        let p2 = g.p2.value();
        FtRotational { nominal: nominal.clone(), fb: Feedback::new(g.k4, 2.0 * p2 - 1.0, 1.0 / p2, g.k3.powf(1.0 / p2)) }
    }
}

impl<T: Solve3> FtRotational<T> {
    /// `tau2` (39) with `s = sgn(e_eta(0))`, measured `q`, `w`, and the velocity `v` used in
    /// `C1(v) v` (true `v` in (39), the estimate `v^` in (47)).
    /// `model` holds the nominal model's terms at `(q, v, w)` ([`ForceTerms::at`]).
    /// With `implicit = (h, warm)`, its implicit discretisation ([`super::discrete`]).
    #[inline(always)]
    pub(crate) fn eval(
        &self,
        des: &Desired<T>,
        s: T,
        v: &Vector3<T>,
        w: &Vector3<T>,
        model: &ForceTerms<T>,
        implicit: Option<(f64, &mut T::Warm)>,
    ) -> Vector3<T> {
        let (e_w, xi) = self.errors(des, s, w);
        let feedback = match implicit {
            None => self.explicit(&xi),
            // the backward-Euler step of (B.19) with d/dt (s e_eps) = (s e_eta / 2) e_w
            Some((h, warm)) => {
                let m = (T::splat(0.5) * s * des.e_q.eta).max(T::zero());
                self.nominal.m2.component_mul(&T::implicit_rate_v(&self.fb, &e_w, &(des.e_q.eps * s), m, h, warm))
            }
        };
        self.assemble(&feedback, des, v, w, model)
    }

    /// `f` in every lane.
    pub fn in_lanes(f: &FtRotational) -> Self {
        FtRotational { nominal: VehicleParams::splat(&f.nominal), fb: f.fb }
    }

    /// `(e_w, xi)`: `e_w = w - omega_d` and `xi = sig^(1/p2)(e_w) + s k3^(1/p2) e_eps`.
    #[inline(always)]
    pub(crate) fn errors(&self, des: &Desired<T>, s: T, w: &Vector3<T>) -> (Vector3<T>, Vector3<T>) {
        let e_w = w - des.omega_d;
        (e_w, T::sig3(&e_w, self.fb.inv_p) + des.e_q.eps * (s * T::splat(self.fb.c)))
    }

    /// The continuous law's feedback `-k4 M2 sig^(2p2-1)(xi)`.
    #[inline(always)]
    pub(crate) fn explicit(&self, xi: &Vector3<T>) -> Vector3<T> {
        self.nominal.m2.component_mul(&T::sig3(xi, self.fb.q)) * T::splat(-self.fb.k)
    }

    /// `tau2` of (39) for the feedback term `feedback`, with the velocity `v` of `C1(v) v`.
    #[inline(always)]
    pub(crate) fn assemble(&self, feedback: &Vector3<T>, des: &Desired<T>, v: &Vector3<T>, w: &Vector3<T>, model: &ForceTerms<T>) -> Vector3<T> {
        let p = &self.nominal;
        let m1v = p.m1.component_mul(v);
        let m2w = p.m2.component_mul(w);
        feedback - cross(&m1v, v) - cross(&m2w, w) - model.damping.moment - model.restoring.moment + p.m2.component_mul(&des.omega_d_dot)
    }
}

/// The finite-time laws as one controller: (46), (47) fed by an observer's `r^`, `v^`, or (35),
/// (39) fed by the measured `r`, `v` ([`crate::gnc::observer::Measured`]). Its only state is
/// `s = sgn(e_eta(0))`, frozen at `t0`; sampled with the implicit discretisation, also the
/// last samples' roots of its two backward-Euler solves, from which the next ones start.
///
/// Generic over the number type: `FtLaws<F4>` ([`FtLaws::in_lanes`]) is the same laws in every
/// lane of a sweep, each lane with its own `s = sgn(e_eta(0))`.
#[derive(Clone, Debug)]
pub struct FtLaws<T: Solve3 = f64> {
    nominal: VehicleParams<T>,
    pub(crate) tau1: FtTranslational<T>,
    pub(crate) tau2: FtRotational<T>,
    s: f64,
    warm: [T::Warm; 2],
}

impl FtLaws {
    /// From validated gains and the nominal parameters.
    pub fn new(g: &FiniteTimeGains, nominal: &VehicleParams) -> Self {
        FtLaws { nominal: nominal.clone(), tau1: FtTranslational::new(g, nominal), tau2: FtRotational::new(g, nominal), s: 1.0, warm: Default::default() }
    }
}

impl<T: Solve3> FtLaws<T> {
    /// `laws` in every lane.
    pub fn in_lanes(laws: &FtLaws) -> Self {
        FtLaws {
            nominal: VehicleParams::splat(&laws.nominal),
            tau1: FtTranslational::in_lanes(&laws.tau1),
            tau2: FtRotational::in_lanes(&laws.tau2),
            s: laws.s,
            warm: Default::default(),
        }
    }

    /// `[tau1; tau2]` of (46), (47) with the continuous law's feedback (what the explicit
    /// sampled law commands) at the measured `q`, `w`, the estimate (or measurement) `r^`, `v^`,
    /// `target.des` derived at `q`, and `s = sgn(e_eta(0))` of each lane.
    #[inline(always)]
    pub(crate) fn explicit_wrench(&self, target: &Target<T>, s: T, q: &Quat<T>, w: &Vector3<T>, r_hat: &Vector3<T>, v_hat: &Vector3<T>) -> Wrench<T> {
        self.wrench(target, s, q, w, r_hat, v_hat, None)
    }

    /// [`FtLaws::explicit_wrench`] of the law sampled every `h` seconds with `discretization`:
    /// the implicit one solves from the earlier samples' roots (extrapolated), and keeps this sample's.
    #[inline(always)]
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn sampled_wrench(
        &mut self,
        target: &Target<T>,
        s: T,
        q: &Quat<T>,
        w: &Vector3<T>,
        r_hat: &Vector3<T>,
        v_hat: &Vector3<T>,
        h: f64,
        discretization: Discretization,
    ) -> Wrench<T> {
        if discretization == Discretization::Explicit {
            return self.explicit_wrench(target, s, q, w, r_hat, v_hat);
        }
        let mut warm = self.warm;
        let out = self.wrench(target, s, q, w, r_hat, v_hat, Some((h, &mut warm)));
        self.warm = warm;
        out
    }

    /// (46), (47) with the explicit feedback, or with `implicit = (h, warm)` the implicit one.
    #[inline(always)]
    #[allow(clippy::too_many_arguments)]
    fn wrench(
        &self,
        target: &Target<T>,
        s: T,
        q: &Quat<T>,
        w: &Vector3<T>,
        r_hat: &Vector3<T>,
        v_hat: &Vector3<T>,
        implicit: Option<(f64, &mut [T::Warm; 2])>,
    ) -> Wrench<T> {
        let model = ForceTerms::at(&self.nominal, q, v_hat, w);
        let (i1, i2) = match implicit {
            Some((h, [w1, w2])) => (Some((h, w1)), Some((h, w2))),
            None => (None, None),
        };
        let f = self.tau1.eval(&target.rs, &target.des, r_hat, v_hat, w, &model, i1);
        let m = self.tau2.eval(&target.des, s, v_hat, w, &model, i2);
        Wrench::new(f, m)
    }
}

impl super::controller::Controller for FtLaws {
    type State = ();

    fn init(&mut self, target0: &crate::gnc::reference::Target) {
        self.s = crate::base::math::sgn_nonzero(target0.des.e_q.eta);
        self.warm = Default::default();
    }

    #[inline]
    fn command<O: crate::gnc::observer::Observer>(
        &self,
        y: &crate::gnc::sensing::OutputMeasurement,
        seen: &crate::gnc::observer::Seen<'_, O>,
        _: &(),
        target: &crate::gnc::reference::Target,
    ) -> crate::base::wrench::Wrench {
        let (r_hat, v_hat) = seen.estimate();
        self.explicit_wrench(target, self.s, &y.q, &y.w, &r_hat, &v_hat)
    }

    /// Implicit: the backward-Euler discretisation of the feedback ([`super::discrete`]).
    #[inline]
    fn command_sampled<O: crate::gnc::observer::Observer>(
        &mut self,
        y: &crate::gnc::sensing::OutputMeasurement,
        seen: &crate::gnc::observer::Seen<'_, O>,
        _: &(),
        target: &crate::gnc::reference::Target,
        h: f64,
        d: Discretization,
    ) -> crate::base::wrench::Wrench {
        let (r_hat, v_hat) = seen.estimate();
        let s = self.s;
        self.sampled_wrench(target, s, &y.q, &y.w, &r_hat, &v_hat, h, d)
    }

    #[inline]
    fn rate<O: crate::gnc::observer::Observer>(
        &self,
        _: &crate::gnc::sensing::OutputMeasurement,
        _: &crate::gnc::observer::Seen<'_, O>,
        _: &(),
        _: &crate::gnc::reference::Target,
    ) {
    }
}
