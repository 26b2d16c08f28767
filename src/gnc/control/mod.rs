//! Control laws of Sec. IV and their gains.
//!
//! - [`finite_time`]: the finite-time laws `tau1` (35)/(46) and `tau2` (39)/(47);
//! - [`backstepping`]: the observer-backstepping baseline (48), (49) with Table II's gains;
//! - [`discrete`]: the finite-time laws in a sampled controller (explicit or implicit);
//! - [`gains`]: Table I's parameters, their validation, and the lower bounds of Theorems 1, 2, 4;
//! - [`pid`]: the PID baseline (not from the paper) with anti-windup;
//! - [`saturation`]: actuator limits applied to the commanded wrench;
//! - [`exponent`]: fractional powers given as ratios of (odd) integers.
//!
//! All laws use the *nominal* vehicle parameters and return body-frame force (N) and moment (N m).
//! Each is a [`Controller`]: it takes the measured attitude and rate, what an observer estimates
//! ([`Seen`](crate::gnc::observer::Seen)), and the desired motion, so that any observer can feed it.

pub mod backstepping;
pub mod discrete;
pub mod exponent;
pub mod finite_time;
pub mod gains;
pub mod pid;
pub mod saturation;
mod controller;

pub use backstepping::{Backstepping, BacksteppingGains};
pub use discrete::Discretization;
pub use exponent::Exponent;
pub use finite_time::FtLaws;
pub use finite_time::{FtRotational, FtTranslational};
pub use gains::{FiniteTimeGains, GainError};
pub use saturation::{Saturation, SaturationError, SaturationMode};



pub use controller::*;
