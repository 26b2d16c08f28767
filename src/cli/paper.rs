//! `ftauv paper --plant analytic|mujoco [--model FILE] [--out DIR]`: the paper's comparison — the
//! finite-time scheme against the backstepping baseline, without and with disturbances, at the
//! paper's limits and at a feasible limit — as a report directory (`report.md`, Figs. 2-14 in PNG
//! and SVG per case, each run's files).

use std::path::PathBuf;

use clap::Args;

use super::plant_args::PlantArgs;
use super::{Failure, Overrides};
use crate::report::{paper_figures, paper_report};
use crate::scheme::SchemeKind;
use crate::study;

/// Arguments of `paper`.
#[derive(Args, Debug)]
pub struct PaperArgs {
    /// Plant options.
    #[command(flatten)]
    pub plant: PlantArgs,
    /// Report directory.
    #[arg(long, default_value = "results/paper")]
    pub out: PathBuf,
    /// The feasible force limit compared with the paper's 500 N (N).
    #[arg(long, default_value_t = 1000.0)]
    pub feasible_force: f64,
    /// Scenario overrides (limits are set per case).
    #[command(flatten)]
    pub overrides: Overrides,
}

/// Run the study and write the report.
pub fn paper(a: &PaperArgs) -> Result<(), Failure> {
    if !(a.feasible_force.is_finite() && a.feasible_force > 0.0) {
        return Err(Failure::Usage(anyhow::anyhow!("--feasible-force {} must be positive", a.feasible_force)));
    }
    let plant = a.plant.setup()?;
    let xfrc = a.plant.needs_sampled_control();
    let cases = study::paper_cases(a.feasible_force, |s| {
        a.overrides.apply(s);
        if xfrc && s.control == crate::scenario::ControlTiming::Continuous {
            s.control = crate::scenario::ControlTiming::Sampled { rate_hz: 1.0 / s.dt_s };
        }
    });
    for c in &cases {
        c.scenario.validate().map_err(|e| Failure::Usage(e.into()))?;
    }
    let schemes = [SchemeKind::FtOutput, SchemeKind::Backstepping];
    eprintln!("running finite-time vs backstepping in {} cases on the {} plant ...", cases.len(), plant.name());
    let outcomes = study::run(&plant, &schemes, &cases).map_err(super::run::failure)?;
    study::write(&a.out, &cases, &outcomes).map_err(Failure::Runtime)?;
    let labels: Vec<(String, bool)> = cases.iter().map(|c| (c.label.clone(), c.scenario.disturbance.enabled)).collect();
    let pairs = paper_report::pair(&labels, &outcomes);
    let mut figures = vec![];
    for c in &pairs {
        let dir = a.out.join(c.label).join("figures");
        paper_figures::write(&dir, c.label, c.ft, c.bs, c.disturbed).map_err(Failure::Runtime)?;
        figures.push(format!("`{}/figures/`: Figs. {} (PNG and SVG)", c.label, if c.disturbed { "8-14" } else { "2-7 and 10" }));
    }
    let md = paper_report::markdown(plant.name(), &pairs, &figures);
    std::fs::write(a.out.join("report.md"), &md).map_err(|e| Failure::Runtime(e.into()))?;
    let refs: Vec<_> = outcomes.iter().collect();
    print!("{}", crate::report::summary_table(&refs));
    for c in &pairs {
        println!("{}", paper_report::claims(c));
    }
    println!("wrote {}/report.md and the figures under {}/<case>/figures/", a.out.display(), a.out.display());
    Ok(())
}
