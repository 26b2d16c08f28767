//! The `paper` report's section on thrusters and currents: the finite-time output-feedback
//! scheme, backstepping and the PID on the paper's feasible case (1000 N / 200 N m) with the
//! paper's wrench at the CG, on the vehicle's thrusters ([`crate::gnc::actuation`]), and on the
//! thrusters in a current ([`crate::model::current`]): tracking, thrust per thruster and energy
//! (`report.md`, `thrusters/thrusters.json`), and a figure of the thrust over time.

use crate::sim::scheme_name::builtin;
use std::fmt::Write;
use std::path::Path;

use serde::Serialize;

use super::figures::{Panel, panels};
use super::style::{Dash, Line, component, other_colour};
use crate::sim::metrics::thruster_usage::ThrusterUsage;
use crate::sim::experiment::Outcome;

/// The cases of the section: label, what it is.
pub const CASES: [(&str, &str); 3] = [
    ("wrench-1000N", "the paper's wrench at the CG, clipped per axis (1000 N / 200 N m)"),
    ("thrusters", "the same limits, then allocated to the eight thrusters (first-order, 0.15 s)"),
    ("thrusters-current", "the thrusters in a 0.5 m/s current (slowly varying)"),
];

/// One run of the section, as `thrusters.json` keeps it.
#[derive(Clone, Debug, Serialize)]
pub struct Row {
    /// Case label.
    pub case: String,
    /// Scheme.
    pub scheme: String,
    /// Settle time of `||e_r|| < 0.05 m` (s).
    pub settle_005_s: Option<f64>,
    /// Tail mean `||e_r||` (m).
    pub tail_e_r_m: f64,
    /// Tail mean `||e_eps||`.
    pub tail_e_eps: f64,
    /// Share of samples with the force command clipped by the limits.
    pub saturated_force: f64,
    /// The thrusters' use (none in the wrench case).
    pub thrusters: Option<ThrusterUsage>,
}

impl Row {
    fn of(case: &str, o: &Outcome) -> Self {
        let m = &o.metrics;
        Row {
            case: case.into(),
            scheme: o.spec.scheme.name().into(),
            settle_005_s: m.settle_s.e_r_005,
            tail_e_r_m: m.tail20_mean.e_r,
            tail_e_eps: m.tail20_mean.e_eps,
            saturated_force: m.saturated_fraction.force,
            thrusters: m.thrusters.clone(),
        }
    }
}

/// The rows of `outcomes` (case-major, as `labels` gives the case of each).
pub fn rows(labels: &[&str], outcomes: &[Outcome]) -> Vec<Row> {
    outcomes
        .iter()
        .map(|o| {
            let label = labels.iter().find(|l| o.spec.scenario.name == scenario_name(l)).copied().unwrap_or("?");
            Row::of(label, o)
        })
        .collect()
}

/// The scenario name of a case (what the runs' scenarios are called).
pub fn scenario_name(label: &str) -> String {
    format!("thrusters-study-{label}")
}

fn t(x: Option<f64>) -> String {
    x.map_or("not settled".into(), |v| format!("{v:.2}"))
}

/// The markdown section.
pub fn markdown(plant: &str, model: &str, rows: &[Row]) -> String {
    let mut s = String::new();
    let _ = writeln!(s, "## On thrusters, and in a current\n");
    let _ = writeln!(
        s,
        "The paper applies its wrench at the CG. Here the same feasible case runs on the vehicle's thrusters, read from `{model}` \
         (eight thrusters; `src/actuation/`, allocation by bounded least squares with attitude first, first-order thrust response), \
         on the {plant} plant, without and with a current:\n"
    );
    for (label, what) in CASES {
        let _ = writeln!(s, "- `{label}`: {what};");
    }
    let _ = writeln!(
        s,
        "\n| case | scheme | settle 0.05 m (s) | tail mean e_r (m) | tail mean e_eps | energy (kJ) | mean power (W) | peak thrust (N) | set-point at a limit, most | out of reach |"
    );
    let _ = writeln!(s, "|---|---|---|---|---|---|---|---|---|---|");
    for r in rows {
        let (energy, power, peak, at_limit, reach) = match &r.thrusters {
            None => ("-".into(), "-".into(), "-".into(), "-".into(), "-".into()),
            Some(u) => {
                let busiest = u.thrusters.iter().max_by(|a, b| a.at_limit_share.total_cmp(&b.at_limit_share));
                (
                    format!("{:.1}", u.energy_j / 1e3),
                    format!("{:.0}", u.mean_power_w),
                    format!("{:.0}", u.thrusters.iter().map(|t| t.peak_n).fold(0.0, f64::max)),
                    busiest
                        .filter(|b| b.at_limit_share > 0.0)
                        .map_or("none".into(), |b| format!("{:.1} % ({})", 100.0 * b.at_limit_share, b.name)),
                    format!("{:.1} %", 100.0 * u.unreachable_share),
                )
            }
        };
        let _ = writeln!(
            s,
            "| {} | {} | {} | {:.2e} | {:.2e} | {energy} | {power} | {peak} | {at_limit} | {reach} |",
            r.case,
            r.scheme,
            t(r.settle_005_s),
            r.tail_e_r_m,
            r.tail_e_eps
        );
    }
    // per thruster, for the finite-time scheme
    for r in rows.iter().filter(|r| r.scheme == builtin::FT_OUTPUT && r.thrusters.is_some()) {
        let u = r.thrusters.as_ref().expect("filtered");
        let _ = writeln!(s, "\nPer thruster, `ft-output`, `{}`:\n", r.case);
        let _ = writeln!(s, "| thruster | peak (N) | mean abs (N) | at a limit | energy (kJ) |");
        let _ = writeln!(s, "|---|---|---|---|---|");
        for th in &u.thrusters {
            let _ = writeln!(
                s,
                "| {} | {:.1} | {:.1} | {:.2} % | {:.1} |",
                th.name,
                th.peak_n,
                th.mean_abs_n,
                100.0 * th.at_limit_share,
                th.energy_j / 1e3
            );
        }
    }
    let _ = writeln!(
        s,
        "\nThe thrust over time: `thrusters/thruster_forces.png` (and `.svg`). Every number above is in `thrusters/thrusters.json`; \
         each run's files (with every thruster's set-point and thrust in `timeseries.csv`) under `thrusters/<case>/<scheme>/`.\n"
    );
    s
}

/// The thrust (solid) and set-point (dashed) of every thruster of `o` over time, horizontals and
/// verticals apart (the first half of the layout and the second), over the whole run and the
/// first 10 s, with the limits dashed.
pub fn figure(path: &Path, title: &str, o: &Outcome) -> Result<(), crate::outputs::error::WriteError> {
    let tl = o.log.thrusters.as_ref().ok_or_else(|| crate::outputs::error::WriteError::Missing("the run has no thrusters".into()))?;
    let n = tl.n();
    let times: Vec<f64> = o.log.records.iter().map(|r| r.t).collect();
    let every = (times.len() / 2000).max(1);
    let panel = |range: std::ops::Range<usize>, zoom: Option<f64>, what: &str| {
        let t_max = zoom.unwrap_or(f64::INFINITY);
        let mut lines = vec![];
        for i in range.clone() {
            let pick = |f: &dyn Fn(usize) -> f64| -> Vec<(f64, f64)> {
                (0..times.len()).filter(|k| k % every == 0 && times[*k] <= t_max).map(|k| (times[k], f(k))).collect()
            };
            // a colour per thruster: its thrust solid, its set-point a lighter dotted line
            let c = other_colour(i);
            lines.push(Line::new(format!("{} thrust", tl.names[i]), c, pick(&|k| tl.thrust_at(k)[i])));
            lines.push(
                Line::new(format!("{} set-point", tl.names[i]), component(c, 2).0, pick(&|k| tl.set_at(k)[i]))
                    .dashed(Dash::Dotted),
            );
        }
        let [lo, hi] = tl.limits[range.start];
        let t_end = times.last().copied().unwrap_or(0.0).min(t_max);
        lines.push(Line::limit(format!("limits {lo} N, {hi} N"), hi, 0.0, t_end));
        lines.push(Line::limit("", lo, 0.0, t_end));
        Panel {
            x_range: zoom.map(|z| (0.0, z.min(t_end))),
            tight_x: true,
            title: match zoom {
                Some(z) => format!("{what}, first {z} s"),
                None => format!("{what}, whole run"),
            },
            xlabel: "t (s)".into(),
            ylabel: "thrust (N)".into(),
            log_x: false,
            log_y: false,
            lines,
        }
    };
    let half = n / 2;
    let figs = [
        panel(0..half, None, &format!("thrusters 1-{half}")),
        panel(half..n, None, &format!("thrusters {}-{n}", half + 1)),
        panel(0..half, Some(10.0), &format!("thrusters 1-{half}")),
        panel(half..n, Some(10.0), &format!("thrusters {}-{n}", half + 1)),
    ];
    panels(path, title, &figs, 2, (700, 380))
}
