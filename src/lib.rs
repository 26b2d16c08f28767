//! # ftauv — finite-time output-feedback tracking of AUVs
//!
//! A reference implementation of *Finite-Time Output Feedback Tracking Control for Autonomous
//! Underwater Vehicles* on the Kambara AUV (and on any vehicle given as data, such as the BlueROV2
//! Heavy): the 6-DOF plant (24)-(25) with quaternion attitude and
//! restoring forces (19), the finite-time controllers (35), (39), the finite-time observer
//! (42)-(44), the output-feedback scheme (46)-(47), the gain conditions of Theorems 1, 2, 4, and
//! the Sec. V simulations.
//!
//! ## Frames and units
//! - Inertial frame I: North-East-Down (z down). Body frame B: origin at the centre of gravity,
//!   x forward, z down. SI units throughout (m, s, kg, N, N m, rad).
//! - `r`: position of the B origin in I. `q = [eta, eps]` (scalar first): attitude, B -> I.
//!   `v`, `omega`: body-frame velocities. `tau = [tau1; tau2]`: body-frame force and moment.
//!
//! ## One step of the closed loop ([`sim::runner`])
//! sense (`r, q, omega`; [`gnc::sensing`], [`gnc::sensors`]) -> observe ([`gnc::observer`]) ->
//! reference ([`gnc::reference`]) -> control ([`gnc::control`], [`gnc::scheme`]) -> saturate
//! ([`gnc::control::saturation`]) or allocate to thrusters ([`gnc::actuation`]) -> disturb
//! ([`model::disturbance`]) -> plant step ([`model::plant`]) -> record ([`sim::log`] or the
//! online [`sim::metrics`]); then [`outputs`] write what was recorded.
//!
//! ## Layers
//! The modules are layers; a module imports only its own layer and those below it, and no two
//! files import each other, directly or around a circle (`tests/faces/layers.rs` reads the imports
//! from the code and holds both rules):
//!
//! 1. [`base`]: the algebra and numerics (quaternions, `sig^a`, the SIMD lane type, random
//!    streams, the state of (24)-(25), the wrench, the frame mapping, the integrator);
//! 2. [`io`]: strictly parsed, capped input files; locked, atomically written output
//!    directories; the console; provenance;
//! 3. [`model`]: the vehicle, hydrodynamics, the current, the disturbance, the two plants, and
//!    the MuJoCo C API behind safe wrappers (feature `mujoco`, the only `unsafe` code);
//! 4. [`gnc`]: measurements and sensors, the reference, observers, control laws, actuation,
//!    schemes (observer and law pairings), feasibility;
//! 5. [`sim`]: scenarios as data, the scheme registry (the one name type, [`sim::registry::SchemeName`]),
//!    the closed-loop runner, its log and metrics, one experiment, the SIMD lanes' loop;
//! 6. [`outputs`]: CSV and JSON, tables, figures, HTML, video;
//! 7. [`studies`]: the paper's comparison, the plants compared, replay, sampling, noise, sweeps;
//! 8. the command line: not part of the library; the binary (`src/main.rs`, `src/cli/`) is
//!    built on the public API above.
//!
//! What a script needs is in [`prelude`].
#![warn(missing_docs)]
// the FFI lives in `mujoco` alone; everywhere else unsafe code is an error
#![deny(unsafe_code)]
// `!(x <= limit)` is used on purpose: a NaN must fail every check.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

pub mod base;
pub mod io;
pub mod model;
pub mod gnc;
pub mod sim;
pub mod outputs;
pub mod studies;

pub mod prelude {
    //! What a script or a new scheme needs, in one import: `use ftauv::prelude::*;`.
    //!
    //! A scenario ([`Scenario`], a preset or a file), a vehicle ([`VehicleParams`]), a plant set-up
    //! ([`PlantSetup`]: analytic or MuJoCo, its model and vehicle files), one run ([`RunSpec`],
    //! [`run`], its [`Outcome`]), a scheme of your own ([`Scheme`], [`Composed`], [`Controller`],
    //! [`Observer`], registered by name with [`register`] or [`register_with_gains`] and named by
    //! [`SchemeName`]; what its law reads: the [`Target`], the [`OutputMeasurement`], what the
    //! observer has [`Seen`]; what it returns: a [`Wrench`]; [`Measured`], the observer that is the
    //! measured state), and a Monte Carlo sweep ([`SweepSpec`], [`Sweep`]).

    pub use crate::base::wrench::Wrench;
    pub use crate::gnc::control::Controller;
    pub use crate::gnc::observer::{Estimate, Measured, Observer, ObserverInit, Seen};
    pub use crate::gnc::reference::Target;
    pub use crate::gnc::sensing::OutputMeasurement;
    pub use crate::gnc::scheme::{Composed, Scheme};
    pub use crate::model::plant::Coupling;
    pub use crate::model::vehicle::VehicleParams;
    pub use crate::sim::experiment::{ExperimentError, Outcome, PlantKind, PlantSetup, RunSpec, run};
    pub use crate::sim::registry::{SchemeName, register, register_with_gains};
    pub use crate::sim::scenario::Scenario;
    pub use crate::studies::sweep::{Sweep, SweepSpec};
}
