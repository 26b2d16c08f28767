//! The vehicle and its world: parameters, hydrodynamics, the current, the disturbance, the two plants, and the MuJoCo C API behind safe wrappers.

pub mod initial_state;
pub mod vehicle;
pub mod hydro;
pub mod current;
pub mod disturbance;
pub mod plant;
#[cfg(feature = "mujoco")]
#[allow(unsafe_code)]
pub mod mujoco;
