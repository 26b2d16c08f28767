//! Figures (plotters; SVG, and PNG rasterised from it by resvg): the 3-D trajectory against the reference, and the error norms over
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

use nalgebra::Vector3;

use crate::log::{Log, Sample};
use crate::reference::Reference;

const FONT_PATHS: [&str; 2] = ["/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf", "/usr/share/fonts/dejavu/DejaVuSans.ttf"];

static FONT: OnceLock<Result<&'static [u8], String>> = OnceLock::new();

/// Register the font once (for plotters' text layout, and for the rasteriser of the PNGs).
pub fn ensure_font() -> anyhow::Result<()> {
    font_bytes().map(|_| ())
}

/// The font file's bytes (read and registered once).
pub(crate) fn font_bytes() -> anyhow::Result<&'static [u8]> {
    FONT.get_or_init(|| {
        let candidates: Vec<String> = std::env::var("FTAUV_FONT").ok().into_iter().chain(FONT_PATHS.iter().map(|s| s.to_string())).collect();
        let bytes = candidates.iter().find_map(|p| std::fs::read(p).ok()).ok_or_else(|| {
            format!("figures need the DejaVu Sans font: apt-get install -y fonts-dejavu-core (or set FTAUV_FONT to a .ttf file); looked in {}", candidates.join(", "))
        })?;
        let font: &'static [u8] = Box::leak(bytes.into_boxed_slice());
        plotters::style::register_font("sans-serif", FontStyle::Normal, font).map_err(|_| "the font file is not a usable TrueType font".to_string())?;
        Ok(font)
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
    if len > 0 && !(len - 1).is_multiple_of(step) {
        v.extend(log.last());
    }
    v
}

/// The largest font size, at most `size` and at least 9 px, at which `text` fits across `area`
/// with 8 px to spare on each side (a title that would be cut off at both ends shrinks).
pub(crate) fn fitting<DB: DrawingBackend>(area: &DrawingArea<DB, Shift>, text: &str, size: u32) -> u32 {
    let room = i64::from(area.dim_in_pixel().0) - 16;
    (9..=size)
        .rev()
        .find(|&s| {
            area.estimate_text_size(text, &("sans-serif", s).into_text_style(area)).is_ok_and(|(w, _)| i64::from(w) <= room)
        })
        .unwrap_or(9)
}

/// `svg` with round joins and caps on every line: plotters writes none, so SVG's default miter
/// joins drew spurs far past a chattering signal's turns.
pub(crate) fn round_joins(svg: &str) -> String {
    svg.replace("<polyline ", "<polyline stroke-linejoin=\"round\" stroke-linecap=\"round\" ")
}

pub(crate) fn plot_err<E: std::fmt::Debug>(e: E) -> anyhow::Error {
    anyhow!("drawing failed: {e:?}")
}

/// Draw a figure into `path`: always as SVG (plotters' SVG backend), written as it is for `.svg`
/// and rasterised by resvg for anything else (PNG, anti-aliased, [`super::raster`]): the PNG is
/// the SVG's picture, with none of plotters' bitmap artefacts (thick strokes drawn past their
/// panel's clip, jagged spurs at sharp turns).
macro_rules! render {
    ($path:expr, $size:expr, |$root:ident| $draw:expr) => {{
        let path: &Path = $path;
        let mut text = String::new();
        let r: anyhow::Result<()> = {
            let $root = SVGBackend::with_string(&mut text, $size).into_drawing_area();
            $draw.and_then(|_| $root.present().map_err(plot_err))
        };
        r.and_then(|()| {
            let text = crate::report::figures::round_joins(&text);
            if path.extension().is_some_and(|e| e == "svg") {
                std::fs::write(path, text.as_bytes()).map_err(anyhow::Error::from)
            } else {
                crate::report::raster::write_png(&text, path)
            }
        })
        .with_context(|| format!("cannot draw {}", path.display()))
    }};
}
pub(crate) use render;

/// The 3-D trajectory (NED, height `-z` up) of each run against the reference over `[0, t_end]`.
pub fn trajectory_3d(
    path: &Path,
    title: &str,
    runs: &[(&str, &Log)],
    reference: &dyn Reference,
    t_end: f64,
) -> anyhow::Result<()> {
    let refpts: Vec<Vector3<f64>> = (0..=2000).map(|k| reference.at(t_end * k as f64 / 2000.0).r_d).collect();
    let series: Vec<(&str, Vec<Vector3<f64>>)> =
        runs.iter().map(|(n, l)| (*n, thin(l, 4000).iter().map(|s| s.x.r).collect())).collect();
    paths_3d(path, title, Some(("reference r_d (51)", refpts)), &series)
}

/// 3-D paths in the NED frame (height `-z` drawn up), with an optional reference in black.
pub fn paths_3d(
    path: &Path,
    title: &str,
    reference: Option<(&str, Vec<Vector3<f64>>)>,
    series: &[(&str, Vec<Vector3<f64>>)],
) -> anyhow::Result<()> {
    ensure_font()?;
    render!(path, (1000, 800), |root| draw_paths(&root, title, &reference, series))
}

fn draw_paths<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    title: &str,
    reference: &Option<(&str, Vec<Vector3<f64>>)>,
    series: &[(&str, Vec<Vector3<f64>>)],
) -> anyhow::Result<()> {
    root.fill(&WHITE).map_err(plot_err)?;
    let view = |r: &Vector3<f64>| (r.x, -r.z, r.y);
    let all = reference.iter().flat_map(|(_, p)| p.iter()).chain(series.iter().flat_map(|(_, p)| p.iter()));
    let (mut lo, mut hi) = ([f64::INFINITY; 3], [f64::NEG_INFINITY; 3]);
    for p in all {
        let v = view(p);
        for (i, c) in [v.0, v.1, v.2].into_iter().enumerate() {
            lo[i] = lo[i].min(c);
            hi[i] = hi[i].max(c);
        }
    }
    if !lo[0].is_finite() {
        (lo, hi) = ([0.0; 3], [1.0; 3]);
    }
    let pad = |i: usize| 0.05 * (hi[i] - lo[i]).max(1.0);
    let mut chart = ChartBuilder::on(root)
        .caption(title, ("sans-serif", fitting(root, title, 22)))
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
    if let Some((name, pts)) = reference {
        chart
            .draw_series(LineSeries::new(pts.iter().map(view), BLACK.stroke_width(2)))
            .map_err(plot_err)?
            .label(*name)
            .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], BLACK.stroke_width(2)));
    }
    for (i, (name, pts)) in series.iter().enumerate() {
        let c = PALETTE[i % PALETTE.len()];
        let Some(start) = pts.first() else { continue };
        chart
            .draw_series(LineSeries::new(pts.iter().map(view), c.stroke_width(2)))
            .map_err(plot_err)?
            .label(*name)
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], c.stroke_width(2)));
        chart.draw_series(std::iter::once(Circle::new(view(start), 5, c.filled()))).map_err(plot_err)?;
    }
    chart
        .configure_series_labels()
        .label_font(("sans-serif", 15))
        .border_style(BLACK)
        .background_style(WHITE.mix(0.85))
        .draw()
        .map_err(plot_err)?;
    root.draw(&Text::new(
        "axes: x north (m), y height -z (m), z east (m); dots: start",
        (20, 775),
        ("sans-serif", 15).into_font(),
    ))
    .map_err(plot_err)?;
    Ok(())
}

/// One panel of a time series on a log scale, with one line per run, read from the logs.
pub struct Panel<'a> {
    /// Title.
    pub title: &'a str,
    /// y-axis label with unit.
    pub ylabel: &'a str,
    /// The value of a sample (None: not applicable).
    pub value: &'a dyn Fn(&Sample) -> Option<f64>,
}

/// A panel of ready-made lines.
pub struct SeriesPanel {
    /// Title.
    pub title: String,
    /// y-axis label with unit.
    pub ylabel: String,
    /// Logarithmic y axis.
    pub log_y: bool,
    /// `(label, [(t, value)])` per line.
    pub lines: Vec<(String, Vec<(f64, f64)>)>,
}

/// Panels of logs stacked in a grid of `cols` columns, log-scale y.
pub fn log_panels(path: &Path, title: &str, runs: &[(&str, &Log)], panels: &[Panel<'_>], cols: usize) -> anyhow::Result<()> {
    let thinned: Vec<(&str, Vec<Sample>)> = runs.iter().map(|(n, l)| (*n, thin(l, 5000))).collect();
    let panels: Vec<SeriesPanel> = panels
        .iter()
        .map(|p| SeriesPanel {
            title: p.title.to_string(),
            ylabel: p.ylabel.to_string(),
            log_y: true,
            lines: thinned
                .iter()
                .map(|(n, s)| (n.to_string(), s.iter().filter_map(|x| (p.value)(x).map(|v| (x.t, v))).collect()))
                .collect(),
        })
        .collect();
    series_panels(path, title, &panels, cols)
}

/// Panels of lines stacked in a grid of `cols` columns.
pub fn series_panels(path: &Path, title: &str, panels: &[SeriesPanel], cols: usize) -> anyhow::Result<()> {
    ensure_font()?;
    let rows = panels.len().div_ceil(cols);
    render!(path, (700 * cols as u32, 330 * rows as u32 + 50), |root| draw_series_panels(&root, title, panels, cols))
}

fn draw_series_panels<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    title: &str,
    panels: &[SeriesPanel],
    cols: usize,
) -> anyhow::Result<()> {
    root.fill(&WHITE).map_err(plot_err)?;
    let root = root.titled(title, ("sans-serif", fitting(root, title, 24))).map_err(plot_err)?;
    let rows = panels.len().div_ceil(cols);
    let areas = root.split_evenly((rows, cols));
    for (panel, area) in panels.iter().zip(areas.iter()) {
        let lines: Vec<(&str, Vec<(f64, f64)>)> = panel
            .lines
            .iter()
            .map(|(n, d)| {
                (
                    n.as_str(),
                    d.iter()
                        .filter(|(_, v)| v.is_finite())
                        .map(|&(t, v)| (t, if panel.log_y { v.max(1e-16) } else { v }))
                        .collect(),
                )
            })
            .collect();
        let (mut t0, mut t1, mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY, f64::INFINITY, f64::NEG_INFINITY);
        for (_, d) in &lines {
            for &(t, v) in d {
                (t0, t1, lo, hi) = (t0.min(t), t1.max(t), lo.min(v), hi.max(v));
            }
        }
        if !lo.is_finite() {
            (t0, t1, lo, hi) = (0.0, 1.0, 1e-3, 1.0);
        }
        if t1 <= t0 {
            t1 = t0 + 1.0;
        }
        let mut chart = ChartBuilder::on(area);
        // the right margin holds half of the last tick label
        chart
            .caption(&panel.title, ("sans-serif", fitting(area, &panel.title, 17)))
            .margin(8)
            .margin_right(28)
            .x_label_area_size(38)
            .y_label_area_size(75);
        if panel.log_y {
            let (lo, hi) = (lo.max(1e-16) / 2.0, hi.max(1e-15) * 2.0);
            let mut c = chart.build_cartesian_2d(t0..t1, (lo..hi).log_scale()).map_err(plot_err)?;
            c.configure_mesh()
                .x_desc("t (s)")
                .y_desc(panel.ylabel.as_str())
                .y_label_formatter(&|v| format!("{v:.0e}"))
                .label_style(("sans-serif", 12))
                .axis_desc_style(("sans-serif", 14))
                .draw()
                .map_err(plot_err)?;
            draw_lines(&mut c, lines)?;
        } else {
            let pad = 0.05 * (hi - lo).max(1e-9);
            let mut c = chart.build_cartesian_2d(t0..t1, lo - pad..hi + pad).map_err(plot_err)?;
            c.configure_mesh()
                .x_desc("t (s)")
                .y_desc(panel.ylabel.as_str())
                .label_style(("sans-serif", 12))
                .axis_desc_style(("sans-serif", 14))
                .draw()
                .map_err(plot_err)?;
            draw_lines(&mut c, lines)?;
        }
    }
    Ok(())
}

fn draw_lines<
    'a,
    DB: DrawingBackend + 'a,
    X: plotters::coord::ranged1d::Ranged<ValueType = f64>,
    Y: plotters::coord::ranged1d::Ranged<ValueType = f64>,
>(
    c: &mut ChartContext<'a, DB, Cartesian2d<X, Y>>,
    lines: Vec<(&str, Vec<(f64, f64)>)>,
) -> anyhow::Result<()> {
    let n = lines.len();
    for (i, (name, d)) in lines.into_iter().enumerate() {
        if d.is_empty() {
            continue;
        }
        let col = PALETTE[i % PALETTE.len()];
        c.draw_series(LineSeries::new(d, col.stroke_width(2)))
            .map_err(plot_err)?
            .label(name)
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], col.stroke_width(2)));
    }
    if n > 0 {
        c.configure_series_labels()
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

/// A panel of `y` against `x` with named lines and markers, each axis linear or logarithmic.
pub struct XyPanel {
    /// Title.
    pub title: String,
    /// x-axis label with unit.
    pub xlabel: String,
    /// y-axis label with unit.
    pub ylabel: String,
    /// Logarithmic x axis.
    pub log_x: bool,
    /// Logarithmic y axis.
    pub log_y: bool,
    /// The lines; non-finite or (on a log axis) non-positive points are left out.
    pub lines: Vec<XyLine>,
}

/// One line of an [`XyPanel`]; lines `2i` and `2i + 1` share a colour.
pub struct XyLine {
    /// Legend label.
    pub label: String,
    /// Dashed (else solid).
    pub dashed: bool,
    /// Its points `(x, y)`.
    pub points: Vec<(f64, f64)>,
}

/// Panels of `y(x)` lines in a grid of `cols` columns.
pub fn xy_panels(path: &Path, title: &str, panels: &[XyPanel], cols: usize) -> anyhow::Result<()> {
    ensure_font()?;
    let rows = panels.len().div_ceil(cols);
    render!(path, (700 * cols as u32, 380 * rows as u32 + 50), |root| draw_xy_panels(&root, title, panels, cols))
}

fn draw_xy_panels<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    title: &str,
    panels: &[XyPanel],
    cols: usize,
) -> anyhow::Result<()> {
    root.fill(&WHITE).map_err(plot_err)?;
    let root = root.titled(title, ("sans-serif", fitting(root, title, 22))).map_err(plot_err)?;
    let rows = panels.len().div_ceil(cols);
    let areas = root.split_evenly((rows, cols));
    // a free cell of the grid holds the legend (of the first panel's lines); else each panel has one
    let legend_cell = areas.get(panels.len());
    if let (Some(cell), Some(first)) = (legend_cell, panels.first()) {
        draw_legend(cell, &first.lines)?;
    }
    for (panel, area) in panels.iter().zip(areas.iter()) {
        let keep =
            |&(x, y): &(f64, f64)| x.is_finite() && y.is_finite() && (!panel.log_x || x > 0.0) && (!panel.log_y || y > 0.0);
        let lines: Vec<XyLine> = panel
            .lines
            .iter()
            .map(|l| XyLine { label: l.label.clone(), dashed: l.dashed, points: l.points.iter().copied().filter(keep).collect() })
            .collect();
        let pts = lines.iter().flat_map(|l| l.points.iter());
        let (mut x0, mut x1, mut y0, mut y1) = (f64::INFINITY, f64::NEG_INFINITY, f64::INFINITY, f64::NEG_INFINITY);
        for &(x, y) in pts {
            (x0, x1, y0, y1) = (x0.min(x), x1.max(x), y0.min(y), y1.max(y));
        }
        if !x0.is_finite() {
            (x0, x1, y0, y1) = (1.0, 10.0, 1.0, 10.0);
        }
        let widen = |lo: f64, hi: f64, log: bool| {
            if log {
                // at least a decade, so that the axis has a labelled power of ten
                let (lo, hi) = (lo / 1.5, hi * 1.5);
                if hi / lo >= 10.0 {
                    (lo, hi)
                } else {
                    let g = (lo * hi).sqrt();
                    (g / 10f64.sqrt(), g * 10f64.sqrt())
                }
            } else {
                let pad = 0.05 * (hi - lo).max(1e-9 * hi.abs().max(1.0));
                (lo - pad, hi + pad)
            }
        };
        let ((x0, x1), (y0, y1)) = (widen(x0, x1, panel.log_x), widen(y0, y1, panel.log_y));
        let mut chart = ChartBuilder::on(area);
        chart
            .caption(&panel.title, ("sans-serif", fitting(area, &panel.title, 17)))
            .margin(10)
            .margin_right(28)
            .x_label_area_size(40)
            .y_label_area_size(80);
        macro_rules! draw {
            ($xr:expr, $yr:expr) => {{
                let mut c = chart.build_cartesian_2d($xr, $yr).map_err(plot_err)?;
                c.configure_mesh()
                    .x_desc(panel.xlabel.as_str())
                    .y_desc(panel.ylabel.as_str())
                    .x_labels(6)
                    .x_label_formatter(&|v| if panel.log_x { format!("{v:.0e}") } else { format!("{v}") })
                    .y_label_formatter(&|v| {
                        if panel.log_y {
                            format!("{v:.0e}")
                        } else if v.abs() >= 10.0 {
                            format!("{v:.0}")
                        } else {
                            format!("{v:.2}")
                        }
                    })
                    .label_style(("sans-serif", 12))
                    .axis_desc_style(("sans-serif", 14))
                    .draw()
                    .map_err(plot_err)?;
                for (i, XyLine { label: name, dashed, points: d }) in lines.iter().enumerate() {
                    if d.is_empty() {
                        continue;
                    }
                    let col = PALETTE[(i / 2) % PALETTE.len()];
                    let style = col.stroke_width(2);
                    if *dashed {
                        c.draw_series(DashedLineSeries::new(d.iter().copied(), 6, 4, style)).map_err(plot_err)?;
                    } else {
                        c.draw_series(LineSeries::new(d.iter().copied(), style)).map_err(plot_err)?;
                    }
                    c.draw_series(d.iter().map(|&p| Circle::new(p, 3, col.filled())))
                        .map_err(plot_err)?
                        .label(name.as_str())
                        .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], col.stroke_width(2)));
                }
                if legend_cell.is_none() {
                    c.configure_series_labels()
                        .label_font(("sans-serif", 11))
                        .border_style(BLACK)
                        .background_style(WHITE.mix(0.85))
                        .position(SeriesLabelPosition::UpperRight)
                        .draw()
                        .map_err(plot_err)?;
                }
            }};
        }
        match (panel.log_x, panel.log_y) {
            (true, true) => draw!((x0..x1).log_scale(), (y0..y1).log_scale()),
            (true, false) => draw!((x0..x1).log_scale(), y0..y1),
            (false, true) => draw!(x0..x1, (y0..y1).log_scale()),
            (false, false) => draw!(x0..x1, y0..y1),
        }
    }
    Ok(())
}

/// A legend alone in its own cell: one row per named line, in its colour and dash.
fn draw_legend<DB: DrawingBackend>(area: &DrawingArea<DB, Shift>, lines: &[XyLine]) -> anyhow::Result<()> {
    let (w, h) = area.dim_in_pixel();
    let named: Vec<(usize, &XyLine)> = lines.iter().enumerate().filter(|(_, l)| !l.label.is_empty()).collect();
    let per_col = named.len().div_ceil(2).max(1);
    let row_h = ((h as i32 - 40) / per_col as i32).clamp(12, 26);
    for (n, (i, l)) in named.iter().enumerate() {
        let col = PALETTE[(i / 2) % PALETTE.len()];
        let x = 40 + (n / per_col) as i32 * (w as i32 / 2);
        let y = 30 + (n % per_col) as i32 * row_h;
        let pts = vec![(x, y), (x + 40, y)];
        if l.dashed {
            area.draw(&PathElement::new(vec![(x, y), (x + 14, y)], col.stroke_width(2))).map_err(plot_err)?;
            area.draw(&PathElement::new(vec![(x + 26, y), (x + 40, y)], col.stroke_width(2))).map_err(plot_err)?;
        } else {
            area.draw(&PathElement::new(pts, col.stroke_width(2))).map_err(plot_err)?;
        }
        area.draw(&Circle::new((x + 20, y), 3, col.filled())).map_err(plot_err)?;
        area.draw(&Text::new(l.label.clone(), (x + 50, y - 7), ("sans-serif", 14))).map_err(plot_err)?;
    }
    Ok(())
}
