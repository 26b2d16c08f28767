//! Open-loop comparison of the two plants (see [`super`]).

use nalgebra::Vector3;
use rayon::prelude::*;
use serde::Serialize;

use super::tolerances::TOLERANCES;
use crate::model::disturbance::Disturbance;
use crate::sim::experiment::{ExperimentError, PlantKind, PlantSetup};
use crate::model::plant::{Coupling, PlantError, PlantState, StageForces, StageInput};
use crate::model::vehicle::VehicleParams;
use crate::base::wrench::Wrench;

/// The open-loop input: a multi-sine body-frame wrench plus the Sec. V-B disturbance, sized to
/// the vehicle. At the paper's scale (`force_scale = moment_scale = 1`, for Kambara's 500 N and
/// 200 N m limits) the wrench stays within 400 N and 10 N m:
/// ```text
///   tau1 = s_f [300 + 80 sin 0.9t, 60 cos 1.3t, -40 + 30 sin 0.7t]   (N)
///   tau2 = s_m [8 sin 1.1t, -5 cos 0.6t, 6 sin 0.8t]                  (N m)
/// ```
/// [`MultiSine::for_scenario`] sets `s_f = F_max / 500 N`, `s_m = M_max / 200 N m` from a
/// scenario's limits and takes its disturbance scale, so that another vehicle is driven as hard,
/// relative to what it can deliver, as Kambara is.
#[derive(Clone, Copy, Debug)]
pub struct MultiSine {
    /// Factor on the force part.
    pub force_scale: f64,
    /// Factor on the moment part.
    pub moment_scale: f64,
    /// The disturbance added (on, at the scenario's scale).
    pub disturbance: Disturbance,
}

impl Default for MultiSine {
    /// The paper's scale.
    fn default() -> Self {
        MultiSine { force_scale: 1.0, moment_scale: 1.0, disturbance: Disturbance::paper() }
    }
}

impl MultiSine {
    /// Sized to `s`'s limits (the paper's scale when a limit is `none`) and disturbance scale.
    pub fn for_scenario(s: &crate::sim::scenario::Scenario) -> Self {
        MultiSine {
            force_scale: s.limits.force_n.map_or(1.0, |f| f / 500.0),
            moment_scale: s.limits.moment_nm.map_or(1.0, |m| m / 200.0),
            disturbance: Disturbance { enabled: true, ..s.disturbance },
        }
    }

    /// The control part at `t`.
    pub fn control(&self, t: f64) -> Wrench {
        let (f, m) = (self.force_scale, self.moment_scale);
        Wrench::new(
            Vector3::new(300.0 + 80.0 * (0.9 * t).sin(), 60.0 * (1.3 * t).cos(), -40.0 + 30.0 * (0.7 * t).sin()) * f,
            Vector3::new(8.0 * (1.1 * t).sin(), -5.0 * (0.6 * t).cos(), 6.0 * (0.8 * t).sin()) * m,
        )
    }
}

impl StageInput for MultiSine {
    fn forces(&mut self, _: usize, t: f64, _: &PlantState) -> StageForces {
        StageForces { control: self.control(t), disturbance: self.disturbance.at(t) }
    }
}

/// What both plants are driven with: the vehicle, the input and the initial state.
#[derive(Clone, Copy, Debug)]
pub struct OpenLoopCase<'a> {
    /// The vehicle (both plants).
    pub params: &'a VehicleParams,
    /// The input.
    pub input: MultiSine,
    /// The initial state.
    pub x0: PlantState,
    /// The ocean current both plants are in (`None`: still water).
    pub current: Option<&'a crate::model::current::Current>,
}

/// Differences between the plants for one coupling and step.
#[derive(Clone, Debug, Serialize)]
pub struct OpenLoopComparison {
    /// MuJoCo coupling.
    pub coupling: Coupling,
    /// Step (s).
    pub dt: f64,
    /// Duration (s).
    pub duration_s: f64,
    /// `max_t ||r_a - r_m||` (m).
    pub max_pos_err_m: f64,
    /// `||r_a - r_m||` at the end (m).
    pub final_pos_err_m: f64,
    /// `max_t angle(q_a^-1 q_m)` (rad).
    pub max_att_err_rad: f64,
    /// At the end (rad).
    pub final_att_err_rad: f64,
    /// `max_t ||v_a - v_m||` (m/s).
    pub max_v_err: f64,
    /// At the end (m/s).
    pub final_v_err: f64,
    /// `max_t ||omega_a - omega_m||` (rad/s).
    pub max_omega_err: f64,
    /// At the end (rad/s).
    pub final_omega_err: f64,
    /// Observed order of the maximum position difference from this dt to the next smaller one
    /// (`null` for the smallest).
    pub order_pos: Option<f64>,
    /// Same for the attitude.
    pub order_att: Option<f64>,
    /// Same for `v`.
    pub order_v: Option<f64>,
    /// Same for `omega`.
    pub order_omega: Option<f64>,
    /// Whether this entry meets its tolerance (only the dt = 1 ms entries have one).
    pub within_tolerance: Option<bool>,
    /// The differences over time (decimated): `[t, pos, att, v, omega]`.
    #[serde(skip)]
    pub series: Vec<[f64; 5]>,
    /// Positions of both plants over time (decimated), for the figures.
    #[serde(skip)]
    pub paths: (Vec<Vector3<f64>>, Vec<Vector3<f64>>),
}

/// The largest difference of one term along the trajectory.
#[derive(Clone, Debug, Serialize)]
pub struct TermDiff {
    /// Term name (see [`crate::model::plant::TermWrenches`]).
    pub term: &'static str,
    /// `max ||force_a - force_m||` (N).
    pub max_force_diff_n: f64,
    /// `max ||moment_a - moment_m||` (N m).
    pub max_moment_diff_nm: f64,
    /// `max ||force_a||` (N), for scale.
    pub max_force_n: f64,
    /// `max ||moment_a||` (N m), for scale.
    pub max_moment_nm: f64,
}

/// Which force term makes the plants differ, for one coupling.
#[derive(Clone, Debug, Serialize)]
pub struct Breakdown {
    /// Coupling.
    pub coupling: Coupling,
    /// Step (s).
    pub dt: f64,
    /// Number of states compared.
    pub samples: usize,
    /// Each term's largest difference.
    pub terms: Vec<TermDiff>,
    /// `max ||v_dot_a - v_dot_m||` (m/s^2).
    pub max_v_dot_diff: f64,
    /// `max ||omega_dot_a - omega_dot_m||` (rad/s^2).
    pub max_w_dot_diff: f64,
    /// The term with the largest difference relative to its size, or `none` when every term
    /// agrees to rounding (1e-9).
    pub largest: &'static str,
}

fn angle(a: &PlantState, b: &PlantState) -> f64 {
    a.q.conj().mul(&b.q).normalized().angle()
}

/// Simulate the analytic plant and the MuJoCo plant of `setup` under the same input and record
/// their differences (no orders, no tolerance verdict: see [`compare`]).
pub fn simulate(setup: &PlantSetup, case: &OpenLoopCase, dt: f64, duration: f64) -> Result<OpenLoopComparison, ExperimentError> {
    let (params, mut input, x0) = (case.params, case.input, &case.x0);
    let analytic = PlantSetup::analytic();
    let steps = (duration / dt).round() as usize;
    let keep = (steps / 2000).max(1);
    // the analytic trajectory first, then the MuJoCo one against it
    let current = case.current.cloned();
    let reference: Vec<PlantState> = analytic
        .with(params, dt, 0.0, x0, |p| {
            p.set_current(current.clone())?;
            let mut v = Vec::with_capacity(steps + 1);
            v.push(p.state());
            for _ in 0..steps {
                p.step(&mut input)?;
                v.push(p.state());
            }
            Ok::<_, PlantError>(v)
        })?
        .map_err(|source| ExperimentError::Plant { plant: "analytic", source })?;
    let run = setup.with(params, dt, 0.0, x0, |p| {
        p.set_current(current.clone())?;
        let mut out = OpenLoopComparison {
            coupling: setup.coupling,
            dt,
            duration_s: duration,
            max_pos_err_m: 0.0,
            final_pos_err_m: 0.0,
            max_att_err_rad: 0.0,
            final_att_err_rad: 0.0,
            max_v_err: 0.0,
            final_v_err: 0.0,
            max_omega_err: 0.0,
            final_omega_err: 0.0,
            order_pos: None,
            order_att: None,
            order_v: None,
            order_omega: None,
            within_tolerance: None,
            series: vec![],
            paths: (vec![], vec![]),
        };
        for (k, xa) in reference.iter().enumerate() {
            if k > 0 {
                p.step(&mut input)?;
            }
            let xm = p.state();
            let d = [(xa.r - xm.r).norm(), angle(xa, &xm), (xa.v - xm.v).norm(), (xa.w - xm.w).norm()];
            out.max_pos_err_m = out.max_pos_err_m.max(d[0]);
            out.max_att_err_rad = out.max_att_err_rad.max(d[1]);
            out.max_v_err = out.max_v_err.max(d[2]);
            out.max_omega_err = out.max_omega_err.max(d[3]);
            [out.final_pos_err_m, out.final_att_err_rad, out.final_v_err, out.final_omega_err] = d;
            if k % keep == 0 || k == steps {
                out.series.push([k as f64 * dt, d[0], d[1], d[2], d[3]]);
                out.paths.0.push(xa.r);
                out.paths.1.push(xm.r);
            }
        }
        Ok::<_, PlantError>(out)
    })?;
    run.map_err(|source| ExperimentError::Plant { plant: "mujoco", source })
}

/// Open-loop differences for every coupling at dt = 10 ms, 1 ms, 0.1 ms, with observed orders.
pub fn compare(
    model: &PlantSetup,
    couplings: &[Coupling],
    case: &OpenLoopCase,
    duration: f64,
) -> Result<Vec<OpenLoopComparison>, ExperimentError> {
    let dts = [1e-2, 1e-3, 1e-4];
    let cases: Vec<(Coupling, f64)> = couplings.iter().flat_map(|&c| dts.iter().map(move |&dt| (c, dt))).collect();
    let mut out: Vec<OpenLoopComparison> = cases
        .par_iter()
        .map(|&(coupling, dt)| {
            let setup = PlantSetup { kind: PlantKind::Mujoco, coupling, model: model.model.clone(), vehicle: None };
            simulate(&setup, case, dt, duration)
        })
        .collect::<Result<_, _>>()?;
    let order = |a: f64, b: f64, ha: f64, hb: f64| (a > 0.0 && b > 0.0).then(|| (a / b).ln() / (ha / hb).ln());
    for i in 0..out.len() {
        if i + 1 < out.len() && out[i + 1].coupling == out[i].coupling {
            let (a, b) = (&out[i], &out[i + 1]);
            let (oa, ob, oc, od) = (
                order(a.max_pos_err_m, b.max_pos_err_m, a.dt, b.dt),
                order(a.max_att_err_rad, b.max_att_err_rad, a.dt, b.dt),
                order(a.max_v_err, b.max_v_err, a.dt, b.dt),
                order(a.max_omega_err, b.max_omega_err, a.dt, b.dt),
            );
            let e = &mut out[i];
            (e.order_pos, e.order_att, e.order_v, e.order_omega) = (oa, ob, oc, od);
        }
        let e = &mut out[i];
        if (e.dt - TOLERANCES.dt).abs() < 1e-12 && (e.duration_s - TOLERANCES.duration_s).abs() < 1e-9 {
            e.within_tolerance = Some(match e.coupling {
                Coupling::Callback => {
                    e.max_pos_err_m <= TOLERANCES.callback_pos_m && e.max_att_err_rad <= TOLERANCES.callback_att_rad
                }
                Coupling::Xfrc => e.max_pos_err_m <= TOLERANCES.xfrc_pos_m,
            });
        }
    }
    Ok(out)
}

/// The per-term breakdown along the analytic open-loop trajectory at step `dt`, every `every`-th
/// state, for one coupling: each term as MuJoCo and the plugin apply it (read back from MuJoCo)
/// against the analytic plant's. The xfrc coupling holds one wrench over a step, evaluated at a
/// predicted mid-step state; its plugin terms are compared with the analytic terms at the
/// analytic mid-step state, so that what differs is the prediction and the explicit added mass,
/// not the hold's evaluation time. The breakdown is computed in still water (the case's current,
/// if any, is left out: [`TermWrenches`](crate::model::plant::TermWrenches) has no current term).
#[cfg(feature = "mujoco")]
pub fn breakdown(
    model: &PlantSetup,
    coupling: Coupling,
    case: &OpenLoopCase,
    dt: f64,
    duration: f64,
    every: usize,
) -> Result<Breakdown, ExperimentError> {
    let (params, mut input, x0) = (case.params, case.input, &case.x0);
    use crate::model::hydro::Hydro;
    use crate::model::plant::{AnalyticPlant, MujocoPlant, Plant, TERM_NAMES, TermWrenches};
    let file = model.model.as_ref().ok_or(ExperimentError::NeedsModel)?;
    let m = crate::model::mujoco::Model::load(&file.path).map_err(ExperimentError::Model)?;
    let plant_err = |plant, source| ExperimentError::Plant { plant, source };
    let mut mj = MujocoPlant::new(&m, params, coupling, dt, 0.0, x0).map_err(|e| plant_err("mujoco", e))?;
    let hydro: Hydro = mj.hydro().clone();
    let mut an = AnalyticPlant::new(params.clone(), dt, 0.0, *x0).map_err(|e| plant_err("analytic", e))?;
    let steps = (duration / dt).round() as usize;
    let mut diffs: Vec<TermDiff> = TERM_NAMES
        .iter()
        .map(|&term| TermDiff { term, max_force_diff_n: 0.0, max_moment_diff_nm: 0.0, max_force_n: 0.0, max_moment_nm: 0.0 })
        .collect();
    let (mut dv, mut dw, mut samples) = (0f64, 0f64, 0usize);
    let mut prev = an.state();
    for k in 0..=steps {
        let (t, x) = (an.time(), an.state());
        if k % every == 0 && k > 0 {
            // what the analytic plant applies, at the same state; for the xfrc coupling, whose one
            // held plugin wrench stands for the whole step, the plugin's terms are compared with
            // the analytic plant's at its own mid-step state (MuJoCo's own terms, evaluated at
            // every stage, still at the same state)
            let a = TermWrenches::analytic(params, &hydro, &x, &input.forces(0, t, &x));
            let a_mid = match coupling {
                Coupling::Callback => a,
                Coupling::Xfrc => {
                    let mut half = AnalyticPlant::new(params.clone(), 0.5 * dt, t, x).map_err(|e| plant_err("analytic", e))?;
                    half.step(&mut input).map_err(|e| plant_err("analytic", e))?;
                    let xm = half.state();
                    TermWrenches::analytic(params, &hydro, &xm, &input.forces(0, t + 0.5 * dt, &xm))
                }
            };
            let b = mj.terms_at(t, &x, Some(&prev), &mut input).map_err(|e| plant_err("mujoco", e))?;
            for (((d, (name, wa)), (_, wm)), (_, wb)) in diffs.iter_mut().zip(a.named()).zip(a_mid.named()).zip(b.named()) {
                let native = name == "gravity" || name == "rigid_coriolis";
                let wa = if native { wa } else { wm };
                d.max_force_diff_n = d.max_force_diff_n.max((wa.force - wb.force).norm());
                d.max_moment_diff_nm = d.max_moment_diff_nm.max((wa.moment - wb.moment).norm());
                d.max_force_n = d.max_force_n.max(wa.force.norm());
                d.max_moment_nm = d.max_moment_nm.max(wa.moment.norm());
            }
            dv = dv.max((a.v_dot - b.v_dot).norm());
            dw = dw.max((a.w_dot - b.w_dot).norm());
            samples += 1;
        }
        if k < steps {
            prev = x;
            an.step(&mut input).map_err(|e| plant_err("analytic", e))?;
        }
    }
    // relative to each term's size; below 1e-9 the terms agree to rounding
    let rel = |d: &TermDiff| (d.max_force_diff_n / d.max_force_n.max(1.0)).max(d.max_moment_diff_nm / d.max_moment_nm.max(1.0));
    let top = diffs.iter().max_by(|a, b| rel(a).total_cmp(&rel(b)));
    let largest = match top {
        Some(d) if rel(d) > 1e-9 => d.term,
        _ => "none (every term agrees to rounding)",
    };
    Ok(Breakdown { coupling, dt, samples, terms: diffs, max_v_dot_diff: dv, max_w_dot_diff: dw, largest })
}
