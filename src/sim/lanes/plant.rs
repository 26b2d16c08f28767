//! The analytic plant (9), (10), (24), (25) with the restoring forces (19), in lanes: four
//! vehicles (each with its own parameters) stepped by one classical RK4 step of `dt`, the
//! quaternion renormalised after it. B-frame velocities (m/s, rad/s), inertial position (m),
//! body -> inertial quaternion, wrenches in N and N m.
//!
//! Each function is the lanes' form of the one named in its comment (`crate::model::vehicle`,
//! `crate::base::math`, `crate::model::plant::analytic`, `crate::base::integrate`), written with the same nalgebra
//! operations in the same order, so each lane gives that function's bits
//! (`tests/sim/lanes.rs` holds the whole closed loop to it).

use nalgebra::{Matrix3, Vector3};

use super::F4;
use crate::model::vehicle::VehicleParams;

/// A 3-vector of lanes.
pub(crate) type V3 = Vector3<F4>;
/// A 3x3 matrix of lanes.
pub(crate) type M3 = Matrix3<F4>;

/// `m x` as nalgebra computes a 3x3 matrix times a 3-vector (`gemv`: the columns scaled and
/// summed left to right), written out so that it is always inlined.
#[inline(always)]
pub(crate) fn mv(m: &M3, x: &V3) -> V3 {
    Vector3::new(
        m.m11 * x.x + m.m12 * x.y + m.m13 * x.z,
        m.m21 * x.x + m.m22 * x.y + m.m23 * x.z,
        m.m31 * x.x + m.m32 * x.y + m.m33 * x.z,
    )
}

/// `m^T x`, as nalgebra computes `m.transpose() * x`.
#[inline(always)]
pub(crate) fn mtv(m: &M3, x: &V3) -> V3 {
    Vector3::new(
        m.m11 * x.x + m.m21 * x.y + m.m31 * x.z,
        m.m12 * x.x + m.m22 * x.y + m.m32 * x.z,
        m.m13 * x.x + m.m23 * x.y + m.m33 * x.z,
    )
}

/// `a x b`, nalgebra's formula.
#[inline(always)]
pub fn cross(a: &V3, b: &V3) -> V3 {
    Vector3::new(a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x)
}

/// `a . b`, nalgebra's formula for 3-vectors.
#[inline(always)]
pub fn dot(a: &V3, b: &V3) -> F4 {
    a.x * b.x + a.y * b.y + a.z * b.z
}

/// `|v|^2` as nalgebra's `norm_squared` computes it for a 3-vector: `0 + dot(v, v)`.
#[inline(always)]
pub fn norm_squared(v: &V3) -> F4 {
    F4::splat(0.0) + dot(v, v)
}

/// `|v|` componentwise.
#[inline(always)]
pub(crate) fn abs3(v: &V3) -> V3 {
    Vector3::new(v.x.abs(), v.y.abs(), v.z.abs())
}

/// `v` in every lane.
#[inline(always)]
pub(crate) fn splat3(v: &Vector3<f64>) -> V3 {
    v.map(F4::splat)
}

/// Lane `i` of `v`.
#[inline(always)]
pub(crate) fn lane3(v: &V3, i: usize) -> Vector3<f64> {
    Vector3::new(v.x.0[i], v.y.0[i], v.z.0[i])
}

/// Lanes from four vectors.
#[inline(always)]
pub(crate) fn from_lanes3(f: impl Fn(usize) -> Vector3<f64>) -> V3 {
    let vs: [Vector3<f64>; 4] = std::array::from_fn(f);
    Vector3::from_fn(|r, _| F4::from_fn(|i| vs[i][r]))
}

/// A quaternion `[eta, eps]` in lanes ([`crate::base::math::Quat`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Q4 {
    /// `eta`.
    pub eta: F4,
    /// `eps`.
    pub eps: V3,
}

impl Q4 {
    /// [`crate::base::math::Quat`] in every lane.
    #[inline(always)]
    pub(crate) fn splat(q: &crate::base::math::Quat) -> Self {
        Q4 { eta: F4::splat(q.eta), eps: splat3(&q.eps) }
    }

    /// Lane `i`.
    #[inline(always)]
    pub fn lane(&self, i: usize) -> crate::base::math::Quat {
        crate::base::math::Quat::new(self.eta.lane(i), lane3(&self.eps, i))
    }

    /// `Quat::norm` (8).
    #[inline(always)]
    pub fn norm(&self) -> F4 {
        (self.eta * self.eta + norm_squared(&self.eps)).sqrt()
    }

    /// `Quat::normalized`.
    #[inline(always)]
    pub fn normalized(&self) -> Self {
        let n = self.norm();
        Q4 { eta: self.eta / n, eps: self.eps / n }
    }

    /// `Quat::conj`.
    #[inline(always)]
    pub fn conj(&self) -> Self {
        Q4 { eta: self.eta, eps: -self.eps }
    }

    /// `Quat::mul`, the product (28).
    #[inline(always)]
    pub fn mul(&self, b: &Q4) -> Q4 {
        Q4 { eta: self.eta * b.eta - dot(&self.eps, &b.eps), eps: b.eps * self.eta + self.eps * b.eta + cross(&self.eps, &b.eps) }
    }

    /// `Quat::rot`, `R(q)` (9).
    #[inline(always)]
    pub fn rot(&self) -> M3 {
        let (w, x, y, z) = (self.eta, self.eps.x, self.eps.y, self.eps.z);
        let (one, two) = (F4::splat(1.0), F4::splat(2.0));
        Matrix3::new(
            one - two * (y * y + z * z),
            two * (x * y - w * z),
            two * (x * z + w * y),
            two * (x * y + w * z),
            one - two * (x * x + z * z),
            two * (y * z - w * x),
            two * (x * z - w * y),
            two * (y * z + w * x),
            one - two * (x * x + y * y),
        )
    }

    /// `Quat::rate`, `q_dot = 1/2 U(q) omega` (10).
    #[inline(always)]
    pub fn rate(&self, omega: &V3) -> Q4 {
        let half = F4::splat(0.5);
        Q4 { eta: F4::splat(-0.5) * dot(&self.eps, omega), eps: (omega * self.eta + cross(&self.eps, omega)) * half }
    }

    /// `Quat::add_scaled`.
    #[inline(always)]
    pub(crate) fn add_scaled(&self, k: &Q4, h: F4) -> Q4 {
        Q4 { eta: self.eta + h * k.eta, eps: self.eps + k.eps * h }
    }
}

/// A wrench in lanes ([`crate::base::wrench::Wrench`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct W4 {
    /// Force (N).
    pub force: V3,
    /// Moment (N m).
    pub moment: V3,
}

impl W4 {
    /// Lane `i`.
    #[inline(always)]
    pub fn lane(&self, i: usize) -> crate::base::wrench::Wrench {
        crate::base::wrench::Wrench::new(lane3(&self.force, i), lane3(&self.moment, i))
    }

    /// `a + b`.
    #[inline(always)]
    pub fn add(&self, b: &W4) -> W4 {
        W4 { force: self.force + b.force, moment: self.moment + b.moment }
    }

    /// `-a`.
    #[inline(always)]
    pub fn neg(&self) -> W4 {
        W4 { force: -self.force, moment: -self.moment }
    }
}

/// The vehicle parameters of (20), (18), (19), lane by lane ([`VehicleParams`]).
#[derive(Clone, Copy, Debug)]
pub struct P4 {
    /// `diag(M1)` (kg).
    pub m1: V3,
    /// `diag(M2)` (kg m^2).
    pub m2: V3,
    /// Linear translational damping (N s/m).
    pub d1_lin: V3,
    /// Quadratic translational damping (N s^2/m^2).
    pub d1_quad: V3,
    /// Linear rotational damping (N m s/rad).
    pub d2_lin: V3,
    /// Quadratic rotational damping (N m s^2/rad^2).
    pub d2_quad: V3,
    /// `W` (N).
    pub weight: F4,
    /// `B` (N).
    pub buoyancy: F4,
    /// `r_G` (m).
    pub r_g: V3,
    /// `r_B` (m).
    pub r_b: V3,
}

impl P4 {
    /// Lane `i` has `p(i)`.
    pub(crate) fn from_lanes(p: impl Fn(usize) -> VehicleParams) -> Self {
        let ps: [VehicleParams; 4] = std::array::from_fn(p);
        let v = |f: fn(&VehicleParams) -> Vector3<f64>| from_lanes3(|i| f(&ps[i]));
        P4 {
            m1: v(|p| p.m1),
            m2: v(|p| p.m2),
            d1_lin: v(|p| p.d1_lin),
            d1_quad: v(|p| p.d1_quad),
            d2_lin: v(|p| p.d2_lin),
            d2_quad: v(|p| p.d2_quad),
            weight: F4::from_fn(|i| ps[i].weight),
            buoyancy: F4::from_fn(|i| ps[i].buoyancy),
            r_g: v(|p| p.r_g),
            r_b: v(|p| p.r_b),
        }
    }
}

/// `coriolis_of` (17)/(21): `C(nu) nu = [-(M1 v) x omega; -(M1 v) x v - (M2 omega) x omega]`.
#[inline(always)]
pub fn coriolis(p: &P4, v: &V3, w: &V3) -> W4 {
    let m1v = p.m1.component_mul(v);
    let m2w = p.m2.component_mul(w);
    W4 { force: -cross(&m1v, w), moment: -cross(&m1v, v) - cross(&m2w, w) }
}

/// `damping`, `D(nu) nu` (18).
#[inline(always)]
pub fn damping(p: &P4, v: &V3, w: &V3) -> W4 {
    let d1 = p.d1_lin + p.d1_quad.component_mul(&abs3(v));
    let d2 = p.d2_lin + p.d2_quad.component_mul(&abs3(w));
    W4 { force: d1.component_mul(v), moment: d2.component_mul(w) }
}

/// `down`: `R^T e3`.
#[inline(always)]
fn down(q: &Q4) -> V3 {
    let (w, x, y, z) = (q.eta, q.eps.x, q.eps.y, q.eps.z);
    let (one, two) = (F4::splat(1.0), F4::splat(2.0));
    Vector3::new(two * (x * z - w * y), two * (y * z + w * x), one - two * (x * x + y * y))
}

/// `restoring`, `g(q)` of (19): `-([f_G; r_G x f_G] + [f_B; r_B x f_B])`.
#[inline(always)]
pub fn restoring(p: &P4, q: &Q4) -> W4 {
    let f_g = down(q) * p.weight;
    let f_b = -down(q) * p.buoyancy;
    let g = W4 { force: f_g, moment: cross(&p.r_g, &f_g) };
    let b = W4 { force: f_b, moment: cross(&p.r_b, &f_b) };
    g.add(&b).neg()
}

/// The plant state in lanes ([`crate::model::plant::PlantState`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct X4 {
    /// `r` (m), inertial.
    pub r: V3,
    /// `q`, body -> inertial.
    pub q: Q4,
    /// `v` (m/s), body.
    pub v: V3,
    /// `omega` (rad/s), body.
    pub w: V3,
}

impl X4 {
    /// Lane `i`.
    #[inline(always)]
    pub fn lane(&self, i: usize) -> crate::model::plant::PlantState {
        crate::model::plant::PlantState { r: lane3(&self.r, i), q: self.q.lane(i), v: lane3(&self.v, i), w: lane3(&self.w, i) }
    }

    /// Lane `i` has `x(i)`.
    pub(crate) fn from_lanes(x: impl Fn(usize) -> crate::model::plant::PlantState) -> Self {
        let xs: [crate::model::plant::PlantState; 4] = std::array::from_fn(x);
        X4 {
            r: from_lanes3(|i| xs[i].r),
            q: Q4 { eta: F4::from_fn(|i| xs[i].q.eta), eps: from_lanes3(|i| xs[i].q.eps) },
            v: from_lanes3(|i| xs[i].v),
            w: from_lanes3(|i| xs[i].w),
        }
    }

    /// `PlantState::add_scaled`.
    #[inline(always)]
    fn add_scaled(&self, k: &X4, h: F4) -> X4 {
        X4 { r: self.r + k.r * h, q: self.q.add_scaled(&k.q, h), v: self.v + k.v * h, w: self.w + k.w * h }
    }
}

/// `analytic::state_rate`: `x_dot` of (9), (10), (24), (25) for the total wrench `tau + tau_d`.
#[inline(always)]
fn state_rate(p: &P4, x: &X4, tau: &W4) -> X4 {
    // `accelerations`: ForceTerms::at(..).total() + tau, divided by the inertia
    let c = coriolis(p, &x.v, &x.w).neg();
    let d = damping(p, &x.v, &x.w).neg();
    let g = restoring(p, &x.q).neg();
    let f = c.add(&d).add(&g).add(tau);
    X4 { r: mv(&x.q.rot(), &x.v), q: x.q.rate(&x.w), v: f.force.component_div(&p.m1), w: f.moment.component_div(&p.m2) }
}

/// One RK4 step (`integrate::step(&RK4, ..)` and `AnalyticPlant::step` without a current) of
/// `dt` from `x`: `tau(stage time)` is the total wrench at each stage; the quaternion is
/// renormalised after the step.
#[inline(always)]
pub(crate) fn rk4_step(p: &P4, x: &X4, t: f64, dt: f64, mut tau: impl FnMut(f64) -> W4) -> X4 {
    let rk = &crate::base::integrate::RK4;
    let h = |a: f64| F4::splat(dt * a);
    let k0 = state_rate(p, x, &tau(t + rk.c[0] * dt));
    let x1 = x.add_scaled(&k0, h(rk.a[1][0]));
    let k1 = state_rate(p, &x1, &tau(t + rk.c[1] * dt));
    let x2 = x.add_scaled(&k1, h(rk.a[2][1]));
    let k2 = state_rate(p, &x2, &tau(t + rk.c[2] * dt));
    let x3 = x.add_scaled(&k2, h(rk.a[3][2]));
    let k3 = state_rate(p, &x3, &tau(t + rk.c[3] * dt));
    let mut out =
        x.add_scaled(&k0, h(rk.b[0])).add_scaled(&k1, h(rk.b[1])).add_scaled(&k2, h(rk.b[2])).add_scaled(&k3, h(rk.b[3]));
    out.q = out.q.normalized();
    out
}

/// Per lane, whether `check_state` passes: finite, inside the plausible region, `|q|` within
/// 1e-3 of 1.
#[inline(always)]
pub fn plausible(x: &X4) -> [bool; 4] {
    use crate::model::plant::{MAX_POSITION_M, MAX_RATE, MAX_SPEED};
    let (r, v, w, qn) = (norm_squared(&x.r), norm_squared(&x.v), norm_squared(&x.w), x.q.norm());
    std::array::from_fn(|i| {
        r.lane(i) <= MAX_POSITION_M * MAX_POSITION_M
            && v.lane(i) <= MAX_SPEED * MAX_SPEED
            && w.lane(i) <= MAX_RATE * MAX_RATE
            && (qn.lane(i) - 1.0).abs() <= 1e-3
    })
}
