//! Seeded random streams: every random number the toolkit draws (sensor noise, the current's
//! Gauss-Markov processes, a sweep's draws) comes from a stream named for its use, so that a run
//! is a function of its seed alone and adding one stream changes no other.

use nalgebra::Vector3;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use sha2::{Digest, Sha256};

/// The random stream named `name` for `seed` (a sensor, the current, a sweep draw): ChaCha8
/// seeded by SHA-256(`seed` LE bytes, `name`), so that streams of different names are independent
/// and each is a function of `(seed, name)` alone.
pub fn stream(seed: u64, name: &str) -> ChaCha8Rng {
    let mut h = Sha256::new();
    h.update(seed.to_le_bytes());
    h.update(name.as_bytes());
    ChaCha8Rng::from_seed(h.finalize().into())
}

/// A standard normal draw (Box-Muller on two uniforms of `rng`).
pub fn normal(rng: &mut ChaCha8Rng) -> f64 {
    use rand::Rng;
    let u1: f64 = 1.0 - rng.r#gen::<f64>();
    let u2: f64 = rng.r#gen::<f64>();
    (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
}

/// Three standard normal draws.
pub(crate) fn normal3(rng: &mut ChaCha8Rng) -> Vector3<f64> {
    Vector3::new(normal(rng), normal(rng), normal(rng))
}

