//! `ftauv replay --plant analytic|mujoco --input wrench.csv --out DIR`: drive a plant with a
//! recorded body-frame wrench from a given initial state; writes the state trajectory.

use std::path::PathBuf;

use clap::Args;

use super::shared::Failure;
use super::plant_args::PlantArgs;
use ftauv::model::disturbance::Disturbance;
use ftauv::sim::experiment::PlantKind;
use ftauv::io::output::OutDir;
use ftauv::io::provenance::Provenance;
use ftauv::studies::replay::{InitialState, WrenchLog, replay, write_trajectory};
use ftauv::model::vehicle::Uncertainty;

fn parse_vec<const N: usize>(s: &str) -> Result<[f64; N], String> {
    let v: Vec<f64> = s
        .split(',')
        .map(|c| c.trim().parse::<f64>().map_err(|_| format!("`{}` is not a number", ftauv::io::input::shown(c))))
        .collect::<Result<_, _>>()?;
    v.try_into().map_err(|v: Vec<f64>| format!("expected {N} comma-separated numbers, got {}", v.len()))
}

/// Arguments of `replay`.
#[derive(Args, Debug)]
pub struct ReplayArgs {
    /// Plant options.
    #[command(flatten)]
    pub plant: PlantArgs,
    /// CSV with `t, fx, fy, fz, mx, my, mz` (body frame; N, N m), piecewise constant between rows.
    #[arg(long)]
    pub input: PathBuf,
    /// Output directory (gets `trajectory.csv` and `replay.json`).
    #[arg(long)]
    pub out: PathBuf,
    /// Plant step (s).
    #[arg(long, default_value_t = 1e-3)]
    pub dt: f64,
    /// Initial state from a TOML file with `r`, `q`, `v`, `omega` (default: Sec. V's).
    #[arg(long)]
    pub initial: Option<PathBuf>,
    /// `r(0)` as `x,y,z` (m, NED); overrides the file.
    #[arg(long, value_parser = parse_vec::<3>, allow_hyphen_values = true)]
    pub r: Option<[f64; 3]>,
    /// `q(0)` as `eta,eps1,eps2,eps3`.
    #[arg(long, value_parser = parse_vec::<4>, allow_hyphen_values = true)]
    pub q: Option<[f64; 4]>,
    /// `v(0)` as `u,v,w` (m/s, body).
    #[arg(long, value_parser = parse_vec::<3>, allow_hyphen_values = true)]
    pub v: Option<[f64; 3]>,
    /// `omega(0)` as `p,q,r` (rad/s, body).
    #[arg(long, value_parser = parse_vec::<3>, allow_hyphen_values = true)]
    pub omega: Option<[f64; 3]>,
    /// Relative parameter uncertainty of the plant (default 0: the nominal vehicle).
    #[arg(long, default_value_t = 0.0)]
    pub uncertainty: f64,
    /// Add the Sec. V-B disturbance.
    #[arg(long)]
    pub disturbance: bool,
}

/// Run the replay.
pub fn run(a: &ReplayArgs) -> Result<(), Failure> {
    let usage = |e: String| Failure::Usage(anyhow::anyhow!(e));
    if !(a.dt > 0.0 && a.dt <= 0.1) {
        return Err(usage(format!("--dt {} must lie in (0, 0.1] s", ftauv::io::input::num(a.dt))));
    }
    let log = WrenchLog::from_csv(&a.input).map_err(|e| Failure::Usage(e.into()))?;
    let (t0, t1) = log.span();
    let steps = (t1 - t0) / a.dt;
    if steps > ftauv::sim::scenario::MAX_STEPS as f64 {
        return Err(usage(format!(
            "the input spans {} s, {steps:.0} steps of {} s: at most {} steps",
            t1 - t0,
            a.dt,
            ftauv::sim::scenario::MAX_STEPS
        )));
    }
    if (steps - steps.round()).abs() > 1e-6 {
        ftauv::errln!(
            "warning: the input spans {} s, not a whole number of steps of --dt {} s: the replay ends at {} s",
            t1 - t0,
            a.dt,
            t0 + steps.round() * a.dt
        );
    }
    let (skipped, shortest) = log.skipped_rows(a.dt);
    if skipped > 0 {
        return Err(usage(format!(
            "--dt {} s is longer than the shortest row interval of {} ({shortest} s): {skipped} of {} rows would never be applied; use --dt {shortest} or less",
            a.dt,
            a.input.display(),
            log.rows.len() - 1
        )));
    }
    let sc = ftauv::sim::scenario::Scenario::paper();
    let mut init = match &a.initial {
        Some(p) => InitialState::from_file(p).map_err(|e| Failure::Usage(e.into()))?,
        None => sc.initial.clone(),
    };
    init.r = a.r.unwrap_or(init.r);
    init.q = a.q.unwrap_or(init.q);
    init.v = a.v.unwrap_or(init.v);
    init.omega = a.omega.unwrap_or(init.omega);
    let x0 = init.state().map_err(|e| Failure::Usage(e.into()))?;
    let setup = a.plant.setup()?;
    let dir = OutDir::open(&a.out).map_err(super::shared::output_failure)?;
    let u = Uncertainty { delta: a.uncertainty, ..Uncertainty::default() };
    let params = u.apply(&setup.nominal().map_err(super::shared::experiment_failure)?).map_err(|e| Failure::Usage(e.into()))?;
    let disturbance = if a.disturbance { Disturbance::paper() } else { Disturbance::off() };
    let rows = setup
        .with(&params, a.dt, t0, &x0, |p| replay(p, &log, disturbance))
        .map_err(super::shared::experiment_failure)?
        .map_err(|e| Failure::Runtime(anyhow::anyhow!("replay on the {} plant: {e}", setup.name())))?;
    dir.put("trajectory.csv", |p| write_trajectory(p, &rows)).map_err(Failure::runtime)?;
    let input_sha = log.sha256.clone();
    let info = serde_json::json!({
        "plant": setup.name(),
        "coupling": if a.plant.plant == PlantKind::Mujoco { Some(a.plant.coupling().name()) } else { None },
        "input": a.input.display().to_string(),
        "input_sha256": input_sha,
        "dt_s": a.dt,
        "span_s": [t0, t1],
        "steps": rows.len() - 1,
        "initial": init,
        "params": params,
        "disturbance": a.disturbance,
        "provenance": Provenance::new(&(&setup, &init, a.dt, a.uncertainty, a.disturbance, &input_sha), None),
    });
    dir.put_bytes("replay.json", (serde_json::to_string_pretty(&info).unwrap_or_default() + "\n").as_bytes())
        .map_err(Failure::runtime)?;
    dir.finish().map_err(Failure::runtime)?;
    let last = rows.last().expect("at least one row");
    ftauv::outln!(
        "replayed {} rows over [{t0}, {t1}] s on the {} plant in {} steps of {} s; final r = [{:.6}, {:.6}, {:.6}] m; wrote {}/trajectory.csv, replay.json",
        log.rows.len(),
        setup.name(),
        rows.len() - 1,
        a.dt,
        last.1.r.x,
        last.1.r.y,
        last.1.r.z,
        a.out.display()
    );
    Ok(())
}
