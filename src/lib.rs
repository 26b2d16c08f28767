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
//! ## One step of the closed loop ([`runner`])
//! sense (`r, q, omega`; [`sensing`]) -> observe ([`observer`]) -> reference ([`reference`](mod@reference)) ->
//! control ([`control`], [`scheme`]) -> saturate ([`control::saturation`]) -> disturb
//! ([`disturbance`]) -> plant step ([`plant`]) -> log ([`log`]); then [`metrics`] and
//! [`report`] read the log.
//!
//! ## Map
//! - the paper's algebra and model: [`math`], [`vehicle`], [`reference`](mod@reference), [`disturbance`];
//! - past the paper: the ocean [`current`] (both plants), the thrusters and their allocation
//!   ([`actuation`]), the [`sensors`];
//! - laws and observers: [`control`] (finite-time (35)/(39)/(46)/(47), backstepping (48)/(49),
//!   gains of Theorems 1, 2, 4, saturation, the explicit and implicit sampled laws), [`observer`] ((42)-(44), (50)), [`scheme`] (their
//!   pairings as continuous-time systems);
//! - the vehicle state: [`state`]; plants: [`plant`] (analytic RK4; MuJoCo with the plugin [`hydro`] and the frame mapping
//!   [`frames`]), [`integrate`]; the MuJoCo C API behind safe wrappers: `mujoco` (feature
//!   `mujoco`, the only `unsafe` code);
//! - experiments: [`scenario`] (Sec. V as data), [`experiment`] (one run), [`study`] (several runs
//!   in parallel), [`sweep`] (Monte Carlo sweeps: paired draws, streamed rows, resume, shards,
//!   aggregates), [`sampling`] (every scheme across control rates and plant steps), [`input`] (capped, strictly parsed input files), [`compare`] (the two plants against each other), [`replay`] (a recorded wrench
//!   through a plant), [`feasibility`], [`provenance`];
//! - outputs: [`log`], [`metrics`] (from a log, or online as a run goes; with the control's [`roughness`]), [`report`] (CSV, JSON, tables, figures, the paper's report),
//!   [`output`] (locked, atomically written output directories with a completion manifest),
//!   [`video`] (a run drawn by MuJoCo's renderer: `render` into MP4/GIF, `view` live);
//!   the command line: [`cli`].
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
pub mod cli;
