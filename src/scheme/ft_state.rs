//! `ft-state`: the finite-time state-feedback controllers (35) and (39) (Theorems 1, 2). They
//! measure the whole state, including `v`; no observer, no internal state.

use std::sync::Arc;

use crate::control::{FiniteTimeGains, FtRotational, FtTranslational};
use crate::math::sgn_nonzero;
use crate::reference::{Desired, Reference};
use crate::sensing::FullMeasurement;
use crate::vehicle::VehicleParams;
use crate::wrench::Wrench;

use super::{Estimate, ObserverInit, Scheme, SchemeKind};

/// (35) + (39) with the nominal model.
#[derive(Clone)]
pub struct FtStateFeedback {
    reference: Arc<dyn Reference>,
    m1: nalgebra::Vector3<f64>,
    tau1: FtTranslational,
    tau2: FtRotational,
    s: f64,
}

impl FtStateFeedback {
    /// From validated gains, the nominal parameters and the reference.
    pub fn new(g: &FiniteTimeGains, nominal: &VehicleParams, reference: Arc<dyn Reference>) -> Self {
        FtStateFeedback {
            reference,
            m1: nominal.m1,
            tau1: FtTranslational::new(g, nominal),
            tau2: FtRotational::new(g, nominal),
            s: 1.0,
        }
    }

    /// The frozen `sgn(e_eta(0))`.
    pub fn attitude_sign(&self) -> f64 {
        self.s
    }
}

impl Scheme for FtStateFeedback {
    type Meas = FullMeasurement;
    type State = ();

    fn kind(&self) -> SchemeKind {
        SchemeKind::FtState
    }

    fn init(&mut self, t0: f64, y0: &FullMeasurement, _: &ObserverInit) {
        let rs = self.reference.at(t0);
        self.s = sgn_nonzero(rs.q_d.conj().mul(&y0.q).eta);
    }

    #[inline]
    fn command(&self, t: f64, y: &FullMeasurement, _: &()) -> Wrench {
        let rs = self.reference.at(t);
        let des = Desired::new(&rs, &self.m1, &y.q, &y.w);
        let f = self.tau1.eval(&rs, &des, &y.r, &y.q, &y.v, &y.w).tau1;
        let m = self.tau2.eval(&des, self.s, &y.q, &y.v, &y.w).tau2;
        Wrench::new(f, m)
    }

    fn rate(&self, _: f64, _: &FullMeasurement, _: &(), _: &Wrench) {}

    fn estimate(&self, _: &FullMeasurement, _: &()) -> Option<Estimate> {
        None
    }
}
