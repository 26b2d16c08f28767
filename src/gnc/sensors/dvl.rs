//! DVL (Doppler velocity log): the true body velocity plus Gaussian noise of
//! `noise_m_s + noise_frac |v|` per axis (m/s), with dropouts (bottom lock lost: the previous
//! velocity is held). Only the state-feedback schemes read it.
//!
//! `realistic`: 8 Hz, 0.1 s latency, 5 mm/s + 0.5 % of the speed per ping, 2 % dropouts (Nortek
//! DVL1000 datasheet: long-term accuracy 0.1 % +- 0.1 cm/s; a single ping is noisier than the
//! long-term figure, hence the larger per-sample values).

use nalgebra::Vector3;
use rand::Rng;
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

use super::common::SensorError;
use super::common::Timing;
use super::common::check;
use crate::base::rng::normal3;
use crate::base::rng::stream;

/// `[sensors.dvl]`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DvlConfig {
    /// Samples per second (Hz), in `(0, 1e5]`.
    pub rate_hz: f64,
    /// Age of what it reports (s), in `[0, 60]`, shorter than the run.
    pub latency_s: f64,
    /// Constant part of the standard deviation per axis (m/s).
    pub noise_m_s: f64,
    /// Part proportional to the speed.
    pub noise_frac: f64,
    /// Probability that a ping is lost, in `[0, 0.999]`.
    pub dropout: f64,
}

impl DvlConfig {
    /// Typical values (module documentation).
    pub fn realistic() -> Self {
        DvlConfig { rate_hz: 8.0, latency_s: 0.1, noise_m_s: 0.005, noise_frac: 0.005, dropout: 0.02 }
    }

    /// Its rate and latency.
    pub fn timing(&self) -> Timing {
        Timing { rate_hz: self.rate_hz, latency_s: self.latency_s }
    }

    pub(super) fn validate(&self) -> Result<(), SensorError> {
        check("dvl.noise_m_s", self.noise_m_s, 0.0, 10.0, "a standard deviation must lie in [0, 10] m/s")?;
        check("dvl.noise_frac", self.noise_frac, 0.0, 1.0, "the part proportional to the speed must lie in [0, 1]")?;
        check("dvl.dropout", self.dropout, 0.0, 0.999, "a dropout probability must lie in [0, 0.999]")
    }
}

/// The sensor at run time.
#[derive(Clone, Debug)]
pub struct Dvl {
    cfg: DvlConfig,
    scale: f64,
    rng: ChaCha8Rng,
}

impl Dvl {
    /// With noise `scale` and the stream `dvl` of `seed`.
    pub fn new(cfg: &DvlConfig, scale: f64, seed: u64) -> Self {
        Dvl { cfg: cfg.clone(), scale, rng: stream(seed, "dvl") }
    }

    /// A reading of the true body velocity `v` (m/s), or `None` when the ping is lost (the same
    /// number of variates is drawn either way).
    pub fn sample(&mut self, v: &Vector3<f64>) -> Option<Vector3<f64>> {
        let sigma = self.scale * (self.cfg.noise_m_s + self.cfg.noise_frac * v.norm());
        let noise = normal3(&mut self.rng) * sigma;
        let lost = self.rng.r#gen::<f64>() < self.cfg.dropout;
        (!lost).then(|| v + noise)
    }
}
