//! Criterion benchmarks of the MuJoCo co-simulation: the plant step in each coupling against a
//! bare RK4 `mj_step` of the same model (target: the co-simulation adds at most 50 %), and the
//! whole 100 s `paper` scenario on the MuJoCo plant. Results: README, "Performance".

use std::hint::black_box;
use std::path::Path;

use criterion::{Criterion, criterion_group, criterion_main};
use ftauv::model::disturbance::Disturbance;
use ftauv::sim::experiment::{self, PlantKind, PlantSetup, RunSpec};
use ftauv::model::mujoco::{Data, Integrator, Model};
use ftauv::model::plant::{Coupling, MujocoPlant, Plant, PlantState, StageForces, StageInput};
use ftauv::sim::scenario::{ControlTiming, Scenario};
use ftauv::sim::registry::SchemeName;
use ftauv::model::vehicle::VehicleParams;
use ftauv::base::wrench::Wrench;
use nalgebra::Vector3;

const MODEL: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../models/kambara.xml");

/// A constant thrust plus the paper's disturbance, evaluated wherever the plant asks.
struct Input;

impl StageInput for Input {
    fn forces(&mut self, _: usize, t: f64, _: &PlantState) -> StageForces {
        StageForces {
            control: Wrench::new(Vector3::new(300.0, -200.0, 50.0), Vector3::new(10.0, -5.0, 8.0)),
            disturbance: Disturbance::paper().at(t),
        }
    }
}

fn steps(c: &mut Criterion) {
    let mut g = c.benchmark_group("MuJoCo step, dt = 1 ms, RK4");
    let sc = Scenario::paper();
    let x0 = sc.initial_state();

    let mut bare = Model::load(Path::new(MODEL)).unwrap();
    bare.set_integrator(Integrator::Rk4);
    bare.set_timestep(1e-3);
    let mut data = Data::new(std::sync::Arc::new(bare)).unwrap();
    let (qpos, qvel) = ftauv::base::frames::state_to_mujoco(&x0);
    data.qpos_mut()[..7].copy_from_slice(&qpos);
    data.qvel_mut()[..6].copy_from_slice(&qvel);
    g.bench_function("bare mj_step", |b| b.iter(|| data.step().unwrap()));

    let p = sc.uncertainty.apply(&VehicleParams::kambara()).unwrap();
    for coupling in [Coupling::Xfrc, Coupling::Callback] {
        let m = Model::load(Path::new(MODEL)).unwrap();
        let mut plant = MujocoPlant::new(&m, &p, coupling, 1e-3, 0.0, &x0).unwrap();
        g.bench_function(format!("plant step, {} coupling", coupling.name()), |b| {
            b.iter(|| {
                plant.step(black_box(&mut Input)).unwrap();
                if plant.time() > 20.0 {
                    plant.set_state(0.0, &x0).unwrap();
                }
            })
        });
    }
    g.finish();
}

fn scenario(c: &mut Criterion) {
    let mut g = c.benchmark_group("paper scenario 100 s at 1 ms (ft-output, MuJoCo)");
    g.sample_size(10);
    for (coupling, timing, name) in [
        (Coupling::Callback, ControlTiming::Continuous, "callback, control at every stage"),
        (
            Coupling::Xfrc,
            ControlTiming::Sampled { rate_hz: 1000.0, discretization: Default::default() },
            "xfrc, control sampled at 1 kHz",
        ),
    ] {
        let mut sc = Scenario::paper();
        sc.control = timing;
        sc.limits.force_n = Some(1000.0);
        let setup = PlantSetup::new(PlantKind::Mujoco, coupling, Some(Path::new(MODEL))).unwrap();
        let spec = RunSpec::new(setup, SchemeName::FT_OUTPUT, sc).unwrap();
        g.bench_function(name, |b| b.iter(|| black_box(experiment::run(&spec).unwrap())));
    }
    g.finish();
}

criterion_group!(benches, steps, scenario);
criterion_main!(benches);
