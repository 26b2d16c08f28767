//! Invariants of the kinematic algebra (Sec. III-A): (9)-(14), (28), sig^a.

use approx::assert_relative_eq;
use ftauv::base::integrate::{RK4, step};
use ftauv::base::math::{Quat, sig, skew};
use nalgebra::{Matrix3, Vector3};
use proptest::prelude::*;

fn quat() -> impl Strategy<Value = Quat> {
    (-1.0..1.0f64, -1.0..1.0f64, -1.0..1.0f64, -1.0..1.0f64)
        .prop_filter("non-zero", |(a, b, c, d)| a * a + b * b + c * c + d * d > 1e-3)
        .prop_map(|(a, b, c, d)| Quat::new(a, Vector3::new(b, c, d)).normalized())
}

proptest! {
    /// R(q) is orthonormal with det 1 and equals nalgebra's unit-quaternion rotation matrix.
    #[test]
    fn rotation_is_orthonormal_and_matches_nalgebra(q in quat()) {
        let r = q.rot();
        prop_assert!((r.transpose() * r - Matrix3::identity()).norm() < 1e-13);
        prop_assert!((r.determinant() - 1.0).abs() < 1e-13);
        let n = q.to_nalgebra().to_rotation_matrix().into_inner();
        prop_assert!((r - n).norm() < 1e-13);
        // and the paper's closed form I + 2 eta S(eps) + 2 S(eps)^2
        let s = skew(&q.eps);
        prop_assert!((r - (Matrix3::identity() + 2.0 * q.eta * s + 2.0 * s * s)).norm() < 1e-13);
    }

    /// R(q) = R(-q) (13).
    #[test]
    fn rotation_is_even(q in quat()) {
        prop_assert!((q.rot() - q.neg().rot()).norm() < 1e-15);
    }

    /// U^T U = I and U^T q = 0 (14).
    #[test]
    fn u_matrix_identities(q in quat()) {
        let u = q.u_mat();
        prop_assert!((u.transpose() * u - Matrix3::identity()).norm() < 1e-13);
        prop_assert!((u.transpose() * q.as_vector4()).norm() < 1e-14);
    }

    /// The product (28) is nalgebra's Hamilton product; q (x) q_bar = identity.
    #[test]
    fn product_matches_nalgebra(a in quat(), b in quat()) {
        let p = a.mul(&b);
        let n = a.to_nalgebra() * b.to_nalgebra();
        let pn = Quat::from_nalgebra(&n);
        // nalgebra may return -p (same rotation); compare rotations and the raw product up to sign
        prop_assert!((p.as_vector4() - pn.as_vector4()).norm() < 1e-13 || (p.as_vector4() + pn.as_vector4()).norm() < 1e-13);
        prop_assert!((a.mul(&a.conj()).as_vector4() - Quat::identity().as_vector4()).norm() < 1e-14);
        prop_assert!((p.rot() - a.rot() * b.rot()).norm() < 1e-13);
    }

    /// sig^a is odd, continuous, finite for negative arguments and sign-preserving.
    #[test]
    fn sig_is_odd_continuous_and_real(x in -1.0e6..1.0e6f64, a in 0.05..2.0f64) {
        let s = sig(x, a);
        prop_assert!(s.is_finite());
        prop_assert_eq!(sig(-x, a), -s);
        prop_assert!(s == 0.0 || s.signum() == x.signum());
        let h = 1e-9 * (1.0 + x.abs());
        let jump = (sig(x + h, a) - sig(x, a)).abs();
        // Hoelder continuity: |sig(x+h) - sig(x)| <= 2^(1-a) h^a for a <= 1 (Lemma 2 (4)), or a
        // Lipschitz bound a |x|^(a-1) h for a > 1
        let bound = if a <= 1.0 { 2f64.powf(1.0 - a) * h.powf(a) } else { a * (x.abs() + h).powf(a - 1.0) * h };
        // plus the error of the difference of two powers of size |s| (each within 1e-14, below)
        prop_assert!(jump <= bound * (1.0 + 1e-9) + 2e-14 * s.abs(), "jump {jump} bound {bound}");
    }

    /// `pow_pos` (plain arithmetic with fused multiply-adds, `src/power.rs`) is within one ulp
    /// of `powf` (the C library's, itself within 0.52 ulp) over the whole normal range; where
    /// the result is subnormal (rounded twice) within two of the subnormals' ulps.
    #[test]
    fn fast_power_matches_powf(e in -300.0..300.0f64, a in 0.3..2.0f64) {
        let x = 10f64.powf(e);
        let (fast, exact) = (ftauv::base::math::pow_pos(x, a), x.powf(a));
        let ulps = fast.to_bits().abs_diff(exact.to_bits());
        if exact.is_finite() && exact >= f64::MIN_POSITIVE {
            prop_assert!(ulps <= 1, "x = {x}, a = {a}: {fast} vs {exact} ({ulps} ulps)");
        } else {
            prop_assert!(fast == exact || ulps <= 2, "x = {x}, a = {a}: {fast} vs {exact}");
        }
    }

    /// Subnormal arguments, to the same bound.
    #[test]
    fn fast_power_of_subnormals(m in 1.0..1e8f64, a in 0.3..1.0f64) {
        let x = m * 4.9e-324;
        let (fast, exact) = (ftauv::base::math::pow_pos(x, a), x.powf(a));
        prop_assert!(fast.to_bits().abs_diff(exact.to_bits()) <= 1, "x = {x:e}, a = {a}: {fast} vs {exact}");
    }

    /// Fractional powers of negative numbers (the paper's odd roots) are never NaN.
    #[test]
    fn odd_roots_of_negatives(x in -1.0e3..0.0f64) {
        for a in [13.0 / 17.0, 17.0 / 15.0, 9.0 / 13.0, 13.0 / 11.0, 12.0 / 13.0, 11.0 / 13.0] {
            prop_assert!(!sig(x, a).is_nan());
            prop_assert!(sig(x, a) <= 0.0);
        }
    }
}

/// R_dot = R S(omega) (13) along a motion integrated by q_dot = 1/2 U(q) omega (10).
#[test]
fn rotation_rate_along_integrated_motion() {
    let w = |t: f64| Vector3::new(2.1 * (0.3 * t).cos(), -1.3 + 0.2 * t, 1.6 * (0.5 * t).sin());
    let h = 1e-4;
    let mut q = Quat::from_wxyz([-0.5, -0.6928, 0.1732, 0.4899]).normalized();
    let mut qs = vec![q];
    let n = 20_000;
    for k in 0..n {
        let t = k as f64 * h;
        let x = step(&RK4, t, &[q.eta, q.eps.x, q.eps.y, q.eps.z], h, |_, tt, s| {
            let r = Quat::from_wxyz(*s).rate(&w(tt));
            r.to_wxyz()
        });
        q = Quat::from_wxyz(x);
        qs.push(q);
    }
    let mut worst: f64 = 0.0;
    for k in (100..n - 100).step_by(997) {
        let rdot = (qs[k + 1].rot() - qs[k - 1].rot()) / (2.0 * h);
        let expect = qs[k].rot() * skew(&w(k as f64 * h));
        worst = worst.max((rdot - expect).norm() / expect.norm());
    }
    // central difference: O(h^2 |w|^3) ~ 1e-8
    assert!(worst < 1e-6, "relative error of R_dot = R S(omega): {worst:e}");
    assert_relative_eq!(q.norm(), 1.0, epsilon = 1e-9);
}
