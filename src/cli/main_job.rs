//! The main command, `ftauv --model models/kambara.xml`: the paper's Sec. V on the MuJoCo plant
//! — every scheme, without and with disturbances, at the paper's limits and at a feasible limit —
//! printed as one table, with each run's files and per-case figures under `--out`.

use super::choice::choice;
use std::path::PathBuf;

use clap::Args;

use super::shared::Failure;
use super::overrides::Overrides;
use ftauv::sim::experiment::{PlantKind, PlantSetup};
use ftauv::io::output::OutDir;
use ftauv::model::plant::Coupling;
use ftauv::outputs::report;
use ftauv::sim::registry::SchemeName;
use ftauv::studies::study;

/// Options of the main command.
#[derive(Args, Debug)]
pub struct MainArgs {
    /// The MJCF model of the vehicle.
    #[arg(long, default_value = "models/kambara.xml")]
    pub model: PathBuf,
    /// Output directory.
    #[arg(long, default_value = "results")]
    pub out: PathBuf,
    /// MuJoCo coupling (default callback); with `xfrc` the control is sampled at the plant rate
    /// unless `--control-rate` gives another (it cannot be evaluated at every stage).
    #[arg(long, value_parser = choice::<Coupling>())]
    pub coupling: Option<Coupling>,
    /// The feasible force limit compared with the paper's 500 N (N), in (0, 1e6].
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
    let kind = if a.analytic { PlantKind::Analytic } else { PlantKind::Mujoco };
    if a.analytic && a.coupling.is_some() {
        return Err(Failure::Usage(anyhow::anyhow!("--coupling applies to the MuJoCo plant only (drop it or --analytic)")));
    }
    let coupling = a.coupling.unwrap_or(Coupling::Callback);
    let xfrc = kind == PlantKind::Mujoco && coupling == Coupling::Xfrc;
    let cases = super::shared::paper_cases(a.feasible_force, &a.overrides, xfrc)?;
    let plant = PlantSetup::new(kind, coupling, Some(&a.model)).map_err(super::shared::experiment_failure)?;
    let schemes = SchemeName::PAPER;
    let dir = OutDir::open(&a.out).map_err(super::shared::output_failure)?;
    ftauv::errln!(
        "running {} schemes x {} cases on the {} plant ({}), {} s each ...",
        schemes.len(),
        cases.len(),
        plant.name(),
        if kind == PlantKind::Mujoco { coupling.name() } else { "RK4" },
        cases[0].scenario.duration_s
    );
    let t0 = std::time::Instant::now();
    let (dir, outcomes) = super::shared::run_study(dir, &plant, &schemes, &cases, a.overrides.strict_gains)?;
    let elapsed = t0.elapsed();
    study::write(&dir, &cases, &outcomes).map_err(Failure::runtime)?;
    // the interactive page: summary.md's table and every run's plots
    let refs: Vec<&ftauv::sim::experiment::Outcome> = outcomes.iter().collect();
    let footer = outcomes.first().map_or(String::new(), |o| o.provenance.footer());
    let page = ftauv::outputs::report::html::page(
        "ftauv: the paper's Sec. V study on the MuJoCo plant",
        &ftauv::outputs::report::markdown_summary(&refs),
        &study::case_plots(&cases, &outcomes),
        &footer,
    )
    .map_err(Failure::runtime)?;
    dir.put_bytes("report.html", page.as_bytes()).map_err(Failure::runtime)?;
    dir.finish().map_err(Failure::runtime)?;
    let refs: Vec<_> = outcomes.iter().collect();
    ftauv::out!("{}", report::summary_table(&refs));
    let mut seen = vec![];
    for o in &outcomes {
        let l = o.spec.scenario.limits.force_n;
        if !seen.contains(&l) {
            seen.push(l);
            ftauv::outln!("{}", report::feasibility_line(o));
        }
    }
    for w in outcomes.iter().filter_map(report::chatter_warning) {
        ftauv::errln!("{w}");
    }
    ftauv::outln!(
        "{} runs in {:.1} s; wrote {}/summary.md, report.html, summaries.json, manifest.json and <case>/<scheme>/{{timeseries.csv, summary.json, scenario.toml}}, <case>/{{trajectory_3d, error_norms}}.{{svg, png}}",
        outcomes.len(),
        elapsed.as_secs_f64(),
        a.out.display()
    );
    Ok(())
}
