//! Fixed-length arrays in TOML files, read strictly.
//!
//! serde's own `[T; N]` reads the first `N` elements of a longer array and ignores the rest, so
//! `r = [1, 2, 3, 4]` would run as `[1, 2, 3]`. Every fixed-length field of a scenario or an
//! initial-state file is read with [`exact`] instead: too few or too many elements is an error
//! ("invalid length 4, expected exactly 3 numbers"), which `parse_toml` (`super::toml_doc`) prefixes with the
//! field's path.

use std::fmt;
use std::marker::PhantomData;

use serde::Deserializer;
use serde::de::{Error, SeqAccess, Visitor};

struct Exact<const N: usize>(PhantomData<[f64; N]>);

impl<'de, const N: usize> Visitor<'de> for Exact<N> {
    type Value = [f64; N];

    fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
        write!(f, "an array of exactly {N} numbers")
    }

    fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<[f64; N], A::Error> {
        let mut out = [0.0; N];
        for (i, o) in out.iter_mut().enumerate() {
            *o = seq.next_element()?.ok_or_else(|| A::Error::invalid_length(i, &self))?;
        }
        let mut n = N;
        while seq.next_element::<serde::de::IgnoredAny>()?.is_some() {
            n += 1;
        }
        if n != N {
            return Err(A::Error::invalid_length(n, &self));
        }
        Ok(out)
    }
}

/// `deserialize_with` for `[f64; N]`: exactly `N` numbers.
pub fn exact<'de, D: Deserializer<'de>, const N: usize>(d: D) -> Result<[f64; N], D::Error> {
    d.deserialize_seq(Exact::<N>(PhantomData))
}

/// `deserialize_with` for an optional `[f64; N]` (with `#[serde(default)]`: a missing field is
/// `None`): exactly `N` numbers when given.
pub(crate) fn exact_opt<'de, D: Deserializer<'de>, const N: usize>(d: D) -> Result<Option<[f64; N]>, D::Error> {
    d.deserialize_seq(Exact::<N>(PhantomData)).map(Some)
}

#[cfg(test)]
mod tests {
    use serde::Deserialize;

    #[derive(Debug, Deserialize)]
    struct T {
        #[serde(deserialize_with = "super::exact")]
        r: [f64; 3],
    }

    #[derive(Debug, Deserialize)]
    struct O {
        #[serde(default, deserialize_with = "super::exact_opt")]
        r: Option<[f64; 2]>,
    }

    #[test]
    fn optional_arrays_are_exact_too() {
        assert_eq!(toml::from_str::<O>("").unwrap().r, None);
        assert_eq!(toml::from_str::<O>("r = [1, 2]").unwrap().r, Some([1.0, 2.0]));
        for bad in ["r = [1, 2, 3]", "r = [1]", "r = []"] {
            let e = toml::from_str::<O>(bad).unwrap_err().to_string();
            assert!(e.contains("exactly 2 numbers"), "{bad}: {e}");
        }
    }

    #[test]
    fn exactly_n_elements() {
        assert_eq!(toml::from_str::<T>("r = [1, 2.5, 3]").unwrap().r, [1.0, 2.5, 3.0]);
        for bad in ["r = [1, 2, 3, 4]", "r = [1, 2]", "r = []", "r = 1", "r = [1, 2, \"x\"]", "r = [1, 2, 3, \"x\"]"] {
            let e = toml::from_str::<T>(bad).unwrap_err().to_string();
            assert!(e.contains("3 numbers") || e.contains("invalid type"), "{bad}: {e}");
        }
    }
}
