//! Plants: what the controller closes the loop against.
//!
//! A [`Plant`] holds the vehicle's state in the paper's frames ([`PlantState`]) and advances it by
//! one step of length `dt`. The generalized forces (control and disturbance, B frame) are asked
//! for through [`StageInput`] at every stage the plant evaluates its dynamics, with the stage time
//! and stage state; [`Plant::stage_tableau`] says which explicit method those stages belong to, so
//! that the caller can integrate its own state (observer, controller integrators) along the same
//! stages. A plant that only takes one wrench per step and holds it (MuJoCo's `xfrc_applied`)
//! returns `None` there.
//!
//! Plants:
//! - [`AnalyticPlant`]: (24)-(25) integrated by classical RK4 (pure Rust);
//! - `MujocoPlant` (feature `mujoco`): MuJoCo 2.2's rigid-body step plus the Rust hydrodynamics.

mod analytic;
mod clock;
#[cfg(feature = "mujoco")]
pub mod mjcf;
#[cfg(feature = "mujoco")]
mod mujoco;
mod terms;
mod interface;

pub use analytic::{AnalyticPlant, StageWrench, rk4_step, rk4_step_in, state_rate, state_rate_in, state_rate_in_current};
pub use clock::Clock;
#[cfg(feature = "mujoco")]
pub use mujoco::{MujocoPlant, xfrc_unsupported};
pub use terms::{TERM_NAMES, TermWrenches};

pub use interface::*;
