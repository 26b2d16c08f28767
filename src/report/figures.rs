//! Figures (plotters, PNG): the 3-D trajectory against the reference, and the error norms over
//! time on a log scale, for one or several runs of the same scenario.
//!
//! Text is drawn with DejaVu Sans, read at run time from Debian's `fonts-dejavu-core`
//! (`/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf`, or the file named by `FTAUV_FONT`).
//! The 3-D plot shows the paper's NED position with height `-z` up.

use std::path::Path;
use std::sync::OnceLock;

use anyhow::{Context, anyhow};
use plotters::coord::Shift;
use plotters::prelude::*;

use crate::log::{Log, Sample};
use crate::reference::Reference;

const FONT_PATHS: [&str; 2] = ["/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf", "/usr/share/fonts/dejavu/DejaVuSans.ttf"];

static FONT: OnceLock<Result<(), String>> = OnceLock::new();

/// Register the font once.
pub fn ensure_font() -> anyhow::Result<()> {
    FONT.get_or_init(|| {
        let candidates: Vec<String> = std::env::var("FTAUV_FONT").ok().into_iter().chain(FONT_PATHS.iter().map(|s| s.to_string())).collect();
        let bytes = candidates.iter().find_map(|p| std::fs::read(p).ok()).ok_or_else(|| {
            format!("figures need the DejaVu Sans font: apt-get install -y fonts-dejavu-core (or set FTAUV_FONT to a .ttf file); looked in {}", candidates.join(", "))
        })?;
        let font: &'static [u8] = Box::leak(bytes.into_boxed_slice());
        plotters::style::register_font("sans-serif", FontStyle::Normal, font).map_err(|_| "the font file is not a usable TrueType font".to_string())
    })
    .clone()
    .map_err(|e| anyhow!(e))
}

/// Colours for successive runs.
pub const PALETTE: [RGBColor; 6] = [
    RGBColor(0, 90, 200),
    RGBColor(220, 60, 20),
    RGBColor(0, 150, 70),
    RGBColor(150, 60, 170),
    RGBColor(230, 160, 0),
    RGBColor(90, 90, 90),
];

/// At most `n` samples of a log, evenly spaced (the last included).
pub fn thin(log: &Log, n: usize) -> Vec<Sample> {
    let len = log.len();
    let step = (len / n.max(1)).max(1);
    let mut v: Vec<Sample> = log.records.iter().step_by(step).map(|r| log.derive(r)).collect();
    if len > 0 && (len - 1) % step != 0 {
        v.extend(log.last());
    }
    v
}

fn plot_err<E: std::fmt::Debug>(e: E) -> anyhow::Error {
    anyhow!("drawing failed: {e:?}")
}

/// The 3-D trajectory (NED, height `-z` up) of each run against the reference over `[0, t_end]`.
pub fn trajectory_3d(
    path: &Path,
    title: &str,
    runs: &[(&str, &Log)],
    reference: &dyn Reference,
    t_end: f64,
) -> anyhow::Result<()> {
    ensure_font()?;
    let root = BitMapBackend::new(path, (1000, 800)).into_drawing_area();
    draw_trajectory(&root, title, runs, reference, t_end).with_context(|| format!("cannot draw {}", path.display()))?;
    root.present().map_err(plot_err).with_context(|| format!("cannot write {}", path.display()))
}

fn draw_trajectory<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    title: &str,
    runs: &[(&str, &Log)],
    reference: &dyn Reference,
    t_end: f64,
) -> anyhow::Result<()> {
    root.fill(&WHITE).map_err(plot_err)?;
    let refpts: Vec<(f64, f64, f64)> =
        (0..=2000).map(|k| reference.at(t_end * k as f64 / 2000.0).r_d).map(|r| (r.x, -r.z, r.y)).collect();
    type Points = Vec<(f64, f64, f64)>;
    let series: Vec<(&str, Points)> =
        runs.iter().map(|(n, l)| (*n, thin(l, 4000).iter().map(|s| (s.x.r.x, -s.x.r.z, s.x.r.y)).collect())).collect();
    let all = refpts.iter().chain(series.iter().flat_map(|(_, p)| p.iter()));
    let (mut lo, mut hi) = ([f64::INFINITY; 3], [f64::NEG_INFINITY; 3]);
    for p in all {
        for (i, c) in [p.0, p.1, p.2].into_iter().enumerate() {
            lo[i] = lo[i].min(c);
            hi[i] = hi[i].max(c);
        }
    }
    let pad = |i: usize| 0.05 * (hi[i] - lo[i]).max(1.0);
    let mut chart = ChartBuilder::on(root)
        .caption(title, ("sans-serif", 22))
        .margin(20)
        .build_cartesian_3d(lo[0] - pad(0)..hi[0] + pad(0), lo[1] - pad(1)..hi[1] + pad(1), lo[2] - pad(2)..hi[2] + pad(2))
        .map_err(plot_err)?;
    chart.with_projection(|mut p| {
        p.pitch = 0.45;
        p.yaw = 0.6;
        p.scale = 0.85;
        p.into_matrix()
    });
    chart.configure_axes().label_style(("sans-serif", 13)).draw().map_err(plot_err)?;
    chart
        .draw_series(LineSeries::new(refpts, BLACK.stroke_width(2)))
        .map_err(plot_err)?
        .label("reference r_d (51)")
        .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], BLACK.stroke_width(2)));
    for (i, (name, pts)) in series.into_iter().enumerate() {
        let c = PALETTE[i % PALETTE.len()];
        let start = pts[0];
        chart
            .draw_series(LineSeries::new(pts, c.stroke_width(2)))
            .map_err(plot_err)?
            .label(name)
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], c.stroke_width(2)));
        chart.draw_series(std::iter::once(Circle::new(start, 5, c.filled()))).map_err(plot_err)?;
    }
    chart
        .configure_series_labels()
        .label_font(("sans-serif", 15))
        .border_style(BLACK)
        .background_style(WHITE.mix(0.85))
        .draw()
        .map_err(plot_err)?;
    root.draw(&Text::new(
        "axes: x north (m), y height -z (m), z east (m); dots: r(0)",
        (20, 775),
        ("sans-serif", 15).into_font(),
    ))
    .map_err(plot_err)?;
    Ok(())
}

/// One panel of a time series on a log scale.
pub struct Panel<'a> {
    /// Title.
    pub title: &'a str,
    /// y-axis label with unit.
    pub ylabel: &'a str,
    /// The value of a sample (None: not applicable).
    pub value: &'a dyn Fn(&Sample) -> Option<f64>,
}

/// Panels stacked in a grid of `cols` columns, each with one line per run, log-scale y.
pub fn log_panels(path: &Path, title: &str, runs: &[(&str, &Log)], panels: &[Panel<'_>], cols: usize) -> anyhow::Result<()> {
    ensure_font()?;
    let rows = panels.len().div_ceil(cols);
    let root = BitMapBackend::new(path, (700 * cols as u32, 330 * rows as u32 + 50)).into_drawing_area();
    draw_log_panels(&root, title, runs, panels, cols).with_context(|| format!("cannot draw {}", path.display()))?;
    root.present().map_err(plot_err).with_context(|| format!("cannot write {}", path.display()))
}

fn draw_log_panels<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    title: &str,
    runs: &[(&str, &Log)],
    panels: &[Panel<'_>],
    cols: usize,
) -> anyhow::Result<()> {
    root.fill(&WHITE).map_err(plot_err)?;
    let root = root.titled(title, ("sans-serif", 24)).map_err(plot_err)?;
    let rows = panels.len().div_ceil(cols);
    let areas = root.split_evenly((rows, cols));
    let thinned: Vec<(&str, Vec<Sample>)> = runs.iter().map(|(n, l)| (*n, thin(l, 5000))).collect();
    for (panel, area) in panels.iter().zip(areas.iter()) {
        let data: Vec<(&str, Vec<(f64, f64)>)> = thinned
            .iter()
            .map(|(n, s)| {
                (*n, s.iter().filter_map(|x| (panel.value)(x).filter(|v| v.is_finite()).map(|v| (x.t, v.max(1e-16)))).collect())
            })
            .collect();
        let t_end = thinned.iter().flat_map(|(_, s)| s.last()).map(|s| s.t).fold(1.0, f64::max);
        let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
        for (_, d) in &data {
            for &(_, v) in d {
                lo = lo.min(v);
                hi = hi.max(v);
            }
        }
        if !lo.is_finite() {
            (lo, hi) = (1e-3, 1.0);
        }
        let (lo, hi) = (lo.max(1e-16) / 2.0, hi * 2.0);
        let mut chart = ChartBuilder::on(area)
            .caption(panel.title, ("sans-serif", 17))
            .margin(8)
            .x_label_area_size(38)
            .y_label_area_size(70)
            .build_cartesian_2d(0.0..t_end, (lo..hi).log_scale())
            .map_err(plot_err)?;
        chart
            .configure_mesh()
            .x_desc("t (s)")
            .y_desc(panel.ylabel)
            .y_label_formatter(&|v| format!("{v:.0e}"))
            .label_style(("sans-serif", 12))
            .axis_desc_style(("sans-serif", 14))
            .draw()
            .map_err(plot_err)?;
        for (i, (name, d)) in data.into_iter().enumerate() {
            if d.is_empty() {
                continue;
            }
            let c = PALETTE[i % PALETTE.len()];
            chart
                .draw_series(LineSeries::new(d, c.stroke_width(2)))
                .map_err(plot_err)?
                .label(name)
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], c.stroke_width(2)));
        }
        chart
            .configure_series_labels()
            .label_font(("sans-serif", 13))
            .border_style(BLACK)
            .background_style(WHITE.mix(0.85))
            .draw()
            .map_err(plot_err)?;
    }
    Ok(())
}

/// The error norms of Sec. V: `||e_r||`, `||e_eps||`, `||e_v||`, `||e_omega||`, `||r~||`, `||v~||`.
pub fn error_norms(path: &Path, title: &str, runs: &[(&str, &Log)]) -> anyhow::Result<()> {
    let panels = [
        Panel { title: "position error ||e_r||", ylabel: "||e_r|| (m)", value: &|s| Some(s.e_r.norm()) },
        Panel { title: "attitude error ||e_eps||", ylabel: "||e_eps|| (-)", value: &|s| Some(s.e_q.eps.norm()) },
        Panel { title: "velocity error ||e_v||", ylabel: "||e_v|| (m/s)", value: &|s| Some(s.e_v.norm()) },
        Panel { title: "angular-rate error ||e_omega||", ylabel: "||e_omega|| (rad/s)", value: &|s| Some(s.e_w.norm()) },
        Panel { title: "observer position error ||r~||", ylabel: "||r~|| (m)", value: &|s| s.r_tilde().map(|v| v.norm()) },
        Panel { title: "observer velocity error ||v~||", ylabel: "||v~|| (m/s)", value: &|s| s.v_tilde().map(|v| v.norm()) },
    ];
    log_panels(path, title, runs, &panels, 2)
}
