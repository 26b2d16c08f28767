//! Vehicles as data: `vehicles/kambara.toml` is the built-in Kambara, runs and the gain bounds
//! take any vehicle file, and a bad file is refused naming the field.

use std::process::Command;

use ftauv::model::vehicle::VehicleParams;

fn ftauv(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_ftauv")).args(args).output().expect("binary runs")
}

#[test]
fn the_kambara_file_is_the_built_in_vehicle() {
    let p = VehicleParams::from_file(std::path::Path::new("vehicles/kambara.toml")).unwrap();
    assert_eq!(p, VehicleParams::kambara());
}

#[test]
fn runs_and_bounds_take_any_vehicle_file() {
    let d = tempfile::tempdir().unwrap();
    let (a, b) = (d.path().join("a"), d.path().join("b"));
    let o = ftauv(&["run", "--vehicle", "vehicles/kambara.toml", "--duration", "5", "--out", a.to_str().unwrap()]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let o = ftauv(&["run", "--duration", "5", "--out", b.to_str().unwrap()]);
    assert!(o.status.success());
    assert_eq!(std::fs::read(a.join("timeseries.csv")).unwrap(), std::fs::read(b.join("timeseries.csv")).unwrap());
    // a heavier vehicle: Theorem 4's b1 = max 1/m_ii^2 follows it
    let text = std::fs::read_to_string("vehicles/kambara.toml").unwrap();
    let heavy = d.path().join("heavy.toml");
    std::fs::write(&heavy, text.replace("m1 = [175.4, 140.8, 140.8]", "m1 = [350.8, 281.6, 281.6]")).unwrap();
    let j = |args: &[&str]| -> serde_json::Value { serde_json::from_slice(&ftauv(args).stdout).unwrap() };
    let b_k = j(&["gains", "--json"])["b1"].as_f64().unwrap();
    let b_h = j(&["gains", "--json", "--vehicle", heavy.to_str().unwrap()])["b1"].as_f64().unwrap();
    assert!((b_k / b_h - 4.0).abs() < 1e-9, "{b_k} {b_h}");
    let o = ftauv(&["run", "--vehicle", heavy.to_str().unwrap(), "--duration", "5", "--out", a.to_str().unwrap()]);
    assert!(o.status.success());
    assert_ne!(std::fs::read(a.join("timeseries.csv")).unwrap(), std::fs::read(b.join("timeseries.csv")).unwrap());
}

#[test]
fn bad_vehicle_files_name_the_field() {
    let d = tempfile::tempdir().unwrap();
    let text = std::fs::read_to_string("vehicles/kambara.toml").unwrap();
    for (from, to, expect) in [
        ("m1 = [175.4, 140.8, 140.8]", "m1 = [175.4, 140.8, 140.8, 1.0]", "m1: invalid length 4"),
        ("m2 = [14.08, 12.98, 16.07]", "m2 = [14.08, -12.98, 16.07]", "`m55` = -12.98 is invalid"),
        ("weight = 1148.0", "weight = \"heavy\"", "weight: invalid type"),
        ("buoyancy = 1108.0", "buoyancy = 1108.0\nvolume = 1.0", "unknown field `volume`"),
    ] {
        let p = d.path().join("v.toml");
        std::fs::write(&p, text.replace(from, to)).unwrap();
        let o =
            ftauv(&["run", "--vehicle", p.to_str().unwrap(), "--duration", "1", "--out", d.path().join("o").to_str().unwrap()]);
        let e = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{e}");
        assert!(e.contains(expect), "`{expect}` not in {e}");
    }
}

/// A scenario names its vehicle: `scenarios/bluerov2-heavy.toml` alone flies the BlueROV2 (the
/// same run, byte for byte, as with `--vehicle` on the analytic plant and `--model` on MuJoCo).
#[test]
fn a_scenario_names_its_vehicle() {
    let d = tempfile::tempdir().unwrap();
    let out = |n: &str| d.path().join(n).to_str().unwrap().to_string();
    let sc = "scenarios/bluerov2-heavy.toml";
    let base = ["run", "--scenario", sc, "--scheme", "ft-output", "--duration", "3"];
    let run = |extra: &[&str], dir: &str| {
        let mut a: Vec<&str> = base.to_vec();
        a.extend_from_slice(extra);
        a.extend_from_slice(&["--out", dir]);
        let o = ftauv(&a);
        assert!(o.status.success(), "{a:?}: {}", String::from_utf8_lossy(&o.stderr));
        std::fs::read(std::path::Path::new(dir).join("timeseries.csv")).unwrap()
    };
    let alone = run(&[], &out("alone"));
    let given = run(&["--vehicle", "vehicles/bluerov2-heavy.toml"], &out("given"));
    assert_eq!(alone, given, "the scenario's vehicle is not the one --vehicle gives");
    // not Kambara: the same helix with Kambara's nominal vehicle is another run
    let summary: serde_json::Value =
        serde_json::from_slice(&std::fs::read(d.path().join("alone/summary.json")).unwrap()).unwrap();
    let m1 = summary["run"]["true_params"]["m1"][0].as_f64().unwrap();
    let bluerov2 = VehicleParams::from_file(std::path::Path::new("vehicles/bluerov2-heavy.toml")).unwrap();
    assert!((m1 / bluerov2.m1[0] - 1.0).abs() <= 0.031, "true m1 {m1} is not within 3 % of the BlueROV2's {}", bluerov2.m1[0]);
    #[cfg(feature = "mujoco")]
    {
        let mj = run(&["--plant", "mujoco"], &out("mj"));
        let mj_given = run(&["--plant", "mujoco", "--model", "models/bluerov2-heavy.xml"], &out("mj-given"));
        assert_eq!(mj, mj_given);
    }
    // the written scenario names the same files, absolute, and runs alone from anywhere
    let written = std::fs::read_to_string(d.path().join("alone/scenario.toml")).unwrap();
    let again = d.path().join("again.toml");
    std::fs::write(&again, &written).unwrap();
    assert!(written.contains("vehicle = \"/"), "{written}");
    let o = ftauv(&["run", "--scenario", again.to_str().unwrap(), "--scheme", "ft-output", "--duration", "3", "--out", &out("again")]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert_eq!(std::fs::read(d.path().join("again/timeseries.csv")).unwrap(), alone);
}

/// A command line that names another vehicle than the scenario is an error naming both files.
#[test]
fn a_vehicle_that_disagrees_with_the_scenario_is_refused() {
    let d = tempfile::tempdir().unwrap();
    let out = d.path().join("x");
    for (flag, file) in [("--vehicle", "vehicles/kambara.toml"), ("--model", "models/kambara.xml")] {
        let o = ftauv(&["run", "--scenario", "scenarios/bluerov2-heavy.toml", flag, file, "--out", out.to_str().unwrap()]);
        assert_eq!(o.status.code(), Some(2), "{flag}");
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(err.contains(file) && err.contains("bluerov2-heavy"), "{err}");
        assert!(!out.exists(), "a refused run wrote {}", out.display());
    }
}

/// The paths a scenario file names are relative to the file, not to the working directory.
#[test]
fn a_scenarios_vehicle_is_relative_to_the_file() {
    let d = tempfile::tempdir().unwrap();
    let sub = d.path().join("here");
    std::fs::create_dir(&sub).unwrap();
    std::fs::copy("vehicles/bluerov2-heavy.toml", sub.join("v.toml")).unwrap();
    let text = std::fs::read_to_string("scenarios/bluerov2-heavy.toml").unwrap();
    let text = text.replace("vehicle = \"../vehicles/bluerov2-heavy.toml\"", "vehicle = \"v.toml\"");
    let text = text.replace("model = \"../models/bluerov2-heavy.xml\"\n", "");
    std::fs::write(sub.join("s.toml"), text).unwrap();
    let s = ftauv::sim::scenario::Scenario::from_file(&sub.join("s.toml")).unwrap();
    assert_eq!(s.vehicle.as_deref(), Some(std::fs::canonicalize(sub.join("v.toml")).unwrap().as_path()));
    assert_eq!(s.model, None);
    // and a name that is not there is refused when the run is set up, naming it
    let gone = d.path().join("gone.toml");
    std::fs::write(&gone, std::fs::read_to_string(sub.join("s.toml")).unwrap().replace("\"v.toml\"", "\"nowhere.toml\"")).unwrap();
    let o = ftauv(&["run", "--scenario", gone.to_str().unwrap(), "--out", d.path().join("o").to_str().unwrap()]);
    assert_ne!(o.status.code(), Some(0));
    assert!(!o.status.code().is_some_and(|c| c == 101), "panicked");
    assert!(String::from_utf8_lossy(&o.stderr).contains("nowhere.toml"), "{}", String::from_utf8_lossy(&o.stderr));
}
