//! One simulation run from its specification: builds the true vehicle (nominal parameters
//! perturbed by the scenario's uncertainty), the plant, the scheme (always on the nominal
//! parameters) and the reference; runs the closed loop; computes metrics, feasibility and
//! provenance.

use std::path::{Path, PathBuf};
use std::sync::Arc;

use serde::Serialize;

use crate::gnc::feasibility::{self, Feasibility};
use crate::sim::log::Log;
use crate::sim::metrics::Metrics;
use crate::model::plant::{AnalyticPlant, Coupling, Plant, PlantError, PlantState};
use crate::io::provenance::{Provenance, sha256_hex};
use crate::gnc::reference::Reference;
use crate::sim::runner::{LoopConfig, RunError};
use crate::base::choice::Choice;
use crate::sim::scenario::Scenario;
use crate::sim::registry;
use crate::sim::registry::SchemeName;
use crate::model::vehicle::{UncertaintyError, VehicleParams};

/// Which plant to simulate.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum PlantKind {
    /// Pure-Rust RK4 integration of (24)-(25).
    Analytic,
    /// MuJoCo 2.2's rigid-body step with the Rust hydrodynamics plugin.
    Mujoco,
}

impl Choice for PlantKind {
    const CHOICES: &'static [(Self, &'static str, &'static str)] = &[
        (PlantKind::Analytic, PlantKind::Analytic.name(), "Pure-Rust RK4 integration of (24)-(25)"),
        (PlantKind::Mujoco, PlantKind::Mujoco.name(), "MuJoCo 2.2's rigid-body step with the Rust hydrodynamics plugin"),
    ];
}

impl PlantKind {
    /// Output name.
    pub const fn name(&self) -> &'static str {
        match self {
            PlantKind::Analytic => "analytic",
            PlantKind::Mujoco => "mujoco",
        }
    }
}

/// An MJCF file, with the SHA-256 of its content (for provenance).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ModelFile {
    /// Path as given.
    pub path: PathBuf,
    /// SHA-256 of the file's bytes.
    pub sha256: String,
}

impl ModelFile {
    /// Check and hash a model file: the SHA-256 of its bytes, followed by those of the files it
    /// includes, if any (each a regular file of bounded size, `crate::io::input::mjcf_files`).
    pub fn open(path: &Path) -> Result<Self, ExperimentError> {
        let err = |e: crate::io::input::InputError| ExperimentError::ModelFile { path: e.path, message: e.message };
        let files = crate::io::input::mjcf_files::model_files(path).map_err(err)?;
        let mut bytes = vec![];
        for f in std::iter::once(path).chain(files.iter().skip(1).map(|p| p.as_path())) {
            bytes.extend(crate::io::input::read_capped(f, crate::io::input::MAX_MODEL_BYTES, "model file").map_err(err)?);
        }
        Ok(ModelFile { path: path.to_path_buf(), sha256: sha256_hex(&bytes) })
    }
}

/// A plant to build: kind, MuJoCo coupling, and the model file (required for MuJoCo; for the
/// analytic plant it only supplies the nominal parameters).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct PlantSetup {
    /// Which plant.
    pub kind: PlantKind,
    /// MuJoCo coupling (ignored by the analytic plant).
    pub coupling: Coupling,
    /// The MJCF file.
    pub model: Option<ModelFile>,
    /// A vehicle file (`vehicles/*.toml`) giving the nominal vehicle of the analytic plant.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub vehicle: Option<VehicleRef>,
}

/// A vehicle file, with the SHA-256 of its content (for provenance).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct VehicleRef {
    /// Path as given.
    pub path: PathBuf,
    /// SHA-256 of the file's bytes.
    pub sha256: String,
}

impl PlantSetup {
    /// The analytic plant with Kambara's built-in parameters.
    pub fn analytic() -> Self {
        PlantSetup { kind: PlantKind::Analytic, coupling: Coupling::Callback, model: None, vehicle: None }
    }

    /// The analytic plant of the vehicle in `path` (a `vehicles/*.toml` file), checked.
    pub fn with_vehicle_file(mut self, path: &Path) -> Result<Self, ExperimentError> {
        if self.kind == PlantKind::Mujoco || self.model.is_some() {
            return Err(ExperimentError::VehicleTwice);
        }
        VehicleParams::from_file(path).map_err(ExperimentError::Vehicle)?;
        let bytes = crate::io::input::read_capped(path, crate::io::input::MAX_TOML_BYTES, "vehicle file")
            .map_err(|e| ExperimentError::Vehicle(e.into()))?;
        self.vehicle = Some(VehicleRef { path: path.to_path_buf(), sha256: sha256_hex(&bytes) });
        Ok(self)
    }

    /// The setup of a run of `scenario`: the model and vehicle files from the command line
    /// (`model`, `vehicle`) or, where it gives none, the ones the scenario names
    /// ([`Scenario::vehicle`], [`Scenario::model`]). A file given both ways must be the same file
    /// (else [`ExperimentError::Disagrees`], naming both). Of what the scenario names, the MuJoCo
    /// plant takes the model; the analytic plant takes the model when the scenario flies on
    /// thrusters (their layout is in the MJCF), else the vehicle file, else the model.
    pub fn for_scenario(
        kind: PlantKind,
        coupling: Coupling,
        model: Option<&Path>,
        vehicle: Option<&Path>,
        scenario: &Scenario,
    ) -> Result<Self, ExperimentError> {
        for (what, given, named) in [("--model", model, scenario.model.as_deref()), ("--vehicle", vehicle, scenario.vehicle.as_deref())] {
            if let (Some(g), Some(n)) = (given, named) {
                if !same_file(g, n) {
                    return Err(ExperimentError::Disagrees { what, given: g.display().to_string(), named: n.display().to_string() });
                }
            }
        }
        let thrusters = !scenario.actuation.is_paper();
        let (model, vehicle) = match (model, vehicle) {
            // the command line chose: as before, the scenario's files only where it gave none
            (Some(m), v) => (Some(m), v),
            (None, Some(v)) => (None, Some(v)),
            (None, None) => match (kind, scenario.model.as_deref(), scenario.vehicle.as_deref()) {
                (PlantKind::Mujoco, m, _) => (m, None),
                (PlantKind::Analytic, Some(m), _) if thrusters => (Some(m), None),
                (PlantKind::Analytic, m, Some(v)) => (if thrusters { m } else { None }, Some(v)),
                (PlantKind::Analytic, m, None) => (m, None),
            },
        };
        let setup = PlantSetup::new(kind, coupling, model)?;
        match vehicle {
            Some(v) => setup.with_vehicle_file(v),
            None => Ok(setup),
        }
    }

    /// A setup, checking that the MuJoCo plant has a model file.
    pub fn new(kind: PlantKind, coupling: Coupling, model: Option<&Path>) -> Result<Self, ExperimentError> {
        let model = model.map(ModelFile::open).transpose()?;
        if kind == PlantKind::Mujoco && model.is_none() {
            return Err(ExperimentError::NeedsModel);
        }
        Ok(PlantSetup { kind, coupling, model, vehicle: None })
    }

    /// The nominal vehicle: from the model file when there is one, else Kambara's built-in
    /// Sec. V values (identical to `models/kambara.xml`, tested).
    pub fn nominal(&self) -> Result<VehicleParams, ExperimentError> {
        if let Some(v) = &self.vehicle {
            return VehicleParams::from_file(&v.path).map_err(ExperimentError::Vehicle);
        }
        match &self.model {
            None => Ok(VehicleParams::kambara()),
            #[cfg(feature = "mujoco")]
            Some(m) => crate::model::plant::mjcf::load_params(&m.path).map_err(ExperimentError::Model),
            #[cfg(not(feature = "mujoco"))]
            Some(_) => Err(ExperimentError::NoMujoco),
        }
    }

    /// The nominal vehicle ([`PlantSetup::nominal`]) and the thrusters of the model file,
    /// configured by `cfg` (`None` in the paper's mode), from one load of the file. Both plants
    /// take them from the same file.
    pub(crate) fn nominal_and_thrusters(
        &self,
        cfg: &crate::gnc::actuation::ActuationConfig,
    ) -> Result<(VehicleParams, Option<crate::gnc::actuation::Thrusters>), ExperimentError> {
        if cfg.is_paper() {
            return Ok((self.nominal()?, None));
        }
        let Some(_file) = &self.model else {
            return Err(ExperimentError::NeedsThrusterModel);
        };
        #[cfg(feature = "mujoco")]
        {
            let (nominal, layout) = crate::gnc::actuation::from_mjcf::load_vehicle(&_file.path).map_err(ExperimentError::Model)?;
            let thrusters = crate::gnc::actuation::Thrusters::new(cfg, &layout)
                .map_err(|e| ExperimentError::ModelFile { path: _file.path.display().to_string(), message: e.to_string() })?;
            Ok((nominal, thrusters))
        }
        #[cfg(not(feature = "mujoco"))]
        Err(ExperimentError::NoMujoco)
    }

    /// Output name of the plant (`analytic`, `mujoco`).
    pub fn name(&self) -> &'static str {
        self.kind.name()
    }

    /// Build the plant for vehicle `params` with step `dt` at `(t0, x0)`: an owned value that can
    /// be returned, stored, or sent to another thread (the MuJoCo plant holds its own configured
    /// copy of the model).
    pub fn build(
        &self,
        params: &VehicleParams,
        dt: f64,
        t0: f64,
        x0: &PlantState,
    ) -> Result<Box<dyn Plant + Send>, ExperimentError> {
        let plant_err = |source| ExperimentError::Plant { plant: self.name(), source };
        match self.kind {
            PlantKind::Analytic => Ok(Box::new(AnalyticPlant::new(params.clone(), dt, t0, *x0).map_err(plant_err)?)),
            #[cfg(feature = "mujoco")]
            PlantKind::Mujoco => {
                let file = self.model.as_ref().ok_or(ExperimentError::NeedsModel)?;
                let model = crate::model::mujoco::Model::load(&file.path).map_err(ExperimentError::Model)?;
                Ok(Box::new(crate::model::plant::MujocoPlant::new(&model, params, self.coupling, dt, t0, x0).map_err(plant_err)?))
            }
            #[cfg(not(feature = "mujoco"))]
            PlantKind::Mujoco => Err(ExperimentError::NoMujoco),
        }
    }

    /// Build the plant ([`PlantSetup::build`]) and hand it to `f`.
    pub fn with<T>(
        &self,
        params: &VehicleParams,
        dt: f64,
        t0: f64,
        x0: &PlantState,
        f: impl FnOnce(&mut dyn Plant) -> T,
    ) -> Result<T, ExperimentError> {
        let mut plant = self.build(params, dt, t0, x0)?;
        Ok(f(plant.as_mut()))
    }
}

/// Everything that determines a run (hashed into the provenance).
#[derive(Clone, Debug, Serialize)]
pub struct RunSpec {
    /// Plant.
    pub plant: PlantSetup,
    /// Scheme, by its registered name.
    pub scheme: SchemeName,
    /// Scenario (validated).
    pub scenario: Scenario,
    /// Nominal vehicle parameters (the model the controller uses; the plant's are perturbed).
    pub nominal: VehicleParams,
    /// The thrusters, when the scenario uses them (read from the model file, whose hash the
    /// provenance records).
    #[serde(skip)]
    pub thrusters: Option<crate::gnc::actuation::Thrusters>,
}

impl RunSpec {
    /// A run of `scheme` in `scenario` on `plant`, with the plant's nominal parameters.
    pub fn new(plant: PlantSetup, scheme: impl Into<SchemeName>, scenario: Scenario) -> Result<Self, ExperimentError> {
        let scheme = scheme.into();
        let def = registry::find(scheme.name()).map_err(ExperimentError::UnknownScheme)?;
        def.check(&scenario).map_err(|e| ExperimentError::SchemeGains(Box::new(e)))?;
        // every [scheme.custom.NAME] table must be read by a registered scheme (a typo is an error)
        for key in scenario.scheme.custom.keys() {
            if !registry::find(key).is_ok_and(|d| d.reads_table()) {
                return Err(ExperimentError::UnreadTable(crate::io::input::shown(key)));
            }
        }
        RunSpec::on(plant, scheme, scenario)
    }

    /// A run of a scheme driven from outside the crate ([`run_driven`]: not built by the
    /// registry), named `name` in the run's outputs, in `scenario` on `plant`.
    pub fn driven(plant: PlantSetup, name: &str, scenario: Scenario) -> Result<Self, ExperimentError> {
        RunSpec::on(plant, SchemeName::owned(name), scenario)
    }

    fn on(plant: PlantSetup, scheme: SchemeName, scenario: Scenario) -> Result<Self, ExperimentError> {
        if plant.kind == PlantKind::Mujoco
            && plant.coupling == Coupling::Xfrc
            && scenario.control == crate::sim::scenario::ControlTiming::Continuous
        {
            return Err(ExperimentError::XfrcNeedsSampledControl);
        }
        let (nominal, thrusters) = plant.nominal_and_thrusters(&scenario.actuation)?;
        Ok(RunSpec { plant, scheme, scenario, nominal, thrusters })
    }

    /// The analytic plant with the built-in parameters.
    pub fn analytic(scheme: impl Into<SchemeName>, scenario: Scenario) -> Self {
        RunSpec {
            plant: PlantSetup::analytic(),
            scheme: scheme.into(),
            scenario,
            nominal: VehicleParams::kambara(),
            thrusters: None,
        }
    }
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
    /// A scenario that cannot be run.
    #[error(transparent)]
    Scenario(Box<crate::sim::scenario::ScenarioError>),
    /// The model file cannot be read.
    #[error("model file {path}: {message}")]
    ModelFile {
        /// Path.
        path: String,
        /// Why.
        message: String,
    },
    /// MuJoCo refused the model.
    #[cfg(feature = "mujoco")]
    #[error(transparent)]
    Model(crate::model::mujoco::MjError),
    /// A vehicle file that cannot be used.
    #[error(transparent)]
    Vehicle(crate::model::vehicle::VehicleError),
    /// Both a vehicle file and a model (or the MuJoCo plant) give the vehicle.
    #[error(
        "--vehicle gives the analytic plant's vehicle; the MuJoCo plant (and --model) take it from the MJCF file: give one of them"
    )]
    VehicleTwice,
    /// A file on the command line that is not the one the scenario names.
    #[error("{what} {given} is not the file the scenario names ({named}): give the scenario's, or drop {what} to use it")]
    Disagrees {
        /// The option.
        what: &'static str,
        /// What the command line gave.
        given: String,
        /// What the scenario names.
        named: String,
    },
    /// Thrusters asked for without a model file to read them from.
    #[error(
        "the scenario's [actuation] uses thrusters, which are read from the vehicle's MJCF file: give --model (e.g. --model models/kambara-thrusters.xml)"
    )]
    NeedsThrusterModel,
    /// The MuJoCo plant needs a model file.
    #[error("the MuJoCo plant needs a model file: --model models/kambara.xml")]
    NeedsModel,
    /// Built without MuJoCo.
    #[error("this build has no MuJoCo plant (built with --no-default-features); rebuild with the default features")]
    NoMujoco,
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
        scheme: String,
        /// Plant name.
        plant: &'static str,
        /// Scenario name.
        scenario: String,
        /// Cause.
        source: RunError,
        /// The log up to the failure (for the failed run's `timeseries.csv`).
        log: Option<Box<Log>>,
    },
    /// No scheme of that name is registered.
    #[error(transparent)]
    UnknownScheme(crate::gnc::scheme::UnknownScheme),
    /// A scheme's own gains table that it cannot use.
    #[error(transparent)]
    SchemeGains(Box<crate::gnc::scheme::SchemeGainsError>),
    /// A `[scheme.custom.NAME]` table that no registered scheme reads.
    #[error("[scheme.custom.{0}] is read by no registered scheme (`ftauv schemes` lists them)")]
    UnreadTable(String),
    /// Continuous control on the MuJoCo plant's xfrc coupling, which holds the wrench over each
    /// step.
    #[error(
        "the xfrc coupling holds the wrench over each MuJoCo step, so the control cannot run continuously (at every integrator stage): give a sampled rate (e.g. --control-rate 1000) or use --coupling callback"
    )]
    XfrcNeedsSampledControl,
}

impl From<crate::sim::scenario::ScenarioError> for ExperimentError {
    fn from(e: crate::sim::scenario::ScenarioError) -> Self {
        ExperimentError::Scenario(Box::new(e))
    }
}

/// Run the scheme of `spec` (looked up by name in [`crate::sim::registry`]) on `plant`
/// (already in its initial state) for the scenario of `spec`.
pub fn run_on(plant: &mut dyn Plant, spec: &RunSpec) -> Result<Log, RunError> {
    let reference: Arc<dyn Reference> = Arc::new(spec.scenario.reference.clone());
    let mut log = Log::new(spec.scenario.steps() + 1, reference.clone(), spec.scenario.disturbance);
    run_into(plant, spec, &reference, &mut log).map(|()| log)
}

/// Run the scheme of `spec` on `plant` (in its initial state), handing every record to `rec`.
pub fn run_into(
    plant: &mut dyn Plant,
    spec: &RunSpec,
    reference: &Arc<dyn Reference>,
    rec: &mut dyn crate::sim::log::Recorder,
) -> Result<(), RunError> {
    let mut scheme = registry::find(spec.scheme.name())
        .map_err(RunError::UnknownScheme)?
        .build(&spec.scenario, &spec.nominal)
        .map_err(|e| RunError::SchemeGains(Box::new(e)))?;
    run_with(plant, spec, reference, scheme.as_mut(), rec)
}

/// Run `scheme` itself (not the one `spec` names) on `plant` (in its initial state), with the
/// scenario, limits, sensors, thrusters and current of `spec`, handing every record to `rec`.
fn run_with(
    plant: &mut dyn Plant,
    spec: &RunSpec,
    reference: &Arc<dyn Reference>,
    scheme: &mut dyn crate::sim::runner::Runnable,
    rec: &mut dyn crate::sim::log::Recorder,
) -> Result<(), RunError> {
    let sc = &spec.scenario;
    // the water the run happens in (set on the plant, so both plants see the same flow)
    let current = sc.current_from(plant.time()).map_err(|e| PlantError::Setup(e.to_string()))?;
    plant.set_current(current)?;
    let cfg = LoopConfig {
        steps: sc.steps(),
        timing: sc.control,
        saturation: sc.limits,
        disturbance: sc.disturbance,
        observer_init: sc.observer_init(),
        reference,
        nominal_m1: spec.nominal.m1,
        sensors: &sc.sensors,
        thrusters: spec.thrusters.as_ref(),
        navigation: &sc.navigation,
    };
    scheme.run_into(plant, &cfg, rec)
}

/// A plant whose steps are watched: `watch(t, x)` is told the time and state after every step
/// that succeeds (the rest is the plant's own).
struct Watched<'a> {
    inner: &'a mut dyn Plant,
    watch: &'a mut dyn FnMut(f64, &PlantState),
}

impl Plant for Watched<'_> {
    fn name(&self) -> &'static str {
        self.inner.name()
    }
    fn time(&self) -> f64 {
        self.inner.time()
    }
    fn dt(&self) -> f64 {
        self.inner.dt()
    }
    fn state(&self) -> PlantState {
        self.inner.state()
    }
    fn params(&self) -> &VehicleParams {
        self.inner.params()
    }
    fn set_state(&mut self, t: f64, x: &PlantState) -> Result<(), PlantError> {
        self.inner.set_state(t, x)
    }
    fn stage_tableau(&self) -> Option<&'static crate::base::integrate::Tableau> {
        self.inner.stage_tableau()
    }
    fn set_current(&mut self, current: Option<crate::model::current::Current>) -> Result<(), PlantError> {
        self.inner.set_current(current)
    }
    fn current(&self) -> Option<&crate::model::current::Current> {
        self.inner.current()
    }
    fn step(&mut self, input: &mut dyn crate::model::plant::StageInput) -> Result<(), PlantError> {
        self.inner.step(input)?;
        (self.watch)(self.inner.time(), &self.inner.state());
        Ok(())
    }
    fn step_with_acceleration(&mut self, input: &mut dyn crate::model::plant::StageInput) -> Result<crate::model::plant::Acceleration, PlantError> {
        let a = self.inner.step_with_acceleration(input)?;
        (self.watch)(self.inner.time(), &self.inner.state());
        Ok(a)
    }
}

/// Run `spec` end to end as [`run`] does (its whole log kept), with `scheme` itself in place of
/// the scheme `spec` names (one driven from outside the crate, which the registry does not
/// build: the Python step API's), `watch` told the plant's time and state at the start and after
/// every step (the true state a driver reports beside what its scheme measured).
pub fn run_driven(
    spec: &RunSpec,
    scheme: &mut dyn crate::sim::runner::Runnable,
    watch: &mut dyn FnMut(f64, &PlantState),
) -> Result<Outcome, ExperimentError> {
    run_whole(spec, |p, reference, log| {
        watch(p.time(), &p.state());
        run_with(&mut Watched { inner: p, watch: &mut *watch }, spec, reference, scheme, log)
    })
}

/// Run a specification keeping only its metrics, computed as it runs
/// ([`crate::sim::metrics::online`]): what a sweep runs. The true parameters are `spec`'s scenario's
/// uncertainty applied to its nominal vehicle, as in [`run`].
pub fn run_metrics(spec: &RunSpec) -> Result<Metrics, ExperimentError> {
    run_metrics_and_navigation(spec).map(|(m, _)| m)
}

/// As [`run_metrics`], with the navigation filter's statistics (`None` without a filter).
pub fn run_metrics_and_navigation(spec: &RunSpec) -> Result<(Metrics, Option<crate::gnc::navigation::NavigationStats>), ExperimentError> {
    let sc = &spec.scenario;
    let true_params = sc.uncertainty.apply(&spec.nominal)?;
    let reference: Arc<dyn Reference> = Arc::new(sc.reference.clone());
    let x0 = sc.initial_state();
    let mut plant = spec.plant.build(&true_params, sc.dt_s, 0.0, &x0)?;
    let mut online = online_metrics(sc, &reference, plant.time());
    let mut nav = NavigationOnly(None);
    match run_into(plant.as_mut(), spec, &reference, &mut crate::sim::log::Tee(&mut online, &mut nav)) {
        Ok(()) => Ok((online.finish(), nav.0)),
        Err(source) => Err(run_failed(spec, source, None)),
    }
}

/// A recorder that keeps only the navigation statistics.
struct NavigationOnly(Option<crate::gnc::navigation::NavigationStats>);

impl crate::sim::log::Recorder for NavigationOnly {
    fn thrusters(&mut self, _: &crate::gnc::actuation::ThrusterLayout, _: usize) {}
    fn thrust(&mut self, _: &crate::gnc::actuation::Thrusts, _: &crate::gnc::actuation::Thrusts) {}
    fn record(&mut self, _: crate::sim::log::Record, _: &PlantState, _: bool, _: Option<&crate::gnc::reference::Target>) {}
    fn navigation_stats(&mut self, stats: &crate::gnc::navigation::NavigationStats) {
        self.0 = Some(stats.clone());
    }
}

/// The metrics of a run of `sc` from `t0`, accumulated as it goes (its tail window placed from
/// its planned end).
fn online_metrics(sc: &Scenario, reference: &Arc<dyn Reference>, t0: f64) -> crate::sim::metrics::online::OnlineMetrics {
    let end = t0 + sc.steps() as f64 * sc.dt_s;
    crate::sim::metrics::online::OnlineMetrics::new(reference.clone(), &sc.limits, sc.steps_per_sample(), end)
}

/// A run of `spec` that failed with `source`, with its log up to the failure if kept.
fn run_failed(spec: &RunSpec, source: RunError, log: Option<Box<Log>>) -> ExperimentError {
    ExperimentError::Run {
        scheme: spec.scheme.name().to_string(),
        plant: spec.plant.name(),
        scenario: spec.scenario.name.clone(),
        source,
        log,
    }
}

/// Run a specification end to end, keeping its whole log (one record a plant step).
pub fn run(spec: &RunSpec) -> Result<Outcome, ExperimentError> {
    run_whole(spec, |p, reference, log| run_into(p, spec, reference, log))
}

/// `spec` end to end on its plant (its true parameters, in its initial state), `go` running the
/// loop of the reference into the whole log: the outcome, or the failure with the log up to it.
fn run_whole(
    spec: &RunSpec,
    go: impl FnOnce(&mut dyn Plant, &Arc<dyn Reference>, &mut Log) -> Result<(), RunError>,
) -> Result<Outcome, ExperimentError> {
    let sc = &spec.scenario;
    let true_params = sc.uncertainty.apply(&spec.nominal)?;
    let reference: Arc<dyn Reference> = Arc::new(sc.reference.clone());
    let (log, result) = spec.plant.with(&true_params, sc.dt_s, 0.0, &sc.initial_state(), |p| {
        let mut log = Log::new(sc.steps() + 1, reference.clone(), sc.disturbance);
        let r = go(p, &reference, &mut log);
        (log, r)
    })?;
    if let Err(source) = result {
        return Err(run_failed(spec, source, Some(Box::new(log))));
    }
    let metrics = Metrics::from_log(&log, &sc.limits, sc.steps_per_sample());
    Ok(outcome(spec, true_params, log, metrics))
}

/// Run a specification end to end keeping of its log only the rows of its `timeseries.csv`
/// (every `output.decimation`-th record and the last: [`Log::thinned`]), with its metrics
/// computed as it runs ([`crate::sim::metrics::online`]): what `ftauv run` writes, in
/// `1 / decimation` of [`run`]'s memory (256 bytes a record) and without its second pass over
/// the log. The files are the same as from [`run`]'s outcome, to the byte (tested); the log is
/// too thin for the figures, which read every record.
pub fn run_for_files(spec: &RunSpec) -> Result<Outcome, ExperimentError> {
    let sc = &spec.scenario;
    let true_params = sc.uncertainty.apply(&spec.nominal)?;
    let reference: Arc<dyn Reference> = Arc::new(sc.reference.clone());
    let mut log = Log::thinned(sc.output.decimation, sc.steps() + 1, reference.clone(), sc.disturbance);
    let (metrics, result) = spec.plant.with(&true_params, sc.dt_s, 0.0, &sc.initial_state(), |p| {
        let mut online = online_metrics(sc, &reference, p.time());
        let r = run_into(p, spec, &reference, &mut crate::sim::log::Tee(&mut log, &mut online));
        (online.finish(), r)
    })?;
    if let Err(source) = result {
        return Err(run_failed(spec, source, Some(Box::new(log))));
    }
    Ok(outcome(spec, true_params, log, metrics))
}

/// A finished run's outcome: its log and metrics, with the limits' feasibility and what produced it.
fn outcome(spec: &RunSpec, true_params: VehicleParams, log: Log, metrics: Metrics) -> Outcome {
    let sc = &spec.scenario;
    let reference = sc.reference.clone();
    let feasibility = feasibility::assess(&spec.nominal, &reference, sc.duration_s, 0.01, &sc.limits);
    let provenance = Provenance::new(spec, sc.uncertainty.seed());
    Outcome { spec: spec.clone(), true_params, log, metrics, feasibility, provenance }
}

/// Whether two paths name the same file (compared as canonical paths where both exist).
fn same_file(a: &Path, b: &Path) -> bool {
    match (std::fs::canonicalize(a), std::fs::canonicalize(b)) {
        (Ok(x), Ok(y)) => x == y,
        _ => a == b,
    }
}
