//! Velocity observers: they reconstruct the unmeasured body velocity `v` from the measured
//! position `r`, attitude `q` and the applied force `tau1`.
//!
//! Both observe the translational subsystem in the coordinates `z1 = r`, `z2 = R(q) M1 v` (32),
//! where (33) has no Coriolis term, with the same model part (`ZModel`, nominal parameters) and
//! different injections of `z~1 = r - z^1`:
//! - [`finite_time`]: the finite-time convergent observer (42)-(44), `sig^alpha` injections;
//! - [`passive`]: the passivity-based observer (50) of the backstepping baseline, linear
//!   injections (it is (42) with `alpha1 = 1`);
//! - [`measured`]: no observer: the measured `r`, `v` of the state-feedback laws (35), (39);
//! - `differentiator`: no observer but `v^` differentiated from the measured position (the
//!   naive alternative the paper rejects).
//!
//! Each is an [`Observer`]: a state, its rate from the measurement and the applied force, and
//! what it hands a controller ([`Seen`]). Any observer pairs with any controller
//! ([`crate::gnc::control::Controller`]) into a scheme ([`crate::gnc::scheme::Composed`]).

pub(crate) mod differentiator;
pub mod finite_time;
pub mod measured;
pub mod passive;
mod estimator;

pub use finite_time::FtObserver;
pub use measured::Measured;
pub use passive::PassiveObserver;




pub use estimator::*;
