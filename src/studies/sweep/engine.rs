//! The sweep itself: a spec made runnable (`Sweep`: its base scenario, schemes and draws), shards, and the run of its draws on threads and SIMD lanes, streamed to a row sink.

use crate::outputs::error::WriteError;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use crate::sim::experiment::{self, ExperimentError, PlantSetup, RunSpec};
use crate::sim::scenario::{ControlTiming, Scenario};
use crate::sim::registry::SchemeName;
use super::spec;
use super::rows;
use super::draw::Draw;
use super::spec::{SpecError, SweepSpec};

/// A shard `k/N` (`1 <= k <= N`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, serde::Deserialize)]
pub struct Shard {
    /// Which part (1-based).
    pub k: usize,
    /// Of how many.
    pub n: usize,
}

impl std::str::FromStr for Shard {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        let bad = || format!("--shard `{}` must be k/N with 1 <= k <= N (e.g. 2/3)", crate::io::input::shown(s));
        let (k, n) = s.split_once('/').ok_or_else(bad)?;
        let (k, n): (usize, usize) = (k.trim().parse().map_err(|_| bad())?, n.trim().parse().map_err(|_| bad())?);
        if k == 0 || k > n {
            return Err(bad());
        }
        Ok(Shard { k, n })
    }
}

/// A sweep that cannot be set up.
#[derive(Debug, thiserror::Error)]
pub enum SweepError {
    /// The spec.
    #[error(transparent)]
    Spec(#[from] SpecError),
    /// The base scenario.
    #[error("sweep spec: scenario: {0}")]
    Scenario(#[from] crate::sim::scenario::ScenarioError),
    /// A run that cannot be specified (model, scheme gains, plant).
    #[error("sweep spec: {0}")]
    Run(#[from] ExperimentError),
}

/// What determines a sweep's rows (hashed; `sweep.json`).
#[derive(Clone, Debug, Serialize)]
pub struct Identity {
    /// The spec, with its paths left out (the files' contents are below).
    pub spec: SweepSpec,
    /// The base scenario after the spec's `[base]` changes.
    pub base: Scenario,
    /// The plant.
    pub plant: crate::sim::experiment::PlantKind,
    /// The coupling (MuJoCo).
    pub coupling: Option<crate::model::plant::Coupling>,
    /// SHA-256 of the model file, if any.
    pub model_sha256: Option<String>,
    /// SHA-256 of the vehicle file the base scenario names, if any (its path is left out of
    /// `base`, like the model's: the identity is the files' contents, wherever they are).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub vehicle_sha256: Option<String>,
    /// The toolkit that runs it.
    pub version: &'static str,
    /// Its git commit.
    pub git: &'static str,
}

/// A sweep ready to run.
pub struct Sweep {
    /// The spec.
    pub spec: SweepSpec,
    /// The base scenario.
    pub base: Scenario,
    /// The plant.
    pub plant: PlantSetup,
    /// One run specification per scheme, on the base scenario (nominal vehicle and thrusters
    /// read once).
    pub(super) templates: Vec<RunSpec>,
    /// The metric columns of `runs.csv`.
    pub metric_columns: Vec<String>,
    /// What determines the rows.
    pub identity: Identity,
    /// SHA-256 of the identity's JSON.
    pub config_sha256: String,
}

fn resolve(dir: &Path, p: &Path) -> PathBuf {
    if p.is_absolute() { p.to_path_buf() } else { dir.join(p) }
}

impl Sweep {
    /// Read, check and set up the sweep of the spec file `path`.
    pub fn open(path: &Path) -> Result<Self, SweepError> {
        Sweep::from_source(&Source::read(path)?)
    }

    /// Set up the sweep of `source` (the spec's and the scenario file's text, as
    /// [`Source::read`] read them, here or in another process).
    pub fn from_source(source: &Source) -> Result<Self, SweepError> {
        let spec = SweepSpec::from_toml(&source.spec_toml)
            .map_err(|message| SpecError::File { path: "(the spec's text)".into(), message })?;
        spec.validate()?;
        let base = match &source.scenario_toml {
            None => Scenario::load(&spec.scenario)?,
            Some(text) => {
                let file = resolve(&source.dir, Path::new(&spec.scenario));
                let path = file.display().to_string();
                let parse = |error| crate::sim::scenario::ScenarioError::Parse { path: path.clone(), error };
                let mut s = Scenario::from_toml(text).map_err(parse)?;
                s.resolve_files(file.parent().unwrap_or(Path::new("."))).map_err(parse)?;
                s.validate()?;
                s
            }
        };
        Sweep::assemble(spec, base, &source.dir)
    }

    /// Set up `spec`, whose relative paths are relative to `dir`.
    pub fn new(spec: SweepSpec, dir: &Path) -> Result<Self, SweepError> {
        spec.validate()?;
        // a preset by name, else a file relative to the spec
        let base = if crate::sim::scenario::PRESETS.contains(&spec.scenario.as_str()) {
            Scenario::load(&spec.scenario)?
        } else {
            let p = resolve(dir, Path::new(&spec.scenario));
            let s = Scenario::from_file(&p)?;
            s.validate()?;
            s
        };
        Sweep::assemble(spec, base, dir)
    }

    /// Set up `spec` (validated) on its base scenario `base` (as read, before the spec's `[base]`
    /// changes).
    fn assemble(spec: SweepSpec, mut base: Scenario, dir: &Path) -> Result<Self, SweepError> {
        let field = |f: &str, v: String, why: &str| SpecError::Field { field: f.into(), value: v, why: why.into() };
        let b = &spec.base;
        if let Some(x) = b.duration_s {
            base.duration_s = x;
        }
        if let Some(x) = b.dt_s {
            base.dt_s = x;
        }
        match b.control {
            Some(spec::ControlRate::Word(_)) => base.control = ControlTiming::Continuous,
            Some(spec::ControlRate::Hz(rate_hz)) => {
                base.control = ControlTiming::Sampled { rate_hz, discretization: b.discretization.unwrap_or_default() }
            }
            None => {}
        }
        if let (Some(d), ControlTiming::Sampled { discretization, .. }) = (b.discretization, &mut base.control) {
            *discretization = d;
        }
        if let Some(x) = b.limit_force_n {
            base.limits.force_n = Some(x);
        }
        if let Some(x) = b.limit_moment_nm {
            base.limits.moment_nm = Some(x);
        }
        base.validate()?;
        if spec.sensors.is_some() && base.sensors.is_ideal() {
            return Err(field(
                "sensors",
                "(a table)".into(),
                "the base scenario's sensors are ideal: there is no noise to vary (use e.g. scenario = \"paper-realistic\")",
            )
            .into());
        }
        if let Some(c) = &spec.current {
            let Some(bc) = &base.current else {
                return Err(field("current", "(a table)".into(), "the base scenario has no [current] to vary").into());
            };
            if c.seed == spec::SeedChoice::PerDraw && bc.variation.is_none() {
                return Err(field(
                    "current.seed",
                    "\"per-draw\"".into(),
                    "the base scenario's current has no [current.variation]: its flow has no random stream",
                )
                .into());
            }
        }
        let model = spec.model.as_ref().map(|m| resolve(dir, m));
        let coupling = spec.coupling.unwrap_or(crate::model::plant::Coupling::Callback);
        // the spec's model (relative to the spec), else the files the base scenario names
        let plant = PlantSetup::for_scenario(spec.plant, coupling, model.as_deref(), None, &base).map_err(|e| match e {
            // the model came from the spec, not from a command-line option
            ExperimentError::Disagrees { given, named, .. } => ExperimentError::Disagrees { what: "its `model`", given, named },
            e => e,
        })?;
        let mut templates = vec![];
        for s in &spec.schemes {
            let name = SchemeName::new(s).map_err(|e| SweepError::Run(ExperimentError::UnknownScheme(e)))?;
            match templates.first() {
                None => templates.push(RunSpec::new(plant.clone(), name, base.clone())?),
                Some(t) => {
                    // the model file was read for the first scheme: check the others the same
                    // way without reading it again
                    let def = crate::sim::registry::find(name.name()).map_err(ExperimentError::UnknownScheme)?;
                    def.check(&base).map_err(|e| ExperimentError::SchemeGains(Box::new(e)))?;
                    templates.push(RunSpec { scheme: name, ..t.clone() });
                }
            }
        }
        // a draw must give a valid scenario (e.g. a drawn sensor scale): check draw 0, and the
        // current at both ends of its speed factor's range
        let d0 = Draw::new(&spec, &base, &templates[0].nominal, 0);
        d0.apply(&base).validate()?;
        if let (Some(r), Some((_, _))) = (spec.current.as_ref().and_then(|c| c.speed_scale), d0.current_speed) {
            for k in r {
                let speed = base.current.as_ref().map_or(0.0, |c| c.speed_mps) * k;
                let end = Draw { current_speed: Some((k, speed)), ..d0.clone() }.apply(&base);
                end.validate().map_err(|e| {
                    field(
                        "current.speed_scale",
                        format!("[{}, {}]", crate::io::input::num(r[0]), crate::io::input::num(r[1])),
                        &format!("at {}: {e}", crate::io::input::num(k)),
                    )
                })?;
            }
        }
        let has_thrusters = templates[0].thrusters.as_ref().map(|t| t.layout().clone());
        let metric_columns = metric_columns(&base, has_thrusters.as_ref());
        let mut anonymous = spec.clone();
        anonymous.model = None;
        if Path::new(&anonymous.scenario).extension().is_some() {
            anonymous.scenario = "(file)".into();
        }
        let mut anonymous_base = base.clone();
        anonymous_base.vehicle = None;
        anonymous_base.model = None;
        let identity = Identity {
            spec: anonymous,
            base: anonymous_base,
            vehicle_sha256: plant.vehicle.as_ref().map(|v| v.sha256.clone()),
            plant: plant.kind,
            coupling: spec.coupling,
            model_sha256: plant.model.as_ref().map(|m| m.sha256.clone()),
            version: env!("CARGO_PKG_VERSION"),
            git: crate::io::provenance::GIT,
        };
        let config_sha256 = crate::io::provenance::sha256_hex(&serde_json::to_vec(&identity).expect("serialises"));
        Ok(Sweep { spec, base, plant, templates, metric_columns, identity, config_sha256 })
    }

    /// The schemes, in the spec's order.
    pub fn schemes(&self) -> impl Iterator<Item = &str> {
        self.templates.iter().map(|t| t.scheme.name())
    }

    /// Draw `i`.
    pub fn draw(&self, i: usize) -> Draw {
        Draw::new(&self.spec, &self.base, &self.templates[0].nominal, i)
    }

    /// The complete scenario of draw `i` (what `ftauv run --scenario` needs to re-run it).
    pub fn scenario(&self, i: usize) -> Scenario {
        self.draw(i).apply(&self.base)
    }

    /// The run specification of draw `i` with scheme number `s`.
    pub fn run_spec(&self, i: usize, s: usize) -> RunSpec {
        RunSpec { scenario: self.scenario(i), ..self.templates[s].clone() }
    }

    /// The draw ids of `shard` (all of them without one).
    pub fn ids(&self, shard: Option<Shard>) -> Vec<usize> {
        match shard {
            None => (0..self.spec.draws).collect(),
            Some(Shard { k, n }) => (k - 1..self.spec.draws).step_by(n).collect(),
        }
    }

    /// `runs.csv`'s header line.
    pub fn header(&self) -> Vec<u8> {
        let mut c: Vec<String> = ["draw", "seed", "scheme"].map(String::from).into();
        c.extend(self.draw(0).values().into_iter().map(|(k, _)| k));
        c.extend(["status", "failure"].map(String::from));
        c.extend(self.metric_columns.iter().cloned());
        rows::line(&c)
    }

    /// The row of unit `(i, s)`: draw `i` with scheme number `s`, run (with its log, handed to
    /// `logs`, when `logs` asks for draw `i`; the row is the same either way).
    pub fn unit(&self, i: usize, s: usize, logs: Option<&Logs<'_>>) -> std::io::Result<Vec<u8>> {
        let draw = self.draw(i);
        let spec = RunSpec { scenario: draw.apply(&self.base), ..self.templates[s].clone() };
        let checked = spec.scenario.validate().map_err(ExperimentError::from);
        let result = match logs.filter(|l| l.draws.contains(&i)) {
            None => checked.and_then(|()| experiment::run_metrics(&spec)),
            Some(l) => {
                let r = checked.and_then(|()| experiment::run(&spec));
                (l.write)(i, &spec, &r).map_err(|e| std::io::Error::other(format!("the log of draw {i}: {}", crate::io::error_chain::chain(&e))))?;
                r.map(|o| o.metrics)
            }
        };
        let result = result.map_err(|e| crate::io::error_chain::chain(&e));
        Ok(rows::row(&draw, spec.scheme.name(), &result, &self.metric_columns))
    }

    /// The units `units` (indices into the draws `ids` times the schemes) as tasks: batches of
    /// up to [`crate::sim::lanes::BatchKey::width`] consecutive units of one scheme that run in lanes
    /// ([`crate::sim::lanes::batch_key`]; none whose log is kept), each with the draw and the run it
    /// was keyed by, and every other unit alone. The grouping changes no byte of any row: a
    /// unit's row is the same alone or in lanes.
    fn tasks(&self, ids: &[usize], units: std::ops::Range<usize>, logs: Option<&Logs<'_>>) -> Vec<Task> {
        let s = self.templates.len();
        let mut tasks: Vec<Task> = vec![];
        // the batch being filled for each scheme, with its key
        let mut open: Vec<Option<(crate::sim::lanes::BatchKey, Vec<LaneUnit>)>> = (0..s).map(|_| None).collect();
        for u in units {
            let (i, k) = (ids[u / s], u % s);
            let logged = logs.is_some_and(|l| l.draws.contains(&i));
            let draw = self.draw(i);
            let spec = RunSpec { scenario: draw.apply(&self.base), ..self.templates[k].clone() };
            let key = if logged || spec.scenario.validate().is_err() { None } else { crate::sim::lanes::batch_key(&spec) };
            let Some(key) = key else {
                tasks.push(Task::Alone(u));
                continue;
            };
            match &mut open[k] {
                Some((kk, batch)) if *kk == key => batch.push((u, draw, spec)),
                slot => {
                    if let Some((old, batch)) = slot.take() {
                        tasks.push(Task::Lanes(old.width(), batch));
                    }
                    *slot = Some((key, vec![(u, draw, spec)]));
                }
            }
            if open[k].as_ref().is_some_and(|(key, b)| b.len() == key.width()) {
                let (key, batch) = open[k].take().expect("full");
                tasks.push(Task::Lanes(key.width(), batch));
            }
        }
        tasks.extend(open.into_iter().flatten().map(|(key, b)| Task::Lanes(key.width(), b)));
        tasks
    }

    /// The rows of one task of [`Sweep::tasks`], with their units.
    fn run_task(&self, ids: &[usize], task: &Task, logs: Option<&Logs<'_>>) -> std::io::Result<Vec<(usize, Vec<u8>)>> {
        let s = self.templates.len();
        let (width, batch) = match task {
            Task::Alone(u) => return Ok(vec![(*u, self.unit(ids[u / s], u % s, logs)?)]),
            Task::Lanes(width, batch) => (*width, batch),
        };
        let refs: Vec<&RunSpec> = batch.iter().map(|(_, _, spec)| spec).collect();
        let metrics = crate::sim::lanes::closed_loop::run_metrics_in(width, &refs);
        let mut rows = vec![];
        for ((u, draw, spec), m) in batch.iter().zip(metrics) {
            let row = match m {
                Some(m) => rows::row(draw, spec.scheme.name(), &Ok(m), &self.metric_columns),
                // failed in the lanes: run alone, so that its row reports the failure
                None => self.unit(ids[u / s], u % s, logs)?,
            };
            rows.push((*u, row));
        }
        Ok(rows)
    }

    /// The `sweep.json` of this sweep (of `shard`, if any).
    pub(crate) fn sweep_json(&self, shard: Option<Shard>) -> String {
        #[derive(Serialize)]
        struct J<'a> {
            sweep: &'a str,
            config_sha256: &'a str,
            draws: usize,
            shard: Option<Shard>,
            schemes: Vec<&'a str>,
            identity: &'a Identity,
        }
        let j = J {
            sweep: &self.spec.name,
            config_sha256: &self.config_sha256,
            draws: self.spec.draws,
            shard,
            schemes: self.schemes().collect(),
            identity: &self.identity,
        };
        serde_json::to_string_pretty(&j).expect("serialises") + "\n"
    }
}

/// The metric columns of a run of `base` (with thrusters: their per-thruster columns).
fn metric_columns(base: &Scenario, thrusters: Option<&crate::gnc::actuation::ThrusterLayout>) -> Vec<String> {
    let mut acc = crate::sim::metrics::MetricsAcc::new(&base.limits, 1, base.duration_s);
    if let Some(l) = thrusters {
        acc.with_thrusters(l);
    }
    rows::metric_values(&acc.finish()).into_iter().map(|(k, _)| k).collect()
}

/// The draws whose runs keep their whole log, and what to do with it (a run's files, or a
/// failed run's trajectory up to its failure).
pub struct Logs<'a> {
    /// Draw ids.
    pub draws: std::collections::BTreeSet<usize>,
    /// Called with each such run's draw id, specification, and how it ended.
    #[allow(clippy::type_complexity)]
    pub write: &'a (dyn Fn(usize, &RunSpec, &Result<experiment::Outcome, ExperimentError>) -> Result<(), WriteError> + Sync),
}

/// How a call to [`run`] ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Ended {
    /// Every unit has its row.
    Complete,
    /// Stopped on request; this many rows are in the file.
    Stopped(usize),
}

/// Where the rows of a sweep go, block by block (each block whole rows, in unit order).
pub trait RowSink {
    /// Append one block of rows.
    fn rows(&mut self, block: &[u8]) -> std::io::Result<()>;
}

impl RowSink for Vec<u8> {
    fn rows(&mut self, block: &[u8]) -> std::io::Result<()> {
        self.extend_from_slice(block);
        Ok(())
    }
}

/// Run units `from..` of the draws `ids` (unit `u` is draw `ids[u / S]` with scheme `u % S`),
/// appending each row to `out` in unit order; `progress(rows written)` after each block; stop
/// before the next unit once `stop` is set (the rows of the finished prefix are written). The
/// draws `logs` names keep their logs.
pub fn run(
    sweep: &Sweep,
    ids: &[usize],
    from: usize,
    out: &mut dyn RowSink,
    stop: &AtomicBool,
    logs: Option<&Logs<'_>>,
    mut progress: impl FnMut(usize),
) -> std::io::Result<Ended> {
    let s = sweep.templates.len();
    let total = ids.len() * s;
    // enough units that every thread has a few batches of lanes (four of eight, eight of four),
    // and few enough that an interrupt, seen between blocks, ends the sweep soon
    let block = (8 * crate::sim::lanes::LANES * rayon::current_num_threads()).max(32);
    let mut next = from;
    while next < total {
        if stop.load(Ordering::SeqCst) {
            return Ok(Ended::Stopped(next));
        }
        let end = (next + block).min(total);
        let tasks = sweep.tasks(ids, next..end, logs);
        // per task, its (unit, row)s; none for a task a stop skipped
        let done: Vec<Vec<(usize, Vec<u8>)>> = tasks
            .into_par_iter()
            .map(|task| if stop.load(Ordering::SeqCst) { Ok(vec![]) } else { sweep.run_task(ids, &task, logs) })
            .collect::<std::io::Result<_>>()?;
        let mut rows: Vec<Option<Vec<u8>>> = vec![None; end - next];
        for (u, row) in done.into_iter().flatten() {
            rows[u - next] = Some(row);
        }
        let mut bytes = vec![];
        for r in rows.iter().map_while(|r| r.as_ref()) {
            bytes.extend_from_slice(r);
            next += 1;
        }
        out.rows(&bytes)?;
        progress(next);
    }
    Ok(Ended::Complete)
}

/// A unit that runs in lanes: its index, its draw, its run.
type LaneUnit = (usize, Draw, RunSpec);

/// What one thread runs at a time: one unit alone, or up to four in lanes.
enum Task {
    Alone(usize),
    /// A batch of one key's units, with the key's lane width.
    Lanes(usize, Vec<LaneUnit>),
}

/// A sweep's inputs as text: the spec file's text, the base scenario file's text (when the
/// spec names a file, not a preset), and the directory the spec's relative paths (the model)
/// are relative to, made absolute. What a worker needs to set up the same sweep in another
/// process; on another machine the model file must be at the same path (its hash is in
/// `sweep.json`, so a different file is refused at merge).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Source {
    /// The spec file's text.
    pub spec_toml: String,
    /// The base scenario file's text, if the spec names a file.
    pub scenario_toml: Option<String>,
    /// The spec file's directory.
    pub dir: PathBuf,
}

impl Source {
    /// Read the spec file `path` and the scenario file it names (if any).
    pub fn read(path: &Path) -> Result<Self, SweepError> {
        let ferr = |p: &Path, message: String| super::spec::SpecError::File { path: p.display().to_string(), message };
        let spec_toml = crate::io::input::files::read_text(path, crate::io::input::MAX_TOML_BYTES, "sweep spec")
            .map_err(|e| ferr(path, e.message))?;
        let spec = super::spec::SweepSpec::from_toml(&spec_toml).map_err(|m| ferr(path, m))?;
        let dir = path.parent().filter(|p| !p.as_os_str().is_empty()).unwrap_or(Path::new("."));
        let dir = std::path::absolute(dir).map_err(|e| ferr(path, format!("its directory: {e}")))?;
        let scenario_toml = if crate::sim::scenario::PRESETS.contains(&spec.scenario.as_str()) {
            None
        } else {
            let p = resolve(&dir, Path::new(&spec.scenario));
            Some(crate::io::input::files::read_text(&p, crate::io::input::MAX_TOML_BYTES, "scenario file").map_err(|e| {
                SweepError::Scenario(crate::sim::scenario::ScenarioError::Parse {
                    path: p.display().to_string(),
                    error: crate::io::input::TomlError(e.message),
                })
            })?)
        };
        Ok(Source { spec_toml, scenario_toml, dir })
    }
}
