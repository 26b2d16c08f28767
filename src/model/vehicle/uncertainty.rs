//! Parameter uncertainty of Sec. V: "all the model parameters have 3 % uncertainties with respect
//! to their nominal values". The controller and observer always use the nominal parameters; the
//! plant ("true" vehicle) uses `p_true = p_nominal (1 + delta_p)` for every scalar parameter `p`.
//!
//! Modes:
//! - [`UncertaintyMode::AllPositive`]: `delta_p = +delta` for every parameter (the default, as in
//!   the paper's text);
//! - [`UncertaintyMode::Signs`]: `delta_p = s_p delta` with a sign `s_p in {-1, 0, +1}` per named
//!   parameter (unnamed ones get `+1`);
//! - [`UncertaintyMode::Random`]: `delta_p` uniform in `[-delta, +delta]`, drawn from a ChaCha8
//!   stream seeded by `seed` (the same seed gives the same vehicle on every machine);
//! - [`UncertaintyMode::Given`]: `delta_p` given per named parameter (unnamed ones 0), each
//!   within `[-delta, delta]`: a vehicle drawn elsewhere (a sweep's draw, `ftauv sweep --draw`),
//!   written down exactly.
//!
//! Zero parameters (`r_G`, `y_B`) stay zero under every mode.

use std::collections::BTreeMap;

use rand::Rng;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

use super::params::VehicleParams;

/// How the true plant differs from the nominal model.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Uncertainty {
    /// Relative magnitude `delta` (0.03 = 3 %), in `[0, 0.5]`.
    pub delta: f64,
    /// How `delta` is distributed over the parameters.
    pub mode: UncertaintyMode,
}

/// Distribution of the relative perturbation over the parameters.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case", deny_unknown_fields)]
pub enum UncertaintyMode {
    /// Every parameter scaled by `1 + delta`.
    AllPositive,
    /// Parameter `p` scaled by `1 + s_p delta`; `s_p` in {-1, 0, 1}, default +1.
    Signs(BTreeMap<String, i8>),
    /// Parameter `p` scaled by `1 + u_p`, `u_p ~ U[-delta, delta]`, seeded.
    Random {
        /// Seed of the ChaCha8 stream.
        seed: u64,
    },
    /// Parameter `p` scaled by `1 + d_p` with `d_p` given (0 for parameters not named), each
    /// `|d_p| <= delta`.
    Given(BTreeMap<String, f64>),
}

/// An uncertainty specification that cannot be applied.
#[derive(Debug, thiserror::Error, PartialEq)]
pub enum UncertaintyError {
    /// `delta` outside `[0, 0.5]`.
    #[error("uncertainty delta = {} is out of range: it must lie in [0, 0.5] (0.03 means 3 %)", crate::io::input::num(*.0))]
    Delta(f64),
    /// A sign for a parameter that does not exist.
    #[error("uncertainty sign given for unknown parameter `{}`; known: {known}", crate::io::input::shown(.0), known = VehicleParams::NAMES.join(", "))]
    UnknownParameter(String),
    /// A seed TOML cannot hold.
    #[error("uncertainty seed {0} is too large: it must be at most {max} (scenario files hold 64-bit signed integers)", max = i64::MAX)]
    Seed(u64),
    /// A given perturbation beyond `delta` (or not finite).
    #[error("uncertainty for `{name}` is {}; it must lie in [-delta, delta] = [-{}, {}]", crate::io::input::num(*.value), crate::io::input::num(*.delta), crate::io::input::num(*.delta))]
    Given {
        /// Parameter.
        name: String,
        /// The given perturbation.
        value: f64,
        /// The bound.
        delta: f64,
    },
    /// A sign other than -1, 0, 1.
    #[error("uncertainty sign for `{name}` is {sign}; it must be -1, 0 or 1")]
    Sign {
        /// Parameter.
        name: String,
        /// The given sign.
        sign: i8,
    },
}

impl Default for Uncertainty {
    fn default() -> Self {
        Uncertainty { delta: 0.03, mode: UncertaintyMode::AllPositive }
    }
}

impl Uncertainty {
    /// No uncertainty: the plant equals the nominal model.
    pub fn exact() -> Self {
        Uncertainty { delta: 0.0, mode: UncertaintyMode::AllPositive }
    }

    /// Seed of the random draw, if any (recorded in every output's provenance).
    pub fn seed(&self) -> Option<u64> {
        match self.mode {
            UncertaintyMode::Random { seed } => Some(seed),
            _ => None,
        }
    }

    /// Check `delta` and the sign table.
    pub fn validate(&self) -> Result<(), UncertaintyError> {
        if !(0.0..=0.5).contains(&self.delta) {
            return Err(UncertaintyError::Delta(self.delta));
        }
        if let UncertaintyMode::Random { seed } = self.mode
            && seed > i64::MAX as u64
        {
            return Err(UncertaintyError::Seed(seed));
        }
        if let UncertaintyMode::Given(given) = &self.mode {
            for (name, &value) in given {
                if !VehicleParams::NAMES.contains(&name.as_str()) {
                    return Err(UncertaintyError::UnknownParameter(name.clone()));
                }
                if !(value.abs() <= self.delta) {
                    return Err(UncertaintyError::Given { name: name.clone(), value, delta: self.delta });
                }
            }
        }
        if let UncertaintyMode::Signs(signs) = &self.mode {
            for (name, &sign) in signs {
                if !VehicleParams::NAMES.contains(&name.as_str()) {
                    return Err(UncertaintyError::UnknownParameter(name.clone()));
                }
                if !(-1..=1).contains(&sign) {
                    return Err(UncertaintyError::Sign { name: name.clone(), sign });
                }
            }
        }
        Ok(())
    }

    /// The relative perturbation `delta_p` of every parameter, in [`VehicleParams::NAMES`] order.
    pub(crate) fn deltas(&self) -> Result<Vec<(&'static str, f64)>, UncertaintyError> {
        self.validate()?;
        let mut rng = self.seed().map(ChaCha8Rng::seed_from_u64);
        Ok(VehicleParams::NAMES
            .iter()
            .map(|&name| {
                let d = match &self.mode {
                    UncertaintyMode::AllPositive => self.delta,
                    UncertaintyMode::Signs(s) => f64::from(*s.get(name).unwrap_or(&1)) * self.delta,
                    UncertaintyMode::Given(g) => *g.get(name).unwrap_or(&0.0),
                    UncertaintyMode::Random { .. } => {
                        let r = rng.as_mut().expect("seeded for random mode");
                        r.gen_range(-1.0..=1.0) * self.delta
                    }
                };
                (name, d)
            })
            .collect())
    }

    /// The true plant's parameters: `p (1 + delta_p)` for every parameter of `nominal`.
    pub fn apply(&self, nominal: &VehicleParams) -> Result<VehicleParams, UncertaintyError> {
        let deltas = self.deltas()?;
        let mut p = nominal.clone();
        let mut i = 0;
        p.for_each_mut(|_, x| {
            *x *= 1.0 + deltas[i].1;
            i += 1;
        });
        Ok(p)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn default_is_plus_three_percent_everywhere() {
        let n = VehicleParams::kambara();
        let p = Uncertainty::default().apply(&n).unwrap();
        assert_relative_eq!(p.m1.x, 175.4 * 1.03, epsilon = 1e-12);
        assert_relative_eq!(p.weight - p.buoyancy, 40.0 * 1.03, epsilon = 1e-9);
        assert_eq!(p.r_g, n.r_g);
        assert_eq!(p.r_b.y, 0.0);
    }

    #[test]
    fn signs_and_unknown_names() {
        let n = VehicleParams::kambara();
        let mut s = BTreeMap::new();
        s.insert("m11".to_string(), -1);
        s.insert("W".to_string(), 0);
        let u = Uncertainty { delta: 0.03, mode: UncertaintyMode::Signs(s) };
        let p = u.apply(&n).unwrap();
        assert_relative_eq!(p.m1.x, 175.4 * 0.97, epsilon = 1e-12);
        assert_eq!(p.weight, 1148.0);
        assert_relative_eq!(p.m1.y, 140.8 * 1.03, epsilon = 1e-12);

        let mut bad = BTreeMap::new();
        bad.insert("mass".to_string(), 1);
        let e = Uncertainty { delta: 0.03, mode: UncertaintyMode::Signs(bad) }.apply(&n).unwrap_err();
        assert!(matches!(e, UncertaintyError::UnknownParameter(_)));
    }

    #[test]
    fn random_is_seeded_and_bounded() {
        let n = VehicleParams::kambara();
        let u = Uncertainty { delta: 0.03, mode: UncertaintyMode::Random { seed: 7 } };
        let a = u.apply(&n).unwrap();
        let b = u.apply(&n).unwrap();
        assert_eq!(a, b);
        let c = Uncertainty { delta: 0.03, mode: UncertaintyMode::Random { seed: 8 } }.apply(&n).unwrap();
        assert_ne!(a, c);
        for (name, d) in u.deltas().unwrap() {
            assert!(d.abs() <= 0.03, "{name}: {d}");
        }
    }

    #[test]
    fn delta_out_of_range() {
        let u = Uncertainty { delta: 3.0, mode: UncertaintyMode::AllPositive };
        assert_eq!(u.validate(), Err(UncertaintyError::Delta(3.0)));
    }
}
