//! Outputs of a run: `timeseries.csv`, `summary.json`, the resolved `scenario.toml` (or, for a
//! failed run, the trajectory up to the failure), and the console table. Everything is derived from an [`crate::sim::experiment::Outcome`].

pub mod figures;
pub mod fine;
pub mod html;
pub mod raster;
pub mod style;
pub mod summary;
pub mod table;
pub mod thruster_report;
pub mod timeseries;

pub use figures::{error_norms, trajectory_3d};
pub use summary::{RunInfo, Summary};
pub use table::{chatter_warning, feasibility_line, markdown_summary, print_gains, summary_table, thruster_line};
pub use timeseries::write_timeseries;

use std::path::Path;

use crate::sim::experiment::{Outcome, RunSpec};
use crate::sim::log::Log;
use crate::io::output::OutDir;
use crate::outputs::error::WriteError;
use crate::io::provenance::Provenance;

/// Write `timeseries.csv`, `scenario.toml` and, last, `summary.json` of `outcome` into `sub`
/// of `out` (`""` for the directory itself).
pub fn write_run(outcome: &Outcome, out: &OutDir, sub: &Path) -> Result<(), WriteError> {
    out.put(sub.join("timeseries.csv"), |p| write_timeseries(&outcome.log, outcome.spec.scenario.output.decimation, p))?;
    out.put_bytes(sub.join("scenario.toml"), outcome.spec.scenario.to_toml().as_bytes())?;
    let json = serde_json::to_string_pretty(&Summary::of(outcome))? + "\n";
    Ok(out.put_bytes(sub.join("summary.json"), json.as_bytes())?)
}

/// What a failed run leaves in `sub` of `out`: `timeseries.csv` up to the failure (if the run
/// got that far) and `scenario.toml`, never `summary.json`. Returns the details for its
/// `failure.json` (plant, scheme, scenario, the time of the last sample, provenance).
pub fn write_failed_run(spec: &RunSpec, log: Option<&Log>, out: &OutDir, sub: &Path) -> Result<serde_json::Value, WriteError> {
    if let Some(log) = log.filter(|l| !l.is_empty()) {
        out.put(sub.join("timeseries.csv"), |p| write_timeseries(log, spec.scenario.output.decimation, p))?;
    }
    out.put_bytes(sub.join("scenario.toml"), spec.scenario.to_toml().as_bytes())?;
    Ok(serde_json::json!({
        "plant": spec.plant.name(),
        "scheme": spec.scheme.name(),
        "scenario": spec.scenario.name,
        "last_sample_t_s": log.and_then(|l| l.records.last()).map(|r| r.t),
        "samples_kept": log.map_or(0, |l| l.seen()),
        "provenance": Provenance::new(spec, spec.scenario.uncertainty.seed()),
    }))
}
