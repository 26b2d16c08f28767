//! `ftauv run`'s way of running (`experiment::run_for_files`: a log thinned to the rows of
//! `timeseries.csv`, the metrics computed as the run goes) writes what the whole log writes:
//! the same rows, bit for bit, the same summary, and up to a failure the same trajectory.

use ftauv::gnc::control::Discretization;
use ftauv::outputs::report::Summary;
use ftauv::outputs::report::timeseries::{columns, rows};
use ftauv::sim::experiment::{self, ExperimentError, RunSpec};
use ftauv::sim::log::Log;
use ftauv::sim::registry::SchemeName;
use ftauv::sim::scenario::{ControlTiming, Scenario};

/// The rows at `decimation`, as bits (NaN columns compare equal).
fn bits(log: &Log, decimation: usize) -> Vec<Vec<u64>> {
    rows(log, decimation).map(|r| r.iter().map(|v| v.to_bits()).collect()).collect()
}

/// The summary without what produced it (the provenance names the call).
fn summary(o: &experiment::Outcome) -> serde_json::Value {
    let mut v = serde_json::to_value(Summary::of(o)).unwrap();
    v.as_object_mut().unwrap().remove("provenance");
    v
}

fn same_files(spec: &RunSpec) {
    let dec = spec.scenario.output.decimation;
    let full = experiment::run(spec).unwrap();
    let thin = experiment::run_for_files(spec).unwrap();
    let what = format!("{} on {} at decimation {dec}", spec.scheme.name(), spec.scenario.name);
    assert_eq!(thin.log.seen(), full.log.len(), "{what}");
    assert!(thin.log.len() <= full.log.len().div_ceil(dec.max(1)) + 1, "{what}: {} records kept", thin.log.len());
    assert_eq!(columns(&thin.log), columns(&full.log), "{what}");
    assert_eq!(bits(&thin.log, dec), bits(&full.log, dec), "{what}");
    assert_eq!(thin.metrics, full.metrics, "{what}");
    assert_eq!(summary(&thin), summary(&full), "{what}");
}

fn spec(scheme: &str, sc: Scenario) -> RunSpec {
    RunSpec::analytic(SchemeName::new(scheme).unwrap(), sc)
}

#[test]
fn a_thinned_run_writes_the_whole_logs_rows_and_summary() {
    // steps a multiple of the decimation (the last row is a kept one) and not (a tail row)
    for (dec, duration) in [(1, 12.0), (7, 12.0), (100, 12.5), (3, 12.001)] {
        let mut sc = Scenario::paper();
        sc.duration_s = duration;
        sc.output.decimation = dec;
        same_files(&spec("ft-output", sc.clone()));
        sc.control = ControlTiming::Sampled { rate_hz: 1000.0, discretization: Discretization::Implicit };
        same_files(&spec("ft-output", sc.clone()));
        sc.control = ControlTiming::Sampled { rate_hz: 200.0, discretization: Discretization::Explicit };
        same_files(&spec("backstepping", sc));
    }
    // measured values beside the true ones (non-ideal sensors), and the disturbance
    let mut realistic = Scenario::paper_realistic();
    realistic.duration_s = 15.0;
    realistic.output.decimation = 13;
    same_files(&spec("ft-output", realistic.clone()));
    same_files(&spec("pid", realistic));
    let mut disturbed = Scenario::paper_disturbed();
    disturbed.duration_s = 15.0;
    disturbed.output.decimation = 9;
    same_files(&spec("ft-state", disturbed));
}

#[test]
fn a_thinned_run_that_fails_keeps_its_trajectory_up_to_the_failure() {
    // a 50 % mismatch without limits at a coarse step: ft-output diverges within a few steps
    for (dec, control) in [
        (1, ControlTiming::Continuous),
        (2, ControlTiming::Continuous),
        (7, ControlTiming::Continuous),
        (7, ControlTiming::Sampled { rate_hz: 50.0, discretization: Discretization::Explicit }),
    ] {
        let mut sc = Scenario::paper();
        sc.duration_s = 50.0;
        sc.dt_s = 0.02;
        sc.control = control;
        sc.output.decimation = dec;
        sc.limits.force_n = None;
        sc.limits.moment_nm = None;
        sc.uncertainty.delta = 0.5;
        let s = spec("ft-output", sc);
        let log_of = |r: Result<experiment::Outcome, ExperimentError>| match r {
            Err(ExperimentError::Run { log: Some(log), .. }) => *log,
            Err(e) => panic!("failed without a log: {e}"),
            Ok(_) => panic!("the run was to diverge"),
        };
        let full = log_of(experiment::run(&s));
        let thin = log_of(experiment::run_for_files(&s));
        assert_eq!(thin.seen(), full.len());
        assert_eq!(bits(&thin, dec), bits(&full, dec), "decimation {dec}");
        assert_eq!(thin.records.last().map(|r| r.t), full.records.last().map(|r| r.t));
    }
}

#[cfg(feature = "mujoco")]
#[test]
fn a_thinned_run_with_thrusters_writes_their_columns_too() {
    let plant = experiment::PlantSetup::new(
        experiment::PlantKind::Analytic,
        ftauv::model::plant::Coupling::Callback,
        Some(std::path::Path::new("models/kambara-thrusters.xml")),
    )
    .unwrap();
    for dec in [1, 6] {
        let mut sc = Scenario::paper_thrusters_current();
        sc.duration_s = 8.0 + 0.01;
        sc.output.decimation = dec;
        let s = RunSpec::new(plant.clone(), SchemeName::FT_OUTPUT, sc).unwrap();
        same_files(&s);
        let thin = experiment::run_for_files(&s).unwrap();
        assert!(columns(&thin.log).iter().any(|c| c.starts_with("thrust_set_")) && thin.metrics.thrusters.is_some());
    }
}
