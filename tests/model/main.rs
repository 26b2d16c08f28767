//! The model layer and below: the algebra, the two plants and their agreement, the MuJoCo bindings and hook, vehicles as data, the current, the second vehicle.
//!
//! One test binary for the layer (each file a module, as it was a binary of its own): the crate
//! is linked once for them all.

#[path = "../common/mod.rs"]
mod common;

mod math;
mod plant;
mod mujoco;
mod mujoco_hook;
mod vehicle;
mod current;
mod bluerov2;
