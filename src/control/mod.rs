//! Control laws of Sec. IV and their gains.
//!
//! - [`finite_time`]: the finite-time laws `tau1` (35)/(46) and `tau2` (39)/(47);
//! - [`backstepping`]: the observer-backstepping baseline (48), (49) with Table II's gains;
//! - [`gains`]: Table I's parameters, their validation, and the lower bounds of Theorems 1, 2, 4;
//! - [`saturation`]: actuator limits applied to the commanded wrench;
//! - [`exponent`]: fractional powers given as ratios of (odd) integers.
//!
//! All laws use the *nominal* vehicle parameters and return body-frame force (N) and moment (N m).

pub mod backstepping;
pub mod exponent;
pub mod finite_time;
pub mod gains;
pub mod saturation;

pub use backstepping::{Backstepping, BacksteppingGains};
pub use exponent::Exponent;
pub use finite_time::{FtRotational, FtTranslational};
pub use gains::{FiniteTimeGains, GainError};
pub use saturation::{Saturation, SaturationError, SaturationMode};
