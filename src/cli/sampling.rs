//! `ftauv sampling [--plant ..] [--scenario paper] [--out results/sampling]`: every scheme in a
//! digital controller at 50 Hz - 10 kHz, explicit and implicit, and in continuous time at plant
//! steps of 0.5 - 20 ms ([`ftauv::studies::sampling`]); `report.md`, `sampling.csv`, `sampling.json`,
//! `rates.png`, `steps.png` (and SVG).

use std::path::PathBuf;

use clap::Args;

use super::plant_args::PlantArgs;
use super::shared::Failure;
use super::overrides::Overrides;
use ftauv::io::output::OutDir;
use ftauv::studies::sampling_report::{self, SamplingReport};
use ftauv::studies::sampling;
use ftauv::sim::registry::SchemeName;

/// Arguments of `sampling`.
#[derive(Args, Debug)]
pub struct SamplingArgs {
    /// Plant options.
    #[command(flatten)]
    pub plant: PlantArgs,
    /// The base scenario (its timing and plant step are set per run). Without `--limit-force`
    /// the force limit is 1000 N, where the paper's reference is feasible (it needs 600 N).
    #[arg(long, default_value = "paper")]
    pub scenario: String,
    /// The schemes (default: every built-in one).
    #[arg(long, value_delimiter = ',')]
    pub schemes: Vec<String>,
    /// Report directory.
    #[arg(long, default_value = "results/sampling")]
    pub out: PathBuf,
    /// Scenario overrides (timing and step are the study's).
    #[command(flatten)]
    pub overrides: Overrides,
}

/// Run the study and write the report.
pub fn sampling(a: &SamplingArgs) -> Result<(), Failure> {
    if a.overrides.control_rate.is_some() || a.overrides.dt.is_some() || a.overrides.discretization.is_some() {
        return Err(Failure::Usage(anyhow::anyhow!(
            "--control-rate, --dt and --discretization are what `sampling` varies: drop them"
        )));
    }
    if a.plant.coupling() == ftauv::model::plant::Coupling::Xfrc {
        return Err(Failure::Usage(anyhow::anyhow!(
            "`sampling` also runs the control continuously, which the xfrc coupling cannot: use --coupling callback"
        )));
    }
    let base = super::run::study_base(&a.scenario, &a.overrides)?;
    let schemes = super::shared::scheme_names(&a.schemes, &SchemeName::ALL)?;
    a.plant.check()?;
    let plant = a.plant.setup_for(&base)?;
    let dir = OutDir::open(&a.out).map_err(super::shared::output_failure)?;
    let variants = sampling::variants();
    ftauv::errln!(
        "running {} schemes x {} timings ({} runs of {} s) on the {} plant ...",
        schemes.len(),
        variants.len(),
        schemes.len() * variants.len(),
        base.duration_s,
        plant.name()
    );
    let t0 = std::time::Instant::now();
    let rows = sampling::run(&plant, &schemes, &base).map_err(super::shared::experiment_failure)?;
    let thresholds = sampling::thresholds(&rows, &schemes);
    let provenance = ftauv::io::provenance::Provenance::new(&(&plant, &base, &schemes, "sampling"), None);
    let limits = serde_json::json!({
        "tail_error_ratio": sampling::ERROR_RATIO,
        "tail_error_slack_m": sampling::ERROR_SLACK_M,
        "tail_force_tv_ratio": sampling::TV_RATIO,
        "reference": "the same scheme, continuous control, dt = 1 ms",
    });
    let report = SamplingReport {
        plant: plant.name(),
        scenario: &base.name,
        limits,
        rows: &rows,
        thresholds: &thresholds,
        provenance: &provenance,
    };
    sampling_report::write(&dir, &report, &schemes).map_err(Failure::runtime)?;
    let failures: Vec<(String, String)> = rows
        .iter()
        .filter_map(|r| r.run.failure.as_ref().map(|f| (format!("{} at {}", r.scheme.name(), r.variant.label()), f.clone())))
        .collect();
    ftauv::outln!("{:<26} {:>24} {:>24} {:>18}", "scheme", "explicit: sound down to", "implicit: sound down to", "continuous: dt <=");
    let hz = |x: Option<f64>| x.map_or("none".into(), |v| format!("{} Hz", ftauv::io::input::num(v)));
    for t in &thresholds {
        ftauv::outln!(
            "{:<26} {:>24} {:>24} {:>18}",
            t.scheme.name(),
            hz(t.explicit_min_rate_hz),
            hz(t.implicit_min_rate_hz),
            t.continuous_max_dt_s.map_or("none".into(), |d| format!("{} ms", ftauv::io::input::num(d * 1e3)))
        );
    }
    let failed = failures.len();
    ftauv::outln!(
        "{} runs in {:.1} s ({failed} failed, reported as degraded); wrote {}/report.md, sampling.csv, sampling.json, rates.png, steps.png (and SVG){}",
        rows.len(),
        t0.elapsed().as_secs_f64(),
        a.out.display(),
        if failed == 0 { ", manifest.json" } else { ", failure.json" }
    );
    super::shared::finish_study(dir, failures, rows.len())
}
