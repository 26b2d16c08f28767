//! `ftauv sweep --spec FILE.toml --out DIR [--shard k/N] [--resume] [--threads N]`: a Monte
//! Carlo sweep ([`crate::sweep`]); `ftauv sweep --spec FILE.toml --draw I`: print draw `I`'s
//! complete scenario (to re-run it with `ftauv run --scenario`); `ftauv merge --spec FILE.toml
//! --out DIR SHARD_DIR...`: the shards' outputs merged into what the unsharded sweep writes.
//!
//! Exit codes as everywhere ([`super`]): 2 for a bad spec, a bad shard set or a resume of a
//! different sweep; 130 when interrupted (the finished rows are kept; `--resume` completes it).
//! Runs that fail (diverge) are rows with their failure, not errors.

use std::io::IsTerminal;
use std::path::PathBuf;
use std::sync::atomic::AtomicBool;
use std::time::Instant;

use anyhow::anyhow;
use clap::Args;

use super::Failure;
use crate::output::OutDir;
use crate::sweep::{self, Ended, Shard, Sweep};

/// Arguments of `sweep`.
#[derive(Args, Debug)]
pub struct SweepArgs {
    /// The sweep specification (e.g. `sweeps/paper-robustness.toml`).
    #[arg(long)]
    pub spec: PathBuf,
    /// Output directory (default: results/sweep-<name>, or results/sweep-<name>-shard-k-of-N).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Run only part `k` of `N` (draws k-1, k-1+N, ...); `ftauv merge` combines the parts.
    #[arg(long)]
    pub shard: Option<Shard>,
    /// Complete an interrupted sweep in `--out`: its finished rows are kept, the rest run.
    #[arg(long)]
    pub resume: bool,
    /// Worker threads (default: one per core). The output does not depend on it.
    #[arg(long)]
    pub threads: Option<usize>,
    /// Print draw `I`'s complete scenario as TOML and exit (nothing runs).
    #[arg(long, value_name = "I")]
    pub draw: Option<usize>,
    /// Keep the whole log of these draws (at most 100; e.g. `--log-draws 3,17`): every scheme's
    /// run files in `logs/draw-<I>/<scheme>/` (`timeseries.csv`, `summary.json`, `scenario.toml`;
    /// a failed run's trajectory up to its failure). The rows are the same as without.
    #[arg(long, value_delimiter = ',', value_name = "I,J,..")]
    pub log_draws: Vec<usize>,
}

/// The most draws `--log-draws` may name.
const MAX_LOG_DRAWS: usize = 100;

/// Arguments of `merge`.
#[derive(Args, Debug)]
pub struct MergeArgs {
    /// The sweep specification the shards ran.
    #[arg(long)]
    pub spec: PathBuf,
    /// Output directory of the merged sweep.
    #[arg(long)]
    pub out: PathBuf,
    /// The shards' output directories (each complete, each part once).
    #[arg(required = true)]
    pub shards: Vec<PathBuf>,
}

fn usage(e: impl std::fmt::Display) -> Failure {
    Failure::Usage(anyhow!("{e}"))
}

fn open(spec: &std::path::Path) -> Result<Sweep, Failure> {
    Sweep::open(spec).map_err(|e| usage(format!("{e:#}")))
}

/// `ftauv sweep`.
pub fn sweep(a: &SweepArgs) -> Result<(), Failure> {
    let sw = open(&a.spec)?;
    if let Some(i) = a.draw {
        if i >= sw.spec.draws {
            return Err(usage(format!("--draw {i}: the sweep has draws 0 to {}", sw.spec.draws - 1)));
        }
        print!("{}", sw.scenario(i).to_toml());
        return Ok(());
    }
    if a.threads == Some(0) {
        return Err(usage("--threads must be at least 1"));
    }
    let out = a.out.clone().unwrap_or_else(|| {
        let name = match a.shard {
            None => format!("sweep-{}", sw.spec.name),
            Some(Shard { k, n }) => format!("sweep-{}-shard-{k}-of-{n}", sw.spec.name),
        };
        PathBuf::from("results").join(name)
    });
    let log_draws: std::collections::BTreeSet<usize> = a.log_draws.iter().copied().collect();
    if log_draws.len() > MAX_LOG_DRAWS {
        return Err(usage(format!("--log-draws names {} draws; at most {MAX_LOG_DRAWS}", log_draws.len())));
    }
    let shard_ids = sw.ids(a.shard);
    if let Some(i) = log_draws.iter().find(|i| shard_ids.binary_search(i).is_err()) {
        return Err(usage(match a.shard {
            None => format!("--log-draws {i}: the sweep has draws 0 to {}", sw.spec.draws - 1),
            Some(Shard { k, n }) => format!("--log-draws {i}: draw {i} is not in shard {k}/{n}"),
        }));
    }
    let json = sw.sweep_json(a.shard);
    let runs_path = out.join("runs.csv");
    let ids = shard_ids;
    // a resume is checked before the directory is touched: a refused one changes nothing
    let mut kept = None;
    if a.resume {
        let old = std::fs::read(out.join("sweep.json")).unwrap_or_default();
        if !old.is_empty() && old != json.as_bytes() {
            return Err(usage(format!(
                "--resume: {} holds a different sweep (its sweep.json differs: another spec, shard, model or ftauv build); run it without --resume into another --out",
                out.display()
            )));
        }
        if let Ok(bytes) = std::fs::read(&runs_path) {
            let k = sweep::kept_prefix(&sw, &ids, &bytes)
                .map_err(|e| usage(format!("--resume: {}: {e}; run it without --resume", runs_path.display())))?;
            kept = Some(k);
        }
    }
    let keep: &[&str] = if a.resume { &["runs.csv", "sweep.json", "logs/"] } else { &[] };
    let dir = OutDir::open_keeping(&out, keep).map_err(super::output_failure)?;
    let mut from = 0;
    match kept {
        Some((n, len)) => {
            let f = std::fs::OpenOptions::new().write(true).open(&runs_path).map_err(|e| Failure::Runtime(e.into()))?;
            f.set_len(len as u64).map_err(|e| Failure::Runtime(e.into()))?;
            from = n;
        }
        None if !a.resume => {
            let _ = std::fs::remove_file(&runs_path);
        }
        None => {}
    }
    dir.put_bytes("sweep.json", json.as_bytes()).map_err(Failure::Runtime)?;
    let mut file = dir.append("runs.csv").map_err(Failure::Runtime)?;
    if from == 0 && std::fs::metadata(&runs_path).map_or(0, |m| m.len()) == 0 {
        std::io::Write::write_all(&mut file, &sw.header()).map_err(|e| Failure::Runtime(e.into()))?;
    }
    let total = ids.len() * sw.spec.schemes.len();
    eprintln!(
        "sweep `{}`: {} draws x {} schemes{} on the {} plant ({} rows{})",
        sw.spec.name,
        ids.len(),
        sw.spec.schemes.len(),
        a.shard.map_or(String::new(), |s| format!(" (shard {}/{})", s.k, s.n)),
        sw.plant.name(),
        total,
        if from > 0 { format!(", {from} kept from the interrupted sweep") } else { String::new() }
    );
    let grace = crate::output::signals::Grace::register();
    let t0 = Instant::now();
    let write_log = |draw: usize,
                     spec: &crate::experiment::RunSpec,
                     r: &Result<crate::experiment::Outcome, crate::experiment::ExperimentError>| {
        let sub = std::path::Path::new("logs").join(format!("draw-{draw}")).join(spec.scheme.name());
        match r {
            Ok(o) => crate::report::write_run(o, &dir, &sub),
            Err(e) => {
                let log = match e {
                    crate::experiment::ExperimentError::Run { log, .. } => log.as_deref(),
                    _ => None,
                };
                let details = crate::report::write_failed_run(spec, log, &dir, &sub)?;
                dir.put_failure(&sub, &format!("{:#}", anyhow!("{e}")), details)
            }
        }
    };
    let logs = sweep::Logs { draws: log_draws, write: &write_log };
    let ended = {
        let mut bar = Progress::new(total as u64, from as u64);
        let logs = (!logs.draws.is_empty()).then_some(&logs);
        let mut work = |stop: &AtomicBool| sweep::run(&sw, &ids, from, &mut file, stop, logs, |n| bar.set(n as u64));
        let r = match a.threads {
            Some(n) => rayon::ThreadPoolBuilder::new()
                .num_threads(n)
                .build()
                .map_err(|e| Failure::Runtime(e.into()))?
                .install(|| work(grace.stop_flag())),
            None => work(grace.stop_flag()),
        };
        bar.finish();
        r.map_err(|e| Failure::Runtime(anyhow!("writing {}: {e}", runs_path.display())))?
    };
    let elapsed = t0.elapsed().as_secs_f64();
    // a signal during the last block stops here too; after this point one is handled at once
    let ended = if grace.leave() && ended == Ended::Complete { Ended::Stopped(total) } else { ended };
    if let Ended::Stopped(n) = ended {
        eprintln!(
            "stopped: {n} of {total} rows are in {}; run the same command with --resume to complete it",
            runs_path.display()
        );
        grace.drained();
        // the signal handler records the interruption and exits; nothing else is written
        loop {
            std::thread::park();
        }
    }
    let ran = total - from;
    if ran > 0 {
        eprintln!("{ran} runs in {elapsed:.1} s ({:.0} runs/min)", ran as f64 / elapsed.max(1e-9) * 60.0);
    } else {
        eprintln!("every row was already there: nothing to run");
    }
    if a.shard.is_none() {
        let f = std::fs::File::open(&runs_path).map_err(|e| Failure::Runtime(e.into()))?;
        finalize(&sw, &dir, std::io::BufReader::new(f))?;
    }
    dir.finish().map_err(Failure::Runtime)?;
    println!(
        "wrote {}/runs.csv{}, sweep.json, manifest.json",
        out.display(),
        if a.shard.is_none() { ", aggregate.json, report.md, settle_ecdf/tail_error_box/failure_driver .svg/.png" } else { "" }
    );
    Ok(())
}

/// `aggregate.json`, `report.md` and the figures from `runs.csv`; a summary on stdout.
fn finalize(sw: &Sweep, dir: &OutDir, runs: impl std::io::BufRead) -> Result<(), Failure> {
    let schemes: Vec<String> = sw.schemes().map(String::from).collect();
    let table = sweep::aggregate::Table::read(runs, &schemes).map_err(|e| Failure::Runtime(anyhow!(e)))?;
    let agg = sweep::aggregate::aggregate(
        &table,
        &sw.spec.name,
        &sw.config_sha256,
        sw.spec.seed,
        sw.spec.bootstrap(),
        sw.spec.claims(),
    );
    let footer =
        format!("ftauv {} (git {}), sweep config {}.", env!("CARGO_PKG_VERSION"), crate::provenance::GIT, sw.config_sha256);
    crate::report::sweep_report::write(dir, &agg, &table, sw.base.duration_s, &footer).map_err(Failure::Runtime)?;
    for s in &agg.schemes {
        let p50 = s.metrics.iter().find(|(k, _)| k == "tail20_mean.e_r").and_then(|(_, p)| p.p50);
        println!(
            "{:<26} settles in {:5.1} % of {} draws, {} failed, median tail e_r {}",
            s.scheme,
            100.0 * s.settled.share,
            s.runs,
            s.failed,
            p50.map_or("-".into(), |v| format!("{v:.2e} m"))
        );
    }
    for c in &agg.claims {
        let (lo, hi) = c.holds.interval.unwrap_or((f64::NAN, f64::NAN));
        println!("{}: holds in {:.1} % of draws [{:.1}, {:.1}]", c.claim, 100.0 * c.holds.share, 100.0 * lo, 100.0 * hi);
    }
    Ok(())
}

/// `ftauv merge`.
pub fn merge(a: &MergeArgs) -> Result<(), Failure> {
    let sw = open(&a.spec)?;
    let mut shards = vec![];
    for d in &a.shards {
        crate::output::verify(d).map_err(|e| usage(format!("shard {}: {e:#}", d.display())))?;
        let json = std::fs::read_to_string(d.join("sweep.json"))
            .map_err(|e| usage(format!("shard {}: sweep.json: {e}", d.display())))?;
        let shard: Option<Shard> = serde_json::from_str::<serde_json::Value>(&json)
            .ok()
            .and_then(|v| serde_json::from_value(v.get("shard")?.clone()).ok());
        let Some(shard) = shard else {
            return Err(usage(format!("{} is not a shard of a sweep (its sweep.json names no shard)", d.display())));
        };
        if json != sw.sweep_json(Some(shard)) {
            return Err(usage(format!(
                "shard {} ({}/{}) is not of this sweep: its sweep.json differs from the spec's (another spec, model or ftauv build)",
                d.display(),
                shard.k,
                shard.n
            )));
        }
        let rows = std::fs::read(d.join("runs.csv")).map_err(|e| usage(format!("shard {}: runs.csv: {e}", d.display())))?;
        shards.push((shard, rows));
    }
    let merged = sweep::merge_rows(&sw, &shards).map_err(usage)?;
    let dir = OutDir::open(&a.out).map_err(super::output_failure)?;
    dir.put_bytes("sweep.json", sw.sweep_json(None).as_bytes()).map_err(Failure::Runtime)?;
    dir.put_bytes("runs.csv", &merged).map_err(Failure::Runtime)?;
    finalize(&sw, &dir, &merged[..])?;
    dir.finish().map_err(Failure::Runtime)?;
    println!("merged {} shards into {}", shards.len(), a.out.display());
    Ok(())
}

/// Progress: an indicatif bar on a terminal; otherwise a plain line every 10 s.
struct Progress {
    bar: Option<indicatif::ProgressBar>,
    total: u64,
    start: u64,
    t0: Instant,
    last: Instant,
}

impl Progress {
    fn new(total: u64, start: u64) -> Self {
        let bar = std::io::stderr().is_terminal().then(|| {
            let b = indicatif::ProgressBar::new(total);
            b.set_style(
                indicatif::ProgressStyle::with_template("{bar:40} {pos}/{len} runs, {per_sec}, ETA {eta}")
                    .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
            );
            b.set_position(start);
            b
        });
        Progress { bar, total, start, t0: Instant::now(), last: Instant::now() }
    }

    fn set(&mut self, n: u64) {
        if let Some(b) = &self.bar {
            b.set_position(n);
            return;
        }
        if self.last.elapsed().as_secs_f64() >= 10.0 || n == self.total {
            self.last = Instant::now();
            let dt = self.t0.elapsed().as_secs_f64();
            let rate = (n - self.start) as f64 / dt.max(1e-9);
            let eta = (self.total - n) as f64 / rate.max(1e-9);
            eprintln!(
                "sweep: {n}/{} runs ({:.0} %), {:.1} runs/s, ETA {:.0} s",
                self.total,
                100.0 * n as f64 / self.total.max(1) as f64,
                rate,
                eta
            );
        }
    }

    fn finish(&self) {
        if let Some(b) = &self.bar {
            b.finish();
        }
    }
}
