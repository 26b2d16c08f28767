//! Rate gyro: the true body rate plus a bias that walks and white noise, per axis (rad/s).
//! From a datasheet's noise density `ND` (rad/s/sqrt(Hz)) the white noise per sample at
//! `rate_hz` has the standard deviation `ND sqrt(rate_hz)`; the bias starts at a Gaussian draw of
//! `bias0_rad_s` and takes, per sample of period `dt = 1/rate_hz`, a Gaussian step of
//! `bias_walk sqrt(dt)` (`bias_walk` in rad/s/sqrt(s)).
//!
//! `realistic`: 100 Hz, no latency; noise density 0.0035 deg/s/sqrt(Hz) (6.1e-5 rad/s/sqrt(Hz)),
//! initial bias 10 deg/h (4.8e-5 rad/s), the in-run bias stability (VectorNav VN-100
//! datasheet), and a bias walk of 1e-5 rad/s/sqrt(s) (an assumption of that order: the
//! datasheet gives no rate random walk).

use nalgebra::Vector3;
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

use super::common::SensorError;
use super::common::Timing;
use super::common::check;
use crate::base::rng::normal3;
use crate::base::rng::stream;

/// `[sensors.gyro]`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GyroConfig {
    /// Samples per second (Hz), in `(0, 1e5]`.
    pub rate_hz: f64,
    /// Age of what it reports (s), in `[0, 60]`, shorter than the run.
    pub latency_s: f64,
    /// Noise density (rad/s/sqrt(Hz)).
    pub noise_density: f64,
    /// Standard deviation of the initial bias per axis (rad/s).
    pub bias0_rad_s: f64,
    /// Bias random walk (rad/s/sqrt(s)).
    pub bias_walk: f64,
}

impl GyroConfig {
    /// Typical values (module documentation).
    pub fn realistic() -> Self {
        let deg = std::f64::consts::PI / 180.0;
        GyroConfig {
            rate_hz: 100.0,
            latency_s: 0.0,
            noise_density: 0.0035 * deg,
            bias0_rad_s: 10.0 * deg / 3600.0,
            bias_walk: 1e-5,
        }
    }

    /// Its rate and latency.
    pub fn timing(&self) -> Timing {
        Timing { rate_hz: self.rate_hz, latency_s: self.latency_s }
    }

    pub(super) fn validate(&self) -> Result<(), SensorError> {
        check("gyro.noise_density", self.noise_density, 0.0, 1.0, "a noise density must lie in [0, 1] rad/s/sqrt(Hz)")?;
        check("gyro.bias0_rad_s", self.bias0_rad_s, 0.0, 1.0, "a bias must lie in [0, 1] rad/s")?;
        check("gyro.bias_walk", self.bias_walk, 0.0, 1.0, "a bias walk must lie in [0, 1] rad/s/sqrt(s)")
    }
}

/// The sensor at run time.
#[derive(Clone, Debug)]
pub struct Gyro {
    white: f64,
    walk: f64,
    bias: Vector3<f64>,
    rng: ChaCha8Rng,
}

impl Gyro {
    /// With noise `scale` and the stream `gyro` of `seed`.
    pub fn new(cfg: &GyroConfig, scale: f64, seed: u64) -> Self {
        let mut rng = stream(seed, "gyro");
        let bias = normal3(&mut rng) * (scale * cfg.bias0_rad_s);
        let dt = 1.0 / cfg.rate_hz;
        Gyro { white: scale * cfg.noise_density * cfg.rate_hz.sqrt(), walk: scale * cfg.bias_walk * dt.sqrt(), bias, rng }
    }

    /// A reading of the true rate `w` (rad/s, body); the bias then walks one step.
    pub fn sample(&mut self, w: &Vector3<f64>) -> Vector3<f64> {
        let y = w + self.bias + normal3(&mut self.rng) * self.white;
        self.bias += normal3(&mut self.rng) * self.walk;
        y
    }

    /// The current bias (rad/s).
    pub fn bias(&self) -> Vector3<f64> {
        self.bias
    }
}
