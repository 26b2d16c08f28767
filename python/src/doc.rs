//! A serde value edited by path from Python: `get("disturbance.scale")`,
//! `set("initial.r", [1, 2, 3])`. The value goes to a `serde_json::Value` in memory (no text,
//! so every `f64` is kept to the bit), the path is followed (`.`-separated keys; a number
//! indexes a list), the new Python value replaces what is there, and the whole is deserialised
//! back with the same rules as a file (unknown fields refused, every array its length); an
//! error names the field, and the value is unchanged unless everything succeeds.

use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use serde::Serialize;
use serde::de::DeserializeOwned;
use serde_json::Value;

/// A `ValueError` with `message`.
pub fn value_error(message: impl std::fmt::Display) -> PyErr {
    PyValueError::new_err(message.to_string())
}

fn keys(path: &str) -> Result<Vec<&str>, PyErr> {
    if path.is_empty() {
        return Ok(vec![]);
    }
    let k: Vec<&str> = path.split('.').collect();
    if k.iter().any(|s| s.is_empty()) {
        return Err(value_error(format!("`{path}` is not a field path (keys separated by `.`, e.g. `disturbance.scale`)")));
    }
    Ok(k)
}

fn step<'v>(v: &'v Value, key: &str, at: &str) -> Result<&'v Value, PyErr> {
    let found = match v {
        Value::Object(m) => m.get(key),
        Value::Array(a) => key.parse::<usize>().ok().and_then(|i| a.get(i)),
        _ => None,
    };
    found.ok_or_else(|| value_error(no_field(v, key, at)))
}

fn no_field(v: &Value, key: &str, at: &str) -> String {
    let here = if at.is_empty() { "the top level".to_string() } else { format!("`{at}`") };
    match v {
        Value::Object(m) => {
            format!("no field `{key}` at {here} (fields: {})", m.keys().map(String::as_str).collect::<Vec<_>>().join(", "))
        }
        Value::Array(a) => format!("`{key}` is not an index of {here} (a list of {})", a.len()),
        _ => format!("{here} is a value, not a table: it has no field `{key}`"),
    }
}

/// The value at `path` in `x`, as Python objects (tables as dicts, arrays as lists).
pub fn get<'py, T: Serialize>(py: Python<'py>, x: &T, path: &str) -> PyResult<Bound<'py, PyAny>> {
    pythonize::pythonize(py, &root_at(x, path)?).map_err(|e| value_error(format!("{path}: {e}")))
}

/// Refuse a float in `value` that is not finite (NaN, inf, -inf): JSON has no such number, so
/// it would reach the field as a null, which for a limit means "none" (no limit). `None` is the
/// only way to say that.
fn finite(value: &Bound<'_, PyAny>, path: &str) -> PyResult<()> {
    use pyo3::types::{PyDict, PyFloat, PyList, PyTuple};
    if let Ok(f) = value.cast::<PyFloat>() {
        let x = f.value();
        if !x.is_finite() {
            return Err(value_error(format!(
                "{path}: {x} is not a value a field takes (numbers must be finite; a limit is removed with None)"
            )));
        }
    } else if let Ok(l) = value.cast::<PyList>() {
        for (i, v) in l.iter().enumerate() {
            finite(&v, &format!("{path}.{i}"))?;
        }
    } else if let Ok(t) = value.cast::<PyTuple>() {
        for (i, v) in t.iter().enumerate() {
            finite(&v, &format!("{path}.{i}"))?;
        }
    } else if let Ok(d) = value.cast::<PyDict>() {
        for (k, v) in d.iter() {
            finite(&v, &format!("{path}.{k}"))?;
        }
    }
    Ok(())
}

/// `x` with the value at each path replaced by its Python value, deserialised back and
/// checked by `validate`; errors name the field (`disturbance.scale: ...`). A float that is not
/// finite is refused, naming the field.
pub fn set<T: Serialize + DeserializeOwned>(
    x: &T,
    changes: &[(String, Bound<'_, PyAny>)],
    validate: impl FnOnce(&T) -> Result<(), String>,
) -> PyResult<T> {
    let mut root = serde_json::to_value(x).map_err(value_error)?;
    for (path, value) in changes {
        finite(value, path)?;
        let new: Value = pythonize::depythonize(value).map_err(|e| value_error(format!("{path}: {e}")))?;
        let k = keys(path)?;
        let Some((last, parents)) = k.split_last() else {
            return Err(value_error("an empty field path"));
        };
        let mut v = &mut root;
        let mut at = String::new();
        for p in parents {
            let here = at.clone();
            at = if at.is_empty() { p.to_string() } else { format!("{at}.{p}") };
            let next = match v {
                Value::Object(m) if m.contains_key(*p) => m.get_mut(*p),
                Value::Array(a) => p.parse::<usize>().ok().and_then(|i| a.get_mut(i)),
                _ => None,
            };
            v = match next {
                Some(n) => n,
                None => return Err(value_error(format!("{path}: {}", no_field(&root_at(x, &here)?, p, &here)))),
            };
        }
        match v {
            // a new key is allowed: an optional table that is absent (e.g. `current`); the
            // deserialiser refuses one that is not a field
            Value::Object(m) => {
                m.insert(last.to_string(), new);
            }
            Value::Array(a) => match last.parse::<usize>().ok().filter(|i| *i < a.len()) {
                Some(i) => a[i] = new,
                None => return Err(value_error(format!("{path}: `{last}` is not an index of a list of {}", a.len()))),
            },
            _ => return Err(value_error(format!("{path}: `{at}` is a value, not a table"))),
        }
    }
    let y: T = serde_path_to_error::deserialize(root).map_err(|e| {
        let p = e.path().to_string();
        if p == "." || p.is_empty() { value_error(e.into_inner()) } else { value_error(format!("{p}: {}", e.into_inner())) }
    })?;
    validate(&y).map_err(value_error)?;
    Ok(y)
}

/// The value at `path` in `x` (a copy).
fn root_at<T: Serialize>(x: &T, path: &str) -> PyResult<Value> {
    let root = serde_json::to_value(x).map_err(value_error)?;
    let mut v = &root;
    let mut at = String::new();
    for k in keys(path)? {
        v = step(v, k, &at)?;
        at = if at.is_empty() { k.to_string() } else { format!("{at}.{k}") };
    }
    Ok(v.clone())
}
