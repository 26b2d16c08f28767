//! `ftauv sweep --spec FILE.toml --out DIR [--shard k/N] [--resume] [--threads N]`: a Monte
//! Carlo sweep ([`ftauv::studies::sweep`]); `ftauv sweep --spec FILE.toml --draw I`: print draw `I`'s
//! complete scenario (to re-run it with `ftauv run --scenario`); `ftauv merge --spec FILE.toml
//! --out DIR SHARD_DIR...`: the shards' outputs merged into what the unsharded sweep writes.
//!
//! Exit codes as everywhere ([`super`]): 2 for a bad spec, a bad shard set or a resume of a
//! different sweep; 130 when interrupted (the finished rows are kept; `--resume` completes it).
//! Runs that fail (diverge) are rows with their failure, not errors.

use std::io::IsTerminal;
use std::path::PathBuf;
use std::time::Instant;

use anyhow::anyhow;
use clap::Args;

use super::shared::Failure;
use ftauv::studies::sweep::job::{Job, JobError, MAX_SHARDS, Opened, Resumed};
use ftauv::studies::sweep::{self, Ended, Shard, Sweep};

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
    /// Complete an interrupted sweep in `--out`: its finished rows are kept once verified (each
    /// this spec's draw, complete, continuing runs.digest's chain; a sample run again), the rest
    /// run. A directory holding this sweep complete is left as it is.
    #[arg(long)]
    pub resume: bool,
    /// With `--resume`: how many of the kept rows to run again, at random, and compare to the
    /// byte (default 2; 0 trusts runs.digest alone; at most 1000000).
    #[arg(long, value_name = "N")]
    pub recheck: Option<usize>,
    /// Worker threads (default: one per core; at most 4 per core). The output does not depend
    /// on it.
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
    /// How many rows of each shard to run again, at random, and compare to the byte (default 2;
    /// 0 trusts each shard's runs.digest alone; at most 1000000).
    #[arg(long, value_name = "N", default_value_t = sweep::job::DEFAULT_RECHECK)]
    pub recheck: usize,
}


fn usage(e: impl std::fmt::Display) -> Failure {
    Failure::Usage(anyhow!("{e}"))
}

fn open(spec: &std::path::Path) -> Result<Sweep, Failure> {
    Sweep::open(spec).map_err(|e| usage(format!("{e:#}")))
}

/// `ftauv sweep`.
pub fn sweep(a: &SweepArgs) -> Result<(), Failure> {
    if let Some(i) = a.draw {
        // what would be ignored: nothing runs and nothing is written
        let ignored: Vec<&str> = [
            (a.out.is_some(), "--out"),
            (a.shard.is_some(), "--shard"),
            (a.resume, "--resume"),
            (a.recheck.is_some(), "--recheck"),
            (a.threads.is_some(), "--threads"),
            (!a.log_draws.is_empty(), "--log-draws"),
        ]
        .into_iter()
        .filter_map(|(given, flag)| given.then_some(flag))
        .collect();
        if !ignored.is_empty() {
            return Err(usage(format!(
                "--draw {i} prints one draw's scenario and runs nothing: {} would be ignored",
                ignored.join(", ")
            )));
        }
        let sw = open(&a.spec)?;
        if i >= sw.spec.draws {
            return Err(usage(format!("--draw {i}: the sweep has draws 0 to {}", sw.spec.draws - 1)));
        }
        ftauv::out!("{}", sw.scenario(i).to_toml());
        return Ok(());
    }
    if a.recheck.is_some() && !a.resume {
        return Err(usage("--recheck applies to --resume (the rows it keeps): it would be ignored without it"));
    }
    if let Some(n) = a.threads {
        sweep::job::check_threads(n).map_err(job_failure)?;
    }
    if let Some(n) = a.recheck {
        sweep::job::check_recheck(n).map_err(job_failure)?;
    }
    if let Some(s) = a.shard
        && s.n > MAX_SHARDS
    {
        return Err(usage(format!("--shard {}/{}: at most {MAX_SHARDS} parts", s.k, s.n)));
    }
    let sw = open(&a.spec)?;
    let out = a.out.clone().unwrap_or_else(|| {
        let name = match a.shard {
            None => format!("sweep-{}", sw.spec.name),
            Some(Shard { k, n }) => format!("sweep-{}-shard-{k}-of-{n}", sw.spec.name),
        };
        PathBuf::from("results").join(name)
    });
    let opts = sweep::job::Options {
        shard: a.shard,
        resume: a.resume,
        log_draws: a.log_draws.iter().copied().collect(),
        recheck: a.recheck.unwrap_or(sweep::job::DEFAULT_RECHECK),
    };
    let runs_path = out.join("runs.csv");
    let mut job = match Job::open(&sw, &out, opts).map_err(job_failure)? {
        Opened::Ready(job) => job,
        Opened::Complete => {
            ftauv::errln!(
                "--resume: {} holds this sweep, complete (its manifest.json verified): nothing to run, nothing written",
                out.display()
            );
            return Ok(());
        }
    };
    match job.resumed() {
        Resumed::Nothing(why) => ftauv::errln!("--resume: {why}"),
        Resumed::Kept { rows, rechecked } => ftauv::errln!(
            "--resume: {rows} rows verified (this spec's draws, complete, runs.digest's chain){}",
            if rechecked.is_empty() {
                String::new()
            } else {
                format!(
                    "; {} of them run again and equal: rows {}",
                    rechecked.len(),
                    rechecked.iter().map(|u| (u + 1).to_string()).collect::<Vec<_>>().join(", ")
                )
            }
        ),
        Resumed::No => {}
    }
    let (total, from) = (job.total(), job.kept());
    ftauv::errln!(
        "sweep `{}`: {} draws x {} schemes{} on the {} plant ({} rows{})",
        sw.spec.name,
        job.draws(),
        sw.spec.schemes.len(),
        a.shard.map_or(String::new(), |s| format!(" (shard {}/{})", s.k, s.n)),
        sw.plant.name(),
        total,
        if from > 0 { format!(", {from} kept from the interrupted sweep") } else { String::new() }
    );
    let grace = ftauv::io::output::signals::Grace::register();
    let t0 = Instant::now();
    let ended = {
        let mut bar = Progress::new(total as u64, from as u64);
        let r = job.run(a.threads, grace.stop_flag(), |n| bar.set(n as u64));
        bar.finish();
        r.map_err(job_failure)?
    };
    let elapsed = t0.elapsed().as_secs_f64();
    // a signal during the last block stops here too; after this point one is handled at once
    let ended = if grace.leave() && ended == Ended::Complete { Ended::Stopped(total) } else { ended };
    if let Ended::Stopped(n) = ended {
        ftauv::errln!(
            "stopped: {n} of {total} rows are in {}; run the same command with --resume to complete it",
            runs_path.display()
        );
        let _dir = job.into_dir();
        grace.drained();
        // the signal handler records the interruption and exits; nothing else is written
        loop {
            std::thread::park();
        }
    }
    let ran = total - from;
    if ran > 0 {
        ftauv::errln!("{ran} runs in {elapsed:.1} s ({:.0} runs/min)", ran as f64 / elapsed.max(1e-9) * 60.0);
    } else {
        ftauv::errln!("every row was already there: nothing to run");
    }
    if let Some(agg) = job.finish().map_err(job_failure)? {
        print_summary(&agg);
    }
    ftauv::outln!(
        "wrote {}/runs.csv{}, sweep.json, manifest.json",
        out.display(),
        if a.shard.is_none() { ", aggregate.json, report.md, settle_ecdf/tail_error_box/failure_driver .svg/.png" } else { "" }
    );
    Ok(())
}

fn job_failure(e: JobError) -> Failure {
    match e {
        JobError::Usage(m) => usage(m),
        JobError::Output(e) => super::shared::output_failure(e),
        JobError::Write(e) => Failure::Runtime(e.into()),
        JobError::Io(e) => Failure::Runtime(anyhow::anyhow!(e)),
    }
}

/// The aggregates' summary on stdout.
fn print_summary(agg: &sweep::aggregate::Aggregate) {
    for s in &agg.schemes {
        let p50 = s.metrics.iter().find(|(k, _)| k == "tail20_mean.e_r").and_then(|(_, p)| p.p50);
        ftauv::outln!(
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
        ftauv::outln!("{}: holds in {:.1} % of draws [{:.1}, {:.1}]", c.claim, 100.0 * c.holds.share, 100.0 * lo, 100.0 * hi);
    }
}

/// `ftauv merge`.
pub fn merge(a: &MergeArgs) -> Result<(), Failure> {
    if a.shards.len() > MAX_SHARDS {
        return Err(usage(format!("{} shard directories: at most {MAX_SHARDS}", a.shards.len())));
    }
    sweep::job::check_recheck(a.recheck).map_err(job_failure)?;
    for d in &a.shards {
        if ftauv::io::output::nested(&a.out, d) {
            return Err(usage(format!(
                "--out {} and the shard {} are the same directory or one holds the other: the merge would clear its own input; choose another --out",
                a.out.display(),
                d.display()
            )));
        }
    }
    let sw = open(&a.spec)?;
    let mut parts = vec![];
    for d in &a.shards {
        let bad = |e: String| usage(format!("shard {}: {e}", d.display()));
        ftauv::io::output::verify(d).map_err(|e| bad(format!("{e:#}")))?;
        // every file read was checked by the manifest's verification: regular files of its size
        let read = |name: &str| std::fs::read(d.join(name)).map_err(|e| bad(format!("{name}: {e}")));
        let json = String::from_utf8(read("sweep.json")?).map_err(|_| bad("sweep.json is not UTF-8".into()))?;
        let shard = sweep::job::check_shard(&sw, &json).map_err(|e| usage(format!("{}: {e}", d.display())))?;
        let runs = read("runs.csv")?;
        let digest = match d.join(sweep::digest::FILE).symlink_metadata() {
            Ok(m) if m.is_file() => Some(read(sweep::digest::FILE)?),
            Ok(_) => return Err(bad(format!("{} is not a regular file", sweep::digest::FILE))),
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => None,
            Err(e) => return Err(bad(format!("{}: {e}", sweep::digest::FILE))),
        };
        parts.push(sweep::job::Part { shard, runs, digest: Some(digest) });
    }
    let (agg, rechecked) = sweep::job::merge(&sw, &a.out, &parts, a.recheck).map_err(job_failure)?;
    print_summary(&agg);
    ftauv::outln!(
        "merged {} shards into {} (every row verified; {rechecked} rows run again and equal)",
        parts.len(),
        a.out.display()
    );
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
            ftauv::errln!(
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
