//! Draw `i` of a sweep: a pure function of the master seed and `i`.
//!
//! The draw's own seed is the first 8 bytes of `SHA-256("ftauv-sweep-draw", seed LE, i LE)`,
//! cut to 63 bits (TOML holds signed 64-bit integers). Each quantity then has its own ChaCha8
//! stream, [`crate::base::rng::stream`]`(draw seed, name)` (`parameters`, `initial`,
//! `disturbance`, `sensors`, `current`), so that adding a distribution to a spec leaves the other
//! quantities' draws as they were. The per-draw sensor and current seeds are
//! `SHA-256(draw seed LE, name)` cut likewise. Uniform draws are `lo + (hi - lo) u` with
//! `u` from `rand`'s `gen::<f64>()` in `[0, 1)`; normal ones are Box-Muller
//! ([`crate::base::rng::normal`]).
//!
//! A draw knows how to write itself into a scenario ([`Draw::apply`]) and as named values, in
//! the order of `runs.csv`'s columns ([`Draw::values`]).

use rand::Rng;
use sha2::{Digest, Sha256};

use super::spec::{Distribution, SeedChoice, SweepSpec};
use crate::base::math::Quat;
use crate::sim::scenario::Scenario;
use crate::base::rng::{normal, stream};
use crate::model::vehicle::{Uncertainty, UncertaintyMode, VehicleParams};

/// One draw's values; `None` where the spec does not vary the quantity.
#[derive(Clone, Debug, PartialEq)]
pub struct Draw {
    /// Its id `i`.
    pub id: usize,
    /// Its seed.
    pub seed: u64,
    /// Relative perturbation of each parameter that a perturbation changes (nonzero nominal,
    /// nonzero size), as `(name, d_p)` in `VehicleParams::NAMES` order, and the bound `delta`
    /// they lie within.
    pub parameters: Option<(Vec<(&'static str, f64)>, f64)>,
    /// Initial position (m), NED.
    pub r0: Option<[f64; 3]>,
    /// Roll, pitch, yaw offsets (deg) and the resulting `q(0)` (`[eta, eps]`).
    pub attitude: Option<([f64; 3], [f64; 4])>,
    /// Initial body velocity (m/s).
    pub v0: Option<[f64; 3]>,
    /// Initial angular velocity (rad/s).
    pub w0: Option<[f64; 3]>,
    /// Disturbance amplitude factor.
    pub disturbance_scale: Option<f64>,
    /// Disturbance time shift (s).
    pub disturbance_phase_s: Option<f64>,
    /// Sensor noise seed.
    pub sensor_seed: Option<u64>,
    /// Sensor noise scale.
    pub sensor_scale: Option<f64>,
    /// Current variation seed.
    pub current_seed: Option<u64>,
    /// The factor on the current's speed, and the resulting mean speed (m/s).
    pub current_speed: Option<(f64, f64)>,
    /// Current set (deg).
    pub current_set_deg: Option<f64>,
}

fn seed63(bytes: &[u8]) -> u64 {
    let mut b = [0u8; 8];
    b.copy_from_slice(&bytes[..8]);
    u64::from_le_bytes(b) & (i64::MAX as u64)
}

/// The seed of draw `i` under master seed `seed`.
pub(crate) fn draw_seed(seed: u64, i: usize) -> u64 {
    let mut h = Sha256::new();
    h.update(b"ftauv-sweep-draw");
    h.update(seed.to_le_bytes());
    h.update((i as u64).to_le_bytes());
    seed63(&h.finalize())
}

fn sub_seed(seed: u64, name: &str) -> u64 {
    let mut h = Sha256::new();
    h.update(seed.to_le_bytes());
    h.update(name.as_bytes());
    seed63(&h.finalize())
}

fn uniform(rng: &mut impl Rng, r: [f64; 2]) -> f64 {
    r[0] + (r[1] - r[0]) * rng.r#gen::<f64>()
}

fn centred(rng: &mut impl Rng, base: f64, half: f64) -> f64 {
    base + half * (2.0 * rng.r#gen::<f64>() - 1.0)
}

/// `q_z(yaw) q_y(pitch) q_x(roll)` (Fossen's zyx convention), angles in degrees.
fn zyx(rpy_deg: [f64; 3]) -> Quat {
    let [r, p, y] = rpy_deg.map(f64::to_radians);
    let qx = Quat::from_axis_angle(&nalgebra::Vector3::x(), r);
    let qy = Quat::from_axis_angle(&nalgebra::Vector3::y(), p);
    let qz = Quat::from_axis_angle(&nalgebra::Vector3::z(), y);
    qz.mul(&qy).mul(&qx)
}

impl Draw {
    /// Draw `i` of `spec`, around the base scenario `base`, for the nominal vehicle `nominal`
    /// (a parameter that is zero there, such as `r_G`, stays zero under any perturbation and is
    /// not drawn; every parameter takes its place in the stream all the same, so the others'
    /// draws do not depend on which are zero).
    pub fn new(spec: &SweepSpec, base: &Scenario, nominal: &VehicleParams, i: usize) -> Self {
        let seed = draw_seed(spec.seed, i);
        let parameters = spec.parameters.as_ref().map(|p| {
            let mut rng = stream(seed, "parameters");
            let bound = p.bound();
            let d = nominal
                .named_values()
                .into_iter()
                .map(|(name, nom)| {
                    let a = p.size(name);
                    let d = match p.distribution {
                        Distribution::Uniform => centred(&mut rng, 0.0, a),
                        Distribution::Normal => loop {
                            let x = a * normal(&mut rng);
                            if x.abs() <= 3.0 * a {
                                break x;
                            }
                        },
                    };
                    (name, d, nom != 0.0 && a != 0.0)
                })
                .filter(|&(_, _, active)| active)
                .map(|(name, d, _)| (name, d))
                .collect();
            (d, bound)
        });
        let (mut r0, mut attitude, mut v0, mut w0) = (None, None, None, None);
        if let Some(ini) = &spec.initial {
            let mut rng = stream(seed, "initial");
            let b = &base.initial;
            let mut around = |c: [f64; 3], h: &Option<[f64; 3]>| h.map(|h| [0, 1, 2].map(|k| centred(&mut rng, c[k], h[k])));
            r0 = around(b.r, &ini.position_m);
            let rpy = around([0.0; 3], &ini.attitude_deg);
            v0 = around(b.v, &ini.velocity_mps);
            w0 = around(b.omega, &ini.angular_velocity_radps);
            attitude = rpy.map(|rpy| (rpy, Quat::from_wxyz(b.q).normalized().mul(&zyx(rpy)).normalized().to_wxyz()));
        }
        let (mut disturbance_scale, mut disturbance_phase_s) = (None, None);
        if let Some(d) = &spec.disturbance {
            let mut rng = stream(seed, "disturbance");
            disturbance_scale = d.scale.map(|r| uniform(&mut rng, r));
            disturbance_phase_s = d.phase_s.map(|r| uniform(&mut rng, r));
        }
        let (mut sensor_seed, mut sensor_scale) = (None, None);
        if let Some(s) = &spec.sensors {
            let mut rng = stream(seed, "sensors");
            sensor_seed = (s.seed == SeedChoice::PerDraw).then(|| sub_seed(seed, "sensors"));
            sensor_scale = s.scale.map(|r| uniform(&mut rng, r));
        }
        let (mut current_seed, mut current_speed, mut current_set_deg) = (None, None, None);
        if let Some(c) = &spec.current {
            let mut rng = stream(seed, "current");
            current_seed = (c.seed == SeedChoice::PerDraw).then(|| sub_seed(seed, "current"));
            let base_speed = base.current.as_ref().map_or(0.0, |c| c.speed_mps);
            current_speed = c.speed_scale.map(|r| {
                let k = uniform(&mut rng, r);
                (k, base_speed * k)
            });
            current_set_deg = c.set_deg.map(|r| uniform(&mut rng, r));
        }
        Draw {
            id: i,
            seed,
            parameters,
            r0,
            attitude,
            v0,
            w0,
            disturbance_scale,
            disturbance_phase_s,
            sensor_seed,
            sensor_scale,
            current_seed,
            current_speed,
            current_set_deg,
        }
    }

    /// `base` with this draw's values (named `<base>-draw-<i>`).
    pub fn apply(&self, base: &Scenario) -> Scenario {
        let mut s = base.clone();
        s.name = format!("{}-draw-{}", base.name, self.id);
        if let Some((d, bound)) = &self.parameters {
            let given = d.iter().map(|&(n, x)| (n.to_string(), x)).collect();
            s.uncertainty = Uncertainty { delta: *bound, mode: UncertaintyMode::Given(given) };
        }
        if let Some(r) = self.r0 {
            s.initial.r = r;
        }
        if let Some((_, q)) = self.attitude {
            s.initial.q = q;
        }
        if let Some(v) = self.v0 {
            s.initial.v = v;
        }
        if let Some(w) = self.w0 {
            s.initial.omega = w;
        }
        if self.disturbance_scale.is_some() || self.disturbance_phase_s.is_some() {
            s.disturbance.enabled = true;
        }
        if let Some(x) = self.disturbance_scale {
            s.disturbance.scale = x;
        }
        if let Some(x) = self.disturbance_phase_s {
            s.disturbance.phase_s = x;
        }
        if let Some(x) = self.sensor_seed {
            s.sensors.seed = x;
        }
        if let Some(x) = self.sensor_scale {
            s.sensors.scale = x;
        }
        if let Some(c) = &mut s.current {
            if let (Some(x), Some(v)) = (self.current_seed, &mut c.variation) {
                v.seed = x;
            }
            // the factor scales the whole speed: its mean, and its variation's spread and range
            if let Some((k, x)) = self.current_speed {
                c.speed_mps = x;
                if let Some(v) = &mut c.variation {
                    v.speed_sigma_mps *= k;
                    v.speed_range_mps = v.speed_range_mps.map(|b| b * k);
                }
            }
            if let Some(x) = self.current_set_deg {
                c.set_deg = x;
            }
        }
        s
    }

    /// The drawn values as `(column, value)`, in `runs.csv`'s order (seeds as integers).
    pub fn values(&self) -> Vec<(String, String)> {
        let mut v = vec![];
        let f = |x: f64| format!("{x:?}");
        if let Some((d, _)) = &self.parameters {
            for (n, x) in d {
                v.push((format!("d_{n}"), f(*x)));
            }
        }
        let xyz = |v: &mut Vec<(String, String)>, p: &str, a: [f64; 3], names: [&str; 3]| {
            for (k, n) in names.iter().enumerate() {
                v.push((format!("{p}_{n}"), f(a[k])));
            }
        };
        if let Some(r) = self.r0 {
            xyz(&mut v, "r0", r, ["x", "y", "z"]);
        }
        if let Some((rpy, q)) = self.attitude {
            xyz(&mut v, "att0", rpy, ["roll_deg", "pitch_deg", "yaw_deg"]);
            for (k, n) in ["eta", "eps1", "eps2", "eps3"].iter().enumerate() {
                v.push((format!("q0_{n}"), f(q[k])));
            }
        }
        if let Some(x) = self.v0 {
            xyz(&mut v, "v0", x, ["1", "2", "3"]);
        }
        if let Some(x) = self.w0 {
            xyz(&mut v, "omega0", x, ["1", "2", "3"]);
        }
        let mut one = |name: &str, x: Option<String>| {
            if let Some(x) = x {
                v.push((name.to_string(), x));
            }
        };
        one("disturbance_scale", self.disturbance_scale.map(f));
        one("disturbance_phase_s", self.disturbance_phase_s.map(f));
        one("sensor_seed", self.sensor_seed.map(|s| s.to_string()));
        one("sensor_scale", self.sensor_scale.map(f));
        one("current_seed", self.current_seed.map(|s| s.to_string()));
        one("current_speed_scale", self.current_speed.map(|c| f(c.0)));
        one("current_speed_mps", self.current_speed.map(|c| f(c.1)));
        one("current_set_deg", self.current_set_deg.map(f));
        v
    }
}
