//! Bring your own scheme (docs/src/guides/own-scheme.md shows this file whole): a controller
//! written from scratch, paired with an observer, registered by name and run on the paper's
//! scenario beside the paper's scheme. `cargo run --release --example own_scheme`.

use ftauv::prelude::*;
use nalgebra::Vector3;

/// A PD on position and attitude of the measured state, with the reference's velocity fed
/// forward: the first thing one tries.
struct MyPd {
    m1: Vector3<f64>,
    m2: Vector3<f64>,
}

impl Controller for MyPd {
    /// No state of its own (a PID would keep its integral here).
    type State = ();

    fn init(&mut self, _target0: &Target) {}

    /// The wrench (B frame) from the estimate `r^`, `v^`, the measured `q`, `omega` (in `y`) and
    /// the desired motion.
    fn command<O: Observer>(&self, y: &OutputMeasurement, seen: &Seen<'_, O>, _: &(), t: &Target) -> Wrench {
        let (r, v) = seen.estimate();
        let (kp, kd) = (3.0, 3.0);
        let a = -(r - t.rs.r_d) * kp - (t.des.rot * v - t.rs.r_d_dot) * kd;
        let s = if t.des.e_q.eta < 0.0 { -1.0 } else { 1.0 };
        Wrench::new(
            self.m1.component_mul(&(t.des.rot.transpose() * a)),
            -self.m2.component_mul(&(t.des.e_q.eps * (8.0 * s) + y.w * 4.0)),
        )
    }

    fn rate<O: Observer>(&self, _: &OutputMeasurement, _: &Seen<'_, O>, _: &(), _: &Target) {}
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    // one line: the name, a description, and how to build it from the scenario and the nominal
    // vehicle (here the observer is the measured state itself)
    register("my-pd", "my PD on the measured state", |_scenario, nominal| {
        Composed::new(Measured { m1: nominal.m1 }, MyPd { m1: nominal.m1, m2: nominal.m2 })
    })?;
    for name in ["my-pd", "ft-output"] {
        let mut scenario = Scenario::paper();
        scenario.limits.force_n = Some(1000.0);
        let outcome = run(&RunSpec::analytic(SchemeName::new(name)?, scenario))?;
        // every digit (`{:e}` round-trips): the same PD written in Python
        // (python/tests/test_controller.py) reproduces it
        println!("{name:>10}: tail mean |e_r| {:e} m", outcome.metrics.tail20_mean.e_r);
    }
    Ok(())
}
