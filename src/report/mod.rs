//! Outputs of a run: `timeseries.csv`, `summary.json`, the resolved `scenario.toml`, and the
//! console table. Everything is derived from an [`crate::experiment::Outcome`].

pub mod figures;
pub mod paper_figures;
pub mod paper_report;
mod summary;
mod table;
mod timeseries;

pub use figures::{error_norms, trajectory_3d};
pub use summary::{RunInfo, Summary};
pub use table::{feasibility_line, markdown_summary, print_gains, summary_table};
pub use timeseries::write_timeseries;

use std::path::Path;

use anyhow::Context;

use crate::experiment::Outcome;

/// Write `timeseries.csv`, `summary.json` and `scenario.toml` of `outcome` into `dir`
/// (created if needed).
pub fn write_run(outcome: &Outcome, dir: &Path) -> anyhow::Result<()> {
    std::fs::create_dir_all(dir).with_context(|| format!("cannot create output directory {}", dir.display()))?;
    write_timeseries(&outcome.log, outcome.spec.scenario.output.decimation, &dir.join("timeseries.csv"))?;
    let summary = Summary::of(outcome);
    let json = serde_json::to_string_pretty(&summary)?;
    std::fs::write(dir.join("summary.json"), json + "\n")
        .with_context(|| format!("cannot write {}", dir.join("summary.json").display()))?;
    std::fs::write(dir.join("scenario.toml"), outcome.spec.scenario.to_toml())
        .with_context(|| format!("cannot write {}", dir.join("scenario.toml").display()))?;
    Ok(())
}
