//! A body-frame generalized force `tau = [tau1; tau2]` of (15): force `tau1` (N) and moment
//! `tau2` (N m) about the B-frame origin (the CG), both expressed in the body frame B.

use std::ops::{Add, AddAssign, Mul, Neg, Sub};

use nalgebra::{Vector3, Vector6};
use serde::{Deserialize, Serialize};

/// `[force; moment]` in the body frame (N, N m).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Wrench {
    /// Force `tau1` (N), B frame.
    pub force: Vector3<f64>,
    /// Moment `tau2` (N m) about the B origin, B frame.
    pub moment: Vector3<f64>,
}

impl Wrench {
    /// From force and moment.
    #[inline]
    pub fn new(force: Vector3<f64>, moment: Vector3<f64>) -> Self {
        Wrench { force, moment }
    }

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

impl Add for Wrench {
    type Output = Wrench;
    #[inline]
    fn add(self, o: Wrench) -> Wrench {
        Wrench { force: self.force + o.force, moment: self.moment + o.moment }
    }
}

impl AddAssign for Wrench {
    #[inline]
    fn add_assign(&mut self, o: Wrench) {
        self.force += o.force;
        self.moment += o.moment;
    }
}

impl Sub for Wrench {
    type Output = Wrench;
    #[inline]
    fn sub(self, o: Wrench) -> Wrench {
        Wrench { force: self.force - o.force, moment: self.moment - o.moment }
    }
}

impl Neg for Wrench {
    type Output = Wrench;
    #[inline]
    fn neg(self) -> Wrench {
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
