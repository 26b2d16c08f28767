//! Fractional exponents of the paper: `p1 = 15/17`, `p2 = 11/13`, `alpha1 = 12/13`.
//!
//! The theorems require `p = p_num/p_den` with *odd* numerator and denominator, so that `x^p` is
//! the real odd root (implemented as `sig^p`, see [`crate::base::math::sig`]). An [`Exponent`] keeps the
//! integers when given as a ratio, so that this requirement can be checked.

use std::fmt;
use std::str::FromStr;

use serde::{Deserialize, Deserializer, Serialize, Serializer};

use crate::io::input::shown;

/// A positive exponent, written `"a/b"` (integers) or as a decimal number.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Exponent {
    value: f64,
    ratio: Option<(u64, u64)>,
}

impl Exponent {
    /// The ratio `num/den`. Panics if `den == 0` (a programming error; parsing reports it).
    pub const fn ratio(num: u64, den: u64) -> Self {
        assert!(den != 0);
        Exponent { value: num as f64 / den as f64, ratio: Some((num, den)) }
    }

    /// A decimal exponent.
    pub fn decimal(value: f64) -> Self {
        Exponent { value, ratio: None }
    }

    /// Its value.
    pub fn value(&self) -> f64 {
        self.value
    }

    /// Whether it is a ratio of two odd positive integers.
    pub(crate) fn is_odd_ratio(&self) -> bool {
        matches!(self.ratio, Some((n, d)) if n % 2 == 1 && d % 2 == 1)
    }
}

impl fmt::Display for Exponent {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.ratio {
            Some((n, d)) => write!(f, "{n}/{d}"),
            None => write!(f, "{}", self.value),
        }
    }
}

/// Text that is not an exponent (the message quotes it, cut to a readable length).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{0}")]
pub struct ExponentError(String);

impl FromStr for Exponent {
    type Err = ExponentError;
    fn from_str(s: &str) -> Result<Self, ExponentError> {
        Self::parse(s).map_err(ExponentError)
    }
}

impl Exponent {
    fn parse(s: &str) -> Result<Self, String> {
        let s = s.trim();
        if let Some((a, b)) = s.split_once('/') {
            let n: u64 =
                a.trim().parse().map_err(|_| format!("exponent `{}`: `{}` is not a positive integer", shown(s), shown(a)))?;
            let d: u64 =
                b.trim().parse().map_err(|_| format!("exponent `{}`: `{}` is not a positive integer", shown(s), shown(b)))?;
            if n == 0 || d == 0 {
                return Err(format!("exponent `{}`: numerator and denominator must be positive", shown(s)));
            }
            Ok(Exponent::ratio(n, d))
        } else {
            let v: f64 = s.parse().map_err(|_| format!("exponent `{}` is neither `a/b` nor a number", shown(s)))?;
            if !(v.is_finite() && v > 0.0) {
                return Err(format!("exponent `{}` must be a positive number", shown(s)));
            }
            Ok(Exponent::decimal(v))
        }
    }
}

impl Serialize for Exponent {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        match self.ratio {
            Some(_) => s.serialize_str(&self.to_string()),
            None => s.serialize_f64(self.value),
        }
    }
}

impl<'de> Deserialize<'de> for Exponent {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V;
        impl serde::de::Visitor<'_> for V {
            type Value = Exponent;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str("an exponent: a ratio such as \"15/17\", or a number")
            }
            fn visit_str<E: serde::de::Error>(self, t: &str) -> Result<Exponent, E> {
                t.parse().map_err(E::custom)
            }
            fn visit_f64<E: serde::de::Error>(self, v: f64) -> Result<Exponent, E> {
                format!("{v}").parse().map_err(E::custom)
            }
            fn visit_i64<E: serde::de::Error>(self, v: i64) -> Result<Exponent, E> {
                format!("{v}").parse().map_err(E::custom)
            }
            fn visit_u64<E: serde::de::Error>(self, v: u64) -> Result<Exponent, E> {
                format!("{v}").parse().map_err(E::custom)
            }
        }
        d.deserialize_any(V)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parse_ratio_and_oddness() {
        let p: Exponent = "15/17".parse().unwrap();
        assert!(p.is_odd_ratio());
        assert!((p.value() - 15.0 / 17.0).abs() < 1e-15);
        let a: Exponent = "12/13".parse().unwrap();
        assert!(!a.is_odd_ratio());
        assert!("0.9".parse::<Exponent>().is_ok_and(|e| !e.is_odd_ratio()));
        assert!("1/0".parse::<Exponent>().is_err());
        assert!("x/3".parse::<Exponent>().is_err());
    }
}
