//! The desired quantities of (26), (31), (32) along a simulated trajectory.

use crate::common;

use ftauv::gnc::reference::{Desired, Reference, Spiral};
use ftauv::sim::scenario::Scenario;
use ftauv::sim::registry::SchemeName;
use ftauv::model::vehicle::VehicleParams;

/// z_2d = R(q) M1 R^T(q) r_d_dot depends on the measured attitude; its derivative
/// z_2d_dot = R [S(w) M1 - M1 S(w)] R^T r_d_dot + R M1 R^T r_d_ddot must match a central
/// difference of z_2d along a closed-loop trajectory (fast initial rotation included, saturated
/// moments switching) to the difference's own error, O(h^2): with h = 0.1 ms, 1e-5 relative.
#[test]
fn z2d_dot_matches_finite_difference_along_a_run() {
    let mut sc = Scenario::paper();
    sc.duration_s = 5.0;
    sc.dt_s = 1e-4;
    sc.limits.force_n = Some(1000.0);
    let o = common::run(SchemeName::FT_OUTPUT, sc);
    let m1 = VehicleParams::kambara().m1;
    let spiral = Spiral::paper();
    let z2d = |k: usize| {
        let x = &o.log.sample(k);
        Desired::new(&spiral.at(x.t), &m1, &x.x.q, &x.x.w).z2d
    };
    let s: Vec<_> = o.log.samples().collect();
    let (mut worst, mut at) = (0f64, 0.0);
    for k in 1..s.len() - 1 {
        let h = s[k + 1].t - s[k - 1].t;
        let fd = (z2d(k + 1) - z2d(k - 1)) / h;
        let exact = Desired::new(&spiral.at(s[k].t), &m1, &s[k].x.q, &s[k].x.w).z2d_dot;
        let e = (fd - exact).norm() / (1e-6 + exact.norm());
        if e > worst {
            (worst, at) = (e, s[k].t);
        }
    }
    assert!(worst < 1e-5, "z2d_dot relative residual {worst:e} at t = {at} s");
}

/// v_d = R^T(q) r_d_dot uses the actual attitude; with e_q = +-1 it is the desired body velocity.
#[test]
fn desired_velocity_uses_actual_attitude() {
    let sp = Spiral::paper();
    let rs = sp.at(12.0);
    let m1 = VehicleParams::kambara().m1;
    let d = Desired::new(&rs, &m1, &rs.q_d, &nalgebra::Vector3::zeros());
    assert!((d.e_q.eta - 1.0).abs() < 1e-15 && d.e_q.eps.norm() < 1e-15);
    assert!((rs.q_d.rot() * d.v_d - rs.r_d_dot).norm() < 1e-14);
    // 2 m/s around the 20 m circle plus the 0.05 m/s ascent
    assert!((d.v_d.norm() - (4.0f64 + 0.0025).sqrt()).abs() < 1e-12);
}
