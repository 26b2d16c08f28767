//! The figures of the paper's Sec. V (Figs. 2-14) for one case (a scenario and its limits), the
//! finite-time scheme and the backstepping baseline side by side as the paper shows them, in PNG
//! and SVG. Without disturbances: Figs. 2-7; with: Figs. 8-14 (Fig. 10, `e_r`, exists only there;
//! it is drawn for both cases here).
//!
//! | file | paper | content |
//! |---|---|---|
//! | `fig02_trajectory` / `fig08_trajectory` | 2, 8 | 3-D trajectory against the reference |
//! | `fig03_position` / `fig09_position` | 3, 9 | `r1, r2, r3` against `r_d` |
//! | `fig10_position_error` | 10 | `e_r` components |
//! | `fig04_velocity_error` / `fig11_velocity_error` | 4, 11 | `e_v` components |
//! | `fig05_attitude_error` / `fig12_attitude_error` | 5, 12 | `e_q` and `e_omega` |
//! | `fig06_observer_error` / `fig13_observer_error` | 6, 13 | `r~` and `v~` |
//! | `fig06_observer_convergence` / `fig13_observer_convergence` | (6, 13) | `V_ob` (C.1) of observer (42) and `||r~||`, `||v~||` of both observers, log axes: the finite-time convergence |
//! | `fig07_control` / `fig14_control` | 7, 14 | `tau1` and `tau2` (applied) |

use std::path::Path;

use anyhow::Context;

use super::figures::{SeriesPanel, paths_3d, series_panels, thin};
use crate::experiment::Outcome;
use crate::log::Sample;
use crate::output::OutDir;

type Getter = fn(&Sample) -> [f64; 3];

/// One panel of the three components `get` picks from a scheme's samples.
fn panel(scheme: &str, s: &[Sample], what: &str, unit: &str, get: Getter, names: [&str; 3]) -> SeriesPanel {
    SeriesPanel {
        title: format!("{what}, {scheme}"),
        ylabel: unit.to_string(),
        log_y: false,
        lines: (0..3).map(|i| (names[i].to_string(), s.iter().map(|x| (x.t, get(x)[i])).collect())).collect(),
    }
}

/// One such panel per scheme.
fn components(runs: &[(&str, Vec<Sample>)], what: &str, unit: &str, get: Getter, names: [&str; 3]) -> Vec<SeriesPanel> {
    runs.iter().map(|(scheme, s)| panel(scheme, s, what, unit, get, names)).collect()
}

/// Prefix the panels' titles with (a), (b), ... as in the paper.
fn letter(panels: &mut [SeriesPanel]) {
    for (i, p) in panels.iter_mut().enumerate() {
        p.title = format!("({}) {}", (b'a' + i as u8) as char, p.title);
    }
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
) -> anyhow::Result<()> {
    let runs: Vec<(&str, Vec<Sample>)> =
        [("finite-time", ft), ("backstepping", bs)].iter().map(|(n, o)| (*n, thin(&o.log, 3000))).collect();
    let sc = &ft.spec.scenario;
    let nums = if disturbed { [8, 9, 10, 11, 12, 13, 14] } else { [2, 3, 10, 4, 5, 6, 7] };
    // each figure drawn once, as SVG; the PNG is that SVG rasterised
    let both = |stem: &str, f: &dyn Fn(&Path) -> anyhow::Result<()>| -> anyhow::Result<()> {
        let svg = dir.join(format!("{stem}.svg"));
        out.put(&svg, f)?;
        let text = std::fs::read_to_string(out.root().join(&svg)).with_context(|| format!("reading back {}", svg.display()))?;
        out.put(dir.join(format!("{stem}.png")), |p| super::raster::write_png(&text, p))
    };
    let title = |fig: u32, what: &str| {
        format!("Fig. {fig}: {what}; {case}, {plant} plant; finite-time (42), (46), (47) and backstepping (48)-(50)")
    };

    // Figs. 2 / 8: 3-D trajectory
    let refpts: Vec<_> =
        (0..=3000).map(|k| crate::reference::Reference::at(&sc.reference, sc.duration_s * k as f64 / 3000.0).r_d).collect();
    let paths: Vec<(&str, Vec<_>)> = runs.iter().map(|(n, s)| (*n, s.iter().map(|x| x.x.r).collect())).collect();
    both(&format!("fig{:02}_trajectory", nums[0]), &|p| {
        paths_3d(p, &title(nums[0], "3-D trajectory against the reference (51)"), Some(("reference r_d", refpts.clone())), &paths)
    })?;

    // Figs. 3 / 9: position components against the reference
    let pos: Vec<SeriesPanel> = (0..3)
        .map(|i| {
            let mut lines: Vec<(String, Vec<(f64, f64)>)> =
                vec![("reference r_d".into(), runs[0].1.iter().map(|x| (x.t, x.r_d[i])).collect())];
            lines.extend(runs.iter().map(|(n, s)| (n.to_string(), s.iter().map(|x| (x.t, x.x.r[i])).collect())));
            SeriesPanel {
                title: format!("({}) r{}", ["a", "b", "c"][i], i + 1),
                ylabel: format!("r{} (m)", i + 1),
                log_y: false,
                lines,
            }
        })
        .collect();
    both(&format!("fig{:02}_position", nums[1]), &|p| series_panels(p, &title(nums[1], "position r against r_d"), &pos, 1))?;

    // Fig. 10: position error components
    let mut er = components(&runs, "e_r", "e_r (m)", |x| [x.e_r.x, x.e_r.y, x.e_r.z], ["e_r1", "e_r2", "e_r3"]);
    letter(&mut er);
    both("fig10_position_error", &|p| series_panels(p, &title(10, "position tracking error e_r"), &er, 2))?;

    // Figs. 4 / 11: velocity error components
    let mut ev = components(&runs, "e_v", "e_v (m/s)", |x| [x.e_v.x, x.e_v.y, x.e_v.z], ["e_v1", "e_v2", "e_v3"]);
    letter(&mut ev);
    both(&format!("fig{:02}_velocity_error", nums[3]), &|p| {
        series_panels(p, &title(nums[3], "translational velocity error e_v"), &ev, 2)
    })?;

    // Figs. 5 / 12: attitude and angular-rate errors, (a) e_q FT (b) e_w FT (c) e_q BS (d) e_w BS
    let mut att = vec![];
    for (n, s) in &runs {
        att.push(SeriesPanel {
            title: format!("e_q, {n}"),
            ylabel: "e_q (-)".into(),
            log_y: false,
            lines: ["e_eta", "e_eps1", "e_eps2", "e_eps3"]
                .iter()
                .enumerate()
                .map(|(i, l)| (l.to_string(), s.iter().map(|x| (x.t, x.e_q.as_vector4()[i])).collect()))
                .collect(),
        });
        att.push(SeriesPanel {
            title: format!("e_omega, {n}"),
            ylabel: "e_omega (rad/s)".into(),
            log_y: false,
            lines: (0..3).map(|i| (format!("e_omega{}", i + 1), s.iter().map(|x| (x.t, x.e_w[i])).collect())).collect(),
        });
    }
    letter(&mut att);
    both(&format!("fig{:02}_attitude_error", nums[4]), &|p| {
        series_panels(p, &title(nums[4], "attitude error e_q and angular-rate error e_omega"), &att, 2)
    })?;

    // Figs. 6 / 13: observer errors
    let mut obs = vec![];
    for ((n, s), eq) in runs.iter().zip(["observer (42)", "observer (50)"]) {
        obs.push(panel(
            n,
            s,
            &format!("r~ of {eq}"),
            "r~ (m)",
            |x| x.r_tilde().map_or([f64::NAN; 3], |v| [v.x, v.y, v.z]),
            ["r~1", "r~2", "r~3"],
        ));
        obs.push(panel(
            n,
            s,
            &format!("v~ of {eq}"),
            "v~ (m/s)",
            |x| x.v_tilde().map_or([f64::NAN; 3], |v| [v.x, v.y, v.z]),
            ["v~1", "v~2", "v~3"],
        ));
    }
    letter(&mut obs);
    both(&format!("fig{:02}_observer_error", nums[5]), &|p| {
        series_panels(p, &title(nums[5], "observation errors r~ and v~"), &obs, 2)
    })?;

    // Figs. 6 / 13, continued: the observer's finite-time convergence on log axes: V_ob (C.1) of
    // the finite-time observer (42)-(44) (with the nominal model and Table I's gains the scheme
    // used), and the norms of both observers' errors
    let g = &sc.scheme.finite_time;
    let ob = crate::observer::FtObserver::new(g.l1, g.l2, g.alpha1.value(), &ft.spec.nominal);
    let m1 = ft.spec.nominal.m1;
    let v_ob: Vec<(f64, f64)> = runs[0]
        .1
        .iter()
        .filter_map(|x| {
            let (rt, vt) = (x.r_tilde()?, x.v_tilde()?);
            Some((x.t, ob.lyapunov(&rt, &(x.x.q.rot() * m1.component_mul(&vt)))))
        })
        .collect();
    let norms = |what: &str, get: fn(&Sample) -> Option<f64>| -> Vec<(String, Vec<(f64, f64)>)> {
        runs.iter()
            .zip(["observer (42)", "observer (50)"])
            .map(|((n, s), eq)| (format!("{n}: {eq} {what}"), s.iter().filter_map(|x| Some((x.t, get(x)?))).collect()))
            .collect()
    };
    let conv = vec![
        SeriesPanel {
            title: "(a) V_ob (C.1) of observer (42), finite-time scheme".into(),
            ylabel: "V_ob".into(),
            log_y: true,
            lines: vec![("V_ob".into(), v_ob)],
        },
        SeriesPanel {
            title: "(b) ||r~||, both observers".into(),
            ylabel: "||r~|| (m)".into(),
            log_y: true,
            lines: norms("||r~||", |x| x.r_tilde().map(|v| v.norm())),
        },
        SeriesPanel {
            title: "(c) ||v~||, both observers".into(),
            ylabel: "||v~|| (m/s)".into(),
            log_y: true,
            lines: norms("||v~||", |x| x.v_tilde().map(|v| v.norm())),
        },
    ];
    both(&format!("fig{:02}_observer_convergence", nums[5]), &|p| {
        series_panels(p, &title(nums[5], "observer convergence on log axes, V_ob and the error norms"), &conv, 1)
    })?;

    // Figs. 7 / 14: applied control
    let mut ctl = vec![];
    for (n, s) in &runs {
        ctl.push(panel(
            n,
            s,
            "tau1 (applied)",
            "tau1 (N)",
            |x| [x.tau_app.force.x, x.tau_app.force.y, x.tau_app.force.z],
            ["tau11", "tau12", "tau13"],
        ));
        ctl.push(panel(
            n,
            s,
            "tau2 (applied)",
            "tau2 (N m)",
            |x| [x.tau_app.moment.x, x.tau_app.moment.y, x.tau_app.moment.z],
            ["tau21", "tau22", "tau23"],
        ));
    }
    letter(&mut ctl);
    both(&format!("fig{:02}_control", nums[6]), &|p| {
        series_panels(p, &title(nums[6], "control forces tau1 and moments tau2"), &ctl, 2)
    })?;
    Ok(())
}
