//! The report of `ftauv sampling` ([`crate::studies::sampling`]): `report.md`, `sampling.csv` (one row per
//! run), `sampling.json` (everything, with provenance) and the figures `rates.png`/`.svg`
//! (roughness and tracking against the control rate) and `steps.png`/`.svg` (continuous time
//! against the plant step).

use crate::outputs::error::WriteError;
use std::fmt::Write as _;
use std::path::Path;

use serde::Serialize;

use crate::outputs::report::figures::{Panel, panels};
use crate::outputs::report::style::{Dash, Line, scheme_colour};
use crate::outputs::report::table::{opt, sci as e};
use crate::gnc::control::Discretization;
use crate::io::output::OutDir;
use crate::io::provenance::Provenance;
use crate::studies::sampling::{self, Row, Threshold};
use crate::sim::registry::SchemeName;

/// Everything the study measured (`sampling.json`).
#[derive(Serialize)]
pub struct SamplingReport<'a> {
    /// Plant name.
    pub plant: &'a str,
    /// The base scenario's name.
    pub scenario: &'a str,
    /// The degradation limits.
    pub limits: serde_json::Value,
    /// One row per run.
    pub rows: &'a [Row],
    /// Per scheme, where it stops being sound.
    pub thresholds: &'a [Threshold],
    /// What produced it.
    pub provenance: &'a Provenance,
}

fn rate(x: Option<f64>) -> String {
    x.map_or("none (not even at 10 kHz)".into(), |v| format!("{} Hz", crate::io::input::num(v)))
}

/// `report.md`.
pub fn markdown(r: &SamplingReport<'_>) -> String {
    let mut s = String::new();
    let _ = writeln!(s, "# The schemes in a digital controller: `{}` on the {} plant\n", r.scenario, r.plant);
    let _ = writeln!(
        s,
        "Every scheme at control rates of 50 Hz to 10 kHz (zero-order hold; plant step 1 ms, 0.1 ms at 10 kHz) with the `explicit` discretisation (the continuous law evaluated at each sample) and the `implicit` one (backward Euler of the finite-time feedback, `src/control/discrete.rs`; the other laws have one discretisation, so their two rows agree), and in continuous time (the control at every RK4 stage) at plant steps of 0.5 ms to 20 ms.\n"
    );
    let _ = writeln!(
        s,
        "A run **degrades**, against the same scheme's continuous-time run at dt = 1 ms, when it fails, settles to 5 cm later than {0} x that run plus 1 s (or not at all where it does), has a tail mean e_r above {0} x that run's plus {1} m, a tail force TV above {2} x that run's, or a commanded force beyond its limit at more than 2 x that run's share of samples plus 5 %. Roughness: `src/roughness.rs` (TV: total variation per second summed over the axes; sign changes: share of control samples at which some axis reverses sign). Tail: the last 20 s.\n",
        sampling::ERROR_RATIO,
        sampling::ERROR_SLACK_M,
        sampling::TV_RATIO
    );
    let _ = writeln!(s, "## Where each scheme degrades\n");
    let _ = writeln!(s, "| scheme | explicit: sound down to | implicit: sound down to | continuous: sound up to dt |");
    let _ = writeln!(s, "|---|---|---|---|");
    for th in r.thresholds {
        let _ = writeln!(
            s,
            "| {} | {} | {} | {} |",
            th.scheme.name(),
            rate(th.explicit_min_rate_hz),
            rate(th.implicit_min_rate_hz),
            th.continuous_max_dt_s.map_or("none (not even 0.5 ms)".into(), |d| format!("{} ms", crate::io::input::num(d * 1e3)))
        );
    }
    let _ =
        writeln!(s, "\n(\"Sound down to X Hz\": X and every higher rate of the study are sound; below X the scheme degrades.)\n");
    let _ = writeln!(s, "## Every run\n");
    let _ = writeln!(
        s,
        "| scheme | control | settle e_r<0.05 (s) | settle e_r<0.01 (s) | tail mean e_r (m) | saturated force | tail TV force (N/s) | tail TV moment (N m/s) | tail sign changes force | tail largest force step (N) | verdict |"
    );
    let _ = writeln!(s, "|---|---|---|---|---|---|---|---|---|---|---|");
    for row in r.rows {
        let rough = row.run.roughness.unwrap_or_default();
        let _ = writeln!(
            s,
            "| {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} |",
            row.scheme.name(),
            row.variant.label(),
            opt(row.run.settle_005_s, 2),
            opt(row.run.settle_001_s, 2),
            e(row.run.tail_e_r_m),
            row.run.saturated_force.map_or("-".into(), |x| format!("{:.1} %", 100.0 * x)),
            e(row.run.roughness.map(|r| r.force.tv_per_s_tail)),
            e(row.run.roughness.map(|r| r.moment.tv_per_s_tail)),
            row.run.roughness.map_or("-".into(), |_| format!("{:.1} %", 100.0 * rough.force.sign_change_share_tail)),
            e(row.run.roughness.map(|r| r.force.max_step_tail)),
            if row.verdict.degraded { format!("degrades: {}", row.verdict.reasons.join("; ")) } else { "sound".into() }
        );
    }
    let _ = writeln!(s, "\n## Figures\n");
    let _ = writeln!(
        s,
        "- `rates.png` / `rates.svg`: tail force TV, tail mean e_r and saturated share against the control rate (solid: implicit, dashed: explicit)"
    );
    let _ = writeln!(s, "- `steps.png` / `steps.svg`: the same in continuous time against the plant step");
    let _ = writeln!(s, "\n{} Every number above is in `sampling.json` and `sampling.csv`.", r.provenance.footer());
    s
}

/// `sampling.csv`: one row per run.
pub fn csv(rows: &[Row]) -> Result<Vec<u8>, WriteError> {
    let mut w = csv::Writer::from_writer(vec![]);
    w.write_record([
        "scheme",
        "control",
        "rate_hz",
        "discretization",
        "dt_s",
        "failure",
        "settle_e_r<0.05_s",
        "settle_e_r<0.01_s",
        "tail_mean_e_r_m",
        "saturated_force",
        "tv_force_per_s",
        "tv_force_per_s_tail",
        "tv_moment_per_s",
        "tv_moment_per_s_tail",
        "sign_changes_force",
        "sign_changes_force_tail",
        "sign_changes_moment_tail",
        "max_step_force_n",
        "max_step_force_tail_n",
        "max_step_moment_tail_nm",
        "degraded",
    ])?;
    let o = |x: Option<f64>| x.map_or(String::new(), |v| format!("{v:e}"));
    for r in rows {
        let g = r.run.roughness;
        w.write_record([
            r.scheme.name().to_string(),
            if r.variant.rate_hz.is_some() { "sampled".into() } else { "continuous".into() },
            o(r.variant.rate_hz),
            r.variant.discretization.map_or(String::new(), |d| d.name().into()),
            format!("{:e}", r.variant.dt_s),
            r.run.failure.clone().unwrap_or_default(),
            o(r.run.settle_005_s),
            o(r.run.settle_001_s),
            o(r.run.tail_e_r_m),
            o(r.run.saturated_force),
            o(g.map(|g| g.force.tv_per_s)),
            o(g.map(|g| g.force.tv_per_s_tail)),
            o(g.map(|g| g.moment.tv_per_s)),
            o(g.map(|g| g.moment.tv_per_s_tail)),
            o(g.map(|g| g.force.sign_change_share)),
            o(g.map(|g| g.force.sign_change_share_tail)),
            o(g.map(|g| g.moment.sign_change_share_tail)),
            o(g.map(|g| g.force.max_step)),
            o(g.map(|g| g.force.max_step_tail)),
            o(g.map(|g| g.moment.max_step_tail)),
            r.verdict.degraded.to_string(),
        ])?;
    }
    w.into_inner().map_err(WriteError::table)
}

fn lines(rows: &[Row], schemes: &[SchemeName], sampled: bool, value: impl Fn(&Row) -> Option<f64>) -> Vec<Line> {
    let mut out = vec![];
    for s in schemes {
        let discs: &[Option<Discretization>] =
            if sampled { &[Some(Discretization::Implicit), Some(Discretization::Explicit)] } else { &[None] };
        for &d in discs {
            let pts: Vec<(f64, f64)> = rows
                .iter()
                .filter(|r| &r.scheme == s && r.variant.rate_hz.is_some() == sampled && r.variant.discretization == d)
                .filter_map(|r| {
                    value(r).map(|v| (if sampled { r.variant.rate_hz.unwrap_or(0.0) } else { r.variant.dt_s * 1e3 }, v))
                })
                .collect();
            let name = match d {
                Some(d) => format!("{} {}", s.name(), d.name()),
                None => s.name().to_string(),
            };
            // the scheme's colour; the explicit discretisation dashed
            let dash = if d == Some(Discretization::Explicit) { Dash::Dashed } else { Dash::Solid };
            out.push(Line::new(name, scheme_colour(s.name()), pts).dashed(dash).with_markers());
        }
    }
    out
}

/// Write `report.md`, `sampling.csv`, `sampling.json` and the figures into `dir`.
pub fn write(dir: &OutDir, r: &SamplingReport<'_>, schemes: &[SchemeName]) -> Result<(), WriteError> {
    let tv = |x: &Row| x.run.roughness.map(|g| g.force.tv_per_s_tail);
    let err = |x: &Row| x.run.tail_e_r_m;
    let sat = |x: &Row| x.run.saturated_force.map(|v| 100.0 * v);
    let panel = |sampled: bool, title: &str, ylabel: &str, log_y: bool, f: &dyn Fn(&Row) -> Option<f64>| Panel {
        title: title.into(),
        x_range: None,
        tight_x: false,
        xlabel: if sampled { "control rate (Hz)".into() } else { "plant step dt (ms)".into() },
        ylabel: ylabel.into(),
        log_x: true,
        log_y,
        lines: lines(r.rows, schemes, sampled, f),
    };
    for (name, sampled, what) in
        [("rates", true, "against the control rate"), ("steps", false, "in continuous time against the plant step")]
    {
        let figs = [
            panel(sampled, "tail TV of the applied force", "N/s", true, &tv),
            panel(sampled, "tail mean ||e_r||", "m", true, &err),
            panel(sampled, "saturated force", "% of samples", false, &sat),
        ];
        let title = format!("{}, {} plant: {what}", r.scenario, r.plant);
        for ext in ["png", "svg"] {
            dir.put(Path::new(&format!("{name}.{ext}")), |p| panels(p, &title, &figs, 2, (700, 380)))?;
        }
    }
    dir.put_bytes("sampling.csv", &csv(r.rows)?)?;
    dir.put_bytes("sampling.json", (serde_json::to_string_pretty(r)? + "\n").as_bytes())?;
    Ok(dir.put_bytes("report.md", markdown(r).as_bytes())?)
}
