//! Summary metrics of a run, computed from the [`Log`] alone.
//!
//! - settle time of a norm for a threshold: the earliest time after which the norm stays below the
//!   threshold until the end of the run (`None` if it is above it at the end);
//! - tail statistics: mean and maximum of each norm over the last `tail_s` seconds;
//! - peak commanded/applied force and moment: `max_t max_i |tau_i|` (body axes);
//! - saturated fraction: share of samples where the commanded force (moment) exceeded its limit;
//! - the final `e_eta` (which equilibrium `e_q = [+-1, 0]` the attitude went to);
//! - the roughness of the applied control ([`crate::roughness`]).

use serde::Serialize;

use crate::control::Saturation;
use crate::log::{Log, Sample};
use crate::roughness::Roughness;

/// Settle times (s) for the thresholds; `None` = never settled.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SettleTimes {
    /// `||e_r|| < 0.05 m`.
    #[serde(rename = "e_r<0.05")]
    pub e_r_005: Option<f64>,
    /// `||e_r|| < 0.01 m`.
    #[serde(rename = "e_r<0.01")]
    pub e_r_001: Option<f64>,
    /// `||r~|| < 0.01 m`.
    #[serde(rename = "r_tilde<0.01")]
    pub r_tilde_001: Option<f64>,
    /// `||v~|| < 0.01 m/s`.
    #[serde(rename = "v_tilde<0.01")]
    pub v_tilde_001: Option<f64>,
}

/// Tail statistic of each error norm.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct TailStats {
    /// `||e_r||` (m).
    pub e_r: f64,
    /// `||e_v||` (m/s).
    pub e_v: f64,
    /// `||e_eps||`.
    pub e_eps: f64,
    /// `||e_omega||` (rad/s).
    pub e_omega: f64,
    /// `||r~||` (m); `None` without observer.
    pub r_tilde: Option<f64>,
    /// `||v~||` (m/s); `None` without observer.
    pub v_tilde: Option<f64>,
}

/// Peak force and moment components.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Peak {
    /// `max_t max_i |tau1_i|` (N).
    #[serde(rename = "force_N")]
    pub force_n: f64,
    /// `max_t max_i |tau2_i|` (N m).
    #[serde(rename = "moment_Nm")]
    pub moment_nm: f64,
}

/// Share of samples with the limit active.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SaturatedFraction {
    /// Force.
    pub force: f64,
    /// Moment.
    pub moment: f64,
}

/// All metrics of one run.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Metrics {
    /// Settle times.
    pub settle_s: SettleTimes,
    /// Mean over the tail.
    pub tail20_mean: TailStats,
    /// Maximum over the tail.
    pub tail20_max: TailStats,
    /// Peak commanded.
    pub peak_commanded: Peak,
    /// Peak applied.
    pub peak_applied: Peak,
    /// Saturation share.
    pub saturated_fraction: SaturatedFraction,
    /// `e_eta` at the end.
    pub final_e_eta: f64,
    /// How rough the applied control is ([`crate::roughness`]).
    pub roughness: Roughness,
    /// What the thrusters did (runs with thrusters only).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub thrusters: Option<crate::actuation::usage::ThrusterUsage>,
}

/// Length of the tail window (s).
pub const TAIL_S: f64 = 20.0;

/// The error norms of one sample: `||e_r||, ||e_v||, ||e_eps||, ||e_omega||, ||r~||, ||v~||`
/// (observer errors NaN without observer).
fn norms(s: &Sample) -> [f64; 6] {
    let (rt, vt) = (s.r_tilde().map_or(f64::NAN, |v| v.norm()), s.v_tilde().map_or(f64::NAN, |v| v.norm()));
    [s.e_r.norm(), s.e_v.norm(), s.e_q.eps.norm(), s.e_w.norm(), rt, vt]
}

/// The earliest time after which `values` stays below `threshold` to the end; `None` if it is
/// not below it at the end (NaN counts as not below). `t` and `values` have equal length.
pub fn settle_time(t: &[f64], values: impl DoubleEndedIterator<Item = f64> + ExactSizeIterator, threshold: f64) -> Option<f64> {
    let n = values.len();
    let last_bad = values.rev().position(|v| !(v < threshold)).map(|i| n - 1 - i);
    match last_bad {
        None => t.first().copied(),
        Some(i) if i + 1 < n => Some(t[i + 1]),
        Some(_) => None,
    }
}

fn tail_start(t: &[f64], tail_s: f64) -> usize {
    let Some(&end) = t.last() else { return 0 };
    t.partition_point(|&x| x < end - tail_s - 1e-9)
}

fn stats(rows: &[[f64; 6]], has_est: bool, reduce: fn(&mut dyn Iterator<Item = f64>) -> f64) -> TailStats {
    let col = |j: usize| reduce(&mut rows.iter().map(|r| r[j]));
    TailStats {
        e_r: col(0),
        e_v: col(1),
        e_eps: col(2),
        e_omega: col(3),
        r_tilde: has_est.then(|| col(4)),
        v_tilde: has_est.then(|| col(5)),
    }
}

fn mean(it: &mut dyn Iterator<Item = f64>) -> f64 {
    let (mut s, mut n) = (0.0, 0usize);
    for v in it {
        s += v;
        n += 1;
    }
    if n == 0 { f64::NAN } else { s / n as f64 }
}

fn max(it: &mut dyn Iterator<Item = f64>) -> f64 {
    it.fold(f64::NEG_INFINITY, f64::max)
}

impl Metrics {
    /// Compute from a log, the limits that were in force, and the number of plant steps per
    /// control sample (1 for continuous control; the roughness is read at the control instants).
    pub fn from_log(log: &Log, saturation: &Saturation, control_every: usize) -> Self {
        let n = log.len();
        let (mut t, mut rows) = (Vec::with_capacity(n), Vec::with_capacity(n));
        let (mut sat_f, mut sat_m) = (0usize, 0usize);
        let (mut pc, mut pa) = (Peak { force_n: 0.0, moment_nm: 0.0 }, Peak { force_n: 0.0, moment_nm: 0.0 });
        for x in log.samples() {
            t.push(x.t);
            rows.push(norms(&x));
            let (f, m) = saturation.is_active(&x.tau_cmd);
            sat_f += f as usize;
            sat_m += m as usize;
            pc.force_n = pc.force_n.max(x.tau_cmd.force.amax());
            pc.moment_nm = pc.moment_nm.max(x.tau_cmd.moment.amax());
            pa.force_n = pa.force_n.max(x.tau_app.force.amax());
            pa.moment_nm = pa.moment_nm.max(x.tau_app.moment.amax());
        }
        let has_est = log.has_estimates();
        let tail = &rows[tail_start(&t, TAIL_S)..];
        let n = n.max(1) as f64;
        let settle = |j: usize, th: f64| settle_time(&t, rows.iter().map(|r| r[j]), th);
        Metrics {
            settle_s: SettleTimes {
                e_r_005: settle(0, 0.05),
                e_r_001: settle(0, 0.01),
                r_tilde_001: settle(4, 0.01),
                v_tilde_001: settle(5, 0.01),
            },
            tail20_mean: stats(tail, has_est, mean),
            tail20_max: stats(tail, has_est, max),
            peak_commanded: pc,
            peak_applied: pa,
            saturated_fraction: SaturatedFraction { force: sat_f as f64 / n, moment: sat_m as f64 / n },
            final_e_eta: log.last().map_or(f64::NAN, |x| x.e_q.eta),
            roughness: roughness_of(log, control_every),
            thrusters: crate::actuation::usage::ThrusterUsage::of(log, saturation),
        }
    }
}

/// The roughness of the applied wrench at the control instants: every `every`-th record and the
/// final one.
fn roughness_of(log: &Log, every: usize) -> Roughness {
    let every = every.max(1);
    let last = log.records.len().saturating_sub(1);
    Roughness::of(log.records.iter().enumerate().filter(|(k, _)| k % every == 0 || *k == last).map(|(_, r)| (r.t, r.tau_app)))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn settle_time_definition() {
        let t = [0.0, 1.0, 2.0, 3.0, 4.0];
        assert_eq!(settle_time(&t, [1.0, 0.5, 0.01, 0.2, 0.01].into_iter(), 0.1), Some(4.0));
        assert_eq!(settle_time(&t, [1.0, 0.05, 0.01, 0.02, 0.01].into_iter(), 0.1), Some(1.0));
        assert_eq!(settle_time(&t, [0.0; 5].into_iter(), 0.1), Some(0.0));
        assert_eq!(settle_time(&t, [0.0, 0.0, 0.0, 0.0, 1.0].into_iter(), 0.1), None);
        assert_eq!(settle_time(&t, [0.0, 0.0, f64::NAN, 0.0, 0.0].into_iter(), 0.1), Some(3.0));
    }
}
