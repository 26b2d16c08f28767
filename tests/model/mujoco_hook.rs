//! The passive hook's failure paths and the ownership of MuJoCo plants: a hook is active only
//! during the call that installed it; its first panic is kept, the remaining stages skipped, and
//! the data poisoned; a MuJoCo fatal error inside the hook is the typed `MjError::Fatal`; a plant
//! is an owned value that configures its own copy of the model and can move to another thread.
#![cfg(feature = "mujoco")]

use std::panic::{AssertUnwindSafe, catch_unwind};
use std::path::Path;
use std::sync::Arc;

use ftauv::sim::experiment::{PlantKind, PlantSetup};
use ftauv::model::mujoco::{Data, Integrator, MjError, Model, PassiveHook, PassiveStage};
use ftauv::model::plant::{Coupling, HeldForces, MujocoPlant, Plant, StageForces};
use ftauv::sim::scenario::Scenario;
use ftauv::model::vehicle::VehicleParams;
use ftauv::base::wrench::Wrench;

const MODEL: &str = "models/kambara.xml";

fn data() -> Data {
    let mut m = Model::load(Path::new(MODEL)).unwrap();
    m.set_integrator(Integrator::Rk4);
    Data::new(Arc::new(m)).unwrap()
}

/// Counts its calls; panics or raises a MuJoCo error at the first one if asked.
struct Probe {
    calls: usize,
    panic: bool,
    fatal: bool,
}

impl PassiveHook for Probe {
    fn passive(&mut self, st: &mut PassiveStage<'_>) {
        self.calls += 1;
        if self.fatal {
            st.raise_mujoco_error_for_test("raised inside the hook");
        }
        if self.panic {
            panic!("first panic, call {}", self.calls);
        }
    }
}

#[test]
fn a_hook_is_active_only_during_its_call() {
    let mut d = data();
    let mut probe = Probe { calls: 0, panic: false, fatal: false };
    d.step_with(&mut probe).unwrap();
    assert_eq!(probe.calls, 4, "one call per RK4 stage");
    d.step().unwrap();
    d.forward().unwrap();
    assert_eq!(probe.calls, 4, "the hook outlived its call");
}

#[test]
fn a_panicking_hook_keeps_its_first_panic_skips_the_rest_and_poisons_the_data() {
    let mut d = data();
    let mut probe = Probe { calls: 0, panic: true, fatal: false };
    let r = catch_unwind(AssertUnwindSafe(|| d.step_with(&mut probe)));
    let payload = r.expect_err("the hook's panic is resumed after the step");
    let msg = payload.downcast_ref::<String>().cloned().unwrap_or_default();
    assert_eq!(msg, "first panic, call 1");
    assert_eq!(probe.calls, 1, "the remaining stages were not skipped");
    assert_eq!(d.step(), Err(MjError::Poisoned));
    d.reset();
    d.step().unwrap();
    assert_eq!(probe.calls, 1);
}

#[test]
fn a_mujoco_error_inside_the_hook_is_a_typed_error() {
    let mut d = data();
    let mut probe = Probe { calls: 0, panic: false, fatal: true };
    match d.step_with(&mut probe) {
        Err(MjError::Fatal(msg)) => assert!(msg.contains("raised inside the hook"), "{msg}"),
        other => panic!("expected MjError::Fatal, got {other:?}"),
    }
    assert_eq!(probe.calls, 1);
    assert_eq!(d.step(), Err(MjError::Poisoned));
    d.reset();
    d.step().unwrap();
    // and through forward_with too
    let mut probe = Probe { calls: 0, panic: false, fatal: true };
    assert!(matches!(d.forward_with(&mut probe), Err(MjError::Fatal(_))));
}

#[test]
fn plants_are_owned_values_that_leave_the_callers_model_alone_and_move_between_threads() {
    let model = Model::load(Path::new(MODEL)).unwrap();
    let (dt0, int0) = (model.timestep(), model.integrator());
    let x0 = Scenario::paper().initial_state();
    let p = VehicleParams::kambara();
    let _plant = MujocoPlant::new(&model, &p, Coupling::Callback, 5e-4, 0.0, &x0).unwrap();
    assert_eq!((model.timestep(), model.integrator()), (dt0, int0), "the caller's model was changed");

    let setup = PlantSetup::new(PlantKind::Mujoco, Coupling::Callback, Some(Path::new(MODEL))).unwrap();
    let wrench = StageForces { control: Wrench::from_slice(&[100.0, -50.0, 20.0, 3.0, -2.0, 1.0]), ..Default::default() };
    let drive = move |mut plant: Box<dyn Plant + Send>| {
        for _ in 0..200 {
            plant.step(&mut HeldForces(wrench)).unwrap();
        }
        plant.state()
    };
    let here = drive(setup.build(&p, 1e-3, 0.0, &x0).unwrap());
    // built on this thread, stepped on another: the same trajectory, bit for bit
    let plant = setup.build(&p, 1e-3, 0.0, &x0).unwrap();
    let there = std::thread::spawn(move || drive(plant)).join().unwrap();
    assert_eq!(here, there);
}
