//! A comparison study: several schemes on one plant over several cases (scenario x limits), run
//! in parallel, with per-run files, per-case figures and one summary table. The main command
//! (`ftauv --model models/kambara.xml`) is the Sec. V study on the MuJoCo plant.
//!
//! Runs are independent: each builds its own plant (and, for MuJoCo, loads its own model; the
//! passive callback is dispatched per thread), so the parallel results equal the sequential ones.

use crate::outputs::error::WriteError;
use std::path::Path;

use rayon::prelude::*;

use crate::sim::experiment::{self, ExperimentError, Outcome, PlantSetup, RunSpec};
use crate::io::output::OutDir;
use crate::outputs::report;
use crate::sim::scenario::Scenario;
use crate::sim::registry::SchemeName;

/// One scenario with its limits, under a label used for directories.
#[derive(Clone, Debug)]
pub struct Case {
    /// Directory name, e.g. `paper-500N`.
    pub label: String,
    /// The scenario (validated).
    pub scenario: Scenario,
}

impl Case {
    /// `base` with the force limit `force_n` (and its other fields unchanged).
    pub(crate) fn with_force_limit(base: &Scenario, force_n: f64) -> Self {
        let mut s = base.clone();
        s.limits.force_n = Some(force_n);
        Case { label: format!("{}-{}N", s.name, force_n), scenario: s }
    }
}

/// The Sec. V cases: `paper` and `paper-disturbed`, each at the paper's limits (500 N / 200 N m
/// per axis) and at a feasible force limit `feasible_force_n`, after `adjust` (CLI overrides).
pub fn paper_cases(feasible_force_n: f64, adjust: impl Fn(&mut Scenario)) -> Vec<Case> {
    let mut cases = vec![];
    for base in [Scenario::paper(), Scenario::paper_disturbed()] {
        let mut b = base.clone();
        adjust(&mut b);
        for f in [500.0, feasible_force_n] {
            cases.push(Case::with_force_limit(&b, f));
        }
    }
    cases
}

/// One run of a study: the index of its case, its specification and how it ended.
pub(crate) type StudyRun = (usize, RunSpec, Result<Outcome, ExperimentError>);

/// Every scheme on every case, in parallel, in case-major, scheme-minor order. A run that fails
/// does not stop the others; only a set-up error (an unreadable model) is returned at once.
pub fn run(plant: &PlantSetup, schemes: &[SchemeName], cases: &[Case]) -> Result<Vec<StudyRun>, ExperimentError> {
    let specs: Vec<(usize, RunSpec)> = cases
        .iter()
        .enumerate()
        .flat_map(|(i, c)| schemes.iter().map(move |s| (i, c, s)))
        .map(|(i, c, s)| RunSpec::new(plant.clone(), s, c.scenario.clone()).map(|spec| (i, spec)))
        .collect::<Result<_, _>>()?;
    Ok(specs
        .into_par_iter()
        .map(|(i, spec)| {
            let r = experiment::run(&spec);
            (i, spec, r)
        })
        .collect())
}

/// Write every run into `<case>/<scheme>/` of `out`: a finished run's files, or a failed run's
/// trajectory up to the failure with its `failure.json`. Returns the outcomes if every run
/// finished, else one line per failed run.
pub fn write_runs(out: &OutDir, cases: &[Case], runs: Vec<StudyRun>) -> Result<Result<Vec<Outcome>, Vec<String>>, WriteError> {
    let mut outcomes = vec![];
    let mut failed = vec![];
    for (i, spec, r) in runs {
        let sub = Path::new(&cases[i].label).join(spec.scheme.name());
        match r {
            Ok(o) => {
                report::write_run(&o, out, &sub)?;
                outcomes.push(o);
            }
            Err(e) => {
                let log = match &e {
                    ExperimentError::Run { log, .. } => log.as_deref(),
                    _ => None,
                };
                let details = report::write_failed_run(&spec, log, out, &sub)?;
                let message = crate::io::error_chain::chain(&e);
                out.put_failure(&sub, &message, details)?;
                failed.push(format!("{}: {message}", sub.display()));
            }
        }
    }
    Ok(if failed.is_empty() { Ok(outcomes) } else { Err(failed) })
}

/// Per-case figures into `out/<case>/`, and the summary table (`summary.md`) and all summaries
/// (`summaries.json`) into `out/`.
pub fn write(out: &OutDir, cases: &[Case], outcomes: &[Outcome]) -> Result<(), WriteError> {
    for case in cases {
        let runs: Vec<&Outcome> = outcomes.iter().filter(|o| o.spec.scenario == case.scenario).collect();
        let dir = Path::new(&case.label);
        let logs: Vec<(&str, &crate::sim::log::Log)> = runs.iter().map(|o| (o.spec.scheme.name(), &o.log)).collect();
        let title = format!("{} on the {} plant", case.label, runs.first().map_or("", |o| o.spec.plant.name()));
        let sc = &case.scenario;
        for ext in ["svg", "png"] {
            out.put(dir.join(format!("trajectory_3d.{ext}")), |p| {
                report::trajectory_3d(p, &format!("trajectory, {title}"), &logs, &sc.reference, sc.duration_s)
            })?;
            out.put(dir.join(format!("error_norms.{ext}")), |p| report::error_norms(p, &format!("error norms, {title}"), &logs))?;
        }
    }
    let refs: Vec<&Outcome> = outcomes.iter().collect();
    out.put_bytes("summary.md", report::markdown_summary(&refs).as_bytes())?;
    let all: Vec<report::Summary> = outcomes.iter().map(report::Summary::of).collect();
    out.put_bytes("summaries.json", (serde_json::to_string_pretty(&all)? + "\n").as_bytes())?;
    Ok(())
}

/// The interactive plots of every case's runs (`report.html`): for each case of `cases`, its
/// runs among `outcomes`, one line per scheme.
pub fn case_plots(cases: &[Case], outcomes: &[Outcome]) -> Vec<report::html::Plot> {
    let mut plots = vec![];
    for case in cases {
        let runs: Vec<(&str, &crate::sim::log::Log)> =
            outcomes.iter().filter(|o| o.spec.scenario == case.scenario).map(|o| (o.spec.scheme.name(), &o.log)).collect();
        if runs.is_empty() {
            continue;
        }
        let plant = outcomes.iter().find(|o| o.spec.scenario == case.scenario).map_or("", |o| o.spec.plant.name());
        plots.extend(report::html::case_plots(&format!("{}, {plant} plant", case.label), &runs));
    }
    plots
}

/// One run of a large study reduced, as soon as it ends, to the numbers the study keeps (so that
/// it holds no logs): `ftauv sampling` and `ftauv noise`.
#[derive(Clone, Debug, Default, serde::Serialize)]
pub struct Reduced {
    /// `None` when it finished; the error otherwise.
    pub failure: Option<String>,
    /// Settle time of `||e_r|| < 0.05 m` (s).
    pub settle_005_s: Option<f64>,
    /// Settle time of `||e_r|| < 0.01 m` (s).
    pub settle_001_s: Option<f64>,
    /// Tail mean `||e_r||` (m).
    pub tail_e_r_m: Option<f64>,
    /// Tail mean `||r~||` (m), `r~ = r - r^` with the true `r`, if the scheme has an observer.
    pub tail_r_tilde_m: Option<f64>,
    /// Tail mean `||v~||` (m/s), likewise.
    pub tail_v_tilde_m_s: Option<f64>,
    /// Share of samples with the commanded force beyond its limit.
    pub saturated_force: Option<f64>,
    /// The applied control's roughness.
    pub roughness: Option<crate::sim::metrics::roughness::Roughness>,
}

impl Reduced {
    /// From how the run ended (its metrics, e.g. [`experiment::run_metrics`]: the run keeps
    /// no log).
    pub fn of(r: Result<crate::sim::metrics::Metrics, ExperimentError>) -> Self {
        match r {
            Ok(m) => Reduced {
                failure: None,
                settle_005_s: m.settle_s.e_r_005,
                settle_001_s: m.settle_s.e_r_001,
                tail_e_r_m: Some(m.tail20_mean.e_r),
                tail_r_tilde_m: m.tail20_mean.r_tilde,
                tail_v_tilde_m_s: m.tail20_mean.v_tilde,
                saturated_force: Some(m.saturated_fraction.force),
                roughness: Some(m.roughness),
            },
            Err(e) => Reduced { failure: Some(crate::io::error_chain::chain(&e)), ..Reduced::default() },
        }
    }
}
