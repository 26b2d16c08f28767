//! No observer: the state-feedback laws (35), (39) measure `r` and `v` themselves
//! ([`FullMeasurement`]); `r^ = r`, `v^ = v`, no state, nothing logged as an estimate.

use nalgebra::{Matrix3, Vector3};

use super::estimator::Estimate;
use super::estimator::Observer;
use super::estimator::ObserverInit;
use crate::gnc::sensing::FullMeasurement;

/// The measured position and velocity, in place of an observer.
#[derive(Clone, Copy, Debug, Default)]
pub struct Measured {
    /// Nominal `diag(M1)` (for `z2 = R M1 v`).
    pub m1: Vector3<f64>,
}

impl Observer for Measured {
    type Meas = FullMeasurement;
    type State = ();

    fn init(&self, _: &FullMeasurement, _: &ObserverInit) {}

    #[inline]
    fn rate(&self, _: &FullMeasurement, _: &Matrix3<f64>, _: &(), _: &Vector3<f64>) {}

    #[inline]
    fn estimate(&self, y: &FullMeasurement, _: &Matrix3<f64>, _: &()) -> (Vector3<f64>, Vector3<f64>) {
        (y.r, y.v)
    }

    #[inline]
    fn z2(&self, y: &FullMeasurement, rot: &Matrix3<f64>, _: &()) -> Vector3<f64> {
        rot * self.m1.component_mul(&y.v)
    }

    #[inline]
    fn injection(&self, _: &FullMeasurement, _: &Matrix3<f64>, _: &()) -> Vector3<f64> {
        Vector3::zeros()
    }

    fn logged(&self, _: &FullMeasurement, _: &()) -> Option<Estimate> {
        None
    }
}
