//! The hostile cases of issue 8, each as a new user would try it: the exit code the README
//! promises (0 success, 2 the user's input, 1 a run that failed; never 101, a panic) and a
//! message that names the cause in a readable length.

use std::path::Path;
use std::process::{Command, Output};

fn ftauv(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_ftauv")).args(args).output().expect("binary runs")
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// Exit `code`, and stderr that contains `needle` and stays readable.
#[track_caller]
fn expect(o: &Output, code: i32, needle: &str) {
    let e = stderr(o);
    assert_eq!(o.status.code(), Some(code), "stderr: {e}");
    assert!(e.contains(needle), "`{needle}` not in: {e}");
    assert!(e.len() < 2_000, "a {}-byte message", e.len());
    assert!(!e.contains("panicked"), "{e}");
}

fn scenario_with(dir: &Path, name: &str, from: &str, to: &str) -> String {
    let text = ftauv::scenario::Scenario::paper().to_toml();
    assert!(text.contains(from), "{from}");
    let p = dir.join(name);
    std::fs::write(&p, text.replacen(from, to, 1)).unwrap();
    p.to_str().unwrap().to_string()
}

#[test]
fn negative_numbers_reach_the_range_check() {
    expect(&ftauv(&["run", "--uncertainty", "-0.1"]), 2, "-0.1 must lie in [0, 0.5]");
    expect(&ftauv(&["run", "--dt", "-0.001"]), 2, "must be positive");
    expect(&ftauv(&["replay", "--input", "x.csv", "--out", "/tmp/x", "--dt", "-1"]), 2, "--dt -1");
}

#[test]
fn conflicting_or_ignored_flags_are_errors() {
    expect(&ftauv(&["run", "--coupling", "xfrc"]), 2, "--coupling applies to the MuJoCo plant only");
    expect(&ftauv(&["run", "--seed", "3", "--uncertainty-mode", "all-positive"]), 2, "--seed 3 has no effect");
    expect(&ftauv(&["--analytic", "--coupling", "xfrc"]), 2, "--coupling applies to the MuJoCo plant only");
}

#[test]
fn out_of_range_values_are_named() {
    let d = tempfile::tempdir().unwrap();
    let p = d.path();
    expect(&ftauv(&["--feasible-force", "1e308", "--analytic"]), 2, "--feasible-force 1e308 must lie in (0, 1e6]");
    let s = scenario_with(p, "rate.toml", "rate_rad_s = 0.1", "rate_rad_s = 1e308");
    expect(&ftauv(&["run", "--scenario", &s]), 2, "reference.rate_rad_s = 1e308");
    let s = scenario_with(p, "name.toml", "name = \"paper\"", "name = \"../../x\"");
    expect(&ftauv(&["run", "--scenario", &s]), 2, "name = \"../../x\" must be");
    let s = scenario_with(p, "ctl.toml", "name = \"paper\"", "name = \"a\\u0007b\"");
    expect(&ftauv(&["run", "--scenario", &s]), 2, "a\\u{7}b");
    let s = scenario_with(p, "v.toml", "v = [0.0, 0.0, 0.0]", "v = [nan, 0.0, 0.0]");
    expect(&ftauv(&["run", "--scenario", &s]), 2, "initial.v = [NaN, 0.0, 0.0] must be finite");
    expect(&ftauv(&["run", "--duration", "1e-10"]), 2, "a run needs at least one step");
    expect(&ftauv(&["run", "--duration", "10", "--control-rate", "0.01"]), 2, "the controller would sample only once");
    let s = scenario_with(p, "arr.toml", "r = [5.0, 18.0, -2.0]", "r = [5.0, 18.0, -2.0, 4.0]");
    expect(&ftauv(&["run", "--scenario", &s]), 2, "initial.r: invalid length 4, expected an array of exactly 3 numbers");
}

#[test]
fn files_that_never_end_or_loop_are_refused() {
    let d = tempfile::tempdir().unwrap();
    let (a, b) = (d.path().join("a"), d.path().join("b"));
    std::os::unix::fs::symlink(&b, &a).unwrap();
    std::os::unix::fs::symlink(&a, &b).unwrap();
    let a = a.to_str().unwrap();
    expect(&ftauv(&["run", "--scenario", a]), 2, "symbolic links");
    expect(&ftauv(&["replay", "--input", "/dev/zero", "--out", d.path().join("r").to_str().unwrap()]), 2, "not a regular file");
    expect(&ftauv(&["run", "--scenario", "/dev/zero"]), 2, "not a regular file");
    let big = d.path().join("big.toml");
    std::fs::write(&big, vec![b'#'; 2 << 20]).unwrap();
    expect(&ftauv(&["run", "--scenario", big.to_str().unwrap()]), 2, "the most accepted is 1 MiB");
    #[cfg(feature = "mujoco")]
    {
        expect(&ftauv(&["run", "--plant", "mujoco", "--model", a]), 2, "symbolic links");
        expect(&ftauv(&["run", "--plant", "mujoco", "--model", "/dev/zero"]), 2, "not a regular file");
        let inc = d.path().join("inc.xml");
        std::fs::write(&inc, r#"<mujoco><include file="/dev/zero"/></mujoco>"#).unwrap();
        expect(&ftauv(&["run", "--plant", "mujoco", "--model", inc.to_str().unwrap()]), 2, "/dev/zero: is not a regular file");
    }
}

#[test]
fn replay_inputs_are_checked_not_skipped_or_echoed_whole() {
    let d = tempfile::tempdir().unwrap();
    let out = d.path().join("r");
    let out = out.to_str().unwrap();
    // rows 0.1 ms apart, replayed at 1 ms: 9 rows in 10 would never act
    let mut csv = String::from("t,fx,fy,fz,mx,my,mz\n");
    for k in 0..=2000 {
        csv.push_str(&format!("{},{},0,0,0,0,0\n", k as f64 * 1e-4, k));
    }
    let f = d.path().join("dense.csv");
    std::fs::write(&f, csv).unwrap();
    expect(&ftauv(&["replay", "--input", f.to_str().unwrap(), "--out", out]), 2, "1800 of 2000 rows would never be applied");
    let o = ftauv(&["replay", "--input", f.to_str().unwrap(), "--out", out, "--dt", "1e-4"]);
    assert!(o.status.success(), "{}", stderr(&o));
    // a step so small the replay would never end is refused before anything is computed
    expect(&ftauv(&["replay", "--input", f.to_str().unwrap(), "--out", out, "--dt", "1e-12"]), 2, "at most 10000000 steps");
    // a 10 MB field is quoted in a few dozen characters
    let huge = format!("t,fx,fy,fz,mx,my,mz\n0,1,2,3,4,5,6\n1,{},2,3,4,5,6\n", "7".repeat(60_000) + "x");
    std::fs::write(&f, huge).unwrap();
    expect(&ftauv(&["replay", "--input", f.to_str().unwrap(), "--out", out]), 2, "(60001 bytes in all)` is not a number");
    let long_line = format!("t,fx,fy,fz,mx,my,mz\n0,{},2,3,4,5,6\n", "7".repeat(10 << 20));
    std::fs::write(&f, long_line).unwrap();
    expect(&ftauv(&["replay", "--input", f.to_str().unwrap(), "--out", out]), 2, "a line is longer than 64 KiB");
}

#[test]
fn gains_below_the_theorem_bounds_warn_or_fail() {
    let d = tempfile::tempdir().unwrap();
    let s = scenario_with(d.path(), "k1.toml", "k1 = 7.8759", "k1 = 5.0");
    let out = d.path().join("o");
    let o = ftauv(&["run", "--scenario", &s, "--duration", "1", "--out", out.to_str().unwrap()]);
    expect(
        &o,
        0,
        "warning: ft-output gains of scenario `paper` are below the theorems' lower bounds: k1 = 5 < 7.8759 (Theorem 4)",
    );
    let o = ftauv(&["run", "--scenario", &s, "--duration", "1", "--out", out.to_str().unwrap(), "--strict-gains"]);
    expect(&o, 2, "(--strict-gains)");
    // the state-feedback scheme is held to Theorem 1 (k1 >= 4.5139): 5 is enough there
    let o = ftauv(&["run", "--scheme", "ft-state", "--scenario", &s, "--duration", "1", "--out", out.to_str().unwrap()]);
    assert!(o.status.success() && !stderr(&o).contains("warning"), "{}", stderr(&o));
}

#[cfg(feature = "mujoco")]
#[test]
fn a_mujoco_reset_mid_step_is_one_clean_error_on_every_path() {
    let d = tempfile::tempdir().unwrap();
    let text = std::fs::read_to_string("models/kambara.xml").unwrap();
    // a vehicle inside the ranges a vehicle may have (src/vehicle/params.rs) that MuJoCo still
    // cannot step: the least rotational inertia with the largest buoyancy moment (values beyond
    // the ranges, such as B = 1e30, are refused before anything runs)
    for (name, edits) in [(
        "buoyancy.xml",
        [
            (r#"name="kambara/buoyancy" data="1108""#, r#"name="kambara/buoyancy" data="9e8""#),
            (r#"diaginertia="14.08 12.98 16.07""#, r#"diaginertia="1e-6 1e-6 1e-6""#),
        ],
    )] {
        let mut changed = text.clone();
        for (from, to) in edits {
            assert!(changed.contains(from), "{from}");
            changed = changed.replacen(from, to, 1);
        }
        let m = d.path().join(name);
        std::fs::write(&m, changed).unwrap();
        let m = m.to_str().unwrap();
        for rate in ["continuous", "1000"] {
            let out = d.path().join(format!("{name}-{rate}"));
            let o = ftauv(&[
                "run",
                "--plant",
                "mujoco",
                "--model",
                m,
                "--duration",
                "2",
                "--control-rate",
                rate,
                "--out",
                out.to_str().unwrap(),
            ]);
            // the same error whether MuJoCo resets inside a stage the controller sees (continuous)
            // or between samples
            expect(&o, 1, "mjWARN_BADQACC (bad qacc: MuJoCo reset the state)");
            assert!(out.join("failure.json").exists() && !out.join("summary.json").exists());
        }
    }
}

mod random_arguments {
    use super::*;
    use proptest::prelude::*;

    const FLAGS: &[&str] = &[
        "--dt",
        "--duration",
        "--control-rate",
        "--limit-force",
        "--limit-moment",
        "--limit-mode",
        "--uncertainty",
        "--uncertainty-mode",
        "--seed",
        "--disturbance",
        "--decimation",
        "--scheme",
        "--scenario",
        "--plant",
        "--coupling",
        "--strict-gains",
        "--bogus",
    ];
    const VALUES: &[&str] = &[
        "0",
        "-1",
        "-0.1",
        "1e-3",
        "0.01",
        "0.5",
        "2",
        "1000",
        "1e308",
        "nan",
        "inf",
        "none",
        "continuous",
        "per-axis",
        "norm",
        "random",
        "all-positive",
        "on",
        "off",
        "ft-output",
        "ft-state",
        "backstepping",
        "paper",
        "paper-disturbed",
        "analytic",
        "xfrc",
        "",
        "x",
        "18446744073709551616",
    ];

    proptest! {
        #![proptest_config(ProptestConfig {
            cases: 150,
            failure_persistence: None,
            rng_seed: proptest::test_runner::RngSeed::Fixed(0x5eed_f7a1),
            ..ProptestConfig::default()
        })]

        /// Random flags and values on `run` (kept short): exit 0, 1 or 2 with a message, never a
        /// panic or a signal.
        #[test]
        fn random_run_arguments_exit_cleanly(args in proptest::collection::vec((0..FLAGS.len(), 0..VALUES.len()), 0..5)) {
            let dir = tempfile::tempdir().unwrap();
            let out = dir.path().join("o");
            let mut argv: Vec<String> = vec!["run".into(), "--out".into(), out.to_str().unwrap().into()];
            for (f, v) in args {
                argv.push(FLAGS[f].into());
                if FLAGS[f] != "--strict-gains" {
                    argv.push(VALUES[v].into());
                }
            }
            // keep every accepted run short: a trailing duration wins unless the mutation set one
            if !argv.iter().any(|a| a == "--duration") {
                argv.extend(["--duration".into(), "0.2".into()]);
            }
            let refs: Vec<&str> = argv.iter().map(|s| s.as_str()).collect();
            let o = ftauv(&refs);
            let e = stderr(&o);
            prop_assert!(matches!(o.status.code(), Some(0..=2)), "{argv:?}: {:?} {e}", o.status);
            prop_assert!(!e.contains("panicked") && e.len() < 4_000, "{argv:?}: {e}");
            if o.status.code() != Some(0) {
                prop_assert!(e.contains("error"), "{argv:?}: {e}");
                prop_assert!(!out.join("manifest.json").exists(), "{argv:?}");
            } else {
                prop_assert!(ftauv::output::verify(&out).is_ok(), "{argv:?}");
            }
        }
    }
}
