//! The analytic and the MuJoCo plant against each other, with the tolerances of the project
//! (`ftauv::studies::compare::TOLERANCES`): the CI guard of their agreement.
#![cfg(feature = "mujoco")]

use std::path::Path;

use ftauv::studies::compare::{TOLERANCES, closed_loop, open_loop};
use ftauv::sim::experiment::{PlantKind, PlantSetup};
use ftauv::model::plant::Coupling;
use ftauv::sim::scenario::Scenario;
use ftauv::sim::registry::SchemeName;

const MODEL: &str = "models/kambara.xml";

fn setup(coupling: Coupling) -> PlantSetup {
    PlantSetup::new(PlantKind::Mujoco, coupling, Some(Path::new(MODEL))).unwrap()
}

/// Open loop, 20 s at 1 ms from Sec. V's initial state with a multi-sine wrench and the
/// disturbance: `callback` within 1e-4 m and 1e-4 rad, `xfrc` within 1e-2 m. Also the observed
/// orders (10 ms -> 1 ms): 2 for `callback` (MuJoCo's second-order attitude update), 1 for `xfrc`
/// (its explicit added mass).
#[test]
fn open_loop_agreement_and_orders() {
    let s = setup(Coupling::Callback);
    let p = s.nominal().unwrap();
    let x0 = Scenario::paper().initial_state();
    let case = open_loop::OpenLoopCase { params: &p, input: open_loop::MultiSine::default(), x0, current: None };
    let t = TOLERANCES;
    for (coupling, pos_tol, att_tol, order) in
        [(Coupling::Callback, t.callback_pos_m, t.callback_att_rad, 2.0), (Coupling::Xfrc, t.xfrc_pos_m, f64::INFINITY, 1.0)]
    {
        let fine = open_loop::simulate(&setup(coupling), &case, t.dt, t.duration_s).unwrap();
        eprintln!("{coupling:?}: {:.3e} m, {:.3e} rad", fine.max_pos_err_m, fine.max_att_err_rad);
        assert!(fine.max_pos_err_m <= pos_tol, "{coupling:?}: position {:e} m > {pos_tol:e}", fine.max_pos_err_m);
        assert!(fine.max_att_err_rad <= att_tol, "{coupling:?}: attitude {:e} rad > {att_tol:e}", fine.max_att_err_rad);
        let coarse = open_loop::simulate(&setup(coupling), &case, 10.0 * t.dt, t.duration_s).unwrap();
        let observed = (coarse.max_pos_err_m / fine.max_pos_err_m).log10();
        assert!((observed - order).abs() < 0.2, "{coupling:?}: observed order {observed}, expected {order}");
    }
}

/// Where the plants differ, the breakdown says why: in the callback coupling every term agrees to
/// rounding at the same state (what remains is MuJoCo's attitude integration); in the xfrc coupling
/// the explicit added mass is the largest term difference.
#[test]
fn breakdown_names_the_responsible_term() {
    let s = setup(Coupling::Callback);
    let p = s.nominal().unwrap();
    let x0 = Scenario::paper().initial_state();
    let case = open_loop::OpenLoopCase { params: &p, input: open_loop::MultiSine::default(), x0, current: None };
    let cb = open_loop::breakdown(&s, Coupling::Callback, &case, 1e-3, 5.0, 25).unwrap();
    assert!(cb.largest.starts_with("none"), "callback: {}", cb.largest);
    for d in &cb.terms {
        assert!(
            d.max_force_diff_n <= 1e-9 * d.max_force_n.max(1.0) && d.max_moment_diff_nm <= 1e-9 * d.max_moment_nm.max(1.0),
            "{d:?}"
        );
    }
    assert!(cb.max_v_dot_diff < 1e-10 && cb.max_w_dot_diff < 1e-10);
    let x = open_loop::breakdown(&s, Coupling::Xfrc, &case, 1e-3, 5.0, 25).unwrap();
    assert_eq!(x.largest, "added_mass");
}

/// Closed loop: every scheme on `paper` and `paper-disturbed` on both plants (both couplings):
/// settle times and tail errors within 5 % or 1e-3 absolute.
#[test]
fn closed_loop_agreement() {
    let cmp = closed_loop::compare(
        &setup(Coupling::Callback),
        &[Coupling::Callback, Coupling::Xfrc],
        &[Scenario::paper(), Scenario::paper_disturbed()],
        &SchemeName::PAPER,
        |_| {},
    )
    .unwrap();
    assert_eq!(cmp.len(), 2 * 2 * SchemeName::PAPER.len());
    for c in &cmp {
        for m in &c.metrics {
            assert!(
                m.within_tolerance,
                "{} {} {}: {} analytic {:?} vs MuJoCo {:?}",
                c.scheme.name(),
                c.scenario,
                c.coupling.name(),
                m.metric,
                m.analytic,
                m.mujoco
            );
        }
    }
}

/// `ftauv compare` writes compare.json (with the fields), compare.md and the figures.
#[test]
fn compare_command_writes_its_report() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("cmp");
    let o = std::process::Command::new(env!("CARGO_BIN_EXE_ftauv"))
        .args(["compare", "--model", MODEL, "--out", out.to_str().unwrap(), "--open-loop-duration", "2", "--duration", "10"])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let j: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(out.join("compare.json")).unwrap()).unwrap();
    let ol = j["open_loop"].as_array().unwrap();
    assert_eq!(ol.len(), 6);
    for e in ol {
        for k in [
            "coupling",
            "dt",
            "max_pos_err_m",
            "final_pos_err_m",
            "max_att_err_rad",
            "max_v_err",
            "max_omega_err",
            "order_pos",
            "order_att",
        ] {
            assert!(e.get(k).is_some(), "open_loop entry lacks {k}");
        }
    }
    assert_eq!(ol[0]["coupling"], "callback");
    assert!(j["closed_loop"].as_array().unwrap().len() >= 8);
    assert!(j["breakdown"].as_array().unwrap().len() == 2);
    assert!(std::fs::read_to_string(out.join("compare.md")).unwrap().contains("| callback | 0.001 |"));
    for f in ["open_loop_trajectories.png", "open_loop_differences.png"] {
        assert!(std::fs::metadata(out.join(f)).unwrap().len() > 10_000, "{f}");
    }
}
