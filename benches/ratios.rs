//! Whole runs as ratios to the plain C plant-only reference (the targets of the performance
//! page and of issue 27): each case is one whole `ftauv run` process of the 100 s `paper`
//! scenario at 1 ms (1e5 plant steps, 1000 N, `--decimation 100`), timed beside
//! `benches/c_reference/fossen_rk4.c` for the same 1e5 steps (compiled here with `gcc -O2`),
//! the two alternated pair by pair; the ratio of each pair, and its median over the pairs, is
//! what is reported, because the machines' speed drifts 2-4x between days (and within an hour),
//! while a ratio measured in one sitting does not.
//!
//! The sweep cases time whole `ftauv sweep` processes of one scheme over `FTAUV_RATIO_DRAWS`
//! draws (default 40) of the default sweep's distributions (`sweeps/paper-robustness.toml`: 3 %
//! parameters, the initial offsets, the disturbance's scale and phase) on 2 threads, and report
//! the cost of one run per core, `wall x 2 / draws`, over the C reference's 1e5 steps (the first
//! target of issue 27). The sweep's fixed cost (its aggregate, bootstrap and report) is in the
//! wall time; more draws amortise it.
//!
//! `cargo bench --bench ratios` (`FTAUV_RATIO_PAIRS`, default 5) prints the table, with runs a
//! minute on this machine beside each ratio, and writes it to `target/ratios.json` with what
//! produced it.

use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::Instant;

/// One case: a name and the `ftauv run` arguments beyond the common ones.
const CASES: [(&str, &[&str]); 7] = [
    ("ft-output, 1 kHz, explicit (chatters)", &["--scheme", "ft-output", "--control-rate", "1000", "--discretization", "explicit"]),
    ("ft-output, 1 kHz, implicit (the default law)", &["--scheme", "ft-output", "--control-rate", "1000", "--discretization", "implicit"]),
    ("ft-output, continuous", &["--scheme", "ft-output"]),
    ("ft-state, 1 kHz, implicit", &["--scheme", "ft-state", "--control-rate", "1000", "--discretization", "implicit"]),
    ("backstepping, 1 kHz", &["--scheme", "backstepping", "--control-rate", "1000"]),
    ("pid, 1 kHz", &["--scheme", "pid", "--control-rate", "1000"]),
    ("backstepping, continuous", &["--scheme", "backstepping"]),
];

/// A sweep case: a name, the scheme, and the spec's `control` and `discretization` lines.
const SWEEPS: [(&str, &str, &str); 7] = [
    ("sweep: ft-output, 1 kHz, explicit (lanes)", "ft-output", "control = 1000.0\ndiscretization = \"explicit\""),
    ("sweep: ft-output, 1 kHz, implicit", "ft-output", "control = 1000.0\ndiscretization = \"implicit\""),
    ("sweep: ft-output, continuous", "ft-output", "control = \"continuous\""),
    ("sweep: ft-state, 1 kHz, implicit", "ft-state", "control = 1000.0\ndiscretization = \"implicit\""),
    ("sweep: backstepping, 1 kHz", "backstepping", "control = 1000.0"),
    ("sweep: pid, 1 kHz", "pid", "control = 1000.0"),
    ("sweep: backstepping, continuous", "backstepping", "control = \"continuous\""),
];

/// Worker threads of the sweep cases (the machines this is measured on have 2 cores).
const SWEEP_THREADS: usize = 2;

/// The plant steps of each run: 100 s at 1 ms.
const STEPS: u64 = 100_000;

fn c_reference(dir: &Path) -> PathBuf {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("benches/c_reference/fossen_rk4.c");
    let exe = dir.join("fossen_rk4");
    let o = Command::new("gcc").args(["-O2", "-o"]).arg(&exe).arg(&src).arg("-lm").output().expect("gcc runs");
    assert!(o.status.success(), "gcc: {}", String::from_utf8_lossy(&o.stderr));
    exe
}

/// Seconds of `STEPS` steps of the C reference (its own timing of the loop, one repetition).
fn c_seconds(exe: &Path) -> f64 {
    let o = Command::new(exe).args([STEPS.to_string(), "1".into()]).output().expect("the C reference runs");
    let text = String::from_utf8_lossy(&o.stdout);
    let ns: f64 = text
        .split("step of (24)-(25): ")
        .nth(1)
        .and_then(|s| s.split(" ns").next())
        .and_then(|s| s.trim().parse().ok())
        .unwrap_or_else(|| panic!("the C reference printed {text:?}"));
    ns * 1e-9 * STEPS as f64
}

/// Seconds of one whole `ftauv run` process of the case.
fn ftauv_seconds(args: &[&str], out: &Path) -> f64 {
    let t0 = Instant::now();
    let o = Command::new(env!("CARGO_BIN_EXE_ftauv"))
        .arg("run")
        .args(args)
        .args(["--limit-force", "1000", "--decimation", "100", "--duration", "100", "--dt", "0.001", "--out"])
        .arg(out)
        .output()
        .expect("ftauv runs");
    let s = t0.elapsed().as_secs_f64();
    assert!(o.status.success(), "ftauv run {args:?}: {}", String::from_utf8_lossy(&o.stderr));
    s
}

/// The spec of a sweep case: the default sweep's distributions, one scheme, `draws` draws.
fn sweep_spec(scheme: &str, control: &str, draws: usize) -> String {
    format!(
        "name = \"ratios\"\nscenario = \"paper\"\nschemes = [\"{scheme}\"]\nplant = \"analytic\"\ndraws = {draws}\nseed = 1\n\n\
         [base]\nduration_s = 100.0\n{control}\nlimit_force_n = 1000.0\n\n\
         [parameters]\ndistribution = \"uniform\"\nrelative = 0.03\n\n\
         [initial]\nposition_m = [0.5, 0.5, 0.5]\nattitude_deg = [10.0, 10.0, 20.0]\nvelocity_mps = [0.1, 0.1, 0.1]\nangular_velocity_radps = [0.05, 0.05, 0.05]\n\n\
         [disturbance]\nscale = [0.0, 1.0]\nphase_s = [0.0, 6.283185307179586]\n"
    )
}

/// Seconds of one whole `ftauv sweep` process of `spec` on `SWEEP_THREADS` threads.
fn sweep_seconds(spec: &Path, out: &Path) -> f64 {
    let _ = std::fs::remove_dir_all(out);
    let t0 = Instant::now();
    let o = Command::new(env!("CARGO_BIN_EXE_ftauv"))
        .args(["sweep", "--threads", &SWEEP_THREADS.to_string(), "--spec"])
        .arg(spec)
        .arg("--out")
        .arg(out)
        .output()
        .expect("ftauv runs");
    let s = t0.elapsed().as_secs_f64();
    assert!(o.status.success(), "ftauv sweep {}: {}", spec.display(), String::from_utf8_lossy(&o.stderr));
    s
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    let n = v.len();
    if n % 2 == 1 { v[n / 2] } else { 0.5 * (v[n / 2 - 1] + v[n / 2]) }
}

fn cpu() -> String {
    std::fs::read_to_string("/proc/cpuinfo")
        .ok()
        .and_then(|s| s.lines().find(|l| l.starts_with("model name")).map(|l| l.split(':').nth(1).unwrap_or("").trim().to_string()))
        .unwrap_or_else(|| "unknown".into())
}

fn main() {
    // `cargo bench` passes `--bench`; a filter argument picks cases by substring
    let filter: Vec<String> = std::env::args().skip(1).filter(|a| !a.starts_with("--")).collect();
    let pairs: usize = std::env::var("FTAUV_RATIO_PAIRS").ok().and_then(|s| s.parse().ok()).unwrap_or(5).max(1);
    let draws: usize = std::env::var("FTAUV_RATIO_DRAWS").ok().and_then(|s| s.parse().ok()).unwrap_or(40).max(1);
    let tmp = std::env::temp_dir().join(format!("ftauv-ratios-{}", std::process::id()));
    std::fs::create_dir_all(&tmp).unwrap();
    let exe = c_reference(&tmp);
    println!(
        "whole `ftauv run`, or one run per core of a {draws}-draw `ftauv sweep` on {SWEEP_THREADS} threads, / C plant-only reference, same 1e5 steps, median of {pairs} alternated pairs ({})",
        cpu()
    );
    println!("{:<46} {:>8} {:>17} {:>10} {:>10}", "case", "ratio", "range", "run (ms)", "runs/min/core");
    let picked = |n: &str| filter.is_empty() || filter.iter().any(|f| n.contains(f.as_str()));
    let mut rows = vec![];
    // each case: its name, what it ran, and one measurement: the seconds of one run (for a
    // sweep, of one run per core: the process's wall time x threads / draws)
    let mut cases: Vec<(String, serde_json::Value, Box<dyn Fn(&Path) -> f64>)> = vec![];
    for (name, args) in CASES.iter().filter(|(n, _)| picked(n)) {
        cases.push((name.to_string(), serde_json::json!({ "run": args }), Box::new(move |out: &Path| ftauv_seconds(args, out))));
    }
    for (name, scheme, control) in SWEEPS.iter().filter(|(n, _, _)| picked(n)) {
        let spec = tmp.join(format!("sweep-{}.toml", cases.len()));
        let text = sweep_spec(scheme, control, draws);
        std::fs::write(&spec, &text).unwrap();
        let per_run = move |out: &Path| sweep_seconds(&spec, out) * SWEEP_THREADS as f64 / draws as f64;
        cases.push((name.to_string(), serde_json::json!({ "sweep_spec": text, "threads": SWEEP_THREADS }), Box::new(per_run)));
    }
    for (name, what, measure) in &cases {
        let (mut ratios, mut walls, mut cs) = (vec![], vec![], vec![]);
        // one warm-up of each (page cache, the binary's first start)
        let _ = (c_seconds(&exe), measure(&tmp.join("warm")));
        for k in 0..pairs {
            let out = tmp.join(format!("run{k}"));
            let (c, f) = if k % 2 == 0 {
                let c = c_seconds(&exe);
                (c, measure(&out))
            } else {
                let f = measure(&out);
                (c_seconds(&exe), f)
            };
            ratios.push(f / c);
            walls.push(f);
            cs.push(c);
        }
        let (lo, hi) = ratios.iter().fold((f64::INFINITY, 0.0f64), |(a, b), &r| (a.min(r), b.max(r)));
        let (r, w, c) = (median(ratios.clone()), median(walls), median(cs));
        println!("{name:<46} {r:>7.2}x {:>17} {:>10.1} {:>10.0}", format!("{lo:.2}-{hi:.2}x"), w * 1e3, 60.0 / w);
        rows.push(serde_json::json!({
            "case": name, "what": what, "ratio_median": r, "ratio_min": lo, "ratio_max": hi,
            "ratios": ratios, "run_s_median": w, "c_reference_s_median": c, "runs_per_min": 60.0 / w,
        }));
    }
    let _ = std::fs::remove_dir_all(&tmp);
    let report = serde_json::json!({
        "what": "whole `ftauv run` processes of the 100 s paper scenario (1e5 steps, 1000 N, --decimation 100), and the per-core cost of one such run in whole `ftauv sweep` processes on 2 threads (wall x threads / draws), over the plain C plant-only reference (benches/c_reference/fossen_rk4.c, gcc -O2) for the same steps, alternated pairs, median",
        "pairs": pairs,
        "sweep_draws": draws,
        "cpu": cpu(),
        "ftauv_version": env!("CARGO_PKG_VERSION"),
        "command": std::env::args().collect::<Vec<_>>(),
        "cases": rows,
    });
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("target/ratios.json");
    std::fs::write(&path, serde_json::to_string_pretty(&report).unwrap() + "\n").unwrap();
    println!("wrote {}", path.display());
}
