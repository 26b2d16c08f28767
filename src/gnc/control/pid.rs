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

use crate::gnc::observer::{Observer, Seen};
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
pub struct Pid {
    nominal: VehicleParams,
    g: PidGains,
}

impl Pid {
    /// From gains and the nominal parameters.
    pub fn new(g: PidGains, nominal: &VehicleParams) -> Self {
        Pid { nominal: nominal.clone(), g }
    }
}

impl Controller for Pid {
    /// `int (r^ - r_d)` (m s), clamped.
    type State = [f64; 3];

    fn init(&mut self, _: &Target) -> [f64; 3] {
        [0.0; 3]
    }

    fn command<O: Observer>(&self, y: &OutputMeasurement, seen: &Seen<'_, O>, xc: &[f64; 3], target: &Target) -> Wrench {
        let (p, g, rs, des) = (&self.nominal, &self.g, &target.rs, &target.des);
        let (r_hat, v_hat) = seen.estimate();
        let rot = des.rot;
        let e = r_hat - rs.r_d;
        let e_dot = rot * v_hat - rs.r_d_dot;
        let a = rs.r_d_ddot - e * g.kp - e_dot * g.kd - Vector3::from(*xc) * g.ki;
        let model = damping(p, &v_hat, &y.w) + restoring(p, &y.q);
        let tau1 = p.m1.component_mul(&(rot.transpose() * a)) + model.force;
        let s = if des.e_q.eta < 0.0 { -1.0 } else { 1.0 };
        let e_w = y.w - des.omega_d;
        let m1v = p.m1.component_mul(&v_hat);
        let m2w = p.m2.component_mul(&y.w);
        let tau2 = p.m2.component_mul(&(des.omega_d_dot - des.e_q.eps * (s * g.kq) - e_w * g.kw)) + model.moment
            - m1v.cross(&v_hat)
            - m2w.cross(&y.w);
        Wrench::new(tau1, tau2)
    }

    /// `d/dt I = e`, except outward at the clamp.
    fn rate<O: Observer>(&self, _: &OutputMeasurement, seen: &Seen<'_, O>, xc: &[f64; 3], target: &Target) -> [f64; 3] {
        let e = seen.estimate().0 - target.rs.r_d;
        let mut d = [0.0; 3];
        for i in 0..3 {
            let at_bound = xc[i].abs() >= self.g.i_max && xc[i].signum() == e[i].signum();
            d[i] = if at_bound { 0.0 } else { e[i] };
        }
        d
    }
}
