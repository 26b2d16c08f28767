//! What the comparison concludes: the tolerances the two plants must meet, the verdict of each check, and the whole report (`CompareReport`).

use super::closed_loop::ClosedLoopComparison;
use super::open_loop::{Breakdown, OpenLoopComparison};
pub use super::tolerances::{TOLERANCES, Tolerances, verdict};
use serde::Serialize;
use crate::io::provenance::Provenance;

/// Everything `compare` measured (`compare.json`).
#[derive(Clone, Debug, Serialize)]
pub struct CompareReport {
    /// The tolerances held against.
    pub tolerances: Tolerances,
    /// The scenario compared (and its `-disturbed` variant).
    pub scenario: String,
    /// Couplings left out, with the reason.
    pub skipped: Vec<Skipped>,
    /// Open-loop differences per coupling and dt.
    pub open_loop: Vec<OpenLoopComparison>,
    /// Closed-loop metrics per scheme, scenario and coupling.
    pub closed_loop: Vec<ClosedLoopComparison>,
    /// Per-term breakdown per coupling (at dt = 1 ms).
    pub breakdown: Vec<Breakdown>,
    /// Whether every tolerance holds.
    pub all_within_tolerance: bool,
    /// What produced it.
    pub provenance: Provenance,
}

/// A coupling left out of the comparison, and why.
#[derive(Clone, Debug, Serialize)]
pub struct Skipped {
    /// The coupling.
    pub coupling: crate::model::plant::Coupling,
    /// Why it cannot simulate this vehicle.
    pub reason: String,
}

/// The scenario with the Sec. V-B disturbance switched on (at its own scale), named
/// `NAME-disturbed`: for `paper`, exactly `paper-disturbed`.
pub fn disturbed(s: &crate::sim::scenario::Scenario) -> crate::sim::scenario::Scenario {
    let mut d = s.clone();
    d.name = format!("{}-disturbed", s.name);
    d.disturbance.enabled = true;
    d
}
