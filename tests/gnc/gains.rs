//! The gain calculator (Theorems 1, 2, 4) against Table I, and its input validation.

use ftauv::gnc::control::gains::{Bounds, ObserverErrorBound};
use ftauv::gnc::control::{Exponent, FiniteTimeGains, GainError};
use ftauv::sim::scenario::Scenario;
use ftauv::model::vehicle::VehicleParams;

fn bounds(g: &FiniteTimeGains) -> Result<Bounds, GainError> {
    let sc = Scenario::paper();
    let p = VehicleParams::kambara();
    Bounds::compute(g, &p.m1, &sc.observer_error(&p))
}

/// From Sec. V's initial conditions Theorem 4 gives exactly Table I's k1 and k2 (4 decimals).
#[test]
fn theorem4_reproduces_table1() {
    let b = bounds(&FiniteTimeGains::table1()).unwrap();
    assert_eq!(format!("{:.4}", b.thm4_k1_min), "7.8759");
    assert_eq!(format!("{:.4}", b.thm4_k2_min), "240.0121");
    // Table I's k3, k4 are 1.1 x the Theorem 2 bounds (k4's at the chosen k3)
    assert!((4.3754 / b.thm2_k3_min - 1.1).abs() < 1e-4);
    assert!((86.5760 / b.thm2_k4_min_at_k3 - 1.1).abs() < 1e-4);
    assert!(b.satisfied_by(&FiniteTimeGains::table1()));
    assert!((b.phi1 - 325.6533).abs() < 1e-4, "phi1 = {}", b.phi1);
}

/// A bound given directly replaces the initial error; larger bounds need larger gains.
#[test]
fn phi1_bound_is_monotone() {
    let g = FiniteTimeGains::table1();
    let p = VehicleParams::kambara();
    let a = Bounds::compute(&g, &p.m1, &ObserverErrorBound::Phi1(100.0)).unwrap();
    let b = Bounds::compute(&g, &p.m1, &ObserverErrorBound::Phi1(1000.0)).unwrap();
    assert!(b.thm4_k1_min > a.thm4_k1_min && b.thm4_k2_min > a.thm4_k2_min);
    assert!(Bounds::compute(&g, &p.m1, &ObserverErrorBound::Phi1(-1.0)).is_err());
}

/// Each violated condition is a clear error naming the parameter.
#[test]
fn violations_are_errors() {
    type Mutation = Box<dyn Fn(&mut FiniteTimeGains)>;
    let cases: Vec<(Mutation, &str)> = vec![
        (Box::new(|g| g.p1 = Exponent::ratio(16, 17)), "p1 = 16/17 must be a ratio of odd"),
        (Box::new(|g| g.p1 = Exponent::decimal(0.9)), "p1 = 0.9 must be a ratio of odd"),
        (Box::new(|g| g.p1 = Exponent::ratio(1, 3)), "p1 = 1/3 is out of range"),
        (Box::new(|g| g.p2 = Exponent::ratio(15, 13)), "p2 = 15/13 is out of range"),
        (Box::new(|g| g.alpha1 = Exponent::ratio(11, 13)), "alpha1 = 11/13 is out of range: it must satisfy p1 <= alpha1 < 1"),
        (Box::new(|g| g.alpha1 = Exponent::ratio(1, 1)), "alpha1 = 1/1 is out of range"),
        (Box::new(|g| g.l1 = 0.0), "l1 = 0 must be positive"),
        (Box::new(|g| g.l2 = -2.0), "l2 = -2 must be positive"),
        (Box::new(|g| g.c1 = 0.0), "c1 = 0 must be positive"),
        (Box::new(|g| g.c2 = f64::NAN), "c2 = NaN must be positive"),
    ];
    for (mutate, msg) in cases {
        let mut g = FiniteTimeGains::table1();
        mutate(&mut g);
        let e = bounds(&g).unwrap_err().to_string();
        assert!(e.contains(msg), "expected `{msg}` in `{e}`");
    }
}
