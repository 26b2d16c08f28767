//! Monte Carlo sweeps (`ftauv sweep`, `ftauv merge`): online metrics equal the log's, the same
//! spec gives the same bytes at any thread count, shards merge into the unsharded sweep, a
//! killed or interrupted sweep resumes into the uninterrupted one, every scheme runs on the same
//! draws, a draw re-runs from its values, the aggregates match a direct computation, and bad
//! specs are refused naming the field.

use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use std::sync::atomic::AtomicBool;

use ftauv::sim::experiment::{self, RunSpec};
use ftauv::sim::metrics::Metrics;
use ftauv::sim::scenario::{ControlTiming, Scenario};
use ftauv::studies::sweep::{self, Sweep, SweepSpec};

fn ftauv(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_ftauv")).args(args).output().expect("runs")
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// A short sweep spec: 5 s runs, every kind of draw the paper scenario allows.
fn spec_text(draws: usize, schemes: &str) -> String {
    format!(
        r#"name = "t"
scenario = "paper"
schemes = [{schemes}]
draws = {draws}
seed = 11
[base]
duration_s = 5.0
control = 1000.0
discretization = "explicit"
limit_force_n = 1000.0
[parameters]
distribution = "normal"
relative = 0.05
per_parameter = {{ W = 0.0 }}
[initial]
position_m = [0.5, 0.5, 0.5]
attitude_deg = [10.0, 10.0, 20.0]
velocity_mps = [0.1, 0.1, 0.1]
angular_velocity_radps = [0.05, 0.05, 0.05]
[disturbance]
scale = [0.0, 1.0]
phase_s = [0.0, 6.283185307179586]
[analysis]
bootstrap = 200
"#
    )
}

fn write_spec(dir: &Path, text: &str) -> PathBuf {
    let p = dir.join("spec.toml");
    std::fs::write(&p, text).unwrap();
    p
}

fn sweep_in(dir: &Path, text: &str) -> Sweep {
    Sweep::new(SweepSpec::from_toml(text).unwrap(), dir).unwrap()
}

const TWO: &str = r#""ft-output", "backstepping""#;

#[test]
fn online_metrics_equal_the_logs_to_the_bit() {
    let mut cases = vec![];
    let mut sampled = Scenario::paper_disturbed();
    sampled.duration_s = 30.0;
    sampled.limits.force_n = Some(1000.0);
    sampled.control = ControlTiming::Sampled { rate_hz: 250.0, discretization: ftauv::gnc::control::Discretization::Explicit };
    cases.push(("ft-output", sampled.clone()));
    cases.push(("backstepping", sampled));
    let mut continuous = Scenario::paper();
    continuous.duration_s = 25.5;
    cases.push(("ft-output", continuous.clone()));
    cases.push(("pid", continuous));
    // every registered built-in scheme with ideal sensors, continuous and sampled
    for scheme in ftauv::sim::registry::names() {
        let mut sc = Scenario::paper_disturbed();
        sc.duration_s = 21.0;
        cases.push((Box::leak(scheme.clone().into_boxed_str()) as &str, sc.clone()));
        sc.control = ControlTiming::Sampled { rate_hz: 1000.0, discretization: ftauv::gnc::control::Discretization::Implicit };
        cases.push((Box::leak(scheme.into_boxed_str()) as &str, sc));
    }
    let mut realistic = Scenario::paper_realistic();
    realistic.duration_s = 22.0;
    cases.push(("ft-state-differentiated", realistic));
    for (scheme, sc) in cases {
        let spec = RunSpec::analytic(ftauv::sim::registry::SchemeName::new(scheme).unwrap(), sc);
        let full = experiment::run(&spec).unwrap().metrics;
        let online: Metrics = experiment::run_metrics(&spec).unwrap();
        assert_eq!(online, full, "{scheme} in {}", spec.scenario.name);
    }
}

#[cfg(feature = "mujoco")]
#[test]
fn online_metrics_with_thrusters_equal_the_logs() {
    let plant = experiment::PlantSetup::new(
        experiment::PlantKind::Analytic,
        ftauv::model::plant::Coupling::Callback,
        Some(Path::new("models/kambara-thrusters.xml")),
    )
    .unwrap();
    let mut sc = Scenario::paper_thrusters_current();
    sc.duration_s = 24.0;
    let spec = RunSpec::new(plant, ftauv::sim::registry::SchemeName::FT_OUTPUT, sc).unwrap();
    let full = experiment::run(&spec).unwrap().metrics;
    assert!(full.thrusters.is_some());
    assert_eq!(experiment::run_metrics(&spec).unwrap(), full);
}

fn rows_with(sw: &Sweep, threads: usize) -> Vec<u8> {
    let ids = sw.ids(None);
    let mut out = sw.header();
    let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
    let ended = pool.install(|| sweep::run(sw, &ids, 0, &mut out, &AtomicBool::new(false), None, |_| {})).unwrap();
    assert_eq!(ended, sweep::Ended::Complete);
    out
}

#[test]
fn same_spec_same_bytes_at_any_thread_count_and_paired_draws() {
    let dir = tempfile::tempdir().unwrap();
    let sw = sweep_in(dir.path(), &spec_text(12, TWO));
    let one = rows_with(&sw, 1);
    let three = rows_with(&sw, 3);
    assert_eq!(one, three, "1 thread against 3");
    assert_eq!(one, rows_with(&sweep_in(dir.path(), &spec_text(12, TWO)), 2), "a second set-up");
    // one header and 24 rows; the two schemes of a draw share every drawn value
    let text = String::from_utf8(one).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(lines.len(), 25);
    let header: Vec<&str> = lines[0].split(',').collect();
    let status = header.iter().position(|c| *c == "status").unwrap();
    for pair in lines[1..].chunks(2) {
        let (a, b): (Vec<&str>, Vec<&str>) = (pair[0].split(',').collect(), pair[1].split(',').collect());
        assert_eq!(a[..2], b[..2]);
        assert_eq!((a[2], b[2]), ("ft-output", "backstepping"));
        assert_eq!(a[3..status], b[3..status], "paired: the same drawn values");
    }
    // the run specifications of a draw differ only in the scheme
    let (x, y) = (sw.run_spec(5, 0), sw.run_spec(5, 1));
    assert_eq!(x.scenario, y.scenario);
    assert_ne!(x.scenario, sw.run_spec(6, 0).scenario);
    // draw i depends on (seed, i) only: the same draw in a sweep of another size
    let big = sweep_in(dir.path(), &spec_text(1000, TWO));
    assert_eq!(big.draw(7), sw.draw(7));
    // drawn values lie in their boxes; zero parameters (r_G) are not drawn
    let d = sw.draw(3);
    let (params, bound) = d.parameters.clone().unwrap();
    assert!((bound - 0.15).abs() < 1e-15);
    assert!(params.iter().all(|(_, x)| x.abs() <= 0.15));
    assert!(params.iter().all(|(n, _)| !["xG", "yG", "zG", "W"].contains(n)), "{params:?}");
    let r0 = d.r0.unwrap();
    let base = Scenario::paper().initial.r;
    assert!((0..3).all(|k| (r0[k] - base[k]).abs() <= 0.5));
}

#[test]
fn a_draw_re_runs_from_its_scenario_and_gives_its_row() {
    let dir = tempfile::tempdir().unwrap();
    let spec = write_spec(dir.path(), &spec_text(6, TWO));
    let out = dir.path().join("out");
    let o = ftauv(&["sweep", "--spec", spec.to_str().unwrap(), "--out", out.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    let runs = std::fs::read_to_string(out.join("runs.csv")).unwrap();
    let mut rd = csv::Reader::from_reader(runs.as_bytes());
    let header: Vec<String> = rd.headers().unwrap().iter().map(String::from).collect();
    let rows: Vec<Vec<String>> = rd.records().map(|r| r.unwrap().iter().map(String::from).collect()).collect();
    // draw 4 with backstepping: row 9; its scenario from `--draw 4`, run by `ftauv run`
    let o = ftauv(&["sweep", "--spec", spec.to_str().unwrap(), "--draw", "4"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let toml = dir.path().join("draw4.toml");
    std::fs::write(&toml, &o.stdout).unwrap();
    let run_out = dir.path().join("run4");
    let o = ftauv(&["run", "--scenario", toml.to_str().unwrap(), "--scheme", "backstepping", "--out", run_out.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    let summary: serde_json::Value = serde_json::from_slice(&std::fs::read(run_out.join("summary.json")).unwrap()).unwrap();
    let row = &rows[9];
    assert_eq!(row[0], "4");
    assert_eq!(row[2], "backstepping");
    let col = |name: &str| &row[header.iter().position(|c| c == name).unwrap()];
    for (k, path) in [
        ("tail20_mean.e_r", "/tail20_mean/e_r"),
        ("settle_s.e_r<0.05", "/settle_s/e_r<0.05"),
        ("peak_commanded.force_N", "/peak_commanded/force_N"),
        ("roughness.moment.tv_per_s", "/roughness/moment/tv_per_s"),
    ] {
        let want = summary.pointer(path).unwrap_or_else(|| panic!("{path}"));
        let got = col(k);
        match want.as_f64() {
            Some(w) => assert_eq!(got.parse::<f64>().unwrap(), w, "{k}"),
            None => assert_eq!(got, "", "{k}"),
        }
    }
    // and the drawn values are the scenario's: the initial position, the disturbance
    let sc = Scenario::from_toml(&String::from_utf8(std::fs::read(&toml).unwrap()).unwrap()).unwrap();
    assert_eq!(col("r0_x").parse::<f64>().unwrap(), sc.initial.r[0]);
    assert_eq!(col("disturbance_phase_s").parse::<f64>().unwrap(), sc.disturbance.phase_s);
    assert_eq!(
        col("d_m11").parse::<f64>().unwrap(),
        match &sc.uncertainty.mode {
            ftauv::model::vehicle::UncertaintyMode::Given(g) => g["m11"],
            m => panic!("{m:?}"),
        }
    );
}

fn files(dir: &Path) -> Vec<(String, Vec<u8>)> {
    let mut v: Vec<(String, Vec<u8>)> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.is_file())
        .map(|p| (p.file_name().unwrap().to_string_lossy().into_owned(), std::fs::read(&p).unwrap()))
        .filter(|(n, _)| !n.starts_with('.') && n != "manifest.json")
        .collect();
    v.sort();
    v
}

/// Every file of `a` but the manifest equals the same file of `b`, and they have the same files.
fn assert_same_files(a: &Path, b: &Path, what: &str) {
    let (x, y) = (files(a), files(b));
    assert_eq!(x.iter().map(|f| &f.0).collect::<Vec<_>>(), y.iter().map(|f| &f.0).collect::<Vec<_>>(), "{what}");
    for ((n, p), (_, q)) in x.iter().zip(&y) {
        assert!(p == q, "{what}: {n} differs");
    }
}

/// A spec of `draws` draws in `dir` and its whole (unsharded, uninterrupted) sweep in
/// `dir/whole`.
fn whole_sweep(dir: &Path, draws: usize) -> (PathBuf, PathBuf) {
    let spec = write_spec(dir, &spec_text(draws, TWO));
    let whole = dir.join("whole");
    let o = ftauv(&["sweep", "--spec", spec.to_str().unwrap(), "--out", whole.to_str().unwrap(), "--threads", "2"]);
    assert!(o.status.success(), "{}", stderr(&o));
    (spec, whole)
}

#[test]
fn shards_merge_into_the_unsharded_sweep_byte_for_byte() {
    let dir = tempfile::tempdir().unwrap();
    let (spec, whole) = whole_sweep(dir.path(), 10);
    let s = spec.to_str().unwrap();
    let mut shard_dirs = vec![];
    // the shards one after another, as the Slurm script's array tasks would run them
    for k in [3, 1, 2] {
        let d = dir.path().join(format!("shard{k}"));
        let o = ftauv(&["sweep", "--spec", s, "--out", d.to_str().unwrap(), "--shard", &format!("{k}/3"), "--threads", "1"]);
        assert!(o.status.success(), "{}", stderr(&o));
        assert!(!d.join("aggregate.json").exists(), "a shard writes rows only");
        shard_dirs.push(d.to_str().unwrap().to_string());
    }
    // the same shards in memory, from the spec's text carried to another place (what a Python
    // worker does): the bytes of the shards' files, and merged, the unsharded sweep's
    let source = ftauv::studies::sweep::Source::read(&spec).unwrap();
    let carried: ftauv::studies::sweep::Source = serde_json::from_str(&serde_json::to_string(&source).unwrap()).unwrap();
    let sw = Sweep::from_source(&carried).unwrap();
    let never = std::sync::atomic::AtomicBool::new(false);
    let mut parts = vec![];
    for (k, d) in [3, 1, 2].into_iter().zip(&shard_dirs) {
        let shard = ftauv::studies::sweep::Shard { k, n: 3 };
        let (json, rows) = ftauv::studies::sweep::job::shard_rows(&sw, shard, Some(2), &never).unwrap().unwrap();
        assert_eq!(json.as_bytes(), std::fs::read(Path::new(d).join("sweep.json")).unwrap(), "shard {k}'s sweep.json");
        assert_eq!(rows, std::fs::read(Path::new(d).join("runs.csv")).unwrap(), "shard {k}'s rows");
        assert_eq!(ftauv::studies::sweep::job::check_shard(&sw, &json).unwrap(), shard);
        parts.push(ftauv::studies::sweep::job::Part { shard, runs: rows, digest: None });
    }
    let in_memory = dir.path().join("in-memory");
    ftauv::studies::sweep::job::merge(&sw, &in_memory, &parts, 2).unwrap();
    assert_same_files(&whole, &in_memory, "the unsharded sweep against the in-memory shards merged");
    let merged = dir.path().join("merged");
    let mut args = vec!["merge", "--spec", s, "--out", merged.to_str().unwrap()];
    args.extend(shard_dirs.iter().map(String::as_str));
    let o = ftauv(&args);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_same_files(&whole, &merged, "the unsharded against the merged sweep");
    ftauv::io::output::verify(&merged).unwrap();
    // a missing shard, a shard twice, a shard of another sweep: refused (exit 2)
    let o = ftauv(&["merge", "--spec", s, "--out", dir.path().join("m2").to_str().unwrap(), &shard_dirs[0], &shard_dirs[1]]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("missing"), "{}", stderr(&o));
    let o = ftauv(&[
        "merge",
        "--spec",
        s,
        "--out",
        dir.path().join("m3").to_str().unwrap(),
        &shard_dirs[0],
        &shard_dirs[0],
        &shard_dirs[1],
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("twice"), "{}", stderr(&o));
    let other = write_spec(&dir.path().join("whole"), &spec_text(10, TWO).replace("seed = 11", "seed = 12"));
    let m4 = dir.path().join("m4");
    let o = ftauv(&["merge", "--spec", other.to_str().unwrap(), "--out", m4.to_str().unwrap(), &shard_dirs[0]]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("not of this sweep"), "{}", stderr(&o));
}

fn wait_for_rows(path: &Path, rows: usize) {
    let t0 = std::time::Instant::now();
    while std::fs::read(path).map_or(0, |b| b.iter().filter(|&&c| c == b'\n').count()) < rows + 1 {
        assert!(t0.elapsed().as_secs() < 120, "the sweep wrote no rows");
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
}

#[test]
fn a_killed_or_interrupted_sweep_resumes_into_the_uninterrupted_one() {
    let dir = tempfile::tempdir().unwrap();
    let (spec, whole) = whole_sweep(dir.path(), 300);
    let s = spec.to_str().unwrap();
    for (signal, name) in [(9, "SIGKILL"), (2, "SIGINT")] {
        let out = dir.path().join(format!("cut-{name}"));
        let child = Command::new(env!("CARGO_BIN_EXE_ftauv"))
            .args(["sweep", "--spec", s, "--out", out.to_str().unwrap()])
            .stdout(Stdio::null())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap();
        wait_for_rows(&out.join("runs.csv"), 40);
        assert!(Command::new("kill").args([format!("-{signal}"), child.id().to_string()]).status().unwrap().success());
        let o = child.wait_with_output().unwrap();
        let kept = std::fs::read(out.join("runs.csv")).unwrap();
        let rows = kept.iter().filter(|&&c| c == b'\n').count() - 1;
        assert!(rows < 600, "{name}: the sweep finished before it was stopped");
        assert!(!out.join("manifest.json").exists(), "{name}: an interrupted sweep is not complete");
        assert!(!out.join("aggregate.json").exists());
        if signal == 2 {
            assert_eq!(o.status.code(), Some(130), "{}", stderr(&o));
            assert!(stderr(&o).contains("--resume"), "{}", stderr(&o));
            let f: serde_json::Value = serde_json::from_slice(&std::fs::read(out.join("failure.json")).unwrap()).unwrap();
            assert_eq!(f["status"], "interrupted");
            // after SIGINT the rows written are complete lines
            assert_eq!(kept.last(), Some(&b'\n'));
            // and what is left is what --resume continues from, and the failure, nothing else
            let left: Vec<String> = files(&out).into_iter().map(|f| f.0).collect();
            assert_eq!(left, ["failure.json", "runs.csv", "runs.digest", "sweep.json"]);
            let mut listed: Vec<String> = serde_json::from_value(f["details"]["left"].clone()).unwrap();
            listed.sort();
            assert_eq!(listed, ["runs.csv", "runs.digest", "sweep.json"]);
        }
        // a cut line at the end (what a kill in the middle of a write leaves) is dropped
        let mut f = std::fs::OpenOptions::new().append(true).open(out.join("runs.csv")).unwrap();
        std::io::Write::write_all(&mut f, b"123,45,ft-out").unwrap();
        let o = ftauv(&["sweep", "--spec", s, "--out", out.to_str().unwrap(), "--resume"]);
        assert!(o.status.success(), "{name}: {}", stderr(&o));
        assert!(stderr(&o).contains("kept from the interrupted sweep"), "{}", stderr(&o));
        assert_same_files(&whole, &out, &format!("{name}: the uninterrupted against the resumed sweep"));
    }
    // a file cut inside its header (a kill before the first row) resumes from the start
    let cut = dir.path().join("cut-header");
    std::fs::create_dir(&cut).unwrap();
    std::fs::write(cut.join("runs.csv"), b"draw,seed,sch").unwrap();
    let o = ftauv(&["sweep", "--spec", s, "--out", cut.to_str().unwrap(), "--resume"]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(std::fs::read(cut.join("runs.csv")).unwrap(), std::fs::read(whole.join("runs.csv")).unwrap());
    // resuming with another spec is refused
    let other = write_spec(&whole, &spec_text(300, TWO).replace("seed = 11", "seed = 5"));
    let o = ftauv(&["sweep", "--spec", other.to_str().unwrap(), "--out", whole.to_str().unwrap(), "--resume"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("different sweep"), "{}", stderr(&o));
    // and leaves the finished sweep as it was
    ftauv::io::output::verify(&whole).unwrap();
    assert!(!whole.join("failure.json").exists());
    // resuming a finished sweep runs nothing and writes the same result
    let before = files(&whole);
    let o = ftauv(&["sweep", "--spec", s, "--out", whole.to_str().unwrap(), "--resume"]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(stderr(&o).contains("nothing to run"), "{}", stderr(&o));
    assert_eq!(files(&whole), before);
}

#[test]
fn a_diverging_run_is_a_row_not_the_end_of_the_sweep() {
    let dir = tempfile::tempdir().unwrap();
    // 50 ms steps without effective limits diverge (tests/faces/cli.rs)
    let text = "name = \"div\"\nscenario = \"paper\"\nschemes = [\"ft-output\", \"backstepping\"]\ndraws = 3\nseed = 3\n[base]\nduration_s = 20.0\ndt_s = 0.05\nlimit_force_n = 1e9\nlimit_moment_nm = 1e9\n";
    let spec = write_spec(dir.path(), text);
    let out = dir.path().join("out");
    let o = ftauv(&["sweep", "--spec", spec.to_str().unwrap(), "--out", out.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    let runs = std::fs::read_to_string(out.join("runs.csv")).unwrap();
    assert_eq!(runs.lines().count(), 7);
    assert!(runs.lines().skip(1).all(|l| l.contains(",failed,") && l.contains("diverged")), "{runs}");
    let agg: serde_json::Value = serde_json::from_slice(&std::fs::read(out.join("aggregate.json")).unwrap()).unwrap();
    assert_eq!(agg["schemes"][0]["failed"], 3);
    assert_eq!(agg["schemes"][0]["settled"]["k"], 0);
}

#[test]
fn aggregates_match_a_direct_computation() {
    let dir = tempfile::tempdir().unwrap();
    let spec = write_spec(dir.path(), &spec_text(40, TWO));
    let out = dir.path().join("out");
    assert!(ftauv(&["sweep", "--spec", spec.to_str().unwrap(), "--out", out.to_str().unwrap()]).status.success());
    let mut rd = csv::Reader::from_path(out.join("runs.csv")).unwrap();
    let header: Vec<String> = rd.headers().unwrap().iter().map(String::from).collect();
    let rows: Vec<Vec<String>> = rd.records().map(|r| r.unwrap().iter().map(String::from).collect()).collect();
    let col = |name: &str| header.iter().position(|c| c == name).unwrap();
    let agg: serde_json::Value = serde_json::from_slice(&std::fs::read(out.join("aggregate.json")).unwrap()).unwrap();
    let value = |r: &Vec<String>, c: &str| r[col(c)].parse::<f64>().unwrap_or(f64::INFINITY);
    // type-7 percentiles, written out here independently
    let pct = |mut v: Vec<f64>, p: f64| {
        v.sort_by(|a, b| a.partial_cmp(b).unwrap());
        let h = (v.len() - 1) as f64 * p / 100.0;
        let (i, f) = (h.floor() as usize, h - h.floor());
        if i + 1 < v.len() { v[i] + f * (v[i + 1] - v[i]) } else { v[i] }
    };
    let (ft, bs): (Vec<&Vec<String>>, Vec<&Vec<String>>) =
        (rows.iter().filter(|r| r[2] == "ft-output").collect(), rows.iter().filter(|r| r[2] == "backstepping").collect());
    for (s, rs) in [(0, &ft), (1, &bs)] {
        let tails: Vec<f64> = rs.iter().map(|r| value(r, "tail20_mean.e_r")).collect();
        let m = agg["schemes"][s]["metrics"].as_array().unwrap();
        let entry = m.iter().find(|e| e[0] == "tail20_mean.e_r").unwrap();
        for (p, key) in [(5.0, "p5"), (50.0, "p50"), (95.0, "p95")] {
            let got = entry[1][key].as_f64().unwrap();
            let want = pct(tails.clone(), p);
            assert!((got - want).abs() <= 1e-15 * want.abs(), "scheme {s} {key}: {got} against {want}");
        }
        let settled = rs.iter().filter(|r| !r[col("settle_s.e_r<0.05")].is_empty()).count();
        assert_eq!(agg["schemes"][s]["settled"]["k"], settled);
    }
    // the claims: counted directly; the Wilson interval from its formula
    let holds = ft.iter().zip(&bs).filter(|(a, b)| value(a, "tail20_mean.e_r") < value(b, "tail20_mean.e_r")).count();
    let claim = &agg["claims"][1];
    assert_eq!(claim["holds"]["k"], holds);
    let (n, p, z) = (40.0, holds as f64 / 40.0, 1.959963984540054f64);
    let centre = (p + z * z / (2.0 * n)) / (1.0 + z * z / n);
    let half = z * (p * (1.0 - p) / n + z * z / (4.0 * n * n)).sqrt() / (1.0 + z * z / n);
    let iv = claim["holds"]["interval"].as_array().unwrap();
    assert!((iv[0].as_f64().unwrap() - (centre - half).max(0.0)).abs() < 1e-12);
    assert!((iv[1].as_f64().unwrap() - (centre + half).min(1.0)).abs() < 1e-12);
    // the paired tail difference: its mean directly, and the bootstrap interval around it
    let d: Vec<f64> = ft.iter().zip(&bs).map(|(a, b)| value(a, "tail20_mean.e_r") - value(b, "tail20_mean.e_r")).collect();
    let pair = agg["paired"].as_array().unwrap().iter().find(|p| p["metric"] == "tail20_mean.e_r").unwrap();
    let mean = d.iter().sum::<f64>() / d.len() as f64;
    assert!((pair["mean"]["value"].as_f64().unwrap() - mean).abs() <= 1e-15 * mean.abs().max(1e-300) * 40.0);
    let ci = pair["mean"]["interval"].as_array().unwrap();
    let (lo, hi) = (ci[0].as_f64().unwrap(), ci[1].as_f64().unwrap());
    assert!(lo <= mean && mean <= hi, "{lo} {mean} {hi}");
    // about mean +- 1.96 sd/sqrt(n): within a factor 1.5 either way at n = 40, B = 200
    let sd = (d.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (d.len() - 1) as f64).sqrt();
    let half = z * sd / (d.len() as f64).sqrt();
    assert!((hi - lo) > 2.0 * half / 1.5 && (hi - lo) < 2.0 * half * 1.5, "{lo} {hi} {half}");
    // the report states the claims
    let md = std::fs::read_to_string(out.join("report.md")).unwrap();
    assert!(md.contains("ft-output has a smaller tail error"), "{md}");
    for f in ["settle_ecdf.svg", "tail_error_box.png", "failure_driver.svg"] {
        assert!(std::fs::metadata(out.join(f)).unwrap().len() > 1000, "{f}");
    }
}

#[test]
fn bad_specs_are_refused_naming_the_field() {
    let dir = tempfile::tempdir().unwrap();
    let base = spec_text(5, TWO);
    for (from, to, field) in [
        ("draws = 5", "draws = 0", "draws"),
        ("seed = 11", "seed = -1", "seed"),
        (r#""ft-output", "backstepping""#, r#""ft-output", "nope""#, "schemes[1]"),
        (r#""ft-output", "backstepping""#, r#""ft-output", "ft-output""#, "schemes[1]"),
        ("relative = 0.05", "relative = 0.9", "parameters.relative"),
        ("relative = 0.05", "relative = 0.3", "parameters.relative"),
        ("W = 0.0", "mass = 0.1", "parameters.per_parameter.mass"),
        ("position_m = [0.5, 0.5, 0.5]", "position_m = [0.5, -1.0, 0.5]", "initial.position_m"),
        ("position_m = [0.5, 0.5, 0.5]", "position_m = [0.5, 0.5]", "initial.position_m"),
        ("scale = [0.0, 1.0]", "scale = [2.0, 1.0]", "disturbance.scale"),
        ("control = 1000.0", "control = \"often\"", "base.control"),
        ("control = 1000.0", "control = 333.0", "control period"),
        ("distribution = \"normal\"", "distribution = \"cauchy\"", "parameters.distribution"),
        ("[analysis]", "[analysis]\nclaims_baseline = \"pid\"", "analysis.claims_baseline"),
        ("[analysis]", "[sensors]\nseed = \"per-draw\"\n[analysis]", "sensors"),
        ("[analysis]", "[current]\nseed = \"per-draw\"\n[analysis]", "current"),
        ("[analysis]", "[analysis]\ncolour = 1", "colour"),
        ("scenario = \"paper\"", "scenario = \"nowhere.toml\"", "nowhere.toml"),
    ] {
        assert!(base.contains(from), "{from}");
        let spec = write_spec(dir.path(), &base.replace(from, to));
        let o = ftauv(&["sweep", "--spec", spec.to_str().unwrap(), "--out", dir.path().join("o").to_str().unwrap()]);
        let err = stderr(&o);
        assert_eq!(o.status.code(), Some(2), "{to}: {err}");
        assert!(err.contains(field), "{to}: `{field}` not named in: {err}");
        assert!(!err.contains("panicked"), "{err}");
    }
    let spec = write_spec(dir.path(), &base);
    for args in
        [vec!["--shard", "0/3"], vec!["--shard", "4/3"], vec!["--shard", "x"], vec!["--threads", "0"], vec!["--draw", "5"]]
    {
        let o2 = dir.path().join("o2");
        let mut a = vec!["sweep", "--spec", spec.to_str().unwrap(), "--out", o2.to_str().unwrap()];
        a.extend(args.iter());
        let o = ftauv(&a);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {}", stderr(&o));
    }
}

#[test]
fn the_slurm_script_runs_the_shards_and_merges_them_into_the_unsharded_sweep() {
    let dir = tempfile::tempdir().unwrap();
    let (spec, whole) = whole_sweep(dir.path(), 7);
    let s = spec.to_str().unwrap();
    let out = dir.path().join("cluster");
    let script = Path::new(env!("CARGO_MANIFEST_DIR")).join("scripts/slurm-sweep.sh");
    let run = |mode: &str, extra_path: Option<&Path>| {
        let mut c = Command::new("bash");
        c.args([script.to_str().unwrap(), mode, s, "3", out.to_str().unwrap()]).env("FTAUV", env!("CARGO_BIN_EXE_ftauv"));
        if let Some(p) = extra_path {
            c.env("PATH", format!("{}:{}", p.display(), std::env::var("PATH").unwrap()));
        }
        c.output().unwrap()
    };
    // the array tasks one after another, then the merge: what the cluster runs
    let o = run("local", None);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_same_files(&whole, &out.join("merged"), "the unsharded sweep against the script's merge");
    // submitting: an array of 3 tasks and a merge that waits for all of them (a stand-in sbatch
    // records what it is asked)
    let bin = dir.path().join("bin");
    std::fs::create_dir(&bin).unwrap();
    let log = dir.path().join("sbatch.log");
    std::fs::write(bin.join("sbatch"), format!("#!/bin/sh\necho \"$@\" >> {}\necho 4242\n", log.display())).unwrap();
    assert!(Command::new("chmod").args(["+x", bin.join("sbatch").to_str().unwrap()]).status().unwrap().success());
    let o = run("submit", Some(&bin));
    assert!(o.status.success(), "{}", stderr(&o));
    let calls = std::fs::read_to_string(&log).unwrap();
    let lines: Vec<&str> = calls.lines().collect();
    assert_eq!(lines.len(), 2, "{calls}");
    assert!(lines[0].contains("--array=1-3") && lines[0].contains(" task "), "{calls}");
    assert!(lines[1].contains("--dependency=afterok:4242") && lines[1].contains(" merge "), "{calls}");
    // a task outside Slurm, and a bad N, are refused
    assert_eq!(run("task", None).status.code(), Some(2));
    let o = Command::new("bash").args([script.to_str().unwrap(), "local", s, "x", out.to_str().unwrap()]).output().unwrap();
    assert_eq!(o.status.code(), Some(2));
}

#[test]
fn logs_when_asked_for_and_the_same_rows() {
    let dir = tempfile::tempdir().unwrap();
    let spec = write_spec(dir.path(), &spec_text(6, TWO));
    let s = spec.to_str().unwrap();
    let (plain, logged) = (dir.path().join("plain"), dir.path().join("logged"));
    assert!(ftauv(&["sweep", "--spec", s, "--out", plain.to_str().unwrap()]).status.success());
    let o = ftauv(&["sweep", "--spec", s, "--out", logged.to_str().unwrap(), "--log-draws", "1,4"]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(std::fs::read(plain.join("runs.csv")).unwrap(), std::fs::read(logged.join("runs.csv")).unwrap());
    for d in [1, 4] {
        for scheme in ["ft-output", "backstepping"] {
            let sub = logged.join(format!("logs/draw-{d}/{scheme}"));
            let csv = std::fs::read_to_string(sub.join("timeseries.csv")).unwrap();
            assert!(csv.lines().count() > 100, "{}", sub.display());
            assert!(sub.join("summary.json").exists() && sub.join("scenario.toml").exists());
        }
    }
    assert!(!logged.join("logs/draw-0").exists());
    // the logs are listed in the manifest; a draw outside the sweep or the shard is refused
    let files: Vec<String> = ftauv::io::output::verify(&logged).unwrap().into_iter().map(|f| f.path).collect();
    assert!(files.contains(&"logs/draw-4/ft-output/timeseries.csv".to_string()), "{files:?}");
    let o = ftauv(&["sweep", "--spec", s, "--out", dir.path().join("x").to_str().unwrap(), "--log-draws", "6"]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    let o = ftauv(&["sweep", "--spec", s, "--out", dir.path().join("y").to_str().unwrap(), "--shard", "1/2", "--log-draws", "1"]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("not in shard 1/2"), "{}", stderr(&o));
}

/// Runs `ftauv sweep` on `text` (in `dir`) and returns runs.csv's header and rows.
fn sweep_rows(dir: &Path, text: &str) -> (Vec<String>, Vec<Vec<String>>) {
    let spec = write_spec(dir, text);
    let out = dir.join("out");
    let o = ftauv(&["sweep", "--spec", spec.to_str().unwrap(), "--out", out.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    let mut rd = csv::Reader::from_path(out.join("runs.csv")).unwrap();
    let header = rd.headers().unwrap().iter().map(String::from).collect();
    (header, rd.records().map(|r| r.unwrap().iter().map(String::from).collect()).collect())
}

#[test]
fn sensor_noise_draws_and_their_re_runs() {
    // each draw's own noise stream and scale on the realistic sensors
    let dir = tempfile::tempdir().unwrap();
    let text = "name = \"noise\"\nscenario = \"paper-realistic\"\nschemes = [\"ft-output\", \"pid\"]\ndraws = 3\nseed = 4\n[base]\nduration_s = 8.0\n[sensors]\nseed = \"per-draw\"\nscale = [0.5, 2.0]\n";
    let (h, rows) = sweep_rows(dir.path(), text);
    let col = |n: &str| h.iter().position(|c| c == n).unwrap();
    let (seed, scale, tail) = (col("sensor_seed"), col("sensor_scale"), col("tail20_mean.e_r"));
    assert_eq!(rows.len(), 6);
    for pair in rows.chunks(2) {
        assert_eq!(pair[0][seed], pair[1][seed], "both schemes see the same noise stream");
        assert_eq!(pair[0][scale], pair[1][scale]);
        assert!(pair.iter().all(|r| r[col("status")] == "ok"));
    }
    assert!(rows[0][seed] != rows[2][seed] && rows[2][seed] != rows[4][seed], "each draw its own stream");
    let s: f64 = rows[2][scale].parse().unwrap();
    assert!((0.5..=2.0).contains(&s));
    // the draw re-runs to its row with the noisy sensors too (no shared desired motion there)
    let spec = dir.path().join("spec.toml");
    let o = ftauv(&["sweep", "--spec", spec.to_str().unwrap(), "--draw", "1"]);
    let toml = dir.path().join("d1.toml");
    std::fs::write(&toml, &o.stdout).unwrap();
    let run = dir.path().join("run1");
    let o = ftauv(&["run", "--scenario", toml.to_str().unwrap(), "--scheme", "pid", "--out", run.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    let summary: serde_json::Value = serde_json::from_slice(&std::fs::read(run.join("summary.json")).unwrap()).unwrap();
    assert_eq!(rows[3][tail].parse::<f64>().unwrap(), summary["tail20_mean"]["e_r"].as_f64().unwrap());
}

#[cfg(feature = "mujoco")]
#[test]
fn current_draws_on_thrusters() {
    let dir = tempfile::tempdir().unwrap();
    let model = Path::new(env!("CARGO_MANIFEST_DIR")).join("models/kambara-thrusters.xml");
    let text = format!(
        "name = \"water\"\nscenario = \"paper-thrusters-current\"\nschemes = [\"ft-output\"]\nmodel = \"{}\"\ndraws = 3\nseed = 9\n[base]\nduration_s = 5.0\n[current]\nseed = \"per-draw\"\nspeed_scale = [0.5, 1.5]\nset_deg = [0.0, 360.0]\n",
        model.display()
    );
    let (h, rows) = sweep_rows(dir.path(), &text);
    let col = |n: &str| h.iter().position(|c| c == n).unwrap();
    let base = Scenario::paper_thrusters_current().current.unwrap().speed_mps;
    for r in &rows {
        assert_eq!(r[col("status")], "ok", "{r:?}");
        let v: f64 = r[col("current_speed_mps")].parse().unwrap();
        assert!(v >= 0.5 * base && v <= 1.5 * base, "{v}");
        let set: f64 = r[col("current_set_deg")].parse().unwrap();
        assert!((0.0..360.0).contains(&set));
        // the thrusters' metrics are columns
        assert!(!r[col("thrusters.energy_j")].is_empty());
    }
    assert_ne!(rows[0][col("current_seed")], rows[1][col("current_seed")]);
}

/// `dir/runs.csv` with its line `k` (0 is the header) changed by `f`, or cut to `keep` lines.
fn edit_rows(dir: &Path, keep: usize, f: impl Fn(usize, &[String], Vec<String>) -> Vec<String>) {
    let text = std::fs::read_to_string(dir.join("runs.csv")).unwrap();
    let mut lines: Vec<String> = text.lines().map(str::to_string).collect();
    let header: Vec<String> = lines[0].split(',').map(str::to_string).collect();
    lines.truncate(keep);
    for (k, l) in lines.iter_mut().enumerate().skip(1) {
        let cells: Vec<String> = l.split(',').map(str::to_string).collect();
        *l = f(k, &header, cells).join(",");
    }
    std::fs::write(dir.join("runs.csv"), lines.join("\n") + "\n").unwrap();
}

/// Recompute `runs.digest` (and the manifest, if any) for the edited `runs.csv` of `dir`: what
/// someone who forges a sweep would do.
fn forge(dir: &Path) {
    use sha2::Digest;
    let json = std::fs::read(dir.join("sweep.json")).unwrap();
    let runs = std::fs::read(dir.join("runs.csv")).unwrap();
    let mut lines = runs.split_inclusive(|&b| b == b'\n');
    let header = lines.next().unwrap();
    let mut h: [u8; 32] = sha2::Sha256::new()
        .chain_update(b"ftauv runs.csv chain v1\0")
        .chain_update(&json)
        .chain_update(header)
        .finalize()
        .into();
    let hex = |h: &[u8; 32]| h.iter().map(|b| format!("{b:02x}")).collect::<String>();
    let mut out = format!("0 {}\n", hex(&h));
    for (i, l) in lines.enumerate() {
        h = sha2::Sha256::new().chain_update(h).chain_update(l).finalize().into();
        out += &format!("{} {}\n", i + 1, hex(&h));
    }
    std::fs::write(dir.join("runs.digest"), out).unwrap();
    let m = dir.join("manifest.json");
    if m.exists() {
        let mut v: serde_json::Value = serde_json::from_slice(&std::fs::read(&m).unwrap()).unwrap();
        for f in v["files"].as_array_mut().unwrap() {
            let b = std::fs::read(dir.join(f["path"].as_str().unwrap())).unwrap();
            f["bytes"] = b.len().into();
            f["sha256"] = ftauv::io::provenance::sha256_hex(&b).into();
        }
        std::fs::write(&m, serde_json::to_vec_pretty(&v).unwrap()).unwrap();
    }
}

fn copy_dir(from: &Path, to: &Path) {
    std::fs::create_dir_all(to).unwrap();
    for e in std::fs::read_dir(from).unwrap() {
        let p = e.unwrap().path();
        if p.is_file() && p.file_name().unwrap() != ".ftauv.lock" {
            std::fs::copy(&p, to.join(p.file_name().unwrap())).unwrap();
        }
    }
}

#[test]
fn resume_keeps_only_rows_it_can_show_this_sweep_wrote() {
    let dir = tempfile::tempdir().unwrap();
    let (spec, whole) = whole_sweep(dir.path(), 20);
    let s = spec.to_str().unwrap();
    let elsewhere = dir.path().join("elsewhere");
    std::fs::create_dir(&elsewhere).unwrap();
    let other_spec = write_spec(&elsewhere, &spec_text(20, TWO).replace("seed = 11", "seed = 12"));
    let other = dir.path().join("other");
    let o = ftauv(&["sweep", "--spec", other_spec.to_str().unwrap(), "--out", other.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    let col = |h: &[String], name: &str| h.iter().position(|c| c == name).unwrap();
    // an interrupted sweep: the first 15 rows of the whole one, without its manifest
    let cut = |name: &str| {
        let d = dir.path().join(name);
        copy_dir(&whole, &d);
        for f in ["manifest.json", "aggregate.json", "report.md"] {
            let _ = std::fs::remove_file(d.join(f));
        }
        edit_rows(&d, 16, |_, _, c| c);
        d
    };
    let resume = |d: &Path, extra: &[&str]| {
        let mut a = vec!["sweep", "--spec", s, "--out", d.to_str().unwrap(), "--resume"];
        a.extend(extra);
        ftauv(&a)
    };
    let refused = |d: &Path, needle: &str| {
        let before = files(d);
        let o = resume(d, &[]);
        assert_eq!(o.status.code(), Some(2), "{needle}: {}", stderr(&o));
        assert!(stderr(&o).contains(needle), "`{needle}` not in {}", stderr(&o));
        assert_eq!(files(d), before, "a refused resume changes nothing");
    };
    // the untouched interrupted sweep resumes into the whole one, a sample of its rows re-run
    let ok = cut("ok");
    let o = resume(&ok, &["--recheck", "3"]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(stderr(&o).contains("15 rows verified") && stderr(&o).contains("3 of them run again and equal"), "{}", stderr(&o));
    assert_same_files(&whole, &ok, "the resumed sweep");
    // rows of another master seed under this sweep's sweep.json
    let d = cut("foreign");
    std::fs::copy(other.join("runs.csv"), d.join("runs.csv")).unwrap();
    refused(&d, "row 1 (draw 0, ft-output): seed is `");
    // sweep.json deleted
    let d = cut("no-json");
    std::fs::remove_file(d.join("sweep.json")).unwrap();
    refused(&d, "has rows but no sweep.json beside it");
    // runs.digest deleted
    let d = cut("no-digest");
    std::fs::remove_file(d.join("runs.digest")).unwrap();
    refused(&d, "there is no runs.digest to show that this sweep wrote them");
    // a metric edited, a NaN, a status flipped, a drawn value edited, two rows swapped
    let d = cut("metric");
    edit_rows(&d, 16, |k, h, mut c| {
        if k == 5 {
            let i = col(h, "tail20_mean.e_r");
            c[i] = format!("{:?}", c[i].parse::<f64>().unwrap() * 1.01);
        }
        c
    });
    refused(&d, "row 5 (draw 2, ft-output): its bytes are not the ones this sweep wrote");
    let d = cut("nan");
    edit_rows(&d, 16, |k, h, mut c| {
        if k == 3 {
            c[col(h, "tail20_mean.e_r")] = "NaN".into();
        }
        c
    });
    refused(&d, "row 3 (draw 1, ft-output): tail20_mean.e_r = `NaN` is not a value ftauv writes");
    let d = cut("status");
    edit_rows(&d, 16, |k, h, mut c| {
        if k == 4 {
            c[col(h, "status")] = "failed".into();
        }
        c
    });
    refused(&d, "row 4 (draw 1, backstepping): its status is `failed` but it has no failure text");
    let d = cut("drawn");
    edit_rows(&d, 16, |k, h, mut c| {
        if k == 7 {
            c[col(h, "d_m11")] = "0.5".into();
        }
        c
    });
    refused(&d, "row 7 (draw 3, ft-output): d_m11 is `0.5`, but this spec's draw 3");
    let d = cut("swapped");
    let text = std::fs::read_to_string(d.join("runs.csv")).unwrap();
    let mut lines: Vec<&str> = text.lines().collect();
    lines.swap(3, 5);
    std::fs::write(d.join("runs.csv"), lines.join("\n") + "\n").unwrap();
    refused(&d, "row 3 (draw 1, ft-output): draw is `2`");
    // an edit whose author recomputed the chain: caught by the rows run again
    let d = cut("forged");
    edit_rows(&d, 16, |_, h, mut c| {
        let i = col(h, "tail20_mean.e_r");
        c[i] = format!("{:?}", c[i].parse::<f64>().unwrap() * 0.5);
        c
    });
    forge(&d);
    let o = resume(&d, &["--recheck", "1"]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("run again, it gives another row: tail20_mean.e_r is `"), "{}", stderr(&o));
    // rows written but killed before their digests: not kept, they run again
    let d = cut("undigested");
    let digest = std::fs::read_to_string(d.join("runs.digest")).unwrap();
    std::fs::write(d.join("runs.digest"), digest.lines().take(11).collect::<Vec<_>>().join("\n") + "\n").unwrap();
    let o = resume(&d, &[]);
    assert!(o.status.success() && stderr(&o).contains("10 rows verified"), "{}", stderr(&o));
    assert_same_files(&whole, &d, "resumed from the digested rows");
    // a finished sweep edited after it was written, and another command's result
    let d = dir.path().join("finished");
    copy_dir(&whole, &d);
    edit_rows(&d, 41, |k, h, mut c| {
        if k == 2 {
            c[col(h, "final_e_eta")] = "0.5".into();
        }
        c
    });
    refused(&d, "holds this sweep, finished, but");
    let run = dir.path().join("a-run");
    assert!(ftauv(&["run", "--duration", "1", "--out", run.to_str().unwrap()]).status.success());
    refused(&run, "holds another command's complete result");
    ftauv::io::output::verify(&run).unwrap();
    // a runs.csv that is a device (it would never end) or a FIFO: refused at once
    let d = cut("device");
    std::fs::remove_file(d.join("runs.csv")).unwrap();
    std::os::unix::fs::symlink("/dev/zero", d.join("runs.csv")).unwrap();
    refused(&d, "runs.csv is not a regular file");
    // nothing there: said so, and the sweep runs from its first row
    let fresh = dir.path().join("fresh");
    let o = resume(&fresh, &[]);
    assert!(o.status.success() && stderr(&o).contains("nothing to resume"), "{}", stderr(&o));
    assert_same_files(&whole, &fresh, "a resume of nothing");
}

#[test]
fn merge_refuses_edited_forged_and_cut_shards() {
    let dir = tempfile::tempdir().unwrap();
    let (spec, whole) = whole_sweep(dir.path(), 12);
    let s = spec.to_str().unwrap();
    let mut shards = vec![];
    for k in 1..=2 {
        let d = dir.path().join(format!("shard{k}"));
        let o = ftauv(&["sweep", "--spec", s, "--out", d.to_str().unwrap(), "--shard", &format!("{k}/2")]);
        assert!(o.status.success(), "{}", stderr(&o));
        shards.push(d);
    }
    let merge = |first: &Path, extra: &[&str]| {
        let out = dir.path().join("merged");
        let mut a = vec!["merge", "--spec", s, "--out", out.to_str().unwrap()];
        a.extend(extra);
        a.extend([first.to_str().unwrap(), shards[1].to_str().unwrap()]);
        (ftauv(&a), out)
    };
    let (o, out) = merge(&shards[0], &[]);
    assert!(o.status.success() && String::from_utf8_lossy(&o.stdout).contains("4 rows run again and equal"), "{}", stderr(&o));
    assert_same_files(&whole, &out, "merged");
    let col = |h: &[String], name: &str| h.iter().position(|c| c == name).unwrap();
    let halve = |_: usize, h: &[String], mut c: Vec<String>| {
        let i = col(h, "tail20_mean.e_r");
        c[i] = format!("{:?}", c[i].parse::<f64>().unwrap() * 0.5);
        c
    };
    // edited, the manifest re-hashed but not the chain
    let d = dir.path().join("edited");
    copy_dir(&shards[0], &d);
    edit_rows(&d, 13, |k, h, c| if k == 4 { halve(k, h, c) } else { c });
    let digest = std::fs::read(d.join("runs.digest")).unwrap();
    forge(&d);
    std::fs::write(d.join("runs.digest"), &digest).unwrap();
    forge_manifest_only(&d);
    let (o, _) = merge(&d, &[]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("shard 1/2: runs.csv: row 4 (draw 2, backstepping): its bytes are not the ones"), "{}", stderr(&o));
    // forged throughout (chain and manifest recomputed): the rows run again catch it
    let d = dir.path().join("forged");
    copy_dir(&shards[0], &d);
    edit_rows(&d, 13, halve);
    forge(&d);
    let (o, _) = merge(&d, &["--recheck", "1"]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("run again, it gives another row"), "{}", stderr(&o));
    // with the re-runs switched off a forged shard is trusted: documented, and so tested
    let (o, _) = merge(&d, &["--recheck", "0"]);
    assert!(o.status.success(), "{}", stderr(&o));
    // cut short (rows and digests, re-hashed)
    let d = dir.path().join("cut");
    copy_dir(&shards[0], &d);
    edit_rows(&d, 9, |_, _, c| c);
    forge(&d);
    let (o, _) = merge(&d, &[]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("has 8 of its 12 rows"), "{}", stderr(&o));
    // a shard whose sweep.json names a split into 10^18 parts (nothing is allocated for them)
    let d = dir.path().join("huge");
    copy_dir(&shards[0], &d);
    let mut j: serde_json::Value = serde_json::from_slice(&std::fs::read(d.join("sweep.json")).unwrap()).unwrap();
    j["shard"]["n"] = 1_000_000_000_000_000_000u64.into();
    std::fs::write(d.join("sweep.json"), serde_json::to_string_pretty(&j).unwrap() + "\n").unwrap();
    forge_manifest_only(&d);
    let (o, _) = merge(&d, &[]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("a sweep is split into at most 100000 parts"), "{}", stderr(&o));
    // a manifest that lists a path outside the shard (a device that never ends)
    let d = dir.path().join("escape");
    copy_dir(&shards[0], &d);
    let m = d.join("manifest.json");
    let mut v: serde_json::Value = serde_json::from_slice(&std::fs::read(&m).unwrap()).unwrap();
    v["files"].as_array_mut().unwrap().push(serde_json::json!({"path": "/dev/zero", "bytes": 1, "sha256": "00"}));
    std::fs::write(&m, serde_json::to_vec_pretty(&v).unwrap()).unwrap();
    let (o, _) = merge(&d, &[]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("which is not a path inside the directory"), "{}", stderr(&o));
    // the output directory may not be a shard
    let o = ftauv(&["merge", "--spec", s, "--out", shards[0].to_str().unwrap(), shards[0].to_str().unwrap(), shards[1].to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("the merge would clear its own input"), "{}", stderr(&o));
    ftauv::io::output::verify(&shards[0]).unwrap();
}

/// Recompute only `manifest.json` of `dir` for its files as they are.
fn forge_manifest_only(dir: &Path) {
    let m = dir.join("manifest.json");
    let mut v: serde_json::Value = serde_json::from_slice(&std::fs::read(&m).unwrap()).unwrap();
    for f in v["files"].as_array_mut().unwrap() {
        let b = std::fs::read(dir.join(f["path"].as_str().unwrap())).unwrap();
        f["bytes"] = b.len().into();
        f["sha256"] = ftauv::io::provenance::sha256_hex(&b).into();
    }
    std::fs::write(&m, serde_json::to_vec_pretty(&v).unwrap()).unwrap();
}

/// Every file under `dir` (relative path, bytes), hidden files and the manifest aside; the
/// command line a log's summary.json records (which differs between a run and its resume) left out.
fn tree(dir: &Path) -> Vec<(String, Vec<u8>)> {
    fn walk(root: &Path, d: &Path, out: &mut Vec<(String, Vec<u8>)>) {
        for e in std::fs::read_dir(d).unwrap() {
            let p = e.unwrap().path();
            let name = p.file_name().unwrap().to_string_lossy().into_owned();
            if name.starts_with('.') || name == "manifest.json" {
                continue;
            }
            if p.is_dir() {
                walk(root, &p, out);
            } else {
                let mut bytes = std::fs::read(&p).unwrap();
                if name == "summary.json" {
                    let text = String::from_utf8(bytes).unwrap();
                    bytes = text.lines().filter(|l| !l.trim_start().starts_with("\"command\":")).collect::<Vec<_>>().join("\n").into();
                }
                out.push((p.strip_prefix(root).unwrap().to_string_lossy().into_owned(), bytes));
            }
        }
    }
    let mut v = vec![];
    walk(dir, dir, &mut v);
    v.sort();
    v
}

/// A resume with `--log-draws` runs the kept rows of the logged draws again for their logs (and
/// they must give the kept rows): the resumed directory equals the uninterrupted one, logs
/// included; a kept row of a logged draw that its re-run contradicts is refused.
#[test]
fn a_resume_writes_the_logs_of_kept_draws_again_and_checks_their_rows() {
    let dir = tempfile::tempdir().unwrap();
    let spec = write_spec(dir.path(), &spec_text(8, TWO));
    let s = spec.to_str().unwrap();
    let whole = dir.path().join("whole");
    assert!(ftauv(&["sweep", "--spec", s, "--out", whole.to_str().unwrap(), "--log-draws", "1,6"]).status.success());
    let cut = |name: &str| {
        let d = dir.path().join(name);
        copy_dir(&whole, &d);
        for f in ["manifest.json", "aggregate.json", "report.md"] {
            let _ = std::fs::remove_file(d.join(f));
        }
        edit_rows(&d, 9, |_, _, c| c);
        d
    };
    let d = cut("resumed");
    let o = ftauv(&["sweep", "--spec", s, "--out", d.to_str().unwrap(), "--resume", "--log-draws", "1,6"]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(tree(&whole) == tree(&d), "the resumed sweep with its logs differs from the uninterrupted one");
    ftauv::io::output::verify(&d).unwrap();
    // draw 1's kept row edited and the chain forged, no random re-run: the log's re-run catches it
    let d = cut("forged");
    edit_rows(&d, 9, |k, h, mut c| {
        if k == 3 {
            let i = h.iter().position(|x| x == "final_e_eta").unwrap();
            c[i] = "0.25".into();
        }
        c
    });
    forge(&d);
    let o = ftauv(&["sweep", "--spec", s, "--out", d.to_str().unwrap(), "--resume", "--recheck", "0", "--log-draws", "1,6"]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("row 3 (draw 1, ft-output) kept from the interrupted sweep differs from its re-run"), "{}", stderr(&o));
}

/// A two-draw `ft-output` sweep spec of the BlueROV2's scenario (which names its vehicle and
/// model) in `d`, with `extra` lines: its path.
fn bluerov2_spec(d: &std::path::Path, extra: &str) -> std::path::PathBuf {
    let scenario = std::fs::canonicalize("scenarios/bluerov2-heavy.toml").unwrap();
    let head = format!("name = \"b2\"\nscenario = \"{}\"\nschemes = [\"ft-output\"]\ndraws = 2\nseed = 1\n", scenario.display());
    write_spec(d, &(head + extra))
}

/// A sweep of a scenario that names its vehicle flies that vehicle (the BlueROV2's 50 N limit
/// binds), and its identity holds the vehicle file's hash, not its path.
#[test]
fn a_sweep_flies_the_vehicle_its_scenario_names() {
    let d = tempfile::tempdir().unwrap();
    let spec = bluerov2_spec(d.path(), "[base]\nduration_s = 3.0\n");
    let out = d.path().join("out");
    let o = ftauv(&["sweep", "--spec", spec.to_str().unwrap(), "--out", out.to_str().unwrap()]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let mut rows = csv::Reader::from_path(out.join("runs.csv")).unwrap();
    let col = rows.headers().unwrap().iter().position(|h| h == "peak_applied.force_N").unwrap();
    for r in rows.records() {
        let f: f64 = r.unwrap()[col].parse().unwrap();
        assert!(f <= 50.0 + 1e-9, "peak applied force {f} N: not the BlueROV2's 50 N limit");
    }
    let json = std::fs::read_to_string(out.join("sweep.json")).unwrap();
    assert!(json.contains("vehicle_sha256"), "{json}");
    assert!(!json.contains("vehicles/bluerov2-heavy.toml"), "the identity names a path");
}

/// A sweep spec whose `model` is not the model its scenario names is refused, naming both and
/// the spec's field (not a command-line option).
#[test]
fn a_sweep_spec_whose_model_disagrees_with_its_scenario_names_both() {
    let d = tempfile::tempdir().unwrap();
    let kambara = std::fs::canonicalize("models/kambara.xml").unwrap();
    let spec = bluerov2_spec(d.path(), &format!("plant = \"mujoco\"\nmodel = \"{}\"\n", kambara.display()));
    let out = d.path().join("out");
    let o = ftauv(&["sweep", "--spec", spec.to_str().unwrap(), "--out", out.to_str().unwrap()]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(err.contains("its `model`") && err.contains("kambara.xml") && err.contains("bluerov2-heavy.xml"), "{err}");
    assert!(!err.contains("--model"), "the spec's field, not an option: {err}");
}
