//! The co-simulation stepped from Python: `ftauv.Sim` (`python/ftauv/_sim.py` wraps this).
//!
//! A run is the toolkit's own closed loop (`ftauv::sim::runner`, through
//! `experiment::run_driven`), on a thread of its own, with a scheme whose command is the action
//! the caller sends: at each control sample the scheme hands the caller what it measured, the
//! desired motion and the plant's true state, and waits for the wrench, which the loop then
//! saturates (and allocates to the thrusters), holds for the sample period, and steps with the
//! disturbance, current and sensors of the scenario. So a stepped run is a run: the same log,
//! the same summary and files as `ftauv run` writes (tested), with nothing of the loop written
//! twice. Sampled control only (the action is held over one control period).
//!
//! Each [`Event`] carries flat lists of floats, in the layout of `crate::controller::values`
//! (`t`, the measurement, the desired motion) plus the true state (13: `r`, `q`, `v`, `omega`).
//! The caller's wait releases the GIL; the loop's thread never takes it. Dropping or closing the
//! simulation, or resetting it, ends a run in progress: its scheme sees the closed channel and
//! fails the run ("closed before the end"), so the thread always ends.

use std::path::PathBuf;
use std::sync::mpsc::{Receiver, SyncSender, sync_channel};
use std::sync::{Arc, Mutex};
use std::thread::JoinHandle;

use ftauv::base::state::PlantState;
use ftauv::base::wrench::Wrench;
use ftauv::gnc::observer::{Estimate, ObserverInit};
use ftauv::gnc::reference::Target;
use ftauv::gnc::scheme::Scheme;
use ftauv::gnc::sensing::{FullMeasurement, Measurement};
use ftauv::sim::experiment::{ExperimentError, Outcome, RunSpec};
use ftauv::sim::scenario::ControlTiming;
use nalgebra::Vector3;
use pyo3::exceptions::PyRuntimeError;
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::doc::value_error;
use crate::objects::{Scenario, Vehicle};

/// What the loop's thread tells the caller.
enum Event {
    /// A control sample (or, with `last`, the final instant): the scheme waits for the wrench
    /// unless `last`.
    Sample { values: Vec<f64>, truth: Vec<f64>, last: bool },
    /// The run ended: its outcome, or why it failed (and the failed run's spec and log).
    End(Box<Result<Outcome, ExperimentError>>),
}

/// The scheme whose commands come from the caller.
struct Driven {
    events: SyncSender<Event>,
    actions: Receiver<Wrench>,
    truth: Arc<Mutex<(f64, PlantState)>>,
    /// The final instant's time (the loop's last evaluation): no action is waited for there,
    /// and the last action is recorded as its command (held: nothing is stepped after it).
    end: f64,
    held: Wrench,
    failure: Option<String>,
}

/// The plant's true state `x` as the 13 floats of a measurement.
fn state_values(x: &PlantState) -> Vec<f64> {
    let mut v = Vec::with_capacity(13);
    crate::controller::push_measurement(&mut v, &FullMeasurement::sense(x));
    v
}

impl Scheme for Driven {
    type Meas = FullMeasurement;
    type State = ();

    fn init(&mut self, _: &FullMeasurement, _: &Target, _: &ObserverInit) {}

    /// Never asked: a stepped run has sampled control (checked when it is made).
    fn command(&self, _: &FullMeasurement, _: &(), _: &Target) -> Wrench {
        Wrench::zero()
    }

    fn command_sampled(&mut self, y: &FullMeasurement, _: &(), target: &Target, _: f64, _: ftauv::gnc::control::Discretization) -> Wrench {
        if self.failure.is_some() {
            return Wrench::zero();
        }
        let (t, x) = *self.truth.lock().unwrap_or_else(|e| e.into_inner());
        debug_assert_eq!(t, target.t);
        let last = target.t >= self.end;
        let sample = Event::Sample { values: crate::controller::values(y, target), truth: state_values(&x), last };
        if self.events.send(sample).is_err() {
            self.failure = Some("the simulation was closed before the end of the run".into());
            return Wrench::zero();
        }
        if last {
            return self.held;
        }
        match self.actions.recv() {
            Ok(w) => {
                self.held = w;
                w
            }
            Err(_) => {
                self.failure = Some("the simulation was closed before the end of the run".into());
                Wrench::zero()
            }
        }
    }

    fn rate(&self, _: &FullMeasurement, _: &(), _: &Target, _: &Wrench) {}

    fn estimate(&self, _: &FullMeasurement, _: &()) -> Option<Estimate> {
        None
    }

    fn failure(&self) -> Option<String> {
        self.failure.clone()
    }
}

/// A run in progress, waiting for the caller's action (it ends, and is dropped, with the run).
struct Session {
    actions: SyncSender<Wrench>,
    /// (In a mutex only so that `Sim` is `Sync`, as a Python class must be.)
    events: Mutex<Receiver<Event>>,
    thread: JoinHandle<()>,
}

impl Session {
    /// End the run: close the action channel (the scheme fails the run if it was waiting), read
    /// what is left and join the thread. Returns the run's end, unless it was read before.
    fn close(self) -> Option<Box<Result<Outcome, ExperimentError>>> {
        let Session { actions, events, thread } = self;
        drop(actions);
        let events = events.into_inner().unwrap_or_else(|e| e.into_inner());
        let end = events.iter().fold(None, |end, e| if let Event::End(r) = e { Some(r) } else { end });
        let _ = thread.join();
        end
    }
}

/// The co-simulation, stepped (module text).
#[pyclass(module = "ftauv._native")]
pub struct Sim {
    spec: RunSpec,
    /// The spec of the last run started (its scenario may be another than `spec`'s).
    run_spec: Option<RunSpec>,
    session: Option<Session>,
    /// The last run's end, for `write` (and the reason of a failure).
    ended: Option<Box<Result<Outcome, ExperimentError>>>,
}

impl Sim {
    /// End the session (a run still waiting fails as closed) and keep how its run ended, or
    /// `read`, the end the caller already read from it.
    fn end_session(&mut self, py: Python<'_>, read: Option<Box<Result<Outcome, ExperimentError>>>) {
        if let Some(s) = self.session.take() {
            self.ended = py.detach(|| s.close()).or(read);
        }
    }

    /// Wait for the next event (the GIL released) and turn it into the dict the wrapper reads.
    fn next<'py>(&mut self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let s = self.session.as_ref().ok_or_else(|| PyRuntimeError::new_err("no run in progress: call reset() first"))?;
        let ev = py.detach(|| s.events.lock().unwrap_or_else(|e| e.into_inner()).recv());
        let d = PyDict::new(py);
        match ev {
            Ok(Event::Sample { values, truth, last }) => {
                d.set_item("values", values)?;
                d.set_item("truth", truth)?;
                d.set_item("truncated", last)?;
                d.set_item("terminated", false)?;
                if last {
                    // the final instant: the run ends now; keep its outcome for `write`
                    self.end_session(py, None);
                    if let Some(Err(e)) = self.ended.as_deref() {
                        d.set_item("error", ftauv::io::error_chain::chain(e))?;
                    }
                }
            }
            Ok(Event::End(r)) => {
                self.end_session(py, Some(r));
                let why = match self.ended.as_deref() {
                    Some(Err(e)) => ftauv::io::error_chain::chain(e),
                    _ => "the run ended".into(),
                };
                d.set_item("values", py.None())?;
                d.set_item("truth", py.None())?;
                d.set_item("truncated", false)?;
                d.set_item("terminated", true)?;
                d.set_item("error", why)?;
            }
            Err(_) => return Err(PyRuntimeError::new_err("the simulation's thread ended without a word (a bug: please report it)")),
        }
        Ok(d)
    }
}

#[pymethods]
impl Sim {
    #[new]
    #[pyo3(signature = (scenario, plant = "analytic", model = None, coupling = None, vehicle = None))]
    fn new(scenario: &Scenario, plant: &str, model: Option<PathBuf>, coupling: Option<&str>, vehicle: Option<&Vehicle>) -> PyResult<Self> {
        if !matches!(scenario.inner.control, ControlTiming::Sampled { .. }) {
            return Err(value_error(
                "a stepped simulation needs sampled control, the action being held for one control period: set [control] mode = \"sampled\" and rate_hz",
            ));
        }
        // the plant, model, vehicle and scenario checked as for a run (of any registered
        // scheme: `pid` reads no table of its own), then the run named for what drives it
        let base = crate::run::spec(scenario, plant, "pid", model, coupling, vehicle)?;
        let mut spec = RunSpec::driven(base.plant.clone(), "python-step", base.scenario.clone()).map_err(value_error)?;
        spec.nominal = base.nominal;
        Ok(Sim { spec, run_spec: None, session: None, ended: None })
    }

    /// Start a run (ending one in progress) of `scenario` (default: the one the simulation was
    /// made with; it must keep the same control timing): the first sample's event.
    #[pyo3(signature = (scenario = None))]
    fn reset<'py>(&mut self, py: Python<'py>, scenario: Option<&Scenario>) -> PyResult<Bound<'py, PyDict>> {
        self.close(py);
        let mut spec = self.spec.clone();
        if let Some(s) = scenario {
            s.inner.validate().map_err(value_error)?;
            if !matches!(s.inner.control, ControlTiming::Sampled { .. }) {
                return Err(value_error("a stepped simulation needs sampled control"));
            }
            spec.scenario = s.inner.clone();
        }
        let end = spec.scenario.steps() as f64 * spec.scenario.dt_s - 0.5 * spec.scenario.dt_s;
        self.run_spec = Some(spec.clone());
        let (ev_tx, ev_rx) = sync_channel::<Event>(1);
        let (act_tx, act_rx) = sync_channel::<Wrench>(1);
        let thread = std::thread::Builder::new()
            .name("ftauv-sim".into())
            .spawn(move || {
                let truth = Arc::new(Mutex::new((0.0, spec.scenario.initial_state())));
                let seen = truth.clone();
                let mut scheme = Driven { events: ev_tx.clone(), actions: act_rx, truth, end, held: Wrench::zero(), failure: None };
                let r = ftauv::sim::experiment::run_driven(&spec, &mut scheme, &mut |t, x| {
                    *seen.lock().unwrap_or_else(|e| e.into_inner()) = (t, *x);
                });
                drop(scheme);
                let _ = ev_tx.send(Event::End(Box::new(r)));
            })
            .map_err(|e| PyRuntimeError::new_err(format!("cannot start the simulation's thread: {e}")))?;
        self.session = Some(Session { actions: act_tx, events: Mutex::new(ev_rx), thread });
        self.ended = None;
        self.next(py)
    }

    /// Hold `action` (force N, moment N m, body frame, before saturation) for one control period
    /// and return the next sample's event (or the end's).
    fn step<'py>(&mut self, py: Python<'py>, action: [f64; 6]) -> PyResult<Bound<'py, PyDict>> {
        let s = self.session.as_ref().ok_or_else(|| PyRuntimeError::new_err("the run has ended (or not started): call reset() first"))?;
        if !action.iter().all(|x| x.is_finite()) {
            return Err(value_error(format!("the action must be 6 finite numbers, got {action:?}")));
        }
        let w = Wrench::new(Vector3::new(action[0], action[1], action[2]), Vector3::new(action[3], action[4], action[5]));
        if s.actions.send(w).is_err() {
            return Err(PyRuntimeError::new_err("the simulation's run is no longer running: call reset()"));
        }
        self.next(py)
    }

    /// End a run in progress (its scheme fails it as closed); nothing when none is.
    fn close(&mut self, py: Python<'_>) {
        self.end_session(py, None);
    }

    /// The plant step (s) and the control period (s).
    #[getter]
    fn periods(&self) -> (f64, f64) {
        let sc = &self.spec.scenario;
        match sc.control {
            ControlTiming::Sampled { rate_hz, .. } => (sc.dt_s, 1.0 / rate_hz),
            ControlTiming::Continuous => (sc.dt_s, sc.dt_s),
        }
    }

    /// The limits (force N, moment N m per axis; `None` where unlimited).
    #[getter]
    fn limits(&self) -> (Option<f64>, Option<f64>) {
        (self.spec.scenario.limits.force_n, self.spec.scenario.limits.moment_nm)
    }

    /// The nominal vehicle (the model the schemes use), as a dict.
    #[getter]
    fn nominal<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let v = serde_json::to_value(&self.spec.nominal).map_err(value_error)?;
        pythonize::pythonize(py, &v).map_err(value_error)
    }

    /// The last run's summary (what `summary.json` holds), once it has ended without failing.
    #[getter]
    fn summary<'py>(&self, py: Python<'py>) -> PyResult<Option<Bound<'py, PyAny>>> {
        match self.ended.as_deref() {
            Some(Ok(o)) => {
                let v = serde_json::to_value(ftauv::outputs::report::Summary::of(o)).map_err(value_error)?;
                Ok(Some(pythonize::pythonize(py, &v).map_err(value_error)?))
            }
            _ => Ok(None),
        }
    }

    /// Write the last run as `ftauv run` writes one into `out` (`timeseries.csv`,
    /// `scenario.toml`, `summary.json`, `manifest.json`; a failed run: its trajectory up to the
    /// failure and `failure.json`).
    fn write(&self, py: Python<'_>, out: PathBuf) -> PyResult<()> {
        let (Some(ended), Some(spec)) = (self.ended.as_deref(), self.run_spec.as_ref()) else {
            return Err(PyRuntimeError::new_err("no run has ended yet: step it to the end (or close it) first"));
        };
        py.detach(|| -> Result<(), String> {
            let dir = ftauv::io::output::OutDir::open(&out).map_err(|e| e.to_string())?;
            match ended {
                Ok(o) => {
                    ftauv::outputs::report::write_run(o, &dir, std::path::Path::new("")).map_err(|e| e.to_string())?;
                    dir.finish().map_err(|e| e.to_string())
                }
                Err(e) => {
                    let log = match e {
                        ExperimentError::Run { log, .. } => log.as_deref(),
                        _ => None,
                    };
                    let details = ftauv::outputs::report::write_failed_run(spec, log, &dir, std::path::Path::new("")).map_err(|e| e.to_string())?;
                    dir.fail(&ftauv::io::error_chain::chain(e), details).map_err(|e| e.to_string())
                }
            }
        })
        .map_err(|e| pyo3::exceptions::PyOSError::new_err(e))
    }
}

impl Drop for Sim {
    fn drop(&mut self) {
        if let Some(s) = self.session.take() {
            s.close();
        }
    }
}
