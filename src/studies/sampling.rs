//! The schemes in a digital controller: every scheme at control rates from 50 Hz to 10 kHz with
//! the explicit and the implicit discretisation ([`crate::gnc::control::discrete`]), and in continuous
//! time at plant steps from 0.5 ms to 20 ms (`ftauv sampling`).
//!
//! Each run is reduced to a [`Row`] (tracking, saturation, roughness) as soon as it ends, so a
//! study of a hundred 100 s runs holds no logs. Every row is judged against the same scheme's
//! reference run, continuous control at `dt = 1 ms` (`REFERENCE_DT`): it **degrades** when it
//! fails, settles to 5 cm later than 1.5 times the reference (plus 1 s) or not at all where the
//! reference does, has a tail mean `||e_r||` more than 1.5 times the reference's (plus 1 mm),
//! a tail total variation of the force more than 10 times the reference's, or a commanded force
//! beyond its limit at more than twice the reference's share of samples plus 5 points (the
//! command turning bang-bang while the applied force stays smooth) ([`Verdict`]). For each scheme and discretisation the report states the lowest
//! rate from which every higher rate is sound, and the largest sound `dt`.

use rayon::prelude::*;
use serde::Serialize;

use crate::gnc::control::Discretization;
use crate::sim::experiment::{self, ExperimentError, PlantSetup, RunSpec};
use crate::sim::scenario::{ControlTiming, Scenario};
use crate::sim::registry::SchemeName;
use crate::studies::study::Reduced;

/// Control rates of the study (Hz).
pub(crate) const RATES_HZ: [f64; 6] = [50.0, 100.0, 200.0, 500.0, 1000.0, 10000.0];
/// Plant steps of the continuous-time sweep (s).
pub(crate) const DTS_S: [f64; 6] = [5e-4, 1e-3, 2e-3, 5e-3, 1e-2, 2e-2];
/// The plant step of the reference run and of the sampled runs up to 1 kHz (s); 10 kHz runs use
/// 0.1 ms, the largest step that divides their period.
pub(crate) const REFERENCE_DT: f64 = 1e-3;

/// How one run's control was timed.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Variant {
    /// Plant step (s).
    pub dt_s: f64,
    /// `None`: continuous; else the control rate (Hz).
    pub rate_hz: Option<f64>,
    /// The discretisation of a sampled run.
    pub discretization: Option<Discretization>,
}

impl Variant {
    /// The scenario's timing.
    pub fn timing(&self) -> ControlTiming {
        match (self.rate_hz, self.discretization) {
            (Some(rate_hz), d) => ControlTiming::Sampled { rate_hz, discretization: d.unwrap_or_default() },
            (None, _) => ControlTiming::Continuous,
        }
    }

    /// A short label: `continuous dt=1ms`, `100 Hz implicit`.
    pub fn label(&self) -> String {
        match (self.rate_hz, self.discretization) {
            (Some(r), d) => format!("{} Hz {}", crate::io::input::num(r), d.unwrap_or_default().name()),
            (None, _) => format!("continuous dt={} ms", crate::io::input::num(self.dt_s * 1e3)),
        }
    }
}

/// Every variant of the study: the sampled rates with both discretisations, then the
/// continuous steps (which include the reference).
pub fn variants() -> Vec<Variant> {
    let mut v = vec![];
    for d in [Discretization::Explicit, Discretization::Implicit] {
        for r in RATES_HZ {
            let dt = if r > 1.0 / REFERENCE_DT { 1.0 / r } else { REFERENCE_DT };
            v.push(Variant { dt_s: dt, rate_hz: Some(r), discretization: Some(d) });
        }
    }
    for dt in DTS_S {
        v.push(Variant { dt_s: dt, rate_hz: None, discretization: None });
    }
    v
}

/// One run, reduced.
#[derive(Clone, Debug, Serialize)]
pub struct Row {
    /// Scheme.
    pub scheme: SchemeName,
    /// Its timing.
    pub variant: Variant,
    /// Its numbers.
    #[serde(flatten)]
    pub run: Reduced,
    /// Against the scheme's reference run.
    pub verdict: Verdict,
}

/// A row held against its scheme's reference run.
#[derive(Clone, Debug, Default, Serialize)]
pub struct Verdict {
    /// Whether it degrades.
    pub degraded: bool,
    /// Why, if it does.
    pub reasons: Vec<String>,
}

/// The limits of [`Verdict`]: settle-time and tail-error ratio (with slacks of 1 s and
/// [`ERROR_SLACK_M`]), and TV ratio.
pub const ERROR_RATIO: f64 = 1.5;
/// Absolute slack on the tail error (m).
pub const ERROR_SLACK_M: f64 = 1e-3;
/// Tail TV ratio.
pub const TV_RATIO: f64 = 10.0;

/// Judge `row` against `reference` (the same scheme, continuous, `dt = 1 ms`).
pub(crate) fn judge(row: &Reduced, reference: &Reduced) -> Verdict {
    let mut reasons = vec![];
    if let Some(f) = &row.failure {
        reasons.push(format!("failed: {f}"));
    } else {
        match (row.settle_005_s, reference.settle_005_s) {
            (None, Some(_)) => reasons.push("does not settle to 5 cm".into()),
            (Some(t), Some(t0)) if t > ERROR_RATIO * t0 + 1.0 => {
                reasons.push(format!("settles to 5 cm at {t:.2} s > {ERROR_RATIO} x {t0:.2} s + 1 s"))
            }
            _ => {}
        }
        if let (Some(e), Some(e0)) = (row.tail_e_r_m, reference.tail_e_r_m)
            && e > ERROR_RATIO * e0 + ERROR_SLACK_M
        {
            reasons.push(format!("tail error {e:.2e} m > {ERROR_RATIO} x {e0:.2e} m + {ERROR_SLACK_M} m"));
        }
        if let (Some(f), Some(f0)) = (row.saturated_force, reference.saturated_force)
            && f > 2.0 * f0 + 0.05
        {
            reasons.push(format!("force saturated at {:.1} % of samples > 2 x {:.1} % + 5 %", 100.0 * f, 100.0 * f0));
        }
        if let (Some(r), Some(r0)) = (&row.roughness, &reference.roughness)
            && r.force.tv_per_s_tail > TV_RATIO * r0.force.tv_per_s_tail
        {
            reasons.push(format!("force TV {:.2e} N/s > {TV_RATIO} x {:.2e} N/s", r.force.tv_per_s_tail, r0.force.tv_per_s_tail));
        }
    }
    Verdict { degraded: !reasons.is_empty(), reasons }
}

/// Run every scheme in every variant of `base` on `plant` (in parallel), reduce and judge.
pub fn run(plant: &PlantSetup, schemes: &[SchemeName], base: &Scenario) -> Result<Vec<Row>, ExperimentError> {
    let variants = variants();
    let specs: Vec<(SchemeName, Variant, RunSpec)> = schemes
        .iter()
        .flat_map(|s| variants.iter().map(move |v| (s, *v)))
        .map(|(s, v)| {
            let mut sc = base.clone();
            sc.dt_s = v.dt_s;
            sc.control = v.timing();
            sc.name = format!("{} {}", base.name, v.label());
            RunSpec::new(plant.clone(), s, sc).map(|spec| (s.clone(), v, spec))
        })
        .collect::<Result<_, _>>()?;
    let mut rows: Vec<Row> = specs
        .into_par_iter()
        .map(|(scheme, variant, spec)| Row {
            scheme,
            variant,
            run: Reduced::of(experiment::run_metrics(&spec)),
            verdict: Verdict::default(),
        })
        .collect();
    let reference = |s: &SchemeName, rows: &[Row]| {
        rows.iter()
            .find(|r| &r.scheme == s && r.variant.rate_hz.is_none() && r.variant.dt_s == REFERENCE_DT)
            .map(|r| r.run.clone())
    };
    for i in 0..rows.len() {
        if let Some(r0) = reference(&rows[i].scheme, &rows) {
            rows[i].verdict = judge(&rows[i].run, &r0);
        }
    }
    Ok(rows)
}

/// Where a scheme stops being sound: per discretisation the lowest rate from which every higher
/// rate is sound (`None`: not even at 10 kHz), and the largest continuous-time step up to which
/// every smaller one is.
#[derive(Clone, Debug, Serialize)]
pub struct Threshold {
    /// Scheme.
    pub scheme: SchemeName,
    /// Lowest sound rate with the explicit discretisation (Hz).
    pub explicit_min_rate_hz: Option<f64>,
    /// Lowest sound rate with the implicit discretisation (Hz).
    pub implicit_min_rate_hz: Option<f64>,
    /// Largest sound plant step in continuous time (s).
    pub continuous_max_dt_s: Option<f64>,
}

/// The thresholds of each scheme in `rows`.
pub fn thresholds(rows: &[Row], schemes: &[SchemeName]) -> Vec<Threshold> {
    let min_rate = |s: &SchemeName, d: Discretization| {
        let mut sound = None;
        for r in RATES_HZ.iter().rev() {
            let ok = rows.iter().any(|x| {
                &x.scheme == s && x.variant.rate_hz == Some(*r) && x.variant.discretization == Some(d) && !x.verdict.degraded
            });
            if !ok {
                break;
            }
            sound = Some(*r);
        }
        sound
    };
    let max_dt = |s: &SchemeName| {
        let mut sound = None;
        for dt in DTS_S {
            let ok =
                rows.iter().any(|x| &x.scheme == s && x.variant.rate_hz.is_none() && x.variant.dt_s == dt && !x.verdict.degraded);
            if !ok {
                break;
            }
            sound = Some(dt);
        }
        sound
    };
    schemes
        .iter()
        .map(|s| Threshold {
            scheme: s.clone(),
            explicit_min_rate_hz: min_rate(s, Discretization::Explicit),
            implicit_min_rate_hz: min_rate(s, Discretization::Implicit),
            continuous_max_dt_s: max_dt(s),
        })
        .collect()
}
