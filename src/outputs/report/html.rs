//! `report.html`: one self-contained page beside a `report.md` (or the main job's
//! `summary.md`): the markdown's text and tables as HTML (pulldown-cmark), then interactive
//! plots of every run (dygraphs 2.2.1, vendored in `vendor/dygraphs-2.2.1/` and inlined, so the
//! page needs no network): drag to zoom, double-click to reset, log axes where the values span
//! decades, one colour per scheme as in the figures ([`super::style`]), the legend above each
//! plot (never over the data).
//!
//! The plots' data is embedded as JSON (`<script type="application/json" id="ftauv-data">`, in
//! single precision: 7 significant digits). The page reports on itself for tests and readers:
//! `#ftauv-status` carries `data-plots` (how many plots), `data-rendered` (how many dygraphs
//! drew) and `data-errors` (script errors caught), and says so in words.

use std::fmt::Write as _;

use serde::Serialize;

use super::figures::thin;
use super::style::{colour_of, hex, scheme_colour};
use crate::sim::log::{Log, Sample};

const DYGRAPH_JS: &str = include_str!("../../../vendor/dygraphs-2.2.1/dygraph.min.js");
const DYGRAPH_CSS: &str = include_str!("../../../vendor/dygraphs-2.2.1/dygraph.min.css");

/// One line of a plot.
#[derive(Clone, Debug, Serialize)]
pub struct Series {
    /// Legend name.
    pub name: String,
    /// `#RRGGBB`.
    pub colour: String,
    /// x values (sorted ascending).
    pub x: Vec<f32>,
    /// y values (`null` where missing).
    pub y: Vec<Option<f32>>,
}

/// One interactive plot.
#[derive(Clone, Debug, Serialize)]
pub struct Plot {
    /// Section it is listed under.
    pub section: String,
    /// Title.
    pub title: String,
    /// x-axis label.
    pub xlabel: String,
    /// y-axis label.
    pub ylabel: String,
    /// Logarithmic x axis.
    pub logx: bool,
    /// Logarithmic y axis.
    pub logy: bool,
    /// Drawn as steps (an empirical distribution), else as lines.
    pub step: bool,
    /// The lines.
    pub series: Vec<Series>,
}

fn finite(v: f64) -> Option<f32> {
    v.is_finite().then_some(v as f32)
}

/// The plots of one case: each error norm (log axis) and the applied force's norm, one line per
/// run (scheme), from the runs' logs thinned to at most 1500 points.
pub fn case_plots(section: &str, runs: &[(&str, &Log)]) -> Vec<Plot> {
    let thinned: Vec<(&str, Vec<Sample>)> = runs.iter().map(|(n, l)| (*n, thin(l, 1500))).collect();
    let plot = |title: &str, ylabel: &str, logy: bool, f: fn(&Sample) -> Option<f64>| Plot {
        section: section.to_string(),
        title: format!("{title}, {section}"),
        xlabel: "t (s)".into(),
        ylabel: ylabel.into(),
        logx: false,
        logy,
        step: false,
        series: thinned
            .iter()
            .enumerate()
            .map(|(i, (n, s))| Series {
                name: n.to_string(),
                colour: hex(colour_of(n, i)),
                x: s.iter().map(|x| x.t as f32).collect(),
                y: s.iter().map(|x| f(x).and_then(finite).filter(|v| !logy || *v > 0.0)).collect(),
            })
            .collect(),
    };
    vec![
        plot("position error ‖e_r‖", "‖e_r‖ (m)", true, |s| Some(s.e_r.norm())),
        plot("attitude error ‖e_ε‖", "‖e_ε‖ (−)", true, |s| Some(s.e_q.eps.norm())),
        plot("velocity error ‖e_v‖", "‖e_v‖ (m/s)", true, |s| Some(s.e_v.norm())),
        plot("angular-rate error ‖e_ω‖", "‖e_ω‖ (rad/s)", true, |s| Some(s.e_w.norm())),
        plot("observer position error ‖r̃‖", "‖r̃‖ (m)", true, |s| s.r_tilde().map(|v| v.norm())),
        plot("applied force ‖τ₁‖", "‖τ₁‖ (N)", false, |s| Some(s.tau_app.force.norm())),
    ]
}

/// The empirical distribution of `values` (finite ones) as a step line over `[0, 1]` of all
/// `n` draws (a value that is missing counts as not reached).
pub(crate) fn ecdf(name: &str, values: &[f64], n: usize) -> Series {
    let mut v: Vec<f64> = values.iter().copied().filter(|x| x.is_finite()).collect();
    v.sort_by(f64::total_cmp);
    let (mut x, mut y) = (vec![], vec![]);
    for (k, val) in v.iter().enumerate() {
        x.push(*val as f32);
        y.push(Some((k + 1) as f32 / n.max(1) as f32));
    }
    Series { name: name.to_string(), colour: hex(scheme_colour(name)), x, y }
}

fn escape(s: &str) -> String {
    s.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;").replace('"', "&quot;")
}

const SCRIPT: &str = r#"
(function () {
  var status = document.getElementById('ftauv-status');
  var errors = [];
  function report() {
    status.dataset.errors = String(errors.length);
    status.textContent = status.dataset.rendered + ' of ' + status.dataset.plots + ' plots drawn' +
      (errors.length ? '; errors: ' + errors.join('; ') : '') + '. Drag to zoom, double-click to reset.';
  }
  window.addEventListener('error', function (e) { errors.push(String(e.message)); report(); });
  // a log axis's tick: plain between 0.01 and 10^4, else 1e-5 style
  function tick(v) {
    var a = Math.abs(v);
    return (a >= 0.01 && a < 1e4) || a === 0 ? String(+v.toPrecision(2)) : v.toExponential(0);
  }
  function axes(p) {
    var x = { logscale: p.logx }, y = { axisLabelWidth: 64 };
    if (p.logx) { x.axisLabelFormatter = tick; }
    if (p.logy) { y.axisLabelFormatter = tick; }
    return { x: x, y: y };
  }
  var plots = JSON.parse(document.getElementById('ftauv-data').textContent);
  var rendered = 0;
  plots.forEach(function (p, k) {
    try {
      // one row per distinct x, a column per series (null where a series has no point)
      var xs = [];
      p.series.forEach(function (s) { s.x.forEach(function (x) { xs.push(x); }); });
      xs.sort(function (a, b) { return a - b; });
      var ux = xs.filter(function (x, i) { return i === 0 || x !== xs[i - 1]; });
      var at = new Map(ux.map(function (x, i) { return [x, i]; }));
      var rows = ux.map(function (x) { var r = [x]; p.series.forEach(function () { r.push(null); }); return r; });
      p.series.forEach(function (s, j) {
        s.x.forEach(function (x, i) { rows[at.get(x)][j + 1] = s.y[i]; });
      });
      new Dygraph(document.getElementById('plot-' + k), rows, {
        labels: ['x'].concat(p.series.map(function (s) { return s.name; })),
        colors: p.series.map(function (s) { return s.colour; }),
        title: p.title, xlabel: p.xlabel, ylabel: p.ylabel,
        logscale: p.logy,
        axes: axes(p),
        labelsDiv: document.getElementById('legend-' + k), legend: 'always',
        connectSeparatedPoints: true, stepPlot: p.step, strokeWidth: 1.5, highlightCircleSize: 3,
        drawCallback: function (g, initial) {
          if (initial) { rendered += 1; status.dataset.rendered = String(rendered); report(); }
        }
      });
    } catch (e) { errors.push(p.title + ': ' + e); report(); }
  });
  status.dataset.done = '1';
  report();
})();
"#;

/// The page: `title`, the markdown `markdown` as HTML, and `plots` (grouped by section; none:
/// no plots section), with `footer` (what produced it) at the end.
pub fn page(title: &str, markdown: &str, plots: &[Plot], footer: &str) -> Result<String, crate::outputs::error::WriteError> {
    let mut body = String::new();
    let opts = pulldown_cmark::Options::ENABLE_TABLES;
    pulldown_cmark::html::push_html(&mut body, pulldown_cmark::Parser::new_ext(markdown, opts));
    let mut plots_html = String::new();
    let mut section = None;
    for (k, p) in plots.iter().enumerate() {
        if section != Some(&p.section) {
            let _ = writeln!(plots_html, "<h3>{}</h3>", escape(&p.section));
            section = Some(&p.section);
        }
        let _ = writeln!(
            plots_html,
            r#"<div class="plot"><div class="legend" id="legend-{k}"></div><div class="graph" id="plot-{k}"></div></div>"#
        );
    }
    // a page without plots (the Python studies' reports) has no plots section
    let plots_section = if plots.is_empty() {
        String::new()
    } else {
        format!(
            "<h2 id=\"plots\">Interactive plots</h2>\n<p>Drag across a plot to zoom in (hold shift to pan), double-click to zoom out; the legend above each plot names the values under the cursor.</p>\n{plots_html}"
        )
    };
    // JSON inside <script>: no "</" may end the element early
    let data = serde_json::to_string(plots)?.replace("</", "<\\/");
    Ok(format!(
        r#"<!DOCTYPE html>
<html lang="en">
<head>
<meta charset="utf-8">
<meta name="viewport" content="width=device-width, initial-scale=1">
<meta name="generator" content="ftauv {version} ({git})">
<title>{title}</title>
<style>{css}</style>
<style>
body {{ font-family: "DejaVu Sans", sans-serif; max-width: 1200px; margin: 1em auto; padding: 0 1em; color: #111; }}
table {{ border-collapse: collapse; margin: 0.6em 0; font-size: 0.85em; }}
th, td {{ border: 1px solid #bbb; padding: 2px 6px; text-align: right; }}
th {{ background: #eee; }}
td:first-child, th:first-child {{ text-align: left; }}
code {{ background: #f4f4f4; padding: 0 2px; }}
.plot {{ margin: 0.5em 0 1.5em 0; }}
.graph {{ width: 100%; height: 330px; }}
.legend {{ min-height: 1.4em; font-size: 0.85em; }}
#ftauv-status {{ padding: 0.4em; background: #eef; }}
</style>
</head>
<body>
<h1>{title}</h1>
<p id="ftauv-status" data-plots="{n}" data-rendered="0" data-errors="0" data-done="0">{n} plots: the page's script did not run.</p>
{body}
{plots_section}
<hr>
<p><small>{footer}</small></p>
<script type="application/json" id="ftauv-data">{data}</script>
<script>{js}</script>
<script>{script}</script>
</body>
</html>
"#,
        version = env!("CARGO_PKG_VERSION"),
        git = crate::io::provenance::GIT,
        title = escape(title),
        css = DYGRAPH_CSS,
        n = plots.len(),
        footer = escape(footer),
        js = DYGRAPH_JS,
        script = SCRIPT,
    ))
}
