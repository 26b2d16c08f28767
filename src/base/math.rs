//! Kinematic algebra of Sec. III-A, in the paper's notation.
//!
//! - `S(a)`: the skew-symmetric (cross-product) matrix, `S(a) b = a x b`.
//! - [`Quat`]: a quaternion `q = [eta, eps]` with the scalar **first** (paper (7)-(8)).
//! - `R(q) = I + 2 eta S(eps) + 2 S(eps)^2` (9): the active rotation body -> inertial,
//!   equal to the usual unit-quaternion rotation matrix.
//! - `U(q) = [-eps^T; eta I + S(eps)]` (10): `q_dot = 1/2 U(q) omega`, `omega` in the body frame.
//! - the quaternion product (28) (Hamilton) and the conjugate `q_bar = [eta, -eps]`.
//! - `sig^a(x) = sgn(x) |x|^a` (Sec. II-A), the real odd power used for every fractional
//!   power in the paper (`x^(p/q)` with `p, q` odd is `sig^(p/q)(x)`).
//!
//! Storage orders differ between libraries: the paper and MuJoCo store `[w x y z]`, nalgebra stores
//! `[i j k w]`. Convert only through [`Quat::from_wxyz`], [`Quat::to_wxyz`], [`Quat::from_nalgebra`]
//! and [`Quat::to_nalgebra`].

use nalgebra::{Matrix3, Matrix4x3, Quaternion, UnitQuaternion, Vector3, Vector4};

use crate::base::real::{Real, cross, dot, lane3, norm_squared, splat3};
use crate::base::simd::{F4, F8, Lanes};

/// Skew-symmetric matrix `S(a)` of Sec. III-A: `S(a) b = a x b`, `S(a) = -S(a)^T`.
#[inline(always)]
pub fn skew<T: Real>(a: &Vector3<T>) -> Matrix3<T> {
    let z = T::zero();
    Matrix3::new(z, -a.z, a.y, a.z, z, -a.x, -a.y, a.x, z)
}

pub use crate::base::power::pow_pos;

/// `sig^a(x) = sgn(x) |x|^a` (Sec. II-A), with `sig^a(0) = 0`.
///
/// Real-valued for every real `x` (never NaN for a finite `x`), odd in `x`, and continuous for `a > 0`.
#[inline]
pub fn sig(x: f64, a: f64) -> f64 {
    if x == 0.0 { 0.0 } else { x.signum() * pow_pos(x.abs(), a) }
}

/// [`sig`] of each lane of `x`, with the four powers in one [`crate::base::power::pow_lanes`]: the
/// same bits as [`sig`] of each lane. Inline code for a caller already compiled for its SIMD
/// level (a `pulp` dispatch: the sweep's lanes, the implicit law's solve).
#[inline(always)]
pub(crate) fn sig_lanes<L: Lanes>(x: L, a: f64) -> L {
    let p = x.signum() * crate::base::power::pow_lanes(x.abs(), a);
    x.select(|x| x == 0.0, L::splat(0.0), p)
}

/// Elementwise [`sig`] of a vector: the three powers in the lanes of one `crate::base::power::pow4`
/// (the same bits as three calls of [`sig`]; the fourth lane repeats the third, as a constant
/// there would let the compiler split the call into a pair and a single value).
#[inline]
pub fn sig_v(x: &Vector3<f64>, a: f64) -> Vector3<f64> {
    let v = F4([x.x, x.y, x.z, x.z]);
    let p = crate::base::power::pow4(v.abs(), a);
    let s = F4::from_fn(|i| if v.0[i] == 0.0 { 0.0 } else { v.0[i].signum() * p.0[i] });
    Vector3::new(s.0[0], s.0[1], s.0[2])
}

/// The fractional powers of a [`Real`]: `sig^a` for one value (`f64`) or for each lane
/// ([`F4`], [`F8`]), the same bits either way ([`crate::base::power`]).
pub trait Sig: Real {
    /// `sig^a(x) = sgn(x) |x|^a`, 0 at 0 ([`sig`]'s bits in each lane).
    fn sig(self, a: f64) -> Self;
    /// `sig^a` of each component ([`sig_v`]'s bits in each lane).
    fn sig3(x: &Vector3<Self>, a: f64) -> Vector3<Self>;
    /// `(sig^a1(x), sig^a2(x))`, `a2 = 2 a1 - 1`, of each component from one power
    /// (`|x|^a2 = (|x|^a1)^2 / |x|`; both 0 where `|x|` is not positive).
    fn sig_pair3(x: &Vector3<Self>, a1: f64) -> (Vector3<Self>, Vector3<Self>);
}

impl Sig for f64 {
    #[inline(always)]
    fn sig(self, a: f64) -> f64 {
        sig(self, a)
    }
    #[inline(always)]
    fn sig3(x: &Vector3<f64>, a: f64) -> Vector3<f64> {
        sig_v(x, a)
    }
    #[inline(always)]
    fn sig_pair3(x: &Vector3<f64>, a1: f64) -> (Vector3<f64>, Vector3<f64>) {
        // the three powers in the lanes of one evaluation ([`crate::base::power::pow4`])
        let v = F4([x.x, x.y, x.z, x.z]);
        let p = crate::base::power::pow4(v.abs(), a1);
        let mut s1 = Vector3::zeros();
        let mut s2 = Vector3::zeros();
        for i in 0..3 {
            let a = x[i].abs();
            if a > 0.0 {
                let p = p.0[i];
                s1[i] = x[i].signum() * p;
                s2[i] = x[i].signum() * (p * p / a);
            }
        }
        (s1, s2)
    }
}

/// Inline code for a caller compiled for its SIMD level (a `pulp` dispatch: the sweep's lanes),
/// the same for every lane type.
macro_rules! sig_in_lanes {
    ($l:ty) => {
        impl Sig for $l {
            #[inline(always)]
            fn sig(self, a: f64) -> $l {
                sig_lanes(self, a)
            }
            #[inline(always)]
            fn sig3(x: &Vector3<$l>, a: f64) -> Vector3<$l> {
                Vector3::new(sig_lanes(x.x, a), sig_lanes(x.y, a), sig_lanes(x.z, a))
            }
            #[inline(always)]
            fn sig_pair3(x: &Vector3<$l>, a1: f64) -> (Vector3<$l>, Vector3<$l>) {
                let (a, b, c) = (sig_pair_lanes(x.x, a1), sig_pair_lanes(x.y, a1), sig_pair_lanes(x.z, a1));
                (Vector3::new(a.0, b.0, c.0), Vector3::new(a.1, b.1, c.1))
            }
        }
    };
}

sig_in_lanes!(F4);
sig_in_lanes!(F8);

/// [`Sig::sig_pair3`] of one component in lanes (a function, not a closure: always inlined into
/// the caller's SIMD level).
#[inline(always)]
fn sig_pair_lanes<L: Lanes>(c: L, a1: f64) -> (L, L) {
    let a = c.abs();
    let p = crate::base::power::pow_lanes(a, a1);
    let (s1, s2) = (c.signum() * p, c.signum() * (p * p / a));
    let zero = L::splat(0.0);
    (a.select(|a| a > 0.0, s1, zero), a.select(|a| a > 0.0, s2, zero))
}

/// Elementwise `|x_i|^a` summed: `sum_i |x_i|^a`.
#[inline]
pub(crate) fn sum_abs_pow(x: &Vector3<f64>, a: f64) -> f64 {
    x.iter().map(|c| c.abs().powf(a)).sum()
}

/// Sign function with `sgn(0) = +1`, as used for the frozen `sgn(e_eta(0))` of (39).
#[inline]
pub fn sgn_nonzero(x: f64) -> f64 {
    if x < 0.0 { -1.0 } else { 1.0 }
}

/// A quaternion `q = [eta, eps^T]^T`, scalar first (paper (7)).
///
/// Attitudes are unit quaternions; intermediate RK4 stage values and rates (`q_dot`) are not,
/// which is why this type does not enforce a unit norm.
///
/// Generic over the number type ([`Real`]): `Quat` is one quaternion, `Quat<F4>` one per lane.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Quat<T: nalgebra::Scalar = f64> {
    /// Scalar part `eta = cos(Phi/2)`.
    pub eta: T,
    /// Vector part `eps = n sin(Phi/2)`.
    pub eps: Vector3<T>,
}

impl<T: Real> Quat<T> {
    /// From the scalar and the vector part.
    #[inline(always)]
    pub fn new(eta: T, eps: Vector3<T>) -> Self {
        Quat { eta, eps }
    }

    /// `q` in every lane.
    #[inline(always)]
    pub fn splat(q: &Quat) -> Self {
        Quat { eta: T::splat(q.eta), eps: splat3(&q.eps) }
    }

    /// Lane `i`.
    #[inline(always)]
    pub fn lane(&self, i: usize) -> Quat {
        Quat { eta: self.eta.lane(i), eps: lane3(&self.eps, i) }
    }

    /// Euclidean norm `sqrt(eta^2 + eps^T eps)` (8).
    #[inline(always)]
    pub fn norm(&self) -> T {
        (self.eta * self.eta + norm_squared(&self.eps)).sqrt()
    }

    /// `q / |q|`.
    #[inline(always)]
    pub fn normalized(&self) -> Self {
        let n = self.norm();
        Quat { eta: self.eta / n, eps: self.eps / n }
    }

    /// Conjugate `q_bar = [eta, -eps]`; the inverse of a unit quaternion.
    #[inline(always)]
    pub fn conj(&self) -> Self {
        Quat { eta: self.eta, eps: -self.eps }
    }

    /// `-q`: the same attitude, `R(-q) = R(q)` (13).
    #[inline(always)]
    pub fn neg(&self) -> Self {
        Quat { eta: -self.eta, eps: -self.eps }
    }

    /// The quaternion product (28): `q_a (x) q_b = [eta_a eta_b - eps_a^T eps_b;
    /// eta_a eps_b + eta_b eps_a + eps_a x eps_b]` (Hamilton convention).
    #[inline(always)]
    pub fn mul(&self, b: &Self) -> Self {
        Quat { eta: self.eta * b.eta - dot(&self.eps, &b.eps), eps: b.eps * self.eta + self.eps * b.eta + cross(&self.eps, &b.eps) }
    }

    /// `R(q) = I + 2 eta S(eps) + 2 S(eps)^2` (9): body -> inertial rotation matrix.
    #[inline(always)]
    pub fn rot(&self) -> Matrix3<T> {
        let (w, x, y, z) = (self.eta, self.eps.x, self.eps.y, self.eps.z);
        let (one, two) = (T::splat(1.0), T::splat(2.0));
        // Expanded form of I + 2 eta S(eps) + 2 S(eps)^2, valid also for |q| != 1 (RK4 stages).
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

    /// `R(q)^T e3`: the inertial "down" axis (NED) seen in the body frame (the third row of
    /// [`Quat::rot`]).
    #[inline(always)]
    pub fn down(&self) -> Vector3<T> {
        let (w, x, y, z) = (self.eta, self.eps.x, self.eps.y, self.eps.z);
        let (one, two) = (T::splat(1.0), T::splat(2.0));
        Vector3::new(two * (x * z - w * y), two * (y * z + w * x), one - two * (x * x + y * y))
    }

    /// As a 4-vector `[eta, eps]` (paper order).
    #[inline(always)]
    pub fn as_vector4(&self) -> Vector4<T> {
        Vector4::new(self.eta, self.eps.x, self.eps.y, self.eps.z)
    }

    /// `U(q) = [-eps^T; eta I + S(eps)]` (10), a 4x3 matrix.
    #[inline(always)]
    pub fn u_mat(&self) -> Matrix4x3<T> {
        let s = Matrix3::identity() * self.eta + skew(&self.eps);
        Matrix4x3::new(
            -self.eps.x,
            -self.eps.y,
            -self.eps.z, //
            s.m11,
            s.m12,
            s.m13, //
            s.m21,
            s.m22,
            s.m23, //
            s.m31,
            s.m32,
            s.m33,
        )
    }



    /// `q_dot = 1/2 U(q) omega` (10) with `omega` in the body frame.
    #[inline(always)]
    pub fn rate(&self, omega: &Vector3<T>) -> Self {
        Quat { eta: T::splat(-0.5) * dot(&self.eps, omega), eps: (omega * self.eta + cross(&self.eps, omega)) * T::splat(0.5) }
    }

    /// `self + h k`, componentwise (used by the integrators).
    #[inline(always)]
    pub(crate) fn add_scaled(&self, k: &Self, h: f64) -> Self {
        let h = T::splat(h);
        Quat { eta: self.eta + h * k.eta, eps: self.eps + k.eps * h }
    }
}

impl Quat {
    /// `[1, 0, 0, 0]`: no rotation.
    #[inline]
    pub fn identity() -> Self {
        Quat { eta: 1.0, eps: Vector3::zeros() }
    }


    /// From `[w, x, y, z]` (paper order = MuJoCo `qpos[3..7]` order).
    #[inline]
    pub fn from_wxyz(a: [f64; 4]) -> Self {
        Quat { eta: a[0], eps: Vector3::new(a[1], a[2], a[3]) }
    }

    /// To `[w, x, y, z]` (paper order = MuJoCo `qpos[3..7]` order).
    #[inline]
    pub fn to_wxyz(&self) -> [f64; 4] {
        [self.eta, self.eps.x, self.eps.y, self.eps.z]
    }

    /// From nalgebra's unit quaternion (stored `[i j k w]`).
    pub fn from_nalgebra(q: &UnitQuaternion<f64>) -> Self {
        Quat { eta: q.w, eps: Vector3::new(q.i, q.j, q.k) }
    }

    /// To nalgebra's unit quaternion (normalises).
    pub fn to_nalgebra(&self) -> UnitQuaternion<f64> {
        UnitQuaternion::from_quaternion(Quaternion::new(self.eta, self.eps.x, self.eps.y, self.eps.z))
    }

    /// Rotation by `angle` (rad) about the unit `axis`, (7).
    pub fn from_axis_angle(axis: &Vector3<f64>, angle: f64) -> Self {
        let n = axis.normalize();
        Quat { eta: (0.5 * angle).cos(), eps: n * (0.5 * angle).sin() }
    }







    /// Rotation angle (rad, in `[0, pi]`) of the unit quaternion: `2 acos(|eta|)`, robust near 0.
    pub fn angle(&self) -> f64 {
        2.0 * self.eps.norm().atan2(self.eta.abs())
    }

    /// Whether every component is finite.
    pub fn is_finite(&self) -> bool {
        self.eta.is_finite() && self.eps.iter().all(|c| c.is_finite())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn skew_is_cross_product() {
        let a = Vector3::new(1.0, -2.0, 3.0);
        let b = Vector3::new(0.5, 4.0, -1.0);
        assert_relative_eq!(skew(&a) * b, a.cross(&b), epsilon = 1e-14);
    }

    #[test]
    fn wxyz_round_trip_and_nalgebra_order() {
        let q = Quat::from_wxyz([0.1, 0.2, 0.3, 0.4]).normalized();
        assert_eq!(Quat::from_wxyz(q.to_wxyz()), q);
        let n = q.to_nalgebra();
        // nalgebra stores [i j k w]
        assert_relative_eq!(n.coords[3], q.eta, epsilon = 1e-15);
        assert_relative_eq!(n.coords[0], q.eps.x, epsilon = 1e-15);
        let back = Quat::from_nalgebra(&n);
        assert_relative_eq!(back.as_vector4(), q.as_vector4(), epsilon = 1e-15);
    }

    #[test]
    fn sig_zero_and_negative() {
        assert_eq!(sig(0.0, 13.0 / 17.0), 0.0);
        assert_relative_eq!(sig(-8.0, 1.0 / 3.0), -2.0, epsilon = 1e-14);
        assert!(sig(-1e-300, 0.5).is_finite());
    }
}
