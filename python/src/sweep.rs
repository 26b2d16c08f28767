//! Monte Carlo sweeps from Python ([`ftauv::studies::sweep`], [`ftauv::studies::sweep::job`]):
//!
//! - `sweep_info(spec)`: the spec checked and set up; its name, draws, schemes, and its
//!   [`Source`] as JSON (what a worker needs);
//! - `sweep_local(spec, out, ...)`: the whole sweep into `out` on Rust threads, as `ftauv sweep`
//!   writes it; Ctrl-C (`KeyboardInterrupt`) stops it cleanly, keeping every finished row
//!   (`resume=True` completes it);
//! - `sweep_shard(source, k, n, threads)`: on a worker, shard `k/n` in memory: its `sweep.json`
//!   and `runs.csv` bytes, exactly what `ftauv sweep --shard k/n` writes;
//! - `sweep_merge(spec, out, shards)`: the shards' results checked (each of this sweep, each part
//!   once, complete) and merged into what the unsharded sweep writes.
//!
//! Every call releases the GIL while it runs.

use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::time::Duration;

use ftauv::studies::sweep::Source;
use ftauv::studies::sweep::job::{self, Job, JobError, Options};
use ftauv::studies::sweep::{Shard, Sweep};
use pyo3::exceptions::{PyOSError, PyRuntimeError};
use pyo3::prelude::*;
use pyo3::types::{PyBytes, PyDict};

use crate::doc::value_error;

fn job_err(e: JobError) -> PyErr {
    match e {
        JobError::Usage(m) => value_error(m),
        JobError::Output(e) => PyOSError::new_err(e.to_string()),
        JobError::Write(e) => PyOSError::new_err(e.to_string()),
        JobError::Io(e) => PyOSError::new_err(e),
    }
}

/// `FTAUV_LANES` refused as the command line refuses it (a width other than 4 or 8 is an error,
/// not ignored).
fn lane_width_checked() -> PyResult<()> {
    ftauv::base::simd::lanes_override().map(|_| ()).map_err(value_error)
}

fn open(spec: &Path) -> PyResult<Sweep> {
    Sweep::open(spec).map_err(|e| value_error(ftauv::io::error_chain::chain(&e)))
}

/// The sweep of the spec file `spec`, set up: `name`, `draws`, `schemes`, `plant`,
/// `base_scenario` (the TOML of the scenario every draw starts from: the spec's scenario with its
/// `[base]` changes) and `source` (JSON of the spec's and scenario's text, for workers).
#[pyfunction]
pub fn sweep_info<'py>(py: Python<'py>, spec: PathBuf) -> PyResult<Bound<'py, PyDict>> {
    let source = Source::read(&spec).map_err(|e| value_error(ftauv::io::error_chain::chain(&e)))?;
    let sw = py.detach(|| Sweep::from_source(&source)).map_err(|e| value_error(ftauv::io::error_chain::chain(&e)))?;
    let d = PyDict::new(py);
    d.set_item("name", &sw.spec.name)?;
    d.set_item("draws", sw.spec.draws)?;
    d.set_item("schemes", sw.schemes().collect::<Vec<_>>())?;
    d.set_item("plant", sw.plant.name())?;
    d.set_item("config_sha256", &sw.config_sha256)?;
    d.set_item("base_scenario", sw.base.to_toml())?;
    d.set_item("source", serde_json::to_string(&source).map_err(value_error)?)?;
    Ok(d)
}

/// Draw `i` of the sweep of the spec file `spec`: its complete scenario (what a run of that
/// draw flies) and the drawn values (`runs.csv`'s columns and cells).
#[pyfunction]
pub fn sweep_draw(py: Python<'_>, spec: PathBuf, i: usize) -> PyResult<(crate::objects::Scenario, Vec<(String, String)>)> {
    let sw = py.detach(|| open(&spec))?;
    if i >= sw.spec.draws {
        return Err(value_error(format!("draw {i}: the sweep `{}` has draws 0 to {}", sw.spec.name, sw.spec.draws - 1)));
    }
    Ok((crate::objects::Scenario { inner: sw.scenario(i) }, sw.draw(i).values()))
}

/// The whole sweep into `out`; returns `aggregate.json`'s content (`None` for a shard).
#[pyfunction]
#[pyo3(signature = (spec, out, threads = None, resume = false, shard = None, log_draws = vec![], progress = None))]
#[allow(clippy::too_many_arguments)]
pub fn sweep_local<'py>(
    py: Python<'py>,
    spec: PathBuf,
    out: PathBuf,
    threads: Option<usize>,
    resume: bool,
    shard: Option<(usize, usize)>,
    log_draws: Vec<usize>,
    progress: Option<Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyAny>> {
    lane_width_checked()?;
    let shard = shard.map(shard_of).transpose()?;
    let sw = py.detach(|| open(&spec))?;
    let opts = Options { shard, resume, log_draws: log_draws.into_iter().collect(), ..Options::default() };
    let mut job = match py.detach(|| Job::open(&sw, &out, opts)).map_err(job_err)? {
        job::Opened::Ready(job) => job,
        // resume=True on this sweep, complete: nothing to run; its aggregates as they are
        job::Opened::Complete => {
            if shard.is_some() {
                return Ok(py.None().into_bound(py));
            }
            let text = std::fs::read_to_string(out.join("aggregate.json")).map_err(|e| PyOSError::new_err(e.to_string()))?;
            let v: serde_json::Value = serde_json::from_str(&text).map_err(value_error)?;
            return pythonize::pythonize(py, &v).map_err(value_error);
        }
    };
    let total = job.total();
    let stop = AtomicBool::new(false);
    let done = AtomicUsize::new(job.kept());
    let mut interrupt: Option<PyErr> = None;
    let ended = std::thread::scope(|s| {
        let h = s.spawn(|| job.run(threads, &stop, |n| done.store(n, Ordering::Relaxed)));
        let mut shown = usize::MAX;
        loop {
            let finished = h.is_finished();
            let n = done.load(Ordering::Relaxed);
            if let (Some(cb), None, true) = (&progress, &interrupt, n != shown) {
                shown = n;
                if let Err(e) = cb.call1((n, total)) {
                    stop.store(true, Ordering::SeqCst);
                    interrupt = Some(e);
                }
            }
            if finished {
                break;
            }
            py.detach(|| std::thread::sleep(Duration::from_millis(50)));
            if interrupt.is_none()
                && let Err(e) = py.check_signals()
            {
                // Ctrl-C: the runs in flight finish and the finished rows are written
                stop.store(true, Ordering::SeqCst);
                interrupt = Some(e);
            }
        }
        h.join()
    });
    let ended = ended.map_err(|_| PyRuntimeError::new_err("the sweep's worker thread panicked"))?.map_err(job_err)?;
    if let Some(e) = interrupt {
        // the directory is left unfinished (failure.json, no manifest); resume=True completes it
        drop(job);
        return Err(e);
    }
    if ended != ftauv::studies::sweep::Ended::Complete {
        return Err(PyRuntimeError::new_err("the sweep stopped before it finished"));
    }
    let agg = py.detach(|| job.finish()).map_err(job_err)?;
    match agg {
        Some(a) => json_value(py, &a),
        None => Ok(py.None().into_bound(py)),
    }
}

fn shard_of((k, n): (usize, usize)) -> PyResult<Shard> {
    if n > job::MAX_SHARDS {
        return Err(value_error(format!("shard {k}/{n}: a sweep is split into at most {} parts", job::MAX_SHARDS)));
    }
    if k == 0 || k > n {
        return Err(value_error(format!("shard {k}/{n}: must be k/N with 1 <= k <= N")));
    }
    Ok(Shard { k, n })
}

/// Shard `k/n` of the sweep `source` (from `sweep_info`) in memory, on `threads` threads:
/// `(sweep.json text, runs.csv bytes)`.
#[pyfunction]
#[pyo3(signature = (source, k, n, threads = None))]
pub fn sweep_shard<'py>(
    py: Python<'py>,
    source: &str,
    k: usize,
    n: usize,
    threads: Option<usize>,
) -> PyResult<(String, Bound<'py, PyBytes>)> {
    lane_width_checked()?;
    let shard = shard_of((k, n))?;
    let source: Source = serde_json::from_str(source).map_err(|e| value_error(format!("sweep source: {e}")))?;
    let never = AtomicBool::new(false);
    let r = py.detach(|| {
        let sw = Sweep::from_source(&source).map_err(|e| value_error(ftauv::io::error_chain::chain(&e)))?;
        job::shard_rows(&sw, shard, threads, &never).map_err(job_err)
    })?;
    let (json, rows) = r.ok_or_else(|| PyRuntimeError::new_err("the shard stopped before it finished"))?;
    Ok((json, PyBytes::new(py, &rows)))
}

/// The shards' `(sweep.json, runs.csv)` results merged into `out`; returns `aggregate.json`'s
/// content.
#[pyfunction]
pub fn sweep_merge<'py>(
    py: Python<'py>,
    spec: PathBuf,
    out: PathBuf,
    shards: Vec<(String, Vec<u8>)>,
) -> PyResult<Bound<'py, PyAny>> {
    let agg = py.detach(|| {
        let sw = open(&spec)?;
        let mut parts = vec![];
        for (i, (json, runs)) in shards.into_iter().enumerate() {
            let shard = job::check_shard(&sw, &json).map_err(|e| value_error(format!("result {i}: {e}")))?;
            parts.push(job::Part { shard, runs, digest: None });
        }
        job::merge(&sw, &out, &parts, job::DEFAULT_RECHECK).map_err(job_err)
    })?;
    json_value(py, &agg.0)
}

/// `x` as the Python objects `json.loads` gives for its JSON (lists, not tuples).
fn json_value<'py>(py: Python<'py>, x: &impl serde::Serialize) -> PyResult<Bound<'py, PyAny>> {
    let v = serde_json::to_value(x).map_err(value_error)?;
    pythonize::pythonize(py, &v).map_err(value_error)
}
