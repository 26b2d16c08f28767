//! Actuator limits of Sec. V: "the control forces tau1 are limited not to exceed 500 N, and the
//! control moments tau2 are limited not to exceed 200 Nm". The text does not say per axis or in
//! norm; both are offered:
//!
//! - [`SaturationMode::PerAxis`]: `tau_i <- clamp(tau_i, -L, L)` for each body axis (default);
//! - [`SaturationMode::Norm`]: `tau <- tau min(1, L/|tau|)` (direction kept).
//!
//! Forces and moments are limited separately, each optionally (`None` = unlimited).

use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

use crate::base::choice::Choice;
use crate::base::real::{Real, amax, norm_squared};
use crate::base::wrench::Wrench;

/// How a limit applies to a 3-vector.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum SaturationMode {
    /// Clamp each component.
    PerAxis,
    /// Scale the vector to the limit norm.
    Norm,
}

impl Choice for SaturationMode {
    const CHOICES: &'static [(Self, &'static str, &'static str)] = &[
        (SaturationMode::PerAxis, "per-axis", "Clamp each component"),
        (SaturationMode::Norm, "norm", "Scale the vector to the limit norm"),
    ];
}

/// Force and moment limits.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Saturation {
    /// Force limit (N); `None` = unlimited (`"none"` in files).
    #[serde(with = "limit_serde")]
    pub force_n: Option<f64>,
    /// Moment limit (N m); `None` = unlimited (`"none"` in files).
    #[serde(with = "limit_serde")]
    pub moment_nm: Option<f64>,
    /// Per axis or in norm.
    pub mode: SaturationMode,
}

/// A limit that cannot be applied.
#[derive(Debug, thiserror::Error, PartialEq)]
#[error("{name} limit = {} must be positive and finite (omit it for no limit)", crate::io::input::num(*.value))]
pub struct SaturationError {
    /// `force` or `moment`.
    pub name: &'static str,
    /// Its value.
    pub value: f64,
}

/// A limit in a file: a number, or the string `"none"`; the field is required either way. (A
/// null, which TOML cannot write, is also none: the Python package's `None`.)
mod limit_serde {
    use serde::{Deserializer, Serializer};

    pub(crate) fn serialize<S: Serializer>(l: &Option<f64>, s: S) -> Result<S::Ok, S::Error> {
        match l {
            Some(v) => s.serialize_f64(*v),
            None => s.serialize_str("none"),
        }
    }

    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<Option<f64>, D::Error> {
        struct V;
        impl<'de> serde::de::Visitor<'de> for V {
            type Value = Option<f64>;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str("a limit: a number, or \"none\"")
            }
            fn visit_f64<E: serde::de::Error>(self, v: f64) -> Result<Self::Value, E> {
                Ok(Some(v))
            }
            fn visit_i64<E: serde::de::Error>(self, v: i64) -> Result<Self::Value, E> {
                Ok(Some(v as f64))
            }
            fn visit_u64<E: serde::de::Error>(self, v: u64) -> Result<Self::Value, E> {
                Ok(Some(v as f64))
            }
            fn visit_str<E: serde::de::Error>(self, t: &str) -> Result<Self::Value, E> {
                if t == "none" {
                    Ok(None)
                } else {
                    Err(E::custom(format!("limit `{}`: expected a number or \"none\"", crate::io::input::shown(t))))
                }
            }
            fn visit_unit<E: serde::de::Error>(self) -> Result<Self::Value, E> {
                Ok(None)
            }
            fn visit_none<E: serde::de::Error>(self) -> Result<Self::Value, E> {
                Ok(None)
            }
        }
        d.deserialize_any(V)
    }
}

/// `x` clamped per axis to `[-l, l]`, or scaled to the norm `l` where it exceeds it; each lane
/// on its own (a select, no branch on a lane's value).
#[inline(always)]
fn limit<T: Real>(x: &Vector3<T>, l: Option<f64>, mode: SaturationMode) -> Vector3<T> {
    match (l, mode) {
        (None, _) => *x,
        (Some(l), SaturationMode::PerAxis) => Vector3::new(clamp(x.x, l), clamp(x.y, l), clamp(x.z, l)),
        (Some(l), SaturationMode::Norm) => {
            let n = norm_squared(x).sqrt();
            let scaled = x * (T::splat(l) / n);
            let pick = |s: T, c: T| n.select(|n| n > l, s, c);
            Vector3::new(pick(scaled.x, x.x), pick(scaled.y, x.y), pick(scaled.z, x.z))
        }
    }
}

/// [`f64::clamp`]`(c, -l, l)` of each lane (`l >= 0`): `-l` below, `l` above, else `c` (NaN too).
#[inline(always)]
fn clamp<T: Real>(c: T, l: f64) -> T {
    let c = c.select(|c| c < -l, T::splat(-l), c);
    c.select(|c| c > l, T::splat(l), c)
}

/// 1 where `x` exceeds the limit `l` (per axis: `||x||_inf > l`; in norm: `||x|| > l`), else 0;
/// per lane.
#[inline(always)]
fn exceeds<T: Real>(x: &Vector3<T>, l: Option<f64>, mode: SaturationMode) -> T {
    let Some(l) = l else { return T::zero() };
    let size = match mode {
        SaturationMode::PerAxis => amax(x),
        SaturationMode::Norm => norm_squared(x).sqrt(),
    };
    size.select(|s| s > l, T::one(), T::zero())
}

impl Saturation {
    /// The paper's limits, 500 N and 200 N m per axis.
    pub fn paper() -> Self {
        Saturation { force_n: Some(500.0), moment_nm: Some(200.0), mode: SaturationMode::PerAxis }
    }

    /// No limits.
    pub fn none() -> Self {
        Saturation { force_n: None, moment_nm: None, mode: SaturationMode::PerAxis }
    }

    /// Check that given limits are positive.
    pub fn validate(&self) -> Result<(), SaturationError> {
        for (name, l) in [("force", self.force_n), ("moment", self.moment_nm)] {
            if let Some(value) = l
                && !(value.is_finite() && value > 0.0)
            {
                return Err(SaturationError { name, value });
            }
        }
        Ok(())
    }

    /// The applied wrench for the commanded one (one, or one per lane).
    #[inline(always)]
    pub fn apply<T: Real>(&self, cmd: &Wrench<T>) -> Wrench<T> {
        Wrench { force: limit(&cmd.force, self.force_n, self.mode), moment: limit(&cmd.moment, self.moment_nm, self.mode) }
    }

    /// `(force saturated, moment saturated)` for a commanded wrench: 1 where the limit is
    /// exceeded, else 0 (per lane).
    #[inline(always)]
    pub(crate) fn active<T: Real>(&self, cmd: &Wrench<T>) -> (T, T) {
        (exceeds(&cmd.force, self.force_n, self.mode), exceeds(&cmd.moment, self.moment_nm, self.mode))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn per_axis_and_norm() {
        let w = Wrench::new(Vector3::new(600.0, -700.0, 10.0), Vector3::new(0.0, 0.0, -300.0));
        let a = Saturation::paper().apply(&w);
        assert_eq!(a.force, Vector3::new(500.0, -500.0, 10.0));
        assert_eq!(a.moment.z, -200.0);
        let n = Saturation { mode: SaturationMode::Norm, ..Saturation::paper() }.apply(&w);
        assert!((n.force.norm() - 500.0).abs() < 1e-9);
        assert!((n.force.normalize() - w.force.normalize()).norm() < 1e-12);
        assert_eq!(Saturation::none().apply(&w), w);
        assert_eq!(Saturation::paper().active(&w), (1.0, 1.0));
    }
}
