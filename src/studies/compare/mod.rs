//! `ftauv compare`: the analytic and the MuJoCo plant held against each other.
//!
//! - [`open_loop`]: the same body-frame input (a multi-sine wrench plus the Sec. V-B disturbance)
//!   from the same initial state (Sec. V's, with its fast initial rotation) for 20 s, for each
//!   MuJoCo coupling at dt = 10 ms, 1 ms, 0.1 ms: maximum and final differences of position,
//!   attitude (rotation angle of `q_a^-1 q_m`), `v` and `omega`, and their observed convergence
//!   orders with dt; plus a per-term breakdown of the wrench each plant applies along the analytic
//!   trajectory, to say which term is responsible when they differ.
//! - [`closed_loop`]: each scheme on `paper` and `paper-disturbed` on both plants, the summary
//!   metrics side by side with their differences.
//!
//! The agreement the project guarantees ([`Tolerances`], tested in CI): at dt = 1 ms over 20 s the
//! `callback` coupling within 1e-4 m and 1e-4 rad, the `xfrc` coupling within 1e-2 m; closed-loop
//! settle times and tail errors within 5 % or 1e-3 absolute, whichever is larger.

pub mod closed_loop;
pub mod open_loop;
mod report;
mod verdict;
mod tolerances;

pub use closed_loop::{ClosedLoopComparison, MetricDiff};
pub use open_loop::{Breakdown, OpenLoopComparison, TermDiff};
pub use report::write;

pub use verdict::*;

#[cfg(feature = "mujoco")]
use crate::io::provenance::Provenance;

/// Run the whole comparison for the model of `setup` (a MuJoCo setup) and `scenario` (Sec. V's
/// `paper` for Kambara): open loop over `duration_s` (20 s in the issue) from the scenario's
/// initial state under the [`open_loop::MultiSine`] sized to its limits, breakdowns at 1 ms, and
/// closed loop on the scenario and [`disturbed`] after `adjust`. A coupling that cannot simulate
/// the vehicle (`xfrc` when an added mass exceeds the rigid one) is left out and reported.
#[cfg(feature = "mujoco")]
pub fn run(
    setup: &crate::sim::experiment::PlantSetup,
    scenario: &crate::sim::scenario::Scenario,
    duration_s: f64,
    adjust: impl Fn(&mut crate::sim::scenario::Scenario) + Sync,
) -> Result<CompareReport, crate::sim::experiment::ExperimentError> {
    use crate::sim::experiment::ExperimentError;
    use crate::model::plant::Coupling;
    let nominal = setup.nominal()?;
    let file = setup.model.as_ref().ok_or(ExperimentError::NeedsModel)?;
    let model = crate::model::mujoco::Model::load(&file.path).map_err(ExperimentError::Model)?;
    let mut couplings = vec![Coupling::Callback];
    let mut skipped = vec![];
    match crate::model::plant::xfrc_unsupported(&model, &nominal).map_err(|source| ExperimentError::Plant { plant: "mujoco", source })? {
        None => couplings.push(Coupling::Xfrc),
        Some(reason) => skipped.push(Skipped { coupling: Coupling::Xfrc, reason }),
    }
    let x0 = scenario.initial_state();
    let input = open_loop::MultiSine::for_scenario(scenario);
    let current = scenario
        .current_from(0.0)
        .map_err(|e| ExperimentError::Plant { plant: "analytic", source: crate::model::plant::PlantError::Setup(e.to_string()) })?;
    let case = open_loop::OpenLoopCase { params: &nominal, input, x0, current: current.as_ref() };
    let open_loop = open_loop::compare(setup, &couplings, &case, duration_s)?;
    let still = open_loop::OpenLoopCase { current: None, ..case };
    let breakdown =
        couplings.iter().map(|&c| open_loop::breakdown(setup, c, &still, 1e-3, duration_s, 10)).collect::<Result<Vec<_>, _>>()?;
    let scenarios = [scenario.clone(), disturbed(scenario)];
    let closed_loop = closed_loop::compare(setup, &couplings, &scenarios, &crate::sim::registry::SchemeName::PAPER, adjust)?;
    let all_within_tolerance =
        open_loop.iter().all(|x| x.within_tolerance != Some(false)) && closed_loop.iter().all(|c| c.passes());
    let provenance = Provenance::new(&(setup, scenario, duration_s, "compare"), None);
    Ok(CompareReport {
        tolerances: TOLERANCES,
        scenario: scenario.name.clone(),
        skipped,
        open_loop,
        closed_loop,
        breakdown,
        all_within_tolerance,
        provenance,
    })
}
