//! `timeseries.csv`: one row per logged sample (every `decimation`-th, plus the last), columns
//! from [`Sample::columns`]. Units: SI; frames as in [`crate::log`]. Observer columns are `NaN`
//! for schemes without an observer.

use std::path::Path;

use anyhow::Context;

use crate::log::{Log, Sample};

/// Write the log to `path` as CSV with a header.
pub fn write_timeseries(log: &Log, decimation: usize, path: &Path) -> anyhow::Result<()> {
    let mut w = csv::Writer::from_path(path).with_context(|| format!("cannot write {}", path.display()))?;
    w.write_record(Sample::columns())?;
    let n = log.len();
    for (i, rec) in log.records.iter().enumerate() {
        if i % decimation.max(1) == 0 || i + 1 == n {
            w.serialize(log.derive(rec).values())?;
        }
    }
    w.flush().with_context(|| format!("cannot write {}", path.display()))?;
    Ok(())
}
