//! The main command, `ftauv --model models/kambara.xml`: the paper's Sec. V on the MuJoCo plant
//! — every scheme, without and with disturbances, at the paper's limits and at a feasible limit —
//! printed as one table, with each run's files and per-case figures under `--out`.

use std::path::PathBuf;

use clap::Args;

use super::{Failure, Overrides};
use crate::experiment::{PlantKind, PlantSetup};
use crate::plant::Coupling;
use crate::report;
use crate::scenario::ControlTiming;
use crate::scheme::SchemeKind;
use crate::study;

/// Options of the main command.
#[derive(Args, Debug)]
pub struct MainArgs {
    /// The MJCF model of the vehicle.
    #[arg(long, default_value = "models/kambara.xml")]
    pub model: PathBuf,
    /// Output directory.
    #[arg(long, default_value = "results")]
    pub out: PathBuf,
    /// MuJoCo coupling; with `xfrc` the control is sampled at the plant rate (it cannot be
    /// evaluated at every stage).
    #[arg(long, value_enum, default_value = "callback")]
    pub coupling: Coupling,
    /// The feasible force limit compared with the paper's 500 N (N).
    #[arg(long, default_value_t = 1000.0)]
    pub feasible_force: f64,
    /// Run on the analytic plant instead (same cases; for a quick look without MuJoCo).
    #[arg(long)]
    pub analytic: bool,
    /// Scenario overrides, applied to every case (limits are set per case).
    #[command(flatten)]
    pub overrides: Overrides,
}

/// Run the study.
pub fn main_job(a: &MainArgs) -> Result<(), Failure> {
    if !(a.feasible_force.is_finite() && a.feasible_force > 0.0) {
        return Err(Failure::Usage(anyhow::anyhow!("--feasible-force {} must be positive", a.feasible_force)));
    }
    let kind = if a.analytic { PlantKind::Analytic } else { PlantKind::Mujoco };
    let plant = PlantSetup::new(kind, a.coupling, Some(&a.model)).map_err(super::run::failure)?;
    let xfrc = kind == PlantKind::Mujoco && a.coupling == Coupling::Xfrc;
    let cases = study::paper_cases(a.feasible_force, |s| {
        a.overrides.apply(s);
        if xfrc && s.control == ControlTiming::Continuous {
            s.control = ControlTiming::Sampled { rate_hz: 1.0 / s.dt_s };
        }
    });
    for c in &cases {
        c.scenario.validate().map_err(|e| Failure::Usage(e.into()))?;
    }
    let schemes = SchemeKind::ALL;
    eprintln!(
        "running {} schemes x {} cases on the {} plant ({}), {} s each ...",
        schemes.len(),
        cases.len(),
        plant.name(),
        if kind == PlantKind::Mujoco { a.coupling.name() } else { "RK4" },
        cases[0].scenario.duration_s
    );
    let t0 = std::time::Instant::now();
    let outcomes = study::run(&plant, &schemes, &cases).map_err(super::run::failure)?;
    let elapsed = t0.elapsed();
    study::write(&a.out, &cases, &outcomes).map_err(Failure::Runtime)?;
    let refs: Vec<_> = outcomes.iter().collect();
    print!("{}", report::summary_table(&refs));
    let mut seen = vec![];
    for o in &outcomes {
        let l = o.spec.scenario.limits.force_n;
        if !seen.contains(&l) {
            seen.push(l);
            println!("{}", report::feasibility_line(o));
        }
    }
    println!(
        "{} runs in {:.1} s; wrote {}/summary.md, summaries.json and <case>/<scheme>/{{timeseries.csv, summary.json, scenario.toml}}, <case>/{{trajectory_3d.png, error_norms.png}}",
        outcomes.len(),
        elapsed.as_secs_f64(),
        a.out.display()
    );
    Ok(())
}
