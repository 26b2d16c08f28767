//! A vehicle as data: the parameters of (18)-(20), (24)-(25) in a TOML file
//! (`vehicles/kambara.toml` holds every field with its source).
//!
//! Every field is required, unknown fields are rejected, every array has exactly its length, and
//! the values are validated ([`VehicleParams::validate`]); errors name the field. Units SI, body
//! frame B (x forward, z down), the B origin at the centre of gravity.

use std::path::Path;

use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

use super::params::ParamError;
use super::params::VehicleParams;

/// The file's content.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct VehicleFile {
    /// The vehicle's name.
    pub name: String,
    /// Where the numbers come from (a citation).
    pub source: String,
    /// `diag(M1)`: surge, sway, heave inertia including added mass (kg).
    #[serde(deserialize_with = "crate::io::input::arrays::exact")]
    pub m1: [f64; 3],
    /// `diag(M2)`: roll, pitch, yaw inertia including added inertia (kg m^2).
    #[serde(deserialize_with = "crate::io::input::arrays::exact")]
    pub m2: [f64; 3],
    /// Linear translational damping (N s/m).
    #[serde(deserialize_with = "crate::io::input::arrays::exact")]
    pub d1_lin: [f64; 3],
    /// Quadratic translational damping (N s^2/m^2).
    #[serde(deserialize_with = "crate::io::input::arrays::exact")]
    pub d1_quad: [f64; 3],
    /// Linear rotational damping (N m s/rad).
    #[serde(deserialize_with = "crate::io::input::arrays::exact")]
    pub d2_lin: [f64; 3],
    /// Quadratic rotational damping (N m s^2/rad^2).
    #[serde(deserialize_with = "crate::io::input::arrays::exact")]
    pub d2_quad: [f64; 3],
    /// Weight `W` (N).
    pub weight: f64,
    /// Buoyancy `B` (N).
    pub buoyancy: f64,
    /// Centre of gravity in B (m); the B origin is the CG, so `[0, 0, 0]`.
    #[serde(deserialize_with = "crate::io::input::arrays::exact")]
    pub r_g: [f64; 3],
    /// Centre of buoyancy in B (m; `z < 0` is above the CG).
    #[serde(deserialize_with = "crate::io::input::arrays::exact")]
    pub r_b: [f64; 3],
}

/// A vehicle file that cannot be used.
#[derive(Debug, thiserror::Error)]
pub enum VehicleError {
    /// The file cannot be read.
    #[error(transparent)]
    Read(#[from] crate::io::input::InputError),
    /// The file is not a vehicle.
    #[error("vehicle file {path}: {error}")]
    Parse {
        /// Path.
        path: String,
        /// The field and what is wrong with it.
        error: crate::io::input::TomlError,
    },
    /// A value out of range.
    #[error("vehicle file {path}: {error}")]
    Invalid {
        /// Path.
        path: String,
        /// Which parameter, and why.
        error: ParamError,
    },
}

fn v3(a: &[f64; 3]) -> Vector3<f64> {
    Vector3::new(a[0], a[1], a[2])
}

impl VehicleFile {
    /// Parse a vehicle file's TOML text (not yet validated); the error names the field. One
    /// instance of the deserialiser, in the library, for every caller.
    pub fn from_toml(text: &str) -> Result<Self, crate::io::input::TomlError> {
        crate::io::input::parse_toml(text)
    }

    /// The file of parameters `p`, named `name`, from `source` (the inverse of
    /// [`VehicleFile::params`]).
    pub fn of(name: &str, source: &str, p: &VehicleParams) -> Self {
        let a = |v: &Vector3<f64>| [v[0], v[1], v[2]];
        VehicleFile {
            name: name.into(),
            source: source.into(),
            m1: a(&p.m1),
            m2: a(&p.m2),
            d1_lin: a(&p.d1_lin),
            d1_quad: a(&p.d1_quad),
            d2_lin: a(&p.d2_lin),
            d2_quad: a(&p.d2_quad),
            weight: p.weight,
            buoyancy: p.buoyancy,
            r_g: a(&p.r_g),
            r_b: a(&p.r_b),
        }
    }

    /// Check the file as physics: [`VehicleParams::validate`] and a positive semi-definite added
    /// mass (`VehicleParams::validate_added_mass`).
    pub fn validate(&self) -> Result<(), ParamError> {
        let p = self.params();
        p.validate()?;
        p.validate_added_mass()
    }

    /// The parameters (not yet validated).
    pub fn params(&self) -> VehicleParams {
        VehicleParams {
            m1: v3(&self.m1),
            m2: v3(&self.m2),
            d1_lin: v3(&self.d1_lin),
            d1_quad: v3(&self.d1_quad),
            d2_lin: v3(&self.d2_lin),
            d2_quad: v3(&self.d2_quad),
            weight: self.weight,
            buoyancy: self.buoyancy,
            r_g: v3(&self.r_g),
            r_b: v3(&self.r_b),
        }
    }
}

impl VehicleParams {
    /// Read, parse and validate a vehicle file.
    pub fn from_file(path: &Path) -> Result<Self, VehicleError> {
        let shown = path.display().to_string();
        let text = crate::io::input::files::read_text(path, crate::io::input::MAX_TOML_BYTES, "vehicle file")?;
        let f = VehicleFile::from_toml(&text).map_err(|error| VehicleError::Parse { path: shown.clone(), error })?;
        let p = f.params();
        f.validate().map_err(|error| VehicleError::Invalid { path: shown, error })?;
        Ok(p)
    }
}
