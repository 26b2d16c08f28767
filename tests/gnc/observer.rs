//! Theorem 3: the finite-time observer (42)-(44) with the exact model and tau_d = 0, and the
//! output-feedback scheme's blindness to the translational velocity.

use crate::common;

use ftauv::gnc::control::{FiniteTimeGains, Saturation};
use ftauv::sim::experiment::{RunSpec, run_on};
use ftauv::sim::metrics::{settle_hold, settle_time};
use ftauv::gnc::observer::FtObserver;
use ftauv::model::plant::AnalyticPlant;
use ftauv::sim::scenario::Scenario;
use ftauv::gnc::scheme::{FtOutputFeedback, Scheme};
use ftauv::sim::registry::SchemeName;
use ftauv::gnc::sensing::{Measurement, OutputMeasurement};
use ftauv::model::vehicle::{Uncertainty, VehicleParams};

/// Exact model, no disturbance, the paper's limits: the observer error z~ = (z~1, z~2) reaches
/// 1e-8 in finite time and stays there; V_ob (C.1) never increases by more than 1e-12 of V_ob(0)
/// between samples (RK4's local error; the run's largest rise is printed).
#[test]
fn observer_converges_in_finite_time_and_v_ob_decreases() {
    let mut sc = Scenario::paper();
    sc.uncertainty = Uncertainty::exact();
    sc.duration_s = 30.0;
    let o = common::run(SchemeName::FT_OUTPUT, sc);
    let p = VehicleParams::kambara();
    let g = FiniteTimeGains::table1();
    let obs = FtObserver::new(g.l1, g.l2, g.alpha1.value(), &p);
    let s: Vec<_> = o.log.samples().collect();
    let z = |x: &ftauv::sim::log::Sample| {
        let z1 = x.r_tilde().unwrap();
        let z2 = x.x.q.rot() * p.m1.component_mul(&x.v_tilde().unwrap());
        (z1, z2)
    };
    let t: Vec<f64> = s.iter().map(|x| x.t).collect();
    let norm = |x: &ftauv::sim::log::Sample| {
        let (a, b) = z(x);
        (a.norm_squared() + b.norm_squared()).sqrt()
    };
    let settle = settle_time(&t, s.iter().map(norm), 1e-8, settle_hold(t[t.len() - 1])).expect("observer error reaches 1e-8");
    assert!(settle < 20.0, "observer settles at {settle} s");
    let v: Vec<f64> = s
        .iter()
        .map(|x| {
            let (a, b) = z(x);
            obs.lyapunov(&a, &b)
        })
        .collect();
    let rise = v.windows(2).map(|w| w[1] - w[0]).fold(f64::NEG_INFINITY, f64::max);
    eprintln!("observer: ||z~|| < 1e-8 from t = {settle:.3} s; V_ob(0) = {:.4e}; largest rise {rise:e}", v[0]);
    assert!(rise <= 1e-12 * v[0], "V_ob rose by {rise:e} (V_ob(0) = {:e})", v[0]);
    assert!(v.last().unwrap() < &1e-16);
}

/// The output-feedback scheme measures only r, q, omega ([`OutputMeasurement`] has no v).
#[test]
fn output_feedback_measurement_has_no_velocity() {
    const { assert!(!<OutputMeasurement as Measurement>::HAS_VELOCITY) };
    fn meas_of<S: Scheme<Meas = OutputMeasurement>>(_: &S) {}
    meas_of(&FtOutputFeedback::ft_output(&Scenario::paper().scheme.finite_time, &VehicleParams::kambara()));
}

/// End to end: ft-output gives bit-identical commands and trajectories when every velocity it
/// could read is NaN; ft-state, which does read v, is poisoned.
#[test]
fn output_feedback_is_blind_to_velocity_end_to_end() {
    let mut sc = Scenario::paper();
    sc.duration_s = 5.0;
    sc.limits = Saturation { force_n: Some(1000.0), ..Saturation::paper() };
    let true_p = sc.uncertainty.apply(&VehicleParams::kambara()).unwrap();
    let spec = |scheme| RunSpec::analytic(scheme, sc.clone());
    let mk = || AnalyticPlant::new(true_p.clone(), sc.dt_s, 0.0, sc.initial_state()).unwrap();

    // every scheme built on an observer, the paper's and the two other pairings
    for scheme in
        [SchemeName::FT_OUTPUT, SchemeName::BACKSTEPPING, SchemeName::FT_OBSERVER_BACKSTEPPING, SchemeName::PASSIVE_OBSERVER_FT]
    {
        let normal = run_on(&mut mk(), &spec(scheme.clone())).unwrap();
        let blinded = run_on(&mut common::VelocityBlind(&mut mk()), &spec(scheme.clone())).unwrap();
        assert_eq!(normal.len(), blinded.len());
        for (a, b) in normal.records.iter().zip(&blinded.records) {
            assert_eq!(a.tau_cmd, b.tau_cmd, "{scheme:?}, t = {}", a.t);
            assert_eq!(a.x.r, b.x.r);
            assert_eq!(a.x.q, b.x.q);
        }
    }
    let poisoned = run_on(&mut common::VelocityBlind(&mut mk()), &spec(SchemeName::FT_STATE));
    assert!(poisoned.is_err() || poisoned.unwrap().records.iter().any(|s| !s.tau_cmd.is_finite()));
}
