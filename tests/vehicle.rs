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
