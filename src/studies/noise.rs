//! What sensors do to each scheme (`ftauv noise`): the finite-time output feedback, the
//! backstepping baseline, the PID, the finite-time state feedback reading the DVL, and the same
//! laws with `v^` differentiated from the position fix (the naive alternative the paper
//! rejects), with the `realistic` sensors (and the base scenario's position prefilter, if any) ([`crate::gnc::sensors`]) at noise scales 0, 0.1, 0.3, 1, 3
//! (scale 0: the sensors' rates, holds and latencies without noise), on the scenario given
//! (Sec. V at the feasible 1000 N by default). Each run is reduced to a [`NoiseRow`] as it ends.

use rayon::prelude::*;
use serde::Serialize;

use crate::sim::experiment::{self, ExperimentError, PlantSetup, RunSpec};
use crate::sim::scenario::Scenario;
use crate::sim::registry::SchemeName;
use crate::studies::study::Reduced;

/// Noise scales of the study (factors on every sensor noise, bias and outlier).
pub const SCALES: [f64; 5] = [0.0, 0.1, 0.3, 1.0, 3.0];

/// The schemes of the study, by name.
pub const SCHEMES: [SchemeName; 5] = [
    SchemeName::FT_OUTPUT,
    SchemeName::BACKSTEPPING,
    SchemeName::PID,
    SchemeName::FT_STATE,
    SchemeName::FT_STATE_DIFFERENTIATED,
];

/// One run, reduced.
#[derive(Clone, Debug, Serialize)]
pub struct NoiseRow {
    /// Scheme.
    pub scheme: SchemeName,
    /// Sensor noise scale; `None`: ideal sensors (the reference row).
    pub scale: Option<f64>,
    /// Its numbers (`tail_e_r_m` the true tracking error; `tail_r_tilde_m` the observer's).
    #[serde(flatten)]
    pub run: Reduced,
}

/// Run every scheme of `schemes` at every scale (and once with ideal sensors) of `base` with
/// the realistic sensors (its seed kept), on `plant`, in parallel.
pub fn run(plant: &PlantSetup, schemes: &[SchemeName], base: &Scenario) -> Result<Vec<NoiseRow>, ExperimentError> {
    let scales: Vec<Option<f64>> = std::iter::once(None).chain(SCALES.iter().map(|s| Some(*s))).collect();
    let specs: Vec<(SchemeName, Option<f64>, RunSpec)> = schemes
        .iter()
        .flat_map(|s| scales.iter().map(move |k| (s, *k)))
        .map(|(s, k)| {
            let mut sc = base.clone();
            let seed = sc.sensors.seed;
            sc.sensors = match k {
                None => crate::gnc::sensors::SensorsConfig::ideal(),
                Some(scale) => crate::gnc::sensors::SensorsConfig {
                    seed,
                    scale,
                    filter_s: base.sensors.filter_s,
                    ..crate::gnc::sensors::SensorsConfig::realistic()
                },
            };
            sc.sensors.seed = seed;
            sc.name = match k {
                None => format!("{} ideal sensors", base.name),
                Some(x) => format!("{} realistic sensors x{}", base.name, crate::io::input::num(x)),
            };
            RunSpec::new(plant.clone(), s, sc).map(|spec| (s.clone(), k, spec))
        })
        .collect::<Result<_, _>>()?;
    Ok(specs
        .into_par_iter()
        .map(|(scheme, scale, spec)| NoiseRow { scheme, scale, run: Reduced::of(experiment::run_metrics(&spec)) })
        .collect())
}
