//! `runs.csv`: one row per (draw, scheme), in draw-major, scheme-minor order.
//!
//! Columns: `draw, seed, scheme`, the drawn values ([`super::draw::Draw::values`]: only what the
//! spec varies), `status` (`ok` or `failed`), `failure` (the error, one line), and every summary
//! metric of [`Metrics`], flattened (`settle_s.e_r<0.05`, `tail20_mean.e_r`, ...; keys sorted
//! per level; a thruster's by its name). An empty cell is a value that does not exist (a failed
//! run's metrics, a settle time never reached, an observer error without observer, a NaN).
//! Numbers are written in Rust's shortest round-trip form, so a value read back is the value
//! computed, bit for bit, and the same sweep writes the same bytes.
//!
//! Each row is one line (an error's line breaks become spaces), so that an interrupted file's
//! complete rows are its complete lines.

use serde_json::Value;

use crate::sim::metrics::Metrics;

/// The flattened metric columns and values of `m` (`None`: a failed run, every cell empty).
fn flatten(prefix: &str, v: &Value, out: &mut Vec<(String, String)>) {
    let key = |k: &str| if prefix.is_empty() { k.to_string() } else { format!("{prefix}.{k}") };
    match v {
        Value::Object(m) => {
            for (k, x) in m {
                flatten(&key(k), x, out);
            }
        }
        Value::Array(a) => {
            for (i, x) in a.iter().enumerate() {
                let name = x.get("name").and_then(Value::as_str).map_or(i.to_string(), str::to_string);
                let x = match x {
                    Value::Object(m) => {
                        Value::Object(m.iter().filter(|(k, _)| *k != "name").map(|(k, v)| (k.clone(), v.clone())).collect())
                    }
                    x => x.clone(),
                };
                flatten(&key(&name), &x, out);
            }
        }
        Value::Null => out.push((prefix.to_string(), String::new())),
        Value::Bool(b) => out.push((prefix.to_string(), b.to_string())),
        Value::Number(n) => out.push((prefix.to_string(), n.as_f64().map_or(n.to_string(), |x| format!("{x:?}")))),
        Value::String(s) => out.push((prefix.to_string(), s.clone())),
    }
}

/// The metric columns and values of `m`.
pub(crate) fn metric_values(m: &Metrics) -> Vec<(String, String)> {
    let mut out = vec![];
    flatten("", &serde_json::to_value(m).unwrap_or(Value::Null), &mut out);
    out
}

/// One row's cells: the leading columns, the drawn values, the status, and the metrics (or the
/// failure), in the header's order (`metric_columns`).
pub fn row(draw: &super::draw::Draw, scheme: &str, result: &Result<Metrics, String>, metric_columns: &[String]) -> Vec<u8> {
    let mut cells = vec![draw.id.to_string(), draw.seed.to_string(), scheme.to_string()];
    cells.extend(draw.values().into_iter().map(|(_, v)| v));
    match result {
        Ok(m) => {
            cells.push("ok".into());
            cells.push(String::new());
            let mut vals: std::collections::HashMap<String, String> = metric_values(m).into_iter().collect();
            cells.extend(metric_columns.iter().map(|c| vals.remove(c).unwrap_or_default()));
        }
        Err(e) => {
            cells.push("failed".into());
            cells.push(e.replace(['\n', '\r'], " "));
            cells.extend(metric_columns.iter().map(|_| String::new()));
        }
    }
    line(&cells)
}

/// Cells as one CSV line (quoted where needed), with its line break.
pub fn line(cells: &[String]) -> Vec<u8> {
    let mut w = csv::WriterBuilder::new().terminator(csv::Terminator::Any(b'\n')).from_writer(vec![]);
    // writing into memory cannot fail
    let _ = w.write_record(cells);
    w.into_inner().unwrap_or_default()
}

/// Split one line of `runs.csv` into its cells (`None` if it is not one CSV record).
pub fn cells(line: &[u8]) -> Option<Vec<String>> {
    let mut r = csv::ReaderBuilder::new().has_headers(false).from_reader(line);
    let rec = r.records().next()?.ok()?;
    let out: Vec<String> = rec.iter().map(str::to_string).collect();
    r.records().next().is_none().then_some(out)
}

/// The complete lines of `bytes` (each with its line break), in order; a last line without a
/// line break (a write cut short) is left out.
pub(crate) fn complete_lines(bytes: &[u8]) -> impl Iterator<Item = &[u8]> {
    let end = bytes.iter().rposition(|&b| b == b'\n').map_or(0, |i| i + 1);
    bytes[..end].split_inclusive(|&b| b == b'\n')
}
