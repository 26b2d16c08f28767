//! `ftauv._native`: the Python bindings of ftauv (pyo3, abi3 for Python >= 3.9), built by
//! maturin into the `ftauv` package (`python/ftauv/`), which wraps them in the documented API.
//!
//! - [`objects`]: `Scenario` and `Vehicle` (edited by field path, [`doc`]);
//! - [`run`]: one run, its summary and time series;
//! - [`sweep`]: Monte Carlo sweeps, locally or shard by shard for any executor;
//! - [`gains`]: the theorems' lower bounds on the finite-time gains;
//! - [`controller`]: a controller written in Python, registered and run as a scheme;
//! - [`sim`]: the co-simulation stepped from Python, one control period at a time;
//! - [`report`]: the `report.html` page of the Python studies.
//!
//! Every call that simulates releases the GIL. No Rust panic or MuJoCo error reaches Python as
//! anything but an exception (`ValueError` for bad input, `OSError` for the output directory).
#![deny(unsafe_code)]

mod controller;
mod doc;
mod gains;
mod objects;
mod report;
mod run;
mod sim;
mod sweep;

use pyo3::prelude::*;

/// The native module.
#[pymodule]
fn _native(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add("GIT", ftauv::io::provenance::GIT)?;
    m.add("MUJOCO", cfg!(feature = "mujoco"))?;
    m.add_class::<objects::Scenario>()?;
    m.add_class::<objects::Vehicle>()?;
    m.add_class::<sim::Sim>()?;
    m.add_function(wrap_pyfunction!(run::run, m)?)?;
    m.add_function(wrap_pyfunction!(report::report_page, m)?)?;
    m.add_function(wrap_pyfunction!(run::schemes, m)?)?;
    m.add_function(wrap_pyfunction!(controller::register_controller, m)?)?;
    m.add_function(wrap_pyfunction!(gains::theorem_shortfalls, m)?)?;
    m.add_function(wrap_pyfunction!(gains::theorem_bounds, m)?)?;
    m.add_function(wrap_pyfunction!(sweep::sweep_info, m)?)?;
    m.add_function(wrap_pyfunction!(sweep::sweep_draw, m)?)?;
    m.add_function(wrap_pyfunction!(sweep::sweep_local, m)?)?;
    m.add_function(wrap_pyfunction!(sweep::sweep_shard, m)?)?;
    m.add_function(wrap_pyfunction!(sweep::sweep_merge, m)?)?;
    Ok(())
}
