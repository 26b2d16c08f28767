//! A sweep written into an output directory, as a library: what `ftauv sweep` and `ftauv merge`
//! do, and what the Python package's `ftauv.sweep` calls (locally, or shard by shard on any
//! executor and merged here). The command line adds only its progress bar, its signal handling
//! and its printed summary.
//!
//! - [`Job`]: open (and check a resume), run (in parallel, stoppable), finish (aggregates,
//!   report, figures, manifest);
//! - [`Source`]: a sweep's inputs as text, for a worker in another process or on another machine;
//! - [`shard_rows`]: one shard's `sweep.json` and `runs.csv` in memory (what a worker returns);
//! - [`check_shard`] and [`merge`]: shards back into what the unsharded sweep writes.

use std::collections::BTreeSet;
use std::fs::File;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::atomic::AtomicBool;

use anyhow::anyhow;
use serde::{Deserialize, Serialize};

use super::aggregate::Aggregate;
use super::{Ended, Logs, Shard, Sweep, SweepError};
use crate::experiment::{ExperimentError, Outcome, RunSpec};
use crate::output::{OutDir, OutputError};

/// The most draws a job may keep the whole log of.
pub const MAX_LOG_DRAWS: usize = 100;

/// Why a job could not be done.
#[derive(Debug, thiserror::Error)]
pub enum JobError {
    /// Something the caller can fix: a bad option, a resume of another sweep, a bad shard set.
    #[error("{0}")]
    Usage(String),
    /// The output directory (busy, not a directory, another tool's).
    #[error(transparent)]
    Output(#[from] OutputError),
    /// Writing or reading the outputs.
    #[error("{0:#}")]
    Io(anyhow::Error),
}

fn io(e: impl Into<anyhow::Error>) -> JobError {
    JobError::Io(e.into())
}

/// What a job runs beyond the spec.
#[derive(Clone, Debug, Default)]
pub struct Options {
    /// Only this part of the draws.
    pub shard: Option<Shard>,
    /// Complete the interrupted sweep in the directory (its finished rows are kept).
    pub resume: bool,
    /// Keep the whole log of these draws (at most [`MAX_LOG_DRAWS`]), in `logs/draw-<I>/<scheme>/`.
    pub log_draws: BTreeSet<usize>,
}

/// A sweep being written into its directory.
pub struct Job<'a> {
    sw: &'a Sweep,
    dir: OutDir,
    out: PathBuf,
    ids: Vec<usize>,
    from: usize,
    file: File,
    opts: Options,
}

impl<'a> Job<'a> {
    /// Check `opts`, open `out` (a resume is checked before the directory is touched, so a
    /// refused one changes nothing), write `sweep.json` and the header of `runs.csv`.
    pub fn open(sw: &'a Sweep, out: &Path, opts: Options) -> Result<Self, JobError> {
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
        let mut kept = None;
        if opts.resume {
            let old = std::fs::read(out.join("sweep.json")).unwrap_or_default();
            if !old.is_empty() && old != json.as_bytes() {
                return Err(JobError::Usage(format!(
                    "--resume: {} holds a different sweep (its sweep.json differs: another spec, shard, model or ftauv build); run it without --resume into another --out",
                    out.display()
                )));
            }
            if let Ok(bytes) = std::fs::read(&runs_path) {
                let k = super::kept_prefix(sw, &ids, &bytes)
                    .map_err(|e| JobError::Usage(format!("--resume: {}: {e}; run it without --resume", runs_path.display())))?;
                kept = Some(k);
            }
        }
        let keep: &[&str] = if opts.resume { &["runs.csv", "sweep.json", "logs/"] } else { &[] };
        let dir = OutDir::open_keeping(out, keep)?;
        let mut from = 0;
        match kept {
            Some((n, len)) => {
                let f = std::fs::OpenOptions::new().write(true).open(&runs_path).map_err(io)?;
                f.set_len(len as u64).map_err(io)?;
                from = n;
            }
            None if !opts.resume => {
                let _ = std::fs::remove_file(&runs_path);
            }
            None => {}
        }
        dir.put_bytes("sweep.json", json.as_bytes()).map_err(JobError::Io)?;
        let mut file = dir.append("runs.csv").map_err(JobError::Io)?;
        if from == 0 && std::fs::metadata(&runs_path).map_or(0, |m| m.len()) == 0 {
            file.write_all(&sw.header()).map_err(io)?;
        }
        Ok(Job { sw, dir, out: out.to_path_buf(), ids, from, file, opts })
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
                Ok(o) => crate::report::write_run(o, dir, &sub),
                Err(e) => {
                    let log = match e {
                        ExperimentError::Run { log, .. } => log.as_deref(),
                        _ => None,
                    };
                    let details = crate::report::write_failed_run(spec, log, dir, &sub)?;
                    dir.put_failure(&sub, &format!("{:#}", anyhow!("{e}")), details)
                }
            }
        };
        let logs = Logs { draws: self.opts.log_draws.clone(), write: &write_log };
        let logs = (!logs.draws.is_empty()).then_some(&logs);
        let (sw, ids, from, file) = (self.sw, &self.ids, self.from, &mut self.file);
        let work = || super::run(sw, ids, from, file, stop, logs, progress);
        let r = match threads {
            Some(0) => return Err(JobError::Usage("--threads must be at least 1".into())),
            Some(n) => rayon::ThreadPoolBuilder::new().num_threads(n).build().map_err(io)?.install(work),
            None => work(),
        };
        r.map_err(|e| JobError::Io(anyhow!("writing {}: {e}", self.out.join("runs.csv").display())))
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
        self.dir.finish().map_err(JobError::Io)?;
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
    let table = super::aggregate::Table::read(runs, &schemes).map_err(|e| JobError::Io(anyhow!(e)))?;
    let agg = super::aggregate::aggregate(
        &table,
        &sw.spec.name,
        &sw.config_sha256,
        sw.spec.seed,
        sw.spec.bootstrap(),
        sw.spec.claims(),
    );
    let footer =
        format!("ftauv {} (git {}), sweep config {}.", env!("CARGO_PKG_VERSION"), crate::provenance::GIT, sw.config_sha256);
    crate::report::sweep_report::write(dir, &agg, &table, sw.base.duration_s, sw.spec.plant.name(), &footer)
        .map_err(JobError::Io)?;
    Ok(agg)
}

/// The shard a shard's `sweep.json` names, checked to be of this sweep (same spec, model and
/// ftauv build).
pub fn check_shard(sw: &Sweep, sweep_json: &str) -> Result<Shard, String> {
    let shard: Option<Shard> = serde_json::from_str::<serde_json::Value>(sweep_json)
        .ok()
        .and_then(|v| serde_json::from_value(v.get("shard")?.clone()).ok());
    let Some(shard) = shard else {
        return Err("it is not a shard of a sweep (its sweep.json names no shard)".into());
    };
    if shard.n == 0 || shard.k == 0 || shard.k > shard.n || sweep_json != sw.sweep_json(Some(shard)) {
        return Err(format!(
            "shard {}/{} is not of this sweep: its sweep.json differs from the spec's (another spec, model or ftauv build)",
            shard.k, shard.n
        ));
    }
    Ok(shard)
}

/// The shards' rows (each checked by [`super::merge_rows`]) merged into `out`: what the
/// unsharded sweep writes, `manifest.json` aside (it records the command).
pub fn merge(sw: &Sweep, out: &Path, shards: &[(Shard, Vec<u8>)]) -> Result<Aggregate, JobError> {
    let merged = super::merge_rows(sw, shards).map_err(JobError::Usage)?;
    let dir = OutDir::open(out)?;
    dir.put_bytes("sweep.json", sw.sweep_json(None).as_bytes()).map_err(JobError::Io)?;
    dir.put_bytes("runs.csv", &merged).map_err(JobError::Io)?;
    let agg = finalize(sw, &dir, &merged[..])?;
    dir.finish().map_err(JobError::Io)?;
    Ok(agg)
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
    let work = |rows: &mut Vec<u8>| super::run(sw, &ids, 0, rows, stop, None, |_| {});
    let ended = match threads {
        Some(0) => return Err(JobError::Usage("threads must be at least 1".into())),
        Some(n) => rayon::ThreadPoolBuilder::new().num_threads(n).build().map_err(io)?.install(|| work(&mut rows)),
        None => work(&mut rows),
    }
    .map_err(io)?;
    Ok((ended == Ended::Complete).then(|| (sw.sweep_json(Some(shard)), rows)))
}

/// A sweep's inputs as text: the spec file's text, the base scenario file's text (when the
/// spec names a file, not a preset), and the directory the spec's relative paths (the model)
/// are relative to, made absolute. What a worker needs to set up the same sweep in another
/// process; on another machine the model file must be at the same path (its hash is in
/// `sweep.json`, so a different file is refused at merge).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Source {
    /// The spec file's text.
    pub spec_toml: String,
    /// The base scenario file's text, if the spec names a file.
    pub scenario_toml: Option<String>,
    /// The spec file's directory.
    pub dir: PathBuf,
}

impl Source {
    /// Read the spec file `path` and the scenario file it names (if any).
    pub fn read(path: &Path) -> Result<Self, SweepError> {
        let ferr = |p: &Path, message: String| super::SpecError::File { path: p.display().to_string(), message };
        let spec_toml = crate::input::files::read_text(path, crate::input::MAX_TOML_BYTES, "sweep spec")
            .map_err(|e| ferr(path, e.message))?;
        let spec = super::SweepSpec::from_toml(&spec_toml).map_err(|m| ferr(path, m))?;
        let dir = path.parent().filter(|p| !p.as_os_str().is_empty()).unwrap_or(Path::new("."));
        let dir = std::path::absolute(dir).map_err(|e| ferr(path, format!("its directory: {e}")))?;
        let scenario_toml = if crate::scenario::PRESETS.contains(&spec.scenario.as_str()) {
            None
        } else {
            let p = super::resolve(&dir, Path::new(&spec.scenario));
            Some(crate::input::files::read_text(&p, crate::input::MAX_TOML_BYTES, "scenario file").map_err(|e| {
                SweepError::Scenario(crate::scenario::ScenarioError::Parse {
                    path: p.display().to_string(),
                    error: crate::input::TomlError(e.message),
                })
            })?)
        };
        Ok(Source { spec_toml, scenario_toml, dir })
    }
}
