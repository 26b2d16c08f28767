//! Closed-loop comparison of the two plants (see [`super`]): each scheme on each scenario, once on
//! the analytic plant and once on MuJoCo, with the same control timing (`callback`: at every RK4
//! stage; `xfrc`: sampled at the plant rate, as that coupling requires).
//!
//! **Sensitivity.** A closed loop in a saturated limit cycle (for instance the finite-time state
//! feedback on lagging thrusters) amplifies any difference, rounding included: its metrics then say
//! nothing about the plants. So each case also runs the analytic plant from an initial position
//! moved by 1 nm; when that run's metrics differ from the unmoved run's beyond the tolerance, the
//! case is reported as **sensitive** and does not count in the verdict (the open loop and the
//! per-term breakdown are the plant check there).

use serde::Serialize;

use super::tolerances::TOLERANCES;
use crate::sim::experiment::{self, ExperimentError, Outcome, PlantKind, PlantSetup, RunSpec};
use crate::sim::metrics::Metrics;
use crate::model::plant::Coupling;
use crate::sim::scenario::{ControlTiming, Scenario};
use crate::sim::registry::SchemeName;
use rayon::prelude::*;

/// One metric on both plants.
#[derive(Clone, Debug, Serialize)]
pub struct MetricDiff {
    /// Metric name (`settle_s.e_r<0.05`, `tail20_mean.e_r`, ...).
    pub metric: String,
    /// Analytic plant (`null`: never settled / not applicable).
    pub analytic: Option<f64>,
    /// MuJoCo plant.
    pub mujoco: Option<f64>,
    /// `mujoco - analytic`.
    pub diff: Option<f64>,
    /// Within 5 % or 1e-3 absolute (both `null` counts as agreeing).
    pub within_tolerance: bool,
}

/// One scheme and scenario on both plants.
#[derive(Clone, Debug, Serialize)]
pub struct ClosedLoopComparison {
    /// Scheme.
    pub scheme: crate::sim::registry::SchemeName,
    /// Scenario name.
    pub scenario: String,
    /// Coupling of the MuJoCo run.
    pub coupling: Coupling,
    /// Control timing of both runs.
    pub control: ControlTiming,
    /// Metric by metric.
    pub metrics: Vec<MetricDiff>,
    /// Every metric within tolerance.
    pub within_tolerance: bool,
    /// The analytic run itself moves beyond the tolerance when its initial position moves by
    /// 1 nm: the closed loop amplifies rounding, and the case is left out of the verdict.
    pub sensitive: bool,
}

impl ClosedLoopComparison {
    /// Whether the case passes: within tolerance, or too sensitive to compare plants.
    pub fn passes(&self) -> bool {
        self.within_tolerance || self.sensitive
    }
}

/// How far the sensitivity run's initial position is moved (m, along north).
pub(crate) const NUDGE_M: f64 = 1e-9;

fn agree(a: Option<f64>, m: Option<f64>) -> bool {
    match (a, m) {
        (None, None) => true,
        (Some(a), Some(m)) => {
            (a - m).abs() <= (TOLERANCES.closed_loop_rel * a.abs().max(m.abs())).max(TOLERANCES.closed_loop_abs)
        }
        _ => false,
    }
}

/// The compared metrics of a run, by name.
pub(crate) fn named_metrics(m: &Metrics) -> Vec<(String, Option<f64>)> {
    let mut v = vec![
        ("settle_s.e_r<0.05".to_string(), m.settle_s.e_r_005),
        ("settle_s.e_r<0.01".to_string(), m.settle_s.e_r_001),
        ("settle_s.r_tilde<0.01".to_string(), m.settle_s.r_tilde_001),
        ("settle_s.v_tilde<0.01".to_string(), m.settle_s.v_tilde_001),
    ];
    for (block, t) in [("tail20_mean", &m.tail20_mean), ("tail20_max", &m.tail20_max)] {
        for (k, x) in [
            ("e_r", Some(t.e_r)),
            ("e_v", Some(t.e_v)),
            ("e_eps", Some(t.e_eps)),
            ("e_omega", Some(t.e_omega)),
            ("r_tilde", t.r_tilde),
            ("v_tilde", t.v_tilde),
        ] {
            v.push((format!("{block}.{k}"), x));
        }
    }
    v
}

/// Side by side.
pub fn compare_outcomes(a: &Outcome, m: &Outcome) -> ClosedLoopComparison {
    let metrics: Vec<MetricDiff> = named_metrics(&a.metrics)
        .into_iter()
        .zip(named_metrics(&m.metrics))
        .map(|((metric, va), (_, vm))| MetricDiff {
            metric,
            analytic: va,
            mujoco: vm,
            diff: va.zip(vm).map(|(a, m)| m - a),
            within_tolerance: agree(va, vm),
        })
        .collect();
    ClosedLoopComparison {
        scheme: a.spec.scheme.clone(),
        scenario: a.spec.scenario.name.clone(),
        coupling: m.spec.plant.coupling,
        control: a.spec.scenario.control,
        within_tolerance: metrics.iter().all(|d| d.within_tolerance),
        metrics,
        sensitive: false,
    }
}

/// Every scheme on each of `scenarios` (after `adjust`), for each coupling, on both plants.
pub fn compare(
    model: &PlantSetup,
    couplings: &[Coupling],
    scenarios: &[Scenario],
    schemes: &[SchemeName],
    adjust: impl Fn(&mut Scenario) + Sync,
) -> Result<Vec<ClosedLoopComparison>, ExperimentError> {
    let mut jobs = vec![];
    for &coupling in couplings {
        for base in scenarios {
            for scheme in schemes {
                let mut sc = base.clone();
                adjust(&mut sc);
                if coupling == Coupling::Xfrc {
                    sc.control = ControlTiming::Sampled { rate_hz: 1.0 / sc.dt_s, discretization: Default::default() };
                }
                let mj = PlantSetup { kind: PlantKind::Mujoco, coupling, model: model.model.clone(), vehicle: None };
                let an = PlantSetup { kind: PlantKind::Analytic, coupling, model: model.model.clone(), vehicle: None };
                let mut nudged = sc.clone();
                nudged.initial.r[0] += NUDGE_M;
                jobs.push((
                    RunSpec::new(an.clone(), scheme, sc.clone())?,
                    RunSpec::new(mj, scheme, sc)?,
                    RunSpec::new(an, scheme, nudged)?,
                ));
            }
        }
    }
    let specs: Vec<&RunSpec> = jobs.iter().flat_map(|(a, m, n)| [a, m, n]).collect();
    let outcomes: Vec<Outcome> = specs.par_iter().map(|s| experiment::run(s)).collect::<Result<_, _>>()?;
    Ok(outcomes
        .chunks(3)
        .map(|p| {
            let mut c = compare_outcomes(&p[0], &p[1]);
            c.sensitive = !compare_outcomes(&p[0], &p[2]).within_tolerance;
            c
        })
        .collect())
}
