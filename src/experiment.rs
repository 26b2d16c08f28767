//! One simulation run from its specification: builds the true vehicle (nominal parameters
//! perturbed by the scenario's uncertainty), the plant, the scheme (always on the nominal
//! parameters) and the reference; runs the closed loop; computes metrics, feasibility and
//! provenance.

use std::sync::Arc;

use serde::Serialize;

use crate::feasibility::{self, Feasibility};
use crate::log::Log;
use crate::metrics::Metrics;
use crate::plant::{AnalyticPlant, Plant, PlantError};
use crate::provenance::Provenance;
use crate::reference::Reference;
use crate::runner::{LoopConfig, RunError, run_loop};
use crate::scenario::Scenario;
use crate::scheme::{FtOutputFeedback, FtStateFeedback, Scheme, SchemeKind};
use crate::vehicle::{UncertaintyError, VehicleParams};

/// Which plant to simulate.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, clap::ValueEnum)]
#[serde(rename_all = "kebab-case")]
pub enum PlantKind {
    /// Pure-Rust RK4 integration of (24)-(25).
    Analytic,
}

impl PlantKind {
    /// Output name.
    pub fn name(&self) -> &'static str {
        match self {
            PlantKind::Analytic => "analytic",
        }
    }
}

/// Everything that determines a run (hashed into the provenance).
#[derive(Clone, Debug, Serialize)]
pub struct RunSpec {
    /// Plant.
    pub plant: PlantKind,
    /// Scheme.
    pub scheme: SchemeKind,
    /// Scenario (validated).
    pub scenario: Scenario,
    /// Nominal vehicle parameters (the model the controller uses; the plant's are perturbed).
    pub nominal: VehicleParams,
}

/// The result of a run.
#[derive(Clone, Debug)]
pub struct Outcome {
    /// What was run.
    pub spec: RunSpec,
    /// The true plant parameters.
    pub true_params: VehicleParams,
    /// Every sample.
    pub log: Log,
    /// Metrics from the log.
    pub metrics: Metrics,
    /// Feasibility of the reference under the limits.
    pub feasibility: Feasibility,
    /// What produced it.
    pub provenance: Provenance,
}

/// A run that could not be set up or did not finish.
#[derive(Debug, thiserror::Error)]
pub enum ExperimentError {
    /// Bad uncertainty.
    #[error(transparent)]
    Uncertainty(#[from] UncertaintyError),
    /// The plant could not be built.
    #[error("cannot build the {plant} plant")]
    Plant {
        /// Plant name.
        plant: &'static str,
        /// Cause.
        source: PlantError,
    },
    /// The run failed.
    #[error("{scheme} on the {plant} plant, scenario `{scenario}`")]
    Run {
        /// Scheme name.
        scheme: &'static str,
        /// Plant name.
        plant: &'static str,
        /// Scenario name.
        scenario: String,
        /// Cause.
        source: RunError,
    },
}

fn drive<S: Scheme>(
    plant: &mut dyn Plant,
    mut scheme: S,
    spec: &RunSpec,
    reference: &Arc<dyn Reference>,
) -> Result<Log, RunError> {
    let sc = &spec.scenario;
    let cfg = LoopConfig {
        steps: sc.steps(),
        timing: sc.control,
        saturation: sc.limits,
        disturbance: sc.disturbance,
        observer_init: sc.observer_init(),
        reference,
        nominal_m1: spec.nominal.m1,
    };
    run_loop(plant, &mut scheme, &cfg)
}

/// Run `scheme` on `plant` (already in its initial state) for the scenario of `spec`.
pub fn run_on(plant: &mut dyn Plant, spec: &RunSpec) -> Result<Log, RunError> {
    let reference: Arc<dyn Reference> = Arc::new(spec.scenario.reference.clone());
    let (g, nom) = (&spec.scenario.gains, &spec.nominal);
    match spec.scheme {
        SchemeKind::FtOutput => drive(plant, FtOutputFeedback::new(g, nom), spec, &reference),
        SchemeKind::FtState => drive(plant, FtStateFeedback::new(g, nom), spec, &reference),
    }
}

/// Build the plant for `spec` with the true parameters.
pub fn build_plant(spec: &RunSpec, true_params: &VehicleParams) -> Result<Box<dyn Plant>, ExperimentError> {
    let sc = &spec.scenario;
    match spec.plant {
        PlantKind::Analytic => AnalyticPlant::new(true_params.clone(), sc.dt_s, 0.0, sc.initial_state())
            .map(|p| Box::new(p) as Box<dyn Plant>)
            .map_err(|source| ExperimentError::Plant { plant: "analytic", source }),
    }
}

/// Run a specification end to end.
pub fn run(spec: &RunSpec) -> Result<Outcome, ExperimentError> {
    let sc = &spec.scenario;
    let true_params = sc.uncertainty.apply(&spec.nominal)?;
    let mut plant = build_plant(spec, &true_params)?;
    let log = run_on(plant.as_mut(), spec).map_err(|source| ExperimentError::Run {
        scheme: spec.scheme.name(),
        plant: spec.plant.name(),
        scenario: sc.name.clone(),
        source,
    })?;
    let metrics = Metrics::from_log(&log, &sc.limits);
    let reference = sc.reference.clone();
    let feasibility = feasibility::assess(&spec.nominal, &reference, sc.duration_s, 0.01, &sc.limits);
    let provenance = Provenance::new(spec, sc.uncertainty.seed());
    Ok(Outcome { spec: spec.clone(), true_params, log, metrics, feasibility, provenance })
}
