//! `ftauv run`: one scheme, one plant, one scenario.

use std::path::PathBuf;

use clap::Args;

use super::plant_args::PlantArgs;
use super::{Failure, Overrides};
use crate::experiment::{self, ExperimentError, RunSpec};
use crate::report;
use crate::scenario::Scenario;
use crate::scheme::SchemeKind;

/// Arguments of `run`.
#[derive(Args, Debug)]
pub struct RunArgs {
    /// Plant options.
    #[command(flatten)]
    pub plant: PlantArgs,
    /// Control scheme.
    #[arg(long, value_enum, default_value = "ft-output")]
    pub scheme: SchemeKind,
    /// `paper`, `paper-disturbed`, or a scenario .toml file.
    #[arg(long, default_value = "paper")]
    pub scenario: String,
    /// Output directory (default: results/<scenario>-<plant>-<scheme>).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Scenario overrides.
    #[command(flatten)]
    pub overrides: Overrides,
}

/// Load, override and validate a scenario.
pub fn scenario(spec: &str, o: &Overrides) -> Result<Scenario, Failure> {
    let mut s = Scenario::load(spec).map_err(|e| Failure::Usage(e.into()))?;
    o.apply(&mut s);
    s.validate().map_err(|e| Failure::Usage(e.into()))?;
    Ok(s)
}

/// Map an experiment error to a failure: set-up errors are the user's, run errors are runtime.
pub fn failure(e: ExperimentError) -> Failure {
    match e {
        ExperimentError::Run { .. } => Failure::Runtime(e.into()),
        _ => Failure::Usage(e.into()),
    }
}

/// Run it.
pub fn run(a: &RunArgs) -> Result<(), Failure> {
    let sc = scenario(&a.scenario, &a.overrides)?;
    let out = a
        .out
        .clone()
        .unwrap_or_else(|| PathBuf::from(format!("results/{}-{}-{}", sc.name, a.plant.plant.name(), a.scheme.name())));
    let setup = a.plant.setup()?;
    let spec = RunSpec::new(setup, a.scheme, sc).map_err(failure)?;
    let outcome = experiment::run(&spec).map_err(failure)?;
    report::write_run(&outcome, &out).map_err(Failure::Runtime)?;
    print!("{}", report::summary_table(&[&outcome]));
    println!("{}", report::feasibility_line(&outcome));
    println!("wrote {}/{{timeseries.csv, summary.json, scenario.toml}}", out.display());
    Ok(())
}
