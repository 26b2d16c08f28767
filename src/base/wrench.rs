//! A body-frame generalized force `tau = [tau1; tau2]` of (15): force `tau1` (N) and moment
//! `tau2` (N m) about the B-frame origin (the CG), both expressed in the body frame B.

use std::ops::{Add, AddAssign, Mul, Neg, Sub};

use nalgebra::{Vector3, Vector6};
use serde::{Deserialize, Serialize};

use crate::base::real::{Real, from_lanes3, lane3};

/// `[force; moment]` in the body frame (N, N m); generic over the number type ([`Real`]:
/// `Wrench<F4>` is one wrench per lane).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(bound(serialize = "T: nalgebra::Scalar + Serialize", deserialize = "T: nalgebra::Scalar + Deserialize<'de>"))]
pub struct Wrench<T: nalgebra::Scalar = f64> {
    /// Force `tau1` (N), B frame.
    pub force: Vector3<T>,
    /// Moment `tau2` (N m) about the B origin, B frame.
    pub moment: Vector3<T>,
}

impl<T: Real> Default for Wrench<T> {
    /// The zero wrench.
    #[inline(always)]
    fn default() -> Self {
        Wrench { force: Vector3::zeros(), moment: Vector3::zeros() }
    }
}

impl<T: Real> Wrench<T> {
    /// From force and moment.
    #[inline(always)]
    pub fn new(force: Vector3<T>, moment: Vector3<T>) -> Self {
        Wrench { force, moment }
    }

    /// Lane `i`.
    #[inline(always)]
    pub fn lane(&self, i: usize) -> Wrench {
        Wrench { force: lane3(&self.force, i), moment: lane3(&self.moment, i) }
    }

    /// `f(i)` in lane `i`.
    #[inline(always)]
    pub fn from_lanes(f: impl Fn(usize) -> Wrench) -> Self {
        Wrench { force: from_lanes3(|i| f(i).force), moment: from_lanes3(|i| f(i).moment) }
    }
}

impl Wrench {
    /// The zero wrench.
    #[inline]
    pub fn zero() -> Self {
        Wrench::default()
    }

    /// As a 6-vector `[force; moment]`.
    pub fn to_vector6(&self) -> Vector6<f64> {
        Vector6::new(self.force.x, self.force.y, self.force.z, self.moment.x, self.moment.y, self.moment.z)
    }

    /// From a 6-vector `[force; moment]`.
    pub fn from_slice(a: &[f64]) -> Self {
        Wrench { force: Vector3::new(a[0], a[1], a[2]), moment: Vector3::new(a[3], a[4], a[5]) }
    }

    /// Whether every component is finite.
    pub fn is_finite(&self) -> bool {
        self.force.iter().chain(self.moment.iter()).all(|c| c.is_finite())
    }
}

impl<T: Real> Add for Wrench<T> {
    type Output = Wrench<T>;
    #[inline(always)]
    fn add(self, o: Wrench<T>) -> Wrench<T> {
        Wrench { force: self.force + o.force, moment: self.moment + o.moment }
    }
}

impl<T: Real> AddAssign for Wrench<T> {
    #[inline(always)]
    fn add_assign(&mut self, o: Wrench<T>) {
        self.force += o.force;
        self.moment += o.moment;
    }
}

impl<T: Real> Sub for Wrench<T> {
    type Output = Wrench<T>;
    #[inline(always)]
    fn sub(self, o: Wrench<T>) -> Wrench<T> {
        Wrench { force: self.force - o.force, moment: self.moment - o.moment }
    }
}

impl<T: Real> Neg for Wrench<T> {
    type Output = Wrench<T>;
    #[inline(always)]
    fn neg(self) -> Wrench<T> {
        Wrench { force: -self.force, moment: -self.moment }
    }
}

impl Mul<f64> for Wrench {
    type Output = Wrench;
    #[inline]
    fn mul(self, s: f64) -> Wrench {
        Wrench { force: self.force * s, moment: self.moment * s }
    }
}
