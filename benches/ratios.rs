//! Whole runs as ratios to the plain C plant-only reference (the targets of the performance
//! page and of issue 27): each case is one whole `ftauv run` process of the 100 s `paper`
//! scenario at 1 ms (1e5 plant steps, 1000 N, `--decimation 100`), timed beside
//! `benches/c_reference/fossen_rk4.c` for the same 1e5 steps (compiled here with `gcc -O2`),
//! the two alternated pair by pair; the ratio of each pair, and its median over the pairs, is
//! what is reported, because the machines' speed drifts 2-4x between days (and within an hour),
//! while a ratio measured in one sitting does not.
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
    let tmp = std::env::temp_dir().join(format!("ftauv-ratios-{}", std::process::id()));
    std::fs::create_dir_all(&tmp).unwrap();
    let exe = c_reference(&tmp);
    println!("whole `ftauv run` / C plant-only reference, same 1e5 steps, median of {pairs} alternated pairs ({})", cpu());
    println!("{:<46} {:>8} {:>17} {:>10} {:>10}", "case", "ratio", "range", "run (ms)", "runs/min");
    let mut rows = vec![];
    for (name, args) in CASES.iter().filter(|(n, _)| filter.is_empty() || filter.iter().any(|f| n.contains(f.as_str()))) {
        let (mut ratios, mut walls, mut cs) = (vec![], vec![], vec![]);
        // one warm-up of each (page cache, the binary's first start)
        let _ = (c_seconds(&exe), ftauv_seconds(args, &tmp.join("warm")));
        for k in 0..pairs {
            let out = tmp.join(format!("run{k}"));
            let (c, f) = if k % 2 == 0 {
                let c = c_seconds(&exe);
                (c, ftauv_seconds(args, &out))
            } else {
                let f = ftauv_seconds(args, &out);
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
            "case": name, "args": args, "ratio_median": r, "ratio_min": lo, "ratio_max": hi,
            "ratios": ratios, "run_s_median": w, "c_reference_s_median": c, "runs_per_min": 60.0 / w,
        }));
    }
    let _ = std::fs::remove_dir_all(&tmp);
    let report = serde_json::json!({
        "what": "whole `ftauv run` processes of the 100 s paper scenario (1e5 steps, 1000 N, --decimation 100) over the plain C plant-only reference (benches/c_reference/fossen_rk4.c, gcc -O2) for the same steps, alternated pairs, median",
        "pairs": pairs,
        "cpu": cpu(),
        "ftauv_version": env!("CARGO_PKG_VERSION"),
        "command": std::env::args().collect::<Vec<_>>(),
        "cases": rows,
    });
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("target/ratios.json");
    std::fs::write(&path, serde_json::to_string_pretty(&report).unwrap() + "\n").unwrap();
    println!("wrote {}", path.display());
}
