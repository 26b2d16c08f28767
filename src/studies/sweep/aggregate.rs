//! `aggregate.json`: a sweep reduced, from its `runs.csv` alone (so that a merged, a resumed
//! and an uninterrupted sweep give the same bytes), to
//! - per scheme: runs, failures, the share that settles with its Wilson interval, and the
//!   5th/50th/95th percentiles of the key metrics (`KEY_METRICS`);
//! - per pair of schemes, paired by draw: the differences `a - b` of the settle time (draws where
//!   both settle) and of the tail error (draws where both finish), their mean and median with
//!   bootstrap 95 % intervals, and the share of draws where `a` is better;
//! - the paper's two claims, for its scheme against its baseline (`[analysis]`; default
//!   `ft-output` against `backstepping`): "settles sooner" and "smaller tail error", each the
//!   share of draws where it holds with its Wilson interval;
//! - per scheme, the drawn quantities ranked by how strongly they go with failing to settle
//!   (Spearman's rank correlation with the indicator), and with the tail error.
//!
//! Definitions: a run *settles* when `||e_r||` stays below 0.05 m from some time to the end of
//! the run ([`crate::sim::metrics::settle_time`]); a run that failed (diverged) neither settles nor
//! has a tail error, and ranks last in both; a settle time that is never reached counts as `+inf`
//! in percentiles (a percentile that falls on one is written `null`, "not settled").

use serde::Serialize;

use super::stats::{self, bootstrap, percentile, sorted, spearman, wilson};

/// The metrics summarised per scheme, with their units.
pub(crate) const KEY_METRICS: [(&str, &str); 8] = [
    ("settle_s.e_r<0.05", "s"),
    ("settle_s.e_r<0.01", "s"),
    ("tail20_mean.e_r", "m"),
    ("tail20_mean.e_eps", ""),
    ("tail20_mean.r_tilde", "m"),
    ("peak_commanded.force_N", "N"),
    ("saturated_fraction.force", ""),
    ("roughness.force.tv_per_s_tail", "N/s"),
];

const SETTLE: usize = 0;
const TAIL: usize = 2;

/// What aggregation reads of `runs.csv`.
#[derive(Clone, Debug)]
pub struct Table {
    /// The schemes, in row order.
    pub schemes: Vec<String>,
    /// The drawn quantities' columns (seeds left out).
    pub drawn: Vec<String>,
    /// Per draw (in file order): its id and drawn values.
    pub draws: Vec<(usize, Vec<f64>)>,
    /// Per draw, per scheme: whether it finished, and the key metrics (`None`: empty cell).
    pub runs: Vec<Vec<(bool, [Option<f64>; KEY_METRICS.len()])>>,
}

impl Table {
    /// Read `runs.csv` of a sweep of `schemes`, a line at a time (the file is not held in
    /// memory: only the drawn values and the key metrics, about 0.5 kB a draw).
    pub fn read(runs: impl std::io::BufRead, schemes: &[String]) -> Result<Self, String> {
        let mut lines = runs.split(b'\n');
        let mut next = || -> Result<Option<Vec<u8>>, String> { lines.next().transpose().map_err(|e| format!("runs.csv: {e}")) };
        let header = next()?.and_then(|l| super::rows::cells(&l)).ok_or("runs.csv has no header")?;
        let col = |name: &str| header.iter().position(|c| c == name);
        let status = col("status").ok_or("runs.csv has no status column")?;
        let drawn: Vec<(usize, String)> = header[3..status]
            .iter()
            .enumerate()
            .filter(|(_, c)| !c.ends_with("_seed"))
            .map(|(i, c)| (i + 3, c.clone()))
            .collect();
        let key: Vec<Option<usize>> = KEY_METRICS.iter().map(|(k, _)| col(k)).collect();
        let num = |s: &str| if s.is_empty() { None } else { s.parse::<f64>().ok() };
        let s = schemes.len();
        let (mut draws, mut runs) = (vec![], vec![]);
        let mut n = 0;
        while let Some(line) = next()? {
            if line.is_empty() {
                continue;
            }
            let c = super::rows::cells(&line).ok_or_else(|| format!("runs.csv row {} is not a CSV record", n + 1))?;
            if c.len() != header.len() || c[2] != schemes[n % s] {
                return Err(format!("runs.csv row {} is not the expected scheme {}", n + 1, schemes[n % s]));
            }
            if n % s == 0 {
                let id = c[0].parse().map_err(|_| format!("runs.csv row {}: bad draw id", n + 1))?;
                draws.push((id, drawn.iter().map(|(i, _)| num(&c[*i]).unwrap_or(f64::NAN)).collect()));
                runs.push(vec![]);
            }
            let ok = c[status] == "ok";
            let vals = std::array::from_fn(|j| key[j].and_then(|i| num(&c[i])));
            runs.last_mut().expect("pushed").push((ok, vals));
            n += 1;
        }
        if n % s != 0 {
            return Err(format!("runs.csv ends inside draw {}: {n} rows for {s} schemes", draws.len()));
        }
        Ok(Table { schemes: schemes.to_vec(), drawn: drawn.into_iter().map(|(_, c)| c).collect(), draws, runs })
    }

    /// Metric `j` of scheme `s` in every draw: `+inf` where it does not exist (never settled,
    /// failed), or `None` for the metrics that a run may lack on its own (an observer error
    /// without observer), which are then left out.
    fn column(&self, s: usize, j: usize) -> Vec<f64> {
        self.runs.iter().map(|r| if r[s].0 { r[s].1[j].unwrap_or(f64::INFINITY) } else { f64::INFINITY }).collect()
    }
}

/// 5th, 50th and 95th percentiles and the count of finite values.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Percentiles {
    /// Values that exist (finite).
    pub n: usize,
    /// 5th percentile (`null`: not reached).
    pub p5: Option<f64>,
    /// Median.
    pub p50: Option<f64>,
    /// 95th percentile.
    pub p95: Option<f64>,
}

fn finite(x: Option<f64>) -> Option<f64> {
    x.filter(|v| v.is_finite())
}

impl Percentiles {
    fn of(v: &[f64]) -> Self {
        let s = sorted(v.iter().copied());
        Percentiles {
            n: s.iter().filter(|x| x.is_finite()).count(),
            p5: finite(percentile(&s, 5.0)),
            p50: finite(percentile(&s, 50.0)),
            p95: finite(percentile(&s, 95.0)),
        }
    }
}

/// A share with its 95 % Wilson interval.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Share {
    /// Successes.
    pub k: usize,
    /// Trials.
    pub n: usize,
    /// `k / n`.
    pub share: f64,
    /// Wilson 95 % interval.
    pub interval: Option<(f64, f64)>,
}

impl Share {
    fn of(k: usize, n: usize) -> Self {
        Share { k, n, share: if n == 0 { f64::NAN } else { k as f64 / n as f64 }, interval: wilson(k, n) }
    }
}

/// One scheme's summary.
#[derive(Clone, Debug, Serialize)]
pub struct SchemeSummary {
    /// Scheme.
    pub scheme: String,
    /// Runs.
    pub runs: usize,
    /// Runs that failed (diverged).
    pub failed: usize,
    /// Runs that settle (`||e_r|| < 0.05 m` to the end).
    pub settled: Share,
    /// Percentiles of each key metric, in `KEY_METRICS` order.
    pub metrics: Vec<(String, Percentiles)>,
}

/// A statistic with its bootstrap 95 % interval.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Estimate {
    /// The value.
    pub value: f64,
    /// Bootstrap 95 % percentile interval.
    pub interval: Option<(f64, f64)>,
}

/// `a - b` of one metric over the draws where both have it.
#[derive(Clone, Debug, Serialize)]
pub struct PairedDifference {
    /// Scheme `a`.
    pub a: String,
    /// Scheme `b`.
    pub b: String,
    /// The metric.
    pub metric: String,
    /// Draws where both have it.
    pub n: usize,
    /// Mean of `a - b`.
    pub mean: Option<Estimate>,
    /// Median of `a - b`.
    pub median: Option<Estimate>,
    /// Share of those draws with `a < b`.
    pub a_smaller: Share,
}

/// One of the paper's claims over the draws.
#[derive(Clone, Debug, Serialize)]
pub struct Claim {
    /// What is claimed.
    pub claim: String,
    /// Where it holds.
    pub holds: Share,
}

/// A drawn quantity's rank correlation with an outcome.
#[derive(Clone, Debug, Serialize)]
pub struct Correlation {
    /// The drawn quantity (a `runs.csv` column).
    pub quantity: String,
    /// Spearman's rho with not settling (1 = did not settle or failed).
    pub rho_not_settled: Option<f64>,
    /// Spearman's rho with the tail error (failed runs ranked last).
    pub rho_tail_error: Option<f64>,
}

/// What goes with failing, per scheme.
#[derive(Clone, Debug, Serialize)]
pub struct Failures {
    /// Scheme.
    pub scheme: String,
    /// Draws where it did not settle (or failed).
    pub not_settled: usize,
    /// Every drawn quantity, strongest first (by `|rho_not_settled|` when some draws do not
    /// settle, else by `|rho_tail_error|`).
    pub correlations: Vec<Correlation>,
}

/// `aggregate.json`.
#[derive(Clone, Debug, Serialize)]
pub struct Aggregate {
    /// The sweep's name.
    pub sweep: String,
    /// Its configuration hash (`sweep.json`: the spec, the base scenario, the model, the build).
    pub config_sha256: String,
    /// The ftauv version that aggregated it.
    pub version: &'static str,
    /// Its git commit.
    pub git: &'static str,
    /// Draws.
    pub draws: usize,
    /// Bootstrap resamples.
    pub bootstrap: usize,
    /// Definitions used.
    pub definitions: &'static str,
    /// Per scheme.
    pub schemes: Vec<SchemeSummary>,
    /// Per pair of schemes.
    pub paired: Vec<PairedDifference>,
    /// The paper's claims (when its scheme and baseline are both swept).
    pub claims: Vec<Claim>,
    /// What goes with failing.
    pub failures: Vec<Failures>,
}

/// The definitions, as written into `aggregate.json`.
pub(crate) const DEFINITIONS: &str = "settles: ‖e_r‖ < 0.05 m from some time to the end of the run, for at least the hold (the last 10 s, or 10 % of a shorter run); tail: mean over the last 20 s; a failed run neither settles nor has a tail error; percentiles: linear interpolation (type 7), never-settled as +inf (null when a percentile falls on one); intervals: 95 %, Wilson for shares, bootstrap percentile for means and medians; paired differences a - b over the draws where both have the metric";

fn estimate(d: &[f64], stat: fn(&[f64]) -> f64, b: usize, seed: u64, name: &str) -> Option<Estimate> {
    (!d.is_empty()).then(|| Estimate { value: stat(d), interval: bootstrap(d, stat, b, seed, name) })
}

/// Aggregate `t` (bootstrap with `b` resamples seeded by `seed`); `claims`: the paper's scheme
/// and baseline.
pub fn aggregate(t: &Table, name: &str, config_sha256: &str, seed: u64, b: usize, claims: Option<(String, String)>) -> Aggregate {
    let ns = t.schemes.len();
    let mut schemes = vec![];
    for s in 0..ns {
        let failed = t.runs.iter().filter(|r| !r[s].0).count();
        let settle = t.column(s, SETTLE);
        let metrics = KEY_METRICS
            .iter()
            .enumerate()
            .filter_map(|(j, (k, _))| {
                // a metric a scheme does not have at all (no observer) is left out
                let have = t.runs.iter().any(|r| r[s].0 && r[s].1[j].is_some());
                let v = t.column(s, j);
                (have || j == SETTLE).then(|| (k.to_string(), Percentiles::of(&v)))
            })
            .collect();
        schemes.push(SchemeSummary {
            scheme: t.schemes[s].clone(),
            runs: t.runs.len(),
            failed,
            settled: Share::of(settle.iter().filter(|x| x.is_finite()).count(), settle.len()),
            metrics,
        });
    }
    let mut paired = vec![];
    for a in 0..ns {
        for bb in a + 1..ns {
            for j in [SETTLE, TAIL] {
                let (x, y) = (t.column(a, j), t.column(bb, j));
                let d: Vec<f64> = x.iter().zip(&y).filter(|(p, q)| p.is_finite() && q.is_finite()).map(|(p, q)| p - q).collect();
                let key = format!("{}-{}:{}", t.schemes[a], t.schemes[bb], KEY_METRICS[j].0);
                paired.push(PairedDifference {
                    a: t.schemes[a].clone(),
                    b: t.schemes[bb].clone(),
                    metric: KEY_METRICS[j].0.into(),
                    n: d.len(),
                    mean: estimate(&d, stats::mean, b, seed, &format!("{key}:mean")),
                    median: estimate(&d, stats::median, b, seed, &format!("{key}:median")),
                    a_smaller: Share::of(d.iter().filter(|v| **v < 0.0).count(), d.len()),
                });
            }
        }
    }
    let mut out_claims = vec![];
    if let Some((cs, cb)) = claims {
        let (a, bb) = (t.schemes.iter().position(|x| *x == cs), t.schemes.iter().position(|x| *x == cb));
        if let (Some(a), Some(bb)) = (a, bb) {
            for (j, what) in [
                (SETTLE, "settles (‖e_r‖ < 0.05 m) sooner than"),
                (TAIL, "has a smaller tail error (mean ‖e_r‖, last 20 s) than"),
            ] {
                let (x, y) = (t.column(a, j), t.column(bb, j));
                let k = x.iter().zip(&y).filter(|(p, q)| p < q).count();
                out_claims.push(Claim { claim: format!("{cs} {what} {cb}"), holds: Share::of(k, x.len()) });
            }
        }
    }
    let mut failures = vec![];
    for s in 0..ns {
        let settle = t.column(s, SETTLE);
        let not: Vec<f64> = settle.iter().map(|x| if x.is_finite() { 0.0 } else { 1.0 }).collect();
        let tail = t.column(s, TAIL);
        let k = not.iter().filter(|x| **x > 0.0).count();
        let mut correlations: Vec<Correlation> = t
            .drawn
            .iter()
            .enumerate()
            .map(|(q, name)| {
                let x: Vec<f64> = t.draws.iter().map(|d| d.1[q]).collect();
                Correlation { quantity: name.clone(), rho_not_settled: spearman(&x, &not), rho_tail_error: spearman(&x, &tail) }
            })
            .collect();
        let strength = |c: &Correlation| if k > 0 { c.rho_not_settled } else { c.rho_tail_error }.map_or(0.0, f64::abs);
        correlations.sort_by(|p, q| strength(q).total_cmp(&strength(p)));
        failures.push(Failures { scheme: t.schemes[s].clone(), not_settled: k, correlations });
    }
    Aggregate {
        sweep: name.into(),
        config_sha256: config_sha256.into(),
        version: env!("CARGO_PKG_VERSION"),
        git: crate::io::provenance::GIT,
        draws: t.runs.len(),
        bootstrap: b,
        definitions: DEFINITIONS,
        schemes,
        paired,
        claims: out_claims,
        failures,
    }
}
