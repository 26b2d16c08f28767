//! The metrics of a run computed while it runs: a [`Recorder`] that turns each record into its
//! [`Sample`] and hands it to a `MetricsAcc`, keeping nothing else. What a sweep runs with: the
//! memory of a run does not grow with its length (the full [`crate::sim::log::Log`] holds 256 bytes a
//! step, 25.6 MB for the paper's 100 s at 1 ms), and the numbers equal [`Metrics::from_log`] of
//! the same run to the bit (the same accumulator reads the same samples; tested in
//! `tests/studies/sweep.rs`).
//!
//! The tail window is placed from the run's planned end (`t0 + steps dt`), known before it
//! starts; the log's version takes the last record's time, which equals it up to the rounding of
//! the plant's clock (1e-11 s after 10^5 steps, against the window's 1e-9 s margin).

use std::sync::Arc;

use super::{Metrics, MetricsAcc};
use crate::gnc::actuation::{ThrusterLayout, Thrusts};
use crate::sim::log::{Record, Sample};
use crate::model::plant::PlantState;
use crate::gnc::reference::{RefSample, Reference, Target, Tracking};
use crate::sim::log::Recorder;
use crate::base::wrench::Wrench;

/// A run's metrics, accumulated as the loop produces its records.
pub(crate) struct OnlineMetrics {
    acc: MetricsAcc,
    reference: Arc<dyn Reference>,
}

impl OnlineMetrics {
    /// For a run that ends at `end` (s) under `saturation` with `control_every` plant steps per
    /// control sample, tracking `reference`.
    pub fn new(reference: Arc<dyn Reference>, saturation: &crate::gnc::control::Saturation, control_every: usize, end: f64) -> Self {
        OnlineMetrics { acc: MetricsAcc::new(saturation, control_every, end), reference }
    }

    /// The metrics of the records seen.
    pub fn finish(self) -> Metrics {
        self.acc.finish()
    }

    /// One record, with the reference sample `rs` at its time and, when the scheme derived it
    /// at the record's own state, the desired motion `tracking` (else it is derived here).
    #[inline]
    pub fn push(&mut self, rec: &Record, rs: &RefSample, tracking: Option<&Tracking>) {
        // the disturbance is not a metric: it is left out of the sample
        let s = match tracking {
            Some(tr) => Sample::with_tracking(rec, rs, tr, Wrench::zero()),
            None => Sample::new(rec, rs, Wrench::zero()),
        };
        self.acc.push(&s);
    }
}

impl Recorder for OnlineMetrics {
    fn uses_target(&self) -> bool {
        true
    }

    fn thrusters(&mut self, layout: &ThrusterLayout, _: usize) {
        self.acc.with_thrusters(layout);
    }

    #[inline]
    fn thrust(&mut self, set: &Thrusts, thrust: &Thrusts) {
        self.acc.thrust(set, thrust);
    }

    #[inline]
    fn record(&mut self, rec: Record, _: &PlantState, _: bool, target: Option<&Target>) {
        // the scheme's own evaluation of the desired motion at this state, when there is one,
        // is the sample's
        match target {
            Some(tg) => {
                let d = &tg.des;
                let tracking = Tracking { e_q: d.e_q, v_d: d.v_d, omega_d: d.omega_d, omega_d_dot: d.omega_d_dot };
                self.push(&rec, &tg.rs, Some(&tracking));
            }
            None => self.push(&rec, &self.reference.at(rec.t), None),
        }
    }
}
