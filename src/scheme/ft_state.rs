//! `ft-state`: the finite-time state-feedback controllers (35) and (39) (Theorems 1, 2). They
//! measure the whole state, including `v`; no observer, no internal state.

use crate::control::{FiniteTimeGains, FtRotational, FtTranslational};
use crate::math::sgn_nonzero;
use crate::reference::Target;
use crate::sensing::FullMeasurement;
use crate::vehicle::{ForceTerms, VehicleParams};
use crate::wrench::Wrench;

use super::{Estimate, ObserverInit, Scheme, SchemeKind};

/// (35) + (39) with the nominal model.
#[derive(Clone)]
pub struct FtStateFeedback {
    nominal: VehicleParams,
    tau1: FtTranslational,
    tau2: FtRotational,
    s: f64,
}

impl FtStateFeedback {
    /// From validated gains and the nominal parameters.
    pub fn new(g: &FiniteTimeGains, nominal: &VehicleParams) -> Self {
        FtStateFeedback {
            nominal: nominal.clone(),
            tau1: FtTranslational::new(g, nominal),
            tau2: FtRotational::new(g, nominal),
            s: 1.0,
        }
    }
}

impl Scheme for FtStateFeedback {
    type Meas = FullMeasurement;
    type State = ();

    fn kind(&self) -> SchemeKind {
        SchemeKind::FtState
    }

    fn init(&mut self, _: &FullMeasurement, target0: &Target, _: &ObserverInit) {
        self.s = sgn_nonzero(target0.des.e_q.eta);
    }

    #[inline]
    fn command(&self, y: &FullMeasurement, _: &(), target: &Target) -> Wrench {
        let model = ForceTerms::at(&self.nominal, &y.q, &y.v, &y.w);
        let f = self.tau1.eval(&target.rs, &target.des, &y.r, &y.v, &y.w, &model).tau1;
        let m = self.tau2.eval(&target.des, self.s, &y.v, &y.w, &model).tau2;
        Wrench::new(f, m)
    }

    fn rate(&self, _: &FullMeasurement, _: &(), _: &Target, _: &Wrench) {}

    fn estimate(&self, _: &FullMeasurement, _: &()) -> Option<Estimate> {
        None
    }
}
