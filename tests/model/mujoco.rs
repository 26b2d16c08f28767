//! The MuJoCo plant: library version, one source of truth for the parameters, bad input, MuJoCo's
//! error paths, thread safety of the process-global callback, and the main command.
#![cfg(feature = "mujoco")]

use crate::common;

use std::path::Path;
use std::process::Command;

use ftauv::sim::experiment::{PlantKind, PlantSetup, RunSpec, run_on};
use ftauv::model::mujoco::{Data, MjError, Model};
use ftauv::model::plant::{AnalyticPlant, Coupling, MujocoPlant, Plant, mjcf};
use ftauv::sim::scenario::{ControlTiming, Scenario};
use ftauv::sim::registry::SchemeName;
use ftauv::model::vehicle::{Uncertainty, UncertaintyMode, VehicleParams};

const MODEL: &str = "models/kambara.xml";

fn ftauv(args: &[&str], cwd: Option<&Path>) -> std::process::Output {
    let mut c = Command::new(env!("CARGO_BIN_EXE_ftauv"));
    c.args(args);
    if let Some(d) = cwd {
        c.current_dir(d);
    }
    c.output().expect("binary runs")
}

fn close(a: &VehicleParams, b: &VehicleParams, tol: f64) -> Result<(), String> {
    for ((n, x), (_, y)) in a.named_values().iter().zip(b.named_values()) {
        if (x - y).abs() > tol * x.abs().max(1e-300) && (x - y).abs() > 1e-15 {
            return Err(format!("{n}: {x} vs {y}"));
        }
    }
    Ok(())
}

#[test]
fn library_is_mujoco_2_2_2() {
    assert_eq!(ftauv::model::mujoco::version().unwrap(), "2.2.2");
}

/// The MJCF file carries exactly the paper's Sec. V parameters (the built-in set).
#[test]
fn model_file_holds_the_paper_parameters() {
    let p = mjcf::load_params(Path::new(MODEL)).unwrap();
    close(&p, &VehicleParams::kambara(), 1e-12).unwrap();
    let m = Model::load(Path::new(MODEL)).unwrap();
    let (layout, _) = mjcf::read(&m).unwrap();
    // W = m g with the file's gravity
    assert!((m.body_mass(layout.body) * layout.g - 1148.0).abs() < 1e-9);
    assert_eq!(m.medium(), (0.0, 0.0));
}

/// Both plants simulate identical parameters, for the nominal and for perturbed vehicles.
#[test]
fn both_plants_use_identical_parameters() {
    let nominal = mjcf::load_params(Path::new(MODEL)).unwrap();
    for u in
        [Uncertainty::exact(), Uncertainty::default(), Uncertainty { delta: 0.03, mode: UncertaintyMode::Random { seed: 3 } }]
    {
        let truth = u.apply(&nominal).unwrap();
        let x0 = Scenario::paper().initial_state();
        let analytic = AnalyticPlant::new(truth.clone(), 1e-3, 0.0, x0).unwrap();
        for coupling in [Coupling::Callback, Coupling::Xfrc] {
            let model = Model::load(Path::new(MODEL)).unwrap();
            let mj = MujocoPlant::new(&model, &truth, coupling, 1e-3, 0.0, &x0).unwrap();
            close(&mj.simulated_params(), analytic.params(), 1e-12).unwrap();
        }
    }
}

fn write(dir: &Path, name: &str, text: &str) -> String {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p.to_str().unwrap().to_string()
}

/// Missing, malformed and incomplete model files: a clear one-line error naming the cause, exit
/// code 2, no panic, no hang, no MUJOCO_LOG.TXT.
#[test]
fn bad_model_files_are_clear_errors() {
    let dir = tempfile::tempdir().unwrap();
    let good = std::fs::read_to_string(MODEL).unwrap();
    let cases = [
        (dir.path().join("missing.xml").to_str().unwrap().to_string(), "no such file"),
        (write(dir.path(), "malformed.xml", "<mujoco><worldbody><body></mujoco>"), "XML parse error"),
        (
            write(
                dir.path(),
                "attr.xml",
                &good.replace("<freejoint name=\"kambara\"/>", "<freejoint name=\"kambara\" bogus=\"1\"/>"),
            ),
            "unrecognized attribute",
        ),
        (
            write(dir.path(), "nobody.xml", &good.replace("<body name=\"kambara\"", "<body name=\"other\"")),
            "missing <custom><numeric name=\"other/added_mass\"",
        ),
        (write(dir.path(), "nojoint.xml", &good.replace("<freejoint name=\"kambara\"/>", "")), "the vehicle body's free joint"),
        (
            write(dir.path(), "nonumeric.xml", &good.replace("<numeric name=\"kambara/buoyancy\" data=\"1108\"/>", "")),
            "kambara/buoyancy",
        ),
        (
            write(dir.path(), "short.xml", &good.replace("data=\"120 90 150 15 15 18\"", "data=\"120 90 150\"")),
            "has 3 values, expected 6",
        ),
        (write(dir.path(), "fluid.xml", &good.replace("density=\"0\"", "density=\"1000\"")), "fluid forces are on"),
        (write(dir.path(), "nocob.xml", &good.replace("name=\"kambara/cob\"", "name=\"elsewhere\"")), "kambara/cob"),
        (write(dir.path(), "com.xml", &good.replace("<inertial pos=\"0 0 0\"", "<inertial pos=\"0.1 0 0\"")), "centre of mass"),
    ];
    // the vehicle's name is read from the model: renamed throughout, the same vehicle
    let renamed = write(dir.path(), "renamed.xml", &good.replace("kambara", "vehicle7"));
    let m = Model::load(Path::new(&renamed)).unwrap();
    let (layout, p) = mjcf::read(&m).unwrap();
    assert_eq!((layout.name.as_str(), p), ("vehicle7", mjcf::load_params(Path::new(MODEL)).unwrap()));
    for (path, expect) in &cases {
        let e = match Model::load(Path::new(path)).and_then(|m| mjcf::read(&m).map(|_| ())) {
            Ok(()) => panic!("{path} loaded"),
            Err(e) => e.to_string(),
        };
        assert!(e.contains(expect), "{path}: expected `{expect}` in `{e}`");
        let o = ftauv(
            &["run", "--plant", "mujoco", "--model", path, "--duration", "1", "--out", dir.path().join("o").to_str().unwrap()],
            Some(dir.path()),
        );
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{path}: {err}");
        assert!(err.contains(expect) && err.trim().lines().count() == 1, "{path}: {err}");
        assert!(!err.contains("panicked"));
    }
    assert!(!dir.path().join("MUJOCO_LOG.TXT").exists(), "MuJoCo wrote a log file");
    // the MuJoCo plant without a model file
    let o = ftauv(&["run", "--plant", "mujoco", "--duration", "1"], Some(dir.path()));
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("--model"));
}

/// A fatal MuJoCo error (here an unknown integrator, `mju_error` inside `mj_step`) is an `Err`,
/// not a print-and-exit, and poisons only that data.
#[test]
fn mujoco_fatal_errors_are_errors() {
    let mut m = Model::load(Path::new(MODEL)).unwrap();
    m.set_invalid_integrator();
    let mut d = Data::new(std::sync::Arc::new(m)).unwrap();
    match d.step() {
        Err(MjError::Fatal(msg)) => assert!(msg.contains("Invalid integrator"), "{msg}"),
        other => panic!("expected a fatal error, got {other:?}"),
    }
    assert_eq!(d.step(), Err(MjError::Poisoned));
}

/// A state MuJoCo would silently reset (NaN velocity) is reported as a failed step.
#[test]
fn silent_state_resets_are_reported() {
    let m = Model::load(Path::new(MODEL)).unwrap();
    let mut d = Data::new(std::sync::Arc::new(m)).unwrap();
    d.qvel_mut()[0] = f64::NAN;
    let e = d.step().unwrap_err();
    assert!(matches!(e, MjError::Warning { ref kind, .. } if kind.contains("BADQVEL")), "{e}");
    // a huge force makes qacc bad
    d.reset();
    d.xfrc_applied_mut()[6] = 1e300;
    d.xfrc_applied_mut()[7] = -1e300;
    let e = d.step().unwrap_err();
    assert!(e.to_string().contains("MuJoCo warning"), "{e}");
}

/// A diverging run on the MuJoCo plant fails with a one-line message and exit code 1.
#[test]
fn diverging_mujoco_run_fails_cleanly() {
    let dir = tempfile::tempdir().unwrap();
    let o = ftauv(
        &[
            "run",
            "--plant",
            "mujoco",
            "--model",
            MODEL,
            "--dt",
            "0.05",
            "--limit-force",
            "none",
            "--limit-moment",
            "none",
            "--out",
            dir.path().to_str().unwrap(),
        ],
        None,
    );
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(1), "{err}");
    assert!(err.contains("diverged") || err.contains("MuJoCo warning"), "{err}");
    assert!(!err.contains("panicked"));
}

/// Continuous control needs the callback coupling; the xfrc coupling says so.
#[test]
fn xfrc_coupling_needs_sampled_control() {
    let dir = tempfile::tempdir().unwrap();
    let o = ftauv(
        &[
            "run",
            "--plant",
            "mujoco",
            "--model",
            MODEL,
            "--coupling",
            "xfrc",
            "--duration",
            "1",
            "--out",
            dir.path().to_str().unwrap(),
        ],
        None,
    );
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("--control-rate"));
    let o = ftauv(
        &[
            "run",
            "--plant",
            "mujoco",
            "--model",
            MODEL,
            "--coupling",
            "xfrc",
            "--control-rate",
            "1000",
            "--duration",
            "1",
            "--out",
            dir.path().to_str().unwrap(),
        ],
        None,
    );
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
}

fn mujoco_run(scenario: Scenario, scheme: SchemeName) -> ftauv::sim::log::Log {
    let setup = PlantSetup::new(PlantKind::Mujoco, Coupling::Callback, Some(Path::new(MODEL))).unwrap();
    let spec = RunSpec::new(setup, scheme, scenario).unwrap();
    ftauv::sim::experiment::run(&spec).unwrap().log
}

/// The passive callback is process-global; two plants stepping at once in two threads get
/// exactly (bit for bit) the results they get one after the other.
#[test]
fn two_plants_in_two_threads_match_sequential_runs() {
    let mut a = Scenario::paper();
    a.duration_s = 10.0;
    a.limits.force_n = Some(1000.0);
    let mut b = Scenario::paper_disturbed();
    b.duration_s = 10.0;
    b.uncertainty.mode = UncertaintyMode::Random { seed: 5 };
    let seq_a = mujoco_run(a.clone(), SchemeName::FT_OUTPUT);
    let seq_b = mujoco_run(b.clone(), SchemeName::FT_STATE);
    let (par_a, par_b) = std::thread::scope(|s| {
        let ha = s.spawn(|| mujoco_run(a.clone(), SchemeName::FT_OUTPUT));
        let hb = s.spawn(|| mujoco_run(b.clone(), SchemeName::FT_STATE));
        (ha.join().unwrap(), hb.join().unwrap())
    });
    // bit for bit (NaN estimates of the state-feedback scheme included)
    let bits = |l: &ftauv::sim::log::Log| format!("{:?}", l.records);
    assert!(bits(&seq_a) == bits(&par_a), "thread A differs from its sequential run");
    assert!(bits(&seq_b) == bits(&par_b), "thread B differs from its sequential run");
    assert!(bits(&seq_a) != bits(&seq_b));
}

/// On the MuJoCo plant with a feasible limit the finite-time scheme tracks as on the analytic
/// plant: ||e_r|| < 0.05 m well inside 10 s and the same settle time within 1 %.
#[test]
fn mujoco_tracks_like_the_analytic_plant() {
    let mut sc = Scenario::paper();
    sc.duration_s = 30.0;
    sc.limits.force_n = Some(1000.0);
    let setup = PlantSetup::new(PlantKind::Mujoco, Coupling::Callback, Some(Path::new(MODEL))).unwrap();
    let mj = ftauv::sim::experiment::run(&RunSpec::new(setup, SchemeName::FT_OUTPUT, sc.clone()).unwrap()).unwrap();
    let an = common::run(SchemeName::FT_OUTPUT, sc.clone());
    let (tm, ta) = (mj.metrics.settle_s.e_r_005.unwrap(), an.metrics.settle_s.e_r_005.unwrap());
    assert!(tm < 6.0, "MuJoCo settles at {tm} s");
    assert!((tm - ta).abs() <= 0.01 * ta, "settle {tm} (MuJoCo) vs {ta} (analytic)");
    assert!((mj.metrics.tail20_mean.e_r - an.metrics.tail20_mean.e_r).abs() < 1e-4);
    // and in the xfrc coupling with the control sampled at 1 kHz
    sc.control = ControlTiming::Sampled { rate_hz: 1000.0, discretization: Default::default() };
    let setup = PlantSetup::new(PlantKind::Mujoco, Coupling::Xfrc, Some(Path::new(MODEL))).unwrap();
    let x = ftauv::sim::experiment::run(&RunSpec::new(setup, SchemeName::FT_OUTPUT, sc).unwrap()).unwrap();
    assert!(x.metrics.settle_s.e_r_005.unwrap() < 6.0);
}

/// The output-feedback scheme on the MuJoCo plant is blind to the velocity: poisoning every
/// velocity it could read changes nothing (the wrapper is in tests/common).
#[test]
fn output_feedback_on_mujoco_never_reads_velocity() {
    let mut sc = Scenario::paper();
    sc.duration_s = 3.0;
    let setup = PlantSetup::new(PlantKind::Mujoco, Coupling::Callback, Some(Path::new(MODEL))).unwrap();
    let spec = RunSpec::new(setup, SchemeName::FT_OUTPUT, sc.clone()).unwrap();
    let truth = sc.uncertainty.apply(&spec.nominal).unwrap();
    let x0 = sc.initial_state();
    let m1 = Model::load(Path::new(MODEL)).unwrap();
    let mut p1 = MujocoPlant::new(&m1, &truth, Coupling::Callback, sc.dt_s, 0.0, &x0).unwrap();
    let normal = run_on(&mut p1, &spec).unwrap();
    let m2 = Model::load(Path::new(MODEL)).unwrap();
    let mut p2 = MujocoPlant::new(&m2, &truth, Coupling::Callback, sc.dt_s, 0.0, &x0).unwrap();
    let blinded = run_on(&mut common::VelocityBlind(&mut p2), &spec).unwrap();
    for (a, b) in normal.records.iter().zip(&blinded.records) {
        assert_eq!(a.tau_cmd, b.tau_cmd, "t = {}", a.t);
    }
}

/// The main command: the table, every run's files and the figures.
#[test]
fn main_command_writes_table_files_and_figures() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("results");
    let o = ftauv(&["--model", MODEL, "--out", out.to_str().unwrap(), "--duration", "10"], None);
    let (stdout, stderr) = (String::from_utf8_lossy(&o.stdout), String::from_utf8_lossy(&o.stderr));
    assert!(o.status.success(), "{stderr}");
    for s in ["mujoco", "ft-output", "ft-state", "backstepping", "paper-disturbed", "500/200", "1000/200", "NOT feasible"] {
        assert!(stdout.contains(s), "`{s}` missing from\n{stdout}");
    }
    for case in ["paper-500N", "paper-1000N", "paper-disturbed-500N", "paper-disturbed-1000N"] {
        for f in ["trajectory_3d.png", "error_norms.png"] {
            let bytes = std::fs::read(out.join(case).join(f)).unwrap();
            assert!(bytes.len() > 10_000 && bytes.starts_with(b"\x89PNG"), "{case}/{f}");
        }
        for scheme in ["ft-output", "ft-state", "backstepping"] {
            let s: serde_json::Value =
                serde_json::from_str(&std::fs::read_to_string(out.join(case).join(scheme).join("summary.json")).unwrap())
                    .unwrap();
            assert_eq!(s["plant"], "mujoco");
            assert_eq!(s["scheme"], scheme);
            assert!(out.join(case).join(scheme).join("timeseries.csv").exists());
        }
    }
    assert!(std::fs::read_to_string(out.join("summary.md")).unwrap().contains("| mujoco | ft-output |"));
}

/// The callback coupling's added mass is exact (inside MuJoCo's implicit inertia), so it has no
/// stability limit of its own: with an added mass 5 times the rigid mass it still agrees with the
/// analytic plant; the xfrc coupling's explicit added mass would be unstable there and is refused.
#[test]
fn added_mass_stability_limits() {
    let nominal = mjcf::load_params(Path::new(MODEL)).unwrap();
    let mut heavy = nominal.clone();
    let m = nominal.weight / 9.81;
    heavy.m1 = nalgebra::Vector3::new(6.0 * m, 3.0 * m, 2.0 * m);
    let x0 = Scenario::paper().initial_state();
    let model = Model::load(Path::new(MODEL)).unwrap();
    let mut mj = MujocoPlant::new(&model, &heavy, Coupling::Callback, 1e-3, 0.0, &x0).unwrap();
    let mut an = AnalyticPlant::new(heavy.clone(), 1e-3, 0.0, x0).unwrap();
    let mut worst = 0f64;
    for _ in 0..5000 {
        mj.step(&mut ftauv::studies::compare::open_loop::MultiSine::default()).unwrap();
        an.step(&mut ftauv::studies::compare::open_loop::MultiSine::default()).unwrap();
        worst = worst.max((mj.state().r - an.state().r).norm());
    }
    assert!(worst < 1e-4, "callback with M_A = 5 m: {worst:e} m");
    let model = Model::load(Path::new(MODEL)).unwrap();
    let e = MujocoPlant::new(&model, &heavy, Coupling::Xfrc, 1e-3, 0.0, &x0).err().expect("xfrc refuses");
    assert!(e.to_string().contains("unstable when M_A/M_RB >= 1"), "{e}");
}

/// MuJoCo's own tools accept the model: `mujoco-testxml` (Debian `libmujoco-samples`) loads,
/// saves and reloads it. Skipped, with a message, when the samples are not installed.
#[test]
fn mujocos_own_tools_accept_the_model() {
    let dir = tempfile::tempdir().unwrap();
    let model = std::fs::canonicalize(MODEL).unwrap();
    match Command::new("mujoco-testxml").arg(&model).current_dir(dir.path()).output() {
        Err(_) => eprintln!("mujoco-testxml not installed (apt-get install -y libmujoco-samples): check skipped"),
        Ok(o) => {
            let text = String::from_utf8_lossy(&o.stdout);
            assert!(o.status.success(), "{text}{}", String::from_utf8_lossy(&o.stderr));
            assert!(text.contains("Comparison of original and saved model"), "{text}");
        }
    }
}
