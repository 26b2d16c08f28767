//! A sweep specification (`ftauv sweep --spec FILE.toml`): the base scenario, the schemes, the
//! plant, the number of draws, the master seed, and what each draw varies. Every table but the
//! first lines is optional; unknown fields are rejected and every error names its field
//! (`parameters.relative: ...`). Paths (a scenario file, the model) are relative to the spec
//! file. `sweeps/paper-robustness.toml` holds every field, commented.
//!
//! What a draw can vary ([`super::draw`] draws them):
//! - `[parameters]`: every parameter of the plant relative to the nominal vehicle the schemes use,
//!   independently per parameter (and so per sign): `uniform`, `d_p ~ U[-a, a]`, or `normal`,
//!   `d_p ~ N(0, a^2)` cut at `3a` (redrawn beyond), with `a = relative` or its
//!   `per_parameter` value (0 holds a parameter at the nominal);
//! - `[initial]`: boxes around the scenario's initial state, half-widths per axis (uniform):
//!   position (m, NED), attitude (deg: roll, pitch, yaw offsets, `q(0) = q_base (x) q_zyx`),
//!   body velocity (m/s) and angular velocity (rad/s);
//! - `[disturbance]`: the Sec. V-B disturbance's amplitude factor and time shift (s), uniform in
//!   `[lo, hi]` ranges (a draw turns the disturbance on);
//! - `[sensors]`: each draw's own noise stream (`seed = "per-draw"`) and a noise scale range
//!   (the base scenario must have non-ideal sensors);
//! - `[current]`: each draw's own Gauss-Markov stream, a factor on the speed (on its mean, its
//!   variation's spread and its range alike), and the set (deg) (the base scenario must have a
//!   `[current]`; both ends of the factor's range must give a valid current).

use crate::sim::scheme_name::builtin;
use std::collections::BTreeMap;
use std::path::PathBuf;

use serde::{Deserialize, Serialize};

use crate::gnc::control::Discretization;
use crate::sim::experiment::PlantKind;
use crate::io::input::num;
use crate::model::plant::Coupling;
use crate::model::vehicle::VehicleParams;

/// The most draws a sweep may have.
pub(crate) const MAX_DRAWS: usize = 100_000_000;

/// A sweep specification, as written.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SweepSpec {
    /// Name used in outputs.
    pub name: String,
    /// The base scenario: a preset (`paper`, ...) or a .toml file (relative to the spec).
    pub scenario: String,
    /// The schemes, by registered name; each runs on every draw.
    pub schemes: Vec<String>,
    /// The plant (`analytic`, the default, or `mujoco`).
    #[serde(default = "analytic")]
    pub plant: PlantKind,
    /// The MJCF file (relative to the spec): required for MuJoCo and thrusters; for the analytic
    /// plant it gives the nominal vehicle.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub model: Option<PathBuf>,
    /// The MuJoCo coupling (default `callback`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub coupling: Option<Coupling>,
    /// Number of draws `N` (draw ids `0 .. N-1`).
    pub draws: usize,
    /// The master seed: draw `i` is a function of `(seed, i)` alone.
    pub seed: u64,
    /// Changes to the base scenario before anything is drawn.
    #[serde(default, skip_serializing_if = "Base::is_empty")]
    pub base: Base,
    /// The plant's parameters.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub parameters: Option<ParameterDraw>,
    /// The initial state.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub initial: Option<InitialDraw>,
    /// The disturbance.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub disturbance: Option<DisturbanceDraw>,
    /// The sensors' noise.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sensors: Option<SensorDraw>,
    /// The current.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub current: Option<CurrentDraw>,
    /// The aggregates.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub analysis: Option<Analysis>,
}

fn analytic() -> PlantKind {
    PlantKind::Analytic
}

/// Changes to the base scenario (each optional).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Base {
    /// Simulated time (s).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub duration_s: Option<f64>,
    /// Plant step (s).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub dt_s: Option<f64>,
    /// Control rate (Hz), or `"continuous"`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub control: Option<ControlRate>,
    /// Discretisation of a sampled finite-time law (default `implicit`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub discretization: Option<Discretization>,
    /// Force limit per axis (N).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub limit_force_n: Option<f64>,
    /// Moment limit per axis (N m).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub limit_moment_nm: Option<f64>,
}

impl Base {
    fn is_empty(&self) -> bool {
        *self == Base::default()
    }
}

/// A control rate in Hz or `"continuous"`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum ControlRate {
    /// A rate (Hz).
    Hz(f64),
    /// `"continuous"`.
    Word(ContinuousWord),
}

/// The word `continuous`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum ContinuousWord {
    /// Evaluated at every integrator stage.
    Continuous,
}

/// How a relative perturbation is distributed.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Distribution {
    /// `U[-a, a]`.
    Uniform,
    /// `N(0, a^2)`, cut at `3a` (redrawn beyond).
    Normal,
}

/// `[parameters]`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ParameterDraw {
    /// The distribution of each parameter's relative perturbation.
    pub distribution: Distribution,
    /// Its size `a` (half-width, or standard deviation).
    pub relative: f64,
    /// `a` per parameter (`VehicleParams::NAMES`), overriding `relative` (0 holds it exact).
    #[serde(default, skip_serializing_if = "BTreeMap::is_empty")]
    pub per_parameter: BTreeMap<String, f64>,
}

impl ParameterDraw {
    /// The size `a` of parameter `name`.
    pub fn size(&self, name: &str) -> f64 {
        *self.per_parameter.get(name).unwrap_or(&self.relative)
    }

    /// The largest `|d_p|` any draw can give: `a` (uniform) or `3a` (normal).
    pub fn bound(&self) -> f64 {
        let a = VehicleParams::NAMES.iter().map(|n| self.size(n)).fold(0.0, f64::max);
        match self.distribution {
            Distribution::Uniform => a,
            Distribution::Normal => 3.0 * a,
        }
    }
}

/// `[initial]`: half-widths of boxes around the base initial state (each optional).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct InitialDraw {
    /// Position (m), NED.
    #[serde(default, skip_serializing_if = "Option::is_none", deserialize_with = "crate::io::input::arrays::exact_opt")]
    pub position_m: Option<[f64; 3]>,
    /// Roll, pitch, yaw offsets (deg).
    #[serde(default, skip_serializing_if = "Option::is_none", deserialize_with = "crate::io::input::arrays::exact_opt")]
    pub attitude_deg: Option<[f64; 3]>,
    /// Body velocity (m/s).
    #[serde(default, skip_serializing_if = "Option::is_none", deserialize_with = "crate::io::input::arrays::exact_opt")]
    pub velocity_mps: Option<[f64; 3]>,
    /// Body angular velocity (rad/s).
    #[serde(default, skip_serializing_if = "Option::is_none", deserialize_with = "crate::io::input::arrays::exact_opt")]
    pub angular_velocity_radps: Option<[f64; 3]>,
}

/// `[disturbance]`: uniform ranges `[lo, hi]` (each optional).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DisturbanceDraw {
    /// Amplitude factor.
    #[serde(default, skip_serializing_if = "Option::is_none", deserialize_with = "crate::io::input::arrays::exact_opt")]
    pub scale: Option<[f64; 2]>,
    /// Time shift (s).
    #[serde(default, skip_serializing_if = "Option::is_none", deserialize_with = "crate::io::input::arrays::exact_opt")]
    pub phase_s: Option<[f64; 2]>,
}

/// Whose noise stream a draw uses.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum SeedChoice {
    /// The base scenario's seed, in every draw.
    Fixed,
    /// A seed of the draw's own (from its seed).
    PerDraw,
}

/// `[sensors]`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SensorDraw {
    /// The noise stream.
    pub seed: SeedChoice,
    /// Noise scale range (uniform), if varied.
    #[serde(default, skip_serializing_if = "Option::is_none", deserialize_with = "crate::io::input::arrays::exact_opt")]
    pub scale: Option<[f64; 2]>,
}

/// `[current]`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CurrentDraw {
    /// The Gauss-Markov stream (needs `[current.variation]` in the base scenario when per-draw).
    pub seed: SeedChoice,
    /// A factor on the base speed (uniform range), if varied: it scales the mean speed and the
    /// variation's spread and range alike.
    #[serde(default, skip_serializing_if = "Option::is_none", deserialize_with = "crate::io::input::arrays::exact_opt")]
    pub speed_scale: Option<[f64; 2]>,
    /// The set (deg, uniform range), if varied.
    #[serde(default, skip_serializing_if = "Option::is_none", deserialize_with = "crate::io::input::arrays::exact_opt")]
    pub set_deg: Option<[f64; 2]>,
}

/// `[analysis]`: which scheme the paper's claims are about, against which, and the bootstrap.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Analysis {
    /// The scheme the claims are about (default `ft-output` when it is swept).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub claims_scheme: Option<String>,
    /// The baseline (default `backstepping` when it is swept).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub claims_baseline: Option<String>,
    /// Bootstrap resamples (default 2000).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub bootstrap: Option<usize>,
}

/// A sweep specification that cannot be used: the field and why.
#[derive(Debug, thiserror::Error)]
pub enum SpecError {
    /// Unreadable, or not a spec (the message names the field).
    #[error("sweep spec {path}: {message}")]
    File {
        /// Path.
        path: String,
        /// What is wrong.
        message: String,
    },
    /// A field out of range.
    #[error("sweep spec: {field} = {value}: {why}")]
    Field {
        /// The field's path.
        field: String,
        /// Its value, as given.
        value: String,
        /// Why it cannot be used.
        why: String,
    },
}

fn field(field: impl Into<String>, value: impl Into<String>, why: impl Into<String>) -> SpecError {
    SpecError::Field { field: field.into(), value: value.into(), why: why.into() }
}

fn range(name: &str, r: &[f64; 2], lo: f64, hi: f64) -> Result<(), SpecError> {
    if !(r[0].is_finite() && r[1].is_finite() && lo <= r[0] && r[0] <= r[1] && r[1] <= hi) {
        return Err(field(
            name,
            format!("[{}, {}]", num(r[0]), num(r[1])),
            format!("must be a range [lo, hi] with {} <= lo <= hi <= {}", num(lo), num(hi)),
        ));
    }
    Ok(())
}

fn box3(name: &str, b: &[f64; 3], hi: f64) -> Result<(), SpecError> {
    if !b.iter().all(|x| x.is_finite() && (0.0..=hi).contains(x)) {
        return Err(field(
            name,
            format!("[{}, {}, {}]", num(b[0]), num(b[1]), num(b[2])),
            format!("half-widths must lie in [0, {}]", num(hi)),
        ));
    }
    Ok(())
}

impl SweepSpec {
    /// Parse a spec's TOML text (not yet validated); the error names the field. A file is read
    /// with its scenario by [`super::Source::read`] and set up by [`super::Sweep::open`].
    pub fn from_toml(text: &str) -> Result<Self, String> {
        crate::io::input::parse_toml(text).map_err(|e: crate::io::input::TomlError| e.0)
    }

    /// The schemes' names, checked against the registry.
    pub fn validate(&self) -> Result<(), SpecError> {
        crate::sim::scenario::check_name(&self.name).map_err(|e| field("name", crate::io::input::shown(&self.name), e.0))?;
        if !(1..=MAX_DRAWS).contains(&self.draws) {
            return Err(field("draws", self.draws.to_string(), format!("must lie in [1, {MAX_DRAWS}]")));
        }
        if self.seed > i64::MAX as u64 {
            return Err(field("seed", self.seed.to_string(), format!("must be at most {}", i64::MAX)));
        }
        if self.schemes.is_empty() {
            return Err(field("schemes", "[]", "name at least one scheme (`ftauv schemes` lists them)"));
        }
        for (i, s) in self.schemes.iter().enumerate() {
            crate::sim::registry::find(s)
                .map_err(|e| field(format!("schemes[{i}]"), crate::io::input::shown(s), e.to_string()))?;
            if self.schemes[..i].contains(s) {
                return Err(field(format!("schemes[{i}]"), crate::io::input::shown(s), "is named twice"));
            }
        }
        if self.coupling.is_some() && self.plant != PlantKind::Mujoco {
            return Err(field(
                "coupling",
                format!("{:?}", self.coupling),
                "is the MuJoCo plant's: set plant = \"mujoco\" or drop it",
            ));
        }
        if let Some(ControlRate::Hz(hz)) = self.base.control
            && !(hz.is_finite() && hz > 0.0)
        {
            return Err(field("base.control", num(hz), "must be a positive rate in Hz or \"continuous\""));
        }
        if let Some(p) = &self.parameters {
            if !(p.relative.is_finite() && (0.0..=0.5).contains(&p.relative)) {
                return Err(field("parameters.relative", num(p.relative), "must lie in [0, 0.5] (0.03 means 3 %)"));
            }
            for (name, &a) in &p.per_parameter {
                if !VehicleParams::NAMES.contains(&name.as_str()) {
                    return Err(field(
                        format!("parameters.per_parameter.{}", crate::io::input::shown(name)),
                        num(a),
                        format!("is no parameter; known: {}", VehicleParams::NAMES.join(", ")),
                    ));
                }
                if !(a.is_finite() && (0.0..=0.5).contains(&a)) {
                    return Err(field(format!("parameters.per_parameter.{name}"), num(a), "must lie in [0, 0.5]"));
                }
            }
            if p.bound() > 0.5 {
                return Err(field(
                    "parameters.relative",
                    num(p.relative),
                    "a normal draw is cut at 3 standard deviations, which must stay within 0.5: use at most 0.1666",
                ));
            }
        }
        if let Some(i) = &self.initial {
            let named = [
                ("initial.position_m", &i.position_m, 100.0),
                ("initial.attitude_deg", &i.attitude_deg, 180.0),
                ("initial.velocity_mps", &i.velocity_mps, 10.0),
                ("initial.angular_velocity_radps", &i.angular_velocity_radps, 10.0),
            ];
            for (name, b, hi) in named {
                if let Some(b) = b {
                    box3(name, b, hi)?;
                }
            }
        }
        if let Some(d) = &self.disturbance {
            if let Some(r) = &d.scale {
                range("disturbance.scale", r, 0.0, 100.0)?;
            }
            if let Some(r) = &d.phase_s {
                range("disturbance.phase_s", r, -1e6, 1e6)?;
            }
        }
        if let Some(r) = self.sensors.as_ref().and_then(|s| s.scale.as_ref()) {
            range("sensors.scale", r, 0.0, 100.0)?;
        }
        if let Some(c) = &self.current {
            if let Some(r) = &c.speed_scale {
                range("current.speed_scale", r, 0.0, 10.0)?;
            }
            if let Some(r) = &c.set_deg {
                range("current.set_deg", r, -360.0, 720.0)?;
            }
        }
        if let Some(a) = &self.analysis {
            for (f, s) in [("analysis.claims_scheme", &a.claims_scheme), ("analysis.claims_baseline", &a.claims_baseline)] {
                if let Some(s) = s
                    && !self.schemes.contains(s)
                {
                    return Err(field(f, crate::io::input::shown(s), "is not one of the swept schemes"));
                }
            }
            if let Some(b) = a.bootstrap
                && !(100..=100_000).contains(&b)
            {
                return Err(field("analysis.bootstrap", b.to_string(), "must lie in [100, 100000]"));
            }
        }
        Ok(())
    }

    /// The scheme and the baseline of the paper's claims, if both are swept.
    pub fn claims(&self) -> Option<(String, String)> {
        let a = self.analysis.as_ref();
        let s = a.and_then(|a| a.claims_scheme.clone()).unwrap_or_else(|| builtin::FT_OUTPUT.into());
        let b = a.and_then(|a| a.claims_baseline.clone()).unwrap_or_else(|| builtin::BACKSTEPPING.into());
        (s != b && self.schemes.contains(&s) && self.schemes.contains(&b)).then_some((s, b))
    }

    /// Bootstrap resamples.
    pub fn bootstrap(&self) -> usize {
        self.analysis.as_ref().and_then(|a| a.bootstrap).unwrap_or(2000)
    }
}
