//! Attitude (AHRS/compass): the true attitude rotated by a small random rotation,
//! `q_meas = q (x) exp(delta / 2)` with `delta` Gaussian per body axis (rad), renormalised; never
//! additive noise on the quaternion's components (`shared` notes, Sec. 3).
//!
//! `realistic`: 50 Hz, 0.01 s latency; 0.5 deg in roll and pitch, 2 deg in heading (VectorNav
//! VN-100 datasheet: attitude accuracy 0.5 deg pitch/roll, 2.0 deg magnetic heading).

use nalgebra::Vector3;
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

use super::common::SensorError;
use super::common::Timing;
use super::common::check;
use crate::base::rng::normal3;
use super::common::rotation;
use crate::base::rng::stream;
use crate::base::math::Quat;

/// `[sensors.attitude]`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AttitudeConfig {
    /// Samples per second (Hz), in `(0, 1e5]`.
    pub rate_hz: f64,
    /// Age of what it reports (s), in `[0, 60]`, shorter than the run.
    pub latency_s: f64,
    /// Standard deviation of the error rotation about the body x, y, z axes (rad).
    #[serde(deserialize_with = "crate::io::input::arrays::exact")]
    pub noise_rad: [f64; 3],
}

impl AttitudeConfig {
    /// Typical values (module documentation).
    pub fn realistic() -> Self {
        let deg = std::f64::consts::PI / 180.0;
        AttitudeConfig { rate_hz: 50.0, latency_s: 0.01, noise_rad: [0.5 * deg, 0.5 * deg, 2.0 * deg] }
    }

    /// Its rate and latency.
    pub fn timing(&self) -> Timing {
        Timing { rate_hz: self.rate_hz, latency_s: self.latency_s }
    }

    pub(super) fn validate(&self) -> Result<(), SensorError> {
        for (i, n) in self.noise_rad.iter().enumerate() {
            check(&format!("attitude.noise_rad[{i}]"), *n, 0.0, 1.0, "an attitude standard deviation must lie in [0, 1] rad")?;
        }
        Ok(())
    }
}

/// The sensor at run time.
#[derive(Clone, Debug)]
pub struct Attitude {
    sigma: Vector3<f64>,
    rng: ChaCha8Rng,
}

impl Attitude {
    /// With noise `scale` and the stream `attitude` of `seed`.
    pub fn new(cfg: &AttitudeConfig, scale: f64, seed: u64) -> Self {
        Attitude { sigma: Vector3::from(cfg.noise_rad) * scale, rng: stream(seed, "attitude") }
    }

    /// A reading of the true attitude `q` (body -> inertial).
    pub fn sample(&mut self, q: &Quat) -> Quat {
        let delta = normal3(&mut self.rng).component_mul(&self.sigma);
        q.mul(&rotation(&delta)).normalized()
    }
}
