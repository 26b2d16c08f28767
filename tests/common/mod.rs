//! Helpers shared by the integration tests.
#![allow(dead_code)]

use ftauv::gnc::control::Saturation;
use ftauv::sim::experiment::{self, Outcome, RunSpec};
use ftauv::base::integrate::Tableau;
use ftauv::model::plant::{Plant, PlantError, PlantState, StageForces, StageInput};
use ftauv::sim::scenario::{ControlTiming, Scenario};
use ftauv::sim::registry::SchemeName;
use ftauv::model::vehicle::{Uncertainty, VehicleParams};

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
pub fn run(scheme: SchemeName, scenario: Scenario) -> Outcome {
    let spec = RunSpec::analytic(scheme, scenario);
    experiment::run(&spec).expect("run succeeds")
}

/// A plant wrapper whose every reported velocity is NaN, in the state it reports and in the
/// states it hands to the stage forces: anything that reads v is poisoned.
pub struct VelocityBlind<'a, P: Plant>(pub &'a mut P);

struct Blindfold<'a>(&'a mut dyn StageInput);

fn blind(x: &PlantState) -> PlantState {
    PlantState { v: nalgebra::Vector3::repeat(f64::NAN), ..*x }
}

impl StageInput for Blindfold<'_> {
    fn forces(&mut self, stage: usize, t: f64, x: &PlantState) -> StageForces {
        self.0.forces(stage, t, &blind(x))
    }
}

impl<P: Plant> Plant for VelocityBlind<'_, P> {
    fn name(&self) -> &'static str {
        self.0.name()
    }
    fn time(&self) -> f64 {
        self.0.time()
    }
    fn dt(&self) -> f64 {
        self.0.dt()
    }
    fn state(&self) -> PlantState {
        blind(&self.0.state())
    }
    fn params(&self) -> &VehicleParams {
        self.0.params()
    }
    fn set_state(&mut self, t: f64, x: &PlantState) -> Result<(), PlantError> {
        self.0.set_state(t, x)
    }
    fn stage_tableau(&self) -> Option<&'static Tableau> {
        self.0.stage_tableau()
    }
    fn set_current(&mut self, c: Option<ftauv::model::current::Current>) -> Result<(), PlantError> {
        self.0.set_current(c)
    }
    fn current(&self) -> Option<&ftauv::model::current::Current> {
        self.0.current()
    }
    fn step(&mut self, input: &mut dyn StageInput) -> Result<(), PlantError> {
        self.0.step(&mut Blindfold(input))
    }
}
