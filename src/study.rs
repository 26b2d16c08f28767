//! A comparison study: several schemes on one plant over several cases (scenario x limits), run
//! in parallel, with per-run files, per-case figures and one summary table. The main command
//! (`ftauv --model models/kambara.xml`) is the Sec. V study on the MuJoCo plant.
//!
//! Runs are independent: each builds its own plant (and, for MuJoCo, loads its own model; the
//! passive callback is dispatched per thread), so the parallel results equal the sequential ones.

use std::path::Path;

use anyhow::Context;
use rayon::prelude::*;

use crate::experiment::{self, ExperimentError, Outcome, PlantSetup, RunSpec};
use crate::report;
use crate::scenario::Scenario;
use crate::scheme::SchemeKind;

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
    pub fn with_force_limit(base: &Scenario, force_n: f64) -> Self {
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

/// Every scheme on every case, in parallel; outcomes in case-major, scheme-minor order.
pub fn run(plant: &PlantSetup, schemes: &[SchemeKind], cases: &[Case]) -> Result<Vec<Outcome>, ExperimentError> {
    let specs: Vec<RunSpec> = cases
        .iter()
        .flat_map(|c| schemes.iter().map(move |&s| (c, s)))
        .map(|(c, s)| RunSpec::new(plant.clone(), s, c.scenario.clone()))
        .collect::<Result<_, _>>()?;
    specs.par_iter().map(experiment::run).collect()
}

/// Write each run into `out/<case>/<scheme>/`, per-case figures into `out/<case>/`, and the
/// summary table (`summary.md`) and all summaries (`summaries.json`) into `out/`.
pub fn write(out: &Path, cases: &[Case], outcomes: &[Outcome]) -> anyhow::Result<()> {
    std::fs::create_dir_all(out).with_context(|| format!("cannot create {}", out.display()))?;
    for case in cases {
        let runs: Vec<&Outcome> = outcomes.iter().filter(|o| o.spec.scenario == case.scenario).collect();
        let dir = out.join(&case.label);
        for o in &runs {
            report::write_run(o, &dir.join(o.spec.scheme.name()))?;
        }
        let logs: Vec<(&str, &crate::log::Log)> = runs.iter().map(|o| (o.spec.scheme.name(), &o.log)).collect();
        let title = format!("{} on the {} plant", case.label, runs.first().map_or("", |o| o.spec.plant.name()));
        let sc = &case.scenario;
        report::trajectory_3d(
            &dir.join("trajectory_3d.png"),
            &format!("trajectory, {title}"),
            &logs,
            &sc.reference,
            sc.duration_s,
        )?;
        report::error_norms(&dir.join("error_norms.png"), &format!("error norms, {title}"), &logs)?;
    }
    let refs: Vec<&Outcome> = outcomes.iter().collect();
    std::fs::write(out.join("summary.md"), report::markdown_summary(&refs))?;
    let all: Vec<report::Summary> = outcomes.iter().map(report::Summary::of).collect();
    std::fs::write(out.join("summaries.json"), serde_json::to_string_pretty(&all)? + "\n")?;
    Ok(())
}
