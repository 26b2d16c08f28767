//! `report.md` of the `paper` study: the finite-time scheme against the backstepping baseline in
//! the Sec. V cases, with the feasibility finding and the paper's two claims checked.

use std::fmt::Write;

use crate::outputs::report::table::feasibility_line;
use crate::sim::experiment::Outcome;
use crate::sim::registry::SchemeName;

fn t(x: Option<f64>) -> String {
    x.map_or("not settled".into(), |v| format!("{v:.2}"))
}

fn e(x: f64) -> String {
    format!("{x:.2e}")
}

fn eo(x: Option<f64>) -> String {
    x.map_or("-".into(), e)
}

/// A case: its label, whether it is disturbed, and its finite-time and backstepping outcomes.
pub struct CaseResult<'a> {
    /// Directory label (`paper-500N`, ...).
    pub label: &'a str,
    /// Sec. V-B disturbance on.
    pub disturbed: bool,
    /// Finite-time output feedback.
    pub ft: &'a Outcome,
    /// Backstepping baseline.
    pub bs: &'a Outcome,
    /// The other pairings run in the case (finite-time observer with the backstepping laws,
    /// passive observer with the finite-time laws), if any.
    pub pairings: Vec<&'a Outcome>,
}

/// What a claim comes to in one case.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Verdict {
    /// It holds.
    Holds,
    /// It does not.
    Fails,
    /// Neither scheme settles within the run.
    Undecided,
}

impl Verdict {
    fn word(self) -> &'static str {
        match self {
            Verdict::Holds => "holds",
            Verdict::Fails => "does NOT hold",
            Verdict::Undecided => "cannot be decided",
        }
    }
}

/// The two claims in one case: faster convergence (`||e_r|| < 0.05 m` settled sooner, with the
/// hold of [`crate::sim::metrics::settle_hold`]) and higher accuracy (smaller tail mean `||e_r||`).
pub fn verdicts(c: &CaseResult) -> (Verdict, Verdict) {
    let faster = match (c.ft.metrics.settle_s.e_r_005, c.bs.metrics.settle_s.e_r_005) {
        (Some(f), Some(b)) if f < b => Verdict::Holds,
        (Some(_), None) => Verdict::Holds,
        (None, None) => Verdict::Undecided,
        _ => Verdict::Fails,
    };
    let accurate = if c.ft.metrics.tail20_mean.e_r < c.bs.metrics.tail20_mean.e_r { Verdict::Holds } else { Verdict::Fails };
    (faster, accurate)
}

/// The claims as checked in one case.
pub fn claims(c: &CaseResult) -> String {
    let (sf, sb) = (c.ft.metrics.settle_s.e_r_005, c.bs.metrics.settle_s.e_r_005);
    let (vf, va) = verdicts(c);
    let horizon = c.ft.spec.scenario.duration_s;
    let within = |x: Option<f64>| x.map_or(format!("not settled within {horizon} s"), |v| format!("{v:.2} s"));
    let faster = match vf {
        Verdict::Undecided => format!(
            "cannot be decided: neither settles within {horizon} s (neither stays below 0.05 m for the last {} s)",
            c.ft.metrics.settle_hold_s
        ),
        v => format!("{}: finite-time {}, backstepping {}", v.word(), within(sf), within(sb)),
    };
    let (tf, tb) = (c.ft.metrics.tail20_mean.e_r, c.bs.metrics.tail20_mean.e_r);
    let accuracy = format!("{}: tail mean ||e_r|| finite-time {} m, backstepping {} m", va.word(), e(tf), e(tb));
    format!("- `{}`: faster convergence (||e_r|| < 0.05 m sooner) {faster}; higher accuracy {accuracy}.", c.label)
}

/// The section on a longer horizon: the feasible cases run again for `long` (their
/// [`CaseResult`]s), beside the same cases at the report's horizon (`short`, matched by label
/// order), and whether the claims' verdicts change.
pub fn longer_horizon(short: &[&CaseResult], long: &[CaseResult]) -> String {
    let mut s = String::new();
    let Some(first) = long.first() else { return s };
    let (h, hold) = (first.ft.spec.scenario.duration_s, first.ft.metrics.settle_hold_s);
    let _ = writeln!(
        s,
        "## A longer horizon: {h} s
"
    );
    let _ = writeln!(
        s,
        "A settle time counts only if ||e_r|| has stayed below 0.05 m for at least the last {hold} s of the run (the hold: `settle_hold_s` in each `summary.json`); otherwise the run has \"not settled\". A baseline that first stays below the threshold near the end of a 100 s run has not shown that it settled, so the feasible cases run again for {h} s:\n"
    );
    let _ = writeln!(
        s,
        "| case | scheme | settle e_r<0.05 (s), {h} s run | tail mean e_r (m), {h} s run | same, at the report's horizon |"
    );
    let _ = writeln!(s, "|---|---|---|---|---|");
    for (c, b) in long.iter().zip(short) {
        for (o, o0) in [(c.ft, b.ft), (c.bs, b.bs)] {
            let _ = writeln!(
                s,
                "| {} | {} | {} | {} | {}, {} |",
                b.label,
                o.spec.scheme.name(),
                t(o.metrics.settle_s.e_r_005),
                e(o.metrics.tail20_mean.e_r),
                t(o0.metrics.settle_s.e_r_005),
                e(o0.metrics.tail20_mean.e_r)
            );
        }
    }
    let _ = writeln!(s);
    for (c, b) in long.iter().zip(short) {
        let (before, after) = (verdicts(b), verdicts(c));
        let change = if before == after {
            "the verdicts do not change".to_string()
        } else {
            format!(
                "the verdicts change: faster convergence {} -> {}, higher accuracy {} -> {}",
                before.0.word(),
                after.0.word(),
                before.1.word(),
                after.1.word()
            )
        };
        let _ =
            writeln!(s, "{}; against the {} s runs, {change}.", claims(c).trim_end_matches('.'), b.ft.spec.scenario.duration_s);
    }
    let _ = writeln!(s);
    s
}

/// The markdown report.
pub fn markdown(plant: &str, cases: &[CaseResult], figures: &[String]) -> String {
    let mut s = String::new();
    let _ = writeln!(s, "# Sec. V: finite-time output feedback vs observer backstepping, {plant} plant\n");
    let _ = writeln!(
        s,
        "Schemes: the paper's finite-time output-feedback scheme (observer (42)-(44), controllers (46), (47), Table I) and the output-feedback backstepping baseline of [15] (observer (50), controllers (48), (49), Table II, reconstructed as documented in `src/control/backstepping.rs`). Both use the nominal model; the plant has the scenario's parameter uncertainty. Reference (51); Sec. V initial conditions.\n"
    );
    let _ = writeln!(s, "## Feasibility of the limits\n");
    let mut seen = vec![];
    for c in cases {
        let l = c.ft.spec.scenario.limits.force_n;
        if !seen.contains(&l) {
            seen.push(l);
            let _ = writeln!(s, "- {}", feasibility_line(c.ft));
        }
    }
    let _ = writeln!(
        s,
        "\nAt the paper's limits (500 N per axis) the reference is infeasible: on parts of the circle the steady force it needs exceeds the limit, so no scheme can track it there, and the comparison of the schemes at those limits measures how they saturate, not how they converge. The feasible limit is where the comparison means something.\n"
    );
    let _ = writeln!(s, "## Summary\n");
    let _ = writeln!(
        s,
        "| case | scheme | settle e_r<0.05 (s) | settle e_r<0.01 (s) | tail mean e_r (m) | tail max e_r (m) | tail mean e_eps | settle r~<0.01 (s) | tail mean r~ (m) | tail mean v~ (m/s) | peak cmd force (N) | peak cmd moment (N m) | saturated force / moment | tail TV force / moment (N/s, N m/s) | tail sign changes force / moment | final e_eta |"
    );
    let _ = writeln!(s, "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|");
    for c in cases {
        for o in [c.ft, c.bs].into_iter().chain(c.pairings.iter().copied()) {
            let m = &o.metrics;
            let _ = writeln!(
                s,
                "| {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {:.3e} | {:.3e} | {:.1} % / {:.1} % | {:.3e} / {:.3e} | {:.1} % / {:.1} % | {:+.4} |",
                c.label,
                o.spec.scheme.name(),
                t(m.settle_s.e_r_005),
                t(m.settle_s.e_r_001),
                e(m.tail20_mean.e_r),
                e(m.tail20_max.e_r),
                e(m.tail20_mean.e_eps),
                t(m.settle_s.r_tilde_001),
                eo(m.tail20_mean.r_tilde),
                eo(m.tail20_mean.v_tilde),
                m.peak_commanded.force_n,
                m.peak_commanded.moment_nm,
                100.0 * m.saturated_fraction.force,
                100.0 * m.saturated_fraction.moment,
                m.roughness.force.tv_per_s_tail,
                m.roughness.moment.tv_per_s_tail,
                100.0 * m.roughness.force.sign_change_share_tail,
                100.0 * m.roughness.moment.sign_change_share_tail,
                m.final_e_eta
            );
        }
    }
    let _ = writeln!(
        s,
        "\nTail statistics: last 20 s. Peak commanded: the controller's output before saturation (applied values never exceed the limits). Roughness of the applied control (TV: total variation per second, summed over the axes; sign changes: share of control samples at which some axis reverses sign): the definitions of `src/roughness.rs`, every value also in each run's `summary.json`.\n"
    );
    let _ = writeln!(s, "## The paper's claims\n");
    let _ = writeln!(
        s,
        "\"The finite-time scheme offers a faster convergence rate and a higher tracking accuracy (with disturbances, a better disturbance rejection)\":\n"
    );
    for c in cases {
        let _ = writeln!(s, "{}", claims(c));
    }
    let _ = writeln!(
        s,
        "\nThe backstepping law regulates `q` to `q_d` itself (not to the set `{{+q_d, -q_d}}`): from Sec. V's `q(0)`, whose nearer equilibrium is `e_q = [-1, 0]`, it rotates the long way round to `e_eta = +1` (column `final e_eta`), while the finite-time scheme goes to the nearer one. Its integrators have no anti-windup, which slows it further when the force saturates.\n"
    );
    let _ = writeln!(s, "{}", pairings(cases));
    let _ = writeln!(s, "## Figures\n");
    for f in figures {
        let _ = writeln!(s, "- {f}");
    }
    if let Some(c) = cases.first() {
        let p = &c.ft.provenance;
        let _ = writeln!(
            s,
            "\nftauv {} (git {}); command `{}`; each run's `summary.json` holds its configuration hash.",
            p.version, p.git, p.command
        );
    }
    s
}

/// What swapping the observer under each law shows, case by case, with the numbers.
fn pairings(cases: &[CaseResult]) -> String {
    let mut s = String::new();
    fn find<'a>(c: &CaseResult<'a>, k: SchemeName) -> Option<&'a Outcome> {
        c.pairings.iter().copied().find(|o| o.spec.scheme == k)
    }
    let rows: Vec<_> = cases
        .iter()
        .filter_map(|c| Some((c, find(c, SchemeName::PASSIVE_OBSERVER_FT)?, find(c, SchemeName::FT_OBSERVER_BACKSTEPPING)?)))
        .collect();
    if rows.is_empty() {
        return s;
    }
    let _ = writeln!(
        s,
        "## Observers and laws apart: the two other pairings
"
    );
    let _ = writeln!(
        s,
        "Every scheme is an observer feeding a controller (`src/scheme/compose.rs`), so the paper's two can be taken apart: `passive-observer-ft` is the passive observer (50) (Table II's K3, K4) feeding the finite-time laws (46), (47); `ft-observer-backstepping` is the finite-time observer (42) (Table I's l1, l2, alpha1) feeding the backstepping laws (48), (49), its `Lambda1` using (42)'s injection in place of (50)'s. Swapping the observer under each law:\n"
    );
    let _ = writeln!(
        s,
        "| case | laws | observer (42): settle e_r<0.05 (s), tail mean e_r (m) | observer (50): settle (s), tail mean e_r (m) |"
    );
    let _ = writeln!(s, "|---|---|---|---|");
    for (c, pft, ftbs) in &rows {
        let m = |o: &Outcome| format!("{}, {}", t(o.metrics.settle_s.e_r_005), e(o.metrics.tail20_mean.e_r));
        let _ = writeln!(s, "| {} | finite-time (46), (47) | {} | {} |", c.label, m(c.ft), m(pft));
        let _ = writeln!(s, "| {} | backstepping (48), (49) | {} | {} |", c.label, m(ftbs), m(c.bs));
    }
    // what the settled cases say, in numbers
    let settled: Vec<_> = rows
        .iter()
        .filter_map(|(c, pft, ftbs)| {
            let st = |o: &Outcome| o.metrics.settle_s.e_r_005;
            Some((c, st(c.ft)?, st(pft)?, st(ftbs)?, st(c.bs)?, *pft, *ftbs))
        })
        .collect();
    if !settled.is_empty() {
        let _ = writeln!(s);
        for (c, ft, pft, ftbs, bs, po, fo) in settled {
            let tail = |o: &Outcome| o.metrics.tail20_mean.e_r;
            let _ = writeln!(
                s,
                "- `{}`: under the finite-time laws the settling time is {ft:.2} s with (42) and {pft:.2} s with (50); under the backstepping laws {ftbs:.2} s with (42) and {bs:.2} s with (50). The laws set the convergence time ({:.0}x apart whatever the observer); the observer changes the tail error by a factor {:.2} under the finite-time laws and {:.2} under backstepping ((50) over (42)).",
                c.label,
                bs.min(ftbs) / ft.max(pft),
                tail(po) / tail(c.ft),
                tail(c.bs) / tail(fo)
            );
        }
    }
    s
}

/// Group the outcomes of a study by case (case-major, as [`crate::studies::study::run`] orders them):
/// the finite-time scheme, the backstepping baseline and any other pairings of each case.
pub fn pair<'a>(labels: &'a [(String, bool)], outcomes: &'a [Outcome]) -> Vec<CaseResult<'a>> {
    let per_case = if labels.is_empty() { 0 } else { outcomes.len() / labels.len() };
    labels
        .iter()
        .enumerate()
        .filter_map(|(i, (label, disturbed))| {
            let runs = &outcomes[per_case * i..per_case * (i + 1)];
            let ft = runs.iter().find(|o| o.spec.scheme == SchemeName::FT_OUTPUT)?;
            let bs = runs.iter().find(|o| o.spec.scheme == SchemeName::BACKSTEPPING)?;
            let pairings = runs
                .iter()
                .filter(|o| o.spec.scheme != SchemeName::FT_OUTPUT && o.spec.scheme != SchemeName::BACKSTEPPING)
                .collect();
            Some(CaseResult { label, disturbed: *disturbed, ft, bs, pairings })
        })
        .collect()
}
