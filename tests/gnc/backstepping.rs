//! The backstepping baseline (48)-(50) and the paper's two claims against it.

use crate::common;

use ftauv::gnc::control::Saturation;
use ftauv::sim::scenario::Scenario;
use ftauv::sim::registry::SchemeName;

/// Least-squares slope and R^2 of y against x.
fn fit(x: &[f64], y: &[f64]) -> (f64, f64) {
    let n = x.len() as f64;
    let (mx, my) = (x.iter().sum::<f64>() / n, y.iter().sum::<f64>() / n);
    let sxy: f64 = x.iter().zip(y).map(|(a, b)| (a - mx) * (b - my)).sum();
    let sxx: f64 = x.iter().map(|a| (a - mx).powi(2)).sum();
    let syy: f64 = y.iter().map(|b| (b - my).powi(2)).sum();
    let k = sxy / sxx;
    (k, (k * k * sxx) / syy)
}

/// Exact model, no disturbance, no saturation: the observer error decays exponentially (a
/// straight line in log scale, fitted), and the tracking error converges.
#[test]
fn backstepping_observer_is_exponential_and_tracking_converges() {
    let o = common::run(SchemeName::BACKSTEPPING, common::ideal(100.0));
    let s: Vec<_> = o.log.samples().collect();
    let pts: Vec<(f64, f64)> = s
        .iter()
        .filter_map(|x| {
            let z = (x.r_tilde()?.norm_squared()
                + (x.x.q.rot() * ftauv::model::vehicle::VehicleParams::kambara().m1.component_mul(&x.v_tilde()?)).norm_squared())
            .sqrt();
            (z > 1e-10 && z < 1e-1).then_some((x.t, z.ln()))
        })
        .collect();
    assert!(pts.len() > 1000, "{} samples in the fit window", pts.len());
    let (t, l): (Vec<f64>, Vec<f64>) = pts.into_iter().unzip();
    let (rate, r2) = fit(&t, &l);
    eprintln!("observer (50): ||z~|| ~ exp({rate:.3} t), R^2 = {r2:.4}, over t in [{:.1}, {:.1}] s", t[0], t[t.len() - 1]);
    assert!(rate < -0.5 && r2 > 0.97, "rate {rate}, R^2 {r2}");
    // tracking converges: the error keeps shrinking and ends below 1.2 cm
    let max_in = |a: f64, b: f64| s.iter().filter(|x| x.t >= a && x.t <= b).map(|x| x.e_r.norm()).fold(0.0, f64::max);
    let (mid, end) = (max_in(40.0, 60.0), max_in(80.0, 100.0));
    assert!(end < 0.5 * mid && end < 0.012, "max ||e_r|| in [40, 60] s: {mid}, in [80, 100] s: {end}");
    assert!(
        (o.metrics.final_e_eta - 1.0).abs() < 1e-3,
        "backstepping regulates q to q_d: e_eta -> +1, got {}",
        o.metrics.final_e_eta
    );
}

/// With the 3 % model error, the disturbance and the paper's limits everything stays bounded.
#[test]
fn backstepping_stays_bounded_with_model_error() {
    for sc in [Scenario::paper(), Scenario::paper_disturbed()] {
        let o = common::run(SchemeName::BACKSTEPPING, sc);
        let s: Vec<_> = o.log.samples().collect();
        let max = |f: &dyn Fn(&ftauv::sim::log::Sample) -> f64| s.iter().map(f).fold(0.0, f64::max);
        assert!(max(&|x| x.e_r.norm()) < 15.0);
        assert!(max(&|x| x.e_v.norm()) < 10.0);
        assert!(max(&|x| x.e_w.norm()) < 10.0);
        assert!(max(&|x| x.r_tilde().unwrap().norm()) < 15.0 && max(&|x| x.v_tilde().unwrap().norm()) < 5.0);
        assert!(o.metrics.tail20_max.e_r < 2.0);
    }
}

fn feasible(mut s: Scenario) -> Scenario {
    s.limits = Saturation { force_n: Some(1000.0), ..Saturation::paper() };
    s
}

/// The paper's claims, at a feasible limit on the analytic plant: the finite-time scheme settles
/// (||e_r|| < 0.05 m) sooner than backstepping, and with disturbances its tail tracking error is
/// smaller (also without them).
#[test]
fn finite_time_beats_backstepping_at_a_feasible_limit() {
    for sc in [Scenario::paper(), Scenario::paper_disturbed()] {
        let name = sc.name.clone();
        let ft = common::run(SchemeName::FT_OUTPUT, feasible(sc.clone()));
        let bs = common::run(SchemeName::BACKSTEPPING, feasible(sc));
        let (tf, tb) =
            (ft.metrics.settle_s.e_r_005.expect("finite-time settles"), bs.metrics.settle_s.e_r_005.unwrap_or(f64::INFINITY));
        eprintln!(
            "{name}: settle {tf:.2} s vs {tb:.2} s; tail e_r {:.3e} vs {:.3e} m",
            ft.metrics.tail20_mean.e_r, bs.metrics.tail20_mean.e_r
        );
        assert!(tf < tb, "{name}: finite-time settles at {tf} s, backstepping at {tb} s");
        assert!(ft.metrics.tail20_mean.e_r < bs.metrics.tail20_mean.e_r, "{name}: tail error");
        assert!(ft.metrics.tail20_max.e_r < bs.metrics.tail20_max.e_r, "{name}: tail max error");
    }
}

/// The paper's schemes taken apart (observer and law swapped, `src/scheme/compose.rs`): at the
/// feasible limit the settling follows the law, not the observer (the finite-time laws settle
/// within 5 % of each other with either observer, the backstepping laws too without disturbances;
/// with them the backstepping laws do not settle within the 100 s with either observer: their
/// error keeps coming back above 5 cm within the last 10 s, the hold), and the finite-time
/// observer (42) gives a smaller tail error than the passive (50) under either law.
#[test]
fn the_laws_set_the_convergence_time_the_observer_part_of_the_accuracy() {
    for sc in [Scenario::paper(), Scenario::paper_disturbed()] {
        let name = sc.name.clone();
        let disturbed = sc.disturbance.enabled;
        let run = |k| common::run(k, feasible(sc.clone()));
        let (ft, bs) = (run(SchemeName::FT_OUTPUT), run(SchemeName::BACKSTEPPING));
        let (pft, ftbs) = (run(SchemeName::PASSIVE_OBSERVER_FT), run(SchemeName::FT_OBSERVER_BACKSTEPPING));
        let settle = |o: &ftauv::sim::experiment::Outcome| o.metrics.settle_s.e_r_005;
        let tail = |o: &ftauv::sim::experiment::Outcome| o.metrics.tail20_mean.e_r;
        eprintln!(
            "{name}: FT laws settle {:?} / {:?} s, backstepping laws {:?} / {:?} s (observer 42 / 50); tail {:.3e} / {:.3e}, {:.3e} / {:.3e} m",
            settle(&ft),
            settle(&pft),
            settle(&ftbs),
            settle(&bs),
            tail(&ft),
            tail(&pft),
            tail(&ftbs),
            tail(&bs)
        );
        let (a, b) = (settle(&ft).expect("the FT laws settle"), settle(&pft).expect("the FT laws settle"));
        assert!((b / a - 1.0).abs() < 0.05, "{name}");
        match (settle(&ftbs), settle(&bs)) {
            (Some(x), Some(y)) if !disturbed => {
                assert!((x / y - 1.0).abs() < 0.05, "{name}");
                assert!(b < x, "{name}: the finite-time laws are the faster with any observer");
            }
            (None, None) if disturbed => {}
            other => panic!("{name}: the backstepping laws settle (observer 42, 50) {other:?}"),
        }
        assert!(tail(&ft) < tail(&pft) && tail(&ftbs) < tail(&bs), "{name}: observer (42) is the more accurate");
    }
}

/// `ftauv paper` writes report.md with the claims and Figs. 2-14 in PNG and SVG.
#[test]
fn paper_command_writes_the_report() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("paper");
    let o = std::process::Command::new(env!("CARGO_BIN_EXE_ftauv"))
        .args(["paper", "--plant", "analytic", "--out", out.to_str().unwrap(), "--duration", "20"])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let md = std::fs::read_to_string(out.join("report.md")).unwrap();
    for s in [
        "NOT feasible",
        "The paper's claims",
        "Observers and laws apart",
        "passive-observer-ft",
        "| pid |",
        "| paper-1000N | ft-output |",
        "| paper-disturbed-1000N | backstepping |",
        "faster convergence",
        // the feasible cases again over twice the 20 s horizon, with the verdicts compared
        "## A longer horizon: 40 s",
        "| paper-disturbed-1000N | backstepping | not settled |",
        "`paper-1000N-40s`: faster convergence",
        "against the 20 s runs, the verdicts",
    ] {
        assert!(md.contains(s), "`{s}` missing from report.md");
    }
    assert!(out.join("paper-1000N-40s/backstepping/summary.json").exists());
    for (case, figs) in [
        (
            "paper-1000N",
            vec![
                "fig02_trajectory",
                "fig03_position",
                "fig04_velocity_error",
                "fig05_attitude_error",
                "fig06_observer_error",
                "fig06_observer_convergence",
                "fig07_control",
                "fig10_position_error",
            ],
        ),
        (
            "paper-disturbed-500N",
            vec![
                "fig08_trajectory",
                "fig09_position",
                "fig10_position_error",
                "fig11_velocity_error",
                "fig12_attitude_error",
                "fig13_observer_error",
                "fig13_observer_convergence",
                "fig14_control",
            ],
        ),
    ] {
        for f in figs {
            for ext in ["png", "svg"] {
                let p = out.join(case).join("figures").join(format!("{f}.{ext}"));
                assert!(std::fs::metadata(&p).map(|m| m.len() > 5_000).unwrap_or(false), "{}", p.display());
            }
        }
    }
    // every PNG is its SVG's picture, rasterised (anti-aliased; none of the bitmap backend's
    // strokes past a panel's clip): the force figure with its 500 N limit, for one
    let dir = out.join("paper-500N").join("figures");
    let svg = std::fs::read_to_string(dir.join("fig07_control.svg")).unwrap();
    let png = std::fs::read(dir.join("fig07_control.png")).unwrap();
    assert!(png == ftauv::outputs::report::raster::png(&svg).unwrap(), "fig07_control.png is not its SVG rasterised");
    // lines join and end round (SVG's default miter joins drew spurs at a chattering law's turns)
    assert_eq!(
        svg.matches("<polyline ").count(),
        svg.matches("<polyline stroke-linejoin=\"round\" stroke-linecap=\"round\" ").count()
    );
    assert!(svg.contains("<polyline "));
    let pix = resvg::tiny_skia::Pixmap::decode_png(&png).unwrap();
    let attr = |name: &str| -> u32 {
        let at = svg.find(&format!("{name}=\"")).unwrap() + name.len() + 2;
        svg[at..].split('"').next().unwrap().parse().unwrap()
    };
    assert_eq!((pix.width(), pix.height()), (attr("width"), attr("height")));
    let colours: std::collections::BTreeSet<[u8; 4]> =
        pix.pixels().iter().map(|p| [p.red(), p.green(), p.blue(), p.alpha()]).collect();
    assert!(colours.len() > 200, "{} colours: not anti-aliased", colours.len());
}

/// The paper's figures as a reader sees them: no text cut off (every title, caption, tick and
/// axis label inside its canvas, laid out with the figures' font), every title naming the case
/// and the plant, every character of the math labels (τ₁, r̃, ṽ, ‖·‖) in the font; every plotted
/// point inside its panel (within 0.5 px), at sub-pixel precision; legends beside the data,
/// never over it; and one colour per scheme: finite-time's shades in its panels, backstepping's
/// in its, both base colours in the panels that compare the two.
#[test]
fn the_paper_figures_read_as_a_journal_would_print_them() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("paper");
    let o = std::process::Command::new(env!("CARGO_BIN_EXE_ftauv"))
        .args(["paper", "--plant", "analytic", "--out", out.to_str().unwrap(), "--duration", "20", "--no-thrusters"])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let (mut cut, mut missing, mut outside, mut fractional) = (vec![], vec![], vec![], 0);
    for case in ["paper-500N", "paper-1000N", "paper-disturbed-500N", "paper-disturbed-1000N"] {
        for e in std::fs::read_dir(out.join(case).join("figures")).unwrap() {
            let p = e.unwrap().path();
            if p.extension().is_some_and(|x| x == "svg") {
                let svg = std::fs::read_to_string(&p).unwrap();
                for (text, b) in ftauv::outputs::report::raster::text_outside_canvas(&svg).unwrap() {
                    cut.push(format!("{}: `{text}` at {b:?}", p.display()));
                }
                // every title names its case and its plant
                assert!(
                    svg.contains(&format!("; {case}, analytic plant; ")),
                    "{}: the title names no case and plant",
                    p.display()
                );
                for (c, text) in ftauv::outputs::report::raster::missing_glyphs(&svg).unwrap() {
                    missing.push(format!("{}: `{c}` in `{text}`", p.display()));
                }
                check_data(&p, &svg, &mut outside, &mut fractional);
            }
        }
    }
    assert!(cut.is_empty(), "{} texts cut off:\n{}", cut.len(), cut.join("\n"));
    assert!(missing.is_empty(), "{} characters without a glyph:\n{}", missing.len(), missing.join("\n"));
    assert!(outside.is_empty(), "{} points outside their panel:\n{}", outside.len(), outside[..outside.len().min(20)].join("\n"));
    // plotters' whole pixels would make every coordinate an integer
    assert!(fractional > 10_000, "only {fractional} coordinates off the pixel grid");
}

/// The data of one figure: every point inside its panel, legends outside every panel, and the
/// colours of the schemes where they belong.
fn check_data(p: &std::path::Path, svg: &str, outside: &mut Vec<String>, fractional: &mut usize) {
    use ftauv::outputs::report::style::{LIMIT, REFERENCE, component, hex, scheme_colour};
    let panels = ftauv::outputs::report::fine::panels(svg);
    assert!(!panels.is_empty(), "{}: no data panel", p.display());
    for (r, pts) in &panels {
        for &(x, y) in pts {
            if x < r[0] - 0.5 || x > r[2] + 0.5 || y < r[1] - 0.5 || y > r[3] + 0.5 {
                outside.push(format!("{}: ({x}, {y}) outside {r:?}", p.display()));
            }
            *fractional += usize::from(x.fract() != 0.0) + usize::from(y.fract() != 0.0);
        }
    }
    // legend samples: the fine polylines outside the panels' groups lie outside every panel
    let body = &svg[svg.find("<clipPath id=\"ftauv-clip").unwrap_or(svg.len())..];
    let mut outside_groups = String::new();
    for (i, part) in body.split("<g clip-path=").enumerate() {
        outside_groups.push_str(if i == 0 { part } else { part.split_once("</g>").map_or("", |x| x.1) });
    }
    for pl in outside_groups.split(" points=\"").skip(1) {
        for xy in pl.split('"').next().unwrap().split(' ') {
            let (x, y) = xy.split_once(',').unwrap();
            let (x, y): (f64, f64) = (x.parse().unwrap(), y.parse().unwrap());
            for (r, _) in &panels {
                assert!(
                    !(x > r[0] && x < r[2] && y > r[1] && y < r[3]),
                    "{}: a legend at ({x}, {y}) lies on the panel {r:?}",
                    p.display()
                );
            }
        }
    }
    // the colours of the data lines: the schemes' shades, the reference and the limits only
    let (ft, bs) = (scheme_colour("finite-time"), scheme_colour("backstepping"));
    let shades =
        |c| (0..4).map(move |k| hex(component(c, k).0)).chain((0..3).map(move |k| hex(component(component(c, k).0, 2).0)));
    let allowed: std::collections::BTreeSet<String> = shades(ft).chain(shades(bs)).chain([hex(REFERENCE), hex(LIMIT)]).collect();
    for col in body.split("stroke=\"#").skip(1).map(|c| format!("#{}", &c[..6])) {
        assert!(allowed.contains(&col), "{}: a data line in {col}, no scheme's colour", p.display());
    }
    let name = p.file_name().unwrap().to_string_lossy();
    if !name.contains("trajectory") {
        for (scheme, c) in [("finite-time", ft), ("backstepping", bs)] {
            assert!(body.contains(&format!("stroke=\"{}\"", hex(c))), "{}: no line in {scheme}'s colour", p.display());
        }
    }
}
