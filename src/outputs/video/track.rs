//! A run's logged trajectory, as `render` draws it: read back from its `timeseries.csv` (the
//! columns `t`, `r_x..z`, `q_eta, q_eps1..3`, `r_d_x..z`, `tau_app_fx..mz` in the paper's
//! frames: NED positions in m, the attitude body → NED, the applied body-frame wrench in N and
//! N m), or
//! taken from a run's log in memory.

use crate::outputs::error::WriteError;
use std::path::Path;

use nalgebra::Vector3;

use crate::io::input::echo::shorten_message;
use crate::io::input::files::{MAX_CSV_BYTES, open_capped};
use crate::io::input::shown;
use crate::sim::log::Log;
use crate::base::math::Quat;

/// One logged instant.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Pose {
    /// Time (s).
    pub t: f64,
    /// Position `r` (m, NED).
    pub r: Vector3<f64>,
    /// Attitude `q` (body → NED).
    pub q: Quat,
    /// Reference `r_d(t)` (m, NED).
    pub r_d: Vector3<f64>,
    /// Applied force `τ₁` (N, body).
    pub force: Vector3<f64>,
    /// Applied moment `τ₂` (N m, body).
    pub moment: Vector3<f64>,
}

/// A run's trajectory: its instants in time order.
#[derive(Clone, Debug, PartialEq)]
pub struct Track {
    /// The instants, times strictly increasing.
    pub poses: Vec<Pose>,
    /// SHA-256 of the file read (empty for a log in memory).
    pub sha256: String,
}

const COLUMNS: [&str; 17] = [
    "t",
    "r_x",
    "r_y",
    "r_z",
    "q_eta",
    "q_eps1",
    "q_eps2",
    "q_eps3",
    "r_d_x",
    "r_d_y",
    "r_d_z",
    "tau_app_fx",
    "tau_app_fy",
    "tau_app_fz",
    "tau_app_mx",
    "tau_app_my",
    "tau_app_mz",
];

/// Longest line of a timeseries read back.
const MAX_LINE: usize = 64 << 10;

/// A `timeseries.csv` that cannot be drawn: the message formatted.
macro_rules! track_error {
    ($($t:tt)*) => { WriteError::Track(format!($($t)*)) };
}

impl Track {
    /// Read a run's `timeseries.csv`.
    pub fn from_csv(path: &Path) -> Result<Self, WriteError> {
        let name = path.display().to_string();
        let file =
            open_capped(path, MAX_CSV_BYTES, MAX_LINE, "timeseries").map_err(|e| track_error!("{name}: {}", e.message))?;
        let mut rdr = csv::ReaderBuilder::new().trim(csv::Trim::All).from_reader(file);
        let header = rdr
            .headers()
            .map_err(|e| track_error!("{name}: cannot read the header: {}", shorten_message(&e.to_string())))?
            .clone();
        let cols: Vec<usize> = COLUMNS
            .iter()
            .map(|c| {
                header
                    .iter()
                    .position(|h| h == *c)
                    .ok_or_else(|| track_error!("{name}: no column `{c}` (is it an ftauv timeseries.csv?)"))
            })
            .collect::<Result<_, WriteError>>()?;
        let mut poses: Vec<Pose> = vec![];
        for (i, rec) in rdr.records().enumerate() {
            let line = i + 2;
            let rec = rec.map_err(|e| track_error!("{name}: line {line}: {}", shorten_message(&e.to_string())))?;
            let mut v = [0.0; COLUMNS.len()];
            for (k, &c) in cols.iter().enumerate() {
                let s = rec.get(c).unwrap_or("");
                v[k] = s.parse::<f64>().ok().filter(|x| x.is_finite()).ok_or_else(|| {
                    track_error!("{name}: line {line}: `{}` = `{}` is not a finite number", COLUMNS[k], shown(s))
                })?;
            }
            if let Some(p) = poses.last()
                && !(v[0] > p.t)
            {
                return Err(track_error!("{name}: line {line}: time {} s does not increase (previous row: {} s)", v[0], p.t));
            }
            let q = Quat::new(v[4], Vector3::new(v[5], v[6], v[7]));
            let n = q.as_vector4().norm();
            if !(n > 0.5 && n < 2.0) {
                return Err(track_error!("{name}: line {line}: the attitude quaternion has norm {n}, not 1"));
            }
            poses.push(Pose {
                t: v[0],
                r: Vector3::new(v[1], v[2], v[3]),
                q: Quat::new(v[4] / n, Vector3::new(v[5], v[6], v[7]) / n),
                r_d: Vector3::new(v[8], v[9], v[10]),
                force: Vector3::new(v[11], v[12], v[13]),
                moment: Vector3::new(v[14], v[15], v[16]),
            });
        }
        if poses.len() < 2 {
            return Err(track_error!("{name}: {} data rows: a trajectory needs at least two", poses.len()));
        }
        let sha256 = rdr.into_inner().sha256_hex();
        Ok(Track { poses, sha256 })
    }

    /// A run's log in memory.
    pub fn from_log(log: &Log) -> Self {
        let poses = log
            .records
            .iter()
            .map(|rec| {
                let s = log.derive(rec);
                Pose { t: s.t, r: s.x.r, q: s.x.q, r_d: s.r_d, force: s.tau_app.force, moment: s.tau_app.moment }
            })
            .collect();
        Track { poses, sha256: String::new() }
    }

    /// The first and last time (s).
    pub fn span(&self) -> (f64, f64) {
        (self.poses.first().map_or(0.0, |p| p.t), self.poses.last().map_or(0.0, |p| p.t))
    }

    /// The index of the instant nearest to `t` (the earlier on a tie).
    pub fn index_at(&self, t: f64) -> usize {
        let i = self.poses.partition_point(|p| p.t < t);
        match (i.checked_sub(1), self.poses.get(i)) {
            (Some(j), Some(after)) if t - self.poses[j].t <= after.t - t => j,
            (_, Some(_)) => i,
            (Some(j), None) => j,
            (None, None) => 0,
        }
    }
}
