//! A sweep written into an output directory, as a library: what `ftauv sweep` and `ftauv merge`
//! do, and what the Python package's `ftauv.sweep` calls (locally, or shard by shard on any
//! executor and merged here). The command line adds only its progress bar, its signal handling
//! and its printed summary.
//!
//! - [`Job`]: open (and check a resume), run (in parallel, stoppable), finish (aggregates,
//!   report, figures, manifest);
//! - [`Source`](super::Source): a sweep's inputs as text, for a worker in another process or on another machine;
//! - [`shard_rows`]: one shard's `sweep.json` and `runs.csv` in memory (what a worker returns);
//! - [`check_shard`] and [`merge`]: shards back into what the unsharded sweep writes.

use std::collections::BTreeSet;
use std::fs::File;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::atomic::AtomicBool;

use crate::outputs::error::WriteError;
use rayon::prelude::*;

use super::rows;
use super::aggregate::Aggregate;
use super::verify;
use super::engine::Ended;
use super::engine::Logs;
use super::engine::Shard;
use super::engine::Sweep;
use crate::sim::experiment::{ExperimentError, Outcome, RunSpec};
use crate::io::output::{OutDir, OutputError};

/// The most draws a job may keep the whole log of.
pub(crate) const MAX_LOG_DRAWS: usize = 100;

/// Why a job could not be done.
#[derive(Debug, thiserror::Error)]
pub enum JobError {
    /// Something the caller can fix: a bad option, a resume of another sweep, a bad shard set.
    #[error("{0}")]
    Usage(String),
    /// The output directory (busy, not a directory, another tool's).
    #[error(transparent)]
    Output(#[from] OutputError),
    /// Writing the outputs (the rows' runs, the aggregate's report).
    #[error(transparent)]
    Write(#[from] WriteError),
    /// Reading or writing the rows and their digest in place, or starting the worker threads.
    #[error("{0}")]
    Io(String),
}

fn io(e: impl std::fmt::Display) -> JobError {
    JobError::Io(e.to_string())
}

/// The rows of kept units a resume runs again by default ([`super::verify::recheck`]).
pub const DEFAULT_RECHECK: usize = 2;

/// What a job runs beyond the spec.
#[derive(Clone, Debug)]
pub struct Options {
    /// Only this part of the draws.
    pub shard: Option<Shard>,
    /// Complete the interrupted sweep in the directory (its finished rows are kept, once
    /// verified: [`super::verify`]).
    pub resume: bool,
    /// Keep the whole log of these draws (at most `MAX_LOG_DRAWS`), in `logs/draw-<I>/<scheme>/`.
    pub log_draws: BTreeSet<usize>,
    /// How many of the rows a resume keeps it runs again to compare (at random).
    pub recheck: usize,
}

impl Default for Options {
    fn default() -> Self {
        Options { shard: None, resume: false, log_draws: BTreeSet::new(), recheck: DEFAULT_RECHECK }
    }
}

/// What `--resume` found.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Resumed {
    /// No resume was asked for.
    No,
    /// Nothing to resume (why): the sweep starts from its first row.
    Nothing(String),
    /// This many rows kept (verified), and the units of those run again to compare.
    Kept {
        /// Rows kept.
        rows: usize,
        /// The units re-run and found equal.
        rechecked: Vec<usize>,
    },
}

/// A job, or a directory that already holds this sweep complete.
pub enum Opened<'a> {
    /// Ready to run.
    Ready(Job<'a>),
    /// `--resume` found the sweep complete (its manifest verified): nothing to do, nothing written.
    Complete,
}

/// `runs.csv` and `runs.digest`, written together block by block ([`super::engine::RowSink`]).
struct Writer {
    runs: File,
    digest: File,
    chain: super::digest::Chain,
}

impl super::engine::RowSink for Writer {
    fn rows(&mut self, block: &[u8]) -> std::io::Result<()> {
        self.runs.write_all(block)?;
        self.runs.flush()?;
        let mut lines = String::new();
        for row in super::rows::complete_lines(block) {
            self.chain.push(row);
            lines += &self.chain.line();
        }
        self.digest.write_all(lines.as_bytes())?;
        self.digest.flush()
    }
}

/// A sweep being written into its directory.
pub struct Job<'a> {
    sw: &'a Sweep,
    dir: OutDir,
    out: PathBuf,
    ids: Vec<usize>,
    from: usize,
    writer: Writer,
    opts: Options,
    resumed: Resumed,
    /// Kept rows whose draws' logs are asked for: run again with their logs (and compared).
    relog: Vec<(usize, Vec<u8>)>,
}

/// What is in `out` for `--resume` (see [`Job::open`]).
enum Found {
    Complete,
    Nothing(String),
    Rows(super::verify::Kept, Vec<usize>, Vec<u8>),
}

/// A file a resume reads back, if it is there: a regular file (not a link, a device or a FIFO,
/// which could never end).
fn read_optional(p: &Path) -> Result<Option<Vec<u8>>, JobError> {
    match p.symlink_metadata() {
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(None),
        Err(e) => return Err(JobError::Usage(format!("--resume: cannot read {}: {e}", p.display()))),
        Ok(m) if !m.is_file() => {
            return Err(JobError::Usage(format!(
                "--resume: {} is not a regular file (a link, a directory or a device): ftauv did not write it",
                p.display()
            )));
        }
        Ok(_) => {}
    }
    std::fs::read(p).map(Some).map_err(|e| JobError::Usage(format!("--resume: cannot read {}: {e}", p.display())))
}

/// What `--resume` finds in `out` for the sweep whose `sweep.json` is `json`: the sweep
/// complete (its manifest verified), nothing to resume, or the rows to keep (verified, and a
/// sample run again); anything else is refused, naming the cause.
fn inspect(sw: &Sweep, out: &Path, opts: &Options, ids: &[usize], json: &str) -> Result<Found, JobError> {
    let usage = |m: String| JobError::Usage(format!("--resume: {m}"));
    let d = out.display();
    let old = read_optional(&out.join("sweep.json"))?;
    let different = || {
        usage(format!(
            "{d} holds a different sweep (its sweep.json differs: another spec, shard, model or ftauv build); run it without --resume into another --out"
        ))
    };
    if out.join(crate::io::output::MANIFEST).exists() {
        return match old {
            None => Err(usage(format!(
                "{d} holds another command's complete result (a manifest.json, no sweep.json): there is no sweep to resume; run without --resume to replace it, or choose another --out"
            ))),
            Some(j) if j != json.as_bytes() => Err(different()),
            Some(_) => match crate::io::output::verify(out) {
                Ok(_) => Ok(Found::Complete),
                Err(e) => Err(usage(format!(
                    "{d} holds this sweep, finished, but {e:#}: it was changed after it was written, and nothing is kept; run without --resume to run it again"
                ))),
            },
        };
    }
    if old.as_ref().is_some_and(|j| j != json.as_bytes()) {
        return Err(different());
    }
    let Some(runs) = read_optional(&out.join("runs.csv"))? else {
        return Ok(Found::Nothing(match old {
            Some(_) => format!("{d} holds this sweep's sweep.json but no row yet: the sweep starts from its first row"),
            None => format!("nothing to resume: {d} holds no sweep (no sweep.json, no runs.csv); the sweep starts from its first row"),
        }));
    };
    if old.is_none() {
        if super::rows::complete_lines(&runs).count() > 1 {
            return Err(usage(format!(
                "{d}/runs.csv has rows but no sweep.json beside it to say which sweep wrote them: nothing is kept; run without --resume (into another --out to keep the file)"
            )));
        }
        return Ok(Found::Nothing(format!("nothing to resume: {d}/runs.csv holds no complete row; the sweep starts from its first row")));
    }
    let digest = read_optional(&out.join(super::digest::FILE))?;
    let bad = |e: String| usage(format!("{d}/runs.csv: {e}; nothing is kept: run without --resume to start again"));
    let kept = super::verify::kept_rows(sw, opts.shard, ids, &runs, super::verify::Carried::Disk(digest.as_deref())).map_err(bad)?;
    let rechecked = super::verify::recheck(sw, ids, &runs, kept.rows, opts.recheck).map_err(bad)?;
    Ok(Found::Rows(kept, rechecked, runs))
}

impl<'a> Job<'a> {
    /// Check `opts`, open `out` (a resume is checked before the directory is touched, so a
    /// refused one changes nothing), write `sweep.json` and the headers of `runs.csv` and
    /// `runs.digest`.
    ///
    /// With `resume`: a directory holding this sweep complete, its manifest verified, is
    /// [`Opened::Complete`] (nothing is written); an empty one, or one with no row yet, starts
    /// from the first row ([`Resumed::Nothing`] says so); rows are kept only as
    /// [`super::verify`] allows. Refused (exit 2, naming the cause): another command's result,
    /// another sweep, rows without the `sweep.json` or the `runs.digest` that show whose they are,
    /// a bad row, a finished sweep whose files no longer match its manifest.
    pub fn open(sw: &'a Sweep, out: &Path, opts: Options) -> Result<Opened<'a>, JobError> {
        if opts.log_draws.len() > MAX_LOG_DRAWS {
            return Err(JobError::Usage(format!("--log-draws names {} draws; at most {MAX_LOG_DRAWS}", opts.log_draws.len())));
        }
        let ids = sw.ids(opts.shard);
        if let Some(i) = opts.log_draws.iter().find(|i| ids.binary_search(i).is_err()) {
            return Err(JobError::Usage(match opts.shard {
                None => format!("--log-draws {i}: the sweep has draws 0 to {}", sw.spec.draws - 1),
                Some(Shard { k, n }) => format!("--log-draws {i}: draw {i} is not in shard {k}/{n}"),
            }));
        }
        let json = sw.sweep_json(opts.shard);
        let runs_path = out.join("runs.csv");
        let digest_path = out.join(super::digest::FILE);
        let (mut kept, mut resumed, mut relog) = (None, Resumed::No, vec![]);
        if opts.resume {
            match inspect(sw, out, &opts, &ids, &json)? {
                Found::Complete => return Ok(Opened::Complete),
                Found::Nothing(why) => resumed = Resumed::Nothing(why),
                Found::Rows(k, rechecked, runs) => {
                    let s = sw.templates.len();
                    let h = sw.header().len().min(runs.len());
                    let lines: Vec<&[u8]> = super::rows::complete_lines(&runs[h..]).collect();
                    relog = (0..k.rows)
                        .filter(|u| opts.log_draws.contains(&ids[u / s]))
                        .map(|u| (u, lines[u].to_vec()))
                        .collect();
                    resumed = Resumed::Kept { rows: k.rows, rechecked };
                    kept = Some(k);
                }
            }
        }
        const RESUMABLE: [&str; 3] = ["runs.csv", super::digest::FILE, "sweep.json"];
        let keep: &[&str] = if kept.is_some() { &RESUMABLE } else { &[] };
        let dir = OutDir::open_keeping(out, keep)?;
        // what an interruption leaves: what --resume continues from
        dir.keep_on_interrupt(RESUMABLE.iter().map(|s| s.to_string()).collect());
        let (from, chain) = match kept {
            Some(k) => {
                for (p, len) in [(&runs_path, k.runs_len), (&digest_path, k.digest_len)] {
                    if p.exists() {
                        let f = std::fs::OpenOptions::new().write(true).open(p).map_err(io)?;
                        f.set_len(len as u64).map_err(io)?;
                    }
                }
                let chain = if k.digest_len == 0 {
                    super::digest::Chain::new(json.as_bytes(), &sw.header())
                } else {
                    k.chain.clone()
                };
                (k.rows, chain)
            }
            None => {
                for p in [&runs_path, &digest_path] {
                    let _ = std::fs::remove_file(p);
                }
                (0, super::digest::Chain::new(json.as_bytes(), &sw.header()))
            }
        };
        dir.put_bytes("sweep.json", json.as_bytes())?;
        let mut runs = dir.append("runs.csv")?;
        if std::fs::metadata(&runs_path).map_or(0, |m| m.len()) == 0 {
            runs.write_all(&sw.header()).map_err(io)?;
        }
        let mut digest = dir.append(super::digest::FILE)?;
        if std::fs::metadata(&digest_path).map_or(0, |m| m.len()) == 0 {
            digest.write_all(chain.line().as_bytes()).map_err(io)?;
        }
        let writer = Writer { runs, digest, chain };
        Ok(Opened::Ready(Job { sw, dir, out: out.to_path_buf(), ids, from, writer, opts, resumed, relog }))
    }

    /// What `--resume` found.
    pub fn resumed(&self) -> &Resumed {
        &self.resumed
    }

    /// Rows in all (draws of the shard times schemes).
    pub fn total(&self) -> usize {
        self.ids.len() * self.sw.spec.schemes.len()
    }

    /// Rows kept from the interrupted sweep.
    pub fn kept(&self) -> usize {
        self.from
    }

    /// Draws this job runs.
    pub fn draws(&self) -> usize {
        self.ids.len()
    }

    /// Run the rows not yet there on `threads` threads (default: rayon's pool, one per core),
    /// appending them to `runs.csv` in unit order; `progress(rows in the file)` after each
    /// block. Once `stop` is set, the runs in flight finish, the finished prefix is written and
    /// this returns [`Ended::Stopped`].
    pub fn run(
        &mut self,
        threads: Option<usize>,
        stop: &AtomicBool,
        progress: impl FnMut(usize) + Send,
    ) -> Result<Ended, JobError> {
        let dir = &self.dir;
        let write_log = |draw: usize, spec: &RunSpec, r: &Result<Outcome, ExperimentError>| {
            let sub = Path::new("logs").join(format!("draw-{draw}")).join(spec.scheme.name());
            match r {
                Ok(o) => crate::outputs::report::write_run(o, dir, &sub),
                Err(e) => {
                    let log = match e {
                        ExperimentError::Run { log, .. } => log.as_deref(),
                        _ => None,
                    };
                    let details = crate::outputs::report::write_failed_run(spec, log, dir, &sub)?;
                    Ok(dir.put_failure(&sub, &e.to_string(), details)?)
                }
            }
        };
        let logs = Logs { draws: self.opts.log_draws.clone(), write: &write_log };
        let logs = (!logs.draws.is_empty()).then_some(&logs);
        let (sw, ids, from, writer, relog) = (self.sw, &self.ids, self.from, &mut self.writer, &self.relog);
        let out = self.out.join("runs.csv");
        let work = || -> Result<Ended, JobError> {
            // the kept rows of logged draws: run again for their logs, and they must give the
            // kept row
            let s = sw.templates.len();
            let again: Vec<std::io::Result<Vec<u8>>> =
                relog.par_iter().map(|(u, _)| sw.unit(ids[u / s], u % s, logs)).collect();
            for ((u, kept), row) in relog.iter().zip(again) {
                if row.map_err(io)? != *kept {
                    return Err(JobError::Usage(format!(
                        "--resume: row {} (draw {}, {}) kept from the interrupted sweep differs from its re-run for --log-draws: edited after it was written",
                        u + 1,
                        ids[u / s],
                        sw.templates[u % s].scheme.name()
                    )));
                }
            }
            super::engine::run(sw, ids, from, writer, stop, logs, progress)
                .map_err(|e| JobError::Io(format!("writing {}: {e}", out.display())))
        };
        match threads {
            Some(n) => pool(n)?.install(work),
            None => work(),
        }
    }

    /// Complete the directory: for an unsharded sweep the aggregates, the report and the
    /// figures from `runs.csv` (returned), then `manifest.json`.
    pub fn finish(self) -> Result<Option<Aggregate>, JobError> {
        let agg = match self.opts.shard {
            Some(_) => None,
            None => {
                let f = File::open(self.out.join("runs.csv")).map_err(io)?;
                Some(finalize(self.sw, &self.dir, std::io::BufReader::new(f))?)
            }
        };
        self.dir.finish()?;
        Ok(agg)
    }

    /// The open directory, unfinished (a stopped job: dropping it, or a signal handler, records
    /// the interruption).
    pub fn into_dir(self) -> OutDir {
        self.dir
    }
}

/// `aggregate.json`, `report.md` and the figures from the rows `runs`.
pub fn finalize(sw: &Sweep, dir: &OutDir, runs: impl std::io::BufRead) -> Result<Aggregate, JobError> {
    let schemes: Vec<String> = sw.schemes().map(String::from).collect();
    let table = super::aggregate::Table::read(runs, &schemes).map_err(io)?;
    let agg = super::aggregate::aggregate(
        &table,
        &sw.spec.name,
        &sw.config_sha256,
        sw.spec.seed,
        sw.spec.bootstrap(),
        sw.spec.claims(),
    );
    let footer =
        format!("ftauv {} (git {}), sweep config {}.", env!("CARGO_PKG_VERSION"), crate::io::provenance::GIT, sw.config_sha256);
    crate::studies::sweep::report::write(dir, &agg, &table, sw.base.duration_s, sw.spec.plant.name(), &footer)
        ?;
    Ok(agg)
}

/// The most parts a sweep may be split into (`--shard k/N`, `merge`'s shard directories).
pub const MAX_SHARDS: usize = 100_000;

/// The shard a shard's `sweep.json` names, checked to be of this sweep (same spec, model and
/// ftauv build) and to split it into at most [`MAX_SHARDS`] parts.
pub fn check_shard(sw: &Sweep, sweep_json: &str) -> Result<Shard, String> {
    let shard: Option<Shard> = serde_json::from_str::<serde_json::Value>(sweep_json)
        .ok()
        .and_then(|v| serde_json::from_value(v.get("shard")?.clone()).ok());
    let Some(shard) = shard else {
        return Err("it is not a shard of a sweep (its sweep.json names no shard)".into());
    };
    if shard.n > MAX_SHARDS {
        return Err(format!("it names shard {}/{}: a sweep is split into at most {MAX_SHARDS} parts", shard.k, shard.n));
    }
    if shard.n == 0 || shard.k == 0 || shard.k > shard.n || sweep_json != sw.sweep_json(Some(shard)) {
        return Err(format!(
            "shard {}/{} is not of this sweep: its sweep.json differs from the spec's (another spec, model or ftauv build)",
            shard.k, shard.n
        ));
    }
    Ok(shard)
}

/// A shard's rows to merge: its `runs.csv` and where they come from.
#[derive(Clone, Debug)]
pub struct Part {
    /// Which part of the sweep (from its checked `sweep.json`: [`check_shard`]).
    pub shard: Shard,
    /// Its `runs.csv`.
    pub runs: Vec<u8>,
    /// `Some(runs.digest)` for a shard read from a directory (`Some(None)`: it has none, which
    /// is refused); `None` for rows handed back in memory by a worker of this process.
    pub digest: Option<Option<Vec<u8>>>,
}

/// The shards' rows merged into `out`: what the unsharded sweep writes, `manifest.json` aside
/// (it records the command). Each shard is checked by `merge_rows` (every row verified,
/// `recheck` of each shard's rows run again); returns the aggregates and the rows re-run.
pub fn merge(sw: &Sweep, out: &Path, parts: &[Part], recheck: usize) -> Result<(Aggregate, usize), JobError> {
    let (merged, rechecked) = merge_rows(sw, parts, recheck).map_err(JobError::Usage)?;
    let dir = OutDir::open(out)?;
    let json = sw.sweep_json(None);
    dir.put_bytes("sweep.json", json.as_bytes())?;
    dir.put_bytes("runs.csv", &merged)?;
    let mut chain = super::digest::Chain::new(json.as_bytes(), &sw.header());
    let mut digest = chain.line();
    for row in super::rows::complete_lines(&merged).skip(1) {
        chain.push(row);
        digest += &chain.line();
    }
    dir.put_bytes(super::digest::FILE, digest.as_bytes())?;
    let agg = finalize(sw, &dir, &merged[..])?;
    dir.finish()?;
    Ok((agg, rechecked))
}

/// How many worker threads a sweep may start per core (`--threads`): more than one per core
/// gains nothing on runs that only compute; a few allow for cores shared with other work.
pub(crate) const MAX_THREADS_PER_CORE: usize = 4;

/// The most worker threads a sweep may start here: [`MAX_THREADS_PER_CORE`] per core this
/// process may use.
pub(crate) fn max_threads() -> usize {
    MAX_THREADS_PER_CORE * std::thread::available_parallelism().map_or(1, std::num::NonZero::get)
}

/// `n` worker threads are allowed: `1 ..= max_threads()`.
pub fn check_threads(n: usize) -> Result<(), JobError> {
    let max = max_threads();
    if n == 0 || n > max {
        return Err(JobError::Usage(format!(
            "--threads {n} must lie in [1, {max}] ({MAX_THREADS_PER_CORE} per core; this machine gives {} cores)",
            max / MAX_THREADS_PER_CORE
        )));
    }
    Ok(())
}

/// The most rows `--recheck` may ask to run again.
pub(crate) const MAX_RECHECK: usize = 1_000_000;

/// `--recheck n` is allowed: at most `MAX_RECHECK`.
pub fn check_recheck(n: usize) -> Result<(), JobError> {
    if n > MAX_RECHECK {
        return Err(JobError::Usage(format!("--recheck {n}: at most {MAX_RECHECK} rows")));
    }
    Ok(())
}

/// A pool of `n` worker threads, `n` checked against [`max_threads`].
fn pool(n: usize) -> Result<rayon::ThreadPool, JobError> {
    check_threads(n)?;
    rayon::ThreadPoolBuilder::new()
        .num_threads(n)
        .build()
        .map_err(|e| JobError::Io(format!("cannot start {n} worker threads (--threads {n}): {e}")))
}

/// Shard `shard` run in memory on `threads` threads: its `sweep.json` and its complete
/// `runs.csv` (header and rows), byte for byte what `ftauv sweep --shard` writes. `None` when
/// `stop` was set before every row ran.
pub fn shard_rows(
    sw: &Sweep,
    shard: Shard,
    threads: Option<usize>,
    stop: &AtomicBool,
) -> Result<Option<(String, Vec<u8>)>, JobError> {
    let ids = sw.ids(Some(shard));
    let mut rows = sw.header();
    let work = |rows: &mut Vec<u8>| super::engine::run(sw, &ids, 0, rows, stop, None, |_| {});
    let ended = match threads {
        Some(n) => pool(n)?.install(|| work(&mut rows)),
        None => work(&mut rows),
    }
    .map_err(io)?;
    Ok((ended == Ended::Complete).then(|| (sw.sweep_json(Some(shard)), rows)))
}

/// The rows of the shards' `runs.csv` files merged into unit order of the unsharded sweep, and
/// how many rows were run again. Every shard must be one of `1..=N` of this sweep, present once,
/// and complete, each row verified ([`verify::complete_rows`]) and `recheck` of its rows run
/// again ([`verify::recheck`]).
pub(crate) fn merge_rows(sweep: &Sweep, parts: &[Part], recheck: usize) -> Result<(Vec<u8>, usize), String> {
    let Some(n) = parts.first().map(|p| p.shard.n) else { return Err("no shard given".into()) };
    let mut have = vec![None; n];
    let mut rechecked = 0;
    for (i, p) in parts.iter().enumerate() {
        let sh = p.shard;
        if sh.n != n {
            return Err(format!("shard {}/{} is of a {}-way split, the first of a {n}-way split", sh.k, sh.n, sh.n));
        }
        if have[sh.k - 1].is_some() {
            return Err(format!("shard {}/{} is given twice", sh.k, sh.n));
        }
        have[sh.k - 1] = Some(i);
        let ids = sweep.ids(Some(sh));
        let carried = match &p.digest {
            Some(d) => verify::Carried::Disk(d.as_deref()),
            None => verify::Carried::Memory,
        };
        let bad = |e: String| format!("shard {}/{n}: runs.csv: {e}", sh.k);
        verify::complete_rows(sweep, Some(sh), &ids, &p.runs, carried).map_err(bad)?;
        let want = ids.len() * sweep.templates.len();
        rechecked += verify::recheck(sweep, &ids, &p.runs, want, recheck).map_err(bad)?.len();
    }
    if let Some(k) = have.iter().position(Option::is_none) {
        return Err(format!("shard {}/{n} is missing", k + 1));
    }
    let header = sweep.header();
    let s = sweep.templates.len();
    // each shard's rows, in its own order
    let mut lines: Vec<std::iter::Skip<_>> =
        have.iter().map(|i| rows::complete_lines(&parts[i.expect("checked")].runs).skip(1)).collect();
    let mut out = header;
    for i in 0..sweep.spec.draws {
        let it = &mut lines[i % n];
        for _ in 0..s {
            out.extend_from_slice(it.next().ok_or("a shard ran out of rows")?);
        }
    }
    Ok((out, rechecked))
}
