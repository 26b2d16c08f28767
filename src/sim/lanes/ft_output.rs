//! The paper's output-feedback scheme in lanes: the desired motion (26), (28), (31), (32) with
//! the measured attitude and rate, the laws (46), (47) (= (35), (39) at the observer's `r^`,
//! `v^`), the saturation of Sec. V, and the observer (42)-(44). Four vehicles share the nominal
//! model, the gains and the reference sample; each has its own state, estimate and
//! `s = sgn(e_eta(0))`.
//!
//! Frames and units as in [`crate::gnc::control::finite_time`], [`crate::gnc::observer::finite_time`] and
//! [`crate::gnc::reference`], whose functions these are, operation for operation (the comment of
//! each names its original), so that each lane gives the original's bits.

use nalgebra::Vector3;

use super::F4;
use super::{M3, P4, Q4, V3, W4, X4};
use crate::base::real::{cross, mtv, mv, norm_squared, splat3};
use crate::model::vehicle::{damping, restoring};
use crate::gnc::control::{FtLaws, Saturation, SaturationMode};
use crate::gnc::observer::FtObserver;
use crate::base::math::sig_lanes as sig;
use crate::base::power::pow_lanes;
use crate::gnc::reference::RefSample;


/// [`crate::base::math::sig_v`].
#[inline(always)]
fn sig_v(x: &V3, a: f64) -> V3 {
    Vector3::new(sig(x.x, a), sig(x.y, a), sig(x.z, a))
}

/// The observer's `(sig^a1(x), sig^a2(x))`, `a2 = 2 a1 - 1`, from one power per component
/// (`sig_pair` of [`crate::gnc::observer::finite_time`]: both 0 where `|x|` is not positive).
#[inline(always)]
fn sig_pair(x: &V3, a1: f64) -> (V3, V3) {
    let (a, b, c) = (sig_pair1(x.x, a1), sig_pair1(x.y, a1), sig_pair1(x.z, a1));
    (Vector3::new(a.0, b.0, c.0), Vector3::new(a.1, b.1, c.1))
}

/// [`sig_pair`] of one component.
#[inline(always)]
fn sig_pair1(c: F4, a1: f64) -> (F4, F4) {
    let a = c.abs();
    let p = pow_lanes(a, a1);
    let (s1, s2) = (c.signum() * p, c.signum() * (p * p / a));
    let zero = F4::splat(0.0);
    (a.select(|a| a > 0.0, s1, zero), a.select(|a| a > 0.0, s2, zero))
}

/// The desired motion with the measured attitude and rate ([`crate::gnc::reference::Desired`]).
#[derive(Clone, Copy, Debug)]
pub(crate) struct Desired4 {
    /// `R(q)`.
    pub rot: M3,
    /// `e_q = q_d_bar (x) q` (28).
    pub e_q: Q4,
    /// `v_d` (26), m/s, B.
    pub v_d: V3,
    /// `omega_d` (26), rad/s, B.
    pub omega_d: V3,
    /// `omega_d_dot` (31), rad/s^2, B.
    pub omega_d_dot: V3,
    /// `z_2d = R M1 v_d` (32), N s, I.
    pub z2d: V3,
    /// `z_2d_dot` (N), I.
    pub z2d_dot: V3,
}

impl Desired4 {
    /// `Desired::new` (with `Tracking::new`) for the reference sample `rs`, the nominal `m1`,
    /// and each lane's measured `q`, `w`.
    #[inline(always)]
    pub fn new(rs: &RefSample, m1: &V3, q: &Q4, w: &V3) -> Self {
        let rot = q.rot();
        let rt = rot.transpose();
        let e_q = Q4::splat(&rs.q_d).conj().mul(q);
        let (omega_d, omega_d_dot) = if rs.w_dd == Vector3::zeros() && rs.w_dd_dot == Vector3::zeros() {
            (V3::zeros(), V3::zeros())
        } else {
            let re_t = e_q.rot().transpose();
            let omega_d = mv(&re_t, &splat3(&rs.w_dd));
            let e_w = w - omega_d;
            (omega_d, mv(&re_t, &splat3(&rs.w_dd_dot)) - cross(&e_w, &omega_d))
        };
        let v_d = mtv(&rot, &splat3(&rs.r_d_dot));
        let m1vd = m1.component_mul(&v_d);
        let z2d = mv(&rot, &m1vd);
        let z2d_dot =
            mv(&rot, &(cross(w, &m1vd) - m1.component_mul(&cross(w, &v_d)) + m1.component_mul(&mv(&rt, &splat3(&rs.r_d_ddot)))));
        Desired4 { rot, e_q, v_d, omega_d, omega_d_dot, z2d, z2d_dot }
    }
}

/// The observer state `(z^1, z^2)` in lanes ([`crate::gnc::observer::ObserverState`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Z4 {
    /// `z^1 = r^` (m), I.
    pub z1: V3,
    /// `z^2 = R M1 v^` (N s), I.
    pub z2: V3,
}

impl Z4 {
    /// `ObserverState::add_scaled`.
    #[inline(always)]
    pub(crate) fn add_scaled(&self, k: &Z4, h: f64) -> Z4 {
        let h = F4::splat(h);
        Z4 { z1: self.z1 + k.z1 * h, z2: self.z2 + k.z2 * h }
    }

    /// `v^ = M1^-1 R^T z^2` (`ObserverState::estimate`), with `rot = R(q)`.
    #[inline(always)]
    pub(crate) fn v_hat(&self, m1: &V3, rot: &M3) -> V3 {
        mtv(rot, &self.z2).component_div(m1)
    }
}

/// The scheme's constants: the nominal model in every lane and the gains of (46), (47), (42).
#[derive(Clone, Debug)]
pub(crate) struct FtOutput4 {
    nominal: P4,
    inv_p1: f64,
    e1: f64,
    k1p: F4,
    neg_k2: F4,
    inv_p2: f64,
    e2: f64,
    k3p: f64,
    neg_k4: F4,
    l1: F4,
    l2: F4,
    a1: f64,
    saturation: Saturation,
}

impl FtOutput4 {
    /// From the single-run scheme's own laws and observer (the same precomputed constants), and
    /// the limits.
    pub fn new(laws: &FtLaws, observer: &FtObserver, nominal: &crate::model::vehicle::VehicleParams, saturation: Saturation) -> Self {
        let (t1, t2) = (&laws.tau1, &laws.tau2);
        FtOutput4 {
            nominal: P4::from_lanes(|_| nominal.clone()),
            inv_p1: t1.inv_p1,
            e1: t1.e1,
            k1p: F4::splat(t1.k1p),
            neg_k2: F4::splat(-t1.k2),
            inv_p2: t2.inv_p2,
            e2: t2.e2,
            k3p: t2.k3p,
            neg_k4: F4::splat(-t2.k4),
            l1: F4::splat(observer.l1),
            l2: F4::splat(observer.l2),
            a1: observer.a1,
            saturation,
        }
    }

    /// The nominal `diag(M1)` in every lane.
    pub fn m1(&self) -> &V3 {
        &self.nominal.m1
    }

    /// The commanded wrench `[tau1; tau2]` of (46), (47) (`FtLaws::wrench` with the observer's
    /// estimate, the continuous law: what the explicit sampled law commands) at the measured
    /// `r`-free output `(q, w)`, the estimate `(r^, v^)`, the desired motion `des` and `rs`, and
    /// `s` per lane.
    #[inline(always)]
    pub fn command(&self, rs: &RefSample, des: &Desired4, s: F4, x: &X4, r_hat: &V3, v_hat: &V3) -> W4 {
        let (p, q, w) = (&self.nominal, &x.q, &x.w);
        // ForceTerms::at(nominal, q, v^, w): the laws read its damping and restoring terms
        let model_damping = -damping(p, v_hat, w);
        let model_restoring = -restoring(p, q);
        // tau1, FtTranslational::eval (35)/(46)
        let m1 = &p.m1;
        let rot = des.rot;
        let rt = rot.transpose();
        let z2 = mv(&rot, &m1.component_mul(v_hat));
        let e_z1 = r_hat - splat3(&rs.r_d);
        let e_z2 = z2 - des.z2d;
        let rt_ez2 = mv(&rt, &e_z2);
        let beta2 = mv(&rot, &rt_ez2.component_div(m1));
        let phi = sig_v(&beta2, self.inv_p1) + e_z1 * self.k1p;
        let coupling = m1.component_mul(&cross(w, &rt_ez2.component_div(m1))) - cross(w, &rt_ez2);
        let feedback = m1.component_mul(&mv(&rt, &sig_v(&phi, self.e1))) * self.neg_k2;
        let tau1 = feedback - coupling - model_damping.force - model_restoring.force + mv(&rt, &des.z2d_dot);
        // tau2, FtRotational::eval (39)/(47)
        let e_w = w - des.omega_d;
        let xi = sig_v(&e_w, self.inv_p2) + des.e_q.eps * (s * F4::splat(self.k3p));
        let m1v = p.m1.component_mul(v_hat);
        let m2w = p.m2.component_mul(w);
        let feedback = p.m2.component_mul(&sig_v(&xi, self.e2)) * self.neg_k4;
        let tau2 = feedback - cross(&m1v, v_hat) - cross(&m2w, w) - model_damping.moment - model_restoring.moment
            + p.m2.component_mul(&des.omega_d_dot);
        W4 { force: tau1, moment: tau2 }
    }

    /// `Saturation::apply`: each limit per axis or in norm.
    #[inline(always)]
    pub fn saturate(&self, cmd: &W4) -> W4 {
        let mode = self.saturation.mode;
        W4 {
            force: limit(&cmd.force, self.saturation.force_n, mode),
            moment: limit(&cmd.moment, self.saturation.moment_nm, mode),
        }
    }

    /// `(z^1_dot, z^2_dot)` of (42)-(44) (`FtObserver::rate_with` with `ZModel::with_rotation`)
    /// for the measured `r`, `q` (`rot = R(q)`) and the applied `tau1`.
    #[inline(always)]
    pub(crate) fn observer_rate(&self, r: &V3, q: &Q4, rot: &M3, x: &Z4, tau1: &V3) -> Z4 {
        let p = &self.nominal;
        let v_hat = mtv(rot, &x.z2).component_div(&p.m1);
        let force = tau1 - damping(p, &v_hat, &V3::zeros()).force - restoring(p, q).force;
        let (z1_dot, z2_dot) = (mv(rot, &v_hat), mv(rot, &force));
        let (s1, s2) = sig_pair(&(r - x.z1), self.a1);
        let rmr = mv(rot, &mtv(rot, &s2).component_div(&p.m1));
        Z4 { z1: z1_dot + s1 * self.l1, z2: z2_dot + rmr * self.l2 }
    }
}

/// `limit` of [`crate::gnc::control::saturation`]: `x` clamped per axis to `[-l, l]`, or scaled to
/// the norm `l` where it exceeds it.
#[inline(always)]
fn limit(x: &V3, l: Option<f64>, mode: SaturationMode) -> V3 {
    match (l, mode) {
        (None, _) => *x,
        (Some(l), SaturationMode::PerAxis) => Vector3::new(clamp(x.x, l), clamp(x.y, l), clamp(x.z, l)),
        (Some(l), SaturationMode::Norm) => {
            let n = norm_squared(x).sqrt();
            let scaled = x * (F4::splat(l) / n);
            Vector3::new(
                n.select(|n| n > l, scaled.x, x.x),
                n.select(|n| n > l, scaled.y, x.y),
                n.select(|n| n > l, scaled.z, x.z),
            )
        }
    }
}

/// `f64::clamp(c, -l, l)` of each lane (`l >= 0`): `-l` below, `l` above, else `c` (NaN too).
#[inline(always)]
fn clamp(c: F4, l: f64) -> F4 {
    let (lo, hi) = (F4::splat(-l), F4::splat(l));
    let c = c.select(|c| c < -l, lo, c);
    c.select(|c| c > l, hi, c)
}
