//! The baseline a control engineer compares with first: PID on the position error, quaternion PD
//! on the attitude, with the reference's feed-forward and the nominal model's restoring and
//! damping terms, and integrator clamping as anti-windup. Not from the paper.
//!
//! Translation, inertial frame (NED), with `e = r^ - r_d`, `e_dot = R v^ - r_d_dot` and the
//! clamped integral `I = int e` (`|I_i| <= i_max`; it stops integrating outward at the bound):
//! ```text
//!   a    = r_d_ddot - kp e - kd e_dot - ki I                      (m/s^2)
//!   tau1 = M1 R^T a + D1(v^) v^ + g1(q)                          (N, body)
//! ```
//! Rotation, body frame, with `e_q = q_d_bar (x) q` (28), `s = sgn(e_eta)` (the shorter way
//! round, re-evaluated at every instant) and `e_w = omega - omega_d`:
//! ```text
//!   tau2 = M2 (omega_d_dot - kq s e_eps - kw e_w) + D2(w) w + g2(q) - (M1 v^) x v^ - (M2 w) x w
//! ```
//! (Fossen, *Handbook of Marine Craft Hydrodynamics and Motion Control*, 2nd ed., Sec. 15.3,
//! PID with acceleration feed-forward and restoring-force compensation; the quaternion PD of
//! Sec. 15.3.4). It uses the nominal model like the paper's schemes, and whatever `r^`, `v^` its
//! observer gives (the measured ones in `pid`).
//!
//! **Tuning** ([`PidGains::tuned`]): the translational loop, `e_ddot = -kd e_dot - kp e - ki I`
//! with the model cancelled, has the characteristic polynomial `s^3 + kd s^2 + kp s + ki`; all
//! three poles at `-w_n` give `kd = 3 w_n`, `kp = 3 w_n^2`, `ki = w_n^3`. With `w_n = 1 rad/s`
//! (a closed-loop bandwidth of about 0.16 Hz, ten times the reference's 0.1 rad/s) the loop
//! commands `M1 kp e = 5.3 kN` for Sec. V's 10 m initial error: saturated at the start, hence
//! the clamp `i_max = 0.5 m s` (an integral term `ki i_max = 0.5 m/s^2`, about 90 N in surge).
//! The attitude loop: `e_eps ~ theta/2`, so `kq = 2 w_q^2`, `kw = 2 zeta w_q` give a critically
//! damped (`zeta = 1`) small-angle response at `w_q = 2 rad/s`.

use nalgebra::Vector3;

use crate::base::math::Quat;
use crate::base::real::{Real, mtv, mv, splat3};
use crate::gnc::observer::{Observer, Seen};
use crate::gnc::reference::RefSample;
use crate::gnc::reference::Target;
use crate::gnc::sensing::OutputMeasurement;
use crate::model::vehicle::{VehicleParams, damping, restoring};
use crate::base::wrench::Wrench;

use super::controller::Controller;

/// Gains of the PID baseline (SI: `kp` 1/s^2, `kd` 1/s, `ki` 1/s^3, `kq` 1/s^2, `kw` 1/s,
/// `i_max` m s).
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PidGains {
    /// Position stiffness.
    pub kp: f64,
    /// Velocity damping.
    pub kd: f64,
    /// Integral gain.
    pub ki: f64,
    /// Clamp of each component of the integral (anti-windup).
    pub i_max: f64,
    /// Attitude stiffness (on `e_eps`).
    pub kq: f64,
    /// Angular-rate damping.
    pub kw: f64,
}

impl PidGains {
    /// Positive and finite, except `ki >= 0` (0: a PD) and `i_max > 0` (may be `inf`: no clamp).
    pub fn validate(&self) -> Result<(), super::gains::GainError> {
        use super::gains::check_positive;
        for (n, x) in [("pid.kp", self.kp), ("pid.kd", self.kd), ("pid.kq", self.kq), ("pid.kw", self.kw)] {
            check_positive(n, x)?;
        }
        if !(self.ki.is_finite() && self.ki >= 0.0) {
            return Err(super::GainError::NotPositive { name: "pid.ki", value: self.ki });
        }
        if !(self.i_max > 0.0) {
            return Err(super::GainError::NotPositive { name: "pid.i_max", value: self.i_max });
        }
        Ok(())
    }

    /// The tuning of the module docs: translational poles at `-1 rad/s`, attitude `w_q = 2 rad/s`,
    /// critically damped.
    pub fn tuned() -> Self {
        let (wn, wq, zeta) = (1.0, 2.0, 1.0);
        PidGains { kp: 3.0 * wn * wn, kd: 3.0 * wn, ki: wn * wn * wn, i_max: 0.5, kq: 2.0 * wq * wq, kw: 2.0 * zeta * wq }
    }
}

/// The PID baseline with its gains and the nominal model.
#[derive(Clone, Debug)]
pub struct Pid<T: nalgebra::Scalar = f64> {
    nominal: VehicleParams<T>,
    g: PidGains,
}

impl Pid {
    /// From gains and the nominal parameters.
    pub fn new(g: PidGains, nominal: &VehicleParams) -> Self {
        Pid { nominal: nominal.clone(), g }
    }
}

impl<T: Real> Pid<T> {
    /// `p` in every lane.
    pub fn in_lanes(p: &Pid) -> Self {
        Pid { nominal: VehicleParams::splat(&p.nominal), g: p.g }
    }

    /// `[tau1; tau2]` at the measured `q`, `w`, the estimate `r^`, `v^`, `target` derived at `q`
    /// and the clamped integral `int_e` (one run, or one per lane).
    #[inline(always)]
    pub(crate) fn wrench(&self, target: &Target<T>, q: &Quat<T>, w: &Vector3<T>, r_hat: &Vector3<T>, v_hat: &Vector3<T>, int_e: &Vector3<T>) -> Wrench<T> {
        let (p, g, rs, des) = (&self.nominal, &self.g, &target.rs, &target.des);
        let rot = des.rot;
        let e = r_hat - splat3(&rs.r_d);
        // mv, mtv: nalgebra's products written out, so that the lanes' copy is inlined at their
        // SIMD level (nalgebra's own may be left out of line, compiled for the baseline)
        let e_dot = mv(&rot, v_hat) - splat3(&rs.r_d_dot);
        let a = splat3::<T>(&rs.r_d_ddot) - e * T::splat(g.kp) - e_dot * T::splat(g.kd) - int_e * T::splat(g.ki);
        let model = damping(p, v_hat, w) + restoring(p, q);
        let tau1 = p.m1.component_mul(&mtv(&rot, &a)) + model.force;
        let s = des.e_q.eta.select(|eta| eta < 0.0, T::splat(-1.0), T::splat(1.0));
        let e_w = w - des.omega_d;
        let m1v = p.m1.component_mul(v_hat);
        let m2w = p.m2.component_mul(w);
        let tau2 = p.m2.component_mul(&(des.omega_d_dot - des.e_q.eps * (s * T::splat(g.kq)) - e_w * T::splat(g.kw))) + model.moment
            - m1v.cross(v_hat)
            - m2w.cross(w);
        Wrench::new(tau1, tau2)
    }

    /// `d/dt I = e = r^ - r_d`, component by component (lane by lane), except where `I` is at
    /// its bound `i_max` and `e` would push it further out (then 0).
    #[inline(always)]
    pub(crate) fn integral_rate(&self, rs: &RefSample, r_hat: &Vector3<T>, int_e: &Vector3<T>) -> Vector3<T> {
        let e = r_hat - splat3(&rs.r_d);
        let i_max = self.g.i_max;
        Vector3::from_fn(|i, _| {
            T::from_lanes(|l| {
                let (x, e) = (int_e[i].lane(l), e[i].lane(l));
                let at_bound = x.abs() >= i_max && x.signum() == e.signum();
                if at_bound { 0.0 } else { e }
            })
        })
    }
}

impl Controller for Pid {
    /// `int (r^ - r_d)` (m s), clamped.
    type State = [f64; 3];

    fn init(&mut self, _: &Target) -> [f64; 3] {
        [0.0; 3]
    }

    fn command<O: Observer>(&self, y: &OutputMeasurement, seen: &Seen<'_, O>, xc: &[f64; 3], target: &Target) -> Wrench {
        let (r_hat, v_hat) = seen.estimate();
        self.wrench(target, &y.q, &y.w, &r_hat, &v_hat, &Vector3::from(*xc))
    }

    fn rate<O: Observer>(&self, _: &OutputMeasurement, seen: &Seen<'_, O>, xc: &[f64; 3], target: &Target) -> [f64; 3] {
        self.integral_rate(&target.rs, &seen.estimate().0, &Vector3::from(*xc)).into()
    }
}
