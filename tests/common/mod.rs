//! Helpers shared by the integration tests.
#![allow(dead_code)]

use ftauv::control::Saturation;
use ftauv::experiment::{self, Outcome, RunSpec};
use ftauv::scenario::{ControlTiming, Scenario};
use ftauv::scheme::SchemeKind;
use ftauv::vehicle::Uncertainty;

/// The paper scenario with the exact model, no disturbance and no saturation.
pub fn ideal(duration_s: f64) -> Scenario {
    let mut s = Scenario::paper();
    s.uncertainty = Uncertainty::exact();
    s.limits = Saturation::none();
    s.duration_s = duration_s;
    s.control = ControlTiming::Continuous;
    s
}

/// Run a scheme on the analytic plant.
pub fn run(scheme: SchemeKind, scenario: Scenario) -> Outcome {
    let spec = RunSpec::analytic(scheme, scenario);
    experiment::run(&spec).expect("run succeeds")
}
