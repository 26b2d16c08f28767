//! The run log: one typed [`Sample`] per plant step. Metrics, CSV files and figures read only
//! this log. Errors are those of Sec. III-D: `e_r = r - r_d` (inertial), `e_q = q_d_bar (x) q`,
//! `e_v = v - v_d` with `v_d = R^T(q) r_d_dot`, `e_omega = omega - omega_d` (body).
//! Observer errors: `r~ = r - r^`, `v~ = v - v^`.

use nalgebra::Vector3;

use crate::math::Quat;
use crate::plant::PlantState;
use crate::reference::{Desired, RefSample};
use crate::scheme::Estimate;
use crate::wrench::Wrench;

/// The loop's state at one instant `t`: plant state, desired motion, errors, estimates, and the
/// wrenches acting from `t` (at the first stage of the step that starts at `t`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sample {
    /// Time (s).
    pub t: f64,
    /// Plant state.
    pub x: PlantState,
    /// `r_d(t)` (m).
    pub r_d: Vector3<f64>,
    /// `e_r` (m), inertial.
    pub e_r: Vector3<f64>,
    /// `e_q`.
    pub e_q: Quat,
    /// `e_v` (m/s), body.
    pub e_v: Vector3<f64>,
    /// `e_omega` (rad/s), body.
    pub e_w: Vector3<f64>,
    /// Observer estimates (none for state feedback).
    pub est: Option<Estimate>,
    /// Commanded wrench (before saturation).
    pub tau_cmd: Wrench,
    /// Applied wrench (after saturation).
    pub tau_app: Wrench,
    /// Disturbance `tau_d(t)`.
    pub tau_d: Wrench,
}

impl Sample {
    /// Build a sample, computing the desired motion and errors.
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        t: f64,
        x: &PlantState,
        rs: &RefSample,
        m1: &Vector3<f64>,
        est: Option<Estimate>,
        tau_cmd: Wrench,
        tau_app: Wrench,
        tau_d: Wrench,
    ) -> Self {
        let des = Desired::new(rs, m1, &x.q, &x.w);
        Sample {
            t,
            x: *x,
            r_d: rs.r_d,
            e_r: x.r - rs.r_d,
            e_q: des.e_q,
            e_v: x.v - des.v_d,
            e_w: x.w - des.omega_d,
            est,
            tau_cmd,
            tau_app,
            tau_d,
        }
    }

    /// `r~ = r - r^` (m).
    pub fn r_tilde(&self) -> Option<Vector3<f64>> {
        self.est.map(|e| self.x.r - e.r_hat)
    }

    /// `v~ = v - v^` (m/s).
    pub fn v_tilde(&self) -> Option<Vector3<f64>> {
        self.est.map(|e| self.x.v - e.v_hat)
    }

    /// CSV column names, in the order of [`Sample::values`].
    pub fn columns() -> Vec<String> {
        let mut c = vec!["t".to_string()];
        let xyz = |p: &str| ["x", "y", "z"].map(|a| format!("{p}_{a}"));
        let b123 = |p: &str| ["1", "2", "3"].map(|a| format!("{p}_{a}"));
        let quat = |p: &str| ["eta", "eps1", "eps2", "eps3"].map(|a| format!("{p}_{a}"));
        let wr = |p: &str| ["fx", "fy", "fz", "mx", "my", "mz"].map(|a| format!("{p}_{a}"));
        c.extend(xyz("r"));
        c.extend(quat("q"));
        c.extend(b123("v"));
        c.extend(b123("omega"));
        c.extend(xyz("r_d"));
        c.extend(xyz("e_r"));
        c.extend(quat("e_q"));
        c.extend(b123("e_v"));
        c.extend(b123("e_omega"));
        c.extend(xyz("r_hat"));
        c.extend(b123("v_hat"));
        c.extend(xyz("r_tilde"));
        c.extend(b123("v_tilde"));
        c.extend(wr("tau_cmd"));
        c.extend(wr("tau_app"));
        c.extend(wr("tau_d"));
        c.extend(["e_r_norm", "e_v_norm", "e_eps_norm", "e_omega_norm", "r_tilde_norm", "v_tilde_norm"].map(String::from));
        c
    }

    /// Values in [`Sample::columns`] order; missing estimates are NaN.
    pub fn values(&self) -> Vec<f64> {
        let nan3 = Vector3::repeat(f64::NAN);
        let mut v = Vec::with_capacity(80);
        v.push(self.t);
        let push3 = |v: &mut Vec<f64>, a: &Vector3<f64>| v.extend(a.iter());
        push3(&mut v, &self.x.r);
        v.extend(self.x.q.to_wxyz());
        push3(&mut v, &self.x.v);
        push3(&mut v, &self.x.w);
        push3(&mut v, &self.r_d);
        push3(&mut v, &self.e_r);
        v.extend(self.e_q.to_wxyz());
        push3(&mut v, &self.e_v);
        push3(&mut v, &self.e_w);
        let (rh, vh) = self.est.map_or((nan3, nan3), |e| (e.r_hat, e.v_hat));
        push3(&mut v, &rh);
        push3(&mut v, &vh);
        let rt = self.r_tilde().unwrap_or(nan3);
        let vt = self.v_tilde().unwrap_or(nan3);
        push3(&mut v, &rt);
        push3(&mut v, &vt);
        for w in [&self.tau_cmd, &self.tau_app, &self.tau_d] {
            v.extend(w.to_vector6().iter());
        }
        v.extend([self.e_r.norm(), self.e_v.norm(), self.e_q.eps.norm(), self.e_w.norm(), rt.norm(), vt.norm()]);
        v
    }
}

/// Every sample of a run, in time order.
#[derive(Clone, Debug, Default)]
pub struct Log {
    /// Samples at `t_0, t_0 + dt, ..., t_end`.
    pub samples: Vec<Sample>,
}

impl Log {
    /// An empty log with room for `n` samples.
    pub fn with_capacity(n: usize) -> Self {
        Log { samples: Vec::with_capacity(n) }
    }

    /// The last sample.
    pub fn last(&self) -> Option<&Sample> {
        self.samples.last()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn columns_match_values() {
        let x = PlantState { r: Vector3::zeros(), q: Quat::identity(), v: Vector3::zeros(), w: Vector3::zeros() };
        let rs = crate::reference::Reference::at(&crate::reference::Spiral::paper(), 0.0);
        let s = Sample::new(0.0, &x, &rs, &Vector3::new(1.0, 1.0, 1.0), None, Wrench::zero(), Wrench::zero(), Wrench::zero());
        assert_eq!(Sample::columns().len(), s.values().len());
    }
}
