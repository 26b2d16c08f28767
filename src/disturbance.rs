//! External disturbances `tau_d = [tau_d1; tau_d2]` (15), body frame, of Sec. V-B:
//! ```text
//! tau_d1 = [50 sin 6t, 60 sin 5t, 30 sin 4t + 18 cos 2t]^T                 (N)
//! tau_d2 = [11 cos(2t + 1), 3 sin 3t + 5 cos 3t, 6 sin t]^T                (N m)
//! ```
//! optionally scaled by a factor (1 = the paper's) and shifted in time by `phase_s`:
//! `tau_d(t + phase_s)` (0 = the paper's). The harmonics' frequencies (1 to 6 rad/s) are whole,
//! so the pattern repeats every `2 pi` s and a shift in `[0, 2 pi)` reaches every phase.

use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

use crate::wrench::Wrench;

/// Whether and how strongly the Sec. V-B disturbance acts.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Disturbance {
    /// On or off.
    pub enabled: bool,
    /// Amplitude factor (1 = the paper's), in `[0, 100]`.
    pub scale: f64,
    /// Time shift (s): the disturbance at `t` is the paper's at `t + phase_s` (optional; 0, the
    /// paper's, is not written).
    #[serde(default, skip_serializing_if = "is_zero")]
    pub phase_s: f64,
}

fn is_zero(x: &f64) -> bool {
    *x == 0.0
}

impl Disturbance {
    /// No disturbance.
    pub fn off() -> Self {
        Disturbance { enabled: false, scale: 1.0, phase_s: 0.0 }
    }

    /// The paper's disturbance.
    pub fn paper() -> Self {
        Disturbance { enabled: true, scale: 1.0, phase_s: 0.0 }
    }

    /// `tau_d(t)` (N, N m), body frame.
    #[inline]
    pub fn at(&self, t: f64) -> Wrench {
        if !self.enabled {
            return Wrench::zero();
        }
        let s = self.scale;
        let t = t + self.phase_s;
        Wrench::new(
            Vector3::new(50.0 * (6.0 * t).sin(), 60.0 * (5.0 * t).sin(), 30.0 * (4.0 * t).sin() + 18.0 * (2.0 * t).cos()) * s,
            Vector3::new(11.0 * (2.0 * t + 1.0).cos(), 3.0 * (3.0 * t).sin() + 5.0 * (3.0 * t).cos(), 6.0 * t.sin()) * s,
        )
    }
}
