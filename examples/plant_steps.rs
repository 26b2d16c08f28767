//! `N` steps of the analytic plant with a constant wrench, for instruction counts under
//! `valgrind --tool=callgrind` (repeatable, unlike wall-clock time on a shared machine), to set
//! beside `benches/c_reference/fossen_rk4.c`:
//!
//! ```sh
//! cargo build --release --example plant_steps
//! valgrind --tool=callgrind --callgrind-out-file=/dev/null target/release/examples/plant_steps 1000000
//! ```
use ftauv::model::plant::{AnalyticPlant, HeldForces, Plant, StageForces};
use ftauv::sim::scenario::Scenario;
use ftauv::model::vehicle::VehicleParams;
use ftauv::base::wrench::Wrench;
use nalgebra::Vector3;

fn main() {
    let n: usize = std::env::args().nth(1).and_then(|a| a.parse().ok()).unwrap_or(1_000_000);
    let sc = Scenario::paper();
    let p = sc.uncertainty.apply(&VehicleParams::kambara()).expect("valid");
    let mut plant = AnalyticPlant::new(p, 1e-3, 0.0, sc.initial_state()).expect("valid");
    let mut input = HeldForces(StageForces {
        control: Wrench::new(Vector3::new(300.0, -200.0, 50.0), Vector3::new(10.0, -5.0, 8.0)),
        disturbance: Wrench::zero(),
    });
    for _ in 0..n {
        plant.step(&mut input).expect("finite");
    }
    println!("{n} steps, final r = {:?}", plant.state().r.as_slice());
}
