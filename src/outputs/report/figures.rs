//! Figures (plotters; SVG, and PNG rasterised from it by resvg): the 3-D trajectory against the reference, and the error norms over
//! time on a log scale, for one or several runs of the same scenario.
//!
//! Text is drawn with DejaVu Sans, read at run time from Debian's `fonts-dejavu-core`
//! (`/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf`, or the file named by `FTAUV_FONT`).
//! The 3-D plot shows the paper's NED position with height `-z` up.

use std::path::Path;

use crate::outputs::error::WriteError;
use plotters::coord::Shift;
use plotters::prelude::*;

use nalgebra::Vector3;

use super::fine;
use super::style::{self, Dash, Line};
pub use super::style::ensure_font;
pub(crate) use super::style::plot_err;
use crate::sim::log::{Log, Sample};
use crate::gnc::reference::Reference;

/// At most `n` samples of a log, evenly spaced (the last included).
pub(crate) fn thin(log: &Log, n: usize) -> Vec<Sample> {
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
    fitting_at(area, text, size, 1)
}

/// [`fitting`] on a canvas drawn at `scale`: `size`, the 9 px floor and the margins in figure
/// pixels, the result in canvas pixels.
pub(crate) fn fitting_at<DB: DrawingBackend>(area: &DrawingArea<DB, Shift>, text: &str, size: u32, scale: u32) -> u32 {
    let room = i64::from(area.dim_in_pixel().0) - 16 * i64::from(scale);
    (9 * scale..=size * scale)
        .rev()
        .find(|&s| {
            area.estimate_text_size(text, &("sans-serif", s).into_text_style(area)).is_ok_and(|(w, _)| i64::from(w) <= room)
        })
        .unwrap_or(9 * scale)
}

/// `svg` with round joins and caps on every line: plotters writes none, so SVG's default miter
/// joins drew spurs far past a chattering signal's turns.
pub(crate) fn round_joins(svg: &str) -> String {
    svg.replace("<polyline ", "<polyline stroke-linejoin=\"round\" stroke-linecap=\"round\" ")
}

/// The scale the figures of this module are drawn at (see [`render`]): coordinates to 1/8 px.
pub(crate) const K: u32 = 8;

/// `v` px of the figure on its canvas drawn at [`K`].
pub(crate) const fn k(v: u32) -> u32 {
    v * K
}

/// `svg` drawn on a canvas `scale` times `size`, shown at `size`: its root's `width` and
/// `height` set back to the figure's (the `viewBox` keeps the canvas).
pub(crate) fn at_size(svg: &str, size: (u32, u32), scale: u32) -> String {
    if scale == 1 {
        return svg.to_string();
    }
    let drawn = format!("<svg width=\"{}\" height=\"{}\"", size.0 * scale, size.1 * scale);
    svg.replacen(&drawn, &format!("<svg width=\"{}\" height=\"{}\"", size.0, size.1), 1)
}


/// Draw a figure into `path`: always as SVG (plotters' SVG backend), written as it is for `.svg`
/// and rasterised by resvg for anything else (PNG, anti-aliased, [`super::raster`]): the PNG is
/// the SVG's picture, with none of plotters' bitmap artefacts (thick strokes drawn past their
/// panel's clip, jagged spurs at sharp turns).
///
/// With a `scale` `s` (the figures of this module use [`K`]) plotters draws on a canvas `s`
/// times the figure's size, every length scaled alike, and the SVG's `viewBox` keeps that
/// canvas while its `width` and `height` are the figure's: so axes, ticks and text sit at
/// `1/s` px, not on plotters' whole pixels.
macro_rules! render {
    ($path:expr, $size:expr, |$root:ident| $draw:expr) => {
        crate::outputs::report::figures::render!($path, $size, 1, |$root| $draw)
    };
    ($path:expr, $size:expr, $scale:expr, |$root:ident| $draw:expr) => {{
        let path: &Path = $path;
        let (size, scale): ((u32, u32), u32) = ($size, $scale);
        let mut text = String::new();
        crate::outputs::report::fine::begin();
        let r: Result<(), crate::outputs::error::WriteError> = {
            let $root = SVGBackend::with_string(&mut text, (size.0 * scale, size.1 * scale)).into_drawing_area();
            $draw.and_then(|_| $root.present().map_err(plot_err))
        };
        r.and_then(|()| {
            let text = crate::outputs::report::figures::at_size(&text, size, scale);
            let text = crate::outputs::report::fine::finish(&crate::outputs::report::figures::round_joins(&text));
            if path.extension().is_some_and(|e| e == "svg") {
                std::fs::write(path, text.as_bytes()).map_err(crate::outputs::error::WriteError::file(path))
            } else {
                crate::outputs::report::raster::write_png(&text, path)
            }
        })
        .map_err(|e| crate::outputs::error::WriteError::Figure { path: path.display().to_string(), cause: Box::new(e) })
    }};
}
pub(crate) use render;

/// `n` in superscript digits (`-3` → `⁻³`).
fn superscript(n: i64) -> String {
    n.to_string()
        .chars()
        .map(|c| match c {
            '-' => '⁻',
            d => ['⁰', '¹', '²', '³', '⁴', '⁵', '⁶', '⁷', '⁸', '⁹'][d.to_digit(10).unwrap_or(0) as usize],
        })
        .collect()
}

/// A tick label of a log axis: `10⁻³` at a power of ten, else `2×10⁻³`.
pub(crate) fn pow10(v: f64) -> String {
    if !(v > 0.0 && v.is_finite()) {
        return format!("{v}");
    }
    let mut e = v.log10().floor();
    let mut m = (v / 10f64.powf(e) * 1e6).round() / 1e6;
    if m >= 10.0 {
        (m, e) = (m / 10.0, e + 1.0);
    }
    let sup = superscript(e as i64);
    if (m - 1.0).abs() < 1e-6 { format!("10{sup}") } else { format!("{m:.0}×10{sup}") }
}

/// Width (px) of the data lines.
const WIDTH: f64 = 1.6;

/// The 3-D trajectory (NED, height `-z` up) of each run against the reference over `[0, t_end]`.
pub fn trajectory_3d(
    path: &Path,
    title: &str,
    runs: &[(&str, &Log)],
    reference: &dyn Reference,
    t_end: f64,
) -> Result<(), WriteError> {
    let refpts: Vec<Vector3<f64>> = (0..=2000).map(|k| reference.at(t_end * k as f64 / 2000.0).r_d).collect();
    let series: Vec<(&str, Vec<Vector3<f64>>)> =
        runs.iter().map(|(n, l)| (*n, thin(l, 4000).iter().map(|s| s.x.r).collect())).collect();
    paths_3d(path, title, Some(("reference r_d (51)", refpts)), &series)
}

/// 3-D paths in the NED frame (height `-z` drawn up), with an optional reference in black; each
/// path in its scheme's colour ([`style::colour_of`] its name).
pub(crate) fn paths_3d(
    path: &Path,
    title: &str,
    reference: Option<(&str, Vec<Vector3<f64>>)>,
    series: &[(&str, Vec<Vector3<f64>>)],
) -> Result<(), WriteError> {
    ensure_font()?;
    render!(path, (1000, 800), |root| draw_paths(&root, title, &reference, series))
}

fn draw_paths<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    title: &str,
    reference: &Option<(&str, Vec<Vector3<f64>>)>,
    series: &[(&str, Vec<Vector3<f64>>)],
) -> Result<(), WriteError> {
    root.fill(&WHITE).map_err(plot_err)?;
    let view = |r: &Vector3<f64>| (r.x, -r.z, r.y);
    let mut lines: Vec<fine::Line3d> = vec![];
    if let Some((name, pts)) = reference {
        lines.push((pts.iter().map(view).collect(), Line::new(*name, style::REFERENCE, vec![])));
    }
    for (i, (name, pts)) in series.iter().enumerate() {
        lines.push((pts.iter().map(view).collect(), Line::new(*name, style::colour_of(name, i), vec![])));
    }
    let (mut lo, mut hi) = ([f64::INFINITY; 3], [f64::NEG_INFINITY; 3]);
    for p in lines.iter().flat_map(|(p, _)| p.iter()) {
        for (i, c) in [p.0, p.1, p.2].into_iter().enumerate() {
            lo[i] = lo[i].min(c);
            hi[i] = hi[i].max(c);
        }
    }
    if !lo[0].is_finite() {
        (lo, hi) = ([0.0; 3], [1.0; 3]);
    }
    let pad = |i: usize| 0.05 * (hi[i] - lo[i]).max(1.0);
    let ranges = [0, 1, 2].map(|i| (lo[i] - pad(i), hi[i] + pad(i)));
    let root = root.titled(title, ("sans-serif", fitting(root, title, 22))).map_err(plot_err)?;
    let entries: Vec<&Line> = lines.iter().map(|(_, l)| l).collect();
    let (legend_area, rest) = root.split_vertically(fine::legend_height(&root, &entries, 1));
    fine::legend(&legend_area, &entries, 2.0, 1)?;
    let (rest, note) = rest.split_vertically(rest.dim_in_pixel().1.saturating_sub(28));
    let mut chart = ChartBuilder::on(&rest)
        .margin(20)
        .build_cartesian_3d(ranges[0].0..ranges[0].1, ranges[1].0..ranges[1].1, ranges[2].0..ranges[2].1)
        .map_err(plot_err)?;
    let (xr, yr) = chart.plotting_area().get_pixel_range();
    let size = (xr.end - xr.start).min(yr.end - yr.start) * 4 / 5;
    chart.set_3d_pixel_range((size, size, size));
    chart.with_projection(|mut p| {
        p.pitch = 0.45;
        p.yaw = 0.6;
        p.scale = 0.85;
        p.into_matrix()
    });
    chart.configure_axes().label_style(("sans-serif", 13)).draw().map_err(plot_err)?;
    fine::lines_3d(&chart, size, ranges, &lines, 2.0);
    // dots at the starts, in the paths' colours
    for (pts, l) in lines.iter().skip(usize::from(reference.is_some())) {
        if let Some(&(x, y, z)) = pts.first() {
            let (px, py) = chart.as_coord_spec().translate(&(x, y, z));
            fine::dot(f64::from(px), f64::from(py), 5.0, l.colour);
        }
    }
    note.draw(&Text::new("axes: x north (m), y height −z (m), z east (m); dots: start", (20, 4), ("sans-serif", 15).into_font()))
        .map_err(plot_err)?;
    Ok(())
}

/// One panel of a figure: lines of `y` against `x` (time, say), each axis linear or logarithmic.
pub struct Panel {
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
    /// Only this x range (a zoom on the first seconds, say); else the data's.
    pub x_range: Option<(f64, f64)>,
    /// The x axis runs exactly over the data (or `x_range`), as a time axis does; else it gets
    /// a margin.
    pub tight_x: bool,
    /// The lines; non-finite points, points outside `x_range` and (on a log axis) non-positive
    /// ones are left out.
    pub lines: Vec<Line>,
}

impl Panel {
    /// A panel of lines against time `t (s)`.
    pub(crate) fn over_time(title: impl Into<String>, ylabel: impl Into<String>, log_y: bool, lines: Vec<Line>) -> Self {
        Panel {
            title: title.into(),
            xlabel: "t (s)".into(),
            ylabel: ylabel.into(),
            log_x: false,
            log_y,
            x_range: None,
            tight_x: true,
            lines,
        }
    }

    /// The same panel on `[x0, x1]` only.
    pub(crate) fn zoomed(mut self, x0: f64, x1: f64) -> Self {
        self.x_range = Some((x0, x1));
        self
    }

    /// Its lines with only the points it draws.
    fn visible(&self) -> Vec<Line> {
        let keep = |&(x, y): &(f64, f64)| {
            x.is_finite()
                && y.is_finite()
                && (!self.log_x || x > 0.0)
                && (!self.log_y || y > 0.0)
                && self.x_range.is_none_or(|(a, b)| x >= a && x <= b)
        };
        self.lines.iter().map(|l| Line { points: l.points.iter().copied().filter(keep).collect(), ..l.clone() }).collect()
    }
}

fn same_legend(panels: &[Panel]) -> bool {
    let key = |p: &Panel| -> Vec<(String, RGBColor, Dash, bool)> {
        p.lines.iter().filter(|l| !l.label.is_empty()).map(|l| (l.label.clone(), l.colour, l.dash, l.markers)).collect()
    };
    panels.len() > 1 && panels.windows(2).all(|w| key(&w[0]) == key(&w[1]))
}

/// Panels in a grid of `cols` columns, each cell `cell` px: one legend under the title when every
/// panel has the same lines, else one above each panel; never over the data.
pub fn panels(path: &Path, title: &str, panels: &[Panel], cols: usize, cell: (u32, u32)) -> Result<(), WriteError> {
    ensure_font()?;
    let rows = panels.len().div_ceil(cols.max(1));
    let shared = same_legend(panels);
    let extra = if shared { 30 } else { 0 };
    render!(path, (cell.0 * cols as u32, cell.1 * rows as u32 + 50 + extra), K, |root| draw_panels(
        &root, title, panels, cols, shared
    ))
}

/// `text` centred in `area` at font size `size` (canvas px).
fn centred<DB: DrawingBackend>(area: &DrawingArea<DB, Shift>, text: &str, size: u32) -> Result<(), WriteError> {
    let (w, h) = area.dim_in_pixel();
    area.draw(&Text::new(
        text.to_string(),
        (w as i32 / 2, h as i32 / 2),
        ("sans-serif", size).into_font().color(&BLACK).pos(plotters::style::text_anchor::Pos::new(
            plotters::style::text_anchor::HPos::Center,
            plotters::style::text_anchor::VPos::Center,
        )),
    ))
    .map_err(plot_err)
}

fn draw_panels<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    title: &str,
    panels: &[Panel],
    cols: usize,
    shared: bool,
) -> Result<(), WriteError> {
    root.fill(&WHITE).map_err(plot_err)?;
    let (strip, rest) = root.split_vertically(k(34));
    centred(&strip, title, fitting_at(&strip, title, 22, K))?;
    let mut root = rest;
    if shared && let Some(first) = panels.first() {
        let entries: Vec<&Line> = first.lines.iter().filter(|l| !l.label.is_empty()).collect();
        let (strip, rest) = root.split_vertically(fine::legend_height(&root, &entries, K));
        fine::legend(&strip, &entries, WIDTH * f64::from(K), K)?;
        root = rest;
    }
    let rows = panels.len().div_ceil(cols.max(1));
    let areas = root.split_evenly((rows, cols.max(1)));
    for (panel, area) in panels.iter().zip(areas.iter()) {
        draw_panel(area, panel, !shared)?;
    }
    Ok(())
}

fn draw_panel<DB: DrawingBackend>(area: &DrawingArea<DB, Shift>, panel: &Panel, own_legend: bool) -> Result<(), WriteError> {
    let lines = panel.visible();
    let (cap, area) = area.split_vertically(k(26));
    centred(&cap, &panel.title, fitting_at(&cap, &panel.title, 16, K))?;
    let area = if own_legend {
        let entries: Vec<&Line> = lines.iter().filter(|l| !l.label.is_empty()).collect();
        let (strip, rest) = area.split_vertically(fine::legend_height(&area, &entries, K));
        fine::legend(&strip, &entries, WIDTH * f64::from(K), K)?;
        rest
    } else {
        area
    };
    let (mut x0, mut x1, mut y0, mut y1) = (f64::INFINITY, f64::NEG_INFINITY, f64::INFINITY, f64::NEG_INFINITY);
    for &(x, y) in lines.iter().filter(|l| l.fit).flat_map(|l| l.points.iter()) {
        (x0, x1, y0, y1) = (x0.min(x), x1.max(x), y0.min(y), y1.max(y));
    }
    if !x0.is_finite() {
        (x0, x1, y0, y1) = (1.0, 10.0, 1.0, 10.0);
    }
    if let Some((a, b)) = panel.x_range {
        (x0, x1) = (a, b);
    }
    let widen = |lo: f64, hi: f64, log: bool, pad_frac: f64| {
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
            let pad = pad_frac * (hi - lo).max(1e-9 * hi.abs().max(1.0));
            (lo - pad, hi + pad)
        }
    };
    // time axes run exactly over the data (or the zoom); the values get a margin
    let (x0, x1) = if panel.tight_x && !panel.log_x && x1 > x0 { (x0, x1) } else { widen(x0, x1, panel.log_x, 0.03) };
    let (y0, y1) = widen(y0, y1, panel.log_y, 0.06);
    let mut chart = ChartBuilder::on(&area);
    chart.margin(k(6)).margin_right(k(28)).x_label_area_size(k(40)).y_label_area_size(k(78));
    macro_rules! draw {
        ($xr:expr, $yr:expr) => {{
            let mut c = chart.build_cartesian_2d($xr, $yr).map_err(plot_err)?;
            c.configure_mesh()
                .x_desc(panel.xlabel.as_str())
                .y_desc(panel.ylabel.as_str())
                .x_labels(7)
                .x_label_formatter(&|v| if panel.log_x { pow10(*v) } else { trim(*v) })
                .y_label_formatter(&|v| if panel.log_y { pow10(*v) } else { trim(*v) })
                .light_line_style(RGBColor(235, 235, 235).stroke_width(K))
                .bold_line_style(RGBColor(215, 215, 215).stroke_width(K))
                .axis_style(BLACK.stroke_width(K))
                .set_all_tick_mark_size(k(5))
                .x_label_offset(0)
                .label_style(("sans-serif", k(12)))
                .axis_desc_style(("sans-serif", k(14)))
                .draw()
                .map_err(plot_err)?;
            fine::lines_2d(&c, &lines, WIDTH * f64::from(K));
        }};
    }
    match (panel.log_x, panel.log_y) {
        (true, true) => draw!((x0..x1).log_scale(), (y0..y1).log_scale()),
        (true, false) => draw!((x0..x1).log_scale(), y0..y1),
        (false, true) => draw!(x0..x1, (y0..y1).log_scale()),
        (false, false) => draw!(x0..x1, y0..y1),
    }
    Ok(())
}

/// A linear tick label without float noise (`0.30000000000000004` → `0.3`), with a true minus.
fn trim(v: f64) -> String {
    let s = format!("{:.6}", v);
    let s = s.trim_end_matches('0').trim_end_matches('.');
    let s = if s == "-0" { "0" } else { s };
    s.replacen('-', "−", 1)
}

/// The error norms of Sec. V on log axes, one colour per scheme: `‖e_r‖`, `‖e_ε‖`, `‖e_v‖`,
/// `‖e_ω‖` and the observers' `‖r̃‖`, `‖ṽ‖`.
pub fn error_norms(path: &Path, title: &str, runs: &[(&str, &Log)]) -> Result<(), WriteError> {
    let thinned: Vec<(&str, Vec<Sample>)> = runs.iter().map(|(n, l)| (*n, thin(l, 5000))).collect();
    let norm = |what: &str, unit: &str, f: fn(&Sample) -> Option<f64>| {
        Panel::over_time(
            what,
            format!("{what} ({unit})"),
            true,
            thinned
                .iter()
                .map(|(n, s)| Line::new(*n, style::scheme_colour(n), s.iter().filter_map(|x| Some((x.t, f(x)?))).collect()))
                .collect(),
        )
    };
    let p = [
        norm("‖e_r‖", "m", |s| Some(s.e_r.norm())),
        norm("‖e_ε‖", "−", |s| Some(s.e_q.eps.norm())),
        norm("‖e_v‖", "m/s", |s| Some(s.e_v.norm())),
        norm("‖e_ω‖", "rad/s", |s| Some(s.e_w.norm())),
        norm("observer ‖r̃‖", "m", |s| s.r_tilde().map(|v| v.norm())),
        norm("observer ‖ṽ‖", "m/s", |s| s.v_tilde().map(|v| v.norm())),
    ];
    panels(path, title, &p, 2, (700, 330))
}
