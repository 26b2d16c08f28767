//! How a thruster's thrust follows its set-point `c` (N), per thruster, with the set-point held
//! over each plant step (an ESC takes set-points; the thrust responds continuously):
//!
//! - **`ideal`**: `T = c`.
//! - **`first-order`**: `T_dot = sat_r((c - T) / t_T)` with time constant `t_T` and thrust-rate
//!   limit `r` (N/s; 0 = none): the usual thruster model (Fossen 2021, ch. 6, thruster dynamics;
//!   Yoerger, Cooke and Slotine 1990 for the rate-limited slew).
//! - **`propeller`**: the motor drives the propeller speed `n` (rad/s) toward the speed that
//!   gives `c` in steady state, `n_c = sgn(c) sqrt(|c| / k)`, by `n_dot = sat_a((n_c - n) / t_n)`
//!   (motor time constant `t_n`, acceleration limit `a`, 0 = none), and the thrust is the
//!   propeller's quadratic law `T = k n |n|` (Fossen 2021, ch. 6: `T = rho D^4 K_T n |n|`) with
//!   `k = k_forward` for `n > 0`, `k_reverse` for `n < 0`, and `T = 0` below the dead zone
//!   `|n| < n_0` (friction and the ESC's dead band): small set-points give no thrust at all.
//!
//! Both responses are solved **exactly** for a held set-point (`slew`): a ramp at the rate limit
//! while `|c - x| / t > r`, then the exponential `x = c + (x_1 - c) exp(-(s - s_1) / t)`; so a
//! thrust evaluated at any RK4 stage time is exact, whatever the step. Thrusts stay inside
//! `[-reverse, forward]` because the set-points do ([`super::allocation`]); the propeller's
//! speed limit is the one that gives the forward (reverse) limit.

// dense kernels over the first n of fixed-size arrays: indices read as the algebra does
#![allow(clippy::needless_range_loop)]

use serde::{Deserialize, Serialize};

use super::layout::{MAX_THRUSTERS, ThrusterLayout, Thrusts};

/// Which response the thrusters have.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum ThrusterModel {
    /// `T = c`.
    Ideal,
    /// First-order thrust response with a rate limit.
    #[default]
    FirstOrder,
    /// Motor speed dynamics and the propeller's `k n |n|`, with a dead zone.
    Propeller,
}

/// `x(s)` for `x_dot = sat_r((c - x) / tau)` from `x(0) = x0` with `c` held: exact. `tau = 0` is
/// a pure slew at the rate `r` (instantaneous when `r = 0` too); `r = 0` is no rate limit.
#[inline]
pub(crate) fn slew(x0: f64, c: f64, tau: f64, r: f64, s: f64) -> f64 {
    let e = c - x0;
    if e == 0.0 || s <= 0.0 {
        return if s <= 0.0 { x0 } else { c };
    }
    let sign = e.signum();
    // the ramp lasts while |c - x| > r tau
    let ramp_until = if r > 0.0 { ((e.abs() - r * tau) / r).max(0.0) } else { 0.0 };
    if s <= ramp_until {
        return x0 + sign * r * s;
    }
    let (x1, s1) = if ramp_until > 0.0 { (c - sign * r * tau, ramp_until) } else { (x0, 0.0) };
    if tau <= 0.0 { c } else { c + (x1 - c) * (-(s - s1) / tau).exp() }
}

/// The thrusters' states over a run: each one's thrust (first-order) or propeller speed.
#[derive(Clone, Debug)]
pub struct ThrusterBank {
    model: ThrusterModel,
    n: usize,
    /// Thrust (N) or propeller speed (rad/s) at the start of the current step.
    x: Thrusts,
    /// Set-point of the current step, in the state's unit.
    c: Thrusts,
    /// Per thruster: (time constant, rate limit, k_forward, k_reverse, dead zone).
    p: [(f64, f64, f64, f64, f64); MAX_THRUSTERS],
}

impl ThrusterBank {
    /// All thrusters at rest (zero thrust) with `model`'s response.
    pub fn new(layout: &ThrusterLayout, model: ThrusterModel) -> Self {
        let mut p = [(0.0, 0.0, 1.0, 1.0, 0.0); MAX_THRUSTERS];
        for (pi, t) in p.iter_mut().zip(&layout.thrusters) {
            let d = &t.dynamics;
            *pi = match model {
                ThrusterModel::Propeller => {
                    (d.motor_time_constant_s, d.motor_accel_limit_rad_s2, d.k_forward, d.k_reverse, d.dead_zone_rad_s)
                }
                _ => (d.time_constant_s, d.rate_limit_n_per_s, d.k_forward, d.k_reverse, 0.0),
            };
        }
        ThrusterBank { model, n: layout.len(), x: [0.0; MAX_THRUSTERS], c: [0.0; MAX_THRUSTERS], p }
    }

    /// The response model.
    pub fn model(&self) -> ThrusterModel {
        self.model
    }

    /// Hold the thrust set-points `u` (N) over the step that starts now.
    #[inline]
    pub fn set(&mut self, u: &Thrusts) {
        for i in 0..self.n {
            self.c[i] = match self.model {
                ThrusterModel::Propeller => {
                    let (_, _, kf, kr, _) = self.p[i];
                    if u[i] >= 0.0 { (u[i] / kf).sqrt() } else { -(-u[i] / kr).sqrt() }
                }
                _ => u[i],
            };
        }
    }

    /// The thrusts (N) a time `s` into the current step.
    #[inline]
    pub fn thrusts_at(&self, s: f64) -> Thrusts {
        let mut out = [0.0; MAX_THRUSTERS];
        for i in 0..self.n {
            out[i] = self.thrust_of(i, s);
        }
        out
    }

    #[inline]
    fn thrust_of(&self, i: usize, s: f64) -> f64 {
        let (tau, r, kf, kr, dz) = self.p[i];
        match self.model {
            ThrusterModel::Ideal => self.c[i],
            ThrusterModel::FirstOrder => slew(self.x[i], self.c[i], tau, r, s),
            ThrusterModel::Propeller => {
                let n = slew(self.x[i], self.c[i], tau, r, s);
                if n.abs() < dz {
                    0.0
                } else if n >= 0.0 {
                    kf * n * n
                } else {
                    -kr * n * n
                }
            }
        }
    }

    /// End the step of length `dt`: the states move to their values at `s = dt`.
    #[inline]
    pub fn finish(&mut self, dt: f64) {
        for i in 0..self.n {
            let (tau, r, ..) = self.p[i];
            self.x[i] = match self.model {
                ThrusterModel::Ideal => self.c[i],
                _ => slew(self.x[i], self.c[i], tau, r, dt),
            };
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::gnc::actuation::layout::tests::eight;

    #[test]
    fn slew_is_the_exact_solution() {
        // no rate limit: the exponential
        assert!((slew(0.0, 10.0, 0.1, 0.0, 0.1) - 10.0 * (1.0 - (-1.0f64).exp())).abs() < 1e-12);
        // rate-limited: a ramp at r, then the exponential from |c - x| = r tau, continuous in
        // value and slope
        let (c, tau, r) = (100.0, 0.1, 200.0);
        let s1 = (c - r * tau) / r;
        assert!((slew(0.0, c, tau, r, 0.5 * s1) - r * 0.5 * s1).abs() < 1e-12);
        let h = 1e-7;
        let left = (slew(0.0, c, tau, r, s1) - slew(0.0, c, tau, r, s1 - h)) / h;
        let right = (slew(0.0, c, tau, r, s1 + h) - slew(0.0, c, tau, r, s1)) / h;
        assert!((left - r).abs() < 1e-3 && (right - r).abs() < 1e-3, "{left} {right}");
        // the ODE holds everywhere (finite differences against the right-hand side)
        for k in 1..200 {
            let s = k as f64 * 0.01;
            let x = slew(-30.0, c, tau, r, s);
            let fd = (slew(-30.0, c, tau, r, s + h) - slew(-30.0, c, tau, r, s - h)) / (2.0 * h);
            let rhs = ((c - x) / tau).clamp(-r, r);
            assert!((fd - rhs).abs() < 1e-3 * (1.0 + rhs.abs()), "s {s}: {fd} vs {rhs}");
        }
        // steps compose: two half steps equal one step
        let half = slew(slew(5.0, -40.0, 0.2, 50.0, 0.3), -40.0, 0.2, 50.0, 0.3);
        assert!((half - slew(5.0, -40.0, 0.2, 50.0, 0.6)).abs() < 1e-12);
    }

    #[test]
    fn the_propeller_has_a_dead_zone_and_its_steady_state_is_the_set_point() {
        let mut l = eight();
        for t in &mut l.thrusters {
            t.dynamics.dead_zone_rad_s = 20.0;
            t.dynamics.motor_time_constant_s = 0.05;
        }
        let mut b = ThrusterBank::new(&l, ThrusterModel::Propeller);
        let mut u = [0.0; MAX_THRUSTERS];
        u[0] = 30.0; // n_c = sqrt(30 / 1e-3) = 173 rad/s
        u[1] = -20.0;
        u[2] = 0.3; // n_c = 17.3 rad/s: inside the dead zone
        for _ in 0..2000 {
            b.set(&u);
            b.finish(1e-3);
        }
        let t = b.thrusts_at(0.0);
        assert!((t[0] - 30.0).abs() < 1e-6 && (t[1] + 20.0).abs() < 1e-6, "{t:?}");
        assert_eq!(t[2], 0.0, "below the dead zone: no thrust");
    }
}
