//! The report of `ftauv noise` ([`crate::studies::noise`]): `report.md`, `noise.csv` (one row per run),
//! `noise.json` (with provenance) and `noise.png`/`.svg` (tracking, observer error, roughness and
//! saturation against the sensor noise scale).

use crate::outputs::error::WriteError;
use std::fmt::Write as _;
use std::path::Path;

use serde::Serialize;

use crate::outputs::report::figures::{Panel, panels};
use crate::outputs::report::style::{Line, scheme_colour};
use crate::outputs::report::table::{opt, sci as e};
use crate::studies::noise::NoiseRow;
use crate::io::output::OutDir;
use crate::io::provenance::Provenance;
use crate::sim::registry::SchemeName;

/// Everything the study measured (`noise.json`).
#[derive(Serialize)]
pub struct NoiseReport<'a> {
    /// Plant name.
    pub plant: &'a str,
    /// The base scenario's name.
    pub scenario: &'a str,
    /// The sensors at scale 1 (`[sensors]` of the realistic set).
    pub sensors: crate::gnc::sensors::SensorsConfig,
    /// One row per run.
    pub rows: &'a [NoiseRow],
    /// What produced it.
    pub provenance: &'a Provenance,
}

fn scale(x: Option<f64>) -> String {
    x.map_or("ideal".into(), |v| format!("x{}", crate::io::input::num(v)))
}

/// `report.md`.
pub fn markdown(r: &NoiseReport<'_>) -> String {
    let mut s = String::new();
    let _ = writeln!(s, "# What the sensors do to each scheme: `{}` on the {} plant\n", r.scenario, r.plant);
    let _ = writeln!(
        s,
        "Each scheme with ideal sensors and with the `realistic` sensors of `src/sensors/` (a 1 Hz USBL fix 0.5 s late, depth at 20 Hz, AHRS at 50 Hz, gyro at 100 Hz, DVL at 8 Hz; the schemes see the held readings) at noise scales 0 (rates, holds and latencies only), 0.1, 0.3, 1 and 3. `ft-state` reads the DVL; `ft-state-differentiated` differentiates the position (a 1 s dirty derivative); the output-feedback schemes see no velocity. Tail: the last 20 s; e_r and r~ against the true position.\n"
    );
    let _ = writeln!(
        s,
        "| scheme | sensors | settle e_r<0.05 (s) | tail mean e_r (m) | tail mean r~ (m) | tail mean v~ (m/s) | saturated force | tail TV force (N/s) | tail TV moment (N m/s) | tail sign changes force / moment |"
    );
    let _ = writeln!(s, "|---|---|---|---|---|---|---|---|---|---|");
    for row in r.rows {
        let g = row.run.roughness;
        let _ = writeln!(
            s,
            "| {} | {} | {} | {} | {} | {} | {} | {} | {} | {} |",
            row.scheme.name(),
            scale(row.scale),
            opt(row.run.settle_005_s, 2),
            e(row.run.tail_e_r_m),
            e(row.run.tail_r_tilde_m),
            e(row.run.tail_v_tilde_m_s),
            row.run.saturated_force.map_or("-".into(), |x| format!("{:.1} %", 100.0 * x)),
            e(g.map(|g| g.force.tv_per_s_tail)),
            e(g.map(|g| g.moment.tv_per_s_tail)),
            g.map_or("-".into(), |g| format!(
                "{:.1} % / {:.1} %",
                100.0 * g.force.sign_change_share_tail,
                100.0 * g.moment.sign_change_share_tail
            )),
        );
        if let Some(f) = &row.run.failure {
            let _ = writeln!(s, "| | failed: {f} | | | | | | | | |");
        }
    }
    let _ = writeln!(s, "\nFigures: `noise.png` / `noise.svg`. Every number above is in `noise.json` and `noise.csv`.");
    let _ = writeln!(s, "\n{}", r.provenance.footer());
    s
}

/// `noise.csv`.
pub fn csv(rows: &[NoiseRow]) -> Result<Vec<u8>, WriteError> {
    let mut w = csv::Writer::from_writer(vec![]);
    w.write_record([
        "scheme",
        "sensors",
        "noise_scale",
        "failure",
        "settle_e_r<0.05_s",
        "tail_mean_e_r_m",
        "tail_mean_r_tilde_m",
        "tail_mean_v_tilde_m_s",
        "saturated_force",
        "tv_force_per_s_tail",
        "tv_moment_per_s_tail",
        "sign_changes_force_tail",
        "sign_changes_moment_tail",
        "max_step_force_tail_n",
    ])?;
    let o = |x: Option<f64>| x.map_or(String::new(), |v| format!("{v:e}"));
    for r in rows {
        let g = r.run.roughness;
        w.write_record([
            r.scheme.name().to_string(),
            if r.scale.is_some() { "realistic".into() } else { "ideal".into() },
            o(r.scale),
            r.run.failure.clone().unwrap_or_default(),
            o(r.run.settle_005_s),
            o(r.run.tail_e_r_m),
            o(r.run.tail_r_tilde_m),
            o(r.run.tail_v_tilde_m_s),
            o(r.run.saturated_force),
            o(g.map(|g| g.force.tv_per_s_tail)),
            o(g.map(|g| g.moment.tv_per_s_tail)),
            o(g.map(|g| g.force.sign_change_share_tail)),
            o(g.map(|g| g.moment.sign_change_share_tail)),
            o(g.map(|g| g.force.max_step_tail)),
        ])?;
    }
    w.into_inner().map_err(WriteError::table)
}

/// Write `report.md`, `noise.csv`, `noise.json` and the figures into `dir`.
pub fn write(dir: &OutDir, r: &NoiseReport<'_>, schemes: &[SchemeName]) -> Result<(), WriteError> {
    // x: the noise scale, with scale 0 drawn at 0.03 on the log axis (and said so)
    let x = |k: f64| if k == 0.0 { 0.03 } else { k };
    let lines = |f: &dyn Fn(&NoiseRow) -> Option<f64>| -> Vec<Line> {
        schemes
            .iter()
            .map(|s| {
                let pts: Vec<(f64, f64)> =
                    r.rows.iter().filter(|w| &w.scheme == s).filter_map(|w| Some((x(w.scale?), f(w)?))).collect();
                Line::new(s.name(), scheme_colour(s.name()), pts).with_markers()
            })
            .collect()
    };
    let panel = |title: &str, ylabel: &str, log_y: bool, f: &dyn Fn(&NoiseRow) -> Option<f64>| Panel {
        title: title.into(),
        x_range: None,
        tight_x: false,
        xlabel: "sensor noise scale (x realistic; 0 drawn at 0.03)".into(),
        ylabel: ylabel.into(),
        log_x: true,
        log_y,
        lines: lines(f),
    };
    let figs = [
        panel("tail mean ‖e_r‖", "m", true, &|w| w.run.tail_e_r_m),
        panel("tail mean ‖r̃‖ (observer)", "m", true, &|w| w.run.tail_r_tilde_m),
        panel("tail TV of the applied force", "N/s", true, &|w| w.run.roughness.map(|g| g.force.tv_per_s_tail)),
        panel("saturated force", "% of samples", false, &|w| w.run.saturated_force.map(|v| 100.0 * v)),
    ];
    let title = format!("{}, {} plant: realistic sensors", r.scenario, r.plant);
    for ext in ["png", "svg"] {
        dir.put(Path::new(&format!("noise.{ext}")), |p| panels(p, &title, &figs, 3, (700, 380)))?;
    }
    dir.put_bytes("noise.csv", &csv(r.rows)?)?;
    dir.put_bytes("noise.json", (serde_json::to_string_pretty(r)? + "\n").as_bytes())?;
    Ok(dir.put_bytes("report.md", markdown(r).as_bytes())?)
}
