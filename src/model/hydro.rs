//! The hydrodynamic force plugin: what a rigid-body engine (MuJoCo) does not compute, from the
//! *same* functions and parameters as the analytic plant ([`crate::model::vehicle`]).
//!
//! The lumped model (24)-(25) has `M = M_RB + M_A` (20). An engine integrating the rigid body
//! (`M_RB = diag(m I, I_B)`, its Coriolis `C_RB(nu) nu`, and the weight `W = m g` at the CG) misses:
//! - the damping `D(nu) nu` (18);
//! - the added-mass Coriolis/centripetal terms `C_A(nu) nu` ((17) is linear in `M`, so
//!   `C(nu) nu = C_RB(nu) nu + C_A(nu) nu` with `M_A = diag(M1 - m I, M2 - I_B)`);
//! - the added-mass inertia `M_A nu_dot` itself (see [`crate::model::plant`]'s MuJoCo couplings);
//! - the buoyancy `f_B = -R^T [0 0 B]^T` acting at `r_B` (19);
//! - the disturbance `tau_d` (and the control, applied through actuators).
//!
//! Terms are body-frame (paper B frame) wrenches about the B origin, with the sign they have on
//! the right-hand side of (24)-(25). `rigid + added Coriolis + damping + weight + buoyancy` equals
//! the analytic plant's [`ForceTerms`](crate::model::vehicle::ForceTerms) exactly (tested).

use nalgebra::Vector3;

use crate::base::math::Quat;
use crate::model::vehicle::{VehicleParams, buoyancy_wrench, coriolis_of, damping};
use crate::base::wrench::Wrench;

/// The plugin's parameters: the true vehicle and the split of its inertia.
#[derive(Clone, Debug, PartialEq)]
pub struct Hydro {
    params: VehicleParams,
    /// `diag(M_A11) = M1 - m I` (kg).
    pub added_translational: Vector3<f64>,
    /// `diag(M_A22) = M2 - I_B` (kg m^2).
    pub added_rotational: Vector3<f64>,
}

/// The plugin's forces at one state.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HydroTerms {
    /// `-D(nu) nu`.
    pub damping: Wrench,
    /// `-C_A(nu) nu = [(M_A11 v) x omega; (M_A11 v) x v + (M_A22 omega) x omega]`.
    pub added_coriolis: Wrench,
    /// `[f_B; r_B x f_B]`.
    pub buoyancy: Wrench,
}

impl HydroTerms {
    /// Their sum.
    #[inline]
    pub fn total(&self) -> Wrench {
        self.damping + self.added_coriolis + self.buoyancy
    }
}

/// A split of the inertia that is not physical.
#[derive(Debug, thiserror::Error, PartialEq)]
#[error("the rigid body ({what} = {rigid}) exceeds the lumped inertia of (20) ({lumped}): the added mass would be negative")]
pub struct InertiaSplitError {
    /// Which component.
    pub what: &'static str,
    /// Rigid value.
    pub rigid: f64,
    /// Lumped value.
    pub lumped: f64,
}

impl Hydro {
    /// The plugin for vehicle `params`, whose rigid body (simulated by the engine) has mass
    /// `rigid_mass` (kg) and principal inertia `rigid_inertia` (kg m^2, body axes).
    pub fn new(params: &VehicleParams, rigid_mass: f64, rigid_inertia: &Vector3<f64>) -> Result<Self, InertiaSplitError> {
        let names = ["m11", "m22", "m33"];
        let inames = ["m44", "m55", "m66"];
        for i in 0..3 {
            if params.m1[i] < rigid_mass * (1.0 - 1e-12) {
                return Err(InertiaSplitError { what: names[i], rigid: rigid_mass, lumped: params.m1[i] });
            }
            if params.m2[i] < rigid_inertia[i] * (1.0 - 1e-12) {
                return Err(InertiaSplitError { what: inames[i], rigid: rigid_inertia[i], lumped: params.m2[i] });
            }
        }
        Ok(Hydro {
            params: params.clone(),
            added_translational: (params.m1 - Vector3::repeat(rigid_mass)).map(|a| a.max(0.0)),
            added_rotational: (params.m2 - rigid_inertia).map(|a| a.max(0.0)),
        })
    }

    /// The vehicle parameters it was built from.
    pub fn params(&self) -> &VehicleParams {
        &self.params
    }

    /// The plugin's forces at attitude `q` and body velocities `v`, `w`.
    #[inline]
    pub fn terms(&self, q: &Quat, v: &Vector3<f64>, w: &Vector3<f64>) -> HydroTerms {
        HydroTerms {
            damping: -damping(&self.params, v, w),
            added_coriolis: -coriolis_of(&self.added_translational, &self.added_rotational, v, w),
            buoyancy: buoyancy_wrench(&self.params, q),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::vehicle::{ForceTerms, gravity_wrench};

    #[test]
    fn rigid_plus_plugin_equals_the_lumped_model() {
        let p = VehicleParams::kambara();
        let m = p.weight / 9.81;
        let h = Hydro::new(&p, m, &p.m2).unwrap();
        let q = Quat::from_wxyz([-0.5, -0.6928, 0.1732, 0.4899]).normalized();
        let (v, w) = (Vector3::new(1.2, -0.4, 0.3), Vector3::new(2.1, -1.3, 1.6));
        let rigid = -coriolis_of(&Vector3::repeat(m), &p.m2, &v, &w) + gravity_wrench(&p, &q);
        let total = rigid + h.terms(&q, &v, &w).total();
        let lumped = ForceTerms::at(&p, &q, &v, &w).total();
        assert!((total.to_vector6() - lumped.to_vector6()).norm() < 1e-10, "{total:?} vs {lumped:?}");
        assert!((h.added_translational - Vector3::new(175.4 - m, 140.8 - m, 140.8 - m)).norm() < 1e-12);
        assert_eq!(h.added_rotational, Vector3::zeros());
    }

    #[test]
    fn negative_added_mass_is_an_error() {
        let p = VehicleParams::kambara();
        assert!(Hydro::new(&p, 200.0, &p.m2).is_err());
    }
}
