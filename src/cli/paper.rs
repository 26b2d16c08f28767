//! `ftauv paper --plant analytic|mujoco [--model FILE] [--out DIR]`: the paper's comparison — the
//! finite-time scheme against the backstepping baseline, without and with disturbances, at the
//! paper's limits and at a feasible limit — as a report directory (`report.md`, Figs. 2-14 in PNG
//! and SVG per case, each run's files).

use std::path::{Path, PathBuf};

use clap::Args;

use super::plant_args::PlantArgs;
use super::shared::Failure;
use super::overrides::Overrides;
use ftauv::io::output::OutDir;
use ftauv::studies::{paper_figures, paper_report};
use ftauv::sim::registry::SchemeName;
use ftauv::studies::study;

/// Arguments of `paper`.
#[derive(Args, Debug)]
pub struct PaperArgs {
    /// Plant options.
    #[command(flatten)]
    pub plant: PlantArgs,
    /// Report directory.
    #[arg(long, default_value = "results/paper")]
    pub out: PathBuf,
    /// The feasible force limit compared with the paper's 500 N (N), in (0, 1e6].
    #[arg(long, default_value_t = 1000.0)]
    pub feasible_force: f64,
    /// The vehicle model with thrusters for the report's thruster section: its vehicle must be
    /// the studied one (default `models/kambara-thrusters.xml` when the studied vehicle is
    /// Kambara; for another vehicle without this option the section is left out, with a note).
    #[arg(long)]
    pub thruster_model: Option<PathBuf>,
    /// Leave the thruster section out.
    #[arg(long)]
    pub no_thrusters: bool,
    /// Scenario overrides (limits are set per case).
    #[command(flatten)]
    pub overrides: Overrides,
}

/// How much longer the feasible cases run again: 200 s for the paper's 100 s.
const LONGER: f64 = 2.0;

/// The directory of a case run again for `horizon` seconds (`paper-1000N-200s`).
fn long_label(label: &str, horizon: f64) -> String {
    format!("{label}-{horizon}s")
}

/// The default thruster model (Kambara's fully actuated variant).
const KAMBARA_THRUSTERS: &str = "models/kambara-thrusters.xml";

/// The model the thruster section flies: `--thruster-model` (whose vehicle must be the studied
/// one: a usage error otherwise), or Kambara's variant when the studied vehicle is Kambara and the
/// file is there; `Ok(Err(why))` when the section is left out.
fn thruster_model(a: &PaperArgs, plant: &ftauv::sim::experiment::PlantSetup) -> Result<Result<PathBuf, String>, Failure> {
    use ftauv::sim::experiment::{PlantKind, PlantSetup};
    let studied = plant.nominal().map_err(super::shared::experiment_failure)?;
    let explicit = a.thruster_model.is_some();
    let path = a.thruster_model.clone().unwrap_or_else(|| PathBuf::from(KAMBARA_THRUSTERS));
    let theirs =
        match PlantSetup::new(PlantKind::Analytic, ftauv::model::plant::Coupling::Callback, Some(&path)).and_then(|s| s.nominal()) {
            Ok(p) => p,
            Err(e) if explicit => return Err(super::shared::experiment_failure(e)),
            Err(e) => return Ok(Err(format!("the default thruster model could not be read ({e}); give --thruster-model FILE"))),
        };
    if theirs != studied {
        let why = format!(
            "the thruster model {} describes another vehicle than the studied one; give --thruster-model with the studied vehicle's thrusters",
            path.display()
        );
        return if explicit { Err(Failure::Usage(anyhow::anyhow!(why))) } else { Ok(Err(why)) };
    }
    Ok(Ok(path))
}

/// The thruster section: its runs (on the plant of `a` with the thruster model), their files,
/// `thrusters/thrusters.json`, the figure, and the markdown.
fn thrusters(a: &PaperArgs, model: &Path, dir: OutDir) -> Result<(OutDir, Vec<ftauv::sim::experiment::Outcome>, String), Failure> {
    use ftauv::outputs::report::thruster_report;
    let cases = super::shared::thruster_cases(&a.overrides, a.plant.needs_sampled_control())?;
    let mut args = a.plant.clone();
    args.model = Some(model.to_path_buf());
    args.vehicle = None;
    let plant = args.setup()?;
    ftauv::errln!("running the thruster section ({} cases) on the {} plant ...", cases.len(), plant.name());
    let schemes = [SchemeName::FT_OUTPUT, SchemeName::BACKSTEPPING, SchemeName::PID];
    let (dir, outcomes) = super::shared::run_study(dir, &plant, &schemes, &cases, a.overrides.strict_gains)?;
    let labels: Vec<&str> = thruster_report::CASES.iter().map(|(l, _)| *l).collect();
    let rows = thruster_report::rows(&labels, &outcomes);
    let json = serde_json::json!({
        "plant": plant.name(),
        "model": model.display().to_string(),
        "rows": rows,
        "provenance": outcomes.first().map(|o| &o.provenance),
    });
    let text = serde_json::to_string_pretty(&json).map_err(|e| Failure::Runtime(e.into()))? + "\n";
    dir.put_bytes("thrusters/thrusters.json", text.as_bytes()).map_err(Failure::runtime)?;
    if let Some(o) = outcomes.iter().find(|o| {
        o.spec.scheme == SchemeName::FT_OUTPUT && o.spec.scenario.name == thruster_report::scenario_name("thrusters-current")
    }) {
        let title = format!("thrust of every thruster, ft-output, thrusters-current, {} plant", plant.name());
        for ext in ["png", "svg"] {
            dir.put(format!("thrusters/thruster_forces.{ext}"), |p| thruster_report::figure(p, &title, o))
                .map_err(Failure::runtime)?;
        }
    }
    let md = thruster_report::markdown(plant.name(), &model.display().to_string(), &rows);
    Ok((dir, outcomes, md))
}

/// Run the study and write the report.
pub fn paper(a: &PaperArgs) -> Result<(), Failure> {
    let cases = super::shared::paper_cases(a.feasible_force, &a.overrides, a.plant.needs_sampled_control())?;
    let plant = a.plant.setup()?;
    // the thruster section's model, checked before anything runs
    let thruster_plan = if a.no_thrusters {
        None
    } else if !cfg!(feature = "mujoco") {
        Some(Err("this build has no MuJoCo (built with --no-default-features), which reads the thrusters from the model file"
            .to_string()))
    } else {
        Some(thruster_model(a, &plant)?)
    };
    let schemes = [
        SchemeName::FT_OUTPUT,
        SchemeName::BACKSTEPPING,
        SchemeName::FT_OBSERVER_BACKSTEPPING,
        SchemeName::PASSIVE_OBSERVER_FT,
        SchemeName::PID,
    ];
    let dir = OutDir::open(&a.out).map_err(super::shared::output_failure)?;
    ftauv::errln!(
        "running finite-time vs backstepping (the two other observer/law pairings and the PID baseline) in {} cases on the {} plant ...",
        cases.len(),
        plant.name()
    );
    let (dir, outcomes) = super::shared::run_study(dir, &plant, &schemes, &cases, a.overrides.strict_gains)?;
    study::write(&dir, &cases, &outcomes).map_err(Failure::runtime)?;
    let labels: Vec<(String, bool)> = cases.iter().map(|c| (c.label.clone(), c.scenario.disturbance.enabled)).collect();
    let pairs = paper_report::pair(&labels, &outcomes);
    // the cases' figures in parallel (each drawn once as SVG, and rasterised to PNG)
    {
        use rayon::prelude::*;
        pairs
            .par_iter()
            .try_for_each(|c| {
                let sub = Path::new(c.label).join("figures");
                paper_figures::write(&dir, &sub, c.label, plant.name(), c.ft, c.bs, c.disturbed)
            })
            .map_err(Failure::runtime)?;
    }
    let figures: Vec<String> = pairs
        .iter()
        .map(|c| format!("`{}/figures/`: Figs. {} (PNG and SVG)", c.label, if c.disturbed { "8-14" } else { "2-7 and 10" }))
        .collect();
    let mut md = paper_report::markdown(plant.name(), &pairs, &figures);
    // the feasible cases again over a longer horizon: does a late "settling" of the baseline
    // hold, and do the claims' verdicts change?
    let long: Vec<study::Case> = cases
        .iter()
        .filter(|c| c.scenario.limits.force_n == Some(a.feasible_force))
        .map(|c| {
            let mut scenario = c.scenario.clone();
            scenario.duration_s *= LONGER;
            study::Case { label: long_label(&c.label, scenario.duration_s), scenario }
        })
        .collect();
    for c in &long {
        c.scenario.validate().map_err(|e| Failure::Usage(e.into()))?;
    }
    ftauv::errln!("running the {} feasible cases again over {LONGER} times the horizon ...", long.len());
    let (dir, long_outcomes) =
        super::shared::run_study(dir, &plant, &[SchemeName::FT_OUTPUT, SchemeName::BACKSTEPPING], &long, a.overrides.strict_gains)?;
    let long_labels: Vec<(String, bool)> = long.iter().map(|c| (c.label.clone(), c.scenario.disturbance.enabled)).collect();
    let long_pairs = paper_report::pair(&long_labels, &long_outcomes);
    let short: Vec<&paper_report::CaseResult> = long
        .iter()
        .filter_map(|l| pairs.iter().find(|p| long_label(p.label, LONGER * p.ft.spec.scenario.duration_s) == l.label))
        .collect();
    md.push_str(&paper_report::longer_horizon(&short, &long_pairs));
    let mut thruster_outcomes = vec![];
    let dir = match thruster_plan {
        None => dir,
        Some(Ok(model)) => {
            let (dir, outcomes, section) = thrusters(a, &model, dir)?;
            md.push_str(&section);
            thruster_outcomes = outcomes;
            dir
        }
        Some(Err(why)) => {
            md.push_str(&format!("## On thrusters, and in a current\n\nLeft out: {why}.\n"));
            ftauv::errln!("note: the thruster section is left out: {why}");
            dir
        }
    };
    dir.put_bytes("report.md", md.as_bytes()).map_err(Failure::runtime)?;
    // the same report as one interactive page, with every run's plots (the long horizon too)
    let mut plots = study::case_plots(&cases, &outcomes);
    plots.extend(study::case_plots(&long, &long_outcomes));
    let footer = outcomes.first().map_or(String::new(), |o| o.provenance.footer());
    let page = ftauv::outputs::report::html::page(
        &format!("ftauv paper: finite-time vs backstepping, {} plant", plant.name()),
        &md,
        &plots,
        &footer,
    )
    .map_err(Failure::runtime)?;
    dir.put_bytes("report.html", page.as_bytes()).map_err(Failure::runtime)?;
    dir.finish().map_err(Failure::runtime)?;
    let refs: Vec<_> = outcomes.iter().collect();
    ftauv::out!("{}", ftauv::outputs::report::summary_table(&refs));
    for c in &pairs {
        ftauv::outln!("{}", paper_report::claims(c));
    }
    for c in &long_pairs {
        ftauv::outln!("{}", paper_report::claims(c));
    }
    if !thruster_outcomes.is_empty() {
        let refs: Vec<_> = thruster_outcomes.iter().collect();
        ftauv::out!("{}", ftauv::outputs::report::summary_table(&refs));
    }
    for w in outcomes.iter().chain(&thruster_outcomes).filter_map(ftauv::outputs::report::chatter_warning) {
        ftauv::errln!("{w}");
    }
    ftauv::outln!(
        "wrote {}/report.md, report.html, manifest.json and the figures under {}/<case>/figures/",
        a.out.display(),
        a.out.display()
    );
    Ok(())
}
