//! Velocity observers: they reconstruct the unmeasured body velocity `v` from the measured
//! position `r`, attitude `q` and the applied force `tau1`.
//!
//! - [`finite_time`]: the finite-time convergent observer (42)-(44).
//! - `passive`: the passivity-based observer (50) of the backstepping baseline.

pub mod finite_time;

pub use finite_time::{FtObserver, ObserverState};
