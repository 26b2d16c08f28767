//! `ftauv noise [--plant ..] [--scenario paper] [--out results/noise]`: what the realistic
//! sensors do to each scheme at noise scales 0-3 ([`ftauv::studies::noise`]); `report.md`, `noise.csv`,
//! `noise.json`, `noise.png`/`.svg`.

use std::path::PathBuf;

use clap::Args;

use super::plant_args::PlantArgs;
use super::sensor_study::SensorStudy;
use super::shared::Failure;
use super::overrides::Overrides;
use ftauv::studies::noise;
use ftauv::studies::noise_report::{self, NoiseReport};

/// Arguments of `noise`.
#[derive(Args, Debug)]
pub struct NoiseArgs {
    /// Plant options.
    #[command(flatten)]
    pub plant: PlantArgs,
    /// The base scenario (its sensors are the study's). Without `--limit-force` the force limit
    /// is 1000 N, where the paper's reference is feasible.
    #[arg(long, default_value = "paper")]
    pub scenario: String,
    /// The schemes (default: ft-output, backstepping, pid, ft-state, ft-state-differentiated).
    #[arg(long, value_delimiter = ',')]
    pub schemes: Vec<String>,
    /// Report directory.
    #[arg(long, default_value = "results/noise")]
    pub out: PathBuf,
    /// Scenario overrides (the sensors are the study's; `--sensor-seed` is kept).
    #[command(flatten)]
    pub overrides: Overrides,
}

/// Run the study and write the report.
pub fn noise(a: &NoiseArgs) -> Result<(), Failure> {
    // the study gives the base its sensors: --sensor-seed seeds those, even where the base's own
    // are ideal
    let varied = [("--sensors", a.overrides.sensors.is_some()), ("--sensor-scale", a.overrides.sensor_scale.is_some())];
    let study = SensorStudy::open("noise", &varied, &a.scenario, &a.schemes, &a.plant, &a.overrides, false, &a.out)?;
    let t0 = study.announce(noise::SCALES.len() + 1, "sensor sets");
    let (base, schemes, plant) = (&study.base, &study.schemes, &study.plant);
    let rows = noise::run(plant, schemes, base).map_err(super::shared::experiment_failure)?;
    let provenance = ftauv::io::provenance::Provenance::new(&(plant, base, schemes, "noise"), None);
    let sensors = ftauv::gnc::sensors::SensorsConfig {
        seed: base.sensors.seed,
        filter_s: base.sensors.filter_s,
        ..ftauv::gnc::sensors::SensorsConfig::realistic()
    };
    let report = NoiseReport { plant: plant.name(), scenario: &base.name, sensors, rows: &rows, provenance: &provenance };
    noise_report::write(&study.dir, &report, schemes).map_err(Failure::runtime)?;
    let failures: Vec<(String, String)> = rows
        .iter()
        .filter_map(|r| {
            let sensors = r.scale.map_or("ideal sensors".into(), |v| format!("sensor noise x{}", ftauv::io::input::num(v)));
            r.run.failure.as_ref().map(|f| (format!("{} with {sensors}", r.scheme.name()), f.clone()))
        })
        .collect();
    ftauv::outln!("{:<26} {:>10} {:>12} {:>12} {:>12} {:>8}", "scheme", "sensors", "tail e_r m", "tail r~ m", "TV F N/s", "sat F");
    let e = |x: Option<f64>| x.map_or("-".into(), |v| format!("{v:.2e}"));
    for r in &rows {
        ftauv::outln!(
            "{:<26} {:>10} {:>12} {:>12} {:>12} {:>8}",
            r.scheme.name(),
            r.scale.map_or("ideal".into(), |v| format!("x{}", ftauv::io::input::num(v))),
            e(r.run.tail_e_r_m),
            e(r.run.tail_r_tilde_m),
            e(r.run.roughness.map(|g| g.force.tv_per_s_tail)),
            r.run.saturated_force.map_or("-".into(), |x| format!("{:.1}%", 100.0 * x))
        );
    }
    let total = rows.len();
    study.finish("noise.csv, noise.json, noise.png (and SVG)", failures, total, t0)
}
