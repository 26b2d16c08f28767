//! `ftauv navigation [--plant ..] [--scenario paper] [--out results/navigation]`: each scheme with
//! ideal sensors, the realistic sensors read raw, and through the navigation filter, at a 1 Hz
//! and a 10 Hz fix ([`ftauv::studies::navigation`]); `report.md`, `navigation.csv`,
//! `navigation.json`.

use std::path::PathBuf;

use clap::Args;

use super::overrides::Overrides;
use super::plant_args::PlantArgs;
use super::sensor_study::SensorStudy;
use super::shared::Failure;
use ftauv::studies::navigation;
use ftauv::studies::navigation_report::{self, NavigationReport};

/// Arguments of `navigation`.
#[derive(Args, Debug)]
pub struct NavigationArgs {
    /// Plant options.
    #[command(flatten)]
    pub plant: PlantArgs,
    /// The base scenario (the study gives it its sensors and navigation). Without
    /// `--limit-force` the force limit is 1000 N, where the paper's reference is feasible.
    #[arg(long, default_value = "paper")]
    pub scenario: String,
    /// The schemes (default: ft-output, backstepping, pid, ft-state, ft-state-differentiated).
    #[arg(long, value_delimiter = ',')]
    pub schemes: Vec<String>,
    /// Report directory.
    #[arg(long, default_value = "results/navigation")]
    pub out: PathBuf,
    /// Scenario overrides (the sensors and the navigation are the study's; `--sensor-seed` and
    /// `--sensor-scale` are kept).
    #[command(flatten)]
    pub overrides: Overrides,
}

/// Run the study and write the report.
pub fn navigation(a: &NavigationArgs) -> Result<(), Failure> {
    let varied = [("--sensors", a.overrides.sensors.is_some()), ("--navigation", a.overrides.navigation.is_some())];
    let study = SensorStudy::open("navigation", &varied, &a.scenario, &a.schemes, &a.plant, &a.overrides, true, &a.out)?;
    let t0 = study.announce(navigation::runs_per_scheme(), "sensings");
    let (base, schemes, plant) = (&study.base, &study.schemes, &study.plant);
    let rows = navigation::run(plant, schemes, base).map_err(super::shared::experiment_failure)?;
    let provenance = ftauv::io::provenance::Provenance::new(&(plant, base, schemes, "navigation"), None);
    let report = NavigationReport { plant: plant.name(), scenario: &base.name, rows: &rows, provenance: &provenance };
    navigation_report::write(&study.dir, &report).map_err(Failure::runtime)?;
    let failures: Vec<(String, String)> = rows
        .iter()
        .filter_map(|r| r.run.failure.as_ref().map(|f| (format!("{} {}", r.scheme.name(), r.sensing.name()), f.clone())))
        .collect();
    ftauv::outln!("{:<26} {:>7} {:>12} {:>12} {:>12} {:>8}", "scheme", "sensing", "fix", "tail e_r m", "nav err m", "sat F");
    let e = |x: Option<f64>| x.map_or("-".into(), |v| format!("{v:.2e}"));
    for r in &rows {
        ftauv::outln!(
            "{:<26} {:>7} {:>12} {:>12} {:>12} {:>8}",
            r.scheme.name(),
            r.sensing.name(),
            r.fix_rate_hz.map_or("-".into(), |f| format!("{} Hz", ftauv::io::input::num(f))),
            e(r.run.tail_e_r_m),
            e(r.navigation.as_ref().map(|n| n.position_rms_m)),
            r.run.saturated_force.map_or("-".into(), |x| format!("{:.1}%", 100.0 * x))
        );
    }
    let total = rows.len();
    study.finish("navigation.csv, navigation.json", failures, total, t0)
}
