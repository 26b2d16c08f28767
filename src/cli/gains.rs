//! `ftauv gains`: the lower bounds of Theorems 1, 2, 4 from a scenario's structural parameters and
//! initial observer error, beside the paper's Table I.

use clap::Args;

use super::shared::Failure;
use ftauv::gnc::control::gains::{Bounds, ObserverErrorBound};
use ftauv::outputs::report;
use ftauv::sim::scenario::Scenario;
use ftauv::model::vehicle::VehicleParams;

/// Arguments of `gains`.
#[derive(Args, Debug)]
pub struct GainsArgs {
    /// Scenario whose gains and initial conditions are used.
    #[arg(long, default_value = "paper")]
    pub scenario: String,
    /// Use this bound on the observer error instead of the one from the initial conditions
    /// (the initial error needs the unmeasured v(0); in practice one has a bound).
    #[arg(long)]
    pub phi1: Option<f64>,
    /// The vehicle (`vehicles/*.toml`; default: Kambara's Sec. V values).
    #[arg(long, conflicts_with = "model")]
    pub vehicle: Option<std::path::PathBuf>,
    /// Or the vehicle of an MJCF model.
    #[arg(long)]
    pub model: Option<std::path::PathBuf>,
    /// Print JSON instead of a table.
    #[arg(long)]
    pub json: bool,
}

/// Print the bounds.
pub fn gains(a: &GainsArgs) -> Result<(), Failure> {
    let sc = Scenario::load(&a.scenario).map_err(|e| Failure::Usage(e.into()))?;
    let nominal = match (&a.vehicle, &a.model) {
        (Some(v), _) => VehicleParams::from_file(v).map_err(|e| Failure::Usage(e.into()))?,
        (None, Some(m)) => {
            ftauv::sim::experiment::PlantSetup::new(ftauv::sim::experiment::PlantKind::Analytic, ftauv::model::plant::Coupling::Callback, Some(m))
                .and_then(|s| s.nominal())
                .map_err(super::shared::experiment_failure)?
        }
        (None, None) => VehicleParams::kambara(),
    };
    let err = match a.phi1 {
        Some(p) => ObserverErrorBound::Phi1(p),
        None => sc.observer_error(&nominal),
    };
    let b = Bounds::compute(&sc.scheme.finite_time, &nominal.m1, &err).map_err(|e| Failure::Usage(e.into()))?;
    if a.json {
        ftauv::outln!("{}", serde_json::to_string_pretty(&b).map_err(|e| Failure::Runtime(e.into()))?);
    } else {
        ftauv::out!("{}", report::print_gains(&sc.scheme.finite_time, &b));
    }
    Ok(())
}
