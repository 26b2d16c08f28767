//! The figures' data at full precision. plotters maps every coordinate to a whole pixel, which
//! snaps a line's points to a 1 px grid; the data lines, markers and legend samples of every
//! figure are therefore written by this module instead, straight into the SVG: coordinates to
//! 0.01 px through plotters' own axis mapping (so they sit exactly on its ticks), real dash
//! patterns, round joins, and each panel's data in a group clipped to its plotting area (so no
//! stroke can be drawn outside its panel, in the SVG or in the PNG rasterised from it). A data
//! line keeps only the points it needs to stay within 0.05 px of every sample (`simplified`):
//! a 100 s run logged at 1 ms draws the same line from an eighth of its points where it has
//! converged.
//!
//! The elements collect in a per-thread buffer while a figure is drawn (`begin`) and are put
//! into its SVG text when plotters has written it (`finish`); a figure is drawn on one thread.
//! Each panel's group is `<g clip-path="url(#ftauv-clipN)" data-panel="x0 y0 x1 y1">`, which the
//! tests read to check that every plotted point lies inside its panel.

use std::cell::RefCell;
use std::fmt::Write as _;

use plotters::coord::Shift;
use plotters::coord::ranged1d::Ranged;
use plotters::coord::ranged3d::Cartesian3d;
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;

use super::style::{Dash, Line, hex};

/// Plotters' mapping evaluated on a grid this many times finer than a pixel.
const SUB: i32 = 1000;

/// A 3-D line: its points `(x, y, z)` in the chart's axes, and its style.
pub(crate) type Line3d = (Vec<(f64, f64, f64)>, Line);

/// A data panel as read back from an SVG: its rectangle `[x0, y0, x1, y1]` and its points (px).
pub(crate) type DataPanel = ([f64; 4], Vec<(f64, f64)>);

#[derive(Default)]
struct Buffer {
    clips: usize,
    body: String,
}

thread_local! {
    static BUFFER: RefCell<Option<Buffer>> = const { RefCell::new(None) };
}

/// Start collecting a figure's data elements.
pub(crate) fn begin() {
    BUFFER.with(|b| *b.borrow_mut() = Some(Buffer::default()));
}

/// `svg` (as plotters wrote it) with the collected elements drawn last, over the axes.
pub(crate) fn finish(svg: &str) -> String {
    let body = BUFFER.with(|b| b.borrow_mut().take()).map(|b| b.body).unwrap_or_default();
    match svg.rfind("</svg>") {
        Some(end) => format!("{}{body}{}", &svg[..end], &svg[end..]),
        None => svg.to_string(),
    }
}

fn push(f: impl FnOnce(&mut Buffer)) {
    BUFFER.with(|b| {
        if let Some(buf) = b.borrow_mut().as_mut() {
            f(buf)
        }
    });
}

/// One polyline (its points already in pixels) into `s`.
fn polyline(s: &mut String, pts: &[(f64, f64)], colour: RGBColor, dash: Dash, width: f64, fit: bool) {
    if pts.is_empty() {
        return;
    }
    let _ = write!(
        s,
        r#"<polyline stroke-linejoin="round" stroke-linecap="round" fill="none" stroke="{}" stroke-width="{width}""#,
        hex(colour)
    );
    if let Some(d) = dash.dasharray(width) {
        let _ = write!(s, r#" stroke-dasharray="{d}""#);
    }
    if !fit {
        s.push_str(r#" data-off-scale="true""#);
    }
    s.push_str(r#" points=""#);
    for (i, (x, y)) in simplified(pts, SIMPLIFY_PX).into_iter().enumerate() {
        let _ = write!(s, "{}{x:.2},{y:.2}", if i > 0 { " " } else { "" });
    }
    s.push_str("\"/>\n");
}

/// How far (px of the SVG, whose coordinates are written to 0.01 px) a point may lie from the
/// line through its neighbours to be left out of a polyline: a twentieth of the written
/// precision's step, nothing a reader or a rasteriser can tell.
const SIMPLIFY_PX: f64 = 0.05;

/// The points of `pts` that the polyline needs to stay within `tol` px of every point
/// (Ramer-Douglas-Peucker: U. Ramer, "An iterative procedure for the polygonal approximation of
/// plane curves", *Computer Graphics and Image Processing* 1(3):244-256, 1972): the first and last
/// always, and, between two kept points, the farthest from their segment while it is farther than
/// `tol`. The converged part of a run, a straight line at this scale, keeps its two ends, so the
/// figures' rasterisation (round joins at every point) and their files shrink.
fn simplified(pts: &[(f64, f64)], tol: f64) -> Vec<(f64, f64)> {
    if pts.len() < 3 {
        return pts.to_vec();
    }
    let mut keep = vec![false; pts.len()];
    let (first, last) = (0, pts.len() - 1);
    keep[first] = true;
    keep[last] = true;
    let mut stack = vec![(first, last)];
    while let Some((a, b)) = stack.pop() {
        if b <= a + 1 {
            continue;
        }
        let (mut far, mut at) = (-1.0, a);
        for (i, p) in pts.iter().enumerate().take(b).skip(a + 1) {
            let d = segment_distance(*p, pts[a], pts[b]);
            if d > far {
                (far, at) = (d, i);
            }
        }
        if far > tol {
            keep[at] = true;
            stack.push((a, at));
            stack.push((at, b));
        }
    }
    pts.iter().zip(keep).filter(|(_, k)| *k).map(|(p, _)| *p).collect()
}

/// The distance of `p` from the segment `a`-`b` (from `a` where the two coincide).
fn segment_distance(p: (f64, f64), a: (f64, f64), b: (f64, f64)) -> f64 {
    let (dx, dy) = (b.0 - a.0, b.1 - a.1);
    let (ex, ey) = (p.0 - a.0, p.1 - a.1);
    let len = dx.hypot(dy);
    let t = if len > 0.0 { ((ex * dx + ey * dy) / (len * len)).clamp(0.0, 1.0) } else { 0.0 };
    (ex - t * dx).hypot(ey - t * dy)
}

/// A panel's lines, mapped to pixels by `map`, in a group clipped to `rect` `[x0, y0, x1, y1]`.
fn panel(rect: [i32; 4], lines: &[(Vec<(f64, f64)>, &Line)], width: f64) {
    push(|b| {
        let id = b.clips;
        b.clips += 1;
        let [x0, y0, x1, y1] = rect;
        let _ = writeln!(
            b.body,
            r#"<clipPath id="ftauv-clip{id}"><rect x="{x0}" y="{y0}" width="{}" height="{}"/></clipPath>"#,
            x1 - x0,
            y1 - y0
        );
        let _ = writeln!(b.body, r#"<g clip-path="url(#ftauv-clip{id})" data-panel="{x0} {y0} {x1} {y1}">"#);
        for (pts, line) in lines {
            polyline(&mut b.body, pts, line.colour, line.dash, width, line.fit);
            if line.markers {
                for (x, y) in pts {
                    let _ =
                        writeln!(b.body, r#"<circle cx="{x:.2}" cy="{y:.2}" r="{}" fill="{}"/>"#, 1.6 * width, hex(line.colour));
                }
            }
        }
        b.body.push_str("</g>\n");
    });
}

/// Draw `lines` (already filtered to the chart's ranges) in the 2-D chart `c`, `width` px wide.
pub(crate) fn lines_2d<DB: DrawingBackend, X: Ranged<ValueType = f64>, Y: Ranged<ValueType = f64>>(
    c: &ChartContext<'_, DB, Cartesian2d<X, Y>>,
    lines: &[Line],
    width: f64,
) {
    let (xr, yr) = c.plotting_area().get_pixel_range();
    // as plotters' chart builder sets its pixel range: the last pixel included, y upwards
    let (bx, by) = ((xr.start * SUB, (xr.end - 1) * SUB), ((yr.end - 1) * SUB, yr.start * SUB));
    let spec = c.as_coord_spec();
    let sub = f64::from(SUB);
    let mapped: Vec<(Vec<(f64, f64)>, &Line)> = lines
        .iter()
        .map(|l| {
            let pts = l
                .points
                .iter()
                .map(|(x, y)| (f64::from(spec.x_spec().map(x, bx)) / sub, f64::from(spec.y_spec().map(y, by)) / sub));
            (pts.collect(), l)
        })
        .collect();
    panel([xr.start, yr.start, xr.end, yr.end], &mapped, width);
}

/// Draw 3-D `lines` (their points `(x, y, z)` in the chart's axes) in the 3-D chart `c`, whose
/// 3-D pixel box is `size` (set with `set_3d_pixel_range`) over the axis ranges `ranges`.
pub(crate) fn lines_3d<DB: DrawingBackend>(
    c: &ChartContext<'_, DB, Cartesian3d<RangedCoordf64, RangedCoordf64, RangedCoordf64>>,
    size: i32,
    ranges: [(f64, f64); 3],
    lines: &[Line3d],
    width: f64,
) {
    let (xr, yr) = c.plotting_area().get_pixel_range();
    let m: [[f64; 4]; 4] = *c.as_coord_spec().projection().as_ref();
    let s = f64::from(size);
    let unit = |v: f64, (lo, hi): (f64, f64)| s * (v - lo) / (hi - lo);
    let mapped: Vec<(Vec<(f64, f64)>, &Line)> = lines
        .iter()
        .map(|(pts, l)| {
            let pts = pts.iter().map(|&(x, y, z)| {
                let (x, y, z) = (unit(x, ranges[0]), unit(y, ranges[1]), unit(z, ranges[2]));
                (x * m[0][0] + y * m[0][1] + z * m[0][2] + m[0][3], x * m[1][0] + y * m[1][1] + z * m[1][2] + m[1][3])
            });
            (pts.collect(), l)
        })
        .collect();
    panel([xr.start, yr.start, xr.end, yr.end], &mapped, width);
}

/// A dot at `(x, y)` px (a 3-D line's start, say).
pub(crate) fn dot(x: f64, y: f64, r: f64, colour: RGBColor) {
    push(|b| {
        let _ = writeln!(b.body, r#"<circle cx="{x:.2}" cy="{y:.2}" r="{r}" fill="{}"/>"#, hex(colour));
    });
}

const LEGEND_FONT: u32 = 13;
const SAMPLE: i32 = 34;
const ROW_H: u32 = 18;

/// The rows of a legend of `entries` across `w` px of a canvas drawn at `scale`: each row the
/// indices of its entries and their x.
fn legend_rows<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    entries: &[&Line],
    w: i32,
    scale: u32,
) -> Vec<Vec<(usize, i32)>> {
    let s = scale as i32;
    let style = ("sans-serif", LEGEND_FONT * scale).into_text_style(area);
    let mut rows: Vec<Vec<(usize, i32)>> = vec![];
    let (mut x, gap) = (i32::MAX, 18 * s);
    for (i, e) in entries.iter().enumerate() {
        let tw = area.estimate_text_size(&e.label, &style).map_or(8 * s * e.label.len() as i32, |(w, _)| w as i32);
        let need = (SAMPLE + 6) * s + tw;
        if x.saturating_add(need) > w - 10 * s {
            rows.push(vec![]);
            x = 10 * s;
        }
        if let Some(r) = rows.last_mut() {
            r.push((i, x));
        }
        x += need + gap;
    }
    rows
}

/// The height (canvas px) a legend of `entries` needs across the width of `area`, drawn at `scale`.
pub(crate) fn legend_height<DB: DrawingBackend>(area: &DrawingArea<DB, Shift>, entries: &[&Line], scale: u32) -> u32 {
    let n = legend_rows(area, entries, area.dim_in_pixel().0 as i32, scale).len() as u32;
    if n == 0 { 0 } else { (n * ROW_H + 4) * scale }
}

/// A legend of `entries` in `area` (a strip beside the data, never over it), drawn at `scale`:
/// a sample of each line, `width` canvas px wide, in its colour and dash, and its label.
pub(crate) fn legend<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    entries: &[&Line],
    width: f64,
    scale: u32,
) -> Result<(), crate::outputs::error::WriteError> {
    let s = scale as i32;
    let (w, _) = area.dim_in_pixel();
    let (ox, oy) = area.get_base_pixel();
    for (r, row) in legend_rows(area, entries, w as i32, scale).iter().enumerate() {
        let y = (2 + r as i32 * ROW_H as i32 + ROW_H as i32 / 2) * s;
        for &(i, x) in row {
            let e = entries[i];
            push(|b| {
                let (x, y) = (f64::from(ox + x), f64::from(oy + y));
                let len = f64::from(SAMPLE * s);
                polyline(&mut b.body, &[(x, y), (x + len, y)], e.colour, e.dash, width, true);
                if e.markers {
                    let _ = writeln!(
                        b.body,
                        r#"<circle cx="{:.2}" cy="{y:.2}" r="{}" fill="{}"/>"#,
                        x + len / 2.0,
                        1.6 * width,
                        hex(e.colour)
                    );
                }
            });
            area.draw(&Text::new(
                e.label.clone(),
                (x + (SAMPLE + 6) * s, y),
                ("sans-serif", LEGEND_FONT * scale).into_font().color(&BLACK).pos(plotters::style::text_anchor::Pos::new(
                    plotters::style::text_anchor::HPos::Left,
                    plotters::style::text_anchor::VPos::Center,
                )),
            ))
            .map_err(super::style::plot_err)?;
        }
    }
    Ok(())
}

/// The data groups of `svg` as written by this module: each panel's rectangle `[x0, y0, x1, y1]`
/// and the points of its polylines and circles (px), but not of the lines drawn off scale
/// (`Line::off_scale`). For tests of where data is drawn.
pub fn panels(svg: &str) -> Vec<DataPanel> {
    let mut out = vec![];
    for group in svg.split(r#"data-panel=""#).skip(1) {
        let Some((rect, rest)) = group.split_once('"') else { continue };
        let r: Vec<f64> = rect.split(' ').filter_map(|v| v.parse().ok()).collect();
        let Ok(rect) = <[f64; 4]>::try_from(r) else { continue };
        let body = rest.split("</g>").next().unwrap_or("");
        let mut pts = vec![];
        for pl in body.split("<polyline ").skip(1) {
            if pl.split("/>").next().unwrap_or("").contains("data-off-scale") {
                continue;
            }
            let list = pl.split(r#" points=""#).nth(1).and_then(|p| p.split('"').next()).unwrap_or("");
            pts.extend(list.split(' ').filter_map(|p| {
                let (x, y) = p.split_once(',')?;
                Some((x.parse().ok()?, y.parse().ok()?))
            }));
        }
        for c in body.split("<circle cx=\"").skip(1) {
            let x = c.split('"').next().and_then(|v| v.parse().ok());
            let y = c.split("cy=\"").nth(1).and_then(|v| v.split('"').next()).and_then(|v| v.parse().ok());
            if let (Some(x), Some(y)) = (x, y) {
                pts.push((x, y));
            }
        }
        out.push((rect, pts));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The distance of `p` from the polyline `line`.
    fn distance(p: (f64, f64), line: &[(f64, f64)]) -> f64 {
        line.windows(2).map(|w| segment_distance(p, w[0], w[1])).fold(f64::INFINITY, f64::min)
    }

    /// A straight run keeps its two ends; a curve, a step and noise keep what they need: every
    /// point of the original within the tolerance of the simplified line, in order, ends kept.
    #[test]
    fn simplified_lines_stay_within_the_tolerance() {
        let straight: Vec<_> = (0..1000).map(|i| (i as f64 * 0.4, 100.0 + i as f64 * 0.1)).collect();
        assert_eq!(simplified(&straight, SIMPLIFY_PX), vec![straight[0], straight[999]]);
        let curve: Vec<_> = (0..3000).map(|i| (i as f64 * 0.4, 500.0 * (i as f64 * 0.004).sin())).collect();
        let step: Vec<_> = (0..500).map(|i| (i as f64, if i < 250 { 0.0 } else { 40.0 })).collect();
        let mut seed = 7u64;
        let noise: Vec<_> = (0..800)
            .map(|i| {
                seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
                (i as f64 * 0.4, (seed >> 11) as f64 / (1u64 << 53) as f64 * 30.0)
            })
            .collect();
        for (name, line) in [("curve", &curve), ("step", &step), ("noise", &noise), ("two points", &curve[..2].to_vec())] {
            let kept = simplified(line, SIMPLIFY_PX);
            assert_eq!((kept[0], kept[kept.len() - 1]), (line[0], line[line.len() - 1]), "{name}: the ends");
            assert!(kept.windows(2).all(|w| w[0].0 <= w[1].0), "{name}: out of order");
            let worst = line.iter().map(|p| distance(*p, &kept)).fold(0.0, f64::max);
            assert!(worst <= SIMPLIFY_PX, "{name}: a point {worst} px from the simplified line");
        }
        assert!(simplified(&curve, SIMPLIFY_PX).len() < curve.len() / 4, "a smooth curve keeps most of its points");
    }
}
