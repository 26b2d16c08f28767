//! `ftauv._native.run`: one closed-loop run ([`ftauv::sim::experiment::run`]), the GIL released while
//! it runs. Returns a dict: `summary` (what `summary.json` holds), `columns` and `data` (the time
//! series of `timeseries.csv`: every `output.decimation`-th sample and the last, as
//! little-endian `f64` bytes, row-major, one row per sample), and `error` (`None`, or the
//! message of a run that failed: the data then runs up to the failure and `summary` is `None`).
//! A run that cannot be set up (a bad scheme, plant, model or gain set) raises `ValueError`.

use std::path::PathBuf;

use ftauv::sim::experiment::{self, ExperimentError, PlantKind, PlantSetup, RunSpec};
use ftauv::model::plant::Coupling;
use pyo3::prelude::*;
use pyo3::types::{PyBytes, PyDict};

use crate::doc::value_error;
use crate::objects::{Scenario, Vehicle};

fn plant_kind(s: &str) -> PyResult<PlantKind> {
    match s {
        "analytic" => Ok(PlantKind::Analytic),
        "mujoco" => Ok(PlantKind::Mujoco),
        _ => Err(value_error(format!("plant `{s}`: must be `analytic` or `mujoco`"))),
    }
}

fn coupling(s: Option<&str>) -> PyResult<Coupling> {
    match s {
        None | Some("callback") => Ok(Coupling::Callback),
        Some("xfrc") => Ok(Coupling::Xfrc),
        Some(o) => Err(value_error(format!("coupling `{o}`: must be `callback` or `xfrc`"))),
    }
}

/// The run specification of the arguments, checked.
pub fn spec(
    scenario: &Scenario,
    plant: &str,
    scheme: &str,
    model: Option<PathBuf>,
    coupling_: Option<&str>,
    vehicle: Option<&Vehicle>,
) -> PyResult<RunSpec> {
    let kind = plant_kind(plant)?;
    if kind == PlantKind::Analytic && coupling_.is_some() {
        return Err(value_error(
            "coupling applies to the MuJoCo plant only (plant=\"mujoco\"), as --coupling does: drop it or set plant=\"mujoco\"",
        ));
    }
    let setup = PlantSetup::new(kind, coupling(coupling_)?, model.as_deref()).map_err(value_error)?;
    if vehicle.is_some() && (kind == PlantKind::Mujoco || setup.model.is_some()) {
        return Err(value_error(ExperimentError::VehicleTwice));
    }
    let name = ftauv::sim::registry::SchemeName::new(scheme).map_err(|e| value_error(ExperimentError::UnknownScheme(e)))?;
    scenario.inner.validate().map_err(value_error)?;
    let mut spec = RunSpec::new(setup, name, scenario.inner.clone()).map_err(value_error)?;
    if let Some(v) = vehicle {
        spec.nominal = v.params();
    }
    Ok(spec)
}

fn table<'py>(py: Python<'py>, log: &ftauv::sim::log::Log, decimation: usize, d: &Bound<'py, PyDict>) -> PyResult<()> {
    let columns = ftauv::outputs::report::timeseries::columns(log);
    let mut bytes = Vec::with_capacity(columns.len() * 8 * (log.len() / decimation.max(1) + 1));
    let mut rows = 0usize;
    for r in ftauv::outputs::report::timeseries::rows(log, decimation) {
        for x in r {
            bytes.extend_from_slice(&x.to_le_bytes());
        }
        rows += 1;
    }
    d.set_item("columns", columns)?;
    d.set_item("rows", rows)?;
    d.set_item("data", PyBytes::new(py, &bytes))?;
    Ok(())
}

/// One run; see the module docs.
#[pyfunction]
#[pyo3(signature = (scenario, plant = "analytic", scheme = "ft-output", model = None, coupling = None, vehicle = None))]
pub fn run<'py>(
    py: Python<'py>,
    scenario: &Scenario,
    plant: &str,
    scheme: &str,
    model: Option<PathBuf>,
    coupling: Option<&str>,
    vehicle: Option<&Vehicle>,
) -> PyResult<Bound<'py, PyDict>> {
    let spec = spec(scenario, plant, scheme, model, coupling, vehicle)?;
    let decimation = spec.scenario.output.decimation;
    let result = py.detach(|| experiment::run(&spec));
    let d = PyDict::new(py);
    match result {
        Ok(o) => {
            let summary = ftauv::outputs::report::Summary::of(&o);
            // through a JSON value, so that the dict is what json.load of summary.json gives (lists,
            // and a NaN as None)
            let v = serde_json::to_value(&summary).map_err(value_error)?;
            d.set_item("summary", pythonize::pythonize(py, &v).map_err(value_error)?)?;
            d.set_item("error", py.None())?;
            table(py, &o.log, decimation, &d)?;
        }
        Err(e) => {
            let ExperimentError::Run { log, .. } = &e else {
                return Err(value_error(ftauv::io::error_chain::chain(&e)));
            };
            d.set_item("summary", py.None())?;
            match log {
                Some(log) => table(py, log, decimation, &d)?,
                None => {
                    d.set_item("columns", Vec::<String>::new())?;
                    d.set_item("rows", 0)?;
                    d.set_item("data", PyBytes::new(py, &[]))?;
                }
            }
            d.set_item("error", ftauv::io::error_chain::chain(&e))?;
        }
    }
    Ok(d)
}

/// The registered schemes' names.
#[pyfunction]
pub fn schemes() -> Vec<String> {
    ftauv::sim::registry::names()
}
