//! Control schemes: a control law, the observer that feeds it (if any), and their state, as one
//! continuous-time system
//! ```text
//!   x_c_dot = f_c(t, y, x_c, tau_applied),     tau_commanded = h(t, y, x_c)
//! ```
//! driven by the measurement `y` (of type [`Scheme::Meas`]: output-feedback schemes cannot see `v`)
//! and the desired motion ([`Target`](crate::gnc::reference::Target), computed by the loop from the reference and the measured
//! attitude and rate).
//! The closed loop ([`crate::sim::runner`]) saturates `tau_commanded`, feeds the applied value back to
//! the observer, and integrates `x_c` together with the plant.
//!
//! Every scheme is an observer feeding a controller ([`Composed`]):
//! - `FtStateFeedback` (`ft-state`): (35) + (39), measuring `v`;
//! - [`FtOutputFeedback`] (`ft-output`): observer (42) + (46) + (47), the paper's scheme;
//! - `BacksteppingScheme` (`backstepping`): observer (50) + (48) + (49), the baseline of \[15\];
//! - `FtObserverBackstepping` (`ft-observer-backstepping`): observer (42) + (48) + (49);
//! - `PassiveObserverFt` (`passive-observer-ft`): observer (50) + (46) + (47).

mod compose;
mod system;
mod pairings;


pub use crate::gnc::observer::{Estimate, ObserverInit};
pub use compose::Composed;





pub use system::*;
pub use pairings::*;
