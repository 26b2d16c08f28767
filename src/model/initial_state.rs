//! The vehicle's initial state as data (a scenario's `[initial]` table, a replay's `--initial`
//! file, the command line), checked into a [`PlantState`] of (24)-(25).

use std::path::Path;

use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

use crate::base::math::Quat;
use crate::base::state::{MAX_POSITION_M, MAX_RATE, MAX_SPEED, PlantState};

/// The vehicle's initial state as data: a scenario's `[initial]` table, a replay's `--initial`
/// file (`r`, `q`, `v`, `omega`), or the command line.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct InitialState {
    /// `r(0)` (m), NED.
    #[serde(deserialize_with = "crate::io::input::arrays::exact")]
    pub r: [f64; 3],
    /// `q(0) = [eta, eps]`, normalised on use (must be within 1e-3 of unit norm).
    #[serde(deserialize_with = "crate::io::input::arrays::exact")]
    pub q: [f64; 4],
    /// `v(0)` (m/s), body.
    #[serde(deserialize_with = "crate::io::input::arrays::exact")]
    pub v: [f64; 3],
    /// `omega(0)` (rad/s), body.
    #[serde(deserialize_with = "crate::io::input::arrays::exact")]
    pub omega: [f64; 3],
}

/// An initial state that cannot be used.
#[derive(Debug, thiserror::Error)]
pub enum InitialStateError {
    /// The file cannot be read.
    #[error(transparent)]
    Read(#[from] crate::io::input::InputError),
    /// The file is not an initial state.
    #[error("initial-state file {path}: {error}")]
    Parse {
        /// Path.
        path: String,
        /// The field and what is wrong with it.
        error: crate::io::input::TomlError,
    },
    /// A value out of range (the message names the field).
    #[error("initial state: {0}")]
    Invalid(String),
}

impl InitialState {
    /// As a plant state, checked: a unit quaternion (within 1e-3; it is then normalised), and
    /// `r`, `v`, `omega` finite and inside the region where a run is not declared diverged.
    pub fn state(&self) -> Result<PlantState, InitialStateError> {
        let n = self.q.iter().map(|c| c * c).sum::<f64>().sqrt();
        if !((n - 1.0).abs() <= 1e-3) {
            return Err(InitialStateError::Invalid(format!(
                "q = {:?} has norm {n:.6}: it must be a unit quaternion [eta, eps]",
                self.q
            )));
        }
        for (what, a, bound, unit) in
            [("r", &self.r, MAX_POSITION_M, "m"), ("v", &self.v, MAX_SPEED, "m/s"), ("omega", &self.omega, MAX_RATE, "rad/s")]
        {
            check_norm(what, a, bound, unit).map_err(InitialStateError::Invalid)?;
        }
        let v3 = |a: &[f64; 3]| nalgebra::Vector3::new(a[0], a[1], a[2]);
        Ok(PlantState { r: v3(&self.r), q: Quat::from_wxyz(self.q).normalized(), v: v3(&self.v), w: v3(&self.omega) })
    }

    /// Read a TOML file with `r`, `q`, `v`, `omega`.
    pub fn from_file(path: &Path) -> Result<Self, InitialStateError> {
        let text = crate::io::input::files::read_text(path, crate::io::input::MAX_TOML_BYTES, "initial-state file")?;
        crate::io::input::parse_toml(&text).map_err(|error| InitialStateError::Parse { path: path.display().to_string(), error })
    }
}

impl InitialState {
    /// As a plant state without the checks of [`InitialState::state`] (for a validated
    /// scenario): `q` normalised.
    pub(crate) fn to_plant_state(&self) -> PlantState {
        let v3 = |a: &[f64; 3]| Vector3::new(a[0], a[1], a[2]);
        PlantState { r: v3(&self.r), q: Quat::from_wxyz(self.q).normalized(), v: v3(&self.v), w: v3(&self.omega) }
    }
}

/// `a` (named `what`) must be finite with a norm of at most `bound` (`unit`): inside the region
/// where a run is declared diverged ([`crate::model::plant::check_state`]).
pub(crate) fn check_norm(what: &str, a: &[f64; 3], bound: f64, unit: &str) -> Result<(), String> {
    let n = a.iter().map(|c| c * c).sum::<f64>().sqrt();
    if n <= bound {
        Ok(())
    } else {
        Err(format!("{what} = {a:?} must be finite with a norm of at most {bound:e} {unit} (where a run is declared diverged)"))
    }
}
