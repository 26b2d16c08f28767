//! Replay: drive a plant with a recorded body-frame wrench, to hold the simulator against a logged
//! experiment (or against another simulator).
//!
//! Input: a CSV file with a header and the columns `t` (s) and `fx, fy, fz` (N), `mx, my, mz`
//! (N m) — the body-frame force and moment about the CG — or, to replay one of ftauv's own runs,
//! `t` and `tau_app_fx ... tau_app_mz` of a `timeseries.csv`. Other columns are ignored. Row `i`'s
//! wrench acts on `[t_i, t_(i+1))` (piecewise constant); the run spans `[t_0, t_last]`. Each plant
//! step of length `dt` holds the wrench that is active at the step's midpoint, so with row times on
//! the `dt` grid the input is reproduced exactly; a row that no step would hold (rows closer
//! together than `dt`) is an error, not a silent skip ([`WrenchLog::skipped_rows`]).
//!
//! Limits: at most `MAX_ROWS` data rows, lines of at most 64 KiB, files of at most 16 GiB
//! ([`crate::io::input`]); values quoted in errors are cut to a readable length.
//!
//! Output: `trajectory.csv` (`t`, `r_x..z`, `q_eta, q_eps1..3`, `v_1..3`, `omega_1..3`, and the applied
//! `fx..mz`), in the paper's frames, one row per step.

use crate::outputs::error::WriteError;
use std::path::Path;

use crate::model::disturbance::Disturbance;
use crate::io::input::echo::shorten_message;
use crate::io::input::{MAX_CSV_BYTES, MAX_CSV_LINE, shown};
use crate::model::plant::{Plant, PlantError, PlantState, StageForces, StageInput};
use crate::base::wrench::Wrench;

/// A recorded wrench, piecewise constant between rows.
#[derive(Clone, Debug, PartialEq)]
pub struct WrenchLog {
    /// `(t_i, wrench_i)`, times strictly increasing.
    pub rows: Vec<(f64, Wrench)>,
    /// SHA-256 (hex) of the file's bytes, as read (empty when not read from a file).
    pub sha256: String,
}

/// A bad input file.
#[derive(Debug, thiserror::Error)]
pub enum ReplayError {
    /// The file cannot be read.
    #[error("cannot read {path}: {message}")]
    Read {
        /// Path.
        path: String,
        /// Why.
        message: String,
    },
    /// Wrong content.
    #[error("{path}: {message}")]
    Invalid {
        /// Path.
        path: String,
        /// What is wrong (with the row number).
        message: String,
    },
}

const PLAIN: [&str; 6] = ["fx", "fy", "fz", "mx", "my", "mz"];

/// The most data rows a wrench file may have (one more than the most steps of a run).
pub(crate) const MAX_ROWS: usize = crate::sim::scenario::MAX_STEPS + 1;

impl WrenchLog {
    /// Read and check a CSV file.
    pub fn from_csv(path: &Path) -> Result<Self, ReplayError> {
        let path_shown = path.display().to_string();
        let invalid = |message: String| ReplayError::Invalid { path: path_shown.clone(), message };
        let file = crate::io::input::files::open_capped(path, MAX_CSV_BYTES, MAX_CSV_LINE, "wrench file")
            .map_err(|e| ReplayError::Read { path: path_shown.clone(), message: e.message })?;
        let mut rdr = csv::ReaderBuilder::new().trim(csv::Trim::All).from_reader(file);
        let header =
            rdr.headers().map_err(|e| invalid(format!("cannot read the header: {}", shorten_message(&e.to_string()))))?.clone();
        let find = |name: &str| header.iter().position(|h| h == name);
        let t_col = find("t").ok_or_else(|| invalid("missing column `t` (time in s)".into()))?;
        let cols: Vec<usize> = match PLAIN.iter().map(|c| find(c)).collect::<Option<Vec<_>>>() {
            Some(c) => c,
            None => PLAIN.iter().map(|c| find(&format!("tau_app_{c}"))).collect::<Option<Vec<_>>>().ok_or_else(|| {
                let missing: Vec<&str> = PLAIN.iter().copied().filter(|c| find(c).is_none()).collect();
                invalid(format!(
                    "missing columns {} (need t, fx, fy, fz, mx, my, mz: body-frame force in N and moment in N m)",
                    missing.join(", ")
                ))
            })?,
        };
        let mut rows: Vec<(f64, Wrench)> = vec![];
        for (i, rec) in rdr.records().enumerate() {
            let line = i + 2;
            let rec = rec.map_err(|e| invalid(format!("line {line}: {}", shorten_message(&e.to_string()))))?;
            if rows.len() > MAX_ROWS {
                return Err(invalid(format!("more than {MAX_ROWS} data rows (the most a replay may have)")));
            }
            let get = |c: usize, name: &str| -> Result<f64, ReplayError> {
                let s = rec.get(c).ok_or_else(|| invalid(format!("line {line}: no value for `{name}`")))?;
                let v: f64 = s.parse().map_err(|_| invalid(format!("line {line}: `{name}` = `{}` is not a number", shown(s))))?;
                if v.is_finite() { Ok(v) } else { Err(invalid(format!("line {line}: `{name}` = {} is not finite", shown(s)))) }
            };
            let t = get(t_col, "t")?;
            let mut w = [0.0; 6];
            for (k, &c) in cols.iter().enumerate() {
                w[k] = get(c, PLAIN[k])?;
            }
            if let Some(&(prev, _)) = rows.last()
                && !(t > prev)
            {
                return Err(invalid(format!("line {line}: time {t} s does not increase (previous row: {prev} s)")));
            }
            rows.push((t, Wrench::from_slice(&w)));
        }
        if rows.len() < 2 {
            return Err(invalid(format!("{} data rows: at least two are needed (the last row's time ends the run)", rows.len())));
        }
        let sha256 = rdr.into_inner().sha256_hex();
        Ok(WrenchLog { rows, sha256 })
    }

    /// First and last time (s).
    pub fn span(&self) -> (f64, f64) {
        (self.rows[0].0, self.rows[self.rows.len() - 1].0)
    }

    /// The rows (all but the last, whose time only ends the run) that a replay with step `dt`
    /// from `t_0` never applies, because no step midpoint falls in their interval; and the
    /// shortest row interval (s). A replay refuses to skip rows silently.
    pub fn skipped_rows(&self, dt: f64) -> (usize, f64) {
        let (t0, t1) = self.span();
        let steps = ((t1 - t0) / dt).round();
        // row i is applied iff a step midpoint t0 + (k + 1/2) dt, 0 <= k < steps, falls in
        // [t_i, t_(i+1)): the first midpoint at or after t_i decides (no loop over the steps, so
        // a huge span costs nothing)
        let skipped = self
            .rows
            .windows(2)
            .filter(|w| {
                let k = ((w[0].0 - t0) / dt - 0.5).ceil().max(0.0);
                let mid = t0 + (k + 0.5) * dt;
                !(k < steps && mid >= w[0].0 && mid < w[1].0)
            })
            .count();
        let shortest = self.rows.windows(2).map(|w| w[1].0 - w[0].0).fold(f64::INFINITY, f64::min);
        (skipped, shortest)
    }

    /// The wrench active at `t` (row `i` with `t_i <= t < t_(i+1)`; the first row before `t_0`).
    pub fn at(&self, t: f64) -> Wrench {
        let i = self.rows.partition_point(|(ti, _)| *ti <= t);
        self.rows[i.saturating_sub(1)].1
    }
}

pub use crate::model::initial_state::{InitialState, InitialStateError};

/// Holds the wrench active at each step's midpoint; the disturbance (if any) at stage times.
struct Replayed<'a> {
    log: &'a WrenchLog,
    held: Wrench,
    disturbance: Disturbance,
}

impl StageInput for Replayed<'_> {
    fn forces(&mut self, _: usize, t: f64, _: &PlantState) -> StageForces {
        StageForces { control: self.held, disturbance: self.disturbance.at(t) }
    }
}

/// One row of the replayed trajectory: time, state, wrench held over the following step.
pub(crate) type TrajectoryRow = (f64, PlantState, Wrench);

/// Drive `plant` (already at `t_0` and the initial state) through the whole log.
pub fn replay(plant: &mut dyn Plant, log: &WrenchLog, disturbance: Disturbance) -> Result<Vec<TrajectoryRow>, PlantError> {
    let (t0, t1) = log.span();
    let dt = plant.dt();
    let steps = ((t1 - t0) / dt).round() as usize;
    let mut input = Replayed { log, held: log.at(t0), disturbance };
    let mut out = Vec::with_capacity(steps + 1);
    for _ in 0..steps {
        let t = plant.time();
        input.held = input.log.at(t + 0.5 * dt);
        out.push((t, plant.state(), input.held));
        plant.step(&mut input)?;
    }
    out.push((plant.time(), plant.state(), log.at(plant.time())));
    Ok(out)
}

/// Write a replayed trajectory as CSV.
pub fn write_trajectory(path: &Path, rows: &[TrajectoryRow]) -> Result<(), WriteError> {
    let mut w = csv::Writer::from_path(path).map_err(WriteError::csv(path))?;
    w.write_record([
        "t", "r_x", "r_y", "r_z", "q_eta", "q_eps1", "q_eps2", "q_eps3", "v_1", "v_2", "v_3", "omega_1", "omega_2", "omega_3",
        "fx", "fy", "fz", "mx", "my", "mz",
    ])
    .map_err(WriteError::csv(path))?;
    for (t, x, f) in rows {
        let mut v = vec![*t];
        v.extend(x.r.iter());
        v.extend(x.q.to_wxyz());
        v.extend(x.v.iter());
        v.extend(x.w.iter());
        v.extend(f.to_vector6().iter());
        w.serialize(v).map_err(WriteError::csv(path))?;
    }
    w.flush().map_err(WriteError::file(path))?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn piecewise_constant_lookup() {
        let log = WrenchLog {
            sha256: String::new(),
            rows: vec![(0.0, Wrench::zero()), (1.0, Wrench::from_slice(&[1.0; 6])), (2.0, Wrench::from_slice(&[2.0; 6]))],
        };
        assert_eq!(log.at(0.5).force.x, 0.0);
        assert_eq!(log.at(1.0).force.x, 1.0);
        assert_eq!(log.at(1.999).force.x, 1.0);
        assert_eq!(log.at(-1.0).force.x, 0.0);
        assert_eq!(log.span(), (0.0, 2.0));
    }

    #[test]
    fn skipped_rows_are_counted_without_stepping() {
        let w = Wrench::zero();
        // rows 0.4 ms apart at dt = 1 ms: midpoints 0.5, 1.5, ... ms hit every other-ish row
        let dense = WrenchLog { sha256: String::new(), rows: (0..=10).map(|k| (k as f64 * 4e-4, w)).collect() };
        let brute = |log: &WrenchLog, dt: f64| {
            let (t0, t1) = log.span();
            let steps = ((t1 - t0) / dt).round() as usize;
            let mut used = vec![false; log.rows.len()];
            for k in 0..steps {
                used[log.rows.partition_point(|(ti, _)| *ti <= t0 + (k as f64 + 0.5) * dt).saturating_sub(1)] = true;
            }
            used[..log.rows.len() - 1].iter().filter(|u| !**u).count()
        };
        for dt in [1e-3, 4e-4, 2e-4, 7e-4] {
            assert_eq!(dense.skipped_rows(dt).0, brute(&dense, dt), "dt {dt}");
        }
        // a span of 1e300 s is answered at once
        let huge = WrenchLog { sha256: String::new(), rows: vec![(0.0, w), (1e300, w)] };
        assert_eq!(huge.skipped_rows(1e-3).0, 0);
    }
}
