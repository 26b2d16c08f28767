//! What a resumed or a merged sweep keeps: only rows it can show this sweep wrote.
//!
//! A row of `runs.csv` is kept only if
//! 1. it is a complete CSV record with the header's number of cells;
//! 2. it is the next unit's row: its draw id and scheme are the unit's, and its seed and every
//!    drawn value equal what the spec draws for that id ([`super::Sweep::draw`], re-derived
//!    here), cell for cell;
//! 3. it parses completely: `status` is `ok` (no failure text, every metric empty or a finite
//!    number in shortest round-trip form, or `true`/`false`) or `failed` (a failure text, every
//!    metric empty); a `NaN` is never written, so it is refused;
//! 4. on disk, its bytes continue the SHA-256 chain of `runs.digest` ([`super::digest`]): an
//!    edited metric, a row moved or dropped, or rows of another sweep break it at that row;
//! 5. a sample of the kept rows ([`recheck`]: `--recheck N`, 2 by default, chosen at random each
//!    time) is run again and must give the same bytes: what catches an edit whose author also
//!    recomputed the chain.
//!
//! Anything else is refused, naming the first bad row and why. Rows after the last digest line
//! (written by a process killed before it could append their digests) and a last line cut short
//! are not kept: they run again.

use rand::seq::index::sample;
use rayon::prelude::*;

use super::digest::{self, Chain};
use super::engine::Shard;
use super::engine::Sweep;
use super::rows;

/// How the rows being checked were carried.
#[derive(Clone, Copy, Debug)]
pub(crate) enum Carried<'a> {
    /// From a directory: its `runs.digest` (`None` if there is none).
    Disk(Option<&'a [u8]>),
    /// In memory, from a worker this process handed the shard to (no digest: the sample re-run
    /// checks them).
    Memory,
}

/// The rows kept.
#[derive(Clone, Debug)]
pub struct Kept {
    /// How many (units `0..rows` of the ids).
    pub rows: usize,
    /// The bytes of `runs.csv` they take, header included (0: not even a complete header).
    pub runs_len: usize,
    /// The bytes of `runs.digest` that cover them (0: none).
    pub digest_len: usize,
    /// The chain after them.
    pub chain: Chain,
}

/// Whether `cell` is a metric as [`rows`] writes one: empty, `true`/`false`, or a finite number
/// in Rust's shortest round-trip form.
fn canonical_metric(cell: &str) -> bool {
    cell.is_empty()
        || cell == "true"
        || cell == "false"
        || cell.parse::<f64>().is_ok_and(|x| x.is_finite() && format!("{x:?}") == cell)
}

/// Check one row's cells against the row unit `u` of `ids` would be (see the module docs, 1-3).
pub(crate) fn check_row(sw: &Sweep, header: &[String], ids: &[usize], u: usize, line: &[u8]) -> Result<(), String> {
    let s = sw.templates.len();
    let Some(&id) = ids.get(u / s) else {
        return Err(format!("the sweep has {} rows; this is one more", ids.len() * s));
    };
    let draw = sw.draw(id);
    let scheme = sw.templates[u % s].scheme.name();
    let Some(cells) = rows::cells(line) else { return Err("it is not one complete CSV record".into()) };
    if cells.len() != header.len() {
        return Err(format!("it has {} cells, the header {}", cells.len(), header.len()));
    }
    let mut lead = vec![draw.id.to_string(), draw.seed.to_string(), scheme.to_string()];
    lead.extend(draw.values().into_iter().map(|(_, v)| v));
    for (k, want) in lead.iter().enumerate() {
        if cells[k] != *want {
            return Err(format!(
                "{} is `{}`, but this spec's draw {id} with {scheme} has `{want}`: not a row of this sweep",
                header[k],
                crate::io::input::shown(&cells[k])
            ));
        }
    }
    let (status, failure, metrics) = (&cells[lead.len()], &cells[lead.len() + 1], &cells[lead.len() + 2..]);
    let metric_names = &header[lead.len() + 2..];
    match status.as_str() {
        "ok" => {
            if !failure.is_empty() {
                return Err("its status is `ok` but it has a failure text".into());
            }
            if let Some((name, v)) = metric_names.iter().zip(metrics).find(|(_, v)| !canonical_metric(v)) {
                return Err(format!(
                    "{name} = `{}` is not a value ftauv writes (a finite number in shortest form, or empty)",
                    crate::io::input::shown(v)
                ));
            }
        }
        "failed" => {
            if failure.is_empty() {
                return Err("its status is `failed` but it has no failure text".into());
            }
            if let Some((name, _)) = metric_names.iter().zip(metrics).find(|(_, v)| !v.is_empty()) {
                return Err(format!("its status is `failed` but it has a metric ({name})"));
            }
        }
        other => return Err(format!("status `{}` is neither `ok` nor `failed`", crate::io::input::shown(other))),
    }
    Ok(())
}

/// Where unit `u` is: `row R (draw D, SCHEME)`.
fn at(sw: &Sweep, ids: &[usize], u: usize) -> String {
    let s = sw.templates.len();
    match ids.get(u / s) {
        Some(id) => format!("row {} (draw {id}, {})", u + 1, sw.templates[u % s].scheme.name()),
        None => format!("row {}", u + 1),
    }
}

/// The rows of `runs` (a `runs.csv` of `shard`'s draws `ids`) that can be kept, checked as the
/// module docs say (1-4), or the first bad row and why.
pub(crate) fn kept_rows(sw: &Sweep, shard: Option<Shard>, ids: &[usize], runs: &[u8], carried: Carried<'_>) -> Result<Kept, String> {
    let header = sw.header();
    let chain = Chain::new(sw.sweep_json(shard).as_bytes(), &header);
    if header.starts_with(runs) {
        // empty, or a header cut short: nothing to keep
        return Ok(Kept { rows: 0, runs_len: 0, digest_len: 0, chain });
    }
    if !runs.starts_with(&header) {
        return Err("its header is not this sweep's".into());
    }
    let lines: Vec<&[u8]> = rows::complete_lines(&runs[header.len()..]).collect();
    let names = rows::cells(&header).unwrap_or_default();
    let mut kept = Kept { rows: 0, runs_len: header.len(), digest_len: 0, chain };
    let hashes = match carried {
        Carried::Memory => None,
        Carried::Disk(None) if lines.is_empty() => return Ok(kept),
        Carried::Disk(None) => {
            return Err(format!(
                "it has {} rows but there is no {} to show that this sweep wrote them (an older ftauv's sweep, or the file was removed)",
                lines.len(),
                digest::FILE
            ));
        }
        Carried::Disk(Some(d)) => {
            let (hashes, _) = digest::parse(d)?;
            match hashes.first() {
                None => return Ok(kept),
                Some(h0) if *h0 != kept.chain.hash() => {
                    return Err(format!("{} is another sweep's (its first digest is not this sweep's)", digest::FILE));
                }
                Some(_) => {}
            }
            kept.digest_len = d.split_inclusive(|&b| b == b'\n').next().map_or(0, <[u8]>::len);
            Some((hashes, d))
        }
    };
    let mut digest_lines = hashes.as_ref().map(|(_, d)| d.split_inclusive(|&b| b == b'\n').skip(1));
    for (u, line) in lines.iter().enumerate() {
        if let Some((h, _)) = &hashes
            && u + 1 >= h.len()
        {
            // written, but killed before its digest was: it runs again
            break;
        }
        check_row(sw, &names, ids, u, line).map_err(|e| format!("{}: {e}", at(sw, ids, u)))?;
        if let Some((h, _)) = &hashes
            && kept.chain.push(line) != h[u + 1]
        {
            return Err(format!(
                "{}: its bytes are not the ones this sweep wrote ({} line {} differs): edited after it was written, moved, or from another sweep",
                at(sw, ids, u),
                digest::FILE,
                u + 2
            ));
        }
        if let Some(it) = &mut digest_lines {
            kept.digest_len += it.next().map_or(0, <[u8]>::len);
        }
        kept.rows += 1;
        kept.runs_len += line.len();
    }
    Ok(kept)
}

/// As [`kept_rows`], and every row of the shard must be there, and nothing after them.
pub(crate) fn complete_rows(sw: &Sweep, shard: Option<Shard>, ids: &[usize], runs: &[u8], carried: Carried<'_>) -> Result<Kept, String> {
    let kept = kept_rows(sw, shard, ids, runs, carried)?;
    let want = ids.len() * sw.templates.len();
    if kept.rows != want || kept.runs_len != runs.len() {
        let have = rows::complete_lines(runs).count().saturating_sub(1);
        return Err(format!(
            "it has {} of its {want} rows in order, with digests ({have} lines in all){}",
            kept.rows,
            if runs.last().is_some_and(|&b| b != b'\n') { ", and a last line cut short" } else { "" }
        ));
    }
    Ok(kept)
}

/// Run `k` of the first `rows` rows of `runs` (a `runs.csv` of the draws `ids`) again, chosen
/// at random, and compare the bytes (module docs, 5). Returns the units re-run, or the first
/// whose re-run differs, naming the first cell that differs.
pub fn recheck(sw: &Sweep, ids: &[usize], runs: &[u8], rows: usize, k: usize) -> Result<Vec<usize>, String> {
    let header = sw.header();
    let lines: Vec<&[u8]> = rows::complete_lines(&runs[header.len().min(runs.len())..]).take(rows).collect();
    let mut units: Vec<usize> = sample(&mut rand::thread_rng(), lines.len(), k.min(lines.len())).into_vec();
    units.sort_unstable();
    let s = sw.templates.len();
    let again: Vec<std::io::Result<Vec<u8>>> = units.par_iter().map(|&u| sw.unit(ids[u / s], u % s, None)).collect();
    let names = rows::cells(&header).unwrap_or_default();
    for (&u, row) in units.iter().zip(again) {
        let row = row.map_err(|e| format!("{}: its re-run: {e}", at(sw, ids, u)))?;
        if row != lines[u] {
            let (a, b) = (rows::cells(lines[u]).unwrap_or_default(), rows::cells(&row).unwrap_or_default());
            let diff = names
                .iter()
                .zip(a.iter().zip(&b))
                .find(|(_, (x, y))| x != y)
                .map_or(String::new(), |(n, (x, y))| {
                    format!(": {n} is `{}` in the file, `{}` re-run", crate::io::input::shown(x), crate::io::input::shown(y))
                });
            return Err(format!("{}: run again, it gives another row{diff}: edited after it was written", at(sw, ids, u)));
        }
    }
    Ok(units)
}
