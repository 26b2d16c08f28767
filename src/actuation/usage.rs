//! What the thrusters did over a run, from the log ([`crate::log::ThrusterLog`]): per thruster
//! the peak and mean absolute thrust, the share of records at a limit and the electrical energy
//! ([`super::power`]); in total the energy and mean power; and how often the allocation could not
//! deliver the (saturated) command, with the largest residual.

use serde::Serialize;

use super::power::electrical_power;
use crate::log::Log;

/// One thruster's use.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ThrusterStats {
    /// Name.
    pub name: String,
    /// `max |T|` (N).
    pub peak_n: f64,
    /// Mean `|T|` (N).
    pub mean_abs_n: f64,
    /// Share of records with the set-point at (within 1e-6 of) the forward or reverse limit: the
    /// allocation asked this thruster for all it has (the thrust itself, lagging, approaches it).
    pub at_limit_share: f64,
    /// Electrical energy (J).
    pub energy_j: f64,
}

/// The thrusters' use over a run.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ThrusterUsage {
    /// Per thruster, in the layout's order.
    pub thrusters: Vec<ThrusterStats>,
    /// Total electrical energy (J).
    pub energy_j: f64,
    /// Mean electrical power over the run (W).
    pub mean_power_w: f64,
    /// Share of records where the allocated wrench misses the saturated command by more than
    /// 1e-3 of the command's size (or 1e-3 N / N m): it was out of the thrusters' reach.
    pub unreachable_share: f64,
    /// Largest force residual `|tau_sat - B u|` (N).
    pub max_residual_force_n: f64,
    /// Largest moment residual (N m).
    pub max_residual_moment_nm: f64,
}

impl ThrusterUsage {
    /// From a log with thrusters, `saturation` giving the saturated command (`None` without
    /// thrusters).
    pub fn of(log: &Log, saturation: &crate::control::Saturation) -> Option<Self> {
        let tl = log.thrusters.as_ref()?;
        let (n, records) = (tl.n(), log.len());
        let mut stats: Vec<ThrusterStats> = tl
            .names
            .iter()
            .map(|name| ThrusterStats { name: name.clone(), peak_n: 0.0, mean_abs_n: 0.0, at_limit_share: 0.0, energy_j: 0.0 })
            .collect();
        let (mut unreachable, mut rf, mut rm) = (0usize, 0f64, 0f64);
        for k in 0..records.min(tl.thrust.len() / n.max(1)) {
            let (thrust, set) = (tl.thrust_at(k), tl.set_at(k));
            let dt = if k + 1 < records { log.records[k + 1].t - log.records[k].t } else { 0.0 };
            for (i, s) in stats.iter_mut().enumerate() {
                let t = thrust[i];
                let [lo, hi] = tl.limits[i];
                s.peak_n = s.peak_n.max(t.abs());
                s.mean_abs_n += t.abs();
                s.at_limit_share += (set[i] >= hi * (1.0 - 1e-6) || set[i] <= lo * (1.0 - 1e-6)) as u8 as f64;
                s.energy_j += electrical_power(tl.power_coefficient[i], t) * dt;
            }
            let rec = &log.records[k];
            let sat = saturation.apply(&rec.tau_cmd);
            let r = sat - rec.tau_app;
            let (f, m) = (r.force.norm(), r.moment.norm());
            rf = rf.max(f);
            rm = rm.max(m);
            unreachable += (f > 1e-3 * sat.force.norm().max(1.0) || m > 1e-3 * sat.moment.norm().max(1.0)) as usize;
        }
        let count = records.max(1) as f64;
        for s in &mut stats {
            s.mean_abs_n /= count;
            s.at_limit_share /= count;
        }
        let energy_j: f64 = stats.iter().map(|s| s.energy_j).sum();
        let span = match (log.records.first(), log.records.last()) {
            (Some(a), Some(b)) if b.t > a.t => b.t - a.t,
            _ => f64::NAN,
        };
        Some(ThrusterUsage {
            thrusters: stats,
            energy_j,
            mean_power_w: energy_j / span,
            unreachable_share: unreachable as f64 / count,
            max_residual_force_n: rf,
            max_residual_moment_nm: rm,
        })
    }
}
