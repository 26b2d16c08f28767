//! The command line as a user meets it: outputs, exit codes, messages.

use std::path::Path;
use std::process::{Command, Output};

fn ftauv(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_ftauv")).args(args).output().expect("binary runs")
}

fn text(o: &Output) -> (String, String) {
    (String::from_utf8_lossy(&o.stdout).into(), String::from_utf8_lossy(&o.stderr).into())
}

#[test]
fn gains_prints_the_bounds_beside_table1() {
    let o = ftauv(&["gains"]);
    let (out, _) = text(&o);
    assert!(o.status.success());
    for s in ["7.8759", "240.0121", "3.9776", "Table I", "satisfy"] {
        assert!(out.contains(s), "`{s}` missing from:\n{out}");
    }
    let j = ftauv(&["gains", "--json"]);
    let v: serde_json::Value = serde_json::from_slice(&j.stdout).unwrap();
    assert!((v["thm4_k2_min"].as_f64().unwrap() - 240.0121).abs() < 1e-4);
}

fn read_json(p: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(p).unwrap()).unwrap()
}

#[test]
fn run_writes_timeseries_and_summary() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("run");
    let o = ftauv(&[
        "run",
        "--plant",
        "analytic",
        "--scheme",
        "ft-output",
        "--scenario",
        "paper",
        "--limit-force",
        "1000",
        "--duration",
        "30",
        "--out",
        out.to_str().unwrap(),
    ]);
    let (stdout, stderr) = text(&o);
    assert!(o.status.success(), "{stderr}");
    assert!(stdout.contains("ft-output") && stdout.contains("feasible"), "{stdout}");
    let s = read_json(&out.join("summary.json"));
    assert_eq!(s["plant"], "analytic");
    assert_eq!(s["scheme"], "ft-output");
    assert_eq!(s["scenario"], "paper");
    for k in ["e_r<0.05", "e_r<0.01", "r_tilde<0.01", "v_tilde<0.01"] {
        assert!(s["settle_s"].get(k).is_some(), "settle_s.{k}");
    }
    for block in ["tail20_mean", "tail20_max"] {
        for k in ["e_r", "e_v", "e_eps", "e_omega", "r_tilde", "v_tilde"] {
            assert!(s[block].get(k).is_some(), "{block}.{k}");
        }
    }
    for k in ["force_N", "moment_Nm"] {
        assert!(s["peak_commanded"][k].is_f64() && s["peak_applied"][k].is_f64());
    }
    assert!(s["saturated_fraction"]["force"].is_f64() && s["saturated_fraction"]["moment"].is_f64());
    assert!(s["final_e_eta"].as_f64().unwrap() < -0.999);
    assert_eq!(s["feasibility"]["required_force_N"].as_array().unwrap().len(), 3);
    assert_eq!(s["feasibility"]["required_moment_Nm"].as_array().unwrap().len(), 3);
    assert_eq!(s["feasibility"]["feasible"], true);
    let p = &s["provenance"];
    assert!(p["version"].is_string() && p["git"].is_string() && p["config_sha256"].as_str().unwrap().len() == 64);
    assert!(p.get("seed").is_some());
    assert!(s["settle_s"]["e_r<0.05"].as_f64().unwrap() < 10.0);

    let csv = std::fs::read_to_string(out.join("timeseries.csv")).unwrap();
    let header: Vec<&str> = csv.lines().next().unwrap().split(',').collect();
    for c in [
        "t",
        "r_x",
        "q_eta",
        "v_1",
        "omega_3",
        "r_d_y",
        "e_r_z",
        "e_q_eps1",
        "e_v_2",
        "e_omega_1",
        "r_hat_x",
        "v_hat_3",
        "r_tilde_y",
        "v_tilde_1",
        "tau_cmd_fx",
        "tau_app_mz",
        "tau_d_fy",
    ] {
        assert!(header.contains(&c), "column {c}");
    }
    // decimation 10 over 30 s at 1 ms: 3001 rows (the last sample included) + header
    assert_eq!(csv.lines().count(), 3002);
    let scenario = std::fs::read_to_string(out.join("scenario.toml")).unwrap();
    assert!(scenario.contains("force_n = 1000.0"));
}

#[test]
fn same_inputs_give_the_same_numbers() {
    let dir = tempfile::tempdir().unwrap();
    let run = |name: &str| {
        let out = dir.path().join(name);
        let o = ftauv(&["run", "--duration", "5", "--seed", "11", "--disturbance", "on", "--out", out.to_str().unwrap()]);
        assert!(o.status.success());
        (std::fs::read(out.join("timeseries.csv")).unwrap(), read_json(&out.join("summary.json")))
    };
    let (a, sa) = run("a");
    let (b, sb) = run("b");
    assert!(a == b, "time series differ between identical runs");
    assert_eq!(sa["provenance"]["config_sha256"], sb["provenance"]["config_sha256"]);
    assert_eq!(sa["provenance"]["seed"], 11);
    assert_eq!(sa["tail20_mean"], sb["tail20_mean"]);
}

#[test]
fn bad_arguments_exit_2_with_a_message() {
    for args in [
        vec!["run", "--plant", "submarine"],
        vec!["run", "--scheme", "lqr"],
        vec!["run", "--limit-force", "-5"],
        vec!["run", "--limit-force", "lots"],
        vec!["run", "--dt", "0"],
        vec!["run", "--dt", "0.0007"],
        vec!["run", "--control-rate", "300"],
        vec!["run", "--uncertainty", "2"],
        vec!["run", "--scenario", "nope"],
        vec!["run", "--scenario", "missing.toml"],
        vec!["gains", "--phi1", "-3"],
        vec!["run", "--seed", "18446744073709551615"],
        vec!["run", "--duration", "100000"],
        vec!["frobnicate"],
    ] {
        let o = ftauv(&args);
        let (_, err) = text(&o);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
        assert!(err.contains("error"), "{args:?}: {err}");
        assert!(!err.contains("panicked"), "{args:?} panicked: {err}");
    }
}

/// `FTAUV_LANES` (the sweep's lane width) takes 4 or 8; anything else is refused before anything
/// runs, not ignored.
#[test]
fn a_bad_lane_width_exits_2_with_a_message() {
    for bad in ["16", "four", ""] {
        let o = Command::new(env!("CARGO_BIN_EXE_ftauv")).args(["schemes"]).env("FTAUV_LANES", bad).output().unwrap();
        let (_, err) = text(&o);
        assert_eq!(o.status.code(), Some(2), "FTAUV_LANES={bad:?}: {err}");
        assert!(err.contains("FTAUV_LANES") && err.contains("4 or 8"), "{err}");
    }
    for good in ["4", "8"] {
        let o = Command::new(env!("CARGO_BIN_EXE_ftauv")).args(["schemes"]).env("FTAUV_LANES", good).output().unwrap();
        assert!(o.status.success(), "FTAUV_LANES={good}: {}", text(&o).1);
    }
}

#[test]
fn a_diverging_run_fails_cleanly() {
    let dir = tempfile::tempdir().unwrap();
    let o =
        ftauv(&["run", "--dt", "0.05", "--limit-force", "none", "--limit-moment", "none", "--out", dir.path().to_str().unwrap()]);
    let (_, err) = text(&o);
    assert_eq!(o.status.code(), Some(1), "{err}");
    assert!(err.contains("diverged"), "{err}");
    assert!(!err.contains("panicked"));
}
