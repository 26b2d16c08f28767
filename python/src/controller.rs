//! A controller written in Python, run as a scheme: `ftauv.register_controller(name, factory)`.
//!
//! The scheme measures the full state (`FullMeasurement`: `r`, `q`, `v`, `omega`, what the
//! sensors or the navigation filter give, as `ft-state` and `pid` read it) and asks the Python
//! object for the wrench at each evaluation: at every control sample (sampled control) or at
//! every integrator stage (continuous control). The Python side (`ftauv/_controller.py`) turns the
//! flat tuples handed over here into numpy arrays and checks what the user's `command` returns,
//! so this module only moves floats:
//!
//! - `reset(nominal)`: once per run, with the nominal vehicle (`VehicleParams` as a dict);
//! - `command(values)`: `values` = `t`, then `r` (3, m, NED), `q` (4: `eta`, `eps`; body to NED),
//!   `v` (3, m/s, body), `omega` (3, rad/s, body), then the desired motion: `r_d`, `r_d_dot`,
//!   `r_d_ddot` (3 each, NED), `q_d` (4), `w_dd`, `w_dd_dot` (3 each, desired frame), `R(q)` (9,
//!   row-major), `e_q` (4, (28)), `v_d`, `omega_d`, `omega_d_dot` (3 each, body; (26), (31)):
//!   [`VALUES`] floats; it returns 6 floats, the force (N) and the moment (N m) in the body frame,
//!   before saturation.
//!
//! The GIL is taken for each call (a run releases it), so Python controllers in a sweep's threads
//! take turns. An exception, or anything but 6 finite floats, ends the run: the scheme reports it
//! through [`Scheme::failure`], on one line with its traceback, and the loop stops with
//! `RunError::Scheme` (the log up to that step kept).

use std::sync::Mutex;

use ftauv::base::wrench::Wrench;
use ftauv::gnc::observer::{Estimate, ObserverInit};
use ftauv::gnc::reference::Target;
use ftauv::gnc::scheme::Scheme;
use ftauv::gnc::sensing::FullMeasurement;
use ftauv::model::vehicle::VehicleParams;
use nalgebra::Vector3;
use pyo3::prelude::*;
use pyo3::types::PyTuple;

use crate::doc::value_error;

/// Floats handed to `command`: `t`, the measurement (13) and the desired motion (45).
pub const VALUES: usize = 1 + 13 + 45;

/// A Python controller (the adapter of `ftauv/_controller.py`) as a scheme.
pub struct PyScheme {
    adapter: Option<Py<PyAny>>,
    /// The first failure (the run stops at it).
    failure: Mutex<Option<String>>,
}

/// An exception on one line: its type and message, and where it was raised (the traceback's
/// lines joined with ` | `).
fn one_line(py: Python<'_>, e: &PyErr) -> String {
    let text = (|| -> PyResult<String> {
        let tb = py.import("traceback")?;
        let lines: Vec<String> = tb.call_method1("format_exception", (e.clone_ref(py),))?.extract()?;
        // the lines of the exception and its frames, without the marks under the failing
        // expression (`^^^`, `~~~`)
        let marks = |l: &str| l.chars().all(|c| matches!(c, '^' | '~' | ' '));
        Ok(lines.iter().flat_map(|l| l.lines()).map(str::trim).filter(|l| !l.is_empty() && !marks(l)).collect::<Vec<_>>().join(" | "))
    })();
    text.unwrap_or_else(|_| e.to_string())
}

impl PyScheme {
    /// The controller `factory()` makes, reset for a run of the nominal vehicle `nominal`.
    pub fn new(factory: &Py<PyAny>, nominal: &VehicleParams) -> Self {
        Python::attach(|py| {
            let made = (|| -> PyResult<Py<PyAny>> {
                let v = serde_json::to_value(nominal).map_err(value_error)?;
                let adapter = factory.call0(py)?;
                adapter.call_method1(py, "reset", (pythonize::pythonize(py, &v).map_err(value_error)?,))?;
                Ok(adapter)
            })();
            match made {
                Ok(a) => PyScheme { adapter: Some(a), failure: Mutex::new(None) },
                Err(e) => PyScheme { adapter: None, failure: Mutex::new(Some(format!("making and resetting it raised: {}", one_line(py, &e)))) },
            }
        })
    }

    fn fail(&self, why: String) -> Wrench {
        let mut f = self.failure.lock().unwrap_or_else(|e| e.into_inner());
        if f.is_none() {
            *f = Some(why);
        }
        Wrench::zero()
    }
}

fn push3(out: &mut Vec<f64>, v: &Vector3<f64>) {
    out.extend_from_slice(v.as_slice());
}

/// `r`, `q` (`eta`, `eps`), `v`, `omega` of `y`: 13 floats (also the stepped simulation's true
/// state, `crate::sim`).
pub(crate) fn push_measurement(out: &mut Vec<f64>, y: &FullMeasurement) {
    push3(out, &y.r);
    out.push(y.q.eta);
    push3(out, &y.q.eps);
    push3(out, &y.v);
    push3(out, &y.w);
}

/// `values` of the module text (also the stepped simulation's, `crate::sim`).
pub(crate) fn values(y: &FullMeasurement, t: &Target) -> Vec<f64> {
    let mut out = Vec::with_capacity(VALUES);
    out.push(t.t);
    push_measurement(&mut out, y);
    for v in [&t.rs.r_d, &t.rs.r_d_dot, &t.rs.r_d_ddot] {
        push3(&mut out, v);
    }
    out.push(t.rs.q_d.eta);
    push3(&mut out, &t.rs.q_d.eps);
    push3(&mut out, &t.rs.w_dd);
    push3(&mut out, &t.rs.w_dd_dot);
    for i in 0..3 {
        for j in 0..3 {
            out.push(t.des.rot[(i, j)]);
        }
    }
    out.push(t.des.e_q.eta);
    push3(&mut out, &t.des.e_q.eps);
    for v in [&t.des.v_d, &t.des.omega_d, &t.des.omega_d_dot] {
        push3(&mut out, v);
    }
    debug_assert_eq!(out.len(), VALUES);
    out
}

impl Scheme for PyScheme {
    type Meas = FullMeasurement;
    type State = ();

    fn init(&mut self, _: &FullMeasurement, _: &Target, _: &ObserverInit) {}

    fn command(&self, y: &FullMeasurement, _: &(), target: &Target) -> Wrench {
        if self.failure().is_some() {
            return Wrench::zero();
        }
        let Some(adapter) = &self.adapter else { return Wrench::zero() };
        let got = Python::attach(|py| {
            let args = PyTuple::new(py, values(y, target))?;
            let out = adapter.call_method1(py, "command", (args,))?;
            out.extract::<[f64; 6]>(py).map_err(PyErr::from)
        });
        match got {
            Ok(w) if w.iter().all(|x| x.is_finite()) => Wrench::new(Vector3::new(w[0], w[1], w[2]), Vector3::new(w[3], w[4], w[5])),
            Ok(w) => self.fail(format!("command returned a wrench that is not finite: {w:?}")),
            Err(e) => Python::attach(|py| self.fail(format!("command raised: {}", one_line(py, &e)))),
        }
    }

    fn rate(&self, _: &FullMeasurement, _: &(), _: &Target, _: &Wrench) {}

    fn estimate(&self, _: &FullMeasurement, _: &()) -> Option<Estimate> {
        None
    }

    fn failure(&self) -> Option<String> {
        self.failure.lock().unwrap_or_else(|e| e.into_inner()).clone()
    }
}

/// Register the Python `factory` (a callable making an adapter with `reset` and `command`) as
/// the scheme `name`, for every later run in this process.
#[pyfunction]
#[pyo3(signature = (name, about, factory))]
pub fn register_controller(name: &str, about: &str, factory: Py<PyAny>) -> PyResult<()> {
    ftauv::sim::registry::register(name, about, move |_scenario, nominal| PyScheme::new(&factory, nominal)).map_err(value_error)
}
