//! A sweep's report: `report.md` (the tables of [`crate::studies::sweep::aggregate`]) and three figures,
//! each as SVG and PNG:
//! - `settle_ecdf`: the empirical distribution of the settle time per scheme (share of draws
//!   settled by time `t`; a curve that ends below 1 is the share that never settles);
//! - `tail_error_box`: the tail error per scheme on a log axis: box from the 25th to the 75th
//!   percentile, the median, whiskers to the 5th and 95th (failed runs left out, counted);
//! - `failure_driver`: the tail error against the drawn quantity that goes most strongly with
//!   failing to settle (or, when every run settles, with the tail error), for the scheme that
//!   fails most, settled and unsettled draws marked apart.

use crate::outputs::error::WriteError;
use std::fmt::Write as _;
use std::path::Path;

use plotters::prelude::*;

use crate::outputs::report::figures::fitting;
use crate::outputs::report::figures::{ensure_font, plot_err, render};
use crate::outputs::report::fine;
use crate::outputs::report::style::{Line, REFERENCE, scheme_colour};
use crate::io::output::OutDir;
use crate::studies::sweep::aggregate::{Aggregate, KEY_METRICS, Percentiles, Share, Table};

fn pct(s: &Share) -> String {
    match s.interval {
        Some((lo, hi)) => format!("{:.1} % [{:.1}, {:.1}]", 100.0 * s.share, 100.0 * lo, 100.0 * hi),
        None => "-".into(),
    }
}

fn g(x: Option<f64>) -> String {
    x.map_or("not settled".into(), |v| format!("{v:.3e}"))
}

/// `report.md`.
pub fn markdown(a: &Aggregate, footer: &str) -> String {
    let mut s = String::new();
    let _ = writeln!(s, "# Sweep `{}`: {} draws\n", a.sweep, a.draws);
    let _ = writeln!(s, "Every scheme ran on the same draws (paired). Definitions: {}.\n", a.definitions);
    if !a.claims.is_empty() {
        let _ = writeln!(s, "## The paper's claims\n\n| claim | holds in | of draws |\n|---|---|---|");
        for c in &a.claims {
            let _ = writeln!(s, "| {} | {} | {} |", c.claim, pct(&c.holds), c.holds.n);
        }
        s.push('\n');
    }
    let _ = writeln!(s, "## Per scheme\n\n| scheme | runs | failed | settle (0.05 m) |\n|---|---|---|---|");
    for sc in &a.schemes {
        let _ = writeln!(s, "| {} | {} | {} | {} |", sc.scheme, sc.runs, sc.failed, pct(&sc.settled));
    }
    let _ = writeln!(
        s,
        "\nPercentiles 5 / 50 / 95 (n = values that exist):\n\n| scheme | metric | n | p5 | p50 | p95 |\n|---|---|---|---|---|---|"
    );
    for sc in &a.schemes {
        for (m, p) in &sc.metrics {
            let Percentiles { n, p5, p50, p95 } = p;
            let unit = KEY_METRICS.iter().find(|(k, _)| k == m).map_or("", |(_, u)| u);
            let m = if unit.is_empty() { m.clone() } else { format!("{m} ({unit})") };
            let _ = writeln!(s, "| {} | `{m}` | {n} | {} | {} | {} |", sc.scheme, g(*p5), g(*p50), g(*p95));
        }
    }
    let _ = writeln!(
        s,
        "\n## Paired differences `a - b`\n\nOver the draws where both have the metric; 95 % bootstrap intervals ({} resamples).\n\n| a | b | metric | n | mean [95 %] | median [95 %] | a smaller in |\n|---|---|---|---|---|---|---|",
        a.bootstrap
    );
    let est = |e: &Option<crate::studies::sweep::aggregate::Estimate>| {
        e.as_ref().map_or("-".into(), |e| match e.interval {
            Some((lo, hi)) => format!("{:.3e} [{:.3e}, {:.3e}]", e.value, lo, hi),
            None => format!("{:.3e}", e.value),
        })
    };
    for d in &a.paired {
        let _ = writeln!(
            s,
            "| {} | {} | `{}` | {} | {} | {} | {} |",
            d.a,
            d.b,
            d.metric,
            d.n,
            est(&d.mean),
            est(&d.median),
            pct(&d.a_smaller)
        );
    }
    let _ = writeln!(
        s,
        "\n## What goes with failing\n\nSpearman's rank correlation of each drawn quantity with not settling (1 = did not settle or failed) and with the tail error; the five strongest per scheme.\n\n| scheme | not settled | quantity | rho (not settled) | rho (tail error) |\n|---|---|---|---|---|"
    );
    let r = |x: Option<f64>| x.map_or("-".into(), |v| format!("{v:+.3}"));
    for f in &a.failures {
        for c in f.correlations.iter().take(5) {
            let _ = writeln!(
                s,
                "| {} | {} | `{}` | {} | {} |",
                f.scheme,
                f.not_settled,
                c.quantity,
                r(c.rho_not_settled),
                r(c.rho_tail_error)
            );
        }
    }
    let _ = writeln!(
        s,
        "\nFigures: `settle_ecdf.svg` (settle-time distribution), `tail_error_box.svg` (tail error), `failure_driver.svg` (the strongest quantity against the tail error); PNG beside each. Numbers: `aggregate.json`; every run: `runs.csv`.\n\n{footer}"
    );
    s
}

fn settle_ecdf(path: &Path, a: &Aggregate, t: &Table, horizon: f64, label: &str) -> Result<(), WriteError> {
    let lines: Vec<Line> = t
        .schemes
        .iter()
        .enumerate()
        .map(|(s, name)| {
            let v = crate::studies::sweep::stats::sorted(
                t.runs.iter().map(|r| if r[s].0 { r[s].1[0].unwrap_or(f64::INFINITY) } else { f64::INFINITY }),
            );
            let n = v.len().max(1) as f64;
            let mut pts = vec![(0.0, 0.0)];
            for (k, x) in v.iter().enumerate().filter(|(_, x)| x.is_finite()) {
                pts.push((*x, pts.last().map_or(0.0, |p| p.1)));
                pts.push((*x, (k + 1) as f64 / n));
            }
            pts.push((horizon, pts.last().map_or(0.0, |p| p.1)));
            Line::new(name.as_str(), scheme_colour(name), pts)
        })
        .collect();
    render!(path, (900, 580), |root| {
        root.fill(&WHITE).map_err(plot_err)?;
        let title = format!("settle time (‖e_r‖ < 0.05 m to the end), {} draws: {label}", a.draws);
        let root = root.titled(&title, ("sans-serif", fitting(&root, &title, 18))).map_err(plot_err)?;
        let entries: Vec<&Line> = lines.iter().collect();
        let (strip, rest) = root.split_vertically(fine::legend_height(&root, &entries, 1));
        fine::legend(&strip, &entries, 2.0, 1)?;
        let mut c = ChartBuilder::on(&rest)
            .margin(15)
            .x_label_area_size(45)
            .y_label_area_size(60)
            .build_cartesian_2d(0.0..horizon, 0.0..1.0)
            .map_err(plot_err)?;
        c.configure_mesh()
            .x_desc("settle time (s)")
            .y_desc("share of draws settled")
            .label_style(("sans-serif", 13))
            .draw()
            .map_err(plot_err)?;
        fine::lines_2d(&c, &lines, 2.0);
        Ok(())
    })
}

fn log_range(v: impl Iterator<Item = f64>) -> (f64, f64) {
    let (mut lo, mut hi) = (f64::INFINITY, 0.0f64);
    for x in v.filter(|x| x.is_finite() && *x > 0.0) {
        lo = lo.min(x);
        hi = hi.max(x);
    }
    if !lo.is_finite() {
        return (1e-6, 1.0);
    }
    (lo / 2.0, (hi * 2.0).max(lo * 10.0))
}

fn tail_box(path: &Path, a: &Aggregate, t: &Table, label: &str) -> Result<(), WriteError> {
    let cols: Vec<Vec<f64>> = (0..t.schemes.len())
        .map(|s| crate::studies::sweep::stats::sorted(t.runs.iter().filter(|r| r[s].0).filter_map(|r| r[s].1[2]).filter(|x| *x > 0.0)))
        .collect();
    let (lo, hi) = log_range(cols.iter().flatten().copied());
    let n = t.schemes.len();
    render!(path, (900, 560), |root| {
        root.fill(&WHITE).map_err(plot_err)?;
        let title = format!("tail error (mean ‖e_r‖, last 20 s), {} draws: {label}", a.draws);
        let mut c = ChartBuilder::on(&root)
            .caption(&title, ("sans-serif", fitting(&root, &title, 18)))
            .margin(15)
            .x_label_area_size(45)
            .y_label_area_size(70)
            .build_cartesian_2d(-0.5..(n as f64 - 0.5), (lo..hi).log_scale())
            .map_err(plot_err)?;
        let labels: Vec<String> = t
            .schemes
            .iter()
            .zip(&a.schemes)
            .map(|(s, sc)| if sc.failed > 0 { format!("{s} ({} failed)", sc.failed) } else { s.clone() })
            .collect();
        c.configure_mesh()
            .x_labels(n)
            .x_label_formatter(&|x| {
                let i = x.round();
                if (x - i).abs() < 1e-6 && i >= 0.0 && (i as usize) < n { labels[i as usize].clone() } else { String::new() }
            })
            .disable_x_mesh()
            .y_desc("tail mean ||e_r|| (m)")
            .y_label_formatter(&|v| crate::outputs::report::figures::pow10(*v))
            .label_style(("sans-serif", 13))
            .draw()
            .map_err(plot_err)?;
        for (s, (v, name)) in cols.iter().zip(&t.schemes).enumerate() {
            let q = |p| crate::studies::sweep::stats::percentile(v, p);
            let (Some(p5), Some(p25), Some(p50), Some(p75), Some(p95)) = (q(5.0), q(25.0), q(50.0), q(75.0), q(95.0)) else {
                continue;
            };
            let col = scheme_colour(name);
            let x = s as f64;
            c.draw_series([Rectangle::new([(x - 0.25, p25), (x + 0.25, p75)], col.mix(0.25).filled())]).map_err(plot_err)?;
            c.draw_series([Rectangle::new([(x - 0.25, p25), (x + 0.25, p75)], col.stroke_width(2))]).map_err(plot_err)?;
            c.draw_series([PathElement::new(vec![(x - 0.25, p50), (x + 0.25, p50)], col.stroke_width(3))]).map_err(plot_err)?;
            for (a0, a1) in [(p5, p25), (p75, p95)] {
                c.draw_series([PathElement::new(vec![(x, a0), (x, a1)], col.stroke_width(2))]).map_err(plot_err)?;
            }
            for w in [p5, p95] {
                c.draw_series([PathElement::new(vec![(x - 0.1, w), (x + 0.1, w)], col.stroke_width(2))]).map_err(plot_err)?;
            }
        }
        Ok(())
    })
}

fn failure_driver(path: &Path, a: &Aggregate, t: &Table, label: &str) -> Result<(), WriteError> {
    // the scheme that fails most (the first on a tie), and its strongest quantity
    let Some(f) =
        a.failures.iter().max_by_key(|f| (f.not_settled, std::cmp::Reverse(t.schemes.iter().position(|s| *s == f.scheme))))
    else {
        return Ok(());
    };
    let s = t.schemes.iter().position(|x| *x == f.scheme).unwrap_or(0);
    let Some(top) = f.correlations.first() else {
        // the spec draws nothing: a panel that says so
        return render!(path, (900, 560), |root| {
            root.fill(&WHITE).map_err(plot_err)?;
            root.draw(&Text::new("the sweep draws no quantity to correlate", (250, 270), ("sans-serif", 18))).map_err(plot_err)
        });
    };
    let q = t.drawn.iter().position(|d| *d == top.quantity).unwrap_or(0);
    let pts: Vec<(f64, f64, bool)> = t
        .draws
        .iter()
        .zip(&t.runs)
        .filter(|(_, r)| r[s].0)
        .filter_map(|(d, r)| Some((d.1[q], r[s].1[2]?, r[s].1[0].is_some())))
        .filter(|p| p.0.is_finite() && p.1 > 0.0)
        .collect();
    let (lo, hi) = log_range(pts.iter().map(|p| p.1));
    let (mut x0, mut x1) = pts.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), p| (a.min(p.0), b.max(p.0)));
    if !x0.is_finite() {
        // no run finished: an empty panel
        (x0, x1) = (0.0, 1.0);
    } else if !(x0 < x1) {
        (x0, x1) = (x0 - 1.0, x0 + 1.0);
    }
    let pad = 0.05 * (x1 - x0);
    let rho = if f.not_settled > 0 { top.rho_not_settled } else { top.rho_tail_error };
    render!(path, (900, 560), |root| {
        root.fill(&WHITE).map_err(plot_err)?;
        let title = format!(
            "{}, {label}: tail error against {} (ρ = {}); dots: settles in colour, not settled in black",
            f.scheme,
            top.quantity,
            rho.map_or("-".into(), |r| format!("{r:+.2}"))
        );
        let mut c = ChartBuilder::on(&root)
            .caption(&title, ("sans-serif", fitting(&root, &title, 18)))
            .margin(15)
            .x_label_area_size(45)
            .y_label_area_size(70)
            .build_cartesian_2d((x0 - pad)..(x1 + pad), (lo..hi).log_scale())
            .map_err(plot_err)?;
        c.configure_mesh()
            .x_desc(top.quantity.as_str())
            .y_desc("tail mean ||e_r|| (m)")
            .y_label_formatter(&|v| crate::outputs::report::figures::pow10(*v))
            .label_style(("sans-serif", 13))
            .draw()
            .map_err(plot_err)?;
        // the caption says which is which: no legend over the dots
        for (settled, col) in [(true, scheme_colour(&f.scheme)), (false, REFERENCE)] {
            c.draw_series(pts.iter().filter(|p| p.2 == settled).map(|p| Circle::new((p.0, p.1), 3, col.filled())))
                .map_err(plot_err)?;
        }
        Ok(())
    })
}

/// The interactive plots of a sweep (`report.html`): the distributions over the draws of each
/// scheme's settle time and tail error, and of the drawn quantity that best explains failures
/// against the tail error.
fn plots(a: &Aggregate, t: &Table) -> Vec<crate::outputs::report::html::Plot> {
    let n = t.runs.len();
    let column = |s: usize, m: usize| -> Vec<f64> {
        t.runs.iter().map(|r| if r[s].0 { r[s].1[m].unwrap_or(f64::INFINITY) } else { f64::INFINITY }).collect()
    };
    let plot = |title: &str, xlabel: &str, logx: bool, m: usize| crate::outputs::report::html::Plot {
        section: format!("{} draws", a.draws),
        title: title.to_string(),
        xlabel: xlabel.to_string(),
        ylabel: "share of draws".into(),
        logx,
        logy: false,
        step: true,
        series: t.schemes.iter().enumerate().map(|(s, name)| crate::outputs::report::html::ecdf(name, &column(s, m), n)).collect(),
    };
    vec![
        plot("settle time (‖e_r‖ < 0.05 m to the end): share of draws settled by then", "settle time (s)", false, 0),
        plot("tail error (mean ‖e_r‖, last 20 s): share of draws at most", "tail mean ‖e_r‖ (m)", true, 2),
    ]
}

/// Write `aggregate.json`, `report.md`, `report.html` and the figures into `dir`.
pub fn write(dir: &OutDir, a: &Aggregate, t: &Table, horizon: f64, plant: &str, footer: &str) -> Result<(), WriteError> {
    let label = format!("{}, {plant} plant", a.sweep);
    ensure_font()?;
    for ext in ["svg", "png"] {
        dir.put(format!("settle_ecdf.{ext}"), |p| settle_ecdf(p, a, t, horizon, &label))?;
        dir.put(format!("tail_error_box.{ext}"), |p| tail_box(p, a, t, &label))?;
        dir.put(format!("failure_driver.{ext}"), |p| failure_driver(p, a, t, &label))?;
    }
    dir.put_bytes("aggregate.json", (serde_json::to_string_pretty(a)? + "\n").as_bytes())?;
    let md = markdown(a, footer);
    dir.put_bytes("report.md", md.as_bytes())?;
    let page = crate::outputs::report::html::page(&format!("ftauv sweep: {label}"), &md, &plots(a, t), footer)?;
    Ok(dir.put_bytes("report.html", page.as_bytes())?)
}
