//! Scenario files: the example files, and clear errors for bad ones.

use ftauv::sim::scenario::{ControlTiming, Scenario};
use ftauv::model::vehicle::UncertaintyMode;

#[test]
fn example_file_equals_the_preset() {
    let s = Scenario::load("scenarios/paper.toml").unwrap();
    assert_eq!(s, Scenario::paper());
}

#[test]
fn second_example_parses_every_variant() {
    let s = Scenario::load("scenarios/feasible-sampled.toml").unwrap();
    assert_eq!(s.control, ControlTiming::Sampled { rate_hz: 100.0, discretization: Default::default() });
    assert_eq!(s.uncertainty.mode, UncertaintyMode::Random { seed: 7 });
    assert!(s.disturbance.enabled);
    assert_eq!(s.steps_per_sample(), 10);
}

#[test]
fn signs_table_parses() {
    let t = Scenario::paper().to_toml().replace("mode = \"all-positive\"", "mode = { signs = { m11 = -1, W = 0 } }");
    let s = Scenario::from_toml(&t).unwrap();
    s.validate().unwrap();
    let p = s.uncertainty.apply(&ftauv::model::vehicle::VehicleParams::kambara()).unwrap();
    assert!((p.m1.x - 175.4 * 0.97).abs() < 1e-12 && p.weight == 1148.0);
}

#[test]
fn errors_name_the_file_and_the_field() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("bad.toml");
    let text = std::fs::read_to_string("scenarios/paper.toml").unwrap();
    for (bad, expect) in [
        (text.replace("dt_s = 0.001", "dt_s = 0.001\nbogus = 3"), "unknown field `bogus`"),
        (text.replace("k2 = 240.0121\n", ""), "missing field `k2`"),
        (text.replace("p1 = \"15/17\"", "p1 = \"16/17\""), "ratio of odd"),
        (text.replace("delta = 0.03", "delta = 3"), "delta = 3 is out of range"),
        (text.replace("force_n = 500.0", "force_n = -5.0"), "force limit = -5"),
        (text.replace("mode = \"per-axis\"", "mode = \"diagonal\""), "unknown variant `diagonal`"),
        (text.replace("dt_s = 0.001", "dt_s = 0.003"), "whole number of steps"),
        (text.replace("q = [-0.5, -0.6928", "q = [-0.9, -0.6928"), "unit quaternion"),
    ] {
        std::fs::write(&path, bad).unwrap();
        let e = Scenario::load(path.to_str().unwrap()).unwrap_err().to_string();
        assert!(e.contains(expect), "expected `{expect}` in `{e}`");
    }
    let e = Scenario::load("no/such/file.toml").unwrap_err().to_string();
    assert!(e.contains("cannot read scenario file no/such/file.toml"), "{e}");
}
