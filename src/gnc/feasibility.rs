//! Is the reference trackable under the actuator limits?
//!
//! On the reference, with perfect tracking (`q = q_d`, `v = v_d = R^T(q_d) r_d_dot`,
//! `omega = omega_d = w_dd`), the nominal model (24)-(25) needs
//! ```text
//!   tau = M nu_dot + C(nu) nu + D(nu) nu + g(q_d),
//!   v_dot = R^T(q_d) r_d_ddot - S(omega) v_d,     omega_dot = w_dd_dot
//! ```
//! (no disturbance). The peak of each body-axis component over the run is compared with the
//! limits: per axis in [`SaturationMode::PerAxis`], in norm in [`SaturationMode::Norm`]. If the
//! steady requirement exceeds a limit the scheme cannot track the reference there, whatever its
//! gains — a property of the scenario, not of a controller.

use nalgebra::Vector3;
use serde::Serialize;

use crate::gnc::control::{Saturation, SaturationMode};
use crate::gnc::reference::Reference;
use crate::model::vehicle::{ForceTerms, VehicleParams};
use crate::base::wrench::Wrench;

/// The steady wrench on the reference and whether the limits allow it.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Feasibility {
    /// Peak `|tau1_i|` needed on the reference, per body axis (N).
    #[serde(rename = "required_force_N")]
    pub required_force_n: [f64; 3],
    /// Peak `|tau2_i|` needed, per body axis (N m).
    #[serde(rename = "required_moment_Nm")]
    pub required_moment_nm: [f64; 3],
    /// Peak `||tau1||` needed (N).
    #[serde(rename = "required_force_norm_N")]
    pub required_force_norm_n: f64,
    /// Peak `||tau2||` needed (N m).
    #[serde(rename = "required_moment_norm_Nm")]
    pub required_moment_norm_nm: f64,
    /// Force limit in force (N), `None` = unlimited.
    #[serde(rename = "limit_force_N")]
    pub limit_force_n: Option<f64>,
    /// Moment limit (N m), `None` = unlimited.
    #[serde(rename = "limit_moment_Nm")]
    pub limit_moment_nm: Option<f64>,
    /// Per axis or norm.
    pub limit_mode: SaturationMode,
    /// Time (s) of the largest force requirement.
    pub worst_force_at_s: f64,
    /// Whether the limits cover the requirement everywhere.
    pub feasible: bool,
}

/// The wrench the nominal model needs for perfect tracking of `reference` at time `t`.
pub(crate) fn steady_wrench(nominal: &VehicleParams, reference: &dyn Reference, t: f64) -> Wrench {
    let rs = reference.at(t);
    let rt = rs.q_d.rot().transpose();
    let v = rt * rs.r_d_dot;
    let w = rs.w_dd;
    let v_dot = rt * rs.r_d_ddot - w.cross(&v);
    let inertia = Wrench::new(nominal.m1.component_mul(&v_dot), nominal.m2.component_mul(&rs.w_dd_dot));
    inertia - ForceTerms::at(nominal, &rs.q_d, &v, &w).total()
}

/// Evaluate the requirement over `[0, duration_s]` every `step_s` seconds.
pub fn assess(
    nominal: &VehicleParams,
    reference: &dyn Reference,
    duration_s: f64,
    step_s: f64,
    limits: &Saturation,
) -> Feasibility {
    let n = (duration_s / step_s).ceil() as usize;
    let (mut f, mut m) = (Vector3::<f64>::zeros(), Vector3::<f64>::zeros());
    let (mut fnorm, mut mnorm, mut worst_t) = (0.0f64, 0.0f64, 0.0);
    for k in 0..=n {
        let t = (k as f64 * step_s).min(duration_s);
        let w = steady_wrench(nominal, reference, t);
        if w.force.amax() > f.amax() {
            worst_t = t;
        }
        f = f.zip_map(&w.force, |a, b| a.max(b.abs()));
        m = m.zip_map(&w.moment, |a, b| a.max(b.abs()));
        fnorm = fnorm.max(w.force.norm());
        mnorm = mnorm.max(w.moment.norm());
    }
    let (need_f, need_m) = match limits.mode {
        SaturationMode::PerAxis => (f.amax(), m.amax()),
        SaturationMode::Norm => (fnorm, mnorm),
    };
    let feasible = limits.force_n.is_none_or(|l| need_f <= l) && limits.moment_nm.is_none_or(|l| need_m <= l);
    Feasibility {
        required_force_n: [f.x, f.y, f.z],
        required_moment_nm: [m.x, m.y, m.z],
        required_force_norm_n: fnorm,
        required_moment_norm_nm: mnorm,
        limit_force_n: limits.force_n,
        limit_moment_nm: limits.moment_nm,
        limit_mode: limits.mode,
        worst_force_at_s: worst_t,
        feasible,
    }
}
