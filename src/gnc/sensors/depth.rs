//! Depth (pressure) sensor: the true `z` (NED, m) plus a constant bias and Gaussian noise per
//! sample. It supplies the `z` of the position the schemes see.
//!
//! `realistic`: 20 Hz, 0.05 s latency, 5 mm noise, no bias (Blue Robotics Bar30, a
//! TE MS5837-30BA: 0.2 mbar = 2 mm of water resolution; the standard deviation is taken at
//! 2.5 x the resolution, the bias as calibrated out at the surface).

use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

use super::common::SensorError;
use super::common::Timing;
use super::common::check;
use crate::base::rng::normal;
use crate::base::rng::stream;

/// `[sensors.depth]`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DepthConfig {
    /// Samples per second (Hz), in `(0, 1e5]`.
    pub rate_hz: f64,
    /// Age of what it reports (s), in `[0, 60]`, shorter than the run.
    pub latency_s: f64,
    /// Standard deviation per sample (m).
    pub noise_m: f64,
    /// Constant bias (m).
    pub bias_m: f64,
}

impl DepthConfig {
    /// Typical values (module documentation).
    pub fn realistic() -> Self {
        DepthConfig { rate_hz: 20.0, latency_s: 0.05, noise_m: 0.005, bias_m: 0.0 }
    }

    /// Its rate and latency.
    pub fn timing(&self) -> Timing {
        Timing { rate_hz: self.rate_hz, latency_s: self.latency_s }
    }

    pub(super) fn validate(&self) -> Result<(), SensorError> {
        check("depth.noise_m", self.noise_m, 0.0, 100.0, "a standard deviation must lie in [0, 100] m")?;
        check("depth.bias_m", self.bias_m, -100.0, 100.0, "a bias must lie in [-100, 100] m")
    }
}

/// The sensor at run time.
#[derive(Clone, Debug)]
pub struct Depth {
    cfg: DepthConfig,
    scale: f64,
    rng: ChaCha8Rng,
}

impl Depth {
    /// With noise `scale` and the stream `depth` of `seed`.
    pub fn new(cfg: &DepthConfig, scale: f64, seed: u64) -> Self {
        Depth { cfg: cfg.clone(), scale, rng: stream(seed, "depth") }
    }

    /// A reading of the true depth `z` (m, NED).
    pub fn sample(&mut self, z: f64) -> f64 {
        z + self.scale * (self.cfg.bias_m + self.cfg.noise_m * normal(&mut self.rng))
    }
}
