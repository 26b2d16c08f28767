//! The figures of the paper's Sec. V (Figs. 2-14) for one case (a scenario and its limits), the
//! finite-time scheme and the backstepping baseline side by side as the paper shows them, in PNG
//! and SVG. Without disturbances: Figs. 2-7; with: Figs. 8-14 (Fig. 10, `e_r`, exists only there;
//! it is drawn for both cases here).
//!
//! Where the paper draws a signal's components over the whole run on linear axes, each scheme
//! gets two panels here: the components on linear axes over the first seconds (the transient,
//! as the paper shows it), and their magnitudes on log axes over the whole run (where the
//! finite-time convergence and the tail error can be read: the errors span six decades). The
//! error figures end with the norms of both schemes on one log panel, which is where the
//! paper's two claims, faster settling and a smaller tail error, are seen. Every figure keeps
//! one colour per scheme ([`crate::outputs::report::style`]): finite-time blue, backstepping vermilion, the
//! reference black; a scheme's components are its colour's shades, told apart by dash.
//!
//! | file | paper | content |
//! |---|---|---|
//! | `fig02_trajectory` / `fig08_trajectory` | 2, 8 | 3-D trajectory against the reference |
//! | `fig03_position` / `fig09_position` | 3, 9 | `r₁, r₂, r₃` against `r_d`, whole run and first seconds |
//! | `fig10_position_error` | 10 | `e_r` components, and `‖e_r‖` of both schemes |
//! | `fig04_velocity_error` / `fig11_velocity_error` | 4, 11 | `e_v` components, and `‖e_v‖` of both |
//! | `fig05_attitude_error` / `fig12_attitude_error` | 5, 12 | `e_q` and `e_ω`, and `‖e_ε‖`, `‖e_ω‖` of both |
//! | `fig06_observer_error` / `fig13_observer_error` | 6, 13 | `r̃` and `ṽ` components |
//! | `fig06_observer_convergence` / `fig13_observer_convergence` | (6, 13) | `V_ob` (C.1) of observer (42) and `‖r̃‖`, `‖ṽ‖` of both observers, log axes: the finite-time convergence |
//! | `fig07_control` / `fig14_control` | 7, 14 | `τ₁` and `τ₂`, commanded and applied, with the limits |

use crate::outputs::error::WriteError;
use std::path::Path;


use crate::outputs::report::figures::{Panel, panels, paths_3d, thin};
use crate::outputs::report::style::{Dash, Line, REFERENCE, component, scheme_colour};
use crate::sim::experiment::Outcome;
use crate::sim::log::Sample;
use crate::io::output::OutDir;

type Getter = fn(&Sample) -> Option<Vec<f64>>;

/// The names of a signal's magnitudes on the log axis, and the magnitude of component `k` of
/// value `v`.
type Magnitude<'a> = (&'a [&'a str], fn(usize, f64) -> f64);

/// The seconds the linear zoom shows: the first 10 % of the run, at most 10 s.
fn zoom_s(duration: f64) -> f64 {
    (0.1 * duration).min(10.0)
}

/// A signal of a scheme's samples: its components' names and how to get them.
struct Signal<'a> {
    what: &'a str,
    unit: &'a str,
    names: &'a [&'a str],
    get: Getter,
}

/// The lines of `sig`'s components of scheme `scheme`, component `k` of value `v` drawn as
/// `f(k, v)`.
fn component_lines(scheme: &str, s: &[Sample], sig: &Signal<'_>, f: fn(usize, f64) -> f64) -> Vec<Line> {
    let base = scheme_colour(scheme);
    sig.names
        .iter()
        .enumerate()
        .map(|(k, name)| {
            let (colour, dash) = component(base, k);
            let pts = s.iter().filter_map(|x| Some((x.t, f(k, *(sig.get)(x)?.get(k)?)))).collect();
            Line::new(*name, colour, pts).dashed(dash)
        })
        .collect()
}

/// The two panels of `sig` for one scheme: components on linear axes over the first `zoom` s,
/// and magnitudes (`mag`, `|x|` by default) on log axes over the whole run.
fn pair(scheme: &str, s: &[Sample], sig: &Signal<'_>, zoom: f64, mag: Option<Magnitude<'_>>) -> [Panel; 2] {
    let lin = Panel::over_time(
        format!("{} of {scheme}, first {zoom} s", sig.what),
        format!("{} ({})", sig.what, sig.unit),
        false,
        component_lines(scheme, s, sig, |_, v| v),
    )
    .zoomed(0.0, zoom);
    let (names, f): Magnitude<'_> = mag.unwrap_or((sig.names, |_, v| v.abs()));
    let mag_sig = Signal { names, ..*sig };
    let log = Panel::over_time(
        format!("|{}| of {scheme}, whole run, log axis", sig.what),
        format!("|{}| ({})", sig.what, sig.unit),
        true,
        component_lines(scheme, s, &mag_sig, f),
    );
    [lin, log]
}

/// A log panel of a norm for each scheme.
fn norms(runs: &[(&str, Vec<Sample>)], what: &str, unit: &str, f: fn(&Sample) -> Option<f64>) -> Panel {
    Panel::over_time(
        format!("{what}, both schemes, log axis"),
        format!("{what} ({unit})"),
        true,
        runs.iter()
            .map(|(n, s)| Line::new(*n, scheme_colour(n), s.iter().filter_map(|x| Some((x.t, f(x)?))).collect()))
            .collect(),
    )
}

/// Prefix the panels' titles with (a), (b), ... as in the paper.
fn letter(panels: &mut [Panel]) {
    for (i, p) in panels.iter_mut().enumerate() {
        p.title = format!("({}) {}", (b'a' + i as u8) as char, p.title);
    }
}

fn v3(v: nalgebra::Vector3<f64>) -> Vec<f64> {
    vec![v.x, v.y, v.z]
}

/// Write Figs. 2-14 of the case `case` on the plant `plant` (both named in every title) into `dir`
/// of `out` for `ft` (the finite-time scheme) and `bs` (the
/// baseline): `disturbed` selects the paper's numbering (2-7 or 8-14).
pub fn write(
    out: &OutDir,
    dir: &Path,
    case: &str,
    plant: &str,
    ft: &Outcome,
    bs: &Outcome,
    disturbed: bool,
) -> Result<(), WriteError> {
    let runs: Vec<(&str, Vec<Sample>)> =
        [("finite-time", ft), ("backstepping", bs)].iter().map(|(n, o)| (*n, thin(&o.log, 3000))).collect();
    let sc = &ft.spec.scenario;
    let zoom = zoom_s(sc.duration_s);
    let nums = if disturbed { [8, 9, 10, 11, 12, 13, 14] } else { [2, 3, 10, 4, 5, 6, 7] };
    // each figure drawn once, as SVG; the PNG is that SVG rasterised
    let both = |stem: &str, f: &dyn Fn(&Path) -> Result<(), WriteError>| -> Result<(), WriteError> {
        let svg = dir.join(format!("{stem}.svg"));
        out.put(&svg, f)?;
        let text = std::fs::read_to_string(out.root().join(&svg)).map_err(|e| WriteError::File { path: format!("{} (reading it back)", svg.display()), cause: e })?;
        out.put(dir.join(format!("{stem}.png")), |p| crate::outputs::report::raster::write_png(&text, p))
    };
    let title = |fig: u32, what: &str| {
        format!("Fig. {fig}: {what}; {case}, {plant} plant; finite-time (42), (46), (47) and backstepping (48)–(50)")
    };
    let cell = (700, 330);

    // Figs. 2 / 8: 3-D trajectory
    let refpts: Vec<_> =
        (0..=3000).map(|k| crate::gnc::reference::Reference::at(&sc.reference, sc.duration_s * k as f64 / 3000.0).r_d).collect();
    let paths: Vec<(&str, Vec<_>)> = runs.iter().map(|(n, s)| (*n, s.iter().map(|x| x.x.r).collect())).collect();
    both(&format!("fig{:02}_trajectory", nums[0]), &|p| {
        paths_3d(p, &title(nums[0], "3-D trajectory against the reference (51)"), Some(("reference r_d", refpts.clone())), &paths)
    })?;

    // Figs. 3 / 9: position components against the reference, whole run and the first seconds
    let mut pos = vec![];
    for i in 0..3 {
        let mut lines = vec![Line::new("reference r_d", REFERENCE, runs[0].1.iter().map(|x| (x.t, x.r_d[i])).collect())];
        lines.extend(runs.iter().map(|(n, s)| Line::new(*n, scheme_colour(n), s.iter().map(|x| (x.t, x.x.r[i])).collect())));
        let sub = ["₁", "₂", "₃"][i];
        pos.push(Panel::over_time(format!("r{sub}, whole run"), format!("r{sub} (m)"), false, lines.clone()));
        pos.push(Panel::over_time(format!("r{sub}, first {zoom} s"), format!("r{sub} (m)"), false, lines).zoomed(0.0, zoom));
    }
    letter(&mut pos);
    both(&format!("fig{:02}_position", nums[1]), &|p| {
        panels(p, &title(nums[1], "position r against the reference r_d"), &pos, 2, cell)
    })?;

    // the error figures: per scheme the components (first seconds) and their magnitudes (log),
    // then the norms of both schemes
    let error_fig = |signals: &[(Signal<'_>, Option<Magnitude<'_>>)], tail: Vec<Panel>| {
        let mut p = vec![];
        for (n, s) in &runs {
            for (sig, mag) in signals {
                p.extend(pair(n, s, sig, zoom, *mag));
            }
        }
        p.extend(tail);
        letter(&mut p);
        p
    };

    // Fig. 10: position error
    let e_r = Signal { what: "e_r", unit: "m", names: &["e_r₁", "e_r₂", "e_r₃"], get: |x| Some(v3(x.e_r)) };
    let er = error_fig(&[(e_r, None)], vec![norms(&runs, "‖e_r‖", "m", |x| Some(x.e_r.norm()))]);
    both("fig10_position_error", &|p| panels(p, &title(10, "position tracking error e_r"), &er, 2, cell))?;

    // Figs. 4 / 11: velocity error
    let e_v = Signal { what: "e_v", unit: "m/s", names: &["e_v₁", "e_v₂", "e_v₃"], get: |x| Some(v3(x.e_v)) };
    let ev = error_fig(&[(e_v, None)], vec![norms(&runs, "‖e_v‖", "m/s", |x| Some(x.e_v.norm()))]);
    both(&format!("fig{:02}_velocity_error", nums[3]), &|p| {
        panels(p, &title(nums[3], "translational velocity error e_v"), &ev, 2, cell)
    })?;

    // Figs. 5 / 12: attitude error e_q = (e_η, e_ε) and angular-rate error e_ω
    let e_q = Signal {
        what: "e_q",
        unit: "−",
        names: &["e_η", "e_ε₁", "e_ε₂", "e_ε₃"],
        get: |x| Some(x.e_q.as_vector4().iter().copied().collect()),
    };
    // e_η = ±1 is the same attitude: its line on the log axis is 1 − |e_η|
    let e_q_mag: Magnitude<'_> =
        (&["1 − |e_η|", "|e_ε₁|", "|e_ε₂|", "|e_ε₃|"], |k, v| if k == 0 { 1.0 - v.abs() } else { v.abs() });
    let e_w = Signal { what: "e_ω", unit: "rad/s", names: &["e_ω₁", "e_ω₂", "e_ω₃"], get: |x| Some(v3(x.e_w)) };
    let att = error_fig(
        &[(e_q, Some(e_q_mag)), (e_w, None)],
        vec![norms(&runs, "‖e_ε‖", "−", |x| Some(x.e_q.eps.norm())), norms(&runs, "‖e_ω‖", "rad/s", |x| Some(x.e_w.norm()))],
    );
    both(&format!("fig{:02}_attitude_error", nums[4]), &|p| {
        panels(p, &title(nums[4], "attitude error e_q and angular-rate error e_ω"), &att, 2, cell)
    })?;

    // Figs. 6 / 13: observer errors (finite-time: observer (42); backstepping: observer (50))
    let r_t = Signal { what: "r̃", unit: "m", names: &["r̃₁", "r̃₂", "r̃₃"], get: |x| x.r_tilde().map(v3) };
    let v_t = Signal { what: "ṽ", unit: "m/s", names: &["ṽ₁", "ṽ₂", "ṽ₃"], get: |x| x.v_tilde().map(v3) };
    let obs = error_fig(&[(r_t, None), (v_t, None)], vec![]);
    both(&format!("fig{:02}_observer_error", nums[5]), &|p| {
        panels(p, &title(nums[5], "observation errors r̃ and ṽ of observers (42) and (50)"), &obs, 2, cell)
    })?;

    // Figs. 6 / 13, continued: the observer's finite-time convergence on log axes: V_ob (C.1) of
    // the finite-time observer (42)-(44) (with the nominal model and Table I's gains the scheme
    // used), and the norms of both observers' errors
    let g = &sc.scheme.finite_time;
    let ob = crate::gnc::observer::FtObserver::new(g.l1, g.l2, g.alpha1.value(), &ft.spec.nominal);
    let m1 = ft.spec.nominal.m1;
    let v_ob: Vec<(f64, f64)> = runs[0]
        .1
        .iter()
        .filter_map(|x| {
            let (rt, vt) = (x.r_tilde()?, x.v_tilde()?);
            Some((x.t, ob.lyapunov(&rt, &(x.x.q.rot() * m1.component_mul(&vt)))))
        })
        .collect();
    let observers = |what: &str, unit: &str, get: fn(&Sample) -> Option<f64>| {
        let mut p = norms(&runs, what, unit, get);
        for (l, eq) in p.lines.iter_mut().zip(["observer (42)", "observer (50)"]) {
            l.label = format!("{}: {eq}", l.label);
        }
        p.title = format!("{what}, both observers, log axis");
        p
    };
    let mut conv = vec![
        Panel::over_time(
            "V_ob (C.1) of observer (42), finite-time scheme, log axis",
            "V_ob",
            true,
            vec![Line::new("V_ob", scheme_colour("finite-time"), v_ob)],
        ),
        observers("‖r̃‖", "m", |x| x.r_tilde().map(|v| v.norm())),
        observers("‖ṽ‖", "m/s", |x| x.v_tilde().map(|v| v.norm())),
    ];
    letter(&mut conv);
    both(&format!("fig{:02}_observer_convergence", nums[5]), &|p| {
        panels(p, &title(nums[5], "observer convergence, V_ob and the error norms"), &conv, 1, (1000, 330))
    })?;

    // Figs. 7 / 14: control, commanded (dotted) and applied (solid), with the limits
    let t_end = sc.duration_s;
    let limit_lines = |l: Option<f64>, unit: &str, x1: f64| -> Vec<Line> {
        let per_axis = sc.limits.mode == crate::gnc::control::SaturationMode::PerAxis;
        match l {
            Some(l) if per_axis => {
                vec![Line::limit(format!("limit ±{l} {unit} per axis"), l, 0.0, x1), Line::limit("", -l, 0.0, x1)]
            }
            // a limit on the norm bounds each component by the same value
            Some(l) => vec![Line::limit(format!("limit ‖·‖ ≤ {l} {unit}"), l, 0.0, x1), Line::limit("", -l, 0.0, x1)],
            None => vec![],
        }
    };
    let mut ctl = vec![];
    for (n, s) in &runs {
        let base = scheme_colour(n);
        for (what, unit, sub, lim, get) in [
            (
                "τ₁",
                "N",
                "τ₁",
                sc.limits.force_n,
                (|x: &Sample, c: bool| v3(if c { x.tau_cmd.force } else { x.tau_app.force })) as fn(&Sample, bool) -> Vec<f64>,
            ),
            ("τ₂", "N m", "τ₂", sc.limits.moment_nm, |x: &Sample, c: bool| {
                v3(if c { x.tau_cmd.moment } else { x.tau_app.moment })
            }),
        ] {
            for zoomed in [true, false] {
                let mut lines = vec![];
                for k in 0..3 {
                    let (colour, _) = component(base, k);
                    lines.push(Line::new(
                        format!("{sub}{} applied", ["₁", "₂", "₃"][k]),
                        colour,
                        s.iter().map(|x| (x.t, get(x, false)[k])).collect(),
                    ));
                    lines.push(
                        Line::new(
                            format!("{sub}{} commanded", ["₁", "₂", "₃"][k]),
                            component(colour, 2).0,
                            s.iter().map(|x| (x.t, get(x, true)[k])).collect(),
                        )
                        .dashed(Dash::Dotted)
                        .off_scale(),
                    );
                }
                lines.extend(limit_lines(lim, unit, t_end));
                let p = if zoomed {
                    Panel::over_time(format!("{what} of {n}, first {zoom} s"), format!("{what} ({unit})"), false, lines)
                        .zoomed(0.0, zoom)
                } else {
                    Panel::over_time(format!("{what} of {n}, whole run"), format!("{what} ({unit})"), false, lines)
                };
                ctl.push(p);
            }
        }
    }
    letter(&mut ctl);
    both(&format!("fig{:02}_control", nums[6]), &|p| {
        panels(p, &title(nums[6], "control forces τ₁ and moments τ₂, commanded and applied, with the limits"), &ctl, 2, cell)
    })?;
    Ok(())
}
