//! The finite-time scheme in a digital controller (issue 10): the explicit discretisation
//! chatters (the finding, kept as a regression), the implicit one does not, the roughness metric
//! agrees with one computed independently from `timeseries.csv`, and the continuous-time numbers
//! do not depend on any of it.

use std::process::Command;

use ftauv::gnc::control::Discretization;
use ftauv::sim::experiment::{Outcome, RunSpec, run};
use ftauv::sim::scenario::{ControlTiming, Scenario};
use ftauv::sim::registry::SchemeName;

/// Sec. V at the feasible limit (1000 N / 200 N m), 3 % all-positive, as in the issue.
fn scenario(control: ControlTiming) -> Scenario {
    let mut s = Scenario::paper();
    s.limits.force_n = Some(1000.0);
    s.control = control;
    s
}

fn outcome(scheme: SchemeName, control: ControlTiming) -> Outcome {
    run(&RunSpec::analytic(scheme, scenario(control))).unwrap()
}

fn sampled(rate_hz: f64, discretization: Discretization) -> ControlTiming {
    ControlTiming::Sampled { rate_hz, discretization }
}

/// At 100 Hz and 1 kHz the implicit discretisation's tail force TV stays within 1.2 x the
/// continuous-time value (84.4 N/s), its force never reverses sign at more than 1 % of the
/// tail's samples, and its tail mean error is within 10 % of the continuous one (7.52e-3 m);
/// it settles to 1 cm no later than 1.05 x the continuous run.
#[test]
fn the_implicit_discretisation_does_not_chatter() {
    let c = outcome(SchemeName::FT_OUTPUT, ControlTiming::Continuous);
    let (tv_c, e_c, s_c) =
        (c.metrics.roughness.force.tv_per_s_tail, c.metrics.tail20_mean.e_r, c.metrics.settle_s.e_r_001.unwrap());
    assert!((tv_c - 84.4).abs() < 1.0 && (e_c - 7.52e-3).abs() < 1e-4, "continuous: {tv_c} N/s, {e_c} m");
    for rate in [100.0, 1000.0] {
        let o = outcome(SchemeName::FT_OUTPUT, sampled(rate, Discretization::Implicit));
        let m = &o.metrics;
        let tv = m.roughness.force.tv_per_s_tail;
        assert!(tv <= 1.2 * tv_c, "{rate} Hz: TV {tv} N/s against {tv_c}");
        assert!(m.roughness.force.sign_change_share_tail <= 0.01 && !m.roughness.chatters(), "{rate} Hz: {:?}", m.roughness);
        assert!((m.tail20_mean.e_r - e_c).abs() <= 0.1 * e_c, "{rate} Hz: tail {} m against {e_c}", m.tail20_mean.e_r);
        assert!(m.settle_s.e_r_001.unwrap() <= 1.05 * s_c, "{rate} Hz: settles at {:?}", m.settle_s.e_r_001);
    }
}

/// The finding, as a regression: the explicit discretisation (the continuous law at each
/// sample) reproduces the numbers: tail force TV 5.0e4 N/s at 1 kHz and 4.3e5 N/s at
/// 100 Hz (the issue measured 5.6e4 and 4.3e5), bang-bang at 100 Hz (98.7 % saturated).
#[test]
fn the_explicit_discretisation_chatters_as_measured() {
    let k = outcome(SchemeName::FT_OUTPUT, sampled(1000.0, Discretization::Explicit));
    let tv = k.metrics.roughness.force.tv_per_s_tail;
    assert!((tv / 5.03e4 - 1.0).abs() < 0.02, "1 kHz: {tv}");
    assert!((k.metrics.tail20_mean.e_r - 7.52e-3).abs() < 1e-4);
    let h = outcome(SchemeName::FT_OUTPUT, sampled(100.0, Discretization::Explicit));
    let tv = h.metrics.roughness.force.tv_per_s_tail;
    assert!((tv / 4.28e5 - 1.0).abs() < 0.02, "100 Hz: {tv}");
    assert!((h.metrics.tail20_mean.e_r - 9.0e-3).abs() < 1e-4);
    assert!(h.metrics.saturated_fraction.force > 0.98 && h.metrics.roughness.chatters());
    // the other laws do not chatter at 1 kHz either way (one discretisation)
    for s in [SchemeName::FT_STATE, SchemeName::BACKSTEPPING] {
        let o = outcome(s.clone(), sampled(1000.0, Discretization::Explicit));
        assert!(o.metrics.roughness.force.tv_per_s_tail < 90.0, "{s:?}: {}", o.metrics.roughness.force.tv_per_s_tail);
        let i = outcome(s.clone(), sampled(1000.0, Discretization::Implicit));
        if s == SchemeName::BACKSTEPPING {
            assert_eq!(o.log.records, i.log.records, "backstepping has one discretisation");
        }
    }
}

/// The cause, measured: swapping the observer changes nothing (the passive, linear observer
/// (50) under the finite-time laws chatters as much), while the finite-time observer under the
/// backstepping laws does not chatter: the finite-time laws on a zero-order hold are the cause.
#[test]
fn the_laws_not_the_observer_chatter() {
    let ft_obs_bs = outcome(SchemeName::FT_OBSERVER_BACKSTEPPING, sampled(1000.0, Discretization::Explicit));
    assert!(ft_obs_bs.metrics.roughness.force.tv_per_s_tail < 90.0);
    let passive_ft = outcome(SchemeName::PASSIVE_OBSERVER_FT, sampled(1000.0, Discretization::Explicit));
    assert!(passive_ft.metrics.roughness.force.tv_per_s_tail > 1e4);
    // and the finite-time laws with the exact state chatter at 100 Hz, not at 1 kHz
    let st = |r| outcome(SchemeName::FT_STATE, sampled(r, Discretization::Explicit)).metrics.roughness.force.tv_per_s_tail;
    assert!(st(1000.0) < 90.0 && st(100.0) > 1e5);
}

/// The roughness in summary.json is the one computed independently from `timeseries.csv`
/// (every sample, `--decimation 1`), and the continuous-time run is unchanged by the option.
#[test]
fn roughness_matches_an_independent_computation_from_the_csv() {
    let d = tempfile::tempdir().unwrap();
    for (rate, disc) in [("100", "explicit"), ("100", "implicit"), ("continuous", "")] {
        let out = d.path().join(format!("{rate}{disc}"));
        let mut args = vec!["run", "--limit-force", "1000", "--duration", "30", "--decimation", "1", "--control-rate", rate];
        if !disc.is_empty() {
            args.extend(["--discretization", disc]);
        }
        args.extend(["--out", out.to_str().unwrap()]);
        let o = Command::new(env!("CARGO_BIN_EXE_ftauv")).args(&args).output().unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        let mut r = csv::Reader::from_path(out.join("timeseries.csv")).unwrap();
        let h = r.headers().unwrap().clone();
        let col = |n: &str| h.iter().position(|x| x == n).unwrap();
        let (t, fx, fy, fz) = (col("t"), col("tau_app_fx"), col("tau_app_fy"), col("tau_app_fz"));
        let rows: Vec<[f64; 4]> = r
            .records()
            .map(|x| {
                let x = x.unwrap();
                [t, fx, fy, fz].map(|i| x[i].parse::<f64>().unwrap())
            })
            .collect();
        let end = rows.last().unwrap()[0];
        let tail: f64 = rows
            .windows(2)
            .filter(|w| w[1][0] > end - 20.0)
            .map(|w| (1..4).map(|i| (w[1][i] - w[0][i]).abs()).sum::<f64>())
            .sum();
        let total: f64 = rows.windows(2).map(|w| (1..4).map(|i| (w[1][i] - w[0][i]).abs()).sum::<f64>()).sum();
        let j: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
        let f = &j["roughness"]["force"];
        let (tv, tv_tail) = (f["tv_per_s"].as_f64().unwrap(), f["tv_per_s_tail"].as_f64().unwrap());
        // the CSV holds 17 significant digits: the sums agree to 1e-9 relative
        assert!((tv - total / end).abs() <= 1e-9 * tv.max(1.0), "{rate} {disc}: {tv} vs {}", total / end);
        assert!((tv_tail - tail / 20.0).abs() <= 1e-6 * tv_tail.max(1.0), "{rate} {disc}: {tv_tail} vs {}", tail / 20.0);
        let stderr = String::from_utf8_lossy(&o.stderr);
        assert_eq!(stderr.contains("chatters"), disc == "explicit", "{rate} {disc}: {stderr}");
    }
}

/// `--discretization` where it has no effect is an error naming the conflict.
#[test]
fn discretization_without_sampling_is_refused() {
    let d = tempfile::tempdir().unwrap();
    for args in
        [vec!["run", "--discretization", "explicit", "--control-rate", "continuous"], vec!["run", "--discretization", "implicit"]]
    {
        let o = Command::new(env!("CARGO_BIN_EXE_ftauv"))
            .args(&args)
            .args(["--duration", "1", "--out", d.path().join("x").to_str().unwrap()])
            .output()
            .unwrap();
        assert_eq!(o.status.code(), Some(2));
        assert!(String::from_utf8_lossy(&o.stderr).contains("--discretization"), "{}", String::from_utf8_lossy(&o.stderr));
    }
}

/// `ftauv sampling` runs every scheme at every rate and step, writes its report, and finds
/// that the explicit finite-time output feedback is sound only at 10 kHz while the implicit one
/// is sound down to 50 Hz (a 30 s horizon keeps the test short).
#[test]
fn the_sampling_study_states_where_each_scheme_degrades() {
    let d = tempfile::tempdir().unwrap();
    let out = d.path().join("s");
    let o = Command::new(env!("CARGO_BIN_EXE_ftauv"))
        .args(["sampling", "--schemes", "ft-output,pid", "--duration", "30", "--out", out.to_str().unwrap()])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let j: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(out.join("sampling.json")).unwrap()).unwrap();
    assert_eq!(j["rows"].as_array().unwrap().len(), 2 * 18);
    let th = &j["thresholds"][0];
    assert_eq!(th["scheme"], "ft-output");
    assert_eq!(th["explicit_min_rate_hz"], 10000.0);
    assert_eq!(th["implicit_min_rate_hz"], 50.0);
    for f in ["report.md", "sampling.csv", "rates.png", "rates.svg", "steps.png", "steps.svg", "manifest.json"] {
        assert!(out.join(f).is_file(), "{f}");
    }
    let csv = std::fs::read_to_string(out.join("sampling.csv")).unwrap();
    assert_eq!(csv.lines().count(), 1 + 2 * 18);
}
