//! The tail window: the last `TAIL_S` seconds of a run, over which the steady-state metrics
//! (tail mean and maximum of the errors, the control's roughness) are taken.

/// Length of the tail window (s).
pub const TAIL_S: f64 = 20.0;

/// The first time of the tail window of a run that ends at `end`.
pub(crate) fn tail_from(end: f64) -> f64 {
    end - TAIL_S - 1e-9
}
