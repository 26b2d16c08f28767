//! `timeseries.csv`: one row per logged sample (every `decimation`-th, plus the last), columns
//! from [`Sample::columns`]. Units: SI; frames as in [`crate::sim::log`]. Observer columns are `NaN`
//! for schemes without an observer. With real sensors ([`crate::gnc::sensors`]) the measured values
//! follow, beside the true ones: `r_meas_{x,y,z}`, `q_meas_{eta,eps1,eps2,eps3}`,
//! `v_meas_{1,2,3}` (the DVL's; the output-feedback schemes do not read it), `omega_meas_{1,2,3}`.
//! With thrusters ([`crate::gnc::actuation`]) each thruster's set-point and thrust (N) follow:
//! `thrust_set_NAME`, `thrust_NAME` (`NAME` the MJCF actuator's, `/` written as `_`); the
//! `tau_app_*` columns are then the allocated wrench `B u` that the scheme was told.

use std::path::Path;

use crate::outputs::error::WriteError;

use crate::sim::log::{Log, Sample};

/// Write the log to `path` as CSV with a header.
pub fn write_timeseries(log: &Log, decimation: usize, path: &Path) -> Result<(), WriteError> {
    let mut w = csv::Writer::from_path(path).map_err(WriteError::csv(path))?;
    w.write_record(columns(log)).map_err(WriteError::csv(path))?;
    for v in rows(log, decimation) {
        w.serialize(v).map_err(WriteError::csv(path))?;
    }
    w.flush().map_err(WriteError::file(path))?;
    Ok(())
}

/// The columns of `log`'s time series (`timeseries.csv`'s header): [`Sample::columns`], then the
/// measurements when the sensors are not ideal, then each thruster's set point and thrust.
pub fn columns(log: &Log) -> Vec<String> {
    let mut header = Sample::columns();
    if !log.measured.is_empty() {
        for (p, axes) in [
            ("r_meas", ["x", "y", "z"].as_slice()),
            ("q_meas", &["eta", "eps1", "eps2", "eps3"]),
            ("v_meas", &["1", "2", "3"]),
            ("omega_meas", &["1", "2", "3"]),
        ] {
            header.extend(axes.iter().map(|a| format!("{p}_{a}")));
        }
    }
    let names: Vec<String> =
        log.thrusters.as_ref().map_or(vec![], |t| t.names.iter().map(|n| n.replace(['/', ' ', ','], "_")).collect());
    header.extend(names.iter().map(|n| format!("thrust_set_{n}")));
    header.extend(names.iter().map(|n| format!("thrust_{n}")));
    header
}

/// The rows of `log`'s time series, one per [`columns`]: every `decimation`-th record of the run
/// and the last one (`timeseries.csv`'s rows, as numbers). A thinned log ([`Log::thinned`]) keeps
/// the run's records `0, k, 2k, ...` and its last; a `decimation` that is a multiple of `k`
/// gives the same rows as from the whole log.
pub fn rows(log: &Log, decimation: usize) -> impl Iterator<Item = Vec<f64>> + '_ {
    let n = log.len();
    let measured = !log.measured.is_empty();
    let decimation = decimation.max(1);
    assert!(decimation % log.stride() == 0, "a log thinned to every {}-th record has no rows at decimation {decimation}", log.stride());
    log.records.iter().enumerate().filter(move |(i, _)| log.run_index(*i) % decimation == 0 || i + 1 == n).map(move |(i, rec)| {
        let mut v = log.derive(rec).values();
        if let Some(m) = log.measured.get(i).filter(|_| measured) {
            v.extend(m.r.iter());
            v.extend(m.q.to_wxyz());
            v.extend(m.v.iter());
            v.extend(m.w.iter());
        }
        if let Some(t) = &log.thrusters {
            v.extend_from_slice(t.set_at(i));
            v.extend_from_slice(t.thrust_at(i));
        }
        v
    })
}
