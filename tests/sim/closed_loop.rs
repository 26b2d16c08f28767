//! The closed-loop identities and finite-time claims of Theorems 1, 2 and 4 on the analytic plant.

use crate::common;

use ftauv::gnc::control::FiniteTimeGains;
use ftauv::base::math::{sgn_nonzero, sig_v};
use ftauv::sim::metrics::{settle_hold, settle_time};
use ftauv::model::plant::state_rate;
use ftauv::gnc::reference::{Reference, Spiral};
use ftauv::sim::scenario::Scenario;
use ftauv::sim::registry::SchemeName;
use ftauv::model::vehicle::VehicleParams;

/// With the exact model, the true velocity and no saturation, (35) makes the translational error
/// a double integrator driven by (A.15): d/dt beta2 = -k2 sig^(2p1-1)(phi); and (39) gives (B.19):
/// d/dt e_omega = -k4 sig^(2p2-1)(xi).
///
/// Checked along a run (3 s, dt = 1 ms) against the plant's own right-hand side, to 1e-10 of the
/// size of the terms that cancel (only rounding remains); and by central differences of the
/// logged signals (dt = 10 us, first 14 ms, while |phi_i| > 0.05 keeps the right-hand side away
/// from its non-Lipschitz point), to 1e-4 relative.
#[test]
fn state_feedback_closed_loop_identities() {
    let g = FiniteTimeGains::table1();
    let p = VehicleParams::kambara();
    let spiral = Spiral::paper();
    let (p1, p2) = (g.p1.value(), g.p2.value());
    let terms = |x: &ftauv::sim::log::Sample, s: f64| {
        let beta2 = x.x.q.rot() * x.x.v - spiral.at(x.t).r_d_dot;
        let phi = sig_v(&beta2, 1.0 / p1) + x.e_r * g.k1.powf(1.0 / p1);
        let xi = sig_v(&x.e_w, 1.0 / p2) + x.e_q.eps * (s * g.k3.powf(1.0 / p2));
        (beta2, phi, -g.k2 * sig_v(&phi, 2.0 * p1 - 1.0), -g.k4 * sig_v(&xi, 2.0 * p2 - 1.0))
    };

    let o = common::run(SchemeName::FT_STATE, common::ideal(3.0));
    let s = sgn_nonzero(o.log.sample(0).e_q.eta);
    let mut worst_exact = 0f64;
    for x in &o.log.samples().collect::<Vec<_>>() {
        let rs = spiral.at(x.t);
        let (_, _, u1, u2) = terms(x, s);
        let rate = state_rate(&p, &x.x, &(x.tau_app + x.tau_d));
        let beta2_dot = x.x.q.rot() * (x.x.w.cross(&x.x.v) + rate.v) - rs.r_d_ddot;
        // rounding is relative to the terms that cancel, not to their (possibly tiny) sum
        let scale1 = u1.norm().max(rate.v.norm() + rs.r_d_ddot.norm() + x.x.w.norm() * x.x.v.norm());
        let scale2 = u2.norm().max(rate.w.norm() + x.tau_app.moment.norm() / p.m2.amin());
        worst_exact = worst_exact.max((beta2_dot - u1).norm() / scale1).max((rate.w - u2).norm() / scale2);
    }
    assert!(worst_exact < 1e-10, "identity residual (relative) {worst_exact:e}");

    let mut sc = common::ideal(0.014);
    sc.dt_s = 1e-5;
    let o = common::run(SchemeName::FT_STATE, sc);
    let smp: Vec<_> = o.log.samples().collect();
    let (mut worst_fd, mut checked) = (0f64, 0);
    for k in 1..smp.len() - 1 {
        let (_, phi, u1, u2) = terms(&smp[k], s);
        if phi.amin() > 0.05 {
            let h = smp[k + 1].t - smp[k - 1].t;
            let fd1 = (terms(&smp[k + 1], s).0 - terms(&smp[k - 1], s).0) / h;
            let fd2 = (smp[k + 1].e_w - smp[k - 1].e_w) / h;
            worst_fd = worst_fd.max((fd1 - u1).norm() / u1.norm()).max((fd2 - u2).norm() / u2.norm());
            checked += 1;
        }
    }
    eprintln!("identity residuals: exact {worst_exact:e}; finite differences {worst_fd:e} on {checked} samples");
    assert!(checked > 1000, "finite-difference check ran on {checked} samples");
    assert!(worst_fd < 1e-4, "finite-difference residual (relative) {worst_fd:e}");
}

/// Theorems 1 and 2: exact model, no disturbance, no saturation — the state-feedback loop settles in
/// finite time: ||e_r|| and ||e_eps|| fall below 1e-6 and stay there; e_q goes to the nearer
/// equilibrium [sgn(e_eta(0)), 0] (Remark 1); here e_eta(0) < 0.
#[test]
fn state_feedback_settles_in_finite_time_to_the_nearer_equilibrium() {
    let o = common::run(SchemeName::FT_STATE, common::ideal(30.0));
    let s: Vec<_> = o.log.samples().collect();
    let t: Vec<f64> = s.iter().map(|x| x.t).collect();
    let e_r = settle_time(&t, s.iter().map(|x| x.e_r.norm()), 1e-6, settle_hold(t[t.len() - 1])).expect("e_r settles");
    let e_eps = settle_time(&t, s.iter().map(|x| x.e_q.eps.norm()), 1e-6, settle_hold(t[t.len() - 1])).expect("e_eps settles");
    assert!(e_r < 3.0 && e_eps < 3.0, "settle times e_r {e_r} s, e_eps {e_eps} s");
    let eta0 = s[0].e_q.eta;
    assert!(eta0 < 0.0, "Sec. V's q(0) has e_eta(0) = {eta0} < 0");
    let eta = s.last().unwrap().e_q.eta;
    assert!((eta - eta0.signum()).abs() < 1e-9, "final e_eta {eta}");
    // finite time, not merely exponential: the error reaches the numerical floor and stays
    let tail_max = s.iter().filter(|x| x.t > 10.0).map(|x| x.e_r.norm()).fold(0.0, f64::max);
    assert!(tail_max < 1e-8, "tail ||e_r|| {tail_max:e}");
}

/// The attitude goes to e_q = [+1, 0] when started nearer to it.
#[test]
fn attitude_goes_to_plus_one_from_the_other_side() {
    let mut sc = common::ideal(15.0);
    let q = sc.initial.q;
    sc.initial.q = [-q[0], -q[1], -q[2], -q[3]];
    let o = common::run(SchemeName::FT_STATE, sc);
    assert!(o.log.sample(0).e_q.eta > 0.0);
    assert!((o.metrics.final_e_eta - 1.0).abs() < 1e-9, "final e_eta {}", o.metrics.final_e_eta);
}

/// Theorem 4: exact model, no disturbance — the output-feedback loop (observer (42) with (46),
/// (47)) settles in finite time too, even with the paper's saturation limits on the moments and a
/// feasible force limit.
#[test]
fn output_feedback_settles_with_exact_model() {
    let mut sc = common::ideal(40.0);
    sc.limits.force_n = Some(1000.0);
    sc.limits.moment_nm = Some(200.0);
    let o = common::run(SchemeName::FT_OUTPUT, sc);
    let s: Vec<_> = o.log.samples().collect();
    let t: Vec<f64> = s.iter().map(|x| x.t).collect();
    let e_r = settle_time(&t, s.iter().map(|x| x.e_r.norm()), 1e-6, settle_hold(t[t.len() - 1])).expect("e_r settles");
    let e_eps = settle_time(&t, s.iter().map(|x| x.e_q.eps.norm()), 1e-6, settle_hold(t[t.len() - 1])).expect("e_eps settles");
    assert!(e_r < 15.0 && e_eps < 15.0, "settle e_r {e_r} s, e_eps {e_eps} s");
}

/// Sec. V with a feasible force limit (1000 N): ||e_r|| enters and stays within 0.05 m well
/// inside 10 s, with the exact model and with the 3 % uncertainty, with and without disturbances.
#[test]
fn feasible_limit_tracks_within_5_cm_well_inside_10_s() {
    for (base, delta) in [
        (Scenario::paper(), 0.0),
        (Scenario::paper(), 0.03),
        (Scenario::paper_disturbed(), 0.0),
        (Scenario::paper_disturbed(), 0.03),
    ] {
        let mut sc = base;
        sc.limits.force_n = Some(1000.0);
        sc.uncertainty.delta = delta;
        let name = format!("{} delta={delta}", sc.name);
        let o = common::run(SchemeName::FT_OUTPUT, sc);
        let t = o.metrics.settle_s.e_r_005.unwrap_or(f64::INFINITY);
        assert!(t < 6.0, "{name}: ||e_r|| < 0.05 m after {t} s");
        assert!(o.metrics.tail20_max.e_r < 0.05, "{name}: tail max {}", o.metrics.tail20_max.e_r);
    }
}
