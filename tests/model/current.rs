//! The ocean current (`ftauv::model::current`) on both plants: the drift invariant, the initial
//! acceleration set by the lumped inertia `M1` (not the rigid mass), the two plants in lockstep
//! with a varying current and a rotating vehicle, and still water unchanged.

use nalgebra::Vector3;

use ftauv::model::current::{Current, CurrentConfig};
use ftauv::model::plant::{AnalyticPlant, HeldForces, Plant, PlantState, StageForces};
use ftauv::sim::scenario::Scenario;
use ftauv::model::vehicle::VehicleParams;

/// Kambara made neutrally buoyant with `r_B = r_G` (no restoring force or moment at all).
fn neutral() -> VehicleParams {
    let mut p = VehicleParams::kambara();
    p.buoyancy = p.weight;
    p.r_b = p.r_g;
    p
}

fn tilted_at_rest() -> PlantState {
    let mut x = Scenario::paper().initial_state();
    x.v = Vector3::zeros();
    x.w = Vector3::zeros();
    x
}

fn drift(plant: &mut dyn Plant, seconds: f64) -> PlantState {
    let steps = (seconds / plant.dt()).round() as usize;
    let mut still = HeldForces(StageForces::default());
    for _ in 0..steps {
        plant.step(&mut still).unwrap();
    }
    plant.state()
}

/// With no control, a neutrally buoyant vehicle started at rest in a constant current ends up
/// moving with the water: `r_dot = R v -> v_c^n`, `v_r -> 0` (within 1e-4 m/s after 300 s).
#[test]
fn a_neutral_vehicle_drifts_with_the_water() {
    let cfg = CurrentConfig { speed_mps: 0.5, set_deg: 30.0, dip_deg: 10.0, variation: None };
    let c = Current::new(&cfg, 0.0, 400.0).unwrap();
    let vc_n = c.velocity(0.0);
    let mut a = AnalyticPlant::new(neutral(), 0.01, 0.0, tilted_at_rest()).unwrap().with_current(Some(c.clone()));
    let x = drift(&mut a, 300.0);
    let ground = x.q.rot() * x.v;
    eprintln!("analytic: ground velocity {ground:?} vs current {vc_n:?}");
    assert!((ground - vc_n).norm() < 1e-4, "{}", (ground - vc_n).norm());
    assert!(x.w.norm() < 1e-6, "no moment acts: the vehicle does not turn ({})", x.w.norm());
}

/// The same on the MuJoCo plant (callback coupling): the rigid body moves with `nu`, the plugin
/// sees `nu_r`.
#[cfg(feature = "mujoco")]
#[test]
fn a_neutral_vehicle_drifts_with_the_water_in_mujoco() {
    use ftauv::model::plant::{Coupling, MujocoPlant};
    let model = ftauv::model::mujoco::Model::load(std::path::Path::new("models/kambara.xml")).unwrap();
    let c = Current::new(&CurrentConfig { speed_mps: 0.5, set_deg: -60.0, dip_deg: -5.0, variation: None }, 0.0, 400.0).unwrap();
    let vc_n = c.velocity(0.0);
    let mut m = MujocoPlant::new(&model, &neutral(), Coupling::Callback, 0.01, 0.0, &tilted_at_rest()).unwrap();
    m.set_current(Some(c)).unwrap();
    let x = drift(&mut m, 300.0);
    let ground = x.q.rot() * x.v;
    eprintln!("mujoco: ground velocity {ground:?} vs current {vc_n:?}");
    assert!((ground - vc_n).norm() < 1e-4, "{}", (ground - vc_n).norm());
}

/// The approach is set by the lumped `M1`: from rest, `v_dot(0) = D(v_c) v_c / M1` per body axis
/// (the water drags the vehicle; `v_c x omega = 0` at rest).
#[test]
fn the_initial_acceleration_uses_the_total_mass() {
    let p = neutral();
    let x = PlantState { v: Vector3::zeros(), w: Vector3::zeros(), ..Scenario::paper().initial_state() };
    let c = Current::new(&CurrentConfig::constant(0.8, 120.0), 0.0, 10.0).unwrap();
    let rate = ftauv::model::plant::state_rate_in_current(&p, &c, 0.0, &x, &Default::default());
    let vc = c.flow(0.0, &x.q).v_c;
    let drag = (p.d1_lin + p.d1_quad.component_mul(&vc.abs())).component_mul(&vc);
    let expect = drag.component_div(&p.m1);
    assert!((rate.v - expect).norm() < 1e-12, "{:?} vs {expect:?}", rate.v);
    let m = p.weight / 9.81;
    assert!((rate.v - drag / m).norm() > 1e-3, "the rigid mass alone would give another answer");
}

/// A constant zero-speed current changes nothing (the relative-velocity form reduces to (24)-(25)).
#[test]
fn still_water_is_the_paper_model() {
    let x0 = Scenario::paper().initial_state();
    let run = |c: Option<Current>| {
        let mut a = AnalyticPlant::new(VehicleParams::kambara(), 0.001, 0.0, x0).unwrap().with_current(c);
        drift(&mut a, 2.0)
    };
    let zero = Current::new(&CurrentConfig::constant(0.0, 0.0), 0.0, 10.0).unwrap();
    assert_eq!(run(None), run(Some(zero)));
}

/// The two plants in lockstep with a varying current, a rotating vehicle and the open-loop
/// multi-sine wrench: the MuJoCo callback coupling (with `M_A` in its mass matrix and the
/// current's inertial force `M_A11 (v_c x omega) + M1 R^T a_c`) follows the analytic plant within
/// compare's callback tolerance (1e-4 m, 1e-4 rad) over 20 s: measured 1.7e-5 m and 1.0e-6 rad.
/// Leaving the inertial force out of the plugin (the classic error) gives 1.3 m and 0.15 rad
/// (measured by zeroing it), so this test catches it.
#[cfg(feature = "mujoco")]
#[test]
fn both_plants_agree_in_a_varying_current() {
    use ftauv::studies::compare::{TOLERANCES, open_loop};
    use ftauv::model::current::Variation;
    use ftauv::sim::experiment::{PlantKind, PlantSetup};
    use ftauv::model::plant::Coupling;
    let setup = PlantSetup::new(PlantKind::Mujoco, Coupling::Callback, Some(std::path::Path::new("models/kambara.xml"))).unwrap();
    let p = setup.nominal().unwrap();
    let cfg = CurrentConfig {
        speed_mps: 0.6,
        set_deg: 45.0,
        dip_deg: 5.0,
        variation: Some(Variation {
            speed_sigma_mps: 0.2,
            speed_tau_s: 20.0,
            speed_range_mps: [0.0, 1.5],
            set_sigma_deg: 30.0,
            set_tau_s: 20.0,
            knot_s: 1.0,
            seed: 11,
        }),
    };
    let c = Current::new(&cfg, 0.0, 25.0).unwrap();
    let x0 = Scenario::paper().initial_state();
    let case = open_loop::OpenLoopCase { params: &p, input: open_loop::MultiSine::default(), x0, current: Some(&c) };
    let r = open_loop::simulate(&setup, &case, TOLERANCES.dt, TOLERANCES.duration_s).unwrap();
    eprintln!("callback in a current: {:.3e} m, {:.3e} rad", r.max_pos_err_m, r.max_att_err_rad);
    assert!(r.max_pos_err_m <= TOLERANCES.callback_pos_m, "{}", r.max_pos_err_m);
    assert!(r.max_att_err_rad <= TOLERANCES.callback_att_rad, "{}", r.max_att_err_rad);
}

/// A bad `[current]` in a scenario file names the field; an unknown field is refused.
#[test]
fn bad_currents_are_named() {
    let base = Scenario::paper_thrusters_current().to_toml();
    for (from, to, what) in [
        ("speed_mps = 0.5", "speed_mps = -0.5", "current.speed_mps"),
        ("speed_tau_s = 300.0", "speed_tau_s = 0.0", "current.variation.speed_tau_s"),
        ("set_deg = 45.0", "set_deg = 45.0\nbogus = 1", "bogus"),
    ] {
        assert!(base.contains(from), "{from}");
        let text = base.replacen(from, to, 1);
        let msg = match Scenario::from_toml(&text) {
            Err(e) => e.to_string(),
            Ok(s) => s.validate().unwrap_err().to_string(),
        };
        assert!(msg.contains(what), "{what}: {msg}");
    }
}
