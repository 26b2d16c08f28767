//! Console tables: a run summary (one row per run) and the gain bounds beside Table I.

use std::fmt::Write;

use crate::gnc::control::FiniteTimeGains;
use crate::gnc::control::gains::Bounds;
use crate::sim::experiment::Outcome;

/// `x` with `digits` decimals, or `not settled` when absent or not finite (a settle time).
pub(crate) fn opt(x: Option<f64>, digits: usize) -> String {
    match x {
        Some(v) if v.is_finite() => format!("{v:.digits$}"),
        _ => "not settled".into(),
    }
}

/// `x` as `1.23e-4`, or `-` when absent or not finite.
pub(crate) fn sci(x: Option<f64>) -> String {
    match x {
        Some(v) if v.is_finite() => format!("{v:.2e}"),
        _ => "-".into(),
    }
}

/// `x` with three significant digits (at least the integer part): 16.9, 0.343, 1148.
fn sig3(x: f64) -> String {
    if x == 0.0 || !x.is_finite() {
        return format!("{x}");
    }
    let decimals = (2 - x.abs().log10().floor() as i32).clamp(0, 12) as usize;
    format!("{x:.decimals$}")
}

fn limit(l: Option<f64>) -> String {
    l.map_or("none".into(), |v| format!("{v:.0}"))
}

/// Column headers of the run table: `(console, markdown)`.
const COLUMNS: [(&str, &str); 16] = [
    ("plant", "plant"),
    ("scheme", "scheme"),
    ("scenario", "scenario"),
    ("limit N/Nm", "limit N / N m"),
    ("er<.05 s", "settle e_r<0.05 (s)"),
    ("er<.01 s", "settle e_r<0.01 (s)"),
    ("tail er", "tail mean e_r (m)"),
    ("max er", "tail max e_r (m)"),
    ("tail eeps", "tail mean e_eps"),
    ("tail r~", "tail mean r~ (m)"),
    ("tail v~", "tail mean v~ (m/s)"),
    ("peak cmd N", "peak cmd force (N)"),
    ("sat F", "saturated force"),
    ("TV F N/s", "tail TV of force (N/s)"),
    ("flips", "tail sign changes of force"),
    ("e_eta", "final e_eta"),
];

/// Console column widths (negative: left-aligned).
const WIDTHS: [i32; 16] = [-9, -25, -16, 11, 11, 11, 9, 9, 9, 9, 9, 10, 7, 9, 6, 7];

/// The cells of one run's row, in [`COLUMNS`] order.
fn cells(o: &Outcome) -> [String; 16] {
    let m = &o.metrics;
    let l = &o.spec.scenario.limits;
    [
        o.spec.plant.name().to_string(),
        o.spec.scheme.name().to_string(),
        o.spec.scenario.name.clone(),
        format!("{}/{}", limit(l.force_n), limit(l.moment_nm)),
        opt(m.settle_s.e_r_005, 2),
        opt(m.settle_s.e_r_001, 2),
        sci(Some(m.tail20_mean.e_r)),
        sci(Some(m.tail20_max.e_r)),
        sci(Some(m.tail20_mean.e_eps)),
        sci(m.tail20_mean.r_tilde),
        sci(m.tail20_mean.v_tilde),
        format!("{:.3e}", m.peak_commanded.force_n),
        format!("{:.1}%", 100.0 * m.saturated_fraction.force),
        format!("{:.3e}", m.roughness.force.tv_per_s_tail),
        format!("{:.0}%", 100.0 * m.roughness.force.sign_change_share_tail),
        format!("{:+.3}", m.final_e_eta),
    ]
}

fn pad(cell: &str, w: i32) -> String {
    let n = w.unsigned_abs() as usize;
    if w < 0 { format!("{cell:<n$}") } else { format!("{cell:>n$}") }
}

/// A console table with one row per outcome.
pub fn summary_table(outcomes: &[&Outcome]) -> String {
    let line = |c: &[String]| c.iter().zip(WIDTHS).map(|(c, w)| pad(c, w)).collect::<Vec<_>>().join(" ") + "\n";
    let header: Vec<String> = COLUMNS.iter().map(|c| c.0.to_string()).collect();
    outcomes.iter().fold(line(&header), |s, o| s + &line(&cells(o)))
}

/// One paragraph on feasibility of an outcome's limits.
pub fn feasibility_line(o: &Outcome) -> String {
    let f = &o.feasibility;
    format!(
        "steady tracking needs |tau1| up to [{}, {}, {}] N and |tau2| up to [{}, {}, {}] N m per body axis (nominal model); limits {} N / {} N m ({}): {}",
        sig3(f.required_force_n[0]),
        sig3(f.required_force_n[1]),
        sig3(f.required_force_n[2]),
        sig3(f.required_moment_nm[0]),
        sig3(f.required_moment_nm[1]),
        sig3(f.required_moment_nm[2]),
        limit(f.limit_force_n),
        limit(f.limit_moment_nm),
        match f.limit_mode {
            crate::gnc::control::SaturationMode::PerAxis => "per axis",
            crate::gnc::control::SaturationMode::Norm => "on the norm",
        },
        if f.feasible { "feasible" } else { "NOT feasible: the reference cannot be tracked exactly everywhere" }
    )
}

/// What the thrusters did, in one line (`None` without thrusters): energy, mean power, the
/// thruster most often at a limit, and how often the command was out of reach.
pub fn thruster_line(o: &Outcome) -> Option<String> {
    let u = o.metrics.thrusters.as_ref()?;
    let busiest = u.thrusters.iter().max_by(|a, b| a.at_limit_share.total_cmp(&b.at_limit_share))?;
    let peak = u.thrusters.iter().map(|t| t.peak_n).fold(0.0, f64::max);
    Some(format!(
        "thrusters: energy {} kJ (mean {} W); peak thrust {} N; set-point at a limit {:.1} % of the time at most ({}); command out of reach in {:.1} % of samples (largest residual {} N, {} N m)",
        sig3(u.energy_j / 1e3),
        sig3(u.mean_power_w),
        sig3(peak),
        100.0 * busiest.at_limit_share,
        busiest.name,
        100.0 * u.unreachable_share,
        sig3(u.max_residual_force_n),
        sig3(u.max_residual_moment_nm),
    ))
}

/// A warning when the run's applied control chatters ([`crate::sim::metrics::roughness::Roughness::chatters`]),
/// naming the likely cause for its timing: `None` for a smooth command.
pub fn chatter_warning(o: &Outcome) -> Option<String> {
    let r = &o.metrics.roughness;
    if !r.chatters() {
        return None;
    }
    let sc = &o.spec.scenario;
    let why = match sc.control {
        _ if !sc.sensors.is_ideal() => format!(
            "the sensors' noise, holds and delays reach the command ([sensors], noise scale {}): filter the measurement, lower the gains, or use better sensors",
            crate::io::input::num(sc.sensors.scale)
        ),
        crate::sim::scenario::ControlTiming::Continuous => format!(
            "the plant step dt = {} s is too coarse for this scheme's gains: the integration itself makes the control switch (reduce --dt)",
            crate::io::input::num(sc.dt_s)
        ),
        crate::sim::scenario::ControlTiming::Sampled { rate_hz, discretization } => format!(
            "the control rate {} Hz is too low for this scheme's gains with the {} discretisation{}",
            crate::io::input::num(rate_hz),
            discretization.name(),
            if discretization == crate::gnc::control::Discretization::Explicit {
                " (try --discretization implicit)"
            } else {
                " (raise --control-rate)"
            }
        ),
    };
    Some(format!(
        "warning: {} on {}: the applied control chatters (over the last 20 s the force reverses sign at {:.0} % and the moment at {:.0} % of the control samples; TV {:.3e} N/s, {:.3e} N m/s): {why}",
        o.spec.scheme.name(),
        sc.name,
        100.0 * r.force.sign_change_share_tail,
        100.0 * r.moment.sign_change_share_tail,
        r.force.tv_per_s_tail,
        r.moment.tv_per_s_tail,
    ))
}

/// The gain bounds beside Table I.
pub fn print_gains(g: &FiniteTimeGains, b: &Bounds) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "structural parameters: p1 = {}, c1 = {}, p2 = {}, c2 = {}, l1 = {}, l2 = {}, alpha1 = {} (alpha2 = {:.6})",
        g.p1,
        g.c1,
        g.p2,
        g.c2,
        g.l1,
        g.l2,
        g.alpha1,
        g.alpha2()
    );
    let _ = writeln!(s, "observer-error bound phi1 = {:.4} (Theorem 4, D.16), b1 = ||M1^-2|| = {:.6e}", b.phi1, b.b1);
    let _ = writeln!(s);
    let _ = writeln!(
        s,
        "{:<6} {:>14} {:>14} {:>14} {:>12} {:>8}",
        "gain", "Thm 1 (state)", "Thm 4 (output)", "Thm 2 (rot.)", "chosen", "ratio"
    );
    let row = |s: &mut String, name: &str, t1: Option<f64>, t4: Option<f64>, t2: Option<f64>, chosen: f64, bound: f64| {
        let f = |x: Option<f64>| x.map_or("-".to_string(), |v| format!("{v:.4}"));
        let _ = writeln!(s, "{:<6} {:>14} {:>14} {:>14} {:>12.4} {:>8.4}", name, f(t1), f(t4), f(t2), chosen, chosen / bound);
    };
    row(&mut s, "k1", Some(b.thm1_k1_min), Some(b.thm4_k1_min), None, g.k1, b.thm4_k1_min);
    row(&mut s, "k2", Some(b.thm1_k2_min), Some(b.thm4_k2_min), None, g.k2, b.thm4_k2_min_at_k1);
    row(&mut s, "k3", None, None, Some(b.thm2_k3_min), g.k3, b.thm2_k3_min);
    row(&mut s, "k4", None, None, Some(b.thm2_k4_min), g.k4, b.thm2_k4_min_at_k3);
    let _ = writeln!(s);
    let _ = writeln!(
        s,
        "k2 bounds are evaluated at k1 = its bound (Thm 1: {:.4}, Thm 4: {:.4}); at the chosen k1 = {} the Thm 4 bound is {:.4}.",
        b.thm1_k1_min, b.thm4_k1_min, g.k1, b.thm4_k2_min_at_k1
    );
    let _ = writeln!(
        s,
        "k4 bound at k3 = its bound: {:.4}; at the chosen k3 = {}: {:.4} ('ratio' uses this one).",
        b.thm2_k4_min, g.k3, b.thm2_k4_min_at_k3
    );
    let _ = writeln!(
        s,
        "For reference, the paper's Table I (Kambara, Sec. V): k1 = 7.8759, k2 = 240.0121 (the Theorem 4 bounds); k3 = 4.3754, k4 = 86.5760 (1.1 x the Theorem 2 bounds)."
    );
    let bad = b.violations(g);
    if bad.is_empty() {
        let _ = writeln!(s, "chosen gains satisfy the conditions of Theorems 2 and 4.");
    } else {
        let list: Vec<String> = bad.iter().map(|(k, v, min, thm)| format!("{k} = {v} < {min:.4} ({thm})")).collect();
        let _ = writeln!(s, "chosen gains do NOT satisfy the conditions of Theorems 2 and 4: {}.", list.join("; "));
    }
    s
}

/// The summary as a markdown document: one table row per run, the feasibility of each distinct
/// limit, and the provenance.
pub fn markdown_summary(outcomes: &[&Outcome]) -> String {
    let mut s = String::new();
    let _ = writeln!(s, "# ftauv results\n");
    let _ = writeln!(s, "| {} |", COLUMNS.iter().map(|c| c.1).collect::<Vec<_>>().join(" | "));
    let _ = writeln!(s, "|{}", "---|".repeat(COLUMNS.len()));
    for o in outcomes {
        let _ = writeln!(s, "| {} |", cells(o).join(" | "));
    }
    let _ = writeln!(
        s,
        "\nTail statistics cover the last 20 s. `not settled`: the norm has not stayed below the threshold for the last 10 s of the run (10 % of a run shorter than 100 s: the hold, `settle_hold_s` in `summary.json`).\n"
    );
    let _ = writeln!(s, "## Feasibility of the limits\n");
    let mut seen: Vec<(Option<f64>, Option<f64>)> = vec![];
    for o in outcomes {
        let l = &o.spec.scenario.limits;
        if !seen.contains(&(l.force_n, l.moment_nm)) {
            seen.push((l.force_n, l.moment_nm));
            let _ = writeln!(s, "- {}", feasibility_line(o));
        }
    }
    if let Some(o) = outcomes.first() {
        let p = &o.provenance;
        let _ = writeln!(
            s,
            "\n## Provenance\n\nftauv {} (git {}), command `{}`. Each run's `summary.json` holds its configuration hash.",
            p.version, p.git, p.command
        );
    }
    s
}
