//! Safe wrappers of the MuJoCo 2.2.2 C library (Debian `libmujoco-dev`): the only module tree
//! with `unsafe`. The generated bindings (`ffi`) are private; no `mj*` type appears in the
//! public API.
//!
//! - [`Model`]: a compiled `mjModel` loaded from a file (MuJoCo's error text in the `Err`),
//!   freed in `Drop`.
//! - [`Data`]: an `mjData` borrowing its model, freed in `Drop`; `step`/`forward` report fatal
//!   errors and warnings (bad `qacc` resets) as [`MjError`].
//! - [`PassiveHook`]/[`PassiveStage`]: per-thread dispatch of the process-global
//!   `mjcb_passive` callback, for forces evaluated at every integrator stage.
//! - [`GlContext`] (an OSMesa off-screen context or a GLFW window) and [`Renderer`]: MuJoCo's
//!   own renderer (`mjv_*`, `mjr_*`), for `ftauv render` and `ftauv view`.
//!
//! Loading a model first checks that the library is 2.2.2 (`mj_version() == 222`) and installs
//! MuJoCo's error and warning handlers, so that MuJoCo never prints and exits, never waits on
//! stdin, and never writes `MUJOCO_LOG.TXT`.

mod data;
mod error;
mod ffi;
mod gl;
mod handlers;
mod model;
mod passive;
mod visual;

pub use data::Data;
pub use error::MjError;
pub use gl::{GlContext, Key};
pub use model::{Actuator, Integrator, Model};
pub use passive::{PassiveHook, PassiveStage};
pub use visual::{CameraPose, Decor, Renderer};

/// Check the library version and install the handlers (also done by [`Model::load`]).
pub fn init() -> Result<(), MjError> {
    handlers::init()
}

/// The version string of the loaded library.
pub fn version() -> Result<String, MjError> {
    handlers::init()?;
    // SAFETY: mj_versionString returns a static NUL-terminated string.
    Ok(unsafe { std::ffi::CStr::from_ptr(ffi::mj_versionString()) }.to_string_lossy().into_owned())
}
