//! `ftauv compare --model models/kambara.xml [--scenario paper] [--out DIR]`: the analytic and
//! the MuJoCo plant against each other (open loop, per-term breakdown, closed loop on the scenario
//! with and without its disturbance); writes `compare.json`, `compare.md` and figures. Another
//! vehicle: `--model models/bluerov2-heavy.xml --scenario scenarios/bluerov2-heavy.toml`.

use std::path::PathBuf;

use clap::Args;

use super::shared::Failure;
use super::overrides::Overrides;
use ftauv::studies::compare::verdict;
use ftauv::sim::experiment::{PlantKind, PlantSetup};
use ftauv::model::plant::Coupling;

/// Arguments of `compare`.
#[derive(Args, Debug)]
pub struct CompareArgs {
    /// The MJCF model.
    /// Default: the model the scenario names, else `models/kambara.xml`.
    #[arg(long)]
    pub model: Option<PathBuf>,
    /// The scenario (a preset or a .toml file) whose initial state, limits (which size the
    /// open-loop input) and closed loop are compared; the closed loop also runs it with its
    /// disturbance on.
    #[arg(long, default_value = "paper")]
    pub scenario: String,
    /// Output directory.
    #[arg(long, default_value = "results/compare")]
    pub out: PathBuf,
    /// Open-loop duration (s).
    #[arg(long, default_value_t = 20.0)]
    pub open_loop_duration: f64,
    /// Overrides of the closed-loop scenarios (e.g. --duration 30, --limit-force 1000).
    #[command(flatten)]
    pub overrides: Overrides,
}

/// Run the comparison.
pub fn compare(a: &CompareArgs) -> Result<(), Failure> {
    if !(a.open_loop_duration > 0.0 && a.open_loop_duration <= 1000.0) {
        return Err(Failure::Usage(anyhow::anyhow!("--open-loop-duration {} must lie in (0, 1000] s", a.open_loop_duration)));
    }
    let scenario = ftauv::sim::scenario::Scenario::load(&a.scenario).map_err(|e| Failure::Usage(e.into()))?;
    let model = super::shared::mujoco_model(a.model.as_deref(), &scenario);
    let setup = PlantSetup::for_scenario(PlantKind::Mujoco, Coupling::Callback, Some(model), None, &scenario)
        .map_err(super::shared::experiment_failure)?;
    setup.nominal().map_err(super::shared::experiment_failure)?;
    for mut s in [scenario.clone(), ftauv::studies::compare::disturbed(&scenario)] {
        a.overrides.apply(&mut s);
        s.validate().map_err(|e| Failure::Usage(e.into()))?;
        a.overrides.check_against(&s).map_err(|e| Failure::Usage(anyhow::anyhow!(e)))?;
    }
    a.overrides.check().map_err(|e| Failure::Usage(anyhow::anyhow!(e)))?;
    let dir = ftauv::io::output::OutDir::open(&a.out).map_err(super::shared::output_failure)?;
    ftauv::errln!(
        "comparing the analytic and the MuJoCo plant (open loop at 10, 1, 0.1 ms; closed loop on {0}, {0}-disturbed) ...",
        scenario.name
    );
    let report = run(&setup, &scenario, a)?;
    ftauv::studies::compare::write(&report, &dir).map_err(Failure::runtime)?;
    // a complete report, whatever its verdict
    dir.finish().map_err(Failure::runtime)?;
    ftauv::out!("{}", summary(&report));
    ftauv::outln!(
        "wrote {}/compare.json, compare.md, open_loop_trajectories.png, open_loop_differences.png, manifest.json",
        a.out.display()
    );
    if report.all_within_tolerance {
        Ok(())
    } else {
        Err(Failure::Runtime(anyhow::anyhow!("the plants disagree beyond the tolerances (see compare.md)")))
    }
}

#[cfg(feature = "mujoco")]
fn run(
    setup: &PlantSetup,
    scenario: &ftauv::sim::scenario::Scenario,
    a: &CompareArgs,
) -> Result<ftauv::studies::compare::CompareReport, Failure> {
    ftauv::studies::compare::run(setup, scenario, a.open_loop_duration, |s| a.overrides.apply(s)).map_err(super::shared::experiment_failure)
}

#[cfg(not(feature = "mujoco"))]
fn run(_: &PlantSetup, _: &ftauv::sim::scenario::Scenario, _: &CompareArgs) -> Result<ftauv::studies::compare::CompareReport, Failure> {
    Err(super::shared::experiment_failure(ftauv::sim::experiment::ExperimentError::NoMujoco))
}

fn summary(r: &ftauv::studies::compare::CompareReport) -> String {
    use std::fmt::Write;
    let mut s = String::new();
    let _ = writeln!(
        s,
        "{:<9} {:>7} {:>11} {:>11} {:>11} {:>11} {:>9} {:>9}",
        "coupling", "dt (s)", "max pos m", "max att rad", "max v m/s", "max w rad/s", "order pos", "within"
    );
    for x in &r.open_loop {
        let _ = writeln!(
            s,
            "{:<9} {:>7} {:>11.2e} {:>11.2e} {:>11.2e} {:>11.2e} {:>9} {:>9}",
            x.coupling.name(),
            x.dt,
            x.max_pos_err_m,
            x.max_att_err_rad,
            x.max_v_err,
            x.max_omega_err,
            x.order_pos.map_or("-".into(), |o| format!("{o:.2}")),
            verdict(x.within_tolerance)
        );
    }
    for k in &r.skipped {
        let _ = writeln!(s, "{}: not compared: {}", k.coupling.name(), k.reason);
    }
    for b in &r.breakdown {
        let _ = writeln!(s, "{}: largest per-term difference in `{}` (see compare.md)", b.coupling.name(), b.largest);
    }
    let name = |c: &ftauv::studies::compare::closed_loop::ClosedLoopComparison| {
        format!("{} {} {}", c.scheme.name(), c.scenario, c.coupling.name())
    };
    let bad: Vec<String> = r.closed_loop.iter().filter(|c| !c.passes()).map(name).collect();
    let sensitive: Vec<String> = r.closed_loop.iter().filter(|c| !c.within_tolerance && c.sensitive).map(name).collect();
    let _ = writeln!(
        s,
        "closed loop: {} of {} scheme/scenario/coupling cases within tolerance{}",
        r.closed_loop.iter().filter(|c| c.within_tolerance).count(),
        r.closed_loop.len(),
        if bad.is_empty() { String::new() } else { format!(" (not: {})", bad.join(", ")) }
    );
    if !sensitive.is_empty() {
        let _ = writeln!(
            s,
            "closed loop, not counted: {} (sensitive: moving the initial position by 1 nm changes the analytic run itself beyond the tolerance, so these runs amplify rounding and cannot compare plants; see compare.md)",
            sensitive.join(", ")
        );
    }
    let _ = writeln!(s, "all within tolerance: {}", verdict(Some(r.all_within_tolerance)));
    s
}
