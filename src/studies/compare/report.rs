//! `compare.json`, `compare.md` and the figures of a [`CompareReport`].

use crate::outputs::error::WriteError;
use std::fmt::Write as _;

use super::verdict::CompareReport;
use super::tolerances::verdict;
use crate::io::output::OutDir;
use crate::outputs::report::figures::{Panel, panels, paths_3d};
use crate::outputs::report::style::{Line, component, other_colour};

fn e(x: f64) -> String {
    format!("{x:.2e}")
}

fn o(x: Option<f64>) -> String {
    x.map_or("-".into(), |v| format!("{v:.2}"))
}

/// The markdown report.
pub fn markdown(r: &CompareReport) -> String {
    let mut s = String::new();
    let t = &r.tolerances;
    let _ = writeln!(s, "# Analytic vs MuJoCo plant: scenario `{}`\n", r.scenario);
    let _ = writeln!(
        s,
        "Tolerances: open loop over {} s at dt = {} s: `callback` within {} m and {} rad, `xfrc` within {} m; closed loop: settle times and tail errors within {} % or {} absolute. **All within tolerance: {}.**\n",
        t.duration_s,
        t.dt,
        t.callback_pos_m,
        t.callback_att_rad,
        t.xfrc_pos_m,
        100.0 * t.closed_loop_rel,
        t.closed_loop_abs,
        verdict(Some(r.all_within_tolerance))
    );
    for k in &r.skipped {
        let _ = writeln!(s, "Not compared: the `{}` coupling: {}.\n", k.coupling.name(), k.reason);
    }
    let _ = writeln!(
        s,
        "## Open loop\n\nSame multi-sine wrench (sized to the scenario's limits) plus the Sec. V-B disturbance (at the scenario's scale), same initial state (the scenario's), both plants in lockstep. Orders: from this dt to the next smaller one.\n"
    );
    let _ = writeln!(
        s,
        "| coupling | dt (s) | max pos (m) | final pos (m) | max att (rad) | max v (m/s) | max omega (rad/s) | order pos | order att | order v | order omega | within tolerance |"
    );
    let _ = writeln!(s, "|---|---|---|---|---|---|---|---|---|---|---|---|");
    for x in &r.open_loop {
        let _ = writeln!(
            s,
            "| {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} |",
            x.coupling.name(),
            x.dt,
            e(x.max_pos_err_m),
            e(x.final_pos_err_m),
            e(x.max_att_err_rad),
            e(x.max_v_err),
            e(x.max_omega_err),
            o(x.order_pos),
            o(x.order_att),
            o(x.order_v),
            o(x.order_omega),
            verdict(x.within_tolerance)
        );
    }
    let _ = writeln!(s, "\n## Which term differs (along the analytic trajectory, same states)\n");
    for b in &r.breakdown {
        let _ = writeln!(
            s,
            "**{}** (dt = {} s, {} states): largest difference in `{}`; acceleration differences up to {} m/s^2 and {} rad/s^2.\n",
            b.coupling.name(),
            b.dt,
            b.samples,
            b.largest,
            e(b.max_v_dot_diff),
            e(b.max_w_dot_diff)
        );
        let _ = writeln!(
            s,
            "| term | max force diff (N) | max moment diff (N m) | max force (N) | max moment (N m) |\n|---|---|---|---|---|"
        );
        for d in &b.terms {
            let _ = writeln!(
                s,
                "| {} | {} | {} | {} | {} |",
                d.term,
                e(d.max_force_diff_n),
                e(d.max_moment_diff_nm),
                e(d.max_force_n),
                e(d.max_moment_nm)
            );
        }
        let _ = writeln!(s);
    }
    let _ = writeln!(s, "## Closed loop\n");
    let sensitive: Vec<String> = r
        .closed_loop
        .iter()
        .filter(|c| c.sensitive)
        .map(|c| {
            format!(
                "`{} {} {}`{}",
                c.scheme.name(),
                c.scenario,
                c.coupling.name(),
                if c.within_tolerance { "" } else { " (outside the tolerance)" }
            )
        })
        .collect();
    if !sensitive.is_empty() {
        let _ = writeln!(
            s,
            "Sensitive cases, left out of the verdict: {}. In each, the analytic plant started {} m further north ends with metrics beyond the tolerance from its unmoved run: the closed loop amplifies any difference (typically a saturated limit cycle), so the two plants' metrics differ for the same reason and are no plant check (the open loop is).\n",
            sensitive.join(", "),
            super::closed_loop::NUDGE_M
        );
    }
    let _ = writeln!(
        s,
        "| scheme | scenario | coupling | metric | analytic | MuJoCo | difference | within tolerance |\n|---|---|---|---|---|---|---|---|"
    );
    for c in &r.closed_loop {
        for m in &c.metrics {
            let v = |x: Option<f64>| x.map_or("never / n.a.".into(), |v| format!("{v:.4e}"));
            let _ = writeln!(
                s,
                "| {} | {} | {} | {} | {} | {} | {} | {} |",
                c.scheme.name(),
                c.scenario,
                c.coupling.name(),
                m.metric,
                v(m.analytic),
                v(m.mujoco),
                m.diff.map_or("-".into(), |d| format!("{d:+.2e}")),
                verdict(Some(m.within_tolerance))
            );
        }
    }
    let _ = writeln!(s, "\n{}", r.provenance.footer());
    s
}

/// Write `compare.json`, `compare.md`, `open_loop_trajectories` and `open_loop_differences` (SVG and PNG).
pub fn write(r: &CompareReport, out: &OutDir) -> Result<(), WriteError> {
    out.put_bytes("compare.json", (serde_json::to_string_pretty(r)? + "\n").as_bytes())?;
    out.put_bytes("compare.md", markdown(r).as_bytes())?;
    let at_1ms: Vec<_> = r.open_loop.iter().filter(|x| (x.dt - 1e-3).abs() < 1e-12).collect();
    if let Some(first) = at_1ms.first() {
        let mut series = vec![("analytic", first.paths.0.clone())];
        for x in &at_1ms {
            series.push((
                if x.coupling == crate::model::plant::Coupling::Callback { "MuJoCo, callback" } else { "MuJoCo, xfrc" },
                x.paths.1.clone(),
            ));
        }
        for ext in ["svg", "png"] {
            out.put(format!("open_loop_trajectories.{ext}"), |p| {
                paths_3d(p, "open loop, dt = 1 ms: the analytic and MuJoCo plants overlaid", None, &series)
            })?;
        }
    }
    let names = [
        ("position difference", "‖r_a − r_m‖ (m)"),
        ("attitude difference", "∠(q_a⁻¹ q_m) (rad)"),
        ("velocity difference", "‖v_a − v_m‖ (m/s)"),
        ("angular-rate difference", "‖ω_a − ω_m‖ (rad/s)"),
    ];
    // a colour per coupling, a shade and dash per step size
    let couplings: Vec<&str> = r.open_loop.iter().map(|x| x.coupling.name()).fold(vec![], |mut v, c| {
        if !v.contains(&c) {
            v.push(c);
        }
        v
    });
    let figs: Vec<Panel> = names
        .iter()
        .enumerate()
        .map(|(i, (title, ylabel))| {
            let mut steps: Vec<usize> = vec![0; couplings.len()];
            let lines = r
                .open_loop
                .iter()
                .map(|x| {
                    let c = couplings.iter().position(|c| *c == x.coupling.name()).unwrap_or(0);
                    let (colour, dash) = component(other_colour(c), steps[c]);
                    steps[c] += 1;
                    Line::new(
                        format!("{}, dt = {} s", x.coupling.name(), x.dt),
                        colour,
                        x.series.iter().map(|p| (p[0], p[i + 1])).collect(),
                    )
                    .dashed(dash)
                })
                .collect();
            Panel::over_time(*title, *ylabel, true, lines)
        })
        .collect();
    for ext in ["svg", "png"] {
        out.put(format!("open_loop_differences.{ext}"), |p| {
            panels(p, "analytic vs MuJoCo plant, open loop: differences over time", &figs, 2, (700, 330))
        })?;
    }
    Ok(())
}
