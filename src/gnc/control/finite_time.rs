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

use nalgebra::Vector3;

use super::gains::FiniteTimeGains;
use super::discrete::{Discretization, Feedback, WarmStart};
use crate::base::math::sig_v;
use crate::gnc::reference::{Desired, Target};
use crate::model::vehicle::{ForceTerms, VehicleParams};

/// `tau1` of (35)/(46), with exponents and `k1^(1/p1)` precomputed.
#[derive(Clone, Debug)]
pub struct FtTranslational {
    nominal: VehicleParams,
    // read by the lanes' copy of the law (`crate::sim::lanes`), which must use the same constants
    pub(crate) inv_p1: f64,
    pub(crate) e1: f64,
    pub(crate) k1p: f64,
    pub(crate) k2: f64,
}

impl FtTranslational {
    /// From validated gains and the nominal parameters.
    pub fn new(g: &FiniteTimeGains, nominal: &VehicleParams) -> Self {
        let p1 = g.p1.value();
        FtTranslational { nominal: nominal.clone(), inv_p1: 1.0 / p1, e1: 2.0 * p1 - 1.0, k1p: g.k1.powf(1.0 / p1), k2: g.k2 }
    }

    /// `tau1` (35) at position (estimate) `r`, body velocity (estimate) `v`, measured `q`, `w`;
    /// with `implicit = (h, warm)`, its implicit discretisation over the sample period `h`
    /// ([`super::discrete`]), started from the previous sample's roots in `warm`.
    #[inline]
    ///
    /// `model` holds the nominal model's terms at `(q, v, w)` ([`ForceTerms::at`]); `target`
    /// the reference sample and the desired motion with `target.des.rot = R(q)`.
    pub(crate) fn eval(
        &self,
        target: &Target,
        r: &Vector3<f64>,
        v: &Vector3<f64>,
        w: &Vector3<f64>,
        model: &ForceTerms,
        implicit: Option<(f64, &mut WarmStart)>,
    ) -> Vector3<f64> {
        let (rs, des) = (&target.rs, &target.des);
        let m1 = &self.nominal.m1;
        let rot = des.rot;
        let rt = rot.transpose();
        let z2 = rot * m1.component_mul(v);
        let e_z1 = r - rs.r_d;
        let e_z2 = z2 - des.z2d;
        let rt_ez2 = rt * e_z2;
        let beta2 = rot * rt_ez2.component_div(m1);
        let phi = sig_v(&beta2, self.inv_p1) + e_z1 * self.k1p;
        // M1 [S(w) M1^-1 R^T - M1^-1 S(w) R^T] e_z2 = M1 (w x M1^-1 R^T e_z2) - w x R^T e_z2
        let coupling = m1.component_mul(&w.cross(&rt_ez2.component_div(m1))) - w.cross(&rt_ez2);
        let feedback = match implicit {
            None => -self.k2 * m1.component_mul(&(rt * sig_v(&phi, self.e1))),
            // the backward-Euler step of d/dt beta2 = -k2 sig^(2p1-1)(phi), d/dt e_z1 = beta2
            Some((h, warm)) => {
                let a = self.feedback().implicit_rate_v(&beta2, &e_z1, 1.0, h, warm);
                m1.component_mul(&(rt * a))
            }
        };
        // + D1(v) v + g1(q): the model terms enter with the opposite of their right-hand-side sign
        feedback - coupling - model.damping.force - model.restoring.force + rt * des.z2d_dot
    }
}

impl FtTranslational {
    /// The feedback of (A.15) on one axis.
    fn feedback(&self) -> Feedback {
        Feedback { k: self.k2, q: self.e1, inv_p: self.inv_p1, c: self.k1p }
    }
}

/// `tau2` of (39)/(47), with exponents and `k3^(1/p2)` precomputed.
#[derive(Clone, Debug)]
pub struct FtRotational {
    nominal: VehicleParams,
    pub(crate) inv_p2: f64,
    pub(crate) e2: f64,
    pub(crate) k3p: f64,
    pub(crate) k4: f64,
}

impl FtRotational {
    /// From validated gains and the nominal parameters.
    pub fn new(g: &FiniteTimeGains, nominal: &VehicleParams) -> Self {
        let p2 = g.p2.value();
        FtRotational { nominal: nominal.clone(), inv_p2: 1.0 / p2, e2: 2.0 * p2 - 1.0, k3p: g.k3.powf(1.0 / p2), k4: g.k4 }
    }

    /// `tau2` (39) with `s = sgn(e_eta(0))`, measured `q`, `w`, and the velocity `v` used in
    /// `C1(v) v` (true `v` in (39), the estimate `v^` in (47)).
    #[inline]
    /// `model` holds the nominal model's terms at `(q, v, w)` ([`ForceTerms::at`]).
    /// With `implicit = (h, warm)`, its implicit discretisation ([`super::discrete`]).
    pub(crate) fn eval(
        &self,
        des: &Desired,
        s: f64,
        v: &Vector3<f64>,
        w: &Vector3<f64>,
        model: &ForceTerms,
        implicit: Option<(f64, &mut WarmStart)>,
    ) -> Vector3<f64> {
        let p = &self.nominal;
        let e_w = w - des.omega_d;
        let xi = sig_v(&e_w, self.inv_p2) + des.e_q.eps * (s * self.k3p);
        let m1v = p.m1.component_mul(v);
        let m2w = p.m2.component_mul(w);
        let feedback = match implicit {
            None => -self.k4 * p.m2.component_mul(&sig_v(&xi, self.e2)),
            // the backward-Euler step of (B.19) with d/dt (s e_eps) = (s e_eta / 2) e_w
            Some((h, warm)) => {
                let fb = Feedback { k: self.k4, q: self.e2, inv_p: self.inv_p2, c: self.k3p };
                let m = (0.5 * s * des.e_q.eta).max(0.0);
                p.m2.component_mul(&fb.implicit_rate_v(&e_w, &Vector3::from_fn(|i, _| s * des.e_q.eps[i]), m, h, warm))
            }
        };
        feedback - m1v.cross(v) - m2w.cross(w) - model.damping.moment - model.restoring.moment
            + p.m2.component_mul(&des.omega_d_dot)
    }
}

/// The finite-time laws as one controller: (46), (47) fed by an observer's `r^`, `v^`, or (35),
/// (39) fed by the measured `r`, `v` ([`crate::gnc::observer::Measured`]). Its only state is
/// `s = sgn(e_eta(0))`, frozen at `t0`; sampled with the implicit discretisation, also the
/// previous sample's roots of its two backward-Euler solves, where the next ones start.
#[derive(Clone, Debug)]
pub struct FtLaws {
    nominal: VehicleParams,
    pub(crate) tau1: FtTranslational,
    pub(crate) tau2: FtRotational,
    s: f64,
    warm: [WarmStart; 2],
}

impl FtLaws {
    /// From validated gains and the nominal parameters.
    pub fn new(g: &FiniteTimeGains, nominal: &VehicleParams) -> Self {
        FtLaws { nominal: nominal.clone(), tau1: FtTranslational::new(g, nominal), tau2: FtRotational::new(g, nominal), s: 1.0, warm: Default::default() }
    }
}

impl FtLaws {
    #[inline]
    fn wrench<O: crate::gnc::observer::Observer>(
        &self,
        y: &crate::gnc::sensing::OutputMeasurement,
        seen: &crate::gnc::observer::Seen<'_, O>,
        target: &crate::gnc::reference::Target,
        implicit: Option<(f64, &mut [WarmStart; 2])>,
    ) -> crate::base::wrench::Wrench {
        let (r_hat, v_hat) = seen.estimate();
        let model = ForceTerms::at(&self.nominal, &y.q, &v_hat, &y.w);
        let (i1, i2) = match implicit {
            Some((h, [w1, w2])) => (Some((h, w1)), Some((h, w2))),
            None => (None, None),
        };
        let f = self.tau1.eval(target, &r_hat, &v_hat, &y.w, &model, i1);
        let m = self.tau2.eval(&target.des, self.s, &v_hat, &y.w, &model, i2);
        crate::base::wrench::Wrench::new(f, m)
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
        self.wrench(y, seen, target, None)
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
        let mut warm = self.warm;
        let wrench = self.wrench(y, seen, target, (d == Discretization::Implicit).then_some((h, &mut warm)));
        self.warm = warm;
        wrench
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
