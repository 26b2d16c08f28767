//! Scenarios and vehicles as Python objects (`ftauv._native.Scenario`, `ftauv._native.Vehicle`);
//! the `ftauv` package wraps them with attribute access (`ftauv.Scenario`, `ftauv.Vehicle`).
//!
//! A scenario is [`ftauv::sim::scenario::Scenario`] (Sec. V as data; its TOML format is
//! `scenarios/paper.toml`); a vehicle is a [`ftauv::model::vehicle::file::VehicleFile`] (the parameters
//! of (18)-(20), (24)-(25), SI units, body frame; the format of `vehicles/*.toml`). Changes go
//! through [`crate::doc::set`]: every change is checked as a file would be ([`Scenario::validate`],
//! [`VehicleParams::validate`]) and a `ValueError` names the field.

use std::path::PathBuf;

use ftauv::sim::scenario::Scenario as RsScenario;
use ftauv::model::vehicle::VehicleFile;
use ftauv::model::vehicle::VehicleParams;
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::doc::{self, value_error};

/// A simulation scenario: Sec. V of the paper or any variation of it (every field of
/// `scenarios/paper.toml`). Build one with `preset`, `from_toml` or `from_file`.
#[pyclass(module = "ftauv._native", name = "Scenario", eq)]
#[derive(Clone, PartialEq)]
pub struct Scenario {
    pub inner: RsScenario,
}

fn changes<'py>(d: &Bound<'py, PyDict>) -> PyResult<Vec<(String, Bound<'py, PyAny>)>> {
    d.iter().map(|(k, v)| Ok((k.extract::<String>()?, v))).collect()
}

#[pymethods]
impl Scenario {
    /// A preset by name (`presets()` lists them).
    #[staticmethod]
    fn preset(name: &str) -> PyResult<Self> {
        if !ftauv::sim::scenario::PRESETS.contains(&name) {
            return Err(value_error(format!("no preset `{name}`: the presets are {}", ftauv::sim::scenario::PRESETS.join(", "))));
        }
        Ok(Scenario { inner: RsScenario::load(name).map_err(value_error)? })
    }

    /// The presets' names.
    #[staticmethod]
    fn presets() -> Vec<&'static str> {
        ftauv::sim::scenario::PRESETS.to_vec()
    }

    /// Parse and check TOML text (every field required, as in a file).
    #[staticmethod]
    fn from_toml(text: &str) -> PyResult<Self> {
        let s = RsScenario::from_toml(text).map_err(|e| value_error(format!("scenario: {}", e.0)))?;
        s.validate().map_err(value_error)?;
        Ok(Scenario { inner: s })
    }

    /// Read and check a scenario file.
    #[staticmethod]
    fn from_file(path: PathBuf) -> PyResult<Self> {
        let s = RsScenario::from_file(&path).map_err(value_error)?;
        s.validate().map_err(value_error)?;
        Ok(Scenario { inner: s })
    }

    /// As TOML text (every field): what `ftauv run --scenario FILE` reads.
    fn to_toml(&self) -> String {
        self.inner.to_toml()
    }

    /// The value at a field path (`"disturbance.scale"`; tables as dicts, arrays as lists;
    /// `""` for the whole scenario).
    #[pyo3(signature = (path = ""))]
    fn get<'py>(&self, py: Python<'py>, path: &str) -> PyResult<Bound<'py, PyAny>> {
        doc::get(py, &self.inner, path)
    }

    /// Set the fields of `changes` (`{path: value}`) at once, checked together: on an error
    /// (a `ValueError` naming the field) nothing changes.
    fn update(&mut self, changes_: &Bound<'_, PyDict>) -> PyResult<()> {
        self.inner = doc::set(&self.inner, &changes(changes_)?, |s| s.validate().map_err(|e| e.to_string()))?;
        Ok(())
    }

    /// Check ranges and consistency (every change is checked already; this re-checks).
    fn validate(&self) -> PyResult<()> {
        self.inner.validate().map_err(value_error)
    }

    /// An independent copy.
    fn copy(&self) -> Self {
        self.clone()
    }

    fn __repr__(&self) -> String {
        format!("Scenario(name={:?}, duration_s={}, dt_s={})", self.inner.name, self.inner.duration_s, self.inner.dt_s)
    }
}

/// A vehicle's parameters (the format of `vehicles/*.toml`: `m1`, `m2`, `d1_lin`, `d1_quad`,
/// `d2_lin`, `d2_quad`, `weight`, `buoyancy`, `r_g`, `r_b`; SI units, body frame, the origin at
/// the centre of gravity): the nominal vehicle the schemes use and the analytic plant perturbs.
#[pyclass(module = "ftauv._native", name = "Vehicle", eq)]
#[derive(Clone, PartialEq)]
pub struct Vehicle {
    pub inner: VehicleFile,
}

fn check(f: &VehicleFile) -> Result<(), String> {
    ftauv::sim::scenario::check_name(&f.name).map_err(|e| format!("name: {}", e.0))?;
    f.validate().map_err(|e| e.to_string())
}

impl Vehicle {
    /// The parameters.
    pub fn params(&self) -> VehicleParams {
        self.inner.params()
    }
}

#[pymethods]
impl Vehicle {
    /// Kambara with the paper's Sec. V values (those of `models/kambara.xml`).
    #[staticmethod]
    fn kambara() -> Self {
        Vehicle { inner: VehicleFile::of("kambara", "the paper's Sec. V (built into ftauv)", &VehicleParams::kambara()) }
    }

    /// Read and check a vehicle file (`vehicles/bluerov2-heavy.toml`).
    #[staticmethod]
    fn from_file(path: PathBuf) -> PyResult<Self> {
        let text = ftauv::io::input::files::read_text(&path, ftauv::io::input::MAX_TOML_BYTES, "vehicle file").map_err(value_error)?;
        let v = Vehicle::from_toml(&text).map_err(|e| value_error(format!("vehicle file {}: {e}", path.display())))?;
        Ok(v)
    }

    /// Parse and check vehicle TOML text.
    #[staticmethod]
    fn from_toml(text: &str) -> PyResult<Self> {
        let f = VehicleFile::from_toml(text).map_err(|e| value_error(e.0))?;
        check(&f).map_err(value_error)?;
        Ok(Vehicle { inner: f })
    }

    /// The vehicle of an MJCF model (what the MuJoCo plant simulates; needs the `mujoco` feature).
    #[staticmethod]
    fn from_model(path: PathBuf) -> PyResult<Self> {
        let setup = ftauv::sim::experiment::PlantSetup::new(
            ftauv::sim::experiment::PlantKind::Analytic,
            ftauv::model::plant::Coupling::Callback,
            Some(&path),
        )
        .map_err(value_error)?;
        let p = setup.nominal().map_err(value_error)?;
        let name = path.file_stem().map_or("model".into(), |s| s.to_string_lossy().into_owned());
        let name: String =
            name.chars().map(|c| if c.is_ascii_alphanumeric() || c == '-' || c == '_' { c } else { '_' }).collect();
        Ok(Vehicle { inner: VehicleFile::of(&name, &format!("MJCF model {}", path.display()), &p) })
    }

    /// As TOML text (what `--vehicle FILE` reads).
    fn to_toml(&self) -> String {
        toml_text(&self.inner)
    }

    /// The value at a field path (`"m1"`, `"m1.0"`; `""` for all of it).
    #[pyo3(signature = (path = ""))]
    fn get<'py>(&self, py: Python<'py>, path: &str) -> PyResult<Bound<'py, PyAny>> {
        doc::get(py, &self.inner, path)
    }

    /// Set the fields of `changes` (`{path: value}`) at once, checked together.
    fn update(&mut self, changes_: &Bound<'_, PyDict>) -> PyResult<()> {
        self.inner = doc::set(&self.inner, &changes(changes_)?, check)?;
        Ok(())
    }

    /// Check the parameters.
    fn validate(&self) -> PyResult<()> {
        check(&self.inner).map_err(value_error)
    }

    /// An independent copy.
    fn copy(&self) -> Self {
        self.clone()
    }

    fn __repr__(&self) -> String {
        format!("Vehicle(name={:?}, weight={}, buoyancy={})", self.inner.name, self.inner.weight, self.inner.buoyancy)
    }
}

fn toml_text(f: &VehicleFile) -> String {
    toml::to_string(f).expect("a vehicle always serialises")
}
