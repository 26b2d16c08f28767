//! Physics of the analytic plant (24)-(25): energy, skew-symmetry of C, inertia, quaternion norm,
//! the restoring forces (19), and the integrator's convergence order.

use ftauv::base::math::Quat;
use ftauv::model::plant::{AnalyticPlant, HeldForces, Plant, PlantState, StageForces, StageInput};
use ftauv::model::vehicle::{VehicleParams, coriolis, kinetic_energy, restoring, restoring_eq19};
use ftauv::base::wrench::Wrench;
use nalgebra::Vector3;
use proptest::prelude::*;

/// Sec. V's initial state with a non-zero translational velocity.
fn moving_state() -> PlantState {
    PlantState {
        r: Vector3::new(5.0, 18.0, -2.0),
        q: Quat::from_wxyz([-0.5, -0.6928, 0.1732, 0.4899]).normalized(),
        v: Vector3::new(1.2, -0.4, 0.3),
        w: Vector3::new(2.1, -1.3, 1.6),
    }
}

/// No damping, W = B and r_B = r_G = 0: no force but the (workless) Coriolis terms.
fn conservative() -> VehicleParams {
    let mut p = VehicleParams::kambara();
    p.d1_lin = Vector3::zeros();
    p.d1_quad = Vector3::zeros();
    p.d2_lin = Vector3::zeros();
    p.d2_quad = Vector3::zeros();
    p.buoyancy = p.weight;
    p.r_b = Vector3::zeros();
    p
}

#[test]
fn kinetic_energy_is_conserved_without_damping_and_restoring() {
    let p = conservative();
    let mut plant = AnalyticPlant::new(p.clone(), 1e-3, 0.0, moving_state()).unwrap();
    let e0 = kinetic_energy(&p, &plant.state().v, &plant.state().w);
    let mut worst: f64 = 0.0;
    for _ in 0..20_000 {
        plant.step(&mut HeldForces::default()).unwrap();
        let x = plant.state();
        worst = worst.max((kinetic_energy(&p, &x.v, &x.w) - e0).abs() / e0);
    }
    // RK4 at 1 ms over 20 s with |omega| ~ 3 rad/s: the drift is far below this.
    assert!(worst < 1e-9, "relative energy drift {worst:e}");
}

#[test]
fn kinetic_energy_never_increases_with_damping() {
    let mut p = VehicleParams::kambara();
    p.buoyancy = p.weight;
    p.r_b = Vector3::zeros();
    let mut plant = AnalyticPlant::new(p.clone(), 1e-3, 0.0, moving_state()).unwrap();
    let mut e = kinetic_energy(&p, &plant.state().v, &plant.state().w);
    let e0 = e;
    for k in 0..20_000 {
        plant.step(&mut HeldForces::default()).unwrap();
        let x = plant.state();
        let e1 = kinetic_energy(&p, &x.v, &x.w);
        assert!(e1 <= e + 1e-12 * e0, "energy rose at step {k}: {e} -> {e1}");
        e = e1;
    }
    assert!(e < 1e-3 * e0, "damping dissipates: {e} of {e0}");
}

proptest! {
    /// nu^T C(nu) nu = 0: C of (21) is skew-symmetric and does no work.
    #[test]
    fn coriolis_does_no_work(v in prop::array::uniform3(-5.0..5.0f64), w in prop::array::uniform3(-5.0..5.0f64)) {
        let p = VehicleParams::kambara();
        let (v, w) = (Vector3::from(v), Vector3::from(w));
        let c = coriolis(&p, &v, &w);
        let work = v.dot(&c.force) + w.dot(&c.moment);
        let scale = (p.m1.amax() * v.norm() * (v.norm() + w.norm()) * w.norm()).max(1e-12);
        prop_assert!(work.abs() <= 1e-13 * scale, "work {work}");
    }

    /// (19) as printed equals Fossen's restoring vector -[f_G + f_B; r_G x f_G + r_B x f_B].
    #[test]
    fn restoring_matches_eq19(a in -1.0..1.0f64, b in -1.0..1.0f64, c in -1.0..1.0f64, d in -1.0..1.0f64,
                              rg in prop::array::uniform3(-0.2..0.2f64)) {
        prop_assume!(a * a + b * b + c * c + d * d > 1e-3);
        let q = Quat::new(a, Vector3::new(b, c, d)).normalized();
        let mut p = VehicleParams::kambara();
        p.r_g = Vector3::from(rg);
        let g = restoring(&p, &q);
        let g19 = restoring_eq19(&p, &q);
        prop_assert!((g.to_vector6() - g19.to_vector6()).norm() < 1e-10);
    }
}

#[test]
fn restoring_force_signs_in_ned() {
    let p = VehicleParams::kambara();
    let g = restoring(&p, &Quat::identity());
    // Level: net weight W - B = 40 N acts along +z (down) on the vehicle: -g1 = [0, 0, 40].
    assert!((g.force - Vector3::new(0.0, 0.0, -40.0)).norm() < 1e-12);
    // r_B above the CG (z_B < 0) gives a righting moment for a roll angle phi > 0: -g2_x < 0.
    let rolled = Quat::from_axis_angle(&Vector3::x(), 0.2);
    assert!(-restoring(&p, &rolled).moment.x < 0.0);
}

#[test]
fn inertia_is_symmetric_positive_definite() {
    for p in [VehicleParams::kambara(), ftauv::model::vehicle::Uncertainty::default().apply(&VehicleParams::kambara()).unwrap()] {
        let m = p.mass_matrix();
        assert_eq!(m, m.transpose());
        assert!(m.cholesky().is_some());
    }
}

#[test]
fn quaternion_stays_unit_over_100_s() {
    let mut plant = AnalyticPlant::new(VehicleParams::kambara(), 1e-3, 0.0, moving_state()).unwrap();
    let mut input = SmoothInput;
    let mut worst: f64 = 0.0;
    for _ in 0..100_000 {
        plant.step(&mut input).unwrap();
        worst = worst.max((plant.state().q.norm() - 1.0).abs());
    }
    assert!(worst <= 1e-12, "| |q| - 1 | up to {worst:e}");
}

/// A smooth body-frame multi-sine wrench of realistic size.
struct SmoothInput;

impl StageInput for SmoothInput {
    fn forces(&mut self, _: usize, t: f64, _: &PlantState) -> StageForces {
        StageForces {
            control: Wrench::new(
                Vector3::new(300.0 + 80.0 * (0.9 * t).sin(), 60.0 * (1.3 * t).cos(), -40.0 + 30.0 * (0.7 * t).sin()),
                Vector3::new(8.0 * (1.1 * t).sin(), -5.0 * (0.6 * t).cos(), 6.0 * (0.8 * t).sin()),
            ),
            disturbance: Wrench::zero(),
        }
    }
}

/// A smooth wrench whose components keep their signs (to keep the velocities away from zero).
struct BiasedInput;

impl StageInput for BiasedInput {
    fn forces(&mut self, _: usize, t: f64, _: &PlantState) -> StageForces {
        StageForces {
            control: Wrench::new(
                Vector3::new(300.0 + 80.0 * (0.9 * t).sin(), 150.0 + 60.0 * (1.3 * t).cos(), -100.0 + 30.0 * (0.7 * t).sin()),
                Vector3::new(20.0 + 5.0 * (1.1 * t).sin(), -40.0 + 4.0 * (0.6 * t).cos(), -20.0 + 6.0 * (0.8 * t).sin()),
            ),
            disturbance: Wrench::zero(),
        }
    }
}

fn simulate(p: &VehicleParams, x0: PlantState, dt: f64, t_end: f64, input: &mut dyn StageInput) -> PlantState {
    let mut plant = AnalyticPlant::new(p.clone(), dt, 0.0, x0).unwrap();
    let n = (t_end / dt).round() as usize;
    for _ in 0..n {
        plant.step(input).unwrap();
    }
    plant.state()
}

fn distance(a: &PlantState, b: &PlantState) -> f64 {
    let dq = (a.q.as_vector4() - b.q.as_vector4()).norm();
    (a.r - b.r).norm() + dq + (a.v - b.v).norm() + (a.w - b.w).norm()
}

fn observed_orders(p: &VehicleParams, x0: PlantState, t_end: f64, dts: &[f64], input: &mut dyn StageInput) -> Vec<f64> {
    let reference = simulate(p, x0, dts.last().unwrap() / 8.0, t_end, input);
    let errs: Vec<f64> = dts.iter().map(|&dt| distance(&simulate(p, x0, dt, t_end, input), &reference)).collect();
    errs.windows(2).zip(dts.windows(2)).map(|(e, h)| (e[0] / e[1]).ln() / (h[0] / h[1]).ln()).collect()
}

/// With a smooth right-hand side (linear damping) the observed order of RK4 is 4.
#[test]
fn rk4_converges_with_order_four() {
    let mut p = VehicleParams::kambara();
    p.d1_quad = Vector3::zeros();
    p.d2_quad = Vector3::zeros();
    let orders = observed_orders(&p, moving_state(), 4.0, &[0.04, 0.02, 0.01], &mut SmoothInput);
    eprintln!("observed orders with linear damping: {orders:?}");
    for o in &orders {
        assert!((o - 4.0).abs() < 0.25, "observed orders {orders:?}");
    }
}

/// With Kambara's quadratic damping and no velocity sign change in the window the order is 4
/// too; the |v| v term is only C^1 at v = 0, which lowers the order of runs that cross it.
#[test]
fn rk4_order_four_with_quadratic_damping_away_from_sign_changes() {
    let p = VehicleParams::kambara();
    let x0 =
        PlantState { q: Quat::identity(), v: Vector3::new(1.5, 0.8, -0.6), w: Vector3::new(0.5, -0.4, 0.45), ..moving_state() };
    // check the premise: no component of v or omega changes sign over the window
    let mut plant = AnalyticPlant::new(p.clone(), 1e-3, 0.0, x0).unwrap();
    for _ in 0..300 {
        plant.step(&mut BiasedInput).unwrap();
        let x = plant.state();
        for i in 0..3 {
            assert_eq!(x.v[i].signum(), x0.v[i].signum(), "v{i} changed sign: premise broken");
            assert_eq!(x.w[i].signum(), x0.w[i].signum(), "w{i} changed sign: premise broken");
        }
    }
    let orders = observed_orders(&p, x0, 0.3, &[0.03, 0.015, 0.0075], &mut BiasedInput);
    eprintln!("observed orders with quadratic damping: {orders:?}");
    for o in &orders {
        assert!((o - 4.0).abs() < 0.3, "observed orders {orders:?}");
    }
}
