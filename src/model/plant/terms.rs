//! The generalized forces acting on the vehicle, term by term, in the paper's body frame (B, about
//! the B origin, with the sign they have on the right-hand side of (24)-(25)):
//! ```text
//!   M_RB nu_dot = rigid Coriolis + added Coriolis + damping + gravity + buoyancy
//!                 + added mass (-M_A nu_dot) + control + disturbance
//! ```
//! The analytic plant's lumped model (24)-(25) is split with the same rigid body the MuJoCo model
//! carries (`m`, `I_B`), so that the two plants' terms can be compared one by one along the same
//! state trajectory (`ftauv compare`'s diagnosis).

use nalgebra::Vector3;
use serde::Serialize;

use crate::base::state::PlantState;
use super::interface::StageForces;
use crate::model::hydro::Hydro;
use crate::model::vehicle::{VehicleParams, accelerations, coriolis_of, gravity_wrench};
use crate::base::wrench::Wrench;

/// Every term of the body-frame balance, and the acceleration it produces.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct TermWrenches {
    /// `-C_RB(nu) nu`.
    pub rigid_coriolis: Wrench,
    /// `-C_A(nu) nu`.
    pub added_coriolis: Wrench,
    /// `-D(nu) nu`.
    pub damping: Wrench,
    /// Weight `[f_G; r_G x f_G]`.
    pub gravity: Wrench,
    /// Buoyancy `[f_B; r_B x f_B]`.
    pub buoyancy: Wrench,
    /// `-M_A nu_dot` (implicit in the lumped model, explicit or exact in MuJoCo's couplings).
    pub added_mass: Wrench,
    /// Control `tau`.
    pub control: Wrench,
    /// Disturbance `tau_d`.
    pub disturbance: Wrench,
    /// `v_dot` (m/s^2), body.
    pub v_dot: Vector3<f64>,
    /// `omega_dot` (rad/s^2), body.
    pub w_dot: Vector3<f64>,
}

/// Term names, in the order of [`TermWrenches::named`].
pub const TERM_NAMES: [&str; 8] =
    ["rigid_coriolis", "added_coriolis", "damping", "gravity", "buoyancy", "added_mass", "control", "disturbance"];

impl TermWrenches {
    /// The terms with their names.
    pub fn named(&self) -> [(&'static str, Wrench); 8] {
        [
            (TERM_NAMES[0], self.rigid_coriolis),
            (TERM_NAMES[1], self.added_coriolis),
            (TERM_NAMES[2], self.damping),
            (TERM_NAMES[3], self.gravity),
            (TERM_NAMES[4], self.buoyancy),
            (TERM_NAMES[5], self.added_mass),
            (TERM_NAMES[6], self.control),
            (TERM_NAMES[7], self.disturbance),
        ]
    }

    /// The analytic plant's terms at `x` for vehicle `p` split at the rigid body of `hydro`
    /// (mass `m`, inertia `M2 - M_A22`), with the forces `f`.
    pub fn analytic(p: &VehicleParams, hydro: &Hydro, x: &PlantState, f: &StageForces) -> Self {
        let (v_dot, w_dot) = accelerations(p, &x.q, &x.v, &x.w, &(f.control + f.disturbance));
        let m = p.m1 - hydro.added_translational;
        let i = p.m2 - hydro.added_rotational;
        let h = hydro.terms(&x.q, &x.v, &x.w);
        TermWrenches {
            rigid_coriolis: -coriolis_of(&m, &i, &x.v, &x.w),
            added_coriolis: h.added_coriolis,
            damping: h.damping,
            gravity: gravity_wrench(p, &x.q),
            buoyancy: h.buoyancy,
            added_mass: Wrench::new(
                -hydro.added_translational.component_mul(&v_dot),
                -hydro.added_rotational.component_mul(&w_dot),
            ),
            control: f.control,
            disturbance: f.disturbance,
            v_dot,
            w_dot,
        }
    }
}
